//! `frames.parquet`: one row per fluid particle per frame, sorted by `t`
//! then `id` (DESIGN.md file contract). Written to a temporary name and
//! renamed when the run ends, so a reader never sees a half-written file.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Result;
use arrow::array::{ArrayRef, Float64Array, UInt32Array};
use arrow::datatypes::{DataType, Field, Schema};
use arrow::record_batch::RecordBatch;
use sph_core::{Kind, Simulation};

pub use crate::parted::parts_dir;
use crate::parted::{units_metadata, PartedWriter};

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

/// Streaming writer of `frames.parquet` (one row group per frame, in
/// parts: see [`PartedWriter`]).
pub struct FrameWriter {
    out: PartedWriter,
    order: Vec<u32>,
    vort: Vec<f64>,
    turbulence: TurbulenceColumns,
    frames: usize,
}

impl FrameWriter {
    /// Open `path` with key-value `metadata`, keeping the first `keep_parts`
    /// complete parts of an earlier run (0: start afresh) and `frames` as
    /// the count of frames they hold.
    pub fn create(
        path: &Path,
        mut metadata: Vec<(String, String)>,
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
        metadata.push(units_metadata(&all));
        Ok(Self {
            out: PartedWriter::create(path, Arc::new(Schema::new(fields)), metadata, keep_parts)?,
            order: Vec::new(),
            vort: Vec::new(),
            turbulence,
            frames,
        })
    }

    /// Close the current part and open the next; returns the number of
    /// complete parts (for the checkpoint).
    pub fn checkpoint(&mut self) -> Result<u32> {
        self.out.checkpoint()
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
        let batch = RecordBatch::try_new(self.out.schema().clone(), columns)?;
        self.out.write(&batch)?;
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
        self.out.snapshot()
    }

    /// Close the last part, merge all parts into `frames.parquet` and
    /// remove them.
    pub fn finish(self) -> Result<PathBuf> {
        self.out.finish()
    }
}
