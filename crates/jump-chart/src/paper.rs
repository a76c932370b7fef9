//! The paper's numbers, hard-coded with their source.
//!
//! De Padova, Mossa & Sibilla (2017), "SPH Modelling of Hydraulic Jump
//! Oscillations at an Abrupt Drop", Water 9, 790: Table 1 (the seven tests,
//! from Mossa 2002), Table 2 (harmonic ratios of the surface elevation) and
//! Table 3 (Pearson r at 7 cm from the toe), as restated in
//! `shared/paper/DIGEST.md`. T3's tailwater is printed "1818" in the
//! source; it is 18.18 cm (continuity V1 y1 = Vt yt holds).

use std::fmt;

/// Drop height of every test, s \[m\].
pub const DROP_HEIGHT: f64 = 0.032;
/// Gravity \[m/s^2\].
pub const GRAVITY: f64 = 9.81;

/// The flow types at an abrupt drop, and the two oscillating ones.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum JumpType {
    AJump,
    WaveJump,
    BJump,
    /// Oscillation A-jump <-> wave jump.
    AWave,
    /// Oscillation B-jump <-> wave jump.
    BWave,
    /// A label this crate does not know, kept as written.
    Other(String),
}

impl JumpType {
    /// The known types, in the order of the regime chart's legend.
    pub const KNOWN: [JumpType; 5] = [
        JumpType::AJump,
        JumpType::AWave,
        JumpType::WaveJump,
        JumpType::BWave,
        JumpType::BJump,
    ];

    /// Parses a label leniently: case, spaces, `-` and `_` are ignored, so
    /// `B-wave`, `b_wave` and `BWave` are one type; `W-jump` and `wave` are
    /// wave jumps; "max. plunging" and similar qualifiers after a known
    /// type are dropped.
    pub fn parse(label: &str) -> JumpType {
        let squashed: String = label
            .split('(')
            .next()
            .unwrap_or("")
            .chars()
            .filter(|c| c.is_alphanumeric())
            .flat_map(char::to_lowercase)
            .collect();
        match squashed.as_str() {
            "ajump" | "a" => JumpType::AJump,
            "bjump" | "b" => JumpType::BJump,
            "wavejump" | "wjump" | "wave" | "w" => JumpType::WaveJump,
            "awave" => JumpType::AWave,
            "bwave" => JumpType::BWave,
            _ => JumpType::Other(label.trim().to_string()),
        }
    }

    /// The name written in reports: `A-jump`, `B-jump`, `wave jump`, `A-wave`, `B-wave`.
    pub fn name(&self) -> &str {
        match self {
            JumpType::AJump => "A-jump",
            JumpType::WaveJump => "wave jump",
            JumpType::BJump => "B-jump",
            JumpType::AWave => "A-wave",
            JumpType::BWave => "B-wave",
            JumpType::Other(s) => s,
        }
    }
}

impl fmt::Display for JumpType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The per-frame `jump_type` signal's codes (jump-probe).
pub fn frame_jump_type(code: f64) -> Option<JumpType> {
    match code.round() as i64 {
        0 => Some(JumpType::AJump),
        1 => Some(JumpType::WaveJump),
        2 => Some(JumpType::BJump),
        _ => None,
    }
}

/// One row of Table 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Test {
    /// `T1` .. `T7`.
    pub name: &'static str,
    /// Experimental run of Mossa (2002).
    pub run: &'static str,
    /// Inflow depth y1 \[m\].
    pub y1: f64,
    /// Tailwater depth yt \[m\].
    pub yt: f64,
    /// Inflow velocity V1 \[m/s\].
    pub v1: f64,
    /// Tailwater velocity Vt \[m/s\].
    pub vt: f64,
    /// F1 as printed (one decimal; T6 prints 2.8, its V1 and y1 give 2.94).
    pub f1_printed: f64,
    /// Reynolds number V1 y1 / nu.
    pub re: f64,
    /// Observed flow type.
    pub observed: &'static str,
}

impl Test {
    /// Inflow Froude number V1 / sqrt(g y1).
    pub fn froude(&self) -> f64 {
        self.v1 / (GRAVITY * self.y1).sqrt()
    }

    /// Tailwater ratio yt / y1.
    pub fn tailwater_ratio(&self) -> f64 {
        self.yt / self.y1
    }

    /// Relative drop s / y1.
    pub fn relative_drop(&self) -> f64 {
        DROP_HEIGHT / self.y1
    }

    /// The observed type, parsed.
    pub fn observed_type(&self) -> JumpType {
        JumpType::parse(self.observed)
    }
}

/// Table 1 of the paper (s = 3.2 cm); depths in cm as printed.
#[allow(clippy::approx_constant)] // T4's y1 is 3.14 cm, not pi
pub const TESTS: [Test; 7] = [
    test("T1", "B32", 3.50, 16.63, 1.93, 0.41, 3.3, 6.1e4, "B-wave"),
    test("T2", "B37", 3.70, 17.65, 1.81, 0.38, 3.0, 5.8e4, "A-wave"),
    test("T3", "B38", 3.48, 18.18, 1.87, 0.36, 3.2, 5.9e4, "A-wave"),
    test("T4", "B39", 3.14, 17.97, 2.09, 0.36, 3.8, 5.7e4, "A-jump"),
    test("T5", "B30", 3.19, 18.20, 2.04, 0.36, 3.6, 5.9e4, "A-jump"),
    test("T6", "B28", 3.78, 16.10, 1.79, 0.42, 2.8, 6.1e4, "B-jump"),
    test("T7", "B30(?)", 3.39, 16.78, 2.02, 0.41, 3.5, 6.0e4, "B-jump"),
];

#[allow(clippy::too_many_arguments)]
const fn test(
    name: &'static str,
    run: &'static str,
    y1_cm: f64,
    yt_cm: f64,
    v1: f64,
    vt: f64,
    f1_printed: f64,
    re: f64,
    observed: &'static str,
) -> Test {
    Test {
        name,
        run,
        y1: y1_cm / 100.0,
        yt: yt_cm / 100.0,
        v1,
        vt,
        f1_printed,
        re,
        observed,
    }
}

/// The Table 1 row of `name` (`T1`..`T7`; `T1a`, `T1b` and the resolution
/// variants `T1-dx...` are T1).
pub fn test_named(name: &str) -> Option<&'static Test> {
    let base = if name.starts_with("T1") { "T1" } else { name };
    TESTS.iter().find(|t| t.name == base)
}

/// Table 2: harmonic ratios of the surface elevation,
/// `(test, signal, quantity, value)`.
pub const HARMONIC_RATIOS: [(&str, &str, &str, f64); 8] = [
    ("T1", "eta_up", "A2/A1", 0.105),
    ("T2", "eta_up", "A2/A1", 0.017),
    ("T1", "eta_up", "A3/A1", 0.12),
    ("T2", "eta_up", "A3/A1", 0.25),
    ("T1", "eta_down", "A2/A1", 0.18),
    ("T2", "eta_down", "A2/A1", 0.35),
    ("T1", "eta_down", "A3/A1", 0.35),
    ("T2", "eta_down", "A3/A1", 1.056),
];

/// Station of Table 3 \[m\].
pub const CORRELATION_STATION: f64 = 0.07;

/// Table 3: Pearson r at 7 cm from the toe, `(test, pair, value)`.
pub const CORRELATIONS: [(&str, &str, f64); 6] = [
    ("T1", "p,u", -0.72),
    ("T1", "p,v", 0.85),
    ("T1", "u,v", -0.80),
    ("T2", "p,u", -0.98),
    ("T2", "p,v", 0.97),
    ("T2", "u,v", -0.96),
];

/// Peak frequency of T1's surface elevation, up- and downstream \[Hz\]
/// ("both peak near 0.1 Hz").
pub const T1_PEAK_FREQUENCY: f64 = 0.1;

/// Distance of the pressure tap of run B32 from the toe \[m\] (Fig. 9).
pub const B32_TAP: f64 = 0.26;

/// Stations of the pressure and velocity figures \[m\] (Figs 16-23).
pub const STATIONS: [f64; 4] = [0.07, 0.10, 0.20, 1.00];

/// The resolution study: case, spacing \[m\], particles (about).
pub const RESOLUTIONS: [(&str, f64, f64); 3] = [
    ("T1-dx015", 0.015, 1000.0),
    ("T1", 0.010, 3000.0),
    ("T1-dx005", 0.005, 9000.0),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// F1, yt/y1 and s/y1 from the raw columns agree with the printed and
    /// derived values of DIGEST.md.
    #[test]
    fn derived_columns_match_the_digest() {
        let digest = [
            (3.29, 0.91, 4.75),
            (3.00, 0.86, 4.77),
            (3.20, 0.92, 5.22),
            (3.77, 1.02, 5.72),
            (3.65, 1.00, 5.71),
            (2.94, 0.85, 4.26),
            (3.50, 0.94, 4.95),
        ];
        for (t, (f1, s, y)) in TESTS.iter().zip(digest) {
            assert!((t.froude() - f1).abs() < 0.006, "{}: F1 {}", t.name, t.froude());
            assert!(
                (t.relative_drop() - s).abs() < 0.006,
                "{}: s/y1 {}",
                t.name,
                t.relative_drop()
            );
            assert!(
                (t.tailwater_ratio() - y).abs() < 0.01,
                "{}: yt/y1 {}",
                t.name,
                t.tailwater_ratio()
            );
            // The printed F1 is rounded; T6's (2.8) is off the 2.94 of its V1 and y1.
            let printed_tolerance = if t.name == "T6" { 0.15 } else { 0.06 };
            assert!((t.froude() - t.f1_printed).abs() < printed_tolerance, "{}", t.name);
            // Continuity: V1 y1 = Vt yt within the printed precision.
            assert!((t.v1 * t.y1 - t.vt * t.yt).abs() < 0.003, "{}", t.name);
        }
    }

    #[test]
    fn labels_parse_leniently() {
        assert_eq!(JumpType::parse("B-wave"), JumpType::BWave);
        assert_eq!(JumpType::parse(" b_wave "), JumpType::BWave);
        assert_eq!(JumpType::parse("W-jump"), JumpType::WaveJump);
        assert_eq!(JumpType::parse("wave jump"), JumpType::WaveJump);
        assert_eq!(JumpType::parse("B-jump (max. plunging)"), JumpType::BJump);
        assert_eq!(JumpType::parse("A-jump"), JumpType::AJump);
        assert_eq!(JumpType::parse("wave train"), JumpType::Other("wave train".into()));
        assert_eq!(test_named("T1b").unwrap().run, "B32");
        assert_eq!(test_named("T6").unwrap().observed_type(), JumpType::BJump);
    }
}
