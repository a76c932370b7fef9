//! `bed.parquet`: the time-averaged bed probes of a channel run, one row per
//! station per bed interval (`output.bed_interval`, 0.02 s by default: each
//! frame interval split into equal parts no longer than that), sorted by
//! `t` then `x`.
//!
//! | column | unit | meaning |
//! |---|---|---|
//! | `t` | s | the end of the averaging interval |
//! | `x` | m | station |
//! | `p` | Pa | bed pressure averaged over the interval (null: dry) |
//! | `u`, `v` | m/s | velocity 0.01 m above the bed, averaged (null: dry) |
//! | `wet` | - | fraction of the interval the velocity probe was wet |
//!
//! Each value is the mean over every step of the interval (t - interval, t]
//! of the Shepard-interpolated instantaneous value (sph-core
//! `point_probes`); the row at t = 0 holds the instantaneous values.
//!
//! Why 50 Hz and not the frame rate: the mean over an interval T is a
//! box-car filter, |sin(pi f T) / (pi f T)|, which lets 30 % of a 7.5 Hz
//! wave through at T = 0.1 s; sampled at 10 Hz, that wave folds onto
//! 2.5 Hz, inside the band of the jump's oscillation. The 2 m channel
//! between its open ends rings at about c0 / 2L = 7.5 Hz (session-5 T1:
//! bed-pressure peaks at 2-5 Hz with 10 Hz rows). At 50 Hz the 7.5 Hz
//! wave is resolved where it is, and the 40-50 Hz depth mode keeps
//! about 10 % of its amplitude.
//! The heights are those of `scenes::bed_probes`. Written in parts like
//! `frames.parquet`, so a resumed run continues it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Result;
use arrow::array::{ArrayRef, Float64Array};
use arrow::datatypes::{DataType, Field, Schema};
use arrow::record_batch::RecordBatch;
use sph_core::{ProbeReading, ProbeRows, Simulation};

use crate::parted::{units_metadata, PartedWriter};

/// Columns of `bed.parquet` with their units.
pub const COLUMNS: [(&str, &str); 6] = [
    ("t", "s"),
    ("x", "m"),
    ("p", "Pa"),
    ("u", "m/s"),
    ("v", "m/s"),
    ("wet", "-"),
];

/// One column's value from a row's readings and a station index.
type Column = dyn Fn(&[Option<ProbeReading>], usize) -> Option<f64>;

/// Streaming writer of `bed.parquet`.
pub struct BedWriter {
    out: PartedWriter,
    stations: Vec<f64>,
    rows: ProbeRows,
}

impl BedWriter {
    /// Open `path` for `stations` (two probes each in the scene, pressure
    /// first), keeping `keep_parts` parts of an earlier run.
    pub fn create(path: &Path, mut metadata: Vec<(String, String)>, stations: &[f64], keep_parts: u32) -> Result<Self> {
        let fields: Vec<Field> = COLUMNS
            .iter()
            .map(|(name, _)| Field::new(*name, DataType::Float64, matches!(*name, "p" | "u" | "v")))
            .collect();
        metadata.push(units_metadata(&COLUMNS));
        metadata.push((
            "bed_probes".to_string(),
            format!(
                "mean over the steps of each frame interval; p: Shepard average {} spacing above the bed of p_j + rho_j g (y_j - bed); u, v: Shepard averages {} m above the bed",
                crate::scenes::bed_probes::PRESSURE_HEIGHT_SPACINGS,
                crate::scenes::bed_probes::VELOCITY_HEIGHT
            ),
        ));
        Ok(Self {
            out: PartedWriter::create(path, Arc::new(Schema::new(fields)), metadata, keep_parts)?,
            stations: stations.to_vec(),
            rows: ProbeRows::default(),
        })
    }

    /// Append the rows `sim` completed since the last frame (one batch).
    pub fn write_frame(&mut self, sim: &mut Simulation) -> Result<()> {
        sim.take_probe_rows(&mut self.rows);
        let n = self.stations.len();
        let rows = &self.rows;
        debug_assert_eq!(rows.readings.len(), 2 * n * rows.times.len());
        let each = |f: &Column| -> ArrayRef {
            Arc::new(Float64Array::from_iter(
                rows.iter().flat_map(|(_, r)| (0..n).map(move |k| f(r, k))),
            ))
        };
        let columns: Vec<ArrayRef> = vec![
            Arc::new(Float64Array::from_iter_values(
                rows.times.iter().flat_map(|t| std::iter::repeat_n(*t, n)),
            )),
            Arc::new(Float64Array::from_iter_values(
                rows.times.iter().flat_map(|_| self.stations.iter().copied()),
            )),
            each(&|r, k| r[2 * k].map(|q| q.p)),
            each(&|r, k| r[2 * k + 1].map(|q| q.vel.x)),
            each(&|r, k| r[2 * k + 1].map(|q| q.vel.y)),
            each(&|r, k| Some(r[2 * k + 1].map_or(0.0, |q| q.wet))),
        ];
        let batch = RecordBatch::try_new(self.out.schema().clone(), columns)?;
        self.out.write(&batch)
    }

    /// See [`PartedWriter::checkpoint`].
    pub fn checkpoint(&mut self) -> Result<u32> {
        self.out.checkpoint()
    }

    /// See [`PartedWriter::snapshot`].
    pub fn snapshot(&mut self) -> Result<PathBuf> {
        self.out.snapshot()
    }

    /// See [`PartedWriter::finish`].
    pub fn finish(self) -> Result<PathBuf> {
        self.out.finish()
    }
}
