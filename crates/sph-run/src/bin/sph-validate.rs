//! `sph-validate`: run every validation case at each of its spacings, score
//! it against its reference and write `summary.csv` (error against wall time).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Parser;
use sph_run::frames_reader::read_frames;
use sph_run::run_info::read_run_summary;
use sph_run::validation::{merge_summary, parse_summary_csv, score_run, summary_csv, Score, SummaryRow};
use sph_run::{load_case, run_case, CaseError, RunOptions, RunOutcome};

/// Run the validation ladder and write the error-against-run-time summary.
#[derive(Parser, Debug)]
#[command(version)]
struct Args {
    /// Case files (each with a [validation] section).
    #[arg(required = true)]
    cases: Vec<PathBuf>,
    /// Where the runs go.
    #[arg(long, default_value = "runs/validation")]
    runs: PathBuf,
    /// Summary CSV to write. If it exists, the rungs run now replace their own
    /// rows (same case and spacing) and every other row is kept.
    #[arg(long, default_value = "reports/validation/summary.csv")]
    summary: PathBuf,
    /// Reference data folder.
    #[arg(long, default_value = "data")]
    data: PathBuf,
    /// Extra override for every run, KEY=VALUE (e.g. time.end=0.5 for a smoke
    /// test); repeat for more.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Worker threads.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Use only the N coarsest spacings of each case.
    #[arg(long)]
    coarsest: Option<usize>,
    /// Score the runs already in --runs whose run.json says they finished
    /// (particles, steps and wall time from it) and run only the others:
    /// a changed metric needs no rerun.
    #[arg(long)]
    rescore: bool,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            // A bad case file or override exits as sph-run does.
            ExitCode::from(if e.downcast_ref::<CaseError>().is_some() { 2 } else { 1 })
        }
    }
}

fn run(args: Args) -> Result<()> {
    // The earlier summary is read first, so a malformed one stops the ladder
    // before it runs rather than after.
    let old = match std::fs::read_to_string(&args.summary) {
        Ok(text) => parse_summary_csv(&text).map_err(|e| anyhow::anyhow!("{}: {e}", args.summary.display()))?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => anyhow::bail!("{}: cannot read: {e}", args.summary.display()),
    };
    let mut rows = Vec::new();
    let mut stopped = Vec::new();
    for path in &args.cases {
        let case = load_case(path, &args.set)?;
        let Some(v) = case.validation.clone() else {
            eprintln!("{}: no [validation] section, skipped", path.display());
            continue;
        };
        let spacings: Vec<f64> = v
            .spacings
            .iter()
            .take(args.coarsest.unwrap_or(usize::MAX))
            .cloned()
            .collect();
        for dx in spacings {
            let mut set = args.set.clone();
            set.push(format!("particles.spacing={dx}"));
            let case = load_case(path, &set)?;
            let out = args.runs.join(&case.name).join(format!("dx{dx}"));
            let opts = RunOptions {
                threads: args.threads,
                progress: true,
                case_text: toml::to_string(&case)?,
                ..RunOptions::new(out.clone())
            };
            // Particles, steps and wall time of the rung, and its scores.
            let previous = read_run_summary(&out.join("run.json"))
                .ok()
                .filter(|r| args.rescore && r.finished && out.join("frames.parquet").exists());
            let (particles, steps, wall_s, scores) = if let Some(r) = previous {
                let frames = read_frames(&out.join("frames.parquet"))?;
                let scores =
                    score_run(&case, &frames, &args.data).with_context(|| format!("{}: scoring", case.name))?;
                (r.fluid_particles, r.steps, r.wall_s, scores)
            } else {
                // A rung the solver stopped is a result: it goes into the summary
                // as one score (error NaN, the stop time in the metric) and the
                // ladder carries on; the exit status says it happened.
                let (info, scores) = match run_case(&case, &opts)? {
                    RunOutcome::Finished(info) => {
                        let frames = read_frames(&out.join("frames.parquet"))?;
                        let scores =
                            score_run(&case, &frames, &args.data).with_context(|| format!("{}: scoring", case.name))?;
                        (info, scores)
                    }
                    RunOutcome::Stopped(info, e) => {
                        eprintln!("{}: dx = {dx}: stopped: {e}", case.name);
                        stopped.push(format!("{} dx = {dx}", case.name));
                        let metric = format!("stopped at t = {:.2} s", info.sim_time);
                        (
                            info,
                            vec![Score {
                                metric,
                                error: f64::NAN,
                            }],
                        )
                    }
                    RunOutcome::Interrupted(_) => anyhow::bail!("{}: dx = {dx}: interrupted", case.name),
                };
                (info.fluid_particles, info.steps, info.wall_s, scores)
            };
            for s in scores {
                eprintln!(
                    "{:>14} dx={dx:<7} {:>7.0} particles {:>8.1} s  {:<22} {:.4e}",
                    case.name, particles, wall_s, s.metric, s.error
                );
                rows.push(SummaryRow {
                    case: case.name.clone(),
                    spacing: dx,
                    particles,
                    steps,
                    wall_s,
                    metric: s.metric,
                    error: s.error,
                    order: None,
                });
            }
        }
    }
    if rows.is_empty() {
        anyhow::bail!(
            "no rung was run (no case has a [validation] section); {} left as it was",
            args.summary.display()
        );
    }
    let rows = merge_summary(old, rows);
    if let Some(dir) = args.summary.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    }
    sph_run::atomic::write(&args.summary, summary_csv(&rows).as_bytes())?;
    print!("{}", summary_csv(&rows));
    if !stopped.is_empty() {
        anyhow::bail!("the solver stopped {} rung(s): {}", stopped.len(), stopped.join(", "));
    }
    Ok(())
}
