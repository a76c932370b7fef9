//! Reading and validating a `probes.parquet` long table.
//!
//! The contract (DESIGN.md, "File contracts") is four columns:
//! `signal` utf8, `d` f64 nullable, `t` f64 \[s\], `value` f64. A series is
//! identified by `(signal, d)`. Other columns are ignored, so a file written
//! by hand from laboratory data with extra columns is accepted.
//!
//! Leniency, so that files from pandas, polars or DuckDB are read as they
//! come: string columns may also be `LargeUtf8`, `Utf8View` or
//! dictionary-encoded strings, and the numeric columns may be any integer or
//! float type; all are converted to `Utf8` / `Float64`. Anything else (for
//! instance `t` stored as text) is refused with [`Error::ColumnType`].
//!
//! Row rules:
//! - `signal` and `t` must not be null, `t` must be finite;
//! - `d` null means "distance does not apply"; NaN or infinite `d` is refused;
//!   `-0.0` is stored as `0.0` so that both name the same station;
//! - a null or non-finite `value` is a gap: the sample is dropped and counted
//!   in [`Probes::dropped_values`];
//! - within a series the rows may come in any order (they are sorted by `t`),
//!   but a time stamp may occur only once.

use std::cmp::Ordering;
use std::collections::BTreeMap;
use std::fmt;
use std::fs::File;
use std::path::{Path, PathBuf};

use arrow::array::{Array, ArrayRef, Float64Array, StringArray};
use arrow::compute::cast;
use arrow::datatypes::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ProjectionMask;

use crate::error::{one_line, Error, Result};

/// Name of the key-value metadata entry that carries the spin-up \[s\].
pub const SPIN_UP_KEY: &str = "spin_up";

/// Identifies one series of the long table: a signal name and, where it
/// applies, the distance `d` \[m\] downstream of the time-averaged toe.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesKey {
    pub signal: String,
    pub d: Option<f64>,
}

impl SeriesKey {
    pub fn new(signal: impl Into<String>, d: Option<f64>) -> Self {
        Self {
            signal: signal.into(),
            d,
        }
    }
}

impl Eq for SeriesKey {}

impl Ord for SeriesKey {
    /// Signal name (byte order), then `d` with null first, then ascending.
    fn cmp(&self, other: &Self) -> Ordering {
        self.signal
            .cmp(&other.signal)
            .then_with(|| cmp_opt_f64(self.d, other.d))
    }
}

impl PartialOrd for SeriesKey {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Display for SeriesKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.d {
            Some(d) => write!(f, "`{}` at d = {} m", self.signal, d),
            None => write!(f, "`{}` (no d)", self.signal),
        }
    }
}

/// Total order on nullable distances: null first, then `f64::total_cmp`.
pub(crate) fn cmp_opt_f64(a: Option<f64>, b: Option<f64>) -> Ordering {
    match (a, b) {
        (None, None) => Ordering::Equal,
        (None, Some(_)) => Ordering::Less,
        (Some(_), None) => Ordering::Greater,
        (Some(x), Some(y)) => x.total_cmp(&y),
    }
}

/// One series, sorted by time.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub key: SeriesKey,
    /// Sample times \[s\], strictly increasing.
    pub t: Vec<f64>,
    /// Sample values [signal units], same length as `t`.
    pub value: Vec<f64>,
}

/// The content of a probes file, grouped into series.
#[derive(Debug, Clone)]
pub struct Probes {
    /// The file this came from (used in messages and output metadata).
    pub source: PathBuf,
    /// All series, sorted by [`SeriesKey`]; `jump_type` included.
    pub series: Vec<Series>,
    /// The raw `spin_up` key-value metadata, if the file carries one.
    pub spin_up_metadata: Option<String>,
    /// Number of rows dropped because `value` was null or non-finite.
    pub dropped_values: usize,
    /// Number of rows in the table.
    pub rows: usize,
}

impl Probes {
    /// The spin-up recorded in the file's metadata, parsed as seconds.
    ///
    /// Accepts a plain number (`"5"`, `"5.0"`) optionally followed by the
    /// unit `s`. Returns `Ok(None)` when the key is absent.
    pub fn spin_up_from_metadata(&self) -> Result<Option<f64>> {
        let Some(raw) = &self.spin_up_metadata else {
            return Ok(None);
        };
        let text = raw.trim();
        let text = text.strip_suffix('s').unwrap_or(text).trim_end();
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => Ok(Some(v)),
            _ => Err(Error::BadSpinUp {
                path: self.source.clone(),
                value: raw.clone(),
            }),
        }
    }

    /// The series with this key, if present.
    pub fn get(&self, signal: &str, d: Option<f64>) -> Option<&Series> {
        let key = SeriesKey::new(signal, d);
        self.series
            .binary_search_by(|s| s.key.cmp(&key))
            .ok()
            .map(|i| &self.series[i])
    }
}

/// What a column must be, for validation and messages.
#[derive(Clone, Copy)]
enum Kind {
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
                DataType::Dictionary(_, value) => {
                    matches!(**value, DataType::Utf8 | DataType::LargeUtf8)
                }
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

const COLUMNS: [(&str, Kind); 4] = [
    ("signal", Kind::Text),
    ("d", Kind::Number),
    ("t", Kind::Number),
    ("value", Kind::Number),
];

/// Reads and validates a probes file.
pub fn read_probes(path: &Path) -> Result<Probes> {
    let not_parquet = |e: &dyn fmt::Display| Error::NotParquet {
        path: path.to_path_buf(),
        message: one_line(e),
    };

    let file = File::open(path).map_err(|error| Error::Open {
        path: path.to_path_buf(),
        error,
    })?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| not_parquet(&e))?;

    let spin_up_metadata = find_metadata(&builder, SPIN_UP_KEY);

    // Validate the schema before reading any data.
    let schema = builder.schema().clone();
    let mut roots = Vec::with_capacity(COLUMNS.len());
    for (name, kind) in COLUMNS {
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
    let mask = ProjectionMask::roots(builder.parquet_schema(), roots);
    let reader = builder.with_projection(mask).build().map_err(|e| not_parquet(&e))?;

    let mut groups: BTreeMap<SeriesKey, Vec<(f64, f64)>> = BTreeMap::new();
    let mut row0 = 0usize;
    let mut dropped_values = 0usize;
    for batch in reader {
        let batch = batch.map_err(|e| not_parquet(&e))?;
        let column = |name: &'static str, kind: Kind| -> Result<ArrayRef> {
            let array = batch.column_by_name(name).ok_or_else(|| Error::MissingColumn {
                path: path.to_path_buf(),
                column: name,
                expected: kind.expected(),
            })?;
            cast(array, &kind.target()).map_err(|e| Error::ColumnType {
                path: path.to_path_buf(),
                column: name,
                found: format!("{} ({})", array.data_type(), one_line(e)),
                expected: kind.expected(),
            })
        };
        let signal = column("signal", Kind::Text)?;
        let d = column("d", Kind::Number)?;
        let t = column("t", Kind::Number)?;
        let value = column("value", Kind::Number)?;
        let signal = signal.as_any().downcast_ref::<StringArray>().expect("cast to Utf8");
        let d = d.as_any().downcast_ref::<Float64Array>().expect("cast to Float64");
        let t = t.as_any().downcast_ref::<Float64Array>().expect("cast to Float64");
        let value = value.as_any().downcast_ref::<Float64Array>().expect("cast to Float64");

        for i in 0..batch.num_rows() {
            let row = row0 + i;
            if signal.is_null(i) {
                return Err(Error::NullValue {
                    path: path.to_path_buf(),
                    column: "signal",
                    row,
                    hint: "",
                });
            }
            if t.is_null(i) {
                return Err(Error::NullValue {
                    path: path.to_path_buf(),
                    column: "t",
                    row,
                    hint: "",
                });
            }
            let ti = t.value(i);
            if !ti.is_finite() {
                return Err(Error::NonFinite {
                    path: path.to_path_buf(),
                    column: "t",
                    row,
                    value: ti,
                });
            }
            let di = if d.is_null(i) {
                None
            } else {
                let di = d.value(i);
                if !di.is_finite() {
                    return Err(Error::NonFinite {
                        path: path.to_path_buf(),
                        column: "d",
                        row,
                        value: di,
                    });
                }
                // -0.0 and 0.0 are one station.
                Some(di + 0.0)
            };
            if value.is_null(i) || !value.value(i).is_finite() {
                dropped_values += 1;
                continue;
            }
            groups
                .entry(SeriesKey::new(signal.value(i), di))
                .or_default()
                .push((ti, value.value(i)));
        }
        row0 += batch.num_rows();
    }

    let mut series = Vec::with_capacity(groups.len());
    for (key, mut samples) in groups {
        samples.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(w) = samples.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(Error::Series {
                path: path.to_path_buf(),
                series: key.to_string(),
                problem: format!("time t = {} s occurs more than once", w[0].0),
            });
        }
        let (t, value) = samples.into_iter().unzip();
        series.push(Series { key, t, value });
    }

    Ok(Probes {
        source: path.to_path_buf(),
        series,
        spin_up_metadata,
        dropped_values,
        rows: row0,
    })
}

/// Looks a key up in the parquet key-value metadata, then in the Arrow
/// schema metadata (where some writers put it).
fn find_metadata(builder: &ParquetRecordBatchReaderBuilder<File>, key: &str) -> Option<String> {
    let from_file = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .and_then(|kvs| kvs.iter().find(|kv| kv.key == key))
        .and_then(|kv| kv.value.clone());
    from_file.or_else(|| builder.schema().metadata().get(key).cloned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{write_batch, write_probes, Row};
    use arrow::array::{Float64Array, StringArray};
    use arrow::datatypes::{Field, Schema};
    use std::sync::Arc;

    fn rows() -> Vec<Row> {
        vec![
            Row::new("p", Some(0.07), 0.1, 2.0),
            Row::new("p", Some(0.07), 0.0, 1.0),
            Row::new("toe_x", None, 0.0, 3.0),
            Row::new("p", Some(-0.0), 0.0, 5.0),
            Row::new("p", None, 0.0, 6.0),
        ]
    }

    #[test]
    fn groups_sorts_and_reads_metadata() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.parquet");
        write_probes(&path, &rows(), &[("spin_up", "2.5 s")]);
        let probes = read_probes(&path).unwrap();
        let keys: Vec<String> = probes.series.iter().map(|s| s.key.to_string()).collect();
        assert_eq!(
            keys,
            ["`p` (no d)", "`p` at d = 0 m", "`p` at d = 0.07 m", "`toe_x` (no d)"]
        );
        let p = probes.get("p", Some(0.07)).unwrap();
        assert_eq!(p.t, [0.0, 0.1]);
        assert_eq!(p.value, [1.0, 2.0]);
        assert_eq!(probes.spin_up_from_metadata().unwrap(), Some(2.5));
        assert_eq!(probes.rows, 5);
    }

    #[test]
    fn refuses_missing_value_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.parquet");
        let schema = Schema::new(vec![
            Field::new("signal", DataType::Utf8, false),
            Field::new("d", DataType::Float64, true),
            Field::new("t", DataType::Float64, false),
        ]);
        write_batch(
            &path,
            schema,
            vec![
                Arc::new(StringArray::from(vec!["p"])),
                Arc::new(Float64Array::from(vec![Some(0.07)])),
                Arc::new(Float64Array::from(vec![0.0])),
            ],
        );
        let err = read_probes(&path).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, Error::MissingColumn { column: "value", .. }));
        assert!(msg.contains("`value`"), "{msg}");
        assert!(msg.contains("probes.parquet"), "{msg}");
        assert!(!msg.contains('\n'));
    }

    #[test]
    fn refuses_text_time_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.parquet");
        let schema = Schema::new(vec![
            Field::new("signal", DataType::Utf8, false),
            Field::new("d", DataType::Float64, true),
            Field::new("t", DataType::Utf8, false),
            Field::new("value", DataType::Float64, false),
        ]);
        write_batch(
            &path,
            schema,
            vec![
                Arc::new(StringArray::from(vec!["p"])),
                Arc::new(Float64Array::from(vec![Some(0.07)])),
                Arc::new(StringArray::from(vec!["0.0"])),
                Arc::new(Float64Array::from(vec![1.0])),
            ],
        );
        let err = read_probes(&path).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, Error::ColumnType { column: "t", .. }), "{msg}");
        assert!(msg.contains("`t`") && msg.contains("Utf8"), "{msg}");
    }

    #[test]
    fn accepts_float32_and_integer_columns() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.parquet");
        let schema = Schema::new(vec![
            Field::new("signal", DataType::LargeUtf8, false),
            Field::new("d", DataType::Float32, true),
            Field::new("t", DataType::Int64, false),
            Field::new("value", DataType::Float64, false),
            Field::new("comment", DataType::Utf8, true),
        ]);
        write_batch(
            &path,
            schema,
            vec![
                Arc::new(arrow::array::LargeStringArray::from(vec!["u", "u"])),
                Arc::new(arrow::array::Float32Array::from(vec![Some(0.5), Some(0.5)])),
                Arc::new(arrow::array::Int64Array::from(vec![1, 0])),
                Arc::new(Float64Array::from(vec![2.0, 1.0])),
                Arc::new(StringArray::from(vec![Some("x"), None])),
            ],
        );
        let probes = read_probes(&path).unwrap();
        let u = probes.get("u", Some(0.5)).unwrap();
        assert_eq!(u.t, [0.0, 1.0]);
        assert_eq!(u.value, [1.0, 2.0]);
    }

    #[test]
    fn null_values_are_dropped_null_times_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.parquet");
        let schema = Schema::new(vec![
            Field::new("signal", DataType::Utf8, false),
            Field::new("d", DataType::Float64, true),
            Field::new("t", DataType::Float64, true),
            Field::new("value", DataType::Float64, true),
        ]);
        let columns = |t: Vec<Option<f64>>| -> Vec<ArrayRef> {
            vec![
                Arc::new(StringArray::from(vec!["v", "v", "v"])),
                Arc::new(Float64Array::from(vec![None, None, None])),
                Arc::new(Float64Array::from(t)),
                Arc::new(Float64Array::from(vec![Some(1.0), None, Some(f64::NAN)])),
            ]
        };
        write_batch(&path, schema.clone(), columns(vec![Some(0.0), Some(1.0), Some(2.0)]));
        let probes = read_probes(&path).unwrap();
        assert_eq!(probes.dropped_values, 2);
        assert_eq!(probes.get("v", None).unwrap().t, [0.0]);

        write_batch(&path, schema, columns(vec![Some(0.0), None, Some(2.0)]));
        let msg = read_probes(&path).unwrap_err().to_string();
        assert!(msg.contains("`t` is null at row 1"), "{msg}");
    }

    #[test]
    fn refuses_duplicate_times() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.parquet");
        let mut r = rows();
        r.push(Row::new("p", Some(0.07), 0.1, 9.0));
        write_probes(&path, &r, &[]);
        let msg = read_probes(&path).unwrap_err().to_string();
        assert!(msg.contains("0.07") && msg.contains("more than once"), "{msg}");
    }

    #[test]
    fn refuses_non_parquet_and_truncated_files() {
        let dir = tempfile::tempdir().unwrap();
        let text = dir.path().join("notes.parquet");
        std::fs::write(&text, "signal,d,t,value\np,0.07,0,1\n").unwrap();
        let msg = read_probes(&text).unwrap_err().to_string();
        assert!(
            msg.contains("notes.parquet") && msg.contains("not a readable parquet"),
            "{msg}"
        );

        let good = dir.path().join("probes.parquet");
        write_probes(&good, &rows(), &[]);
        let bytes = std::fs::read(&good).unwrap();
        let cut = dir.path().join("cut.parquet");
        std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
        let msg = read_probes(&cut).unwrap_err().to_string();
        assert!(msg.contains("cut.parquet"), "{msg}");
        assert!(!msg.contains('\n'));

        let missing = dir.path().join("absent.parquet");
        let msg = read_probes(&missing).unwrap_err().to_string();
        assert!(msg.contains("absent.parquet: cannot open"), "{msg}");
    }

    #[test]
    fn bad_spin_up_metadata_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("probes.parquet");
        write_probes(&path, &rows(), &[("spin_up", "soon")]);
        let probes = read_probes(&path).unwrap();
        let msg = probes.spin_up_from_metadata().unwrap_err().to_string();
        assert!(msg.contains("spin_up") && msg.contains("soon"), "{msg}");
    }
}
