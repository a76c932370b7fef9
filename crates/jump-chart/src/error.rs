//! The library's error type.
//!
//! Every variant renders as one line that names the file and, where it
//! applies, the column, key or series at fault, so the binary prints it as is.

use std::path::PathBuf;

/// What can go wrong between reading an input and renaming a figure into place.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The input could not be opened.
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

    /// A required column has a type that cannot hold what it should.
    #[error("{}: column `{column}` has type {found}, expected {expected}", path.display())]
    ColumnType {
        path: PathBuf,
        column: &'static str,
        found: String,
        expected: &'static str,
    },

    /// A null where the file contract allows none.
    #[error("{}: column `{column}` is null at row {row}", path.display())]
    NullValue {
        path: PathBuf,
        column: &'static str,
        row: usize,
    },

    /// A key-value metadata entry or a JSON key is present but unusable.
    #[error("{}: key `{key}`: {message}", path.display())]
    BadKey {
        path: PathBuf,
        key: String,
        message: String,
    },

    /// The file is well-formed but holds nothing the figure can draw.
    #[error("{}: {what}", path.display())]
    NoData { path: PathBuf, what: String },

    /// A text (CSV) input has a malformed line or lacks a column.
    #[error("{}: {message}", path.display())]
    Text { path: PathBuf, message: String },

    /// An option given by the caller is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),

    /// plotters refused to draw.
    #[error("{figure}: cannot draw: {message}")]
    Draw { figure: String, message: String },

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
