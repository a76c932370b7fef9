//! Checkpoint and resume: a run killed at a random moment and resumed
//! writes the same bytes as a run never stopped; SIGTERM stops at the next
//! frame with a checkpoint, a readable frames.parquet and exit code 130.

use super::coarse_run;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

/// T1 at 0.015 m with the tailgate, started full (so the controller and
/// the buffers all carry state across the checkpoint), 0.6 s.
fn command(out: &Path, extra: &[&str]) -> Command {
    let mut c = coarse_run("cases/T1.toml", out, &["--set", "time.end=0.6"]);
    c.args(extra);
    c
}

/// Wait (up to a minute) until the run writing `out` has written its first
/// frame part.
fn wait_for_first_frames(out: &Path) {
    let parts = out.join(".frames.parts");
    let deadline = std::time::Instant::now() + Duration::from_secs(60);
    while !parts.exists() && std::time::Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn killed_and_resumed_run_is_bitwise_identical() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let started = std::time::Instant::now();
    assert!(command(&a, &["--checkpoint-every", "0"]).status().unwrap().success());
    let full = started.elapsed();

    // Checkpoints every 0.06 s of wall time; SIGKILL somewhere in the run.
    let nanos = SystemTime::now().duration_since(UNIX_EPOCH).unwrap().subsec_nanos() as f64;
    let fraction = 0.2 + 0.6 * nanos / 1e9;
    let mut child = command(&b, &["--checkpoint-every", "0.001"]).spawn().unwrap();
    std::thread::sleep(Duration::from_secs_f64(fraction * full.as_secs_f64()));
    child.kill().unwrap();
    child.wait().unwrap();
    let had_checkpoint = b.join("checkpoint.bin").exists();
    let status = command(&b, &["--checkpoint-every", "0.001", "--resume"])
        .status()
        .unwrap();
    assert!(status.success());
    let (fa, fb) = (
        std::fs::read(a.join("frames.parquet")).unwrap(),
        std::fs::read(b.join("frames.parquet")).unwrap(),
    );
    assert!(
        fa == fb,
        "frames differ after a kill at {:.0} % of the run (checkpoint present: {had_checkpoint})",
        100.0 * fraction
    );
    // The time-averaged bed probes resume with the frames, to the bit.
    let (ba, bb) = (
        std::fs::read(a.join("bed.parquet")).unwrap(),
        std::fs::read(b.join("bed.parquet")).unwrap(),
    );
    assert!(
        ba == bb,
        "bed.parquet differs after a kill at {:.0} % of the run",
        100.0 * fraction
    );
    assert!(!b.join("checkpoint.bin").exists() && !b.join(".frames.parts").exists());
    assert!(!b.join(".bed.parts").exists());
}

#[test]
fn sigterm_checkpoints_and_leaves_readable_frames() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut child = command(&out, &["--checkpoint-every", "0"]).spawn().unwrap();
    wait_for_first_frames(&out);
    std::thread::sleep(Duration::from_millis(500));
    let killed = Command::new("kill")
        .arg("-TERM")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    if status.success() {
        // The run was faster than the signal: nothing left to check.
        return;
    }
    assert_eq!(status.code(), Some(130));
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert!(info["finished"].as_str().unwrap().contains("--resume"), "{info}");
    assert!(out.join("checkpoint.bin").exists());
    let frames = sph_run::frames_reader::read_frames(&out.join("frames.parquet")).unwrap();
    assert!(!frames.is_empty());
    // Resuming finishes the run.
    assert!(command(&out, &["--resume"]).status().unwrap().success());
    let frames = sph_run::frames_reader::read_frames(&out.join("frames.parquet")).unwrap();
    assert_eq!(frames.len(), 13);
}

#[test]
fn a_second_run_on_a_folder_being_written_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let mut first = command(&out, &["--checkpoint-every", "0"]).spawn().unwrap();
    wait_for_first_frames(&out);
    let second = command(&out, &["--resume"]).output().unwrap();
    // Still running once the second has ended: the first wrote the folder
    // for the whole of the second's life, which must then have been refused.
    let first_outlived_second = first.try_wait().unwrap().is_none();
    assert!(first.wait().unwrap().success());
    if !first_outlived_second {
        // The first ended before the second finished: nothing to tell.
        return;
    }
    assert!(!second.status.success(), "two runs wrote one folder");
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert!(
        stderr.contains("is writing this folder") && stderr.contains(&first.id().to_string()),
        "{stderr}"
    );
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    // The first run's output is whole.
    let frames = sph_run::frames_reader::read_frames(&out.join("frames.parquet")).unwrap();
    assert_eq!(frames.len(), 13);
    // The lock went with the first run: the folder can be run again.
    assert!(command(&out, &["--resume"]).status().unwrap().success());
}

/// A checkpoint remembers the solver sources of the build that wrote it
/// (`solver_source` in run.json): resumed by the same build it raises no
/// warning; with another digest (a build of other sources) the resume warns
/// that the run mixes the two and names this build's digest. The state is a
/// finished run's kept final state, saved as the folder's checkpoint.
#[test]
fn a_resume_warns_of_a_checkpoint_of_other_solver_sources() {
    use sph_run::checkpoint::{digest, RunCheckpoint, FINAL};
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let short = ["--set", "time.end=0.1"];
    assert!(command(&out, &[&short[..], &["--keep-final-state"]].concat())
        .status()
        .unwrap()
        .success());
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let source = info["solver_source"].as_str().unwrap().to_string();
    assert!(
        source.len() == 16 && source.chars().all(|c| c.is_ascii_hexdigit()),
        "{source}"
    );
    let state = RunCheckpoint::load_file(&out.join(FINAL)).unwrap().unwrap();
    assert_eq!(state.build_digest, digest(source.as_bytes()));
    let resume = |c: &RunCheckpoint| {
        c.save(&out).unwrap();
        let o = command(&out, &[&short[..], &["--resume"]].concat()).output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr).to_string();
        // The resume ran past the check, so no warning means none was due.
        assert!(o.status.success(), "{stderr}");
        stderr
    };
    let same = resume(&state);
    assert!(!same.contains("other solver sources"), "{same}");
    let mut other = state.clone();
    other.build_digest ^= 1;
    let warned = resume(&other);
    assert!(
        warned.contains("other solver sources") && warned.contains(&source),
        "{warned}"
    );
}
