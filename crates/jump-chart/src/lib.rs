//! # jump-chart: SVG figures and the paper report
//!
//! Titled SVG figures (plotters) with axes labelled in units, each drawn
//! from the files of one pipeline stage, and the report that puts the
//! project's numbers beside the paper's (De Padova, Mossa & Sibilla 2017).
//!
//! | figure family | module | input | paper |
//! |---|---|---|---|
//! | error against wall time | [`validation_figure`] | `reports/validation/summary.csv` | - |
//! | the resolution study's error against cost | [`resolution`] | `run.json`, `stats.parquet` of T1-dx015, T1, T1-dx005 | Figs 5, 6 |
//! | regime chart | [`regime`] | Table 1 ([`paper`]) + `runs/<case>/probes.parquet` | Fig. 15 |
//! | jump type against the tailwater | [`sweep`] | `run.json`, `probes.parquet` of runs at several yt | - |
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
//!
//! ```
//! use jump_chart::regime::{a_jump_limit, chart_tests, regime_svg};
//!
//! // T1 of Table 1: F1 = 3.29, s/y1 = 0.91 -> A-jump limit yt/y1 = 5.22.
//! assert!((a_jump_limit(3.29, 0.91).unwrap() - 5.22).abs() < 0.02);
//! // The regime chart with the observed types only (no runs yet).
//! let svg = regime_svg(&chart_tests(&[])).unwrap();
//! assert!(svg.contains("<title>Regime chart at an abrupt drop"));
//! ```

// Figures, one module per family.
pub mod compare;
pub mod regime;
pub mod resolution;
pub mod series;
pub mod snapshots;
pub mod spectra;
pub mod sweep;
pub mod validation_figure;

// The report beside the paper.
pub mod report;

// Inputs: checked Parquet reading and what each file holds.
pub mod analysis_tables;
pub mod frames;
pub mod geometry;
pub mod probes;
pub mod runs;
pub mod stations;
pub mod table;

// The paper's numbers (Table 1, Tables 2-3, stations) with their source.
pub mod paper;

// Plumbing: errors, SVG rendering and atomic writes.
pub mod error;
pub mod svg;

mod summary;

pub use error::{Error, Result};
pub use paper::JumpType;
pub use summary::{read_summary, SummaryRow};
pub use validation_figure::{error_against_wall_time, write_validation_figures};

#[cfg(test)]
pub(crate) mod test_support;
