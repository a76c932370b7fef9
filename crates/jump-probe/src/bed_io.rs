//! Reading `bed.parquet`, the time-averaged bed probes sph-run writes for a
//! channel run (sph-run `bed_writer`): one row per station per bed
//! interval (50 Hz by default), sorted by `t` then `x`; columns `t` \[s\], `x` \[m\], `p` \[Pa\], `u`, `v`
//! \[m/s\] (nullable: a dry station), `wet` \[-\].
//!
//! Why: `p`, `u` and `v` there are means over every step of each bed
//! interval, free of the acoustic noise that an instantaneous frame
//! samples and folds onto the jump's 0-5 Hz band. With `--bed` jump-probe
//! takes its `p`, `u`, `v` series from this file, at its row times,
//! linearly interpolated between the two stations around each probe,
//! instead of interpolating the particles of each frame.
//!
//! Checks, each refused with a one-line [`Error`] naming the file and the
//! column: the five columns present and of a floating type, `t` and `x`
//! without nulls and finite, `t` never decreasing, every frame with the
//! same stations in increasing `x`.

use std::path::{Path, PathBuf};

use arrow::array::Array;

use crate::error::{Error, Result};
use crate::frames_io::{builder, check_nulls, float_column, not_parquet};

/// Columns read, in order.
pub const COLUMNS: [&str; 5] = ["t", "x", "p", "u", "v"];

/// The bed probes of a run, in memory (a few MB for a 100 s run).
#[derive(Debug, Clone, PartialEq)]
pub struct BedSeries {
    /// The file read.
    pub path: PathBuf,
    /// Frame times, increasing \[s\].
    pub t: Vec<f64>,
    /// Stations, increasing \[m\].
    pub x: Vec<f64>,
    /// Per frame, per station: p \[Pa\], u, v \[m/s\] (NaN: dry).
    pub values: Vec<Vec<[f64; 3]>>,
}

impl BedSeries {
    /// Reads and checks `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let b = builder(path)?;
        let schema = b.schema().clone();
        for name in COLUMNS {
            let field = schema.field_with_name(name).map_err(|_| Error::MissingColumn {
                path: path.to_path_buf(),
                column: name,
                expected: "Float64",
            })?;
            if !field.data_type().is_floating() {
                return Err(Error::ColumnType {
                    path: path.to_path_buf(),
                    column: name,
                    found: field.data_type().to_string(),
                    expected: "Float64",
                });
            }
        }
        let reader = b.build().map_err(|e| not_parquet(path, e))?;
        let mut out = Self {
            path: path.to_path_buf(),
            t: Vec::new(),
            x: Vec::new(),
            values: Vec::new(),
        };
        let mut row0 = 0;
        let mut column_k = 0;
        for batch in reader {
            let batch = batch.map_err(|e| not_parquet(path, e))?;
            let [t, x, p, u, v] = COLUMNS.map(|c| float_column(path, &batch, c));
            let (t, x, p, u, v) = (t?, x?, p?, u?, v?);
            check_nulls(path, &t, "t", row0)?;
            check_nulls(path, &x, "x", row0)?;
            let value = |a: &arrow::array::Float64Array, i: usize| if a.is_null(i) { f64::NAN } else { a.value(i) };
            for i in 0..batch.num_rows() {
                let row = row0 + i;
                let (ti, xi) = (t.value(i), x.value(i));
                for (column, v) in [("t", ti), ("x", xi)] {
                    if !v.is_finite() {
                        return Err(bad(path, column, row, v, "must be finite"));
                    }
                }
                let new_frame = out.t.last() != Some(&ti);
                if new_frame {
                    if out.t.last().is_some_and(|&last| ti < last) {
                        return Err(Error::Unsorted {
                            path: path.to_path_buf(),
                            row,
                            t: ti,
                            previous: *out.t.last().unwrap(),
                        });
                    }
                    if out.values.len() > 1 && column_k != out.x.len() {
                        return Err(bad(path, "x", row, xi, "a frame has fewer stations than the first"));
                    }
                    out.t.push(ti);
                    out.values.push(Vec::with_capacity(out.x.len()));
                    column_k = 0;
                }
                if out.t.len() == 1 {
                    if out.x.last().is_some_and(|&last| xi <= last) {
                        return Err(bad(path, "x", row, xi, "stations must increase within a frame"));
                    }
                    out.x.push(xi);
                } else if out.x.get(column_k) != Some(&xi) {
                    return Err(bad(
                        path,
                        "x",
                        row,
                        xi,
                        "the stations differ from those of the first frame",
                    ));
                }
                out.values
                    .last_mut()
                    .expect("a frame")
                    .push([value(&p, i), value(&u, i), value(&v, i)]);
                column_k += 1;
            }
            row0 += batch.num_rows();
        }
        if out.t.is_empty() || out.x.len() < 2 {
            return Err(Error::NoData {
                path: path.to_path_buf(),
                reason: "fewer than two bed stations".into(),
            });
        }
        if column_k != out.x.len() {
            return Err(bad(
                path,
                "x",
                row0,
                f64::NAN,
                "the last frame has fewer stations than the first",
            ));
        }
        Ok(out)
    }

    /// `[p, u, v]` at `x` in frame `k`, linear between the two stations
    /// around `x`; NaN where either is dry or `x` is outside the stations.
    pub fn interpolate(&self, k: usize, x: f64) -> [f64; 3] {
        let (first, last) = (self.x[0], self.x[self.x.len() - 1]);
        if !(first..=last).contains(&x) {
            return [f64::NAN; 3];
        }
        let j = self.x.partition_point(|&xi| xi <= x).clamp(1, self.x.len() - 1);
        let (x0, x1) = (self.x[j - 1], self.x[j]);
        let w = (x - x0) / (x1 - x0);
        let (a, b) = (self.values[k][j - 1], self.values[k][j]);
        [0, 1, 2].map(|c| (1.0 - w) * a[c] + w * b[c])
    }
}

fn bad(path: &Path, column: &'static str, row: usize, value: f64, rule: &'static str) -> Error {
    Error::BadValue {
        path: path.to_path_buf(),
        column,
        row,
        value,
        rule,
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use arrow::array::{ArrayRef, Float64Array, Int32Array};
    use arrow::datatypes::{DataType, Field, Schema};
    use arrow::record_batch::RecordBatch;
    use parquet::arrow::ArrowWriter;

    use super::*;

    fn write(path: &Path, columns: Vec<(&str, ArrayRef)>) {
        let schema = Arc::new(Schema::new(
            columns
                .iter()
                .map(|(n, a)| Field::new(*n, a.data_type().clone(), true))
                .collect::<Vec<_>>(),
        ));
        let batch = RecordBatch::try_new(schema.clone(), columns.into_iter().map(|(_, a)| a).collect()).unwrap();
        let mut w = ArrowWriter::try_new(std::fs::File::create(path).unwrap(), schema, None).unwrap();
        w.write(&batch).unwrap();
        w.close().unwrap();
    }

    fn f(v: &[Option<f64>]) -> ArrayRef {
        Arc::new(Float64Array::from(v.to_vec()))
    }

    /// Two frames, three stations, p = 100 x + 10 t, u = t, v = -x; the
    /// station at x = 1 is dry at t = 1.
    fn good(path: &Path) {
        let t = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        let x = [0.0, 0.5, 1.0, 0.0, 0.5, 1.0];
        let p: Vec<Option<f64>> = (0..6).map(|i| (i != 5).then(|| 100.0 * x[i] + 10.0 * t[i])).collect();
        write(
            path,
            vec![
                ("t", f(&t.map(Some))),
                ("x", f(&x.map(Some))),
                ("p", f(&p)),
                ("u", f(&t.map(Some))),
                ("v", f(&x.map(|x| Some(-x)))),
                ("wet", f(&[Some(1.0); 6])),
            ],
        );
    }

    #[test]
    fn interpolation_between_stations_and_gaps() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bed.parquet");
        good(&path);
        let bed = BedSeries::read(&path).unwrap();
        assert_eq!(bed.t, vec![0.0, 1.0]);
        assert_eq!(bed.x, vec![0.0, 0.5, 1.0]);
        let k = 1;
        let [p, u, v] = bed.interpolate(k, 0.2);
        assert!((p - 30.0).abs() < 1e-12 && (u - 1.0).abs() < 1e-12 && (v + 0.2).abs() < 1e-12);
        assert!(bed.interpolate(k, 0.7)[0].is_nan(), "next to a dry station");
        assert!(bed.interpolate(0, 0.7)[0].is_finite());
        assert!(bed.interpolate(0, 1.2)[0].is_nan(), "outside the stations");
    }

    #[test]
    fn missing_and_mistyped_columns_are_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bed.parquet");
        let t = f(&[Some(0.0), Some(0.0)]);
        let x = f(&[Some(0.0), Some(1.0)]);
        write(
            &path,
            vec![("t", t.clone()), ("x", x.clone()), ("p", x.clone()), ("u", x.clone())],
        );
        let e = BedSeries::read(&path).unwrap_err().to_string();
        assert!(e.contains("bed.parquet") && e.contains("missing column `v`"), "{e}");
        let ints: ArrayRef = Arc::new(Int32Array::from(vec![1, 2]));
        write(
            &path,
            vec![("t", t), ("x", x.clone()), ("p", ints), ("u", x.clone()), ("v", x)],
        );
        let e = BedSeries::read(&path).unwrap_err().to_string();
        assert!(e.contains("column `p` has type Int32"), "{e}");
        std::fs::write(&path, b"PAR1 truncated").unwrap();
        let e = BedSeries::read(&path).unwrap_err().to_string();
        assert!(e.contains("not a readable parquet file"), "{e}");
        let _ = DataType::Float64;
    }
}
