//! # jump-chart: SVG figures for the study
//!
//! Titled SVG figures with axes labelled in units, drawn with plotters. So
//! far: the validation ladder's error against wall-clock time (log-log), one
//! figure per case, one series per metric, each point labelled with its
//! spacing. The paper's figures arrive with the analysis pipeline.

mod summary;
mod validation_figure;

pub use summary::{read_summary, SummaryRow};
pub use validation_figure::{error_against_wall_time, write_validation_figures};
