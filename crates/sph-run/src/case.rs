//! The case file: TOML in SI units, every key documented in `cases/README.md`.
//!
//! A case is read as a TOML table, `--set section.key=value` overrides are
//! applied to that table, and only then is it turned into [`Case`], so an
//! override is checked exactly like a key written in the file. Unknown keys
//! are refused.

use std::path::Path;

use serde::{Deserialize, Serialize};

/// Errors reading a case; each renders as one line naming file and key.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Io {
        /// Case file.
        file: String,
        /// OS error.
        reason: String,
    },
    /// TOML syntax or a key of the wrong type / unknown key.
    #[error("{file}{at}: {reason}")]
    Parse {
        /// Case file.
        file: String,
        /// `:LINE:COL` of the error in the file, or empty.
        at: String,
        /// What serde/toml reported, on one line.
        reason: String,
    },
    /// A `--set` argument that is not `section.key=value`, or whose value
    /// does not fit the key.
    #[error("{file}: --set {arg}: {reason}")]
    Override {
        /// Case file the override applies to.
        file: String,
        /// The argument.
        arg: String,
        /// Why it was refused.
        reason: String,
    },
    /// A value out of range or inconsistent with another.
    #[error("{file}: {key} = {value}: {reason}")]
    Invalid {
        /// Case file.
        file: String,
        /// Dotted key.
        key: String,
        /// Offending value.
        value: String,
        /// Why.
        reason: String,
    },
}

/// A whole case file.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Short name (defaults to the file stem).
    #[serde(default)]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Time control.
    pub time: TimeSection,
    /// Output control.
    pub output: OutputSection,
    /// Resolution.
    pub particles: ParticlesSection,
    /// Fluid properties.
    #[serde(default)]
    pub fluid: FluidSection,
    /// Numerical method switches.
    #[serde(default)]
    pub numerics: NumericsSection,
    /// The geometry and initial state.
    pub scene: SceneSection,
    /// Turbulence closure (absent: laminar viscosity only).
    #[serde(default)]
    pub turbulence: TurbulenceSection,
    /// Resolutions and metric for `make validate`.
    #[serde(default)]
    pub validation: Option<ValidationSection>,
}

/// `[time]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeSection {
    /// Simulated end time [s].
    pub end: f64,
}

/// `[output]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Interval between frames [s].
    pub interval: f64,
    /// Spacing of the time-averaged bed probes of a channel scene
    /// (`bed.parquet`) [m]; absent: the particle spacing; 0: none.
    #[serde(default)]
    pub bed_probes: Option<f64>,
    /// Interval between the rows of `bed.parquet` [s]: the frame interval
    /// split into equal parts no longer than this (absent: 0.02 s, 50 Hz).
    #[serde(default)]
    pub bed_interval: Option<f64>,
}

/// Default longest interval between two rows of `bed.parquet` [s].
pub const DEFAULT_BED_INTERVAL: f64 = 0.02;

impl OutputSection {
    /// Sub-intervals of a frame interval at which the bed probes write.
    pub fn bed_subintervals(&self) -> usize {
        let b = self.bed_interval.unwrap_or(DEFAULT_BED_INTERVAL);
        ((self.interval / b) * (1.0 - 1e-9)).ceil().max(1.0) as usize
    }
}

/// `[particles]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSection {
    /// Initial spacing Sigma [m].
    pub spacing: f64,
    /// h / Sigma [-].
    #[serde(default = "default_h_ratio")]
    pub h_over_spacing: f64,
}

fn default_h_ratio() -> f64 {
    1.5
}

/// `[fluid]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct FluidSection {
    /// Reference density [kg/m^3].
    pub rho0: f64,
    /// Speed of sound [m/s].
    pub c0: f64,
    /// Background pressure p0 [Pa].
    pub background_pressure: f64,
    /// Laminar kinematic viscosity [m^2/s].
    pub viscosity: f64,
    /// Gravity [m/s^2], x and y.
    pub gravity: [f64; 2],
}

impl Default for FluidSection {
    fn default() -> Self {
        Self {
            rho0: 1000.0,
            c0: 30.0,
            background_pressure: 0.0,
            viscosity: 1e-6,
            gravity: [0.0, -9.81],
        }
    }
}

/// `[numerics]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSection {
    /// XSPH coefficient phi_v [-].
    pub xsph: f64,
    /// Renormalised gradient in continuity.
    pub renormalise: bool,
    /// Monaghan artificial viscosity alpha [-] (0 = off).
    pub artificial_viscosity: f64,
    /// Acoustic CFL number.
    pub cfl: f64,
    /// Neighbour-list skin, fraction of 2h.
    pub skin: f64,
    /// Precision of the real pairs' terms: `double` or `single`.
    pub pair_precision: PairPrecisionKey,
    /// Pressure smoothing.
    pub pressure_smoothing: SmoothingSection,
    /// Relaxation of the carried density towards the kernel sum inside the fluid.
    pub density_relaxation: RelaxationSection,
    /// Fluid support below which a particle is spray and gets the density
    /// of p0 (0: off).
    pub spray_threshold: f64,
    /// Particle shifting coefficient A (0: off).
    pub shifting: f64,
    /// Density diffusion delta (0: off).
    pub density_diffusion: f64,
}

impl Default for NumericsSection {
    fn default() -> Self {
        Self {
            xsph: 0.01,
            renormalise: true,
            artificial_viscosity: 0.0,
            cfl: 0.25,
            skin: 0.1,
            pair_precision: PairPrecisionKey::Double,
            pressure_smoothing: SmoothingSection::default(),
            density_relaxation: RelaxationSection::default(),
            spray_threshold: 0.0,
            shifting: 0.0,
            density_diffusion: 0.0,
        }
    }
}

/// `[numerics.pressure_smoothing]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SmoothingSection {
    /// On or off.
    pub enabled: bool,
    /// theta: blend per acoustic crossing of h.
    pub strength: f64,
    /// Steps between applications.
    pub interval: u32,
}

impl Default for SmoothingSection {
    fn default() -> Self {
        Self {
            enabled: true,
            strength: 1.0,
            interval: 1,
        }
    }
}

/// `[numerics.density_relaxation]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RelaxationSection {
    /// On or off.
    pub enabled: bool,
    /// Time constant tau [s].
    pub time: f64,
    /// Steps between applications.
    pub interval: u32,
}

impl Default for RelaxationSection {
    fn default() -> Self {
        Self {
            enabled: false,
            time: 0.1,
            interval: 10,
        }
    }
}

/// `[turbulence]`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TurbulenceSection {
    /// `none`, `mixing_length` or `k_epsilon`.
    pub model: TurbulenceModel,
    /// c_mu [-]; absent: the model's own (k-epsilon 0.09, Launder and
    /// Spalding; mixing length 1, Prandtl's, where the paper prints 0.09:
    /// `sph_core::MixingLength`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c_mu: Option<f64>,
    /// von Karman constant [-] (mixing length).
    pub kappa: f64,
    /// Mixing-length cut-off l_max [m]; absent: half the tailwater depth
    /// (channel) or half the scene's reference length.
    pub l_max: Option<f64>,
    /// Free-surface damping threshold gamma_0 [-] (mixing length).
    pub surface_threshold: f64,
    /// Growth of a separated shear layer's mixing length past a convex
    /// edge, l <= beta x distance past it on the layer's axis [-] (mixing
    /// length; 0: off, the wall distance alone as in the paper; about 0.01
    /// for a plane mixing layer). Left out of the case text when off.
    #[serde(skip_serializing_if = "is_zero")]
    pub shear_layer: f64,
    /// Turbulence intensity of the inflow [-] (k-epsilon).
    pub intensity: f64,
    /// Inflow mixing length as a fraction of the inflow depth [-] (k-epsilon).
    pub length_scale: f64,
}

impl Default for TurbulenceSection {
    fn default() -> Self {
        Self {
            model: TurbulenceModel::None,
            c_mu: None,
            kappa: 0.41,
            l_max: None,
            surface_threshold: 0.1,
            shear_layer: 0.0,
            intensity: 0.1,
            length_scale: 0.5,
        }
    }
}

/// `numerics.pair_precision`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PairPrecisionKey {
    /// Double-precision pair terms.
    Double,
    /// Single-precision pair terms, state and sums double.
    Single,
}

/// Which turbulence closure.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceModel {
    /// Laminar viscosity only.
    None,
    /// Algebraic mixing length (paper Eq. 3).
    MixingLength,
    /// Standard k-epsilon (paper Eq. 4).
    KEpsilon,
}

/// `[scene]`: one of the scene kinds, chosen by `kind`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SceneSection {
    /// Still water in a rectangular tank.
    Tank {
        /// Tank width [m].
        width: f64,
        /// Water depth H [m].
        depth: f64,
        /// Wall height [m].
        height: f64,
    },
    /// Flow between plates driven by a body force, periodic in x.
    Poiseuille {
        /// Plate distance L [m].
        gap: f64,
        /// Periodic length [m].
        length: f64,
        /// Body force F along x [m/s^2].
        force: f64,
    },
    /// Taylor-Green vortex in a periodic unit box, no gravity.
    TaylorGreen {
        /// Box side L [m].
        side: f64,
        /// Velocity scale U [m/s].
        velocity: f64,
        /// Reynolds number U L / nu (sets the viscosity).
        reynolds: f64,
    },
    /// Water column of width a and height `height` collapsing in a tank.
    DamBreak {
        /// Column width a [m].
        column_width: f64,
        /// Column height [m].
        column_height: f64,
        /// Tank length [m].
        tank_length: f64,
        /// Tank wall height [m].
        tank_height: f64,
    },
    /// Open channel from an inflow layer to an outflow buffer, with an
    /// optional abrupt drop; x = 0 is the inflow section.
    Channel {
        /// Length from the inflow section to the end of the outflow buffer [m].
        length: f64,
        /// Domain height [m] (a particle above it is a blow-up).
        height: f64,
        /// Position of the drop [m] (absent or with `step_height = 0`: flat bed).
        #[serde(default)]
        step_x: Option<f64>,
        /// Drop height s [m] (0: flat bed).
        #[serde(default)]
        step_height: f64,
        /// Inflow depth y1 [m].
        inflow_depth: f64,
        /// Inflow velocity V1 [m/s].
        inflow_velocity: f64,
        /// Tailwater depth yt [m].
        tailwater_depth: f64,
        /// Tailwater velocity Vt [m/s]; absent: V1 y1 / yt (mass balance).
        #[serde(default)]
        tailwater_velocity: Option<f64>,
        /// Where the initial supercritical layer meets the initial tailwater [m];
        /// absent: at the drop (or mid-channel on a flat bed).
        #[serde(default)]
        initial_jump_x: Option<f64>,
        /// Bed condition (`no_slip` or `free_slip`).
        #[serde(default = "default_bed")]
        bed: BedCondition,
        /// Start with only the inflow layer: the stream runs into a dry channel.
        #[serde(default)]
        initially_dry: bool,
        /// The outflow buffer also removes particles above the tailwater
        /// surface, like a tailgate at level yt.
        #[serde(default)]
        tailwater_weir: bool,
        /// A sluice gate at the inflow section: a vertical wall from the
        /// top of the domain down to the inflow surface (s + y1), so that a
        /// roller that travels up the stream meets the gate, as in a flume.
        #[serde(default)]
        inflow_gate: bool,
        /// `inflow_depth` and `inflow_velocity` are the stream arriving at
        /// the drop (as Table 1 gives it): the inflow layer gets the depth
        /// the smooth-bed gradually varied flow has `step_x` upstream of the
        /// drop (`channel_metrics::friction_depth` integrated backwards), at
        /// the same discharge. Needs the wall-function bed.
        /// (Written only when on, so that the checkpoint digest of a case
        /// that does not use it is that of the solver before the key came.)
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        inflow_at_drop: bool,
        /// Accept a subcritical inflow (Froude number below 1): the inflow
        /// layer is then a velocity inlet under the sluice gate and the depth
        /// downstream is the tailgate's, as in the backward-facing step rung.
        /// Without it a subcritical inflow is refused as a likely mistake.
        /// (Written only when on, as `inflow_at_drop`.)
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        subcritical_inflow: bool,
        /// Level control: the buffer head is adjusted until the depth at a
        /// station `tailgate_station` upstream of the outflow section is yt.
        #[serde(default)]
        tailgate: bool,
        /// Distance of the tailgate's station upstream of the outflow section [m].
        #[serde(default = "default_tailgate_station")]
        tailgate_station: f64,
        /// Integral time of the tailgate [s].
        #[serde(default = "default_tailgate_response")]
        tailgate_response: f64,
        /// What the tailgate holds at yt: `momentum` (the momentum depth,
        /// the uniform-flow depth of the station's momentum flux) or `depth`
        /// (the surface).
        #[serde(default)]
        tailgate_measure: TailgateMeasure,
        /// Raise (or lower) the tailgate at the start: its target moves
        /// linearly from `tailgate_ramp_from` x yt at t = 0 to yt at this
        /// time [s] (0: yt from the start).
        #[serde(default)]
        tailgate_ramp: f64,
        /// Starting fraction of yt of the ramp (above 1: the gate is lowered,
        /// the jump set from the A-jump side).
        #[serde(default = "default_tailgate_ramp_from")]
        tailgate_ramp_from: f64,
        /// Hold the ramp at its start for this long before it rises [s]
        /// (left out of the case text when 0, so older checkpoints still match).
        #[serde(default, skip_serializing_if = "is_zero")]
        tailgate_ramp_hold: f64,
        /// Half-width of the tailgate's measuring window [m].
        #[serde(
            default = "default_tailgate_window",
            skip_serializing_if = "is_default_tailgate_window"
        )]
        tailgate_window: f64,
        /// Depth the tailgate holds at its station [m] (absent: yt). With
        /// `tailgate_measure = "depth"`, a wide window centred where the toe
        /// should sit and (y1 + yt) / 2 here, the gate holds the jump's toe,
        /// as a laboratory sets a jump; the head stays about yt.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        tailgate_setpoint: Option<f64>,
        /// Proportional tailgate [-]: the head is yt + gain x (setpoint -
        /// measured) (absent: integral control with `tailgate_response`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        tailgate_gain: Option<f64>,
    },
}

/// What the tailgate measures at its station.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum TailgateMeasure {
    /// The momentum depth (see `sph_core::Tailgate::measure_momentum`).
    #[default]
    Momentum,
    /// The surface depth.
    Depth,
}

fn default_tailgate_station() -> f64 {
    0.3
}

fn default_tailgate_ramp_from() -> f64 {
    0.8
}

fn default_tailgate_window() -> f64 {
    0.05
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn is_default_tailgate_window(w: &f64) -> bool {
    *w == default_tailgate_window()
}

fn default_tailgate_response() -> f64 {
    5.0
}

fn default_bed() -> BedCondition {
    BedCondition::NoSlip
}

/// Velocity condition at the bed.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BedCondition {
    /// Zero velocity at the bed.
    NoSlip,
    /// Zero normal velocity only.
    FreeSlip,
    /// Free-slip ghosts and the smooth-wall log-law shear stress on the
    /// first two particle rows (sph-core `wall_function`).
    WallFunction,
}

impl SceneSection {
    /// The `kind` string.
    pub fn kind(&self) -> &'static str {
        match self {
            SceneSection::Tank { .. } => "tank",
            SceneSection::Poiseuille { .. } => "poiseuille",
            SceneSection::TaylorGreen { .. } => "taylor_green",
            SceneSection::DamBreak { .. } => "dam_break",
            SceneSection::Channel { .. } => "channel",
        }
    }
}

/// `[validation]`: how `make validate` runs and scores the case.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ValidationSection {
    /// Spacings to run [m], coarse to fine.
    pub spacings: Vec<f64>,
}

/// Read `path`, apply `overrides` (`section.key=value`) and check the result.
pub fn load_case(path: &Path, overrides: &[String]) -> Result<Case, CaseError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CaseError::Io {
        file: file.clone(),
        reason: e.to_string(),
    })?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    parse_case(&text, &file, &stem, overrides)
}

/// Parse case text (see [`load_case`]); `file` names it in errors.
///
/// An error in the file names its line, column and dotted key (`FILE:LINE:COL:
/// KEY: reason`); an error that only the overrides bring in names the first
/// `--set` that brings it.
pub fn parse_case(text: &str, file: &str, default_name: &str, overrides: &[String]) -> Result<Case, CaseError> {
    let in_file = |e: &toml::de::Error| located(text, file, e);
    let mut table: toml::Table = text.parse().map_err(|e| in_file(&e))?;
    let base = table.clone();
    for arg in overrides {
        apply_override(&mut table, file, arg)?;
    }
    let mut case: Case = match toml::Value::Table(table).try_into() {
        Ok(case) => case,
        Err(e) => return Err(blame(text, file, base, overrides, &e)),
    };
    if case.name.is_empty() {
        case.name = default_name.to_string();
    }
    check_case(&case, file)?;
    Ok(case)
}

/// The error of a case that does not deserialise, put where it comes from:
/// the file's own text when the file alone fails with it (with the text's
/// spans), else the first override after which the case fails with it.
fn blame(text: &str, file: &str, base: toml::Table, overrides: &[String], e: &toml::de::Error) -> CaseError {
    match toml::from_str::<Case>(text) {
        Err(here) if here.message() == e.message() || overrides.is_empty() => return located(text, file, &here),
        _ => {}
    }
    // The first override after which the case fails with the final error.
    let mut table = base;
    for arg in overrides {
        if apply_override(&mut table, file, arg).is_err() {
            break;
        }
        if let Err(here) = toml::Value::Table(table.clone()).try_into::<Case>() {
            if here.message() == e.message() {
                // A key without its section is an unknown top-level field.
                let key = arg.split_once('=').map_or(arg.as_str(), |(k, _)| k.trim());
                let hint = if key.contains('.') {
                    String::new()
                } else {
                    format!("`{key}` needs its section, section.key=value (e.g. particles.spacing): ")
                };
                return CaseError::Override {
                    file: file.into(),
                    arg: arg.clone(),
                    reason: format!("{hint}{}", one_line(&here)),
                };
            }
        }
    }
    CaseError::Parse {
        file: file.into(),
        at: String::new(),
        reason: one_line(e),
    }
}

/// A TOML error's message on one line.
fn one_line(e: &toml::de::Error) -> String {
    e.message().trim().replace('\n', " ")
}

/// A TOML error of `file`'s `text`, at its line and column, with the key
/// dotted with its section (`particles.spacing`) when the error's span sits on
/// a `key = value` line; just the message when the error has no span.
fn located(text: &str, file: &str, e: &toml::de::Error) -> CaseError {
    let msg = one_line(e);
    let Some(before) = e.span().and_then(|span| text.get(..span.start.min(text.len()))) else {
        return CaseError::Parse {
            file: file.into(),
            at: String::new(),
            reason: msg,
        };
    };
    let line_no = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |k| k + 1);
    let col = before[line_start..].chars().count() + 1;
    let line = text[line_start..].lines().next().unwrap_or("");
    let key = line
        .split_once('=')
        .map(|(k, _)| k.trim())
        .filter(|k| !k.is_empty() && !k.starts_with('[') && !k.starts_with('#'));
    // The section is the last table header above the line.
    let section = before[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim());
    let reason = match (section, key) {
        (Some(s), Some(k)) => format!("{s}.{k}: {msg}"),
        (None, Some(k)) => format!("{k}: {msg}"),
        _ => msg,
    };
    CaseError::Parse {
        file: file.into(),
        at: format!(":{line_no}:{col}"),
        reason,
    }
}

fn apply_override(table: &mut toml::Table, file: &str, arg: &str) -> Result<(), CaseError> {
    let err = |reason: &str| CaseError::Override {
        file: file.into(),
        arg: arg.into(),
        reason: reason.into(),
    };
    let (key, raw) = arg.split_once('=').ok_or_else(|| err("expected section.key=value"))?;
    let path: Vec<&str> = key.trim().split('.').collect();
    if path.iter().any(|p| p.is_empty()) {
        return Err(err("empty key component"));
    }
    // A value is TOML if it parses as one, otherwise a bare string.
    let value = format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()));
    let (last, parents) = path.split_last().expect("non-empty");
    let mut cur = table;
    for p in parents {
        cur = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .ok_or_else(|| err(&format!("`{p}` is not a section")))?;
    }
    cur.insert(last.to_string(), value);
    Ok(())
}

/// Most particles a case may start with: 1e7 need about 10 GB.
pub const MAX_PARTICLES: f64 = 1e7;

/// Highest Mach number of the inflow or tailwater a channel may have (0.1 is
/// the usual bound of weak compressibility: between the two, a warning).
pub const MAX_MACH: f64 = 0.3;

/// A finite number above zero (NaN is not).
fn is_positive(v: f64) -> bool {
    v > 0.0 && v.is_finite()
}

/// Range and consistency checks beyond types.
fn check_case(case: &Case, file: &str) -> Result<(), CaseError> {
    let invalid = |key: &str, value: f64, reason: &str| {
        Err(CaseError::Invalid {
            file: file.into(),
            key: key.into(),
            value: value.to_string(),
            reason: reason.into(),
        })
    };
    let positive = [
        ("time.end", case.time.end),
        ("output.interval", case.output.interval),
        ("particles.spacing", case.particles.spacing),
        ("particles.h_over_spacing", case.particles.h_over_spacing),
        ("fluid.rho0", case.fluid.rho0),
        ("fluid.c0", case.fluid.c0),
        ("numerics.cfl", case.numerics.cfl),
        (
            "numerics.density_relaxation.time",
            case.numerics.density_relaxation.time,
        ),
    ];
    for (key, v) in positive {
        if !(v > 0.0 && v.is_finite()) {
            return invalid(key, v, "must be a positive number");
        }
    }
    let hr = case.particles.h_over_spacing;
    if !(1.0..=3.0).contains(&hr) {
        return invalid(
            "particles.h_over_spacing",
            hr,
            "must lie in [1, 3] (the Wendland kernel needs 1-3 spacings; the paper's 1.5)",
        );
    }
    if case.fluid.viscosity < 0.0 {
        return invalid("fluid.viscosity", case.fluid.viscosity, "must not be negative");
    }
    if !(0.0..0.3).contains(&case.numerics.spray_threshold) {
        return invalid(
            "numerics.spray_threshold",
            case.numerics.spray_threshold,
            "must lie in [0, 0.3) (a flat free surface has about 0.3)",
        );
    }
    if !(0.0..=1.0).contains(&case.numerics.xsph) {
        return invalid("numerics.xsph", case.numerics.xsph, "must lie in [0, 1]");
    }
    if case.numerics.cfl > 0.5 {
        return invalid(
            "numerics.cfl",
            case.numerics.cfl,
            "above the stable limit 0.5 of the predictor-corrector",
        );
    }
    if let Some(b) = case.output.bed_probes {
        if !(b >= 0.0 && b.is_finite()) {
            return invalid("output.bed_probes", b, "must be zero (none) or a positive spacing");
        }
    }
    if let Some(b) = case.output.bed_interval {
        if !(b > 0.0 && b.is_finite()) || b > case.output.interval {
            return invalid(
                "output.bed_interval",
                b,
                "must be a positive time no longer than output.interval",
            );
        }
    }
    if case.output.interval > case.time.end {
        return invalid("output.interval", case.output.interval, "longer than time.end");
    }
    let dx = case.particles.spacing;
    let need = |key: &str, v: f64, min_cells: f64| {
        if !(v > 0.0 && v.is_finite()) {
            invalid(key, v, "must be a positive number")
        } else if v < min_cells * dx {
            invalid(key, v, &format!("shorter than {min_cells} particle spacings ({dx} m)"))
        } else {
            Ok(())
        }
    };
    // The water the scene starts with or holds, against what the machine can
    // hold (under 1 KiB a particle at large counts, BENCHMARKS.md).
    let water_area = match &case.scene {
        SceneSection::Channel {
            length,
            step_height,
            inflow_depth,
            tailwater_depth,
            ..
        } => length * (step_height + inflow_depth).max(*tailwater_depth),
        SceneSection::Tank { width, depth, .. } => width * depth,
        SceneSection::Poiseuille { gap, length, .. } => gap * length,
        SceneSection::TaylorGreen { side, .. } => side * side,
        SceneSection::DamBreak {
            column_width,
            column_height,
            ..
        } => column_width * column_height,
    };
    let particles = water_area / (dx * dx);
    if particles > MAX_PARTICLES {
        return invalid(
            "particles.spacing",
            dx,
            &format!(
                "about {particles:.1e} particles, more than the {MAX_PARTICLES:.0e} this build runs (about 1 KiB each)"
            ),
        );
    }
    match &case.scene {
        SceneSection::Channel { .. } => {}
        SceneSection::Tank { width, depth, height } => {
            need("scene.width", *width, 4.0)?;
            need("scene.depth", *depth, 3.0)?;
            need("scene.height", *height, 3.0)?;
            if depth > height {
                return invalid("scene.depth", *depth, "water deeper than the tank walls are high");
            }
        }
        SceneSection::Poiseuille { gap, length, force } => {
            need("scene.gap", *gap, 4.0)?;
            need("scene.length", *length, 4.0 * case.particles.h_over_spacing)?;
            if !force.is_finite() {
                return invalid("scene.force", *force, "must be finite");
            }
        }
        SceneSection::TaylorGreen {
            side,
            velocity,
            reynolds,
        } => {
            need("scene.side", *side, 4.0 * case.particles.h_over_spacing)?;
            if !is_positive(*velocity) {
                return invalid("scene.velocity", *velocity, "must be positive");
            }
            if !is_positive(*reynolds) {
                return invalid("scene.reynolds", *reynolds, "must be positive");
            }
        }
        SceneSection::DamBreak {
            column_width,
            column_height,
            tank_length,
            tank_height,
        } => {
            need("scene.column_width", *column_width, 3.0)?;
            need("scene.column_height", *column_height, 3.0)?;
            if tank_length < column_width {
                return invalid("scene.tank_length", *tank_length, "shorter than the water column");
            }
            if tank_height < column_height {
                return invalid("scene.tank_height", *tank_height, "lower than the water column");
            }
        }
    }
    if let SceneSection::Channel {
        length,
        height,
        step_x,
        step_height,
        inflow_depth,
        inflow_velocity,
        tailwater_depth,
        tailwater_velocity,
        initial_jump_x,
        tailgate_station,
        tailgate_response,
        tailgate_ramp,
        tailgate_ramp_from,
        tailgate_ramp_hold,
        tailgate_window,
        tailgate_setpoint,
        tailgate_gain,
        bed,
        inflow_at_drop,
        subcritical_inflow,
        ..
    } = &case.scene
    {
        let h = case.particles.h_over_spacing * dx;
        if *inflow_at_drop && (step_x.is_none() || *bed != BedCondition::WallFunction) {
            return Err(CaseError::Invalid {
                file: file.into(),
                key: "scene.inflow_at_drop".into(),
                value: "true".into(),
                reason: "needs a drop (scene.step_x) and scene.bed = \"wall_function\" (without bed friction the flow at the drop is the inflow's)".into(),
            });
        }
        need("scene.length", *length, 20.0)?;
        need("scene.inflow_depth", *inflow_depth, 2.0)?;
        need("scene.tailwater_depth", *tailwater_depth, 2.0)?;
        if !is_positive(*inflow_velocity) {
            return invalid("scene.inflow_velocity", *inflow_velocity, "must be positive");
        }
        if let Some(vt) = tailwater_velocity {
            if !is_positive(*vt) {
                return invalid("scene.tailwater_velocity", *vt, "must be positive");
            }
        }
        if !(*step_height >= 0.0 && step_height.is_finite()) {
            return invalid("scene.step_height", *step_height, "must not be negative");
        }
        if let Some(xs) = step_x {
            if !(*xs > 2.0 * h && *xs < length - 6.0 * h) {
                return invalid(
                    "scene.step_x",
                    *xs,
                    "the drop must lie inside the channel, clear of both buffers",
                );
            }
        }
        if *step_height > 0.0 && step_x.is_none() {
            return invalid("scene.step_height", *step_height, "a drop needs scene.step_x");
        }
        if step_height >= height {
            return invalid(
                "scene.step_height",
                *step_height,
                "as high as the domain (scene.height) or higher",
            );
        }
        if step_height + inflow_depth > *height || tailwater_depth > height {
            return invalid("scene.height", *height, "lower than the water surface");
        }
        if let Some(xj) = initial_jump_x {
            if !(*xj >= 0.0 && *xj <= *length) {
                return invalid("scene.initial_jump_x", *xj, "outside the channel");
            }
        }
        let reach = length - 2.0 * h - step_x.unwrap_or(0.0) - 2.0 * h;
        if !(*tailgate_station > 2.0 * h && *tailgate_station < reach) {
            return invalid(
                "scene.tailgate_station",
                *tailgate_station,
                "the station must lie between the drop and the outflow buffer",
            );
        }
        if !is_positive(*tailgate_response) {
            return invalid("scene.tailgate_response", *tailgate_response, "must be positive");
        }
        let window_fits = *tailgate_station >= *tailgate_window
            && *tailgate_station + *tailgate_window <= length - 2.0 * h - step_x.unwrap_or(0.0);
        if !window_fits {
            return invalid(
                "scene.tailgate_window",
                *tailgate_window,
                "the window around the station must lie between the drop (or the inflow) and the outflow buffer",
            );
        }
        if !(*tailgate_window >= 1.5 * dx && *tailgate_window < 0.5 * length) {
            return invalid(
                "scene.tailgate_window",
                *tailgate_window,
                "must be at least 1.5 spacings and under half the channel",
            );
        }
        if let Some(k) = tailgate_gain.filter(|k| !is_positive(*k)) {
            return invalid("scene.tailgate_gain", k, "must be positive");
        }
        if let Some(sp) = *tailgate_setpoint {
            if !(sp > 0.0 && sp < sph_core::Tailgate::RANGE * tailwater_depth) {
                return invalid("scene.tailgate_setpoint", sp, "must be positive and below 1.5 yt");
            }
            if *tailgate_ramp > 0.0 {
                return invalid(
                    "scene.tailgate_setpoint",
                    sp,
                    "a ramp raises yt itself; use scene.tailgate_ramp = 0 with a setpoint",
                );
            }
        }
        if !(*tailgate_ramp >= 0.0 && tailgate_ramp.is_finite()) {
            return invalid("scene.tailgate_ramp", *tailgate_ramp, "must not be negative");
        }
        let range = sph_core::Tailgate::RANGE;
        if !(*tailgate_ramp_from > 1.0 / range && *tailgate_ramp_from <= range) {
            return invalid(
                "scene.tailgate_ramp_from",
                *tailgate_ramp_from,
                "must lie in (1/1.5, 1.5], the tailgate's range",
            );
        }
        if !(*tailgate_ramp_hold >= 0.0 && tailgate_ramp_hold.is_finite()) {
            return invalid("scene.tailgate_ramp_hold", *tailgate_ramp_hold, "must not be negative");
        }
        if *tailgate_ramp_hold > 0.0 && tailgate_ramp_hold >= tailgate_ramp {
            return invalid(
                "scene.tailgate_ramp_hold",
                *tailgate_ramp_hold,
                "must end before the ramp does (scene.tailgate_ramp)",
            );
        }
        let froude = inflow_velocity / (case.fluid.gravity[1].abs() * inflow_depth).sqrt();
        let mach = inflow_velocity.max(tailwater_velocity.unwrap_or(0.0)) / case.fluid.c0;
        if mach > MAX_MACH {
            return invalid(
                "fluid.c0",
                case.fluid.c0,
                &format!(
                    "Mach number {mach:.3} of the inflow or tailwater: weak compressibility needs c0 at least {:.0} times the flow speed",
                    1.0 / MAX_MACH
                ),
            );
        }
        if mach > 0.1 {
            tracing::warn!("{file}: fluid.c0 = {}: Mach number {mach:.3} above 0.1", case.fluid.c0);
        }
        if froude <= 1.0 && !subcritical_inflow {
            return invalid(
                "scene.inflow_velocity",
                *inflow_velocity,
                &format!(
                    "inflow Froude number {froude:.2} is not supercritical (scene.subcritical_inflow = true if meant)"
                ),
            );
        }
        if let Some(xs) = step_x.filter(|_| *inflow_at_drop) {
            let (layer, _) =
                crate::channel_metrics::upstream_flow(*inflow_depth, *inflow_velocity, case.fluid.viscosity, xs);
            need("scene.inflow_at_drop (the inflow layer's depth)", layer, 2.0)?;
        }
    }
    let t = &case.turbulence;
    if t.model != TurbulenceModel::None {
        if let Some(c) = t.c_mu.filter(|c| !is_positive(*c)) {
            return invalid("turbulence.c_mu", c, "must be positive");
        }
        if !is_positive(t.kappa) {
            return invalid("turbulence.kappa", t.kappa, "must be positive");
        }
        if let Some(l) = t.l_max {
            if !is_positive(l) {
                return invalid("turbulence.l_max", l, "must be positive");
            }
        }
        if !is_positive(t.surface_threshold) {
            return invalid("turbulence.surface_threshold", t.surface_threshold, "must be positive");
        }
        if !(t.shear_layer >= 0.0 && t.shear_layer < t.kappa) {
            return invalid(
                "turbulence.shear_layer",
                t.shear_layer,
                "must lie in [0, kappa): a mixing layer's length grows slower than a wall's",
            );
        }
        if t.shear_layer > 0.0 && t.model != TurbulenceModel::MixingLength {
            return invalid(
                "turbulence.shear_layer",
                t.shear_layer,
                "applies to the mixing length only",
            );
        }
        if t.model == TurbulenceModel::KEpsilon {
            if !(t.intensity >= 0.0 && t.intensity < 1.0) {
                return invalid("turbulence.intensity", t.intensity, "must lie in [0, 1)");
            }
            if !is_positive(t.length_scale) {
                return invalid("turbulence.length_scale", t.length_scale, "must be positive");
            }
        }
    }
    if let Some(v) = &case.validation {
        if v.spacings.is_empty() || v.spacings.iter().any(|s| !is_positive(*s)) {
            return Err(CaseError::Invalid {
                file: file.into(),
                key: "validation.spacings".into(),
                value: format!("{:?}", v.spacings),
                reason: "needs at least one positive spacing".into(),
            });
        }
    }
    Ok(())
}

/// A case file of the repository's `cases/` loaded with overrides, for the
/// tests of this crate (errors name the file, as for a user's case).
#[cfg(test)]
pub(crate) fn load_repo_case(file: &str, overrides: &[&str]) -> Result<Case, CaseError> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases").join(file);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_case(&path, &overrides)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TANK: &str = r#"
        [time]
        end = 1.0
        [output]
        interval = 0.1
        [particles]
        spacing = 0.01
        [scene]
        kind = "tank"
        width = 0.2
        depth = 0.1
        height = 0.2
    "#;

    #[test]
    fn parses_and_applies_overrides() {
        let c = parse_case(
            TANK,
            "tank.toml",
            "tank",
            &["particles.spacing=0.005".into(), "time.end=2".into()],
        )
        .unwrap();
        assert_eq!(c.particles.spacing, 0.005);
        assert_eq!(c.time.end, 2.0);
        assert_eq!(c.name, "tank");
        assert_eq!(c.fluid.c0, 30.0);
    }

    #[test]
    fn rejects_unknown_key_naming_it() {
        let text = TANK.replace("spacing = 0.01", "spacing = 0.01\nspacng = 0.02");
        let e = parse_case(&text, "bad.toml", "bad", &[]).unwrap_err().to_string();
        assert!(
            e.contains("bad.toml") && e.contains("spacng") && !e.contains('\n'),
            "{e}"
        );
        let e = parse_case(TANK, "t.toml", "t", &["scene.widht=1".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("widht"), "{e}");
    }

    /// `numerics.pair_precision` takes "double" (the default) or
    /// "single"; anything else is a one-line error naming the file, the key
    /// and the value.
    #[test]
    fn pair_precision_is_double_single_or_an_error() {
        assert_eq!(
            parse_case(TANK, "t.toml", "t", &[]).unwrap().numerics.pair_precision,
            PairPrecisionKey::Double
        );
        let c = parse_case(TANK, "t.toml", "t", &["numerics.pair_precision=\"single\"".into()]).unwrap();
        assert_eq!(c.numerics.pair_precision, PairPrecisionKey::Single);
        let text = TANK.replace("[scene]", "[numerics]\npair_precision = \"half\"\n[scene]");
        let e = parse_case(&text, "bad.toml", "bad", &[]).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("half") && !e.contains('\n'), "{e}");
    }

    /// A value of the wrong type is named by file, line, column and dotted
    /// key; one an override brings in is blamed on that `--set`.
    #[test]
    fn a_wrong_type_names_its_line_and_key_or_its_override() {
        let text = TANK.replace("spacing = 0.01", "spacing = true");
        let e = parse_case(&text, "bad.toml", "bad", &[]).unwrap_err().to_string();
        let line = text.lines().position(|l| l.contains("spacing = true")).unwrap() + 1;
        assert!(e.starts_with(&format!("bad.toml:{line}:")), "{e}");
        assert!(
            e.contains("particles.spacing: invalid type: boolean `true`, expected f64"),
            "{e}"
        );
        let e = parse_case(TANK, "t.toml", "t", &["time.end=2".into(), "time.end=abc".into()])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.toml: --set time.end=abc: invalid type: string"), "{e}");
        let e = parse_case(TANK, "t.toml", "t", &["spacing=0.02".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("t.toml: --set spacing=0.02: `spacing` needs its section"),
            "{e}"
        );
        let e = parse_case(TANK, "t.toml", "t", &["time.ned=2".into()])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.toml: --set time.ned=2: unknown field `ned`"), "{e}");
        // A syntax error: its line and column.
        let text = TANK.replace("width = 0.2", "width = 0.2 0.3");
        let line = text.lines().position(|l| l.contains("width = 0.2 0.3")).unwrap() + 1;
        let e = parse_case(&text, "bad.toml", "bad", &[]).unwrap_err().to_string();
        assert!(e.starts_with(&format!("bad.toml:{line}:")) && !e.contains('\n'), "{e}");
    }

    /// Geometry and numbers the machine or the scheme cannot take.
    #[test]
    fn rejects_too_many_particles_and_a_stray_kernel_or_sound_speed() {
        let e = parse_case(TANK, "t.toml", "t", &["particles.spacing=1e-5".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("particles.spacing") && e.contains("particles, more than"),
            "{e}"
        );
        for h in ["0.5", "3.5"] {
            let e = parse_case(TANK, "t.toml", "t", &[format!("particles.h_over_spacing={h}")])
                .unwrap_err()
                .to_string();
            assert!(e.contains("particles.h_over_spacing") && e.contains("[1, 3]"), "{e}");
        }
        let t1 = |set: &[&str]| load_repo_case("T1.toml", set).map(|_| ()).map_err(|e| e.to_string());
        // T1's 1.93 m/s stream: Mach 0.19 at c0 = 10 m/s passes (with a
        // warning), 0.39 at 5 m/s does not.
        assert!(t1(&["fluid.c0=10"]).is_ok());
        let e = t1(&["fluid.c0=5"]).unwrap_err();
        assert!(e.contains("fluid.c0 = 5: Mach number 0.386"), "{e}");
        let e = t1(&["scene.step_height=0.4"]).unwrap_err();
        assert!(e.contains("scene.step_height = 0.4: as high as the domain"), "{e}");
    }

    #[test]
    fn rejects_impossible_geometry() {
        let e = parse_case(TANK, "t.toml", "t", &["scene.depth=0.3".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("scene.depth") && e.contains("deeper"), "{e}");
        let e = parse_case(TANK, "t.toml", "t", &["particles.spacing=-1".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("particles.spacing"), "{e}");
    }

    #[test]
    fn a_switch_left_off_is_not_in_the_checkpointed_case_text() {
        // The checkpoint digest is that of the serialised case: a key added
        // later and left off must not change it (T1-dx005's 27 s checkpoint).
        let off = toml::to_string(&load_repo_case("T5.toml", &[]).unwrap()).unwrap();
        assert!(!off.contains("inflow_at_drop"), "{off}");
        let on = ["scene.inflow_at_drop=true", "scene.bed=\"wall_function\""];
        let on = toml::to_string(&load_repo_case("T5.toml", &on).unwrap()).unwrap();
        assert!(on.contains("inflow_at_drop = true"), "{on}");
    }

    #[test]
    fn a_toe_holding_tailgate_is_checked() {
        let hold = |extra: &[&str]| {
            let mut set = vec![
                "scene.tailgate_measure=\"depth\"",
                "scene.tailgate_window=0.25",
                "scene.tailgate_setpoint=0.0908",
                "scene.tailgate_station=1.45",
            ];
            set.extend_from_slice(extra);
            load_repo_case("validation/classical_jump.toml", &set)
        };
        assert!(hold(&[]).is_ok());
        let e = hold(&["scene.tailgate_ramp=20"]).unwrap_err().to_string();
        assert!(
            e.contains("classical_jump.toml") && e.contains("scene.tailgate_setpoint"),
            "{e}"
        );
        let e = hold(&["scene.tailgate_window=1.6"]).unwrap_err().to_string();
        assert!(e.contains("scene.tailgate_window"), "{e}");
        // Off, the new keys stay out of the case text (the checkpoint digest).
        let plain = toml::to_string(&load_repo_case("T1.toml", &[]).unwrap()).unwrap();
        assert!(
            !plain.contains("tailgate_window") && !plain.contains("tailgate_setpoint"),
            "{plain}"
        );
    }

    #[test]
    fn a_held_ramp_is_checked_and_stays_out_of_the_case_text_when_off() {
        let parse = |set: &[&str]| load_repo_case("T6.toml", set);
        let plain = toml::to_string(&parse(&[]).unwrap()).unwrap();
        assert!(!plain.contains("tailgate_ramp_hold"), "{plain}");
        let held = parse(&["scene.tailgate_ramp_hold=40", "scene.tailgate_ramp=100"]).unwrap();
        assert!(toml::to_string(&held).unwrap().contains("tailgate_ramp_hold = 40"));
        for bad in [
            ["scene.tailgate_ramp_hold=20", "scene.tailgate_ramp=20"],
            ["scene.tailgate_ramp_hold=-1", "scene.tailgate_ramp=20"],
        ] {
            let e = parse(&bad).unwrap_err().to_string();
            assert!(e.contains("T6.toml") && e.contains("scene.tailgate_ramp_hold"), "{e}");
        }
    }

    #[test]
    fn a_ramp_may_lower_the_gate_within_its_range() {
        let parse = |from: &str| load_repo_case("T6.toml", &[&format!("scene.tailgate_ramp_from={from}")]);
        for from in ["0.7", "1.0", "1.2", "1.5"] {
            assert!(parse(from).is_ok(), "{from}");
        }
        for from in ["0.66", "1.6", "0"] {
            let e = parse(from).unwrap_err().to_string();
            assert!(
                e.contains("T6.toml") && e.contains("scene.tailgate_ramp_from") && e.contains("(1/1.5, 1.5]"),
                "{e}"
            );
        }
    }

    #[test]
    fn a_subcritical_inflow_needs_its_key_which_stays_out_of_the_case_text_when_off() {
        let slow = [
            "scene.inflow_depth=0.10",
            "scene.inflow_velocity=0.5",
            "scene.tailwater_depth=0.137",
        ];
        let e = load_repo_case("T6.toml", &slow).unwrap_err().to_string();
        assert!(
            e.contains("T6.toml") && e.contains("scene.inflow_velocity") && e.contains("scene.subcritical_inflow"),
            "{e}"
        );
        let mut meant = slow.to_vec();
        meant.push("scene.subcritical_inflow=true");
        let case = load_repo_case("T6.toml", &meant).unwrap();
        assert!(toml::to_string(&case).unwrap().contains("subcritical_inflow = true"));
        let plain = toml::to_string(&load_repo_case("T6.toml", &[]).unwrap()).unwrap();
        assert!(!plain.contains("subcritical_inflow"), "{plain}");
    }

    #[test]
    fn the_shear_layer_key_is_checked_and_stays_out_of_the_case_text_when_off() {
        for (bad, why) in [
            ("turbulence.shear_layer=0.5", "[0, kappa)"),
            ("turbulence.shear_layer=-0.01", "[0, kappa)"),
        ] {
            let e = load_repo_case("T6.toml", &[bad]).unwrap_err().to_string();
            assert!(
                e.contains("T6.toml") && e.contains("turbulence.shear_layer") && e.contains(why),
                "{e}"
            );
        }
        let e = load_repo_case("T1b.toml", &["turbulence.shear_layer=0.01"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("mixing length only"), "{e}");
        let on = load_repo_case("T6.toml", &["turbulence.shear_layer=0.01"]).unwrap();
        assert!(toml::to_string(&on).unwrap().contains("shear_layer = 0.01"));
        let plain = toml::to_string(&load_repo_case("T6.toml", &[]).unwrap()).unwrap();
        assert!(!plain.contains("shear_layer"), "{plain}");
    }

    #[test]
    fn the_flow_at_the_drop_needs_bed_friction() {
        let e = load_repo_case("T5.toml", &["scene.inflow_at_drop=true"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("T5.toml") && e.contains("scene.inflow_at_drop") && e.contains("wall_function"),
            "{e}"
        );
        let ok = ["scene.inflow_at_drop=true", "scene.bed=\"wall_function\""];
        assert!(load_repo_case("T5.toml", &ok).is_ok());
        // At 0.0155 m the 0.0319 m stream at the drop (2.06 spacings) needs
        // a layer of about 0.0309 m 0.5 m upstream: under two spacings.
        let coarse = [ok[0], ok[1], "particles.spacing=0.0155"];
        let e = load_repo_case("T5.toml", &coarse).unwrap_err().to_string();
        assert!(e.contains("inflow layer") && e.contains("2 particle spacings"), "{e}");
    }
}
