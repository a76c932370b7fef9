//! `run.json`: what was run, how long it took and how it ended, plus the
//! geometry the analysis stages need (DESIGN.md file contract).

use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use crate::scenes::Geometry;

/// The record of one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunInfo {
    /// Case name.
    pub case: String,
    /// Scene kind.
    pub kind: String,
    /// Initial particle spacing [m].
    pub spacing: f64,
    /// Smoothing length [m].
    pub h: f64,
    /// Fluid particles, mean over the frames.
    pub fluid_particles: f64,
    /// Image (ghost and periodic) particles, mean over the frames.
    pub image_particles: f64,
    /// Time steps taken (a branch, `started_from`: since its source's start).
    pub steps: u64,
    /// Simulated time reached [s].
    pub sim_time: f64,
    /// Wall time of the time-step loop alone [s].
    pub wall_s: f64,
    /// Wall time of set-up [s].
    pub setup_s: f64,
    /// Wall time spent writing output [s].
    pub output_s: f64,
    /// Worker threads.
    pub threads: usize,
    /// Smallest time step [s].
    pub dt_min: f64,
    /// Largest time step [s].
    pub dt_max: f64,
    /// Neighbour-list rebuilds.
    pub rebuilds: u64,
    /// Particles put back after reaching a wall (0 in a healthy run).
    pub wall_pushes: u64,
    /// Particles found on a wall (behind it by less than 1 % of a spacing) and put back.
    pub wall_contacts: u64,
    /// Density resets of spray particles (`numerics.spray_threshold`).
    pub spray_resets: u64,
    /// Largest |rho / rho0 - 1| of a fluid particle, checked every neighbour epoch [-].
    pub max_density_deviation: f64,
    /// Wall time per phase of the step loop [s]: neighbours, turbulence,
    /// interactions, smoothing, integration (see `sph_core::PhaseTimes`).
    pub phases: Vec<(String, f64)>,
    /// Particles created by the inflow layer.
    pub created: u64,
    /// Particles removed by the outflow buffer.
    pub removed: u64,
    /// Frames written.
    pub frames: usize,
    /// `true`, or why the run stopped early.
    pub finished: serde_json::Value,
    /// Particle-steps per second of the step loop.
    pub particle_steps_per_s: f64,
    /// The checkpoint file left in the run folder (an unfinished run), or none.
    pub checkpoint: Option<String>,
    /// Head of the outflow buffer at each frame, (t [s], head [m]); it
    /// moves only under a tailgate (`scene.tailgate`).
    pub outflow_head: Vec<(f64, f64)>,
    /// Crate version.
    pub version: String,
    /// Git revision of the build.
    pub git_revision: String,
    /// Digest of the build's solver sources (`runner::SOLVER_SOURCE`): runs
    /// with the same digest were stepped by the same solver.
    pub solver_source: String,
    /// The processor the run ran on (`host::cpu_description`): wall times
    /// from two CPUs are not comparable.
    pub cpu: String,
    /// The run this one branched from (`--start-from`) and when, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub started_from: Option<String>,
    /// Walls, periodic extents and bounds.
    pub geometry: Geometry,
}

/// The figures of a `run.json` that the stability report and `sph-validate
/// --rescore` read back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Simulated time reached [s].
    pub sim_time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Largest |rho/rho0 - 1| of a fluid particle [-].
    pub max_density_deviation: f64,
    /// Smallest and largest time step [s].
    pub dt_min: f64,
    /// Largest time step [s].
    pub dt_max: f64,
    /// Step-loop wall time [s].
    pub wall_s: f64,
    /// Fluid particles, mean over the frames.
    pub fluid_particles: f64,
    /// The run reached its end (`finished` is `true`, not a reason).
    pub finished: bool,
}

/// Read the summary from a `run.json`.
pub fn read_run_summary(path: &Path) -> Result<RunSummary> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not valid JSON", path.display()))?;
    let num = |key: &str| {
        v.get(key)
            .and_then(serde_json::Value::as_f64)
            .with_context(|| format!("{}: missing number `{key}`", path.display()))
    };
    Ok(RunSummary {
        sim_time: num("sim_time")?,
        steps: num("steps")? as u64,
        max_density_deviation: num("max_density_deviation")?,
        dt_min: num("dt_min")?,
        dt_max: num("dt_max")?,
        wall_s: num("wall_s")?,
        fluid_particles: num("fluid_particles")?,
        finished: v.get("finished") == Some(&serde_json::Value::Bool(true)),
    })
}
