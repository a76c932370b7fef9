//! sph-run's integration tests, one module per behaviour, in one test
//! binary: one link instead of one per file, and libtest spreads all of
//! them over the cores at once. Each run in them takes one thread
//! (`--threads 1`, `RunOptions::threads = 1`): libtest already runs one test
//! per core, and a second worker per run would only oversubscribe the cores.

mod branch;
mod channel_coarse;
mod cli;
mod inflow_gate;
mod parser_fuzz;
mod resume;
mod validation_coarse;

use std::path::{Path, PathBuf};
use std::process::Command;

use sph_run::RunOptions;

/// The workspace root: `cases/`, `data/` and the fixtures of `tests/`.
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Options for a run into `out` on one thread.
fn one_thread(out: &Path) -> RunOptions {
    let mut opts = RunOptions::new(out.to_path_buf());
    opts.threads = 1;
    opts
}

/// `sph-run CASE --out OUT` on one thread, quiet, at 0.015 m with the
/// tailgate, started full, frames every 0.05 s; then `extra`.
fn coarse_run(case: &str, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_sph-run"));
    c.arg(root().join(case))
        .arg("--out")
        .arg(out)
        .arg("-q")
        .args(["--threads", "1"]);
    for s in [
        "particles.spacing=0.015",
        "output.interval=0.05",
        "scene.tailgate=true",
        "scene.initially_dry=false",
    ] {
        c.arg("--set").arg(s);
    }
    c.args(extra);
    c
}
