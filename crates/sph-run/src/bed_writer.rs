//! `bed.parquet`: the time-averaged bed probes of a channel run, one row per
//! station per frame, sorted by `t` then `x`.
//!
//! | column | unit | meaning |
//! |---|---|---|
//! | `t` | s | frame time: the end of the averaging interval |
//! | `x` | m | station |
//! | `p` | Pa | bed pressure averaged over the interval (null: dry) |
//! | `u`, `v` | m/s | velocity 0.01 m above the bed, averaged (null: dry) |
//! | `wet` | - | fraction of the interval the velocity probe was wet |
//!
//! Each value is the mean over every step of the interval (t - interval, t]
//! of the Shepard-interpolated instantaneous value (sph-core
//! `point_probes`); the frame at t = 0 holds the instantaneous values.
//! The heights are those of `scenes::bed_probes`. Written in parts like
//! `frames.parquet`, so a resumed run continues it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Result;
use arrow::array::{ArrayRef, Float64Array};
use arrow::datatypes::{DataType, Field, Schema};
use arrow::record_batch::RecordBatch;
use sph_core::{ProbeReading, Simulation};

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

/// Streaming writer of `bed.parquet`.
pub struct BedWriter {
    out: PartedWriter,
    stations: Vec<f64>,
    readings: Vec<Option<ProbeReading>>,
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
            readings: Vec::new(),
        })
    }

    /// Append the readings of `sim` averaged since the last frame.
    pub fn write_frame(&mut self, sim: &mut Simulation) -> Result<()> {
        sim.take_probe_readings(&mut self.readings);
        debug_assert_eq!(self.readings.len(), 2 * self.stations.len());
        let n = self.stations.len();
        let pressure = |k: usize| self.readings[2 * k].map(|r| r.p);
        let velocity = |k: usize| self.readings[2 * k + 1];
        let columns: Vec<ArrayRef> = vec![
            Arc::new(Float64Array::from(vec![sim.time(); n])),
            Arc::new(Float64Array::from(self.stations.clone())),
            Arc::new(Float64Array::from_iter((0..n).map(pressure))),
            Arc::new(Float64Array::from_iter((0..n).map(|k| velocity(k).map(|r| r.vel.x)))),
            Arc::new(Float64Array::from_iter((0..n).map(|k| velocity(k).map(|r| r.vel.y)))),
            Arc::new(Float64Array::from_iter_values(
                (0..n).map(|k| velocity(k).map_or(0.0, |r| r.wet)),
            )),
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
