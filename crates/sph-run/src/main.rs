//! `sph-run CASE.toml --out DIR [--set section.key=value ...] [--threads N] [--vtk] [--resume] [--start-from RUN]`

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use clap::Parser;
use sph_run::{load_case, run_case, RunOptions, RunOutcome};

/// Run one SPH case and write DIR/frames.parquet and DIR/run.json.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// Case file (TOML, SI units; keys in cases/README.md).
    case: PathBuf,
    /// Output directory.
    #[arg(long, short)]
    out: PathBuf,
    /// Override a case key, e.g. --set particles.spacing=0.005 (repeatable).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    set: Vec<String>,
    /// Worker threads (default: all cores). Give each its own core: below
    /// 8 000 particles the other workers spin between a step's loops
    /// instead of sleeping (`sph_core::HotWorkers`).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Also write one .vtu per frame and DIR/frames.pvd for ParaView.
    #[arg(long)]
    vtk: bool,
    /// No progress output.
    #[arg(long, short)]
    quiet: bool,
    /// Carry on from DIR/checkpoint.bin (start at t = 0 if there is none).
    #[arg(long)]
    resume: bool,
    /// Start from the checkpoint of another run, RUN/checkpoint.bin, or the
    /// last state of a finished one, RUN/final_state.bin (a branch): its
    /// particles, open-boundary state and time, this case's numerics. The
    /// geometry and [particles] must be the same. With --resume, a
    /// checkpoint of this run's own comes first.
    #[arg(long, value_name = "RUN")]
    start_from: Option<PathBuf>,
    /// At the end, keep the last state as DIR/final_state.bin, so that
    /// branches can start from a finished run (--start-from DIR).
    #[arg(long)]
    keep_final_state: bool,
    /// Wall-clock minutes between checkpoints (0: only on Ctrl-C/SIGTERM).
    #[arg(long, default_value_t = 5.0, value_name = "MINUTES")]
    checkpoint_every: f64,
    /// Print the wall time of each phase of the step loop at the end
    /// (always recorded in run.json as `phases`).
    #[arg(long)]
    profile: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    // Warnings (a Mach number above 0.1, a resume across builds) on stderr;
    // RUST_LOG overrides the level.
    tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .with_target(false)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .without_time()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "warn".into()))
        .init();
    let case = match load_case(&args.case, &args.set) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let case_text = toml::to_string(&case).unwrap_or_default();
    if !(args.checkpoint_every >= 0.0 && args.checkpoint_every.is_finite()) {
        eprintln!(
            "error: --checkpoint-every {}: must be a non-negative number of minutes",
            args.checkpoint_every
        );
        return ExitCode::from(2);
    }
    // Ctrl-C or SIGTERM: finish the frame, write a checkpoint, stop.
    let interrupt = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupt.clone();
        if let Err(e) = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst)) {
            eprintln!("warning: no signal handler ({e}); Ctrl-C will not checkpoint");
        }
    }
    let opts = RunOptions {
        out: args.out.clone(),
        threads: args.threads,
        vtk: args.vtk,
        progress: !args.quiet,
        case_text,
        resume: args.resume,
        start_from: args.start_from.clone(),
        keep_final_state: args.keep_final_state,
        checkpoint_every: (args.checkpoint_every > 0.0).then(|| Duration::from_secs_f64(60.0 * args.checkpoint_every)),
        interrupt: Some(interrupt),
    };
    let outcome = run_case(&case, &opts);
    if args.profile {
        if let Ok(RunOutcome::Finished(info) | RunOutcome::Stopped(info, _) | RunOutcome::Interrupted(info)) = &outcome
        {
            print_profile(info);
        }
    }
    match outcome {
        Ok(RunOutcome::Finished(info)) => {
            eprintln!(
                "{}: {} steps, {:.3} s simulated in {:.1} s ({:.2e} particle-steps/s); output in {}",
                info.case,
                info.steps,
                info.sim_time,
                info.wall_s,
                info.particle_steps_per_s,
                args.out.display()
            );
            ExitCode::SUCCESS
        }
        Ok(RunOutcome::Stopped(_, e)) => {
            eprintln!(
                "error: {}: stopped: {e}; files in {} are readable",
                case.name,
                args.out.display()
            );
            ExitCode::from(3)
        }
        Ok(RunOutcome::Interrupted(info)) => {
            eprintln!(
                "{}: interrupted at t = {:.3} s; checkpoint in {}; carry on with --resume",
                info.case,
                info.sim_time,
                args.out.display()
            );
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

/// Per-phase wall time of the step loop, per step and per particle-step.
fn print_profile(info: &sph_run::RunInfo) {
    let steps = info.steps.max(1) as f64;
    let particle_steps = steps * info.fluid_particles.max(1.0);
    eprintln!("phase          wall [s]   share   per step [us]   per particle-step [ns]");
    let total: f64 = info.phases.iter().map(|(_, t)| t).sum();
    for (name, t) in &info.phases {
        eprintln!(
            "{name:<13} {t:>9.2} {:>6.1} % {:>14.1} {:>20.1}",
            100.0 * t / total.max(1e-12),
            1e6 * t / steps,
            1e9 * t / particle_steps
        );
    }
    eprintln!(
        "{:<13} {:>9.2}   (step loop {:.2} s, output {:.2} s, set-up {:.2} s)",
        "sum", total, info.wall_s, info.output_s, info.setup_s
    );
}
