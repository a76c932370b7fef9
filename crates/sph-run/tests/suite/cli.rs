//! The `sph-run` binary: bad case files are refused with one line and exit 2;
//! a good one writes frames.parquet and run.json.

use super::root;
use std::process::Command;

#[test]
fn bad_cases_are_refused_with_one_line() {
    let dir = root().join("tests/bad_cases");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let expect = text
            .lines()
            .next()
            .unwrap()
            .strip_prefix("# expect: ")
            .expect("first line names the message");
        let out_dir = tempfile::tempdir().unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_sph-run"))
            .arg(&path)
            .arg("--out")
            .arg(out_dir.path().join("run"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", path.display());
        assert_eq!(
            stderr.trim().lines().count(),
            1,
            "{}: not one line: {stderr}",
            path.display()
        );
        assert!(
            stderr.contains(expect),
            "{}: expected `{expect}` in {stderr}",
            path.display()
        );
        let name = path.file_name().unwrap().to_string_lossy();
        assert!(
            stderr.contains(&*name),
            "{}: file not named in {stderr}",
            path.display()
        );
        assert!(!out_dir.path().join("run").exists(), "{}: wrote output", path.display());
        checked += 1;
    }
    assert!(checked >= 3);
}

#[test]
fn good_case_writes_frames_and_run_json() {
    let out_dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sph-run"))
        .arg(root().join("cases/validation/hydrostatic.toml"))
        .args(["--out"])
        .arg(out_dir.path())
        .args([
            "--set",
            "particles.spacing=0.04",
            "--set",
            "time.end=0.1",
            "--set",
            "output.interval=0.05",
            "--vtk",
            "-q",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.path().join("run.json")).unwrap()).unwrap();
    assert_eq!(info["finished"], serde_json::Value::Bool(true));
    assert_eq!(info["frames"], 3);
    for key in [
        "case",
        "spacing",
        "fluid_particles",
        "steps",
        "sim_time",
        "wall_s",
        "threads",
        "dt_min",
        "dt_max",
        "geometry",
    ] {
        assert!(!info[key].is_null(), "run.json lacks {key}");
    }
    let frames = sph_run::frames_reader::read_frames(&out_dir.path().join("frames.parquet")).unwrap();
    assert_eq!(frames.len(), 3);
    assert!(frames[1].id.windows(2).all(|w| w[0] < w[1]), "rows sorted by id");
    assert!(out_dir.path().join("frames.pvd").exists());
    assert!(out_dir.path().join("vtk/frame_00002.vtu").exists());

    // A fresh run into the same folder without --vtk replaces the whole
    // earlier run: no ParaView series of the old frames is left beside it.
    let out = Command::new(env!("CARGO_BIN_EXE_sph-run"))
        .arg(root().join("cases/validation/hydrostatic.toml"))
        .arg("--out")
        .arg(out_dir.path())
        .args(["--set", "particles.spacing=0.04", "--set", "time.end=0.05", "-q"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!out_dir.path().join("frames.pvd").exists());
    assert!(!out_dir.path().join("vtk").exists());
}
