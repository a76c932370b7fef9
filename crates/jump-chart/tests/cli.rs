//! Runs the `jump-chart` binary on files written here.

use std::fs::File;
use std::path::Path;
use std::process::{Command, Output};
use std::sync::Arc;

use arrow::array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow::datatypes::{Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;

fn jump_chart(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_jump-chart"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn write(path: &Path, columns: Vec<(&str, ArrayRef)>, metadata: &[(&str, &str)]) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let fields: Vec<Field> = columns
        .iter()
        .map(|(n, a)| Field::new(*n, a.data_type().clone(), true))
        .collect();
    let batch = RecordBatch::try_new(
        Arc::new(Schema::new(fields)),
        columns.into_iter().map(|(_, a)| a).collect(),
    )
    .unwrap();
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new(k.to_string(), v.to_string()))
                .collect(),
        ))
        .build();
    let mut w = ArrowWriter::try_new(File::create(path).unwrap(), batch.schema(), Some(props)).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}

/// A small probes table: eta_up and p at 0.07 m, 50 samples.
fn write_probes(path: &Path, metadata: &[(&str, &str)]) {
    let n = 50;
    let mut signal = Vec::new();
    let mut d = Vec::new();
    let mut t = Vec::new();
    let mut value = Vec::new();
    for i in 0..n {
        let ti = f64::from(i) * 0.1;
        for (s, dd, v) in [("eta_up", None, 0.07 + 0.01 * ti.sin()), ("p", Some(0.07), 1500.0 + ti)] {
            signal.push(s);
            d.push(dd);
            t.push(ti);
            value.push(v);
        }
    }
    write(
        path,
        vec![
            ("signal", Arc::new(StringArray::from(signal)) as ArrayRef),
            ("d", Arc::new(Float64Array::from(d))),
            ("t", Arc::new(Float64Array::from(t))),
            ("value", Arc::new(Float64Array::from(value))),
        ],
        metadata,
    );
}

#[test]
fn every_subcommand_has_help() {
    for sub in [
        "validation",
        "regime",
        "series",
        "spectra",
        "compare",
        "resolution",
        "snapshots",
        "report",
    ] {
        let out = jump_chart(&[sub, "--help"]);
        assert!(out.status.success(), "{sub}: {}", stderr(&out));
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"), "{sub}");
    }
}

#[test]
fn regime_marks_simulated_types_from_run_labels() {
    let dir = tempfile::tempdir().unwrap();
    let runs = dir.path().join("runs");
    write_probes(&runs.join("T1a/probes.parquet"), &[("run_label", "B-wave")]);
    write_probes(&runs.join("T4/probes.parquet"), &[("run_label", "A-jump")]);
    let out_svg = dir.path().join("regime.svg");
    let out = jump_chart(&[
        "regime",
        "--runs",
        runs.to_str().unwrap(),
        "-o",
        out_svg.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = std::fs::read_to_string(&out_svg).unwrap();
    roxmltree::Document::parse(&svg).unwrap();
    assert!(svg.contains("simulated: B-wave") && svg.contains("simulated: A-jump"));
    assert!(!svg.contains("simulated: B-jump"));
}

/// A mistyped runs folder is an error, not a chart of observed types only
/// or a report in which every case is "not run".
#[test]
fn a_runs_folder_that_does_not_exist_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nosuch");
    for (command, out) in [
        ("regime", dir.path().join("regime.svg")),
        ("resolution", dir.path().join("resolution.svg")),
        ("report", dir.path().join("report")),
    ] {
        let out_arg = out.to_str().unwrap();
        let result = jump_chart(&[command, "--runs", missing.to_str().unwrap(), "-o", out_arg]);
        assert!(!result.status.success(), "{command}");
        let err = stderr(&result);
        assert!(err.contains("nosuch: --runs: no such folder"), "{command}: {err}");
        assert!(!out.exists(), "{command}");
    }
}

#[test]
fn regime_refuses_a_mistyped_column_naming_file_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let probes = dir.path().join("runs/T2/probes.parquet");
    write(
        &probes,
        vec![
            ("signal", Arc::new(StringArray::from(vec!["p"])) as ArrayRef),
            ("d", Arc::new(StringArray::from(vec!["0.07"]))),
            ("t", Arc::new(Float64Array::from(vec![0.0]))),
            ("value", Arc::new(Float64Array::from(vec![1.0]))),
        ],
        &[("run_label", "A-wave")],
    );
    let out_svg = dir.path().join("regime.svg");
    let out = jump_chart(&[
        "regime",
        "--runs",
        dir.path().join("runs").to_str().unwrap(),
        "-o",
        out_svg.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("probes.parquet") && err.contains("column `d`"), "{err}");
    assert!(!out_svg.exists());
}

#[test]
fn regime_refuses_probes_without_a_run_label() {
    let dir = tempfile::tempdir().unwrap();
    write_probes(&dir.path().join("runs/T3/probes.parquet"), &[]);
    let out_svg = dir.path().join("regime.svg");
    let out = jump_chart(&[
        "regime",
        "--runs",
        dir.path().join("runs").to_str().unwrap(),
        "-o",
        out_svg.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("key `run_label`"), "{}", stderr(&out));
}

#[test]
fn series_draws_from_probes_and_refuses_a_missing_column() {
    let dir = tempfile::tempdir().unwrap();
    let probes = dir.path().join("probes.parquet");
    write_probes(&probes, &[]);
    let out_dir = dir.path().join("fig");
    let args = [
        "series",
        probes.to_str().unwrap(),
        "-o",
        out_dir.to_str().unwrap(),
        "--title",
        "T2",
    ];
    let out = jump_chart(&args);
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = std::fs::read_to_string(out_dir.join("pressure.svg")).unwrap();
    assert!(svg.contains("<title>T2: bed pressure p at distance d from the toe (Figs 16, 18)</title>"));
    assert!(out_dir.join("elevation.svg").is_file() && !out_dir.join("toe.svg").exists());

    let bad = dir.path().join("bad.parquet");
    write(
        &bad,
        vec![
            ("signal", Arc::new(StringArray::from(vec!["p"])) as ArrayRef),
            ("d", Arc::new(Float64Array::from(vec![0.07]))),
            ("t", Arc::new(Float64Array::from(vec![0.0]))),
        ],
        &[],
    );
    let out = jump_chart(&["series", bad.to_str().unwrap(), "-o", out_dir.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("bad.parquet: missing column `value`"), "{err}");
}

/// A spectra table: eta_up and p at 0.07 m, 0.1 Hz bins to 3 Hz.
fn write_spectra(path: &Path) {
    let mut signal = Vec::new();
    let mut d = Vec::new();
    let mut f = Vec::new();
    let mut amplitude = Vec::new();
    for k in 0..=30 {
        for (s, dd) in [("eta_up", None), ("p", Some(0.07))] {
            signal.push(s);
            d.push(dd);
            f.push(0.1 * f64::from(k));
            amplitude.push(if k == 1 { 1.0 } else { 0.1 });
        }
    }
    write(
        path,
        vec![
            ("signal", Arc::new(StringArray::from(signal)) as ArrayRef),
            ("d", Arc::new(Float64Array::from(d))),
            ("f", Arc::new(Float64Array::from(f))),
            ("amplitude", Arc::new(Float64Array::from(amplitude))),
        ],
        &[],
    );
}

fn write_stats(path: &Path, value_as_text: bool) {
    let value: ArrayRef = if value_as_text {
        Arc::new(StringArray::from(vec!["0.1", "-0.7"]))
    } else {
        Arc::new(Float64Array::from(vec![0.1, -0.7]))
    };
    write(
        path,
        vec![
            (
                "quantity",
                Arc::new(StringArray::from(vec!["peak_f", "r(p,u)"])) as ArrayRef,
            ),
            ("signal", Arc::new(StringArray::from(vec!["eta_up", "p,u"]))),
            ("d", Arc::new(Float64Array::from(vec![None, Some(0.07)]))),
            ("value", value),
        ],
        &[],
    );
}

#[test]
fn spectra_draws_and_refuses_a_mistyped_stats_column() {
    let dir = tempfile::tempdir().unwrap();
    let spectra = dir.path().join("spectra.parquet");
    let stats = dir.path().join("stats.parquet");
    write_spectra(&spectra);
    write_stats(&stats, false);
    let out_dir = dir.path().join("fig");
    let (s, t, o) = (
        spectra.to_str().unwrap(),
        stats.to_str().unwrap(),
        out_dir.to_str().unwrap(),
    );
    let out = jump_chart(&["spectra", s, t, "-o", o, "--title", "T1"]);
    assert!(out.status.success(), "{}", stderr(&out));
    for file in ["elevation_spectra.svg", "pressure_spectra.svg", "correlation.svg"] {
        let svg = std::fs::read_to_string(out_dir.join(file)).unwrap();
        roxmltree::Document::parse(&svg).unwrap();
        assert!(svg.contains("<title>T1: "), "{file}");
    }

    write_stats(&stats, true);
    let out = jump_chart(&["spectra", s, t, "-o", o]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("stats.parquet: column `value` has type Utf8"), "{err}");
}

#[test]
fn compare_overlays_runs_and_names_a_missing_station() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.parquet"), dir.path().join("b.parquet"));
    write_spectra(&a);
    write_spectra(&b);
    let out_svg = dir.path().join("cmp.svg");
    let (a, b, o) = (a.to_str().unwrap(), b.to_str().unwrap(), out_svg.to_str().unwrap());
    let out = jump_chart(&[
        "compare", "--label", "T1a", a, "--label", "T1b", b, "--signal", "p", "--d", "0.07", "-o", o,
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = std::fs::read_to_string(&out_svg).unwrap();
    assert!(
        svg.contains("<title>amplitude spectra of p at d = 7 cm: T1a, T1b</title>"),
        "{svg}"
    );

    let out = jump_chart(&["compare", "--label", "T1a", a, "--signal", "p", "--d", "0.26", "-o", o]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("a.parquet: no spectrum of `p` at d = 0.26 m"), "{err}");
}

#[test]
fn snapshots_draw_the_nearest_frames_and_check_the_range() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames.parquet");
    let n = 6;
    let t: Vec<f64> = (0..n).map(|i| if i < 3 { 5.0 } else { 10.0 }).collect();
    let x: Vec<f64> = (0..n).map(|i| 0.1 * f64::from(i)).collect();
    write(
        &frames,
        vec![
            ("t", Arc::new(Float64Array::from(t)) as ArrayRef),
            ("x", Arc::new(Float64Array::from(x.clone()))),
            ("y", Arc::new(Float64Array::from(vec![0.05; 6]))),
            ("vort", Arc::new(Float64Array::from(x))),
        ],
        &[("geometry", r#"{"walls":[{"points":[[0,0],[1,0]],"slip":"no_slip"}]}"#)],
    );
    let out_dir = dir.path().join("snap");
    let (f, o) = (frames.to_str().unwrap(), out_dir.to_str().unwrap());
    let out = jump_chart(&["snapshots", f, "--times", "6,9", "-o", o, "--vort-range", "20"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("t = 6 s: nearest frame is t = 5 s"),
        "{}",
        stderr(&out)
    );
    let svg = std::fs::read_to_string(out_dir.join("vorticity_t9s.svg")).unwrap();
    assert!(svg.contains("<title>vorticity at t = 10.00 s</title>"));
    // One dot per particle: a zero-length stroke `M x y h0` in a <path>.
    assert_eq!(svg.matches("h0").count(), 3);

    let out = jump_chart(&["snapshots", f, "--times", "6", "-o", o, "--vort-range", "0"]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("--vort-range"), "{}", stderr(&out));
}

#[test]
fn report_succeeds_with_no_runs_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("reports/paper");
    let runs = dir.path().join("runs");
    std::fs::create_dir(&runs).unwrap();
    let validation = dir.path().join("reports/validation/summary.csv");
    let (r, v, o) = (
        runs.to_str().unwrap(),
        validation.to_str().unwrap(),
        out_dir.to_str().unwrap(),
    );
    let out = jump_chart(&["report", "--runs", r, "--validation", v, "-o", o]);
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = std::fs::read_to_string(out_dir.join("results.csv")).unwrap();
    assert!(csv.starts_with("quantity,test,paper,project\n"));
    assert!(csv.contains("jump type,T4,A-jump,not run\n"), "{csv}");
    let md = std::fs::read_to_string(out_dir.join("REPORT.md")).unwrap();
    assert!(md.contains("| A2/A1 eta_up | T1 | 0.105 | not run |"), "{md}");
}

/// One spacing is not a resolution study: refused in one line naming the
/// folder and the cases, and no figure is written.
#[test]
fn resolution_needs_two_spacings() {
    let dir = tempfile::tempdir().unwrap();
    let runs = dir.path().join("runs");
    std::fs::create_dir_all(runs.join("T1")).unwrap();
    std::fs::write(
        runs.join("T1/run.json"),
        r#"{"case":"T1","spacing":0.01,"fluid_particles":2500.0,"steps":600000,"wall_s":1000.0}"#,
    )
    .unwrap();
    let out_svg = dir.path().join("res.svg");
    let out = jump_chart(&[
        "resolution",
        "--runs",
        runs.to_str().unwrap(),
        "-o",
        out_svg.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("1 of T1-dx015, T1, T1-dx005 have a run.json") && err.contains("needs two"),
        "{err}"
    );
    assert!(!out_svg.exists());
}
