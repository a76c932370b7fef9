//! The rows of `results.csv`: every number of DIGEST.md "Results to
//! reproduce" beside the project's, grouped in sections for REPORT.md.

use crate::paper::{
    JumpType, B32_TAP, CORRELATIONS, CORRELATION_STATION, HARMONIC_RATIOS, RESOLUTIONS, STATIONS, T1_PEAK_FREQUENCY,
    TESTS,
};
use crate::regime::face_load_needed;
use crate::stations::station_caption;

use super::cases::CaseData;

/// What the project cell says when there is no number.
pub const NOT_RUN: &str = "not run";
/// The case ran but the file the number comes from is absent.
pub fn not_analysed(file: &str) -> String {
    format!("not analysed (no {file})")
}
/// The file is there but holds no (finite) value.
pub const NO_VALUE: &str = "n/a";

/// One row of results.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultRow {
    /// REPORT.md section (not a CSV column).
    pub section: &'static str,
    pub quantity: String,
    pub test: String,
    pub paper: String,
    pub project: String,
}

/// A paper value as DIGEST.md prints it: at least two decimals (`-0.80`, `1.056`).
pub fn printed(v: f64) -> String {
    let plain = format!("{v}");
    let decimals = plain.split('.').nth(1).map_or(0, str::len);
    if decimals >= 2 {
        plain
    } else {
        format!("{v:.2}")
    }
}

/// Three significant digits.
pub fn sig3(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    let decimals = (2 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

fn case<'a>(cases: &'a [CaseData], name: &str) -> Option<&'a CaseData> {
    cases.iter().find(|c| c.name == name)
}

/// A stats value of `name`, or why there is none.
fn stat(cases: &[CaseData], name: &str, quantity: &str, signal: &str, d: Option<f64>) -> String {
    match case(cases, name) {
        Some(c) if c.was_run() => match &c.stats {
            None => not_analysed("stats.parquet"),
            Some(s) => s.get(quantity, signal, d).map_or_else(|| NO_VALUE.to_string(), sig3),
        },
        _ => NOT_RUN.to_string(),
    }
}

fn stat_value(cases: &[CaseData], name: &str, quantity: &str, signal: &str, d: Option<f64>) -> Option<f64> {
    case(cases, name)?.stats.as_ref()?.get(quantity, signal, d)
}

fn jump_type(cases: &[CaseData], name: &str) -> String {
    match case(cases, name) {
        Some(c) if c.was_run() => match (&c.probes, c.run_label()) {
            (None, _) => not_analysed("probes.parquet"),
            (Some(_), Some(kind)) => kind.to_string(),
            (Some(_), None) => "no run_label".to_string(),
        },
        _ => NOT_RUN.to_string(),
    }
}

/// The share of frames per type from the probes metadata, `A/W/B`.
fn fractions(cases: &[CaseData], name: &str) -> String {
    match case(cases, name) {
        Some(c) if c.was_run() => {
            if c.probes.is_none() {
                return not_analysed("probes.parquet");
            }
            let keys = ["fraction_a_jump", "fraction_wave_jump", "fraction_b_jump"];
            let f: Vec<Option<f64>> = keys.iter().map(|k| c.probes_number(k)).collect();
            if f.iter().all(Option::is_some) {
                f.iter()
                    .map(|v| format!("{:.2}", v.unwrap_or(0.0)))
                    .collect::<Vec<_>>()
                    .join("/")
            } else {
                NO_VALUE.to_string()
            }
        }
        _ => NOT_RUN.to_string(),
    }
}

/// The observed behaviour as shares of A-jump / wave jump / B-jump frames.
fn observed_fractions(kind: &JumpType) -> &'static str {
    match kind {
        JumpType::AJump => "1/0/0",
        JumpType::BJump => "0/0/1",
        JumpType::WaveJump => "0/1/0",
        JumpType::AWave => "A <-> wave",
        JumpType::BWave => "B <-> wave",
        JumpType::Other(_) => "-",
    }
}

/// The measured tailwater depth and where it came from: a `yt_measured`
/// or `tailwater_depth` key of run.json or of the probes metadata, else the
/// mean of `eta_down` (stats) above the lower bed of run.json's geometry.
pub fn measured_tailwater(c: &CaseData) -> Option<(f64, &'static str)> {
    for key in ["yt_measured", "tailwater_depth"] {
        if let Some(v) = c.run.as_ref().and_then(|r| r.number(key)) {
            return Some((v, "run.json"));
        }
        if let Some(v) = c.probes_number(key) {
            return Some((v, "probes metadata"));
        }
    }
    let eta_down = c.stats.as_ref()?.get("mean", "eta_down", None)?;
    let bed = c.run.as_ref()?.geometry().ok()??.channel?.bed_lower?;
    Some((eta_down - bed, "mean eta_down above the lower bed"))
}

fn tailwater(cases: &[CaseData], name: &str) -> String {
    match case(cases, name) {
        Some(c) if c.was_run() => {
            measured_tailwater(c).map_or_else(|| NO_VALUE.to_string(), |(v, _)| format!("{v:.4}"))
        }
        _ => NOT_RUN.to_string(),
    }
}

fn imposed_tailwater(cases: &[CaseData], name: &str) -> String {
    match case(cases, name) {
        Some(c) if c.was_run() => c
            .run
            .as_ref()
            .and_then(|r| r.geometry().ok().flatten())
            .and_then(|g| g.channel)
            .and_then(|ch| ch.yt)
            .map_or_else(|| NO_VALUE.to_string(), |v| format!("{v:.4}")),
        _ => NOT_RUN.to_string(),
    }
}

fn run_number(cases: &[CaseData], name: &str, key: &str, format: fn(f64) -> String) -> String {
    match case(cases, name) {
        Some(c) if c.was_run() => match &c.run {
            None => "no run.json".to_string(),
            Some(r) => r.number(key).map_or_else(|| NO_VALUE.to_string(), format),
        },
        _ => NOT_RUN.to_string(),
    }
}

/// Whether `a < b` for two optional values, as `yes`/`no`, or why not known.
fn verdict(a: Option<f64>, b: Option<f64>, missing: &str) -> String {
    match (a, b) {
        (Some(a), Some(b)) => if a < b { "yes" } else { "no" }.to_string(),
        _ => missing.to_string(),
    }
}

fn row(
    section: &'static str,
    quantity: impl Into<String>,
    test: &str,
    paper: impl Into<String>,
    project: String,
) -> ResultRow {
    ResultRow {
        section,
        quantity: quantity.into(),
        test: test.to_string(),
        paper: paper.into(),
        project,
    }
}

/// Section names, in report order.
pub const SECTIONS: [&str; 8] = [
    "Jump type per test",
    "Surface elevation spectra",
    "Harmonic ratios of the surface elevation (Table 2)",
    "Pressure spectra",
    "Correlation at 7 cm from the toe (Table 3)",
    "Turbulence model: T1a (mixing length) against T1b (k-epsilon), p at 26 cm (Fig. 9)",
    "Resolution study (Figs 5, 6)",
    "Tailwater and runs",
];

/// Every row, in report order.
pub fn result_rows(cases: &[CaseData]) -> Vec<ResultRow> {
    let mut rows = Vec::new();
    let [types, elevation, harmonics, pressure, correlation, turbulence, resolution, runs] = SECTIONS;

    for t in &TESTS {
        rows.push(row(
            types,
            "jump type",
            t.name,
            t.observed_type().to_string(),
            jump_type(cases, t.name),
        ));
    }
    for t in &TESTS {
        let quantity = "frames A-jump/wave jump/B-jump";
        rows.push(row(
            types,
            quantity,
            t.name,
            observed_fractions(&t.observed_type()),
            fractions(cases, t.name),
        ));
    }
    // The momentum check of each run: the face load the test's balance
    // needs against the run's mean (jump-probe's `face_load`).
    for t in &TESTS {
        let needed = face_load_needed(t.froude(), t.relative_drop(), t.tailwater_ratio());
        rows.push(row(
            types,
            "face load k, mean after spin-up (paper: needed by the momentum balance)",
            t.name,
            format!("{needed:.2}"),
            stat(cases, t.name, "mean", "face_load", None),
        ));
    }

    for signal in ["eta_up", "eta_down"] {
        let paper = format!("about {T1_PEAK_FREQUENCY}");
        rows.push(row(
            elevation,
            format!("peak f {signal} [Hz]"),
            "T1",
            paper,
            stat(cases, "T1", "peak_f", signal, None),
        ));
    }
    rows.push(row(
        elevation,
        "peak f eta_up [Hz]",
        "T2",
        "a peak",
        stat(cases, "T2", "peak_f", "eta_up", None),
    ));
    rows.push(row(
        elevation,
        "peak f eta_down [Hz]",
        "T2",
        "no dominant peak",
        stat(cases, "T2", "peak_f", "eta_down", None),
    ));

    for (test, signal, quantity, value) in HARMONIC_RATIOS {
        rows.push(row(
            harmonics,
            format!("{quantity} {signal}"),
            test,
            printed(value),
            stat(cases, test, quantity, signal, None),
        ));
    }

    for (test, paper) in [("T1", "about 0.1 (as the elevation)"), ("T2", "no dominant peak")] {
        for d in STATIONS {
            let quantity = format!("peak f p {} [Hz]", station_caption(d));
            rows.push(row(
                pressure,
                quantity,
                test,
                paper,
                stat(cases, test, "peak_f", "p", Some(d)),
            ));
        }
    }

    for (test, pair, value) in CORRELATIONS {
        let quantity = format!("r({pair}) {}", station_caption(CORRELATION_STATION));
        let project = stat(cases, test, &format!("r({pair})"), pair, Some(CORRELATION_STATION));
        rows.push(row(correlation, quantity, test, printed(value), project));
    }

    let at = station_caption(B32_TAP);
    rows.push(row(
        turbulence,
        format!("peak f p {at} [Hz]"),
        "T1a",
        "a peak, closer to B32",
        stat(cases, "T1a", "peak_f", "p", Some(B32_TAP)),
    ));
    rows.push(row(
        turbulence,
        format!("peak f p {at} [Hz]"),
        "T1b",
        "a peak, lower than T1a",
        stat(cases, "T1b", "peak_f", "p", Some(B32_TAP)),
    ));
    rows.push(row(
        turbulence,
        format!("A1 p {at} [Pa]"),
        "T1a",
        "closer to B32",
        stat(cases, "T1a", "A1", "p", Some(B32_TAP)),
    ));
    rows.push(row(
        turbulence,
        format!("A1 p {at} [Pa]"),
        "T1b",
        "higher than T1a",
        stat(cases, "T1b", "A1", "p", Some(B32_TAP)),
    ));
    let f = |name| stat_value(cases, name, "peak_f", "p", Some(B32_TAP));
    let a = |name| stat_value(cases, name, "A1", "p", Some(B32_TAP));
    let missing =
        if case(cases, "T1a").is_some_and(CaseData::was_run) && case(cases, "T1b").is_some_and(CaseData::was_run) {
            NO_VALUE
        } else {
            NOT_RUN
        };
    rows.push(row(
        turbulence,
        "peak f of T1b below T1a's",
        "T1b",
        "yes",
        verdict(f("T1b"), f("T1a"), missing),
    ));
    rows.push(row(
        turbulence,
        "A1 of T1b above T1a's",
        "T1b",
        "yes",
        verdict(a("T1a"), a("T1b"), missing),
    ));

    for (name, spacing, _) in RESOLUTIONS {
        let paper = if spacing > 0.0125 { "no oscillation" } else { "B-wave" };
        rows.push(row(
            resolution,
            format!("jump type, spacing {spacing} m"),
            name,
            paper,
            jump_type(cases, name),
        ));
    }
    for (name, spacing, _) in RESOLUTIONS {
        let paper = if spacing > 0.0125 { "no peak" } else { "about 0.1" };
        let quantity = format!("peak f eta_up [Hz], spacing {spacing} m");
        rows.push(row(
            resolution,
            quantity,
            name,
            paper,
            stat(cases, name, "peak_f", "eta_up", None),
        ));
    }

    for t in &TESTS {
        rows.push(row(
            runs,
            "yt measured [m]",
            t.name,
            format!("{:.4}", t.yt),
            tailwater(cases, t.name),
        ));
    }
    for t in &TESTS {
        rows.push(row(
            runs,
            "yt imposed [m]",
            t.name,
            format!("{:.4}", t.yt),
            imposed_tailwater(cases, t.name),
        ));
    }
    for name in super::cases::CASES {
        let particles = RESOLUTIONS.iter().find(|r| r.0 == name).map_or(3000.0, |r| r.2);
        rows.push(row(
            runs,
            "fluid particles",
            name,
            format!("about {particles}"),
            run_number(cases, name, "fluid_particles", |v| format!("{v:.0}")),
        ));
        rows.push(row(
            runs,
            "wall time [s]",
            name,
            "",
            run_number(cases, name, "wall_s", |v| format!("{v:.1}")),
        ));
    }
    rows
}

/// One CSV field, quoted when it holds a comma, quote or line break.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// results.csv: `quantity, test, paper, project`.
pub fn results_csv(rows: &[ResultRow]) -> String {
    let mut out = String::from("quantity,test,paper,project\n");
    for r in rows {
        let fields = [&r.quantity, &r.test, &r.paper, &r.project].map(|f| csv_field(f));
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}
