//! Writing `spectra.parquet` and `stats.parquet`.
//!
//! Both are long tables (DESIGN.md, "File contracts"):
//! - `spectra.parquet`: `signal` utf8, `d` f64 nullable \[m\], `f` f64 \[Hz\],
//!   `amplitude` f64 [signal units, single-sided]; sorted by signal, `d`
//!   (null first), `f`.
//! - `stats.parquet`: `quantity` utf8, `signal` utf8, `d` f64 nullable,
//!   `value` f64; sorted by signal, `d` (null first), then quantity in the
//!   order of [`Quantity::ALL`]. Correlation rows carry the pair as signal
//!   (`"p,u"`, `"p,v"`, `"u,v"`), so they sort between `p` and `v`.
//!   Undefined values (no harmonic below Nyquist, a constant series) are NaN.
//!
//! Writing is all-or-nothing: each file is written to `DIR/.NAME.tmp`,
//! flushed and synced, and only when both are complete are they renamed
//! onto `DIR/NAME`. A failure removes the temporary files and leaves any
//! previous outputs untouched.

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
use crate::probes_io::cmp_opt_f64;

/// File name of the spectra table.
pub const SPECTRA_FILE: &str = "spectra.parquet";
/// File name of the statistics table.
pub const STATS_FILE: &str = "stats.parquet";

/// The quantities of `stats.parquet`, in their sort order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    PeakF,
    A1,
    A2OverA1,
    A3OverA1,
    Rpu,
    Rpv,
    Ruv,
    Mean,
    Rms,
}

impl Quantity {
    /// Every quantity, in sort order.
    pub const ALL: [Quantity; 9] = [
        Quantity::PeakF,
        Quantity::A1,
        Quantity::A2OverA1,
        Quantity::A3OverA1,
        Quantity::Rpu,
        Quantity::Rpv,
        Quantity::Ruv,
        Quantity::Mean,
        Quantity::Rms,
    ];

    /// The name written in the `quantity` column.
    pub fn as_str(self) -> &'static str {
        match self {
            Quantity::PeakF => "peak_f",
            Quantity::A1 => "A1",
            Quantity::A2OverA1 => "A2/A1",
            Quantity::A3OverA1 => "A3/A1",
            Quantity::Rpu => "r(p,u)",
            Quantity::Rpv => "r(p,v)",
            Quantity::Ruv => "r(u,v)",
            Quantity::Mean => "mean",
            Quantity::Rms => "rms",
        }
    }
}

/// One row of `spectra.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumRow {
    pub signal: String,
    pub d: Option<f64>,
    pub f: f64,
    pub amplitude: f64,
}

/// One row of `stats.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct StatRow {
    pub quantity: Quantity,
    pub signal: String,
    pub d: Option<f64>,
    pub value: f64,
}

/// Sorts spectrum rows by signal, `d` (null first), `f`.
pub fn sort_spectra(rows: &mut [SpectrumRow]) {
    rows.sort_by(|a, b| {
        a.signal
            .cmp(&b.signal)
            .then_with(|| cmp_opt_f64(a.d, b.d))
            .then_with(|| a.f.total_cmp(&b.f))
    });
}

/// Sorts stats rows by signal, `d` (null first), quantity.
pub fn sort_stats(rows: &mut [StatRow]) {
    rows.sort_by(|a, b| {
        a.signal
            .cmp(&b.signal)
            .then_with(|| cmp_opt_f64(a.d, b.d))
            .then_with(|| a.quantity.cmp(&b.quantity))
    });
}

/// Arrow batch of the spectra table.
pub fn spectra_batch(rows: &[SpectrumRow]) -> RecordBatch {
    let schema = Schema::new(vec![
        Field::new("signal", DataType::Utf8, false),
        Field::new("d", DataType::Float64, true),
        Field::new("f", DataType::Float64, false),
        Field::new("amplitude", DataType::Float64, false),
    ]);
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(rows.iter().map(|r| &r.signal))),
        Arc::new(Float64Array::from_iter(rows.iter().map(|r| r.d))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.f))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.amplitude))),
    ];
    RecordBatch::try_new(Arc::new(schema), columns).expect("spectra columns match schema")
}

/// Arrow batch of the stats table.
pub fn stats_batch(rows: &[StatRow]) -> RecordBatch {
    let schema = Schema::new(vec![
        Field::new("quantity", DataType::Utf8, false),
        Field::new("signal", DataType::Utf8, false),
        Field::new("d", DataType::Float64, true),
        Field::new("value", DataType::Float64, false),
    ]);
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(rows.iter().map(|r| r.quantity.as_str()))),
        Arc::new(StringArray::from_iter_values(rows.iter().map(|r| &r.signal))),
        Arc::new(Float64Array::from_iter(rows.iter().map(|r| r.d))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.value))),
    ];
    RecordBatch::try_new(Arc::new(schema), columns).expect("stats columns match schema")
}

/// A fully written temporary file waiting to be renamed into place; removed
/// on drop unless committed.
struct Staged {
    tmp: PathBuf,
    dest: PathBuf,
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

/// Writes `batch` to `dir/.name.tmp`, synced to disk.
fn stage(dir: &Path, name: &str, batch: &RecordBatch, metadata: &[(String, String)]) -> Result<Staged> {
    let staged = Staged {
        tmp: dir.join(format!(".{name}.tmp")),
        dest: dir.join(name),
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
    let mut writer =
        ArrowWriter::try_new(file, batch.schema(), Some(props)).map_err(|e| write_error(&staged.tmp, e))?;
    writer.write(batch).map_err(|e| write_error(&staged.tmp, e))?;
    let file = writer.into_inner().map_err(|e| write_error(&staged.tmp, e))?;
    file.sync_all().map_err(|e| write_error(&staged.tmp, e))?;
    Ok(staged)
}

/// Paths of the two outputs after a successful [`write_outputs`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputPaths {
    pub spectra: PathBuf,
    pub stats: PathBuf,
}

/// Writes both tables into `dir` (created if needed), all-or-nothing, each
/// with the same key-value metadata.
pub fn write_outputs(
    dir: &Path,
    spectra: &[SpectrumRow],
    stats: &[StatRow],
    metadata: &[(String, String)],
) -> Result<OutputPaths> {
    std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
    let mut staged = vec![
        stage(dir, SPECTRA_FILE, &spectra_batch(spectra), metadata)?,
        stage(dir, STATS_FILE, &stats_batch(stats), metadata)?,
    ];
    for s in &mut staged {
        std::fs::rename(&s.tmp, &s.dest).map_err(|e| write_error(&s.dest, e))?;
        s.committed = true;
    }
    Ok(OutputPaths {
        spectra: dir.join(SPECTRA_FILE),
        stats: dir.join(STATS_FILE),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats_sort_puts_pairs_between_signals_and_quantities_in_order() {
        let row = |q, s: &str, d| StatRow {
            quantity: q,
            signal: s.to_string(),
            d,
            value: 0.0,
        };
        let mut rows = vec![
            row(Quantity::Rms, "p", Some(0.1)),
            row(Quantity::Rpu, "p,u", Some(0.1)),
            row(Quantity::PeakF, "p", Some(0.1)),
            row(Quantity::PeakF, "p", None),
            row(Quantity::Mean, "eta_up", None),
            row(Quantity::PeakF, "p", Some(0.07)),
        ];
        sort_stats(&mut rows);
        let got: Vec<(String, &str, Option<f64>)> = rows
            .iter()
            .map(|r| (r.signal.clone(), r.quantity.as_str(), r.d))
            .collect();
        assert_eq!(
            got,
            [
                ("eta_up".to_string(), "mean", None),
                ("p".to_string(), "peak_f", None),
                ("p".to_string(), "peak_f", Some(0.07)),
                ("p".to_string(), "peak_f", Some(0.1)),
                ("p".to_string(), "rms", Some(0.1)),
                ("p,u".to_string(), "r(p,u)", Some(0.1)),
            ]
        );
    }

    #[test]
    fn failed_write_leaves_no_temporary_and_keeps_old_output() {
        let dir = tempfile::tempdir().unwrap();
        let old = dir.path().join(SPECTRA_FILE);
        std::fs::write(&old, b"old").unwrap();
        // A directory where the stats temporary should go makes its creation fail.
        std::fs::create_dir(dir.path().join(".stats.parquet.tmp")).unwrap();
        let err = write_outputs(dir.path(), &[], &[], &[]).unwrap_err();
        assert!(err.to_string().contains(".stats.parquet.tmp"), "{err}");
        assert_eq!(std::fs::read(&old).unwrap(), b"old");
        assert!(!dir.path().join(".spectra.parquet.tmp").exists());
        assert!(!dir.path().join(STATS_FILE).exists());
    }
}
