//! Reading long Parquet tables column by column, with the schema checked
//! before any data is read.
//!
//! Leniency, so that files from pandas, polars or DuckDB are read as they
//! come: text columns may be `Utf8`, `LargeUtf8`, `Utf8View` or
//! dictionary-encoded strings, numeric columns any integer or float type;
//! both are cast to `Utf8` / `Float64`. Anything else (a time stored as
//! text, say) is refused with [`Error::ColumnType`] naming file and column.
//! Columns not asked for are neither checked nor read.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use arrow::array::{Array, ArrayRef, Float64Array, StringArray};
use arrow::compute::cast;
use arrow::datatypes::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ProjectionMask;

use crate::error::{one_line, Error, Result};

/// What a column must hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Text,
    Number,
}

impl Kind {
    fn expected(self) -> &'static str {
        match self {
            Kind::Text => "Utf8",
            Kind::Number => "Float64",
        }
    }

    fn accepts(self, dt: &DataType) -> bool {
        match self {
            Kind::Text => match dt {
                DataType::Utf8 | DataType::LargeUtf8 | DataType::Utf8View => true,
                DataType::Dictionary(_, value) => matches!(**value, DataType::Utf8 | DataType::LargeUtf8),
                _ => false,
            },
            Kind::Number => dt.is_floating() || dt.is_integer(),
        }
    }

    fn target(self) -> DataType {
        match self {
            Kind::Text => DataType::Utf8,
            Kind::Number => DataType::Float64,
        }
    }
}

/// A Parquet file whose schema has been checked against the columns wanted.
pub struct Table {
    path: PathBuf,
    columns: Vec<(&'static str, Kind)>,
    metadata: BTreeMap<String, String>,
    builder: ParquetRecordBatchReaderBuilder<File>,
    roots: Vec<usize>,
}

/// One record batch, its columns cast and in the order asked for.
pub struct Batch<'a> {
    path: &'a Path,
    names: Vec<&'static str>,
    arrays: Vec<ArrayRef>,
    /// Index of the batch's first row in the file.
    pub row0: usize,
    /// Rows in this batch.
    pub rows: usize,
}

impl Batch<'_> {
    /// The text column at position `c` of the list given to [`Table::open`].
    pub fn text(&self, c: usize) -> &StringArray {
        self.arrays[c]
            .as_any()
            .downcast_ref::<StringArray>()
            .expect("cast to Utf8")
    }

    /// The numeric column at position `c`.
    pub fn number(&self, c: usize) -> &Float64Array {
        self.arrays[c]
            .as_any()
            .downcast_ref::<Float64Array>()
            .expect("cast to Float64")
    }

    /// Text at row `i` of column `c`; a null is an error naming the column.
    pub fn text_at(&self, c: usize, i: usize) -> Result<&str> {
        let a = self.text(c);
        if a.is_null(i) {
            return Err(self.null(c, i));
        }
        Ok(a.value(i))
    }

    /// Number at row `i` of column `c`; a null is an error naming the column.
    pub fn number_at(&self, c: usize, i: usize) -> Result<f64> {
        self.optional_at(c, i).ok_or_else(|| self.null(c, i))
    }

    /// Number at row `i` of column `c`, `None` for a null.
    pub fn optional_at(&self, c: usize, i: usize) -> Option<f64> {
        let a = self.number(c);
        (!a.is_null(i)).then(|| a.value(i))
    }

    fn null(&self, c: usize, i: usize) -> Error {
        Error::NullValue {
            path: self.path.to_path_buf(),
            column: self.names[c],
            row: self.row0 + i,
        }
    }
}

impl Table {
    /// Opens `path` and checks that every column of `columns` is present
    /// with a usable type. Reads the footer only.
    pub fn open(path: &Path, columns: &[(&'static str, Kind)]) -> Result<Table> {
        let file = File::open(path).map_err(|error| Error::Open {
            path: path.to_path_buf(),
            error,
        })?;
        let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| Error::NotParquet {
            path: path.to_path_buf(),
            message: one_line(e),
        })?;
        let metadata = builder
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .map(|kv| {
                kv.iter()
                    .filter_map(|e| e.value.clone().map(|v| (e.key.clone(), v)))
                    .collect()
            })
            .unwrap_or_default();
        let schema = builder.schema().clone();
        let mut roots = Vec::with_capacity(columns.len());
        for &(name, kind) in columns {
            let (index, field) = schema.column_with_name(name).ok_or_else(|| Error::MissingColumn {
                path: path.to_path_buf(),
                column: name,
                expected: kind.expected(),
            })?;
            if !kind.accepts(field.data_type()) {
                return Err(Error::ColumnType {
                    path: path.to_path_buf(),
                    column: name,
                    found: field.data_type().to_string(),
                    expected: kind.expected(),
                });
            }
            roots.push(index);
        }
        Ok(Table {
            path: path.to_path_buf(),
            columns: columns.to_vec(),
            metadata,
            builder,
            roots,
        })
    }

    /// The file's key-value metadata.
    pub fn metadata(&self) -> &BTreeMap<String, String> {
        &self.metadata
    }

    /// Streams the file, calling `each` on every batch.
    pub fn for_each_batch(self, mut each: impl FnMut(&Batch) -> Result<()>) -> Result<()> {
        let path = self.path;
        let not_parquet = |e: &dyn std::fmt::Display| Error::NotParquet {
            path: path.clone(),
            message: one_line(e),
        };
        let mut roots = self.roots.clone();
        roots.sort_unstable();
        roots.dedup();
        let mask = ProjectionMask::roots(self.builder.parquet_schema(), roots);
        let reader = self
            .builder
            .with_projection(mask)
            .build()
            .map_err(|e| not_parquet(&e))?;
        let mut row0 = 0;
        for batch in reader {
            let batch = batch.map_err(|e| not_parquet(&e))?;
            let mut arrays = Vec::with_capacity(self.columns.len());
            for &(name, kind) in &self.columns {
                let array = batch.column_by_name(name).ok_or_else(|| Error::MissingColumn {
                    path: path.clone(),
                    column: name,
                    expected: kind.expected(),
                })?;
                arrays.push(cast(array, &kind.target()).map_err(|e| Error::ColumnType {
                    path: path.clone(),
                    column: name,
                    found: format!("{} ({})", array.data_type(), one_line(e)),
                    expected: kind.expected(),
                })?);
            }
            let b = Batch {
                path: &path,
                names: self.columns.iter().map(|c| c.0).collect(),
                arrays,
                row0,
                rows: batch.num_rows(),
            };
            each(&b)?;
            row0 += b.rows;
        }
        Ok(())
    }
}

/// Two distances name the same station when they differ by less than this [m].
pub const STATION_TOLERANCE: f64 = 5e-4;

/// Whether two nullable distances name the same station.
pub fn same_station(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(x), Some(y)) => (x - y).abs() < STATION_TOLERANCE,
        _ => false,
    }
}

/// Total order on nullable distances: null first.
pub fn cmp_station(a: Option<f64>, b: Option<f64>) -> std::cmp::Ordering {
    match (a, b) {
        (None, None) => std::cmp::Ordering::Equal,
        (None, Some(_)) => std::cmp::Ordering::Less,
        (Some(_), None) => std::cmp::Ordering::Greater,
        (Some(x), Some(y)) => x.total_cmp(&y),
    }
}

/// A station for messages: `d = 0.07 m` or `no d`.
pub fn station_name(d: Option<f64>) -> String {
    d.map_or_else(|| "no d".to_string(), |d| format!("d = {d} m"))
}
