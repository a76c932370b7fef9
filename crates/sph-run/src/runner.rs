//! Run a case: build the scene, advance the solver frame by frame, write
//! `frames.parquet` (and VTK if asked), report progress, and write
//! `run.json` however the run ends.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use sph_core::{HotWorkers, Simulation, SphError};

use crate::bed_writer::BedWriter;
use crate::case::{Case, TurbulenceModel};
use crate::checkpoint::{digest, RunCheckpoint};
use crate::frames::{FrameWriter, TurbulenceColumns};
use crate::run_info::RunInfo;
use crate::run_lock::RunLock;
use crate::scenes::build_scene;
use crate::vtk::VtkSeries;

/// Options of one run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Worker threads (0: rayon's default).
    pub threads: usize,
    /// Also write VTK.
    pub vtk: bool,
    /// Show progress (bar on a terminal, log lines otherwise).
    pub progress: bool,
    /// The case text as run, for the Parquet metadata.
    pub case_text: String,
    /// Carry on from `out/checkpoint.bin` if there is one.
    pub resume: bool,
    /// Start from another run's checkpoint (a branch, see [`crate::branch`])
    /// unless `resume` finds one of this run's own.
    pub start_from: Option<PathBuf>,
    /// At the end of a finished run, keep its last state as
    /// `out/final_state.bin`, for branches (`start_from`).
    pub keep_final_state: bool,
    /// Wall time between checkpoints (None: none, except on a signal).
    pub checkpoint_every: Option<Duration>,
    /// Set (by a signal handler) to stop at the next frame with a checkpoint.
    pub interrupt: Option<Arc<AtomicBool>>,
}

impl RunOptions {
    /// Options with defaults: all cores, no VTK, no progress, no resume,
    /// a checkpoint every five minutes.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            threads: 0,
            vtk: false,
            progress: false,
            case_text: String::new(),
            resume: false,
            start_from: None,
            keep_final_state: false,
            checkpoint_every: Some(Duration::from_secs(300)),
            interrupt: None,
        }
    }
}

/// How a run ended.
#[derive(Debug)]
pub enum RunOutcome {
    /// Reached `time.end`.
    Finished(RunInfo),
    /// The solver stopped with a diagnosis; files are closed and readable.
    Stopped(RunInfo, SphError),
    /// Stopped by a signal after writing a checkpoint (`--resume` carries on);
    /// frames.parquet holds the frames so far.
    Interrupted(RunInfo),
}

/// Git revision baked in at build time.
pub const GIT_REVISION: &str = env!("SPH_GIT_REVISION");

/// Digest of the files that decide what a run computes (the solver's and
/// the runner's sources, manifests, lock file, build flags; `build.rs`),
/// baked in at build time: two builds with the same digest step a case the
/// same way whatever their commits.
pub const SOLVER_SOURCE: &str = env!("SPH_SOLVER_SOURCE");

/// Run `case` with `opts`.
pub fn run_case(case: &Case, opts: &RunOptions) -> Result<RunOutcome> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(opts.threads).build()?;
    pool.install(|| run_in_pool(case, opts, pool.current_num_threads()))
}

fn run_in_pool(case: &Case, opts: &RunOptions, threads: usize) -> Result<RunOutcome> {
    let setup_start = Instant::now();
    let built = build_scene(case);
    let geometry = built.geometry.clone();
    let case_digest = digest(opts.case_text.as_bytes());
    // The folder's lock before its checkpoint is read: the run that wrote
    // it may still be writing (a new folder has no other writer yet).
    let held = opts.out.is_dir().then(|| RunLock::acquire(&opts.out)).transpose()?;
    let resumed = if opts.resume {
        RunCheckpoint::load(&opts.out)?
    } else {
        None
    };
    if let Some(c) = &resumed {
        if c.case_digest != case_digest {
            anyhow::bail!(
                "{}: the case differs from the one checkpointed there; run without --resume to start again",
                opts.out.join(crate::checkpoint::FILE).display()
            );
        }
        // Checkpoints of builds before the solver-source digest carry the
        // revision's digest instead.
        let same_build = [SOLVER_SOURCE, GIT_REVISION].map(|s| digest(s.as_bytes()));
        if !same_build.contains(&c.build_digest) {
            tracing::warn!(
                "{}: the checkpoint was written by a build of other solver sources than this one ({GIT_REVISION}, solver source {SOLVER_SOURCE}); the continued run mixes the two",
                opts.out.display()
            );
        }
        if opts.start_from.is_some() && opts.progress {
            eprintln!(
                "{}: resuming the checkpoint in {}; --start-from is for its start only",
                case.name,
                opts.out.display()
            );
        }
    } else if opts.resume && opts.progress && opts.start_from.is_none() {
        eprintln!(
            "{}: no checkpoint in {}; starting at t = 0",
            case.name,
            opts.out.display()
        );
    }
    let branched = match (&resumed, &opts.start_from) {
        (None, Some(src)) => Some(crate::branch::load_source(
            src,
            case,
            &serde_json::to_value(&geometry)?,
        )?),
        _ => None,
    };
    // Where the state comes from: this run's checkpoint, a branch's source
    // or (None) the case's initial state.
    let start = resumed.as_ref().or(branched.as_ref());
    // Checked: nothing is written before here (but the lock file of an
    // existing folder). A kept final state belongs to the run this one
    // replaces.
    std::fs::create_dir_all(&opts.out).with_context(|| format!("{}: cannot create", opts.out.display()))?;
    let _lock = match held {
        Some(lock) => lock,
        None => RunLock::acquire(&opts.out)?,
    };
    let _ = std::fs::remove_file(opts.out.join(crate::checkpoint::FINAL));
    // A run that starts afresh replaces the whole earlier run of the folder,
    // its ParaView series too (kept, it would sit beside the new frames).
    if resumed.is_none() {
        let _ = std::fs::remove_dir_all(opts.out.join("vtk"));
        let _ = std::fs::remove_file(opts.out.join("frames.pvd"));
    }
    let mut sim = match start {
        Some(c) => Simulation::resume(built.scene, &c.solver),
        None => Simulation::new(built.scene),
    }
    .map_err(|e| anyhow::anyhow!("{}: {e}", case.name))?;
    let mut metadata = vec![
        ("case".to_string(), opts.case_text.clone()),
        ("case_name".to_string(), case.name.clone()),
        ("sph_run_version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
        ("git_revision".to_string(), GIT_REVISION.to_string()),
        ("geometry".to_string(), serde_json::to_string(&geometry)?),
    ];
    let started_from = start.and_then(|c| c.started_from.clone());
    let this_first_frame = start.map_or(0, |c| c.first_frame as usize);
    if let Some(from) = &started_from {
        metadata.push(("started_from".to_string(), from.clone()));
    }
    let turbulence = TurbulenceColumns {
        nu_t: case.turbulence.model != TurbulenceModel::None,
        k_eps: case.turbulence.model == TurbulenceModel::KEpsilon,
    };
    // The next frame to write, the parts to keep and the frames they hold
    // (a branch writes from its own first frame, past 0, on).
    let (first_frame, keep_parts) = match (&resumed, &branched) {
        (Some(c), _) => (c.frame as usize + 1, c.parts),
        (None, Some(c)) => (c.first_frame as usize, 0),
        (None, None) => (0, 0),
    };
    let frames_on_disk = first_frame - this_first_frame;
    let mut frames = FrameWriter::create(
        &opts.out.join("frames.parquet"),
        metadata,
        turbulence,
        keep_parts,
        frames_on_disk,
    )?;
    let mut bed = if built.bed_stations.is_empty() {
        None
    } else {
        let mut metadata = vec![
            ("case_name".to_string(), case.name.clone()),
            ("git_revision".to_string(), GIT_REVISION.to_string()),
            ("geometry".to_string(), serde_json::to_string(&geometry)?),
        ];
        if let Some(from) = &started_from {
            metadata.push(("started_from".to_string(), from.clone()));
        }
        Some(BedWriter::create(
            &opts.out.join("bed.parquet"),
            metadata,
            &built.bed_stations,
            keep_parts,
        )?)
    };
    let mut vtk = if opts.vtk {
        Some(VtkSeries::new(
            &opts.out,
            this_first_frame..first_frame,
            case.output.interval,
            case.time.end,
        )?)
    } else {
        None
    };
    let setup_s = setup_start.elapsed().as_secs_f64();

    let n_frames = (case.time.end / case.output.interval + 1e-9).floor() as usize;
    let mut loop_time = Duration::from_secs_f64(resumed.as_ref().map_or(0.0, |c| c.loop_s));
    let loop_before = loop_time;
    let progress = Progress::new(opts.progress, &sim, case.time.end, &case.name);
    let mut output_time = Duration::from_secs_f64(resumed.as_ref().map_or(0.0, |c| c.output_s));
    let [mut particle_sum, mut image_sum, mut particle_steps] = resumed.as_ref().map_or([0.0; 3], |c| c.sums);
    let mut outflow_head = resumed.as_ref().map_or_else(Vec::new, |c| c.outflow_head.clone());
    let mut stop: Option<SphError> = None;
    let mut interrupted = false;
    let mut last_checkpoint = Instant::now();
    let mut checkpoint_written = resumed.is_some();
    // The state after frame `frame`, with `parts` complete frame parts on
    // disk, the loop and output wall times and the sums so far.
    let checkpoint_of =
        |sim: &Simulation, frame: usize, parts: u32, wall: [f64; 2], sums: [f64; 3], heads: &[(f64, f64)]| {
            RunCheckpoint {
                case_digest,
                build_digest: digest(SOLVER_SOURCE.as_bytes()),
                frame: frame as u64,
                first_frame: this_first_frame as u64,
                parts,
                loop_s: wall[0],
                output_s: wall[1],
                sums,
                outflow_head: heads.to_vec(),
                started_from: started_from.clone(),
                solver: sim.state(),
            }
        };
    for k in first_frame..=n_frames {
        let start = Instant::now();
        // Every frame starts a neighbour epoch (set-up has just started the
        // first): a checkpoint taken here holds all the state the run
        // carries on with.
        let result = if k > 0 {
            let target = (k as f64 * case.output.interval).min(case.time.end);
            // The other workers spin through the frame's steps, not its output.
            let _hot = HotWorkers::start(sim.n_fluid());
            sim.advance_to(target).and_then(|steps| sim.new_epoch().map(|_| steps))
        } else {
            Ok(0)
        };
        loop_time += start.elapsed();
        match result {
            Ok(steps) => particle_steps += steps as f64 * sim.n_fluid() as f64,
            Err(e) => {
                stop = Some(e);
                break;
            }
        }
        let start = Instant::now();
        frames.write_frame(&sim)?;
        if let Some(b) = bed.as_mut() {
            b.write_frame(&mut sim)?;
        }
        if let Some(v) = vtk.as_mut() {
            v.write_frame(&sim)?;
        }
        if let Some(head) = sim.outflow_head() {
            outflow_head.push((sim.time(), head));
        }
        particle_sum += sim.n_fluid() as f64;
        image_sum += sim.n_images() as f64;
        interrupted = opts.interrupt.as_ref().is_some_and(|f| f.load(Ordering::SeqCst));
        let due = opts.checkpoint_every.is_some_and(|d| last_checkpoint.elapsed() >= d);
        if k < n_frames && (interrupted || due) {
            let parts = frames.checkpoint()?;
            if let Some(b) = bed.as_mut() {
                b.checkpoint()?;
            }
            output_time += start.elapsed();
            let wall = [loop_time, output_time].map(|d| d.as_secs_f64());
            let sums = [particle_sum, image_sum, particle_steps];
            checkpoint_of(&sim, k, parts, wall, sums, &outflow_head).save(&opts.out)?;
            checkpoint_written = true;
            last_checkpoint = Instant::now();
            if interrupted {
                break;
            }
        } else {
            output_time += start.elapsed();
        }
        progress.update(&sim, loop_time - loop_before);
    }
    progress.finish();
    let n_written = frames.frames();
    let out_start = Instant::now();
    if interrupted {
        frames.snapshot()?;
        if let Some(b) = bed.as_mut() {
            b.snapshot()?;
        }
    } else {
        frames.finish()?;
        if let Some(b) = bed {
            b.finish()?;
        }
        if checkpoint_written {
            let _ = std::fs::remove_file(opts.out.join(crate::checkpoint::FILE));
            checkpoint_written = false;
        }
        if opts.keep_final_state && stop.is_none() {
            let wall = [loop_time, output_time].map(|d| d.as_secs_f64());
            let sums = [particle_sum, image_sum, particle_steps];
            checkpoint_of(&sim, n_frames, 0, wall, sums, &outflow_head)
                .save_as(&opts.out.join(crate::checkpoint::FINAL))?;
        }
    }
    if let Some(v) = vtk {
        v.finish(&opts.out)?;
    }
    output_time += out_start.elapsed();
    let stats = sim.stats();
    let info = RunInfo {
        case: case.name.clone(),
        kind: case.scene.kind().to_string(),
        spacing: case.particles.spacing,
        h: sim.scene().h,
        fluid_particles: particle_sum / n_written.max(1) as f64,
        image_particles: image_sum / n_written.max(1) as f64,
        steps: stats.steps,
        sim_time: sim.time(),
        wall_s: loop_time.as_secs_f64(),
        setup_s,
        output_s: output_time.as_secs_f64(),
        threads,
        dt_min: if stats.steps > 0 { stats.dt_min } else { 0.0 },
        dt_max: stats.dt_max,
        rebuilds: stats.rebuilds,
        wall_pushes: stats.wall_pushes,
        wall_contacts: stats.wall_contacts,
        spray_resets: stats.spray_resets,
        max_density_deviation: stats.max_density_deviation,
        phases: {
            sim.phase_times()
                .named()
                .iter()
                .map(|(n, v)| (n.to_string(), *v))
                .collect()
        },
        created: stats.created,
        removed: stats.removed,
        frames: n_written,
        finished: match &stop {
            None if interrupted => {
                serde_json::Value::String(format!("interrupted at t = {} s; carry on with --resume", sim.time()))
            }
            None => serde_json::Value::Bool(true),
            Some(e) => serde_json::Value::String(e.to_string()),
        },
        particle_steps_per_s: particle_steps / loop_time.as_secs_f64().max(1e-9),
        checkpoint: checkpoint_written.then(|| crate::checkpoint::FILE.to_string()),
        outflow_head,
        version: env!("CARGO_PKG_VERSION").to_string(),
        git_revision: GIT_REVISION.to_string(),
        solver_source: SOLVER_SOURCE.to_string(),
        cpu: crate::host::cpu_description(),
        started_from,
        geometry,
    };
    write_run_info(&opts.out, &info)?;
    Ok(match stop {
        None if interrupted => RunOutcome::Interrupted(info),
        None => RunOutcome::Finished(info),
        Some(e) => RunOutcome::Stopped(info, e),
    })
}

fn write_run_info(dir: &Path, info: &RunInfo) -> Result<()> {
    let text = serde_json::to_string_pretty(info)?;
    crate::atomic::write(&dir.join("run.json"), text.as_bytes())
}

/// A progress bar on a terminal, a log line every 10 s otherwise.
struct Progress {
    bar: Option<ProgressBar>,
    log: bool,
    start_time: f64,
    start_steps: u64,
    end: f64,
    started: Instant,
    last_log: std::cell::Cell<Instant>,
    /// The log's last line: steps, loop time, phase times, thread CPU.
    window: std::cell::RefCell<Window>,
    name: String,
}

/// What the log's last line saw, so the next one can report the interval
/// since (a process that slows down shows it there, not in the average).
struct Window {
    steps: u64,
    loop_time: Duration,
    phases: sph_core::PhaseTimes,
    cpu: std::collections::BTreeMap<u32, f64>,
}

impl Progress {
    fn new(enabled: bool, sim: &Simulation, end: f64, name: &str) -> Self {
        let tty = std::io::stderr().is_terminal();
        let bar = (enabled && tty).then(|| {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template("{prefix} [{bar:30}] {msg} ETA {eta}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            bar.set_prefix(name.to_string());
            bar
        });
        Self {
            bar,
            log: enabled && !tty,
            start_time: sim.time(),
            start_steps: sim.stats().steps,
            end,
            started: Instant::now(),
            last_log: std::cell::Cell::new(Instant::now()),
            window: std::cell::RefCell::new(Window {
                steps: sim.stats().steps,
                loop_time: Duration::ZERO,
                phases: sim.phase_times(),
                cpu: crate::thread_cpu::thread_cpu_seconds(),
            }),
            name: name.to_string(),
        }
    }

    /// `loop_time`: the step loop's wall time since this process started.
    fn update(&self, sim: &Simulation, loop_time: Duration) {
        let steps = sim.stats().steps - self.start_steps;
        let rate = steps as f64 / loop_time.as_secs_f64().max(1e-9);
        let msg = format!(
            "t = {:.3}/{:.3} s, {} particles, {:.0} steps/s",
            sim.time(),
            self.end,
            sim.n_fluid(),
            rate
        );
        if let Some(bar) = &self.bar {
            bar.set_position((1000.0 * sim.time() / self.end) as u64);
            bar.set_message(msg);
        } else if self.log && self.last_log.get().elapsed() >= Duration::from_secs(10) {
            self.last_log.set(Instant::now());
            let elapsed = self.started.elapsed().as_secs_f64();
            let done = (sim.time() - self.start_time).max(1e-12);
            let eta = elapsed * (self.end - sim.time()) / done;
            let recent = self.window.borrow_mut().advance(sim, loop_time);
            eprintln!("{}: {msg}, ETA {:.0} s; {recent}", self.name, eta);
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }
}

impl Window {
    /// The interval since the last reading, as text ("last 10 s: 140 steps/s,
    /// interactions 72 %, ..., thread CPU 9.9 + 9.7 s"), and start the next.
    fn advance(&mut self, sim: &Simulation, loop_time: Duration) -> String {
        let now = Window {
            steps: sim.stats().steps,
            loop_time,
            phases: sim.phase_times(),
            cpu: crate::thread_cpu::thread_cpu_seconds(),
        };
        let wall = (now.loop_time - self.loop_time).as_secs_f64().max(1e-9);
        let rate = (now.steps - self.steps) as f64 / wall;
        let mut text = format!("last {wall:.0} s: {rate:.0} steps/s");
        for ((name, t1), (_, t0)) in now.phases.named().iter().zip(self.phases.named()) {
            let share = 100.0 * (t1 - t0) / wall;
            if share >= 0.5 {
                text += &format!(", {name} {share:.0} %");
            }
        }
        let busy = crate::thread_cpu::busy_between(&self.cpu, &now.cpu, 0.05);
        if !busy.is_empty() {
            let parts: Vec<String> = busy.iter().map(|s| format!("{s:.1}")).collect();
            text += &format!(", thread CPU {} s", parts.join(" + "));
        }
        *self = now;
        text
    }
}
