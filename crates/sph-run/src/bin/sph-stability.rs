//! `sph-stability`: run the stability matrix and write `reports/stability.md`.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use anyhow::{Context, Result};
use clap::Parser;
use sph_run::run_info::read_run_summary;
use sph_run::stability::{frame_balance, load_matrix, report, Outcome, StabilityRow};

/// Run every case of the stability matrix (each its own `sph-run` process,
/// one thread each) and write the report.
#[derive(Parser, Debug)]
#[command(version)]
struct Args {
    /// Matrix file.
    #[arg(default_value = "cases/stability/matrix.toml")]
    matrix: PathBuf,
    /// Where the runs go (one folder per case).
    #[arg(long, default_value = "runs/stability")]
    runs: PathBuf,
    /// Report to write.
    #[arg(long, default_value = "reports/stability.md")]
    report: PathBuf,
    /// Cases run side by side.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Only the cases whose name contains this.
    #[arg(long)]
    only: Option<String>,
    /// Reuse the result of a case whose folder holds one for the same base
    /// and overrides (`stability.json`), instead of running it again.
    #[arg(long)]
    reuse: bool,
    /// The `sph-run` binary (default: next to this one).
    #[arg(long)]
    sph_run: Option<PathBuf>,
}

fn run_one(
    sph_run: &Path,
    root: &Path,
    runs: &Path,
    case: &sph_run::stability::StabilityCase,
    reuse: bool,
) -> Result<StabilityRow> {
    let out = runs.join(&case.name);
    let record = out.join("stability.json");
    // The key holds the base case's text too (by digest): a result is stale
    // when the base case changed, not only when the overrides did.
    let base_text = std::fs::read(root.join(&case.base)).unwrap_or_default();
    let digest = {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        base_text.hash(&mut h);
        h.finish()
    };
    let key = format!("{} {:016x} {}", case.base.display(), digest, case.set.join(" "));
    let previous = std::fs::read_to_string(&record)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    let outcome = match previous {
        Some(v) if reuse && v["key"] == key.as_str() => {
            let code = v["exit_code"].as_i64().map(|c| c as i32);
            Outcome::from_exit(code, v["last_line"].as_str().unwrap_or(""))
        }
        _ => run_child(sph_run, root, &out, case, &record, &key)?,
    };
    let info = read_run_summary(&out.join("run.json")).ok();
    let case_file = sph_run::load_case(&root.join(&case.base), &case.set).ok();
    let rho0 = case_file.map_or(1000.0, |c| c.fluid.rho0);
    let balance = frame_balance(&out.join("frames.parquet"), rho0).ok();
    eprintln!("{}: {:?}", case.name, outcome);
    Ok(StabilityRow {
        case: case.clone(),
        outcome,
        info,
        mass_change: balance.map(|b| b.0),
        density_drift: balance.map(|b| b.1),
    })
}

/// Run the case in a child process; record its exit in `record`.
fn run_child(
    sph_run: &Path,
    root: &Path,
    out: &Path,
    case: &sph_run::stability::StabilityCase,
    record: &Path,
    key: &str,
) -> Result<Outcome> {
    if out.exists() {
        std::fs::remove_dir_all(out).with_context(|| format!("{}: cannot clear", out.display()))?;
    }
    let mut cmd = Command::new(sph_run);
    cmd.current_dir(root).arg(&case.base).arg("--out").arg(out).args([
        "--threads",
        "1",
        "-q",
        "--checkpoint-every",
        "0",
    ]);
    for s in &case.set {
        cmd.arg("--set").arg(s);
    }
    let output = cmd
        .output()
        .with_context(|| format!("cannot start {}", sph_run.display()))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    let last = stderr.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("");
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let v = serde_json::json!({ "key": key, "exit_code": output.status.code(), "last_line": last });
    sph_run::atomic::write(record, v.to_string().as_bytes())?;
    Ok(Outcome::from_exit(output.status.code(), last))
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<()> {
    let matrix = load_matrix(&args.matrix)?;
    let root = std::env::current_dir()?;
    let sph_run = match &args.sph_run {
        Some(p) => p.clone(),
        None => std::env::current_exe()?.with_file_name("sph-run"),
    };
    let cases: Vec<_> = matrix
        .cases
        .iter()
        .filter(|c| args.only.as_ref().is_none_or(|o| c.name.contains(o.as_str())))
        .collect();
    let next = AtomicUsize::new(0);
    let rows: Mutex<Vec<Option<StabilityRow>>> = Mutex::new(vec![None; cases.len()]);
    let failure: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..args.jobs.max(1) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(case) = cases.get(k) else { break };
                match run_one(&sph_run, &root, &args.runs, case, args.reuse) {
                    Ok(row) => rows.lock().unwrap()[k] = Some(row),
                    Err(e) => *failure.lock().unwrap() = Some(e),
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().unwrap() {
        return Err(e);
    }
    let rows: Vec<StabilityRow> = rows.into_inner().unwrap().into_iter().flatten().collect();
    let text = report(&args.matrix, &matrix, &rows);
    sph_run::atomic::write(&args.report, text.as_bytes())?;
    eprintln!("wrote {}", args.report.display());
    let crashed = rows.iter().filter(|r| matches!(r.outcome, Outcome::Crashed(_))).count();
    if crashed > 0 {
        anyhow::bail!("{crashed} case(s) crashed (see {})", args.report.display());
    }
    Ok(())
}
