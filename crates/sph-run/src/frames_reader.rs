//! Read `frames.parquet` back, frame by frame (used by the validation
//! metrics; the analysis crates have their own readers).

use std::fs::File;
use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use arrow::array::{Array, Float64Array, UInt32Array};
use arrow::record_batch::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

/// One frame: the fluid particles at time `t`, sorted by id.
#[derive(Debug, Clone, Default)]
pub struct Frame {
    /// Time [s].
    pub t: f64,
    /// Ids.
    pub id: Vec<u32>,
    /// Positions [m].
    pub x: Vec<f64>,
    /// Positions [m].
    pub y: Vec<f64>,
    /// Velocities [m/s].
    pub u: Vec<f64>,
    /// Velocities [m/s].
    pub v: Vec<f64>,
    /// Pressure [Pa].
    pub p: Vec<f64>,
    /// Density [kg/m^3].
    pub rho: Vec<f64>,
}

fn f64_column<'a>(batch: &'a RecordBatch, name: &str, file: &Path) -> Result<&'a Float64Array> {
    batch
        .column_by_name(name)
        .ok_or_else(|| anyhow!("{}: missing column `{name}`", file.display()))?
        .as_any()
        .downcast_ref::<Float64Array>()
        .ok_or_else(|| anyhow!("{}: column `{name}` is not Float64", file.display()))
}

/// Read every frame of `path`.
pub fn read_frames(path: &Path) -> Result<Vec<Frame>> {
    let file = File::open(path).with_context(|| format!("{}: cannot open", path.display()))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .with_context(|| format!("{}: not a readable Parquet file", path.display()))?
        .with_batch_size(1 << 16)
        .build()?;
    let mut frames: Vec<Frame> = Vec::new();
    for batch in reader {
        let batch = batch.with_context(|| format!("{}: truncated or corrupt", path.display()))?;
        let t = f64_column(&batch, "t", path)?;
        let id = batch
            .column_by_name("id")
            .ok_or_else(|| anyhow!("{}: missing column `id`", path.display()))?
            .as_any()
            .downcast_ref::<UInt32Array>()
            .ok_or_else(|| anyhow!("{}: column `id` is not UInt32", path.display()))?;
        let cols: Vec<&Float64Array> = ["x", "y", "u", "v", "p", "rho"]
            .iter()
            .map(|n| f64_column(&batch, n, path))
            .collect::<Result<_>>()?;
        for r in 0..batch.num_rows() {
            let tr = t.value(r);
            if frames.last().is_none_or(|f| f.t != tr) {
                if frames.last().is_some_and(|f| f.t > tr) {
                    bail!("{}: frames not sorted by t", path.display());
                }
                frames.push(Frame {
                    t: tr,
                    ..Frame::default()
                });
            }
            let f = frames.last_mut().expect("pushed");
            f.id.push(id.value(r));
            f.x.push(cols[0].value(r));
            f.y.push(cols[1].value(r));
            f.u.push(cols[2].value(r));
            f.v.push(cols[3].value(r));
            f.p.push(cols[4].value(r));
            f.rho.push(cols[5].value(r));
        }
    }
    Ok(frames)
}
