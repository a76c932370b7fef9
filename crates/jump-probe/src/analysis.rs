//! From frames to probe series: spin-up, the two passes over the frames,
//! stations, and the metadata of `probes.parquet`.
//!
//! 1. Spin-up: frames with `t < spin_up` are left out. If that would leave
//!    fewer than half of the frames, the spin-up is lowered to the time of
//!    the first frame of the later half (and a note says so).
//! 2. First pass, per frame: surface profile, toe ([`crate::surface`]),
//!    roller window and jump type ([`crate::jump_type`]), the drop face's
//!    load ([`crate::face_load`]). The mean toe
//!    position is the mean over the frames where a toe was found.
//! 3. Stations from the mean toe `X`:
//!    - `eta_up` at `(x_inflow + X) / 2`, `eta_down` at `X + ETA_DOWN_YT yt`,
//!      both clamped to `[x_inflow + 2h, x_outflow - 2h]`;
//!    - the probes at `x = X + d` for each distance `d`; a distance whose
//!      probe falls outside `[x_inflow, x_outflow]` is skipped (noted).
//! 4. Second pass, per frame: `eta` at both stations, and at each probe
//!    - bed pressure `p`: the Shepard average, with the kernel weights of the
//!      point `PRESSURE_POINT_SPACINGS` spacings above the bed, of each
//!      neighbour's pressure carried hydrostatically down to the bed,
//!      `p_j + rho_j g (y_j - bed)` (exact for a hydrostatic field, also with
//!      the one-sided kernel support next to the bed);
//!    - `u`, `v`: Shepard averages at `NEAR_BED_HEIGHT` (0.01 m) above the bed.
//!
//!    A point with no water around it (colour below
//!    [`crate::field::SHEPARD_MIN_COLOUR`]) gives NaN (a gap for readers).
//!    `toe_x` is NaN in frames without a toe.

use std::path::{Path, PathBuf};

use serde_json::json;

use crate::bed_io::BedSeries;
use crate::error::{Error, Result};
use crate::face_load::{self, face_load};
use crate::field::{Field, Frame};
use crate::frames_io::{open_frames, FrameSource};
use crate::geometry::Channel;
use crate::jump_type::{self, classify, roller, summarise, JumpType, Roller, RunSummary};
use crate::output::{sort_rows, write_probes, ProbeRow};
use crate::surface::{self, find_toe, surface_elevation, surface_profile};

/// Default distances of the probes downstream of the mean toe \[m\].
pub const DEFAULT_DISTANCES: [f64; 5] = [0.07, 0.10, 0.20, 0.26, 1.00];
/// Default spin-up \[s\].
pub const DEFAULT_SPIN_UP: f64 = 10.0;
/// `eta_down` lies this many tailwater depths downstream of the mean toe.
pub const ETA_DOWN_YT: f64 = 6.0;
/// Height above the bed of the velocity probes \[m\].
pub const NEAR_BED_HEIGHT: f64 = 0.01;
/// Height above the bed of the pressure probe's kernel centre \[spacings\].
pub const PRESSURE_POINT_SPACINGS: f64 = 0.5;

/// Signal names of `probes.parquet`.
pub mod signal {
    pub const TOE_X: &str = "toe_x";
    pub const ETA_UP: &str = "eta_up";
    pub const ETA_DOWN: &str = "eta_down";
    pub const P: &str = "p";
    pub const U: &str = "u";
    pub const V: &str = "v";
    pub const JUMP_TYPE: &str = "jump_type";
    pub const CIRCULATION: &str = "circulation";
    pub const FACE_LOAD: &str = "face_load";
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Probe distances downstream of the mean toe \[m\].
    pub distances: Vec<f64>,
    /// Requested spin-up \[s\].
    pub spin_up: f64,
    /// Time-averaged bed probes (sph-run's `bed.parquet`): when given, the
    /// `p`, `u`, `v` series come from there instead of the frames.
    pub bed: Option<BedSeries>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            distances: DEFAULT_DISTANCES.to_vec(),
            spin_up: DEFAULT_SPIN_UP,
            bed: None,
        }
    }
}

impl Options {
    /// Checks the options.
    pub fn validate(&self) -> Result<()> {
        if !self.spin_up.is_finite() || self.spin_up < 0.0 {
            return Err(Error::InvalidOption(format!(
                "--spin-up {} must be a non-negative number of seconds",
                self.spin_up
            )));
        }
        if self.distances.is_empty() {
            return Err(Error::InvalidOption("--distances needs at least one distance".into()));
        }
        for (i, d) in self.distances.iter().enumerate() {
            if !d.is_finite() {
                return Err(Error::InvalidOption(format!(
                    "--distances: {d} is not a finite distance"
                )));
            }
            if self.distances[..i].contains(d) {
                return Err(Error::InvalidOption(format!("--distances: {d} is given twice")));
            }
        }
        Ok(())
    }
}

/// The surface-elevation stations \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stations {
    pub eta_up: f64,
    pub eta_down: f64,
}

/// One probe: distance from the mean toe and position \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    pub d: f64,
    pub x: f64,
}

/// First-pass result of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameState {
    pub t: f64,
    pub toe_x: Option<f64>,
    pub jump_type: Option<JumpType>,
    pub roller: Option<Roller>,
    /// The drop face's load in units of the B-jump limit's ([`crate::face_load`]).
    pub face_load: Option<f64>,
}

/// Everything [`analyse`] found.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub source: PathBuf,
    /// The bed-probe file the `p`, `u`, `v` series come from (None: the frames).
    pub bed_source: Option<PathBuf>,
    pub case_name: Option<String>,
    /// The spin-up applied \[s\] and the one asked for.
    pub spin_up: f64,
    pub spin_up_requested: f64,
    /// Frames in the input and frames analysed.
    pub frames_total: usize,
    pub frames: usize,
    pub mean_toe_x: f64,
    pub frames_without_toe: usize,
    pub stations: Stations,
    pub probes: Vec<Probe>,
    pub skipped_distances: Vec<f64>,
    pub states: Vec<FrameState>,
    /// Overall label; `None` with a flat bed.
    pub summary: Option<RunSummary>,
    /// The table, sorted.
    pub rows: Vec<ProbeRow>,
    /// Things the user should know (clamped spin-up, skipped probes, gaps).
    pub notes: Vec<String>,
}

/// The spin-up actually applied to frames at `times`: `requested`, lowered
/// so that at least half of the frames remain.
pub fn effective_spin_up(times: &[f64], requested: f64) -> f64 {
    let n = times.len();
    let keep = times.iter().filter(|&&t| t >= requested).count();
    let min_keep = n.div_ceil(2);
    if keep >= min_keep || n == 0 {
        requested
    } else {
        times[n - min_keep]
    }
}

/// Bed pressure at `x` (see the module documentation) \[Pa\].
pub fn bed_pressure(field: &Field, channel: &Channel, x: f64) -> Option<f64> {
    let bed = channel.bed(x);
    let frame = field.frame();
    field.shepard(x, bed + PRESSURE_POINT_SPACINGS * channel.spacing, |j| {
        frame.pressure_carried_to(j, bed)
    })
}

/// `(u, v)` at [`NEAR_BED_HEIGHT`] above the bed at `x` \[m/s\].
pub fn near_bed_velocity(field: &Field, channel: &Channel, x: f64) -> Option<(f64, f64)> {
    let y = channel.bed(x) + NEAR_BED_HEIGHT;
    let frame = field.frame();
    let u = field.shepard(x, y, |j| frame.u[j])?;
    let v = field.shepard(x, y, |j| frame.v[j])?;
    Some((u, v))
}

/// First-pass analysis of one frame.
pub fn frame_state(frame: &Frame, channel: &Channel) -> FrameState {
    let field = Field::new(frame, channel.h, channel.spacing);
    let profile = surface_profile(&field, channel);
    let toe_x = find_toe(&profile, channel);
    let roller = roller(frame, &profile, channel);
    FrameState {
        t: frame.t,
        toe_x,
        jump_type: classify(toe_x, &profile, roller.as_ref(), channel),
        roller,
        face_load: face_load(&field, channel),
    }
}

/// Stations for a mean toe position.
pub fn stations(channel: &Channel, mean_toe_x: f64) -> Stations {
    let lo = channel.x_inflow + 2.0 * channel.h;
    let hi = channel.x_outflow - 2.0 * channel.h;
    Stations {
        eta_up: (0.5 * (channel.x_inflow + mean_toe_x)).clamp(lo, hi),
        eta_down: (mean_toe_x + ETA_DOWN_YT * channel.yt).clamp(lo, hi),
    }
}

/// Runs both passes over `source`.
pub fn analyse(source: &dyn FrameSource, channel: &Channel, options: &Options) -> Result<Analysis> {
    options.validate()?;
    let path = source.source().to_path_buf();
    let times = source.times();
    if times.is_empty() {
        return Err(Error::NoData {
            path,
            reason: "no frames (the table has no rows)".into(),
        });
    }
    let spin_up = effective_spin_up(times, options.spin_up);
    let mut notes = Vec::new();
    if spin_up != options.spin_up {
        notes.push(format!(
            "spin-up lowered from {} s to {} s so that at least half of the {} frames ({} s to {} s) remain",
            options.spin_up,
            spin_up,
            times.len(),
            times[0],
            times[times.len() - 1]
        ));
    }

    // Pass 1: toe and jump type.
    let mut states = Vec::new();
    source.for_each_frame(spin_up, &mut |frame| {
        states.push(frame_state(frame, channel));
        Ok(())
    })?;
    let toes: Vec<f64> = states.iter().filter_map(|s| s.toe_x).collect();
    if toes.is_empty() {
        return Err(Error::NoData {
            path,
            reason: format!(
                "no jump toe in any of the {} frames from t = {spin_up} s on: the surface never rises from the \
                 supercritical depth y1 = {} m towards the tailwater depth yt = {} m",
                states.len(),
                channel.y1,
                channel.yt
            ),
        });
    }
    let mean_toe_x = toes.iter().sum::<f64>() / toes.len() as f64;
    let frames_without_toe = states.len() - toes.len();
    if frames_without_toe > 0 {
        notes.push(format!(
            "no toe found in {frames_without_toe} of {} frames (toe_x is NaN there)",
            states.len()
        ));
    }
    let stations = stations(channel, mean_toe_x);
    let mut probes = Vec::new();
    let mut skipped_distances = Vec::new();
    for &d in &options.distances {
        let x = mean_toe_x + d;
        if (channel.x_inflow..=channel.x_outflow).contains(&x) {
            probes.push(Probe { d, x });
        } else {
            skipped_distances.push(d);
            notes.push(format!(
                "d = {d} m skipped: x = {x} m is outside the fluid region {}..{} m",
                channel.x_inflow, channel.x_outflow
            ));
        }
    }

    // Pass 2: surface stations and probes.
    let mut rows = Vec::with_capacity(states.len() * (6 + 3 * probes.len()));
    for s in &states {
        rows.push(ProbeRow {
            signal: signal::TOE_X,
            d: None,
            t: s.t,
            value: s.toe_x.unwrap_or(f64::NAN),
        });
        let drop_signals = [
            (signal::JUMP_TYPE, s.jump_type.map(JumpType::code)),
            (signal::CIRCULATION, s.roller.map(|r| r.circulation)),
            (signal::FACE_LOAD, s.face_load),
        ];
        for (signal, value) in drop_signals {
            if let Some(value) = value {
                rows.push(ProbeRow {
                    signal,
                    d: None,
                    t: s.t,
                    value,
                });
            }
        }
    }
    let mut gaps = vec![0usize; probes.len()];
    source.for_each_frame(spin_up, &mut |frame| {
        let field = Field::new(frame, channel.h, channel.spacing);
        let t = frame.t;
        for (signal, x) in [(signal::ETA_UP, stations.eta_up), (signal::ETA_DOWN, stations.eta_down)] {
            rows.push(ProbeRow {
                signal,
                d: None,
                t,
                value: surface_elevation(&field, channel, x),
            });
        }
        if options.bed.is_some() {
            return Ok(());
        }
        for (k, probe) in probes.iter().enumerate() {
            let p = bed_pressure(&field, channel, probe.x);
            let uv = near_bed_velocity(&field, channel, probe.x);
            if p.is_none() || uv.is_none() {
                gaps[k] += 1;
            }
            let (u, v) = uv.unwrap_or((f64::NAN, f64::NAN));
            for (signal, value) in [(signal::P, p.unwrap_or(f64::NAN)), (signal::U, u), (signal::V, v)] {
                rows.push(ProbeRow {
                    signal,
                    d: Some(probe.d),
                    t,
                    value,
                });
            }
        }
        Ok(())
    })?;
    // With the bed probes: p, u, v at every row time of bed.parquet after
    // the spin-up (a higher rate than the frames).
    if let Some(bed) = &options.bed {
        // The bed probes of the same run end where its frames do (each file
        // with its last interval); another run's would be taken silently.
        let frames_end = times[times.len() - 1];
        let interval = if times.len() > 1 {
            (frames_end - times[0]) / (times.len() - 1) as f64
        } else {
            0.0
        };
        let bed_end = bed.t.last().copied().unwrap_or(f64::NAN);
        let gap = (bed_end - frames_end).abs();
        if gap.is_nan() || gap > 2.0 * interval + 0.05 {
            return Err(Error::NoData {
                path: bed.path.clone(),
                reason: format!(
                    "bed probes end at t = {bed_end} s, the frames at t = {frames_end} s: not the same run's bed.parquet?"
                ),
            });
        }
        let first = bed.t.partition_point(|&t| t < spin_up - 1e-9 * spin_up.max(1.0));
        if bed.t.len() - first < 2 {
            return Err(Error::NoData {
                path: bed.path.clone(),
                reason: format!("fewer than two bed-probe rows from t = {spin_up} s on"),
            });
        }
        for frame in first..bed.t.len() {
            let t = bed.t[frame];
            for (k, probe) in probes.iter().enumerate() {
                let [p, u, v] = bed.interpolate(frame, probe.x);
                if !(p.is_finite() && u.is_finite() && v.is_finite()) {
                    gaps[k] += 1;
                }
                for (signal, value) in [(signal::P, p), (signal::U, u), (signal::V, v)] {
                    rows.push(ProbeRow {
                        signal,
                        d: Some(probe.d),
                        t,
                        value,
                    });
                }
            }
        }
    }
    for (probe, &n) in probes.iter().zip(&gaps) {
        if n > 0 {
            notes.push(format!(
                "d = {} m (x = {} m): no water at the probe in {n} frames (NaN there)",
                probe.d, probe.x
            ));
        }
    }
    sort_rows(&mut rows);

    let kinds: Option<Vec<JumpType>> = states.iter().map(|s| s.jump_type).collect();
    let t: Vec<f64> = states.iter().map(|s| s.t).collect();
    let summary = kinds.and_then(|k| summarise(&t, &k));
    Ok(Analysis {
        source: path,
        bed_source: options.bed.as_ref().map(|b| b.path.clone()),
        case_name: None,
        spin_up,
        spin_up_requested: options.spin_up,
        frames_total: times.len(),
        frames: states.len(),
        mean_toe_x,
        frames_without_toe,
        stations,
        probes,
        skipped_distances,
        states,
        summary,
        rows,
        notes,
    })
}

impl Analysis {
    /// Key-value metadata of `probes.parquet`.
    pub fn metadata(&self) -> Vec<(String, String)> {
        let mut m: Vec<(String, String)> = vec![
            ("source".into(), self.source.display().to_string()),
            (
                "bed_source".into(),
                self.bed_source.as_ref().map_or("none".into(), |p| p.display().to_string()),
            ),
            ("jump_probe_version".into(), env!("CARGO_PKG_VERSION").into()),
            ("mean_toe_x".into(), self.mean_toe_x.to_string()),
            (
                "stations".into(),
                json!({"eta_up": self.stations.eta_up, "eta_down": self.stations.eta_down}).to_string(),
            ),
            (
                "distances".into(),
                json!(self.probes.iter().map(|p| p.d).collect::<Vec<_>>()).to_string(),
            ),
            (
                "probe_x".into(),
                json!(self.probes.iter().map(|p| p.x).collect::<Vec<_>>()).to_string(),
            ),
            ("spin_up".into(), self.spin_up.to_string()),
            ("spin_up_requested".into(), self.spin_up_requested.to_string()),
            ("frames".into(), self.frames.to_string()),
            ("frames_without_toe".into(), self.frames_without_toe.to_string()),
            (
                "units".into(),
                json!({"toe_x": "m", "eta_up": "m", "eta_down": "m", "p": "Pa", "u": "m/s", "v": "m/s",
                       "jump_type": "0 = A-jump, 1 = wave jump, 2 = B-jump", "circulation": "m^2/s",
                       "face_load": "1 (the B-jump limit's load rho_w g s (2 y1 + s) / 2)", "d": "m", "t": "s"})
                .to_string(),
            ),
            (
                "method".into(),
                json!({
                    "eta": "absolute elevation y of the free surface: colour function (Wendland C2, V = spacing^2) \
                            = 0.5 on a vertical line, spray and small voids filtered",
                    "colour_threshold": surface::COLOUR_THRESHOLD,
                    "min_water_spacings": surface::MIN_WATER_SPACINGS,
                    "max_air_gap_spacings": surface::MAX_AIR_GAP_SPACINGS,
                    "toe_detect_fraction": surface::TOE_DETECT_FRACTION,
                    "toe_foot_fraction": surface::TOE_FOOT_FRACTION,
                    "p": if self.bed_source.is_some() {
                        "mean over each bed interval (sph-run bed.parquet rows, linear between stations) of the Shepard average at 0.5 spacing above the bed of p_j + rho_j g (y_j - bed)"
                    } else {
                        "Shepard average at 0.5 spacing above the bed of p_j + rho_j g (y_j - bed)"
                    },
                    "uv": if self.bed_source.is_some() { "bed-interval mean (bed.parquet)" } else { "instantaneous (frames)" },
                    "uv_height": NEAR_BED_HEIGHT,
                    "eta_down_yt": ETA_DOWN_YT,
                    "a_jump_toe_margin_y1": jump_type::A_JUMP_TOE_MARGIN_Y1,
                    "roller_window_yt": jump_type::ROLLER_WINDOW_YT,
                    "circulation_threshold": jump_type::CIRCULATION_THRESHOLD,
                    "debounce_s": jump_type::DEBOUNCE_SECONDS,
                    "pure_state_fraction": jump_type::PURE_STATE_FRACTION,
                    "face_load": "instantaneous (frames): midpoint integral over the face's height of the Shepard \
                                  average, over the particles downstream of the face, of p_j + rho_j g (y_j - y), \
                                  over rho_w g s (2 y1 + s) / 2",
                    "face_offset_spacings": face_load::FACE_OFFSET_SPACINGS,
                    "face_points_per_spacing": face_load::FACE_POINTS_PER_SPACING,
                    "water_density": face_load::WATER_DENSITY,
                })
                .to_string(),
            ),
        ];
        if !self.skipped_distances.is_empty() {
            m.push(("distances_skipped".into(), json!(self.skipped_distances).to_string()));
        }
        if let Some(name) = &self.case_name {
            m.push(("case_name".into(), name.clone()));
        }
        match &self.summary {
            Some(s) => {
                m.push(("run_label".into(), s.label.as_str().into()));
                for (kind, f) in JumpType::ALL.iter().zip(s.fractions) {
                    let key = match kind {
                        JumpType::AJump => "fraction_a_jump",
                        JumpType::WaveJump => "fraction_wave_jump",
                        JumpType::BJump => "fraction_b_jump",
                    };
                    m.push((key.into(), f.to_string()));
                }
                m.push(("alternations".into(), s.alternations.to_string()));
            }
            None => m.push(("run_label".into(), "none (flat bed)".into())),
        }
        m
    }
}

/// Reads `input`, analyses it and writes `output` atomically.
pub fn run(input: &Path, output: &Path, options: &Options) -> Result<Analysis> {
    options.validate()?;
    if is_same_file(input, output) {
        return Err(Error::InvalidOption(format!(
            "the output {} is the input frames file {}; writing it would destroy the frames",
            output.display(),
            input.display()
        )));
    }
    let file = open_frames(input)?;
    let mut analysis = analyse(&file, &file.channel, options)?;
    analysis.case_name = file.case_name.clone();
    write_probes(output, &analysis.rows, &analysis.metadata())?;
    Ok(analysis)
}

/// Whether two paths name one existing file (through links and `..`).
pub fn is_same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames_io::MemoryFrames;
    use crate::geometry::GRAVITY;
    use crate::jump_type::RunLabel;
    use crate::test_support::{channel, lattice};

    #[test]
    fn spin_up_keeps_at_least_half_of_the_frames() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        assert_eq!(effective_spin_up(&t, 3.0), 3.0);
        assert_eq!(effective_spin_up(&t, 5.0), 5.0);
        assert_eq!(effective_spin_up(&t, 5.5), 5.0);
        assert_eq!(effective_spin_up(&t, 100.0), 5.0);
        let t: Vec<f64> = (0..5).map(f64::from).collect();
        assert_eq!(effective_spin_up(&t, 100.0), 2.0);
        assert_eq!(effective_spin_up(&[7.0], 100.0), 7.0);
    }

    #[test]
    fn bed_pressure_of_a_hydrostatic_lattice_is_exact() {
        let c = channel();
        let s = c.tailwater_surface();
        let mut frame = lattice(&c, |_| s);
        for j in 0..frame.len() {
            frame.rho[j] = 1000.0;
            frame.p[j] = 1000.0 * GRAVITY * (s - frame.y[j]);
        }
        let field = Field::new(&frame, c.h, c.spacing);
        for x in [0.3, 0.7, 1.234] {
            let p = bed_pressure(&field, &c, x).unwrap();
            let exact = 1000.0 * GRAVITY * (s - c.bed(x));
            assert!((p - exact).abs() < 1e-9, "x = {x}: {p} vs {exact}");
        }
        assert!(bed_pressure(&field, &c, 2.5).is_none());
    }

    #[test]
    fn near_bed_velocity_is_shepard_interpolated() {
        let c = channel();
        let mut frame = lattice(&c, |_| c.tailwater_surface());
        for j in 0..frame.len() {
            frame.u[j] = 0.3 + 2.0 * frame.x[j];
            frame.v[j] = -0.1;
        }
        let field = Field::new(&frame, c.h, c.spacing);
        // x on a particle column: the lattice is symmetric in x about it.
        let (u, v) = near_bed_velocity(&field, &c, 1.005).unwrap();
        assert!((u - (0.3 + 2.0 * 1.005)).abs() < 1e-12, "{u}");
        assert!((v + 0.1).abs() < 1e-12, "{v}");
    }

    /// Frames of an A-jump whose toe oscillates, at 0.5 s.
    fn frames(n: usize) -> Vec<Frame> {
        let c = channel();
        (0..n)
            .map(|k| {
                let t = 0.5 * k as f64;
                let x0 = 0.3 + 0.02 * (k % 3) as f64;
                let mut f = lattice(&c, |x| if x < x0 { c.bed(x) + c.y1 } else { c.tailwater_surface() });
                let s = c.tailwater_surface();
                for j in 0..f.len() {
                    if f.y[j] < s {
                        f.p[j] = 1000.0 * GRAVITY * (s - f.y[j]);
                    }
                    f.u[j] = 0.4;
                }
                f.t = t;
                f
            })
            .collect()
    }

    #[test]
    fn bed_probes_replace_the_frame_interpolation_of_p_u_v() {
        let c = channel();
        let source = MemoryFrames::new("mem", frames(6));
        // Stations every 0.05 m over the channel, rows every 0.25 s (twice
        // the frame rate); p = 1000 + 10 x + t, u = 2 t, v = -x: linear, so
        // the interpolated series are exact.
        let x: Vec<f64> = (0..=40).map(|k| c.x_inflow + 0.05 * k as f64).collect();
        let t: Vec<f64> = (0..=10).map(|k| 0.25 * k as f64).collect();
        let values = t
            .iter()
            .map(|&t| x.iter().map(|&x| [1000.0 + 10.0 * x + t, 2.0 * t, -x]).collect())
            .collect();
        let bed = BedSeries {
            path: "bed.parquet".into(),
            t: t.clone(),
            x,
            values,
        };
        let options = Options {
            distances: vec![0.07],
            spin_up: 1.0,
            bed: Some(bed.clone()),
        };
        let a = analyse(&source, &c, &options).unwrap();
        let xp = a.probes[0].x;
        let rows = |s: &'static str| a.rows.iter().filter(move |r| r.signal == s && r.d == Some(0.07));
        // The bed rows from t = 1 s on: 1.0, 1.25, ..., 2.5.
        assert_eq!(rows("p").map(|r| r.t).collect::<Vec<_>>(), t[4..].to_vec());
        for r in rows("p") {
            assert!(
                (r.value - (1000.0 + 10.0 * xp + r.t)).abs() < 1e-9,
                "{} at t = {}",
                r.value,
                r.t
            );
        }
        for r in rows("u") {
            assert!((r.value - 2.0 * r.t).abs() < 1e-12);
        }
        for r in rows("v") {
            assert!((r.value + xp).abs() < 1e-12);
        }
        // The surface series keep the frame times.
        assert_eq!(a.rows.iter().filter(|r| r.signal == "eta_up").count(), 4);
        let md = a.metadata();
        assert!(md.iter().any(|(k, v)| k == "bed_source" && v == "bed.parquet"));
        // A bed file that ends long before the frames (another run's) is
        // refused, naming it.
        let mut short = bed.clone();
        short.t.truncate(4);
        short.values.truncate(4);
        let refused = |bed: BedSeries| {
            let options = Options {
                bed: Some(bed),
                ..options.clone()
            };
            analyse(&source, &c, &options).unwrap_err().to_string()
        };
        let e = refused(short);
        assert!(
            e.starts_with("bed.parquet: bed probes end at t = 0.75 s, the frames at t = 2.5 s"),
            "{e}"
        );
        // One with a single row after the spin-up, too.
        let mut last = bed;
        last.t.drain(..10);
        last.values.drain(..10);
        let e = refused(last);
        assert!(e.starts_with("bed.parquet: fewer than two bed-probe rows"), "{e}");
    }

    #[test]
    fn analyses_constructed_frames() {
        let c = channel();
        let source = MemoryFrames::new("mem", frames(6));
        let options = Options {
            distances: vec![0.07, 0.2, 5.0],
            spin_up: 1.0,
            bed: None,
        };
        let a = analyse(&source, &c, &options).unwrap();
        assert_eq!(a.spin_up, 1.0);
        assert_eq!(a.frames, 4);
        assert!(a.rows.iter().all(|r| r.t >= 1.0));
        // Toes at 0.34, 0.30, 0.32, 0.34 (each within a spacing).
        assert!((a.mean_toe_x - 0.325).abs() < c.spacing, "{}", a.mean_toe_x);
        assert_eq!(a.probes.len(), 2);
        assert_eq!(a.skipped_distances, [5.0]);
        assert!(a.notes.iter().any(|n| n.contains("d = 5 m skipped")), "{:?}", a.notes);
        assert!((a.stations.eta_up - 0.5 * (c.x_inflow + a.mean_toe_x)).abs() < 1e-12);
        assert!((a.stations.eta_down - (a.mean_toe_x + 6.0 * c.yt)).abs() < 1e-12);
        assert_eq!(a.summary.as_ref().unwrap().label, RunLabel::AJump);

        let series = |s: &str, d: Option<f64>| -> Vec<f64> {
            a.rows
                .iter()
                .filter(|r| r.signal == s && r.d == d)
                .map(|r| r.value)
                .collect()
        };
        assert_eq!(series("jump_type", None), [0.0; 4]);
        for e in series("eta_up", None) {
            assert!((e - (c.upper_bed() + c.y1)).abs() < 0.1 * c.spacing, "{e}");
        }
        for e in series("eta_down", None) {
            assert!((e - c.tailwater_surface()).abs() < 0.1 * c.spacing, "{e}");
        }
        for &d in &[0.07, 0.2] {
            let x = a.mean_toe_x + d;
            for p in series("p", Some(d)) {
                let exact = 1000.0 * GRAVITY * (c.tailwater_surface() - c.bed(x));
                assert!((p - exact).abs() < 1e-6, "{p} vs {exact}");
            }
            for u in series("u", Some(d)) {
                assert!((u - 0.4).abs() < 1e-12);
            }
            assert_eq!(series("v", Some(d)).len(), 4);
        }
        let md = a.metadata();
        let get = |k: &str| md.iter().find(|(key, _)| key == k).map(|(_, v)| v.clone());
        assert_eq!(get("run_label").as_deref(), Some("A-jump"));
        assert_eq!(get("spin_up").as_deref(), Some("1"));
        assert_eq!(get("distances").as_deref(), Some("[0.07,0.2]"));
        assert_eq!(get("distances_skipped").as_deref(), Some("[5.0]"));
        assert_eq!(get("fraction_a_jump").as_deref(), Some("1"));
        assert_eq!(get("alternations").as_deref(), Some("0"));
    }

    #[test]
    fn spin_up_is_clamped_and_options_checked() {
        let c = channel();
        let source = MemoryFrames::new("mem", frames(5));
        let a = analyse(&source, &c, &Options::default()).unwrap();
        assert_eq!(a.spin_up, 1.0);
        assert_eq!(a.frames, 3);
        assert!(a.notes[0].contains("spin-up lowered from 10 s to 1 s"), "{:?}", a.notes);

        let bad = Options {
            distances: vec![0.1, 0.1],
            spin_up: 0.0,
            bed: None,
        };
        let e = analyse(&source, &c, &bad).unwrap_err().to_string();
        assert!(e.contains("given twice"), "{e}");
        let bad = Options {
            distances: vec![0.1],
            spin_up: -1.0,
            bed: None,
        };
        assert!(analyse(&source, &c, &bad).is_err());
    }

    #[test]
    fn no_toe_anywhere_is_an_error() {
        let c = channel();
        let f = lattice(&c, |x| c.bed(x) + c.y1);
        let source = MemoryFrames::new("flat.parquet", vec![f]);
        let e = analyse(&source, &c, &Options::default()).unwrap_err().to_string();
        assert!(e.starts_with("flat.parquet: no jump toe"), "{e}");
        let source = MemoryFrames::new("empty.parquet", vec![]);
        let e = analyse(&source, &c, &Options::default()).unwrap_err().to_string();
        assert!(e.contains("no frames"), "{e}");
    }
}
