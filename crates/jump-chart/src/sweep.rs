//! The jump type against the tailwater: one test run at several tailwater
//! depths (`sph-run cases/T6.toml --set scene.tailwater_depth=Y`, or
//! `make tailwater-sweep`), each run's shares of A-jump, wave-jump and
//! B-jump frames (jump-probe's `fraction_*` metadata) drawn against
//! yt/y1, one panel per test, beside the laboratory's tailwater (Table 1)
//! and four marks of the momentum balance at the run's F1 and s/y1
//! ([`regime`](crate::regime); k is the face's load in units of the B-jump
//! limit's, hydrostatic from the upstream surface):
//! - k = 0, Belanger's conjugate of the upstream stream: the face carries
//!   nothing, as under a nappe with an empty corner;
//! - k = S / (2 + S), the most a pool standing no higher than the step's
//!   edge can carry (its own hydrostatic load, rho g s^2 / 2, against the
//!   limit's rho g s (2 y1 + s) / 2). A B-jump whose corner under the
//!   nappe holds such a pool, or none, balances only below this tailwater;
//!   above it the corner must be under pressure from above;
//! - the B-jump limit (k = 1) and the A-jump limit.
//!
//! A second figure puts every case on one axis: the share of B-jump
//! frames against the face load k the balance needs at the run's
//! tailwater ([`face_load_needed`]), with each test's k at Table 1's
//! tailwater marked, where the laboratory saw its type.
//!
//! A run whose mean toe lies more than [`SWEPT_DISTANCE`] downstream of
//! the drop has lost its jump to the outflow: its frames' types describe
//! no jump at the drop, so it is drawn as a cross ("swept downstream")
//! instead of on the share lines.
//!
//! A run folder is read from its `run.json` (`case`, and y1, V1, yt and
//! the drop height under `geometry.channel`) and `probes.parquet`
//! (metadata). `sweep.csv` lists the same points.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::paper::{test_named, GRAVITY};
use crate::probes::{read_probes_metadata, RUN_LABEL_KEY};
use crate::regime::{a_jump_limit, b_jump_limit, face_load_needed};
use crate::report::cases::read_run_json;
use crate::svg::{draw_axes, draw_legend, render, Area, Chart, DrawResult, CAPTION_FONT, COLOURS};

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The case the run was made from (run.json's `case`), e.g. `T6`.
    pub case: String,
    /// The run folder.
    pub run: PathBuf,
    /// Inflow depth [m] and velocity [m/s], tailwater depth [m], drop height [m].
    pub y1: f64,
    pub v1: f64,
    pub yt: f64,
    pub step_height: f64,
    /// Station of the drop [m] (None on a flat bed).
    pub step_x: Option<f64>,
    /// Shares of the frames after the spin-up: A-jump, wave jump, B-jump.
    pub shares: [f64; 3],
    /// jump-probe's run label.
    pub label: String,
    /// Changes of type after the debounce.
    pub alternations: Option<f64>,
    /// Time-averaged toe position [m].
    pub mean_toe: Option<f64>,
}

impl SweepPoint {
    /// F1 = V1 / sqrt(g y1).
    pub fn froude(&self) -> f64 {
        self.v1 / (GRAVITY * self.y1).sqrt()
    }

    /// yt / y1.
    pub fn tailwater_ratio(&self) -> f64 {
        self.yt / self.y1
    }

    /// s / y1.
    pub fn relative_drop(&self) -> f64 {
        self.step_height / self.y1
    }

    /// The face load the momentum balance needs at this tailwater.
    pub fn face_load_needed(&self) -> f64 {
        face_load_needed(self.froude(), self.relative_drop(), self.tailwater_ratio())
    }

    /// Whether the jump was swept downstream, away from the drop (see the module doc).
    pub fn swept(&self) -> bool {
        matches!((self.mean_toe, self.step_x), (Some(toe), Some(x)) if toe > x + SWEPT_DISTANCE)
    }

    /// The run's tailwater over Table 1's, for a case named after a test.
    pub fn table_fraction(&self) -> Option<f64> {
        test_named(&self.case).map(|t| self.yt / t.yt)
    }
}

/// How far downstream of the drop a mean toe marks a swept-out jump [m]:
/// the B-jumps of the sweep stand 0.1-0.3 m past the drop, the jump that
/// left T7 at 0.90 yt at 1.4 m.
pub const SWEPT_DISTANCE: f64 = 0.5;

/// The shares' metadata keys, in the order of [`SweepPoint::shares`].
pub const SHARE_KEYS: [&str; 3] = ["fraction_a_jump", "fraction_wave_jump", "fraction_b_jump"];

fn bad(path: &Path, key: &str, message: impl Into<String>) -> Error {
    Error::BadKey {
        path: path.to_path_buf(),
        key: key.to_string(),
        message: message.into(),
    }
}

/// Reads the sweep point of the run folder `dir`.
pub fn read_point(dir: &Path) -> Result<SweepPoint> {
    let run = read_run_json(&dir.join("run.json"))?;
    let case = run
        .value
        .get("case")
        .and_then(serde_json::Value::as_str)
        .ok_or_else(|| bad(&run.path, "case", "missing or not a string"))?
        .to_string();
    let channel = run
        .geometry()?
        .and_then(|g| g.channel)
        .ok_or_else(|| bad(&run.path, "geometry.channel", "missing: not a channel run"))?;
    let need = |v: Option<f64>, key: &str| {
        v.filter(|x| x.is_finite() && *x > 0.0)
            .ok_or_else(|| bad(&run.path, &format!("geometry.channel.{key}"), "missing or not positive"))
    };
    let (y1, v1, yt) = (
        need(channel.y1, "y1")?,
        need(channel.v1, "v1")?,
        need(channel.yt, "yt")?,
    );
    let step_height = channel.step_height.unwrap_or(0.0);
    let probes = dir.join("probes.parquet");
    let meta = read_probes_metadata(&probes)?;
    let number = |key: &str| -> Result<Option<f64>> {
        meta.get(key)
            .map(|v| {
                v.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(&probes, key, format!("`{v}` is not a number")))
            })
            .transpose()
    };
    let mut shares = [0.0; 3];
    for (share, key) in shares.iter_mut().zip(SHARE_KEYS) {
        *share = number(key)?.ok_or_else(|| bad(&probes, key, "missing (jump-probe writes it)"))?;
    }
    let label = meta
        .get(RUN_LABEL_KEY)
        .cloned()
        .ok_or_else(|| bad(&probes, RUN_LABEL_KEY, "missing (jump-probe writes it)"))?;
    Ok(SweepPoint {
        case,
        run: dir.to_path_buf(),
        y1,
        v1,
        yt,
        step_height,
        step_x: channel.step_x,
        shares,
        label,
        alternations: number("alternations")?,
        mean_toe: number("mean_toe_x")?,
    })
}

/// The sweep points under `dirs`: each is a run folder (it has a run.json)
/// or a folder of run folders (those of its subfolders that have both a
/// run.json and a probes.parquet). Sorted by case, then tailwater.
pub fn read_sweep(dirs: &[PathBuf]) -> Result<Vec<SweepPoint>> {
    let mut points = Vec::new();
    for dir in dirs {
        if dir.join("run.json").is_file() {
            points.push(read_point(dir)?);
            continue;
        }
        let entries = std::fs::read_dir(dir).map_err(|error| Error::Open {
            path: dir.clone(),
            error,
        })?;
        let mut runs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join("run.json").is_file() && p.join("probes.parquet").is_file())
            .collect();
        runs.sort();
        for run in runs {
            points.push(read_point(&run)?);
        }
    }
    points.sort_by(|a, b| a.case.cmp(&b.case).then(a.yt.total_cmp(&b.yt)));
    Ok(points)
}

/// Header of [`sweep_csv`].
pub const CSV_HEADER: &str = "case,run,y1_m,v1_m_s,F1,yt_m,yt_over_y1,yt_over_table,k_needed,a_share,wave_share,b_share,label,alternations,mean_toe_m,swept";

/// The points as CSV, one line each.
pub fn sweep_csv(points: &[SweepPoint]) -> String {
    let opt = |v: Option<f64>, digits: usize| v.map_or(String::new(), |x| format!("{x:.digits$}"));
    let mut text = format!("{CSV_HEADER}\n");
    for p in points {
        text += &format!(
            "{},{},{:.4},{:.3},{:.3},{:.4},{:.3},{},{:.3},{:.3},{:.3},{:.3},{},{},{},{}\n",
            p.case,
            p.run.display(),
            p.y1,
            p.v1,
            p.froude(),
            p.yt,
            p.tailwater_ratio(),
            opt(p.table_fraction(), 3),
            p.face_load_needed(),
            p.shares[0],
            p.shares[1],
            p.shares[2],
            p.label,
            opt(p.alternations, 0),
            opt(p.mean_toe, 3),
            p.swept(),
        );
    }
    text
}

/// A vertical mark of a panel: the laboratory's tailwater or a momentum limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub label: String,
    pub tailwater_ratio: f64,
}

/// The marks of a panel at the sweep's F1 and s/y1 (those of its first
/// run) and, for a Table 1 test, its tailwater and observed type.
pub fn marks(first: &SweepPoint) -> Vec<Mark> {
    let (f1, s) = (first.froude(), first.relative_drop());
    let pool = s / (2.0 + s);
    let mut marks: Vec<Mark> = [
        ("k = 0".to_string(), b_jump_limit(f1, s, 0.0)),
        (format!("pool to the edge, k = {pool:.2}"), b_jump_limit(f1, s, pool)),
        ("B-jump limit, k = 1".to_string(), b_jump_limit(f1, s, 1.0)),
        ("A-jump limit".to_string(), a_jump_limit(f1, s)),
    ]
    .into_iter()
    .filter_map(|(label, y)| {
        y.map(|y| Mark {
            label,
            tailwater_ratio: y,
        })
    })
    .collect();
    if let Some(t) = test_named(&first.case) {
        marks.push(Mark {
            label: format!("Table 1: {}", t.observed),
            tailwater_ratio: t.tailwater_ratio(),
        });
    }
    marks
}

/// Title of the sweep figure.
pub const TITLE: &str = "Jump type against the tailwater (model runs at several yt)";
/// Axis descriptions.
pub const X_DESC: &str = "tailwater ratio yt/y1 [-]";
pub const Y_DESC: &str = "share of frames [%]";
/// Names and colours of the three shares.
pub const SHARES: [(&str, RGBColor); 3] = [
    ("A-jump", COLOURS[0]),
    ("wave jump", COLOURS[1]),
    ("B-jump", COLOURS[2]),
];
/// Colour of the marks.
pub const MARK_COLOUR: RGBColor = RGBColor(90, 90, 90);

/// The cases of `points`, each once, in the order they first appear.
fn cases(points: &[SweepPoint]) -> Vec<&str> {
    let mut cases: Vec<&str> = Vec::new();
    for p in points {
        if !cases.contains(&p.case.as_str()) {
            cases.push(&p.case);
        }
    }
    cases
}

/// Draws the sweep: one panel per case (in the points' order).
pub fn sweep_svg(points: &[SweepPoint]) -> Result<String> {
    let cases = cases(points);
    let height = 120 + 330 * cases.len().max(1) as u32;
    render(TITLE, (1000, height), |area| {
        for (panel, case) in area.split_evenly((cases.len().max(1), 1)).iter().zip(&cases) {
            let runs: Vec<&SweepPoint> = points.iter().filter(|p| p.case == *case).collect();
            draw_panel(panel, case, &runs)?;
        }
        Ok(())
    })
}

fn draw_panel(area: &Area, case: &str, runs: &[&SweepPoint]) -> DrawResult {
    let first = runs[0];
    let marks = marks(first);
    let ys = runs.iter().map(|p| p.tailwater_ratio());
    let lo = ys.clone().fold(f64::INFINITY, f64::min).min(marks[0].tailwater_ratio);
    let hi = ys.fold(f64::NEG_INFINITY, f64::max);
    let hi = marks.iter().map(|m| m.tailwater_ratio).fold(hi, f64::max);
    // The right margin leaves room for the last mark's label.
    let pad = 0.04 * (hi - lo).max(0.1);
    let right = 0.12 * (hi - lo).max(0.1);
    let caption = format!(
        "{case}: F1 = {:.2}, s/y1 = {:.2}, {} runs",
        first.froude(),
        first.relative_drop(),
        runs.len()
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, CAPTION_FONT)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d((lo - pad)..(hi + right), 0.0..105.0)?;
    draw_axes(&mut chart, X_DESC, Y_DESC)?;
    for (k, m) in marks.iter().enumerate() {
        // Labels stagger down the panel so that close marks stay legible.
        draw_vertical(
            &mut chart,
            m.tailwater_ratio,
            &m.label,
            100.0 - 9.0 * k as f64,
            MARK_COLOUR,
        )?;
    }
    for (k, (name, colour)) in SHARES.iter().enumerate() {
        let line: Vec<(f64, f64)> = runs
            .iter()
            .filter(|p| !p.swept())
            .map(|p| (p.tailwater_ratio(), 100.0 * p.shares[k]))
            .collect();
        let colour = *colour;
        chart
            .draw_series(LineSeries::new(line.clone(), colour.stroke_width(2)))?
            .label(*name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        chart.draw_series(line.iter().map(|&c| Circle::new(c, 4, colour.filled())))?;
    }
    let swept: Vec<f64> = runs.iter().filter(|p| p.swept()).map(|p| p.tailwater_ratio()).collect();
    draw_swept(&mut chart, &swept)?;
    draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
    Ok(())
}

/// A dashed vertical line at `x` over the panel's height (0-105 %),
/// labelled `label` at height `y` [%].
fn draw_vertical(chart: &mut Chart, x: f64, label: &str, y: f64, colour: RGBColor) -> DrawResult {
    chart.draw_series(DashedLineSeries::new(
        vec![(x, 0.0), (x, 105.0)],
        5,
        4,
        colour.stroke_width(1),
    ))?;
    chart.draw_series(std::iter::once(Text::new(
        label.to_string(),
        (x, y),
        ("sans-serif", 12).into_font().color(&colour),
    )))?;
    Ok(())
}

/// Crosses at half height for the runs whose jump was swept downstream, at
/// `xs`, named once (beside the leftmost: their labels would overlap).
fn draw_swept(chart: &mut Chart, xs: &[f64]) -> DrawResult {
    for &x in xs {
        chart.draw_series(std::iter::once(Cross::new((x, 50.0), 7, MARK_COLOUR.stroke_width(2))))?;
    }
    if let Some(x) = xs.iter().copied().reduce(f64::min) {
        chart.draw_series(std::iter::once(Text::new(
            "swept downstream",
            (x, 44.0),
            ("sans-serif", 12).into_font().color(&MARK_COLOUR),
        )))?;
    }
    Ok(())
}

/// Title of the face-load figure.
pub const LOAD_TITLE: &str = "B-jump frames against the face load the momentum balance needs";
/// Its x axis.
pub const LOAD_X_DESC: &str = "face load needed at the run's tailwater, k [-] (1 = B-jump limit)";
/// Its y axis.
pub const LOAD_Y_DESC: &str = "B-jump frames [%]";

/// Draws every case's B-jump share against the face load needed, one line
/// per case, with each test's load at Table 1's tailwater marked.
pub fn load_svg(points: &[SweepPoint]) -> Result<String> {
    render(LOAD_TITLE, (1000, 560), |area| draw_load(area, points))
}

fn draw_load(area: &Area, points: &[SweepPoint]) -> DrawResult {
    let cases = cases(points);
    // Each Table 1 test's observed type and the load its balance needs there.
    let table = |case: &str| {
        test_named(case).map(|t| {
            (
                t.observed,
                face_load_needed(t.froude(), t.relative_drop(), t.tailwater_ratio()),
            )
        })
    };
    let ks = points
        .iter()
        .map(SweepPoint::face_load_needed)
        .chain(cases.iter().filter_map(|c| table(c)).map(|t| t.1));
    let (lo, hi) = ks.fold((0.0f64, 1.0f64), |(lo, hi), k| (lo.min(k), hi.max(k)));
    let pad = 0.04 * (hi - lo);
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d((lo - pad)..(hi + 3.0 * pad), 0.0..105.0)?;
    draw_axes(&mut chart, LOAD_X_DESC, LOAD_Y_DESC)?;
    for (n, case) in cases.iter().enumerate() {
        let colour = COLOURS[n % COLOURS.len()];
        let mut line: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.case == *case && !p.swept())
            .map(|p| (p.face_load_needed(), 100.0 * p.shares[2]))
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(line.clone(), colour.stroke_width(2)))?
            .label(case.to_string())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        chart.draw_series(line.iter().map(|&c| Circle::new(c, 4, colour.filled())))?;
        if let Some((observed, k)) = table(case) {
            let label = format!("{case}, Table 1: {observed}");
            draw_vertical(&mut chart, k, &label, 60.0 - 8.0 * n as f64, colour)?;
        }
    }
    let swept: Vec<f64> = points
        .iter()
        .filter(|p| p.swept())
        .map(SweepPoint::face_load_needed)
        .collect();
    draw_swept(&mut chart, &swept)?;
    draw_vertical(&mut chart, 1.0, "B-jump limit, k = 1", 100.0, MARK_COLOUR)?;
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{probes_rows, write_long, Svg};

    /// A run folder of case `case` at tailwater `yt` with the given shares
    /// (mean toe 0.61 m, 0.11 m past the drop).
    fn run_fixture(dir: &Path, case: &str, yt: f64, shares: [&str; 3]) {
        run_fixture_with_toe(dir, case, yt, shares, "0.61");
    }

    fn run_fixture_with_toe(dir: &Path, case: &str, yt: f64, shares: [&str; 3], mean_toe: &str) {
        std::fs::create_dir_all(dir).unwrap();
        std::fs::write(
            dir.join("run.json"),
            format!(
                r#"{{"case":"{case}","geometry":{{"walls":[],"channel":{{"bed_lower":0.0,"yt":{yt},
                    "y1":0.0378,"v1":1.79,"step_height":0.032,"step_x":0.5,"spacing":0.01}}}}}}"#
            ),
        )
        .unwrap();
        write_long(
            &dir.join("probes.parquet"),
            &probes_rows(&[0.07], 3),
            "t",
            "value",
            &[
                ("run_label", "wave jump"),
                (SHARE_KEYS[0], shares[0]),
                (SHARE_KEYS[1], shares[1]),
                (SHARE_KEYS[2], shares[2]),
                ("alternations", "2"),
                ("mean_toe_x", mean_toe),
            ],
        );
    }

    /// T6's marks: Belanger's conjugate of its stream (F1 = 2.94) at
    /// 0.139 m = 3.69 y1; the B-jump limit 4.05 and the A-jump limit 4.66
    /// of DIGEST.md's table; the pool to the edge between k = 0 and 1.
    #[test]
    fn marks_of_t6_follow_the_momentum_balance() {
        let dir = tempfile::tempdir().unwrap();
        run_fixture(dir.path(), "T6", 0.1449, ["0", "0.6", "0.4"]);
        let p = read_point(dir.path()).unwrap();
        assert!((p.table_fraction().unwrap() - 0.9).abs() < 1e-3);
        let m = marks(&p);
        let y = |prefix: &str| m.iter().find(|m| m.label.starts_with(prefix)).unwrap().tailwater_ratio;
        let belanger = 0.5 * ((1.0 + 8.0 * p.froude().powi(2)).sqrt() - 1.0);
        assert!((y("k = 0") - belanger).abs() < 1e-9 && (belanger - 3.69).abs() < 0.01);
        assert!((y("B-jump limit") - 4.05).abs() < 0.02);
        assert!((y("A-jump limit") - 4.66).abs() < 0.02);
        assert!(y("k = 0") < y("pool") && y("pool") < y("B-jump limit"));
        // The pool's mark is where the balance needs its load.
        let pool = p.relative_drop() / (2.0 + p.relative_drop());
        assert!((face_load_needed(p.froude(), p.relative_drop(), y("pool")) - pool).abs() < 1e-9);
        assert!((y("Table 1") - 4.26).abs() < 0.01);
    }

    #[test]
    fn sweep_reads_a_folder_of_runs_in_tailwater_order_and_draws_one_panel_per_case() {
        let dir = tempfile::tempdir().unwrap();
        run_fixture(&dir.path().join("T6-yt0.95"), "T6", 0.153, ["0", "1", "0"]);
        run_fixture(&dir.path().join("T6-yt0.90"), "T6", 0.1449, ["0", "0.6", "0.4"]);
        run_fixture(&dir.path().join("T7-yt0.90"), "T7", 0.151, ["0.1", "0.2", "0.7"]);
        // A run whose jump left for the outflow (mean toe 1.9 m, the drop at 0.5 m).
        run_fixture_with_toe(&dir.path().join("T7-yt0.88"), "T7", 0.1477, ["0", "1", "0"], "1.9");
        std::fs::create_dir_all(dir.path().join("unfinished")).unwrap();
        let points = read_sweep(&[dir.path().to_path_buf()]).unwrap();
        let names: Vec<(&str, f64)> = points.iter().map(|p| (p.case.as_str(), p.yt)).collect();
        assert_eq!(names, [("T6", 0.1449), ("T6", 0.153), ("T7", 0.1477), ("T7", 0.151)]);
        let swept: Vec<bool> = points.iter().map(SweepPoint::swept).collect();
        assert_eq!(swept, [false, false, true, false]);
        let csv = sweep_csv(&points);
        assert_eq!(csv.lines().next().unwrap(), CSV_HEADER);
        let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(row.len(), CSV_HEADER.split(',').count());
        assert_eq!(
            (row[0], row[7], row[11], row[13], row[14], row[15]),
            ("T6", "0.900", "0.400", "2", "0.610", "false")
        );
        assert!(csv.lines().nth(3).unwrap().ends_with(",1.900,true"));

        let svg = Svg::parse(sweep_svg(&points).unwrap());
        svg.assert_title(TITLE);
        svg.assert_text(X_DESC);
        svg.assert_text(Y_DESC);
        svg.assert_text("T6: F1 = 2.94, s/y1 = 0.85, 2 runs");
        svg.assert_text("Table 1: B-jump");
        // A marker per run and share, but none for the swept run: a cross.
        for (_, colour) in SHARES {
            assert_eq!(svg.circles_coloured(colour), 3, "{colour:?}");
        }
        assert_eq!(svg.texts().iter().filter(|t| *t == "swept downstream").count(), 1);

        // The load figure: a line per case, a marker per run, each test's
        // Table 1 load marked; T6 at 0.90 yt needs k = 0.38.
        assert!(
            (points[0].face_load_needed() - 0.38).abs() < 0.01,
            "{}",
            points[0].face_load_needed()
        );
        let svg = Svg::parse(load_svg(&points).unwrap());
        svg.assert_title(LOAD_TITLE);
        svg.assert_text(LOAD_X_DESC);
        svg.assert_text(LOAD_Y_DESC);
        svg.assert_text("T6, Table 1: B-jump");
        svg.assert_text("T7, Table 1: B-jump");
        assert_eq!(svg.circles_coloured(COLOURS[0]), 2);
        assert_eq!(svg.circles_coloured(COLOURS[1]), 1);
        assert_eq!(svg.texts().iter().filter(|t| *t == "swept downstream").count(), 1);
    }

    #[test]
    fn a_run_without_shares_or_geometry_is_one_error_naming_file_and_key() {
        let dir = tempfile::tempdir().unwrap();
        run_fixture(dir.path(), "T6", 0.1449, ["0", "x", "0.4"]);
        let e = read_point(dir.path()).unwrap_err().to_string();
        assert!(
            e.contains("probes.parquet") && e.contains("fraction_wave_jump") && e.contains("`x`"),
            "{e}"
        );
        std::fs::write(dir.path().join("run.json"), r#"{"case":"T6","geometry":{"walls":[]}}"#).unwrap();
        let e = read_point(dir.path()).unwrap_err().to_string();
        assert!(e.contains("run.json") && e.contains("geometry.channel"), "{e}");
        assert_eq!(e.lines().count(), 1);
    }
}
