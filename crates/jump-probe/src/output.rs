//! Writing `probes.parquet`.
//!
//! A long table (DESIGN.md "File contracts"): `signal` utf8, `d` f64
//! nullable \[m\], `t` f64 \[s\], `value` f64, sorted by signal, `d` (null
//! first), `t`, with key-value metadata. The table is written to
//! `.NAME.tmp` beside the destination, flushed and synced, and renamed onto
//! the destination only when complete; on failure the temporary file is
//! removed and an existing destination is left untouched.

use std::cmp::Ordering;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow::array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow::datatypes::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;

use crate::error::{one_line, Error, Result};

/// One row of `probes.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeRow {
    pub signal: &'static str,
    pub d: Option<f64>,
    pub t: f64,
    pub value: f64,
}

fn cmp_opt(a: Option<f64>, b: Option<f64>) -> Ordering {
    match (a, b) {
        (None, None) => Ordering::Equal,
        (None, Some(_)) => Ordering::Less,
        (Some(_), None) => Ordering::Greater,
        (Some(x), Some(y)) => x.total_cmp(&y),
    }
}

/// Sorts rows by signal, `d` (null first), `t`.
pub fn sort_rows(rows: &mut [ProbeRow]) {
    rows.sort_by(|a, b| {
        a.signal
            .cmp(b.signal)
            .then_with(|| cmp_opt(a.d, b.d))
            .then_with(|| a.t.total_cmp(&b.t))
    });
}

/// The Arrow schema of the table.
pub fn schema() -> Schema {
    Schema::new(vec![
        Field::new("signal", DataType::Utf8, false),
        Field::new("d", DataType::Float64, true),
        Field::new("t", DataType::Float64, false),
        Field::new("value", DataType::Float64, false),
    ])
}

/// The rows as one Arrow batch.
pub fn batch(rows: &[ProbeRow]) -> RecordBatch {
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(rows.iter().map(|r| r.signal))),
        Arc::new(Float64Array::from_iter(rows.iter().map(|r| r.d))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.t))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.value))),
    ];
    RecordBatch::try_new(Arc::new(schema()), columns).expect("probe columns match the schema")
}

/// Removes the temporary file unless it was renamed into place.
struct Staged {
    tmp: PathBuf,
    committed: bool,
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

fn write_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        message: one_line(e),
    }
}

/// Writes `rows` (in the given order) with `metadata` to `path`, atomically.
/// The parent directory is created if needed.
pub fn write_probes(path: &Path, rows: &[ProbeRow], metadata: &[(String, String)]) -> Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| write_error(path, "not a file name"))?
        .to_string_lossy()
        .into_owned();
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|e| write_error(&dir, e))?;
    let mut staged = Staged {
        tmp: dir.join(format!(".{name}.tmp")),
        committed: false,
    };
    let file = File::create(&staged.tmp).map_err(|e| write_error(&staged.tmp, e))?;
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
                .collect(),
        ))
        .build();
    let batch = batch(rows);
    let mut writer =
        ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(|e| write_error(&staged.tmp, e))?;
    writer.write(&batch).map_err(|e| write_error(&staged.tmp, e))?;
    let file = writer.into_inner().map_err(|e| write_error(&staged.tmp, e))?;
    file.sync_all().map_err(|e| write_error(&staged.tmp, e))?;
    drop(file);
    std::fs::rename(&staged.tmp, path).map_err(|e| write_error(path, e))?;
    staged.committed = true;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

    fn row(signal: &'static str, d: Option<f64>, t: f64) -> ProbeRow {
        ProbeRow { signal, d, t, value: t }
    }

    #[test]
    fn sorts_by_signal_then_null_d_then_t() {
        let mut rows = vec![
            row("p", Some(0.2), 1.0),
            row("p", Some(0.07), 2.0),
            row("eta_up", None, 2.0),
            row("p", Some(0.07), 1.0),
            row("eta_up", None, 1.0),
        ];
        sort_rows(&mut rows);
        let got: Vec<_> = rows.iter().map(|r| (r.signal, r.d, r.t)).collect();
        assert_eq!(
            got,
            [
                ("eta_up", None, 1.0),
                ("eta_up", None, 2.0),
                ("p", Some(0.07), 1.0),
                ("p", Some(0.07), 2.0),
                ("p", Some(0.2), 1.0),
            ]
        );
    }

    #[test]
    fn writes_atomically_and_keeps_old_output_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("sub").join("probes.parquet");
        write_probes(&out, &[row("toe_x", None, 1.0)], &[("k".into(), "v".into())]).unwrap();
        let b = ParquetRecordBatchReaderBuilder::try_new(File::open(&out).unwrap()).unwrap();
        let kv = b.metadata().file_metadata().key_value_metadata().unwrap();
        assert!(kv.iter().any(|e| e.key == "k" && e.value.as_deref() == Some("v")));
        assert_eq!(b.schema().fields().len(), 4);
        let before = std::fs::read(&out).unwrap();
        // A directory where the temporary should go makes the write fail.
        std::fs::create_dir(out.with_file_name(".probes.parquet.tmp")).unwrap();
        let err = write_probes(&out, &[], &[]).unwrap_err();
        assert!(err.to_string().contains(".probes.parquet.tmp"), "{err}");
        assert_eq!(std::fs::read(&out).unwrap(), before);
    }
}
