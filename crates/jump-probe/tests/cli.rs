//! Runs the `jump-probe` binary on small frames files written here.

use std::collections::{BTreeSet, HashMap};
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;

use arrow::array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array};
use arrow::datatypes::{DataType, Field, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use parquet::format::KeyValue;

const GEOMETRY: &str = r#"{"walls":[{"points":[[-0.1,0.03],[0.5,0.03],[0.5,0.0],[2.1,0.0]],"slip":"no_slip"}],
"periodic_x":null,"periodic_y":null,"bounds":[[-0.2,-0.1],[2.2,0.5]],"reference_length":0.04,
"channel":{"x_inflow":0.0,"x_outflow":2.0,"bed_lower":0.0,"step_x":0.5,"step_height":0.03,
"y1":0.04,"v1":1.9,"yt":0.16,"vt":0.475,"spacing":0.01,"h":0.015}}"#;

const SPACING: f64 = 0.01;
const STEP_X: f64 = 0.5;
const STEP_H: f64 = 0.03;
const Y1: f64 = 0.04;
const YT: f64 = 0.16;

fn binary() -> Command {
    Command::new(env!("CARGO_BIN_EXE_jump-probe"))
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    binary().args(args).output().expect("binary runs")
}

/// Which columns to write and how.
#[derive(Clone, Copy, PartialEq)]
enum Variant {
    Good,
    NoVort,
    TextX,
}

/// Frames of a jump with its toe at the drop, tailwater at rest below the
/// drop, and a solid-body roller beside the drop's face, clockwise (wave
/// jump) in frames 0, 1, 4, 5 and anti-clockwise (B-jump) in frames 2, 3;
/// frames every 0.5 s, hydrostatic pressure.
fn write_frames(path: &Path, variant: Variant, metadata: &[(&str, &str)]) {
    let (mut t, mut id, mut x, mut y, mut u, mut v, mut p, mut rho, mut vort) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for frame in 0..6 {
        let omega = if frame == 2 || frame == 3 { 8.0 } else { -8.0 };
        let mut n = 0u32;
        for i in 0..200 {
            let xi = (f64::from(i) + 0.5) * SPACING;
            let bed = if xi < STEP_X { STEP_H } else { 0.0 };
            let top = if xi < STEP_X { STEP_H + Y1 } else { YT };
            let mut k = 0;
            loop {
                let yk = bed + (f64::from(k) + 0.5) * SPACING;
                if yk >= top - 1e-9 {
                    break;
                }
                let (xc, yc, r) = (0.7, 0.08, 0.068);
                let in_roller = (xi - xc).powi(2) + (yk - yc).powi(2) < r * r;
                let (ui, vi, wi) = if xi < STEP_X {
                    (1.9, 0.0, 0.0)
                } else if in_roller {
                    (-omega * (yk - yc), omega * (xi - xc), 2.0 * omega)
                } else {
                    (0.0, 0.0, 0.0)
                };
                t.push(0.5 * f64::from(frame));
                id.push(n);
                x.push(xi);
                y.push(yk);
                u.push(ui);
                v.push(vi);
                p.push(1000.0 * 9.81 * (top - yk));
                rho.push(1000.0);
                vort.push(wi);
                n += 1;
                k += 1;
            }
        }
    }
    let f = |name: &str| Field::new(name, DataType::Float64, false);
    let mut fields = vec![f("t"), Field::new("id", DataType::UInt32, false)];
    let mut columns: Vec<ArrayRef> = vec![Arc::new(Float64Array::from(t)), Arc::new(UInt32Array::from(id))];
    if variant == Variant::TextX {
        fields.push(Field::new("x", DataType::Utf8, false));
        columns.push(Arc::new(StringArray::from_iter_values(x.iter().map(|v| v.to_string()))));
    } else {
        fields.push(f("x"));
        columns.push(Arc::new(Float64Array::from(x)));
    }
    for (name, values) in [("y", y), ("u", u), ("v", v), ("p", p), ("rho", rho)] {
        fields.push(f(name));
        columns.push(Arc::new(Float64Array::from(values)));
    }
    if variant != Variant::NoVort {
        fields.push(f("vort"));
        columns.push(Arc::new(Float64Array::from(vort)));
    }
    let batch = RecordBatch::try_new(Arc::new(Schema::new(fields)), columns).unwrap();
    let props = WriterProperties::builder()
        .set_max_row_group_size(4096)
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

fn good_metadata() -> Vec<(&'static str, &'static str)> {
    vec![
        ("case", "name = \"T-test\"\n[channel]\ny1 = 0.04\n"),
        ("case_name", "T-test"),
        ("version", "0.1.0"),
        ("git_revision", "abc123"),
        ("units", r#"{"t":"s","x":"m"}"#),
        ("geometry", GEOMETRY),
    ]
}

type Rows = Vec<(String, Option<f64>, f64, f64)>;

fn read_probes(path: &Path) -> (Vec<String>, Rows, HashMap<String, String>) {
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap()).unwrap();
    let metadata = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .into_iter()
        .flatten()
        .filter_map(|kv| Some((kv.key.clone(), kv.value.clone()?)))
        .collect();
    let schema = builder.schema().clone();
    let columns: Vec<String> = schema
        .fields()
        .iter()
        .map(|f| format!("{}:{}:{}", f.name(), f.data_type(), f.is_nullable()))
        .collect();
    let mut rows = Vec::new();
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        let s = batch.column(0).as_any().downcast_ref::<StringArray>().unwrap();
        let f = |i: usize| batch.column(i).as_any().downcast_ref::<Float64Array>().unwrap();
        let (d, t, v) = (f(1), f(2), f(3));
        for i in 0..batch.num_rows() {
            rows.push((
                s.value(i).to_string(),
                (!d.is_null(i)).then(|| d.value(i)),
                t.value(i),
                v.value(i),
            ));
        }
    }
    (columns, rows, metadata)
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

fn setup() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("frames.parquet");
    write_frames(&input, Variant::Good, &good_metadata());
    let out = dir.path().join("out").join("probes.parquet");
    (dir, input, out)
}

#[test]
fn help_documents_the_options() {
    let out = run(&["--help".as_ref()]);
    assert!(out.status.success());
    let help = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "FRAMES.parquet",
        "--output",
        "--distances",
        "0.07,0.10,0.20,0.26,1.00",
        "--spin-up",
        "[default: 10]",
        "jump_type",
        "colour function",
    ] {
        assert!(help.contains(needle), "help lacks {needle}:\n{help}");
    }
}

#[test]
fn writes_the_probe_table() {
    let (_dir, input, out) = setup();
    let o = run(&[
        input.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--distances".as_ref(),
        "0.07,0.2,0.26".as_ref(),
        "--spin-up".as_ref(),
        "0".as_ref(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.is_empty(), "unexpected notes: {stderr}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("run label B-wave") && stdout.contains("wrote"),
        "{stdout}"
    );
    assert_eq!(listing(out.parent().unwrap()), ["probes.parquet"]);

    let (columns, rows, metadata) = read_probes(&out);
    assert_eq!(
        columns,
        [
            "signal:Utf8:false",
            "d:Float64:true",
            "t:Float64:false",
            "value:Float64:false"
        ]
    );
    let keys: BTreeSet<(String, Option<String>)> =
        rows.iter().map(|r| (r.0.clone(), r.1.map(|d| d.to_string()))).collect();
    let mut expected: BTreeSet<(String, Option<String>)> =
        ["toe_x", "eta_up", "eta_down", "jump_type", "circulation", "face_load"]
            .iter()
            .map(|s| (s.to_string(), None))
            .collect();
    for s in ["p", "u", "v"] {
        for d in ["0.07", "0.2", "0.26"] {
            expected.insert((s.to_string(), Some(d.to_string())));
        }
    }
    assert_eq!(keys, expected);
    assert_eq!(rows.len(), 6 * (6 + 3 * 3));

    let series = |s: &str, d: Option<f64>| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.0 == s && r.1 == d)
            .map(|r| (r.2, r.3))
            .collect()
    };
    let times: Vec<f64> = series("toe_x", None).iter().map(|r| r.0).collect();
    assert_eq!(times, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5]);
    let kinds: Vec<f64> = series("jump_type", None).iter().map(|r| r.1).collect();
    assert_eq!(kinds, [1.0, 1.0, 2.0, 2.0, 1.0, 1.0]);
    for (_, toe) in series("toe_x", None) {
        assert!((toe - STEP_X).abs() <= SPACING, "{toe}");
    }
    for (_, eta) in series("eta_down", None) {
        assert!((eta - YT).abs() < 0.1 * SPACING, "{eta}");
    }
    for (_, eta) in series("eta_up", None) {
        assert!((eta - (STEP_H + Y1)).abs() < 0.1 * SPACING, "{eta}");
    }
    // The solid-body roller's circulation, 2 omega pi r^2 = 0.232 m^2/s
    // (the lattice's 148 particles in the disc, 1.9 % more area), with its
    // sense.
    let exact = 2.0 * 8.0 * std::f64::consts::PI * 0.068_f64.powi(2);
    for ((_, gamma), kind) in series("circulation", None).iter().zip(&kinds) {
        let sense = if *kind == 1.0 { -1.0 } else { 1.0 };
        assert!(
            (gamma - sense * exact).abs() < 0.03 * exact,
            "{gamma} against {}",
            sense * exact
        );
    }
    // The face under the still tailwater loaded hydrostatically from its
    // surface: k = (yt s - s^2 / 2) / (s (2 y1 + s) / 2).
    let k = (YT * STEP_H - STEP_H * STEP_H / 2.0) / (STEP_H * (2.0 * Y1 + STEP_H) / 2.0);
    for (_, load) in series("face_load", None) {
        assert!((load - k).abs() < 1e-9 * k, "{load} against {k}");
    }
    // Hydrostatic bed pressure below the tailwater.
    for (_, p) in series("p", Some(0.2)) {
        assert!((p - 1000.0 * 9.81 * YT).abs() < 1e-6, "{p}");
    }

    assert_eq!(metadata["case_name"], "T-test");
    assert_eq!(metadata["run_label"], "B-wave");
    assert_eq!(metadata["alternations"], "2");
    assert_eq!(metadata["spin_up"], "0");
    assert_eq!(metadata["distances"], "[0.07,0.2,0.26]");
    let mean_toe: f64 = metadata["mean_toe_x"].parse().unwrap();
    assert!((mean_toe - STEP_X).abs() <= SPACING, "{mean_toe}");
    let stations: serde_json::Value = serde_json::from_str(&metadata["stations"]).unwrap();
    let up = stations["eta_up"].as_f64().unwrap();
    let down = stations["eta_down"].as_f64().unwrap();
    assert!((up - 0.5 * mean_toe).abs() < 1e-12, "{up}");
    assert!((down - (mean_toe + 6.0 * YT)).abs() < 1e-12, "{down}");
    let fw: f64 = metadata["fraction_wave_jump"].parse().unwrap();
    let fb: f64 = metadata["fraction_b_jump"].parse().unwrap();
    assert!((fw - 4.0 / 6.0).abs() < 1e-12 && (fb - 2.0 / 6.0).abs() < 1e-12);
    assert_eq!(metadata["fraction_a_jump"], "0");
}

#[test]
fn default_spin_up_is_clamped_and_far_probe_skipped() {
    let (_dir, input, out) = setup();
    let o = run(&[input.as_os_str(), "-o".as_ref(), out.as_os_str()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("spin-up lowered from 10 s to 1.5 s"), "{stderr}");
    let (_, rows, metadata) = read_probes(&out);
    assert!(rows.iter().all(|r| r.2 >= 1.5));
    assert_eq!(metadata["spin_up"], "1.5");
    assert_eq!(metadata["distances"], "[0.07,0.1,0.2,0.26,1.0]");
    let o = run(&[
        input.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--distances".as_ref(),
        "0.1,3".as_ref(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("d = 3 m skipped"), "{stderr}");
    let (_, _, metadata) = read_probes(&out);
    assert_eq!(metadata["distances_skipped"], "[3.0]");
}

/// Runs the binary on a bad input; checks the one-line error names the
/// input, and returns it.
fn refused(input: &Path, out: &Path) -> String {
    let o = run(&[
        input.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--spin-up".as_ref(),
        "0".as_ref(),
    ]);
    assert!(!o.status.success());
    let stderr = String::from_utf8(o.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains(&input.display().to_string()), "{stderr}");
    stderr
}

/// `-o` naming the frames file itself (through another spelling of the
/// path) is refused, and the frames stay as they were.
#[test]
fn the_output_may_not_be_the_input() {
    let (dir, input, _) = setup();
    let before = std::fs::read(&input).unwrap();
    let same = dir.path().join("out/../frames.parquet");
    std::fs::create_dir_all(dir.path().join("out")).unwrap();
    let msg = refused(&input, &same);
    assert!(msg.contains("is the input frames file"), "{msg}");
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn missing_column_is_refused_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("no_vort.parquet");
    write_frames(&input, Variant::NoVort, &good_metadata());
    let out = dir.path().join("probes.parquet");
    let msg = refused(&input, &out);
    assert!(msg.contains("missing column `vort`"), "{msg}");
    assert_eq!(listing(dir.path()), ["no_vort.parquet"]);
}

#[test]
fn missing_geometry_is_refused_without_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("no_geometry.parquet");
    let metadata: Vec<_> = good_metadata().into_iter().filter(|(k, _)| *k != "geometry").collect();
    write_frames(&input, Variant::Good, &metadata);
    let out = dir.path().join("probes.parquet");
    let msg = refused(&input, &out);
    assert!(msg.contains("key-value metadata `geometry` is missing"), "{msg}");
    assert_eq!(listing(dir.path()), ["no_geometry.parquet"]);

    let no_channel = dir.path().join("no_channel.parquet");
    let mut metadata = good_metadata();
    metadata.retain(|(k, _)| *k != "geometry");
    metadata.push(("geometry", r#"{"walls":[],"bounds":[[0,0],[1,1]],"channel":null}"#));
    write_frames(&no_channel, Variant::Good, &metadata);
    let msg = refused(&no_channel, &out);
    assert!(msg.contains("`geometry.channel`"), "{msg}");

    let bad_y1 = dir.path().join("bad_y1.parquet");
    let geometry = GEOMETRY.replace(r#""y1":0.04"#, r#""y1":"deep""#);
    let mut metadata = good_metadata();
    metadata.retain(|(k, _)| *k != "geometry");
    metadata.push(("geometry", &geometry));
    write_frames(&bad_y1, Variant::Good, &metadata);
    let msg = refused(&bad_y1, &out);
    assert!(msg.contains("`geometry.channel.y1`"), "{msg}");
    assert!(!out.exists());
}

#[test]
fn mistyped_and_truncated_files_are_refused_and_old_output_kept() {
    let (dir, input, out) = setup();
    assert!(run(&[input.as_os_str(), "-o".as_ref(), out.as_os_str()])
        .status
        .success());
    let before = std::fs::read(&out).unwrap();

    let text_x = dir.path().join("text_x.parquet");
    write_frames(&text_x, Variant::TextX, &good_metadata());
    let msg = refused(&text_x, &out);
    assert!(msg.contains("column `x` has type Utf8, expected Float64"), "{msg}");

    let bytes = std::fs::read(&input).unwrap();
    for (name, len) in [
        ("cut_end.parquet", bytes.len() - 100),
        ("cut_half.parquet", bytes.len() / 2),
    ] {
        let cut = dir.path().join(name);
        std::fs::write(&cut, &bytes[..len]).unwrap();
        let msg = refused(&cut, &out);
        assert!(msg.contains("not a readable parquet file"), "{msg}");
    }

    let missing = dir.path().join("absent.parquet");
    let msg = refused(&missing, &out);
    assert!(msg.contains("cannot open"), "{msg}");

    assert_eq!(std::fs::read(&out).unwrap(), before);
    assert_eq!(listing(out.parent().unwrap()), ["probes.parquet"]);
}
