//! The library's error type.
//!
//! Every variant renders as a single line that names the file involved and
//! the column, metadata key or option at fault, so the binary can print it
//! as is.

use std::path::PathBuf;

/// Everything that can go wrong between opening `frames.parquet` and
/// renaming `probes.parquet` into place.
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

    /// A required column has the wrong type.
    #[error("{}: column `{column}` has type {found}, expected {expected}", path.display())]
    ColumnType {
        path: PathBuf,
        column: &'static str,
        found: String,
        expected: &'static str,
    },

    /// A null in a column that must not have any.
    #[error("{}: column `{column}` is null at row {row}", path.display())]
    NullValue {
        path: PathBuf,
        column: &'static str,
        row: usize,
    },

    /// A value the analysis cannot use (NaN, infinite, non-positive density).
    #[error("{}: column `{column}` has the value {value} at row {row} ({rule})", path.display())]
    BadValue {
        path: PathBuf,
        column: &'static str,
        row: usize,
        value: f64,
        rule: &'static str,
    },

    /// Rows are not sorted by time.
    #[error(
        "{}: column `t` is not sorted: t = {t} at row {row} comes after t = {previous}",
        path.display()
    )]
    Unsorted {
        path: PathBuf,
        row: usize,
        t: f64,
        previous: f64,
    },

    /// A key-value metadata entry the analysis needs is absent.
    #[error("{}: key-value metadata `{key}` is missing{hint}", path.display())]
    MissingMetadata {
        path: PathBuf,
        key: String,
        hint: &'static str,
    },

    /// A key-value metadata entry is present but unusable.
    #[error("{}: key-value metadata `{key}`: {message}", path.display())]
    BadMetadata {
        path: PathBuf,
        key: String,
        message: String,
    },

    /// The file holds nothing the analysis can work with.
    #[error("{}: {reason}", path.display())]
    NoData { path: PathBuf, reason: String },

    /// An option given by the caller is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),

    /// The output could not be written or moved into place.
    #[error("{}: cannot write: {message}", path.display())]
    Write { path: PathBuf, message: String },
}

/// Shorthand used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Collapses a (possibly multi-line) message from a dependency to one line.
pub(crate) fn one_line(message: impl std::fmt::Display) -> String {
    message.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
}
