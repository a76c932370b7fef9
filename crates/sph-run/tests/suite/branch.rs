//! `--start-from RUN`: a branch of the same case continues its source
//! exactly as the uninterrupted run does; a branch that changes the
//! geometry, asks for k-epsilon from a mixing-length source, starts past
//! its end or has no checkpoint to start from is refused with one line.

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use super::{coarse_run, root};
use sph_run::checkpoint::RunCheckpoint;
use sph_run::frames_reader::{read_frames, Frame};

fn run(mut c: Command) -> Output {
    c.output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).trim().to_string()
}

/// The value of key `name` in the Parquet metadata of `path`.
fn metadata(path: &Path, name: &str) -> Option<String> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let kv = reader.metadata().file_metadata().key_value_metadata()?.clone();
    kv.into_iter().find(|k| k.key == name).and_then(|k| k.value)
}

fn same(a: &Frame, b: &Frame) -> bool {
    a.t == b.t && a.id == b.id && a.x == b.x && a.y == b.y && a.u == b.u && a.v == b.v && a.p == b.p && a.rho == b.rho
}

#[test]
fn a_branch_of_the_same_case_continues_its_source_to_the_bit() {
    let dir = tempfile::tempdir().unwrap();
    let (full, source, branch) = (
        dir.path().join("full"),
        dir.path().join("source"),
        dir.path().join("branch"),
    );
    let end = ["--set", "time.end=0.5"];
    assert!(run(coarse_run("cases/T1.toml", &full, &end)).status.success());

    // The source: the same flow with a later end, killed once it has
    // checkpointed past 0.1 s (a checkpoint at nearly every frame).
    let mut child = coarse_run(
        "cases/T1.toml",
        &source,
        &["--set", "time.end=5", "--checkpoint-every", "0.0001"],
    )
    .spawn()
    .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    let checkpointed = || RunCheckpoint::load(&source).ok().flatten().map(|c| c.solver.time);
    while checkpointed().is_none_or(|t| t < 0.1) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let t0 = checkpointed().expect("the source wrote no checkpoint in 120 s");
    assert!((0.1..0.5).contains(&t0), "checkpoint at {t0} s");

    let mut c = coarse_run("cases/T1.toml", &branch, &end);
    c.arg("--start-from").arg(&source);
    let o = run(c);
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (
        read_frames(&full.join("frames.parquet")).unwrap(),
        read_frames(&branch.join("frames.parquet")).unwrap(),
    );
    assert!(!b.is_empty() && b.len() < a.len(), "{} frames of {}", b.len(), a.len());
    let skip = a.len() - b.len();
    assert!(
        (b[0].t - t0 - 0.05).abs() < 1e-9 && (b[0].t - a[skip].t).abs() < 1e-12,
        "first frame at {}",
        b[0].t
    );
    for (fa, fb) in a[skip..].iter().zip(&b) {
        assert!(same(fa, fb), "the branch departs from the run at t = {}", fb.t);
    }
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(branch.join("run.json")).unwrap()).unwrap();
    let from = info["started_from"].as_str().unwrap();
    assert_eq!(
        from,
        format!("{} at t = {t0} s", std::path::absolute(&source).unwrap().display())
    );
    assert_eq!(
        metadata(&branch.join("frames.parquet"), "started_from").as_deref(),
        Some(from)
    );
    assert_eq!(
        metadata(&branch.join("bed.parquet"), "started_from").as_deref(),
        Some(from)
    );
    assert_eq!(info["frames"].as_u64(), Some(b.len() as u64));
    // The steps count from the source's start: the same as the run's.
    let steps = |dir: &Path| {
        let info: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
        info["steps"].as_u64().unwrap()
    };
    assert_eq!(steps(&branch), steps(&full));

    // A branch killed after a checkpoint of its own and resumed ends with
    // the same frames, and counts them right.
    let killed = dir.path().join("killed");
    let mut c = coarse_run(
        "cases/T1.toml",
        &killed,
        &["--set", "time.end=0.5", "--checkpoint-every", "0.0001"],
    );
    let mut child = c.arg("--start-from").arg(&source).spawn().unwrap();
    let own = || RunCheckpoint::load(&killed).ok().flatten().map(|c| c.solver.time);
    while own().is_none_or(|t| t < t0 + 0.1) && Instant::now() < deadline + Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    // (Killed with a checkpoint of its own, or the resume below would only
    // start the branch again.)
    assert!(
        own().is_some_and(|t| t >= t0 + 0.1),
        "the branch wrote no checkpoint past {t0} + 0.1 s"
    );
    let mut c = coarse_run("cases/T1.toml", &killed, &["--set", "time.end=0.5", "--resume"]);
    c.arg("--start-from").arg(&source);
    assert!(run(c).status.success());
    let k = read_frames(&killed.join("frames.parquet")).unwrap();
    assert!(k.len() == b.len() && k.iter().zip(&b).all(|(x, y)| same(x, y)));
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(killed.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["frames"].as_u64(), Some(b.len() as u64));
    assert_eq!(info["started_from"].as_str(), Some(from));

    // Another artificial viscosity: the same start, then another flow.
    let other = dir.path().join("other");
    let mut c = coarse_run(
        "cases/T1.toml",
        &other,
        &["--set", "time.end=0.5", "--set", "numerics.artificial_viscosity=0.005"],
    );
    c.arg("--start-from").arg(&source);
    assert!(run(c).status.success());
    let o = read_frames(&other.join("frames.parquet")).unwrap();
    assert_eq!(o.len(), b.len());
    assert!(o[0].t == b[0].t && !same(&o[o.len() - 1], &b[b.len() - 1]));

    // Refused, with the file and the key named, nothing written:
    let refused = |case: &str, extra: &[&str], from: &Path, expect: &str| {
        let out = dir.path().join("refused");
        let mut c = coarse_run(case, &out, extra);
        c.arg("--start-from").arg(from);
        let o = run(c);
        let e = stderr(&o);
        assert!(!o.status.success(), "accepted: {extra:?}");
        assert!(e.contains(expect) && e.lines().count() == 1, "{e}");
        assert!(!out.join("frames.parquet").exists() && !out.join(".frames.parts").exists());
    };
    // the drop moved (another geometry),
    refused(
        "cases/T1.toml",
        &["--set", "time.end=0.5", "--set", "scene.step_x=0.6"],
        &source,
        "geometry.channel.step_x: 0.5 there, 0.6 here",
    );
    // k-epsilon from a mixing-length flow,
    refused(
        "cases/T1b.toml",
        &["--set", "time.end=0.5"],
        &source,
        "no k and epsilon",
    );
    // an end before the start,
    refused(
        "cases/T1.toml",
        &["--set", "time.end=0.05"],
        &source,
        "at or past this case's time.end = 0.05 s",
    );
    // a finished run that kept no state.
    refused("cases/T1.toml", &end, &full, "no checkpoint to start from");

    // With VTK: the series lists the branch's frames, every one on disk.
    let vtk = dir.path().join("vtk");
    let mut c = coarse_run("cases/T1.toml", &vtk, &end);
    c.arg("--start-from").arg(&source).arg("--vtk");
    assert!(run(c).status.success());
    let pvd = std::fs::read_to_string(vtk.join("frames.pvd")).unwrap();
    let files: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .map(|r| r.split('"').next().unwrap())
        .collect();
    assert_eq!(files.len(), b.len());
    assert!(files.iter().all(|f| vtk.join(f).exists()), "{files:?}");

    // A finished run that kept its last state: a branch from its end
    // carries on where a longer run goes.
    let (short, on) = (dir.path().join("short"), dir.path().join("on"));
    // (0.25 s = 5 x 0.05 s to the bit: an end that is not a whole number
    // of frame intervals in floating point ends one ulp off the longer
    // run's frame time, and the last step with it.)
    let mut c = coarse_run("cases/T1.toml", &short, &["--set", "time.end=0.25"]);
    c.arg("--keep-final-state");
    assert!(run(c).status.success());
    assert!(short.join("final_state.bin").exists() && !short.join("checkpoint.bin").exists());
    let mut c = coarse_run("cases/T1.toml", &on, &end);
    c.arg("--start-from").arg(&short);
    let o = run(c);
    assert!(o.status.success(), "{}", stderr(&o));
    let on = read_frames(&on.join("frames.parquet")).unwrap();
    assert!((on[0].t - 0.3).abs() < 1e-9, "{}", on[0].t);
    let last = &a[a.len() - on.len()..];
    assert!(
        last.iter().zip(&on).all(|(x, y)| same(x, y)),
        "a branch from the end differs"
    );
}

/// A scene whose geometry does not hold h (a dam break): the `[particles]`
/// table of the source's case is checked all the same.
#[test]
fn a_branch_with_another_smoothing_length_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (source, branch) = (dir.path().join("source"), dir.path().join("branch"));
    let dam = |out: &Path, spacing: &str, extra: &[&str]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_sph-run"));
        c.arg(root().join("cases/validation/dam_break.toml"))
            .arg("--out")
            .arg(out)
            .arg("-q");
        for s in [spacing, "time.end=0.02", "output.interval=0.01"] {
            c.arg("--set").arg(s);
        }
        c.args(extra);
        run(c)
    };
    assert!(dam(&source, "particles.spacing=0.01143", &["--keep-final-state"])
        .status
        .success());
    let again = dam(
        &branch,
        "particles.spacing=0.01143",
        &["--start-from", source.to_str().unwrap(), "--set", "time.end=0.04"],
    );
    assert!(again.status.success(), "{}", stderr(&again));
    let o = dam(
        &branch,
        "particles.spacing=0.01143",
        &[
            "--start-from",
            source.to_str().unwrap(),
            "--set",
            "time.end=0.04",
            "--set",
            "particles.h_over_spacing=1.3",
        ],
    );
    let e = stderr(&o);
    assert!(
        !o.status.success() && e.contains("particles.h_over_spacing: 1.5 there, 1.3 here"),
        "{e}"
    );
}
