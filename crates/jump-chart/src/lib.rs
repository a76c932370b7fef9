//! # jump-chart: SVG figures and the paper report
//!
//! Titled SVG figures (plotters) with axes labelled in units, each drawn
//! from the files of one pipeline stage, and the report that puts the
//! project's numbers beside the paper's (De Padova, Mossa & Sibilla 2017).
//!
//! | figure family | module | input | paper |
//! |---|---|---|---|
//! | error against wall time | [`validation_figure`] | `reports/validation/summary.csv` | - |
//! | regime chart | [`regime`] | Table 1 ([`paper`]) + `runs/<case>/probes.parquet` | Fig. 15 |
//! | time series | [`series`] | `probes.parquet` | Figs 16, 18, 20-23 |
//! | spectra, r against d | [`spectra`] | `spectra.parquet`, `stats.parquet` | Figs 13-14, 17, 19, 24-25 |
//! | overlaid spectra of runs | [`compare`] | several `spectra.parquet` | Figs 6, 9 |
//! | vorticity snapshots | [`snapshots`] | `frames.parquet` | Figs 5-8, 10-12 |
//! | the paper report | [`report`] | `runs/`, validation summary | - |
//!
//! Inputs are read through [`table`] (schema checked before data: a missing
//! or mistyped column is one [`Error`] line naming file and column) into
//! [`probes`], [`analysis_tables`] and [`frames`]. Every figure is written
//! through a temporary file and a rename ([`svg::write_svg`]).

pub mod analysis_tables;
pub mod compare;
pub mod error;
pub mod frames;
pub mod geometry;
pub mod paper;
pub mod probes;
pub mod regime;
pub mod report;
pub mod runs;
pub mod series;
pub mod snapshots;
pub mod spectra;
pub mod stations;
pub mod svg;
pub mod table;
pub mod validation_figure;

mod summary;

pub use error::{Error, Result};
pub use paper::JumpType;
pub use summary::{read_summary, SummaryRow};
pub use validation_figure::{error_against_wall_time, write_validation_figures};

#[cfg(test)]
#[allow(dead_code)] // helpers land ahead of the figures that use them
pub(crate) mod test_support;
