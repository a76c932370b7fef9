//! A Parquet file written in parts, so that a run can be checkpointed and
//! resumed without losing or rewriting what it has written.
//!
//! Batches go into numbered part files in `DIR/.NAME.parts/` (for
//! `DIR/NAME.parquet`); a checkpoint closes the current part (it is then a
//! complete Parquet file) and opens the next. [`PartedWriter::finish`]
//! merges the parts, row group by row group, into the file (through a
//! temporary name, so a reader never sees a half-written file) and removes
//! them: the result does not depend on where the run was checkpointed or
//! stopped.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow::datatypes::Schema;
use arrow::record_batch::RecordBatch;
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;

/// Directory of the parts of `path` (`.frames.parts` for `frames.parquet`).
pub fn parts_dir(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{stem}.parts"))
}

/// Part `k` of the parts in `dir` (complete once it has this name).
pub fn part_path(dir: &Path, k: u32) -> PathBuf {
    dir.join(format!("part-{k:05}.parquet"))
}

/// Streaming writer of one Parquet file in parts.
pub struct PartedWriter {
    writer: Option<ArrowWriter<File>>,
    schema: Arc<Schema>,
    props: WriterProperties,
    parts_dir: PathBuf,
    parts: u32,
    path: PathBuf,
}

impl PartedWriter {
    /// Open `path` with `schema` and key-value `metadata`, keeping the first
    /// `keep_parts` complete parts of an earlier run (0: start afresh).
    pub fn create(path: &Path, schema: Arc<Schema>, metadata: Vec<(String, String)>, keep_parts: u32) -> Result<Self> {
        let kv: Vec<KeyValue> = metadata.into_iter().map(|(k, v)| KeyValue::new(k, v)).collect();
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            .set_key_value_metadata(Some(kv))
            .build();
        let parts_dir = parts_dir(path);
        if keep_parts == 0 && parts_dir.exists() {
            std::fs::remove_dir_all(&parts_dir).with_context(|| format!("{}: cannot clear", parts_dir.display()))?;
        }
        std::fs::create_dir_all(&parts_dir).with_context(|| format!("{}: cannot create", parts_dir.display()))?;
        // Parts past the checkpoint (and any half-written one) are dropped.
        for entry in std::fs::read_dir(&parts_dir)? {
            let entry = entry?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let index = name
                .strip_prefix("part-")
                .and_then(|n| n.strip_suffix(".parquet"))
                .and_then(|n| n.parse::<u32>().ok());
            if index.is_none_or(|k| k >= keep_parts) {
                std::fs::remove_file(entry.path())?;
            }
        }
        for k in 0..keep_parts {
            if !part_path(&parts_dir, k).exists() {
                anyhow::bail!("{}: missing; cannot resume", part_path(&parts_dir, k).display());
            }
        }
        let mut w = Self {
            writer: None,
            schema,
            props,
            parts_dir,
            parts: keep_parts,
            path: path.to_path_buf(),
        };
        w.open_part()?;
        Ok(w)
    }

    /// The schema batches must have.
    pub fn schema(&self) -> &Arc<Schema> {
        &self.schema
    }

    /// Append `batch` as one row group.
    pub fn write(&mut self, batch: &RecordBatch) -> Result<()> {
        let w = self.writer.as_mut().expect("an open part");
        w.write(batch)?;
        w.flush()?;
        Ok(())
    }

    fn open_part(&mut self) -> Result<()> {
        let tmp = part_path(&self.parts_dir, self.parts).with_extension("partial");
        let file = File::create(&tmp).with_context(|| format!("{}: cannot create", tmp.display()))?;
        self.writer = Some(ArrowWriter::try_new(
            file,
            self.schema.clone(),
            Some(self.props.clone()),
        )?);
        Ok(())
    }

    fn close_part(&mut self) -> Result<()> {
        if let Some(w) = self.writer.take() {
            w.close()?;
            let tmp = part_path(&self.parts_dir, self.parts).with_extension("partial");
            std::fs::rename(&tmp, part_path(&self.parts_dir, self.parts))?;
            self.parts += 1;
        }
        Ok(())
    }

    /// Close the current part and open the next; returns the number of
    /// complete parts (for the checkpoint).
    pub fn checkpoint(&mut self) -> Result<u32> {
        self.close_part()?;
        self.open_part()?;
        Ok(self.parts)
    }

    /// Merge the complete parts into the file (atomically), keeping the
    /// parts (an interrupted run that will be resumed).
    pub fn snapshot(&mut self) -> Result<PathBuf> {
        self.checkpoint()?;
        self.merge()
    }

    /// Close the last part, merge all parts into the file and remove them.
    pub fn finish(mut self) -> Result<PathBuf> {
        self.close_part()?;
        let path = self.merge()?;
        std::fs::remove_dir_all(&self.parts_dir)
            .with_context(|| format!("{}: cannot remove", self.parts_dir.display()))?;
        Ok(path)
    }

    fn merge(&self) -> Result<PathBuf> {
        use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
        let tmp = self.path.with_file_name(format!(
            ".{}.partial",
            self.path.file_name().map(|n| n.to_string_lossy()).unwrap_or_default()
        ));
        let file = File::create(&tmp).with_context(|| format!("{}: cannot create", tmp.display()))?;
        let mut out = ArrowWriter::try_new(file, self.schema.clone(), Some(self.props.clone()))?;
        for k in 0..self.parts {
            let part = part_path(&self.parts_dir, k);
            let open = || File::open(&part).with_context(|| format!("{}: cannot open", part.display()));
            let groups = ParquetRecordBatchReaderBuilder::try_new(open()?)?
                .metadata()
                .num_row_groups();
            for g in 0..groups {
                let builder = ParquetRecordBatchReaderBuilder::try_new(open()?)?;
                let rows = builder.metadata().row_group(g).num_rows().max(1) as usize;
                for batch in builder.with_row_groups(vec![g]).with_batch_size(rows).build()? {
                    let batch = RecordBatch::try_new(self.schema.clone(), batch?.columns().to_vec())?;
                    out.write(&batch)?;
                }
                out.flush()?;
            }
        }
        out.close()?;
        std::fs::rename(&tmp, &self.path)
            .with_context(|| format!("{}: cannot move into place", self.path.display()))?;
        Ok(self.path.clone())
    }
}

/// The `units` metadata entry: a JSON object of column name to unit.
pub fn units_metadata(columns: &[(&str, &str)]) -> (String, String) {
    let units: Vec<String> = columns.iter().map(|(n, u)| format!("\"{n}\":\"{u}\"")).collect();
    ("units".to_string(), format!("{{{}}}", units.join(",")))
}
