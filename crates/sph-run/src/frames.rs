//! `frames.parquet`: one row per fluid particle per frame, sorted by `t`
//! then `id` (DESIGN.md file contract). Written to a temporary name and
//! renamed when the run ends, so a reader never sees a half-written file.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow::array::{ArrayRef, Float64Array, UInt32Array};
use arrow::datatypes::{DataType, Field, Schema};
use arrow::record_batch::RecordBatch;
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;
use sph_core::{Kind, Simulation};

/// Turbulence columns, written only when the case's model has them.
pub const TURBULENCE_COLUMNS: [(&str, &str); 3] = [("k", "m^2/s^2"), ("eps", "m^2/s^3"), ("nu_t", "m^2/s")];

/// Which turbulence columns a run writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TurbulenceColumns {
    /// `nu_t`.
    pub nu_t: bool,
    /// `k` and `eps`.
    pub k_eps: bool,
}

/// Columns of every frames file, in order, with their units.
pub const COLUMNS: [(&str, &str); 9] = [
    ("t", "s"),
    ("id", "-"),
    ("x", "m"),
    ("y", "m"),
    ("u", "m/s"),
    ("v", "m/s"),
    ("p", "Pa"),
    ("rho", "kg/m^3"),
    ("vort", "1/s"),
];

/// Streaming writer of `frames.parquet`.
///
/// Frames go, one row group each, into numbered part files in
/// `DIR/.frames.parts/`; a checkpoint closes the current part (it is then a
/// complete Parquet file) and opens the next, so a resumed run keeps every
/// frame up to its checkpoint. [`FrameWriter::finish`] merges the parts,
/// row group by row group, into `frames.parquet` (through a temporary name)
/// and removes them: the result does not depend on where the run was
/// checkpointed or stopped.
pub struct FrameWriter {
    writer: Option<ArrowWriter<File>>,
    schema: Arc<Schema>,
    props: WriterProperties,
    parts_dir: PathBuf,
    parts: u32,
    path: PathBuf,
    order: Vec<u32>,
    vort: Vec<f64>,
    turbulence: TurbulenceColumns,
    frames: usize,
}

/// Directory of the frame parts of a run writing `path`.
pub fn parts_dir(path: &Path) -> PathBuf {
    path.with_file_name(".frames.parts")
}

fn part_path(dir: &Path, k: u32) -> PathBuf {
    dir.join(format!("part-{k:05}.parquet"))
}

impl FrameWriter {
    /// Open `path` with key-value `metadata`, keeping the first `keep_parts`
    /// complete parts of an earlier run (0: start afresh) and `frames` as
    /// the count of frames they hold.
    pub fn create(
        path: &Path,
        metadata: Vec<(String, String)>,
        turbulence: TurbulenceColumns,
        keep_parts: u32,
        frames: usize,
    ) -> Result<Self> {
        let extra = TURBULENCE_COLUMNS.iter().filter(|(n, _)| match *n {
            "nu_t" => turbulence.nu_t,
            _ => turbulence.k_eps,
        });
        let all: Vec<(&str, &str)> = COLUMNS.iter().chain(extra).copied().collect();
        let fields: Vec<Field> = all
            .iter()
            .map(|(name, _)| {
                let ty = if *name == "id" {
                    DataType::UInt32
                } else {
                    DataType::Float64
                };
                Field::new(*name, ty, false)
            })
            .collect();
        let schema = Arc::new(Schema::new(fields));
        let mut kv: Vec<KeyValue> = metadata.into_iter().map(|(k, v)| KeyValue::new(k, v)).collect();
        let units: Vec<String> = all.iter().map(|(n, u)| format!("\"{n}\":\"{u}\"")).collect();
        kv.push(KeyValue::new("units".to_string(), format!("{{{}}}", units.join(","))));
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
            order: Vec::new(),
            vort: Vec::new(),
            turbulence,
            frames,
        };
        w.open_part()?;
        Ok(w)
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

    /// Append the fluid particles of `sim` (buffer particles left out) as one frame.
    pub fn write_frame(&mut self, sim: &Simulation) -> Result<()> {
        let p = sim.particles();
        sim.vorticity(&mut self.vort);
        self.order.clear();
        self.order
            .extend((0..p.n_real as u32).filter(|&i| p.kind[i as usize] == Kind::Fluid));
        let n = self.order.len();
        self.order.sort_unstable_by_key(|&i| p.id[i as usize]);
        let t = sim.time();
        let col = |f: &dyn Fn(usize) -> f64| -> ArrayRef {
            Arc::new(Float64Array::from_iter_values(
                self.order.iter().map(|&i| f(i as usize)),
            ))
        };
        let columns: Vec<ArrayRef> = vec![
            Arc::new(Float64Array::from(vec![t; n])),
            Arc::new(UInt32Array::from_iter_values(
                self.order.iter().map(|&i| p.id[i as usize]),
            )),
            col(&|i| p.pos[i].x),
            col(&|i| p.pos[i].y),
            col(&|i| p.vel[i].x),
            col(&|i| p.vel[i].y),
            col(&|i| p.p[i]),
            col(&|i| p.rho[i]),
            col(&|i| self.vort[i]),
        ];
        let mut columns = columns;
        if self.turbulence.k_eps {
            columns.push(col(&|i| p.k[i]));
            columns.push(col(&|i| p.eps[i]));
        }
        if self.turbulence.nu_t {
            columns.push(col(&|i| p.nu_t[i]));
        }
        let batch = RecordBatch::try_new(self.schema.clone(), columns)?;
        let w = self.writer.as_mut().expect("an open part");
        w.write(&batch)?;
        w.flush()?;
        self.frames += 1;
        Ok(())
    }

    /// Frames written so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Merge the complete parts into `frames.parquet` (atomically), keeping
    /// the parts (an interrupted run that will be resumed).
    pub fn snapshot(&mut self) -> Result<PathBuf> {
        self.checkpoint()?;
        self.merge()
    }

    /// Close the last part, merge all parts into `frames.parquet` and
    /// remove them.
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
