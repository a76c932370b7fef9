//! Runs the `jump-spectra` binary on files written here.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;

use arrow::array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow::datatypes::{DataType, Field, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_jump-spectra"))
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    binary().args(args).output().expect("binary runs")
}

fn write(path: &Path, schema: Schema, columns: Vec<ArrayRef>, metadata: &[(&str, &str)]) {
    let batch = RecordBatch::try_new(Arc::new(schema), columns).unwrap();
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

/// A probes table: elevation upstream (0.1 Hz wave with 2nd and 3rd
/// harmonics), p/u/v at d = 0.07 m with p and u opposed, and jump_type;
/// 10 Hz for 10 s of spin-up plus 200 s.
fn write_probes(path: &Path, jitter: bool) {
    let (mut signal, mut d, mut t, mut value) = (vec![], vec![], vec![], vec![]);
    let mut push = |s: &str, dd: Option<f64>, tt: f64, v: f64| {
        signal.push(s.to_string());
        d.push(dd);
        t.push(tt);
        value.push(v);
    };
    for i in 0..2100 {
        let mut ti = f64::from(i) / 10.0;
        if jitter && i % 2 == 1 {
            ti += 0.013;
        }
        let phase = 2.0 * PI * 0.1 * ti;
        let eta = 0.3 + 0.02 * phase.sin() + 0.0036 * (2.0 * phase + 0.4).sin() + 0.007 * (3.0 * phase + 1.0).sin();
        push("eta_up", None, ti, eta);
        push("jump_type", None, ti, if phase.sin() > 0.0 { 1.0 } else { 2.0 });
        let noise = (ti * 13.7).sin() * (ti * 3.1).cos();
        push("p", Some(0.07), ti, 500.0 + 40.0 * phase.sin() + 4.0 * noise);
        push("u", Some(0.07), ti, 0.4 - 0.05 * phase.sin() + 0.005 * noise);
        push("v", Some(0.07), ti, 0.01 * (ti * 5.3).sin());
    }
    let schema = Schema::new(vec![
        Field::new("signal", DataType::Utf8, false),
        Field::new("d", DataType::Float64, true),
        Field::new("t", DataType::Float64, false),
        Field::new("value", DataType::Float64, false),
    ]);
    let columns: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from(signal)),
        Arc::new(Float64Array::from(d)),
        Arc::new(Float64Array::from(t)),
        Arc::new(Float64Array::from(value)),
    ];
    write(path, schema, columns, &[("spin_up", "10")]);
}

type StatsTable = (Vec<(String, String, Option<f64>, f64)>, HashMap<String, String>);

fn read_stats(path: &Path) -> StatsTable {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let metadata = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .filter_map(|kv| Some((kv.key.clone(), kv.value.clone()?)))
        .collect();
    let mut rows = Vec::new();
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        let s = |name: &str| {
            batch
                .column_by_name(name)
                .unwrap()
                .as_any()
                .downcast_ref::<StringArray>()
                .unwrap()
                .clone()
        };
        let f = |name: &str| {
            batch
                .column_by_name(name)
                .unwrap()
                .as_any()
                .downcast_ref::<Float64Array>()
                .unwrap()
                .clone()
        };
        let (q, sig, d, v) = (s("quantity"), s("signal"), f("d"), f("value"));
        for i in 0..batch.num_rows() {
            let di = (!d.is_null(i)).then(|| d.value(i));
            rows.push((q.value(i).to_string(), sig.value(i).to_string(), di, v.value(i)));
        }
    }
    (rows, metadata)
}

fn stat(rows: &[(String, String, Option<f64>, f64)], q: &str, s: &str, d: Option<f64>) -> f64 {
    rows.iter()
        .find(|r| r.0 == q && r.1 == s && r.2 == d)
        .unwrap_or_else(|| panic!("no {q} for {s} {d:?}"))
        .3
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

fn setup(jitter: bool) -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("probes.parquet");
    write_probes(&input, jitter);
    let out = dir.path().join("out");
    (dir, input, out)
}

#[test]
fn help_documents_the_options() {
    let out = run(&["--help".as_ref()]);
    assert!(out.status.success());
    let help = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "PROBES.parquet",
        "--out-dir",
        "--spin-up",
        "--window",
        "--max-frequency",
        "hann",
        "none",
        "df = 1/T",
        "coherent-gain",
    ] {
        assert!(help.contains(needle), "help lacks {needle}:\n{help}");
    }
}

#[test]
fn analyses_a_probes_file() {
    let (_dir, input, out) = setup(false);
    let o = run(&[input.as_os_str(), "-o".as_ref(), out.as_os_str()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.is_empty(), "unexpected notes: {stderr}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("spin-up 10 s") && stdout.contains("wrote"), "{stdout}");
    assert_eq!(listing(&out), ["spectra.parquet", "stats.parquet"]);

    let (rows, metadata) = read_stats(&out.join("stats.parquet"));
    assert!((stat(&rows, "peak_f", "eta_up", None) - 0.1).abs() < 0.005);
    assert!((stat(&rows, "A1", "eta_up", None) - 0.02).abs() < 0.02 * 0.02);
    assert!((stat(&rows, "A2/A1", "eta_up", None) - 0.18).abs() < 0.02 * 0.18);
    assert!((stat(&rows, "A3/A1", "eta_up", None) - 0.35).abs() < 0.02 * 0.35);
    assert!((stat(&rows, "mean", "eta_up", None) - 0.3).abs() < 1e-9);
    assert!(stat(&rows, "r(p,u)", "p,u", Some(0.07)) < -0.95);
    assert!(stat(&rows, "r(p,v)", "p,v", Some(0.07)).abs() < 0.1);
    assert!(rows.iter().all(|r| r.1 != "jump_type"));
    assert_eq!(metadata["spin_up"], "10");
    assert_eq!(metadata["window"], "hann");
    let df: f64 = metadata["df"].parse().unwrap();
    assert!((df - 0.005).abs() < 1e-15, "{df}");
}

#[test]
fn window_none_and_explicit_spin_up() {
    let (_dir, input, out) = setup(false);
    let o = run(&[
        input.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--window".as_ref(),
        "none".as_ref(),
        "--spin-up".as_ref(),
        "30".as_ref(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, metadata) = read_stats(&out.join("stats.parquet"));
    assert_eq!(metadata["window"], "none");
    assert_eq!(metadata["spin_up"], "30");
    assert_eq!(metadata["spin_up_source"], "--spin-up");
    let df: f64 = metadata["df"].parse().unwrap();
    assert!((df - 1.0 / 180.0).abs() < 1e-15, "{df}");
}

#[test]
fn max_frequency_bounds_the_peak_search() {
    let (_dir, input, out) = setup(false);
    let args = |hz: &str| {
        let mut a = vec![input.as_os_str().to_owned(), "-o".into(), out.as_os_str().to_owned()];
        a.push(format!("--max-frequency={hz}").into());
        a
    };
    let o = binary().args(args("0.5")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (rows, metadata) = read_stats(&out.join("stats.parquet"));
    assert_eq!(metadata["peak_search_max_hz"], "0.5");
    // v is a 0.84 Hz sine: outside the band, so its peak is not it.
    assert!(stat(&rows, "peak_f", "v", Some(0.07)) <= 0.5);
    // eta_up's 0.1 Hz wave is inside; its harmonics at 0.2 and 0.3 Hz too.
    assert!((stat(&rows, "peak_f", "eta_up", None) - 0.1).abs() < 0.005);
    assert!((stat(&rows, "A3/A1", "eta_up", None) - 0.35).abs() < 0.02 * 0.35);
    for bad in ["0", "-1", "nan"] {
        let o = binary().args(args(bad)).output().unwrap();
        assert!(!o.status.success(), "--max-frequency {bad} accepted");
        let stderr = String::from_utf8(o.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains("--max-frequency"), "{stderr}");
    }
}

#[test]
fn irregular_sampling_is_noted_on_stderr() {
    let (_dir, input, out) = setup(true);
    let o = run(&[input.as_os_str(), "-o".as_ref(), out.as_os_str()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("resampled") && stderr.contains("eta_up"), "{stderr}");
    let (rows, _) = read_stats(&out.join("stats.parquet"));
    assert!((stat(&rows, "peak_f", "eta_up", None) - 0.1).abs() < 0.005);
}

/// Runs the binary on a bad input and returns its one-line error.
fn refused(input: &Path, out: &Path) -> String {
    let o = run(&[input.as_os_str(), "-o".as_ref(), out.as_os_str()]);
    assert!(!o.status.success());
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains(&input.display().to_string()), "{stderr}");
    stderr
}

#[test]
fn bad_inputs_are_refused_and_old_outputs_kept() {
    let (dir, input, out) = setup(false);
    assert!(run(&[input.as_os_str(), "-o".as_ref(), out.as_os_str()])
        .status
        .success());
    let before = std::fs::read(out.join("stats.parquet")).unwrap();

    // No `value` column.
    let no_value = dir.path().join("no_value.parquet");
    write(
        &no_value,
        Schema::new(vec![
            Field::new("signal", DataType::Utf8, false),
            Field::new("d", DataType::Float64, true),
            Field::new("t", DataType::Float64, false),
        ]),
        vec![
            Arc::new(StringArray::from(vec!["p"])),
            Arc::new(Float64Array::from(vec![Some(0.1)])),
            Arc::new(Float64Array::from(vec![0.0])),
        ],
        &[],
    );
    let msg = refused(&no_value, &out);
    assert!(msg.contains("missing column `value`"), "{msg}");

    // `t` stored as text.
    let text_t = dir.path().join("text_t.parquet");
    write(
        &text_t,
        Schema::new(vec![
            Field::new("signal", DataType::Utf8, false),
            Field::new("d", DataType::Float64, true),
            Field::new("t", DataType::Utf8, false),
            Field::new("value", DataType::Float64, false),
        ]),
        vec![
            Arc::new(StringArray::from(vec!["p"])),
            Arc::new(Float64Array::from(vec![Some(0.1)])),
            Arc::new(StringArray::from(vec!["0.0"])),
            Arc::new(Float64Array::from(vec![1.0])),
        ],
        &[],
    );
    let msg = refused(&text_t, &out);
    assert!(msg.contains("column `t` has type Utf8"), "{msg}");

    // Truncated file.
    let bytes = std::fs::read(&input).unwrap();
    let cut = dir.path().join("cut.parquet");
    std::fs::write(&cut, &bytes[..bytes.len() - 100]).unwrap();
    let msg = refused(&cut, &out);
    assert!(msg.contains("not a readable parquet file"), "{msg}");

    // Spin-up past the end: every series is empty.
    let o = run(&[
        input.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--spin-up".as_ref(),
        "1e6".as_ref(),
    ]);
    assert!(!o.status.success());
    let msg = String::from_utf8(o.stderr).unwrap();
    assert!(msg.contains("no samples at t >= spin-up"), "{msg}");

    assert_eq!(std::fs::read(out.join("stats.parquet")).unwrap(), before);
    assert_eq!(listing(&out), ["spectra.parquet", "stats.parquet"]);
}
