//! The library's error type.
//!
//! Every variant renders as a single line that names the file involved and
//! the column, series or option at fault, so the binary can print it as is.

use std::path::PathBuf;

/// Everything that can go wrong between reading `probes.parquet` and
/// renaming the outputs into place.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input could not be opened at all.
    #[error("{}: cannot open: {error}", path.display())]
    Open { path: PathBuf, error: std::io::Error },

    /// The input is not parquet, is truncated, or a page could not be decoded.
    #[error("{}: not a readable parquet file: {message}", path.display())]
    NotParquet { path: PathBuf, message: String },

    /// A required column is absent.
    #[error("{}: missing column `{column}` (expected {expected})", path.display())]
    MissingColumn {
        path: PathBuf,
        column: &'static str,
        expected: &'static str,
    },

    /// A required column has a type that cannot stand for what it should hold.
    #[error("{}: column `{column}` has type {found}, expected {expected}", path.display())]
    ColumnType {
        path: PathBuf,
        column: &'static str,
        found: String,
        expected: &'static str,
    },

    /// A null where the contract does not allow one.
    #[error("{}: column `{column}` is null at row {row}{hint}", path.display())]
    NullValue {
        path: PathBuf,
        column: &'static str,
        row: usize,
        hint: &'static str,
    },

    /// NaN or infinity in a column that must be finite (`t`, `d`).
    #[error("{}: column `{column}` has the non-finite value {value} at row {row}", path.display())]
    NonFinite {
        path: PathBuf,
        column: &'static str,
        row: usize,
        value: f64,
    },

    /// One series cannot be analysed (empty after spin-up, too short,
    /// repeated time stamps).
    #[error("{}: series {series}: {problem}", path.display())]
    Series {
        path: PathBuf,
        series: String,
        problem: String,
    },

    /// The table holds nothing to analyse (no rows, or only `jump_type`).
    #[error("{}: no series to analyse ({reason})", path.display())]
    NoSeries { path: PathBuf, reason: String },

    /// The `spin_up` key-value metadata is present but is not a duration.
    #[error(
        "{}: key-value metadata `spin_up` = {value:?} is not a number of seconds (override it with --spin-up)",
        path.display()
    )]
    BadSpinUp { path: PathBuf, value: String },

    /// An option given by the caller is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),

    /// An output could not be written or moved into place.
    #[error("{}: cannot write: {message}", path.display())]
    Write { path: PathBuf, message: String },
}

/// Shorthand used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Collapses a (possibly multi-line) message from a dependency to one line.
pub(crate) fn one_line(message: impl std::fmt::Display) -> String {
    message.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
}
