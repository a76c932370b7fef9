//! Jump type per frame, and the overall label of a run.
//!
//! ## Per frame (only with a drop, `step_x` given)
//! 1. **A-jump (0)**: a toe was found upstream of the drop,
//!    `x_toe < step_x - A_JUMP_TOE_MARGIN_Y1 * y1`, and the surface is still
//!    raised over the edge of the drop: on the last column upstream of
//!    `step_x`, `eta` is above the toe's foot level (see [`crate::surface`]).
//! 2. Otherwise the roller beside the drop decides. In the window
//!    `step_x <= x <= step_x + ROLLER_WINDOW_YT * yt`, over the particles
//!    between `bed_lower + BED_LAYER_SPACINGS * spacing` (the wall layer is
//!    left out: its vorticity belongs to the bed's boundary layer, not to a
//!    roller) and the free surface of their column, the circulation
//!    `Gamma = sum vort_j spacing^2` is taken relative to the unit discharge,
//!    `gamma = Gamma / (v1 y1)`. With flow from left to right:
//!    - `gamma <= -CIRCULATION_THRESHOLD`: a clockwise roller under the jet
//!      dominates: **wave jump (1)**;
//!    - `gamma >= CIRCULATION_THRESHOLD`: an anti-clockwise (surface) roller
//!      over a plunging jet: **B-jump (2)**;
//!    - in between, the near-bed velocity decides: the mean `u` of the
//!      window's particles less than `NEAR_BED_BAND_SPACINGS` spacings above
//!      the lower bed is negative (backflow of a bottom roller under the jet)
//!      for a wave jump, otherwise (the jet runs along the bed) a B-jump.
//!
//! With a flat bed the classes do not apply and no type is given.
//!
//! ## Overall label
//! The per-frame states are debounced ([`debounce`]): a run of one state
//! shorter than [`DEBOUNCE_SECONDS`] (frames times the median frame
//! interval) is absorbed by the longer of its neighbours, shortest run
//! first, until every run is long enough. On the debounced sequence, the
//! fraction of frames in each state (frames are evenly spaced in time) and
//! the number of alternations (state changes) are counted. One state above
//! [`PURE_STATE_FRACTION`]: `A-jump`, `wave jump` or `B-jump`. Otherwise the
//! run alternates: `A-wave` if the A-jump fraction is at least the B-jump
//! fraction, else `B-wave`; if the wave jump itself takes less than
//! `1 - PURE_STATE_FRACTION` of the time, the alternation is directly between
//! A- and B-jumps, labelled `A-B` (a case outside the paper's classes).

use crate::field::Frame;
use crate::geometry::Channel;
use crate::surface::{toe_levels, Profile};

/// A toe further upstream than `step_x - A_JUMP_TOE_MARGIN_Y1 * y1` makes an A-jump.
pub const A_JUMP_TOE_MARGIN_Y1: f64 = 1.0;
/// Length of the roller window downstream of the drop's face [tailwater depths].
pub const ROLLER_WINDOW_YT: f64 = 4.0;
/// Particles closer than this to the lower bed are left out of the circulation \[spacings\].
pub const BED_LAYER_SPACINGS: f64 = 1.0;
/// Height of the near-bed band for the backflow test \[spacings\].
pub const NEAR_BED_BAND_SPACINGS: f64 = 2.0;
/// `|Gamma| / (v1 y1)` above which the roller's sense decides the type.
pub const CIRCULATION_THRESHOLD: f64 = 0.25;
/// Runs of one state shorter than this are debounced \[s\].
pub const DEBOUNCE_SECONDS: f64 = 1.0;
/// A state held more than this fraction of the time labels the run.
pub const PURE_STATE_FRACTION: f64 = 0.9;

/// Jump type of one frame; the discriminant is the value written to
/// `probes.parquet`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum JumpType {
    AJump = 0,
    WaveJump = 1,
    BJump = 2,
}

impl JumpType {
    /// All types, in code order.
    pub const ALL: [JumpType; 3] = [JumpType::AJump, JumpType::WaveJump, JumpType::BJump];

    /// Value in the `jump_type` signal.
    pub fn code(self) -> f64 {
        self as u8 as f64
    }

    /// Human-readable name.
    pub fn name(self) -> &'static str {
        match self {
            JumpType::AJump => "A-jump",
            JumpType::WaveJump => "wave jump",
            JumpType::BJump => "B-jump",
        }
    }
}

/// What the roller window shows in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roller {
    /// `sum vort spacing^2` over the window \[m^2/s\] (negative: clockwise).
    pub circulation: f64,
    /// Mean `u` of the window's near-bed particles \[m/s\], if any.
    pub near_bed_u: Option<f64>,
    /// Particles counted in the circulation.
    pub particles: usize,
}

/// The roller window of a frame (see the module documentation); `None`
/// with a flat bed.
pub fn roller(frame: &Frame, profile: &Profile, channel: &Channel) -> Option<Roller> {
    let step_x = channel.step_x?;
    let x_end = step_x + ROLLER_WINDOW_YT * channel.yt;
    let bottom = channel.bed_lower + BED_LAYER_SPACINGS * channel.spacing;
    let band = channel.bed_lower + NEAR_BED_BAND_SPACINGS * channel.spacing;
    let area = channel.spacing * channel.spacing;
    let (mut circulation, mut particles) = (0.0, 0usize);
    let (mut u_sum, mut u_count) = (0.0, 0usize);
    for j in 0..frame.len() {
        let (x, y) = (frame.x[j], frame.y[j]);
        if x < step_x || x > x_end || y < channel.bed_lower {
            continue;
        }
        let Some(i) = profile.column_of(channel, x) else {
            continue;
        };
        if y > profile.eta[i] {
            continue;
        }
        if y >= bottom {
            circulation += frame.vort[j] * area;
            particles += 1;
        }
        if y < band {
            u_sum += frame.u[j];
            u_count += 1;
        }
    }
    Some(Roller {
        circulation,
        near_bed_u: (u_count > 0).then(|| u_sum / u_count as f64),
        particles,
    })
}

/// Type of one frame from its toe, surface profile and roller window;
/// `None` with a flat bed.
pub fn classify(toe: Option<f64>, profile: &Profile, roller: Option<&Roller>, channel: &Channel) -> Option<JumpType> {
    let step_x = channel.step_x?;
    if let Some(x_toe) = toe {
        if x_toe < step_x - A_JUMP_TOE_MARGIN_Y1 * channel.y1 && raised_over_edge(profile, channel, step_x) {
            return Some(JumpType::AJump);
        }
    }
    let roller = roller?;
    let gamma = roller.circulation / channel.unit_discharge();
    Some(if gamma <= -CIRCULATION_THRESHOLD {
        JumpType::WaveJump
    } else if gamma >= CIRCULATION_THRESHOLD {
        JumpType::BJump
    } else if roller.near_bed_u.is_some_and(|u| u < 0.0) {
        JumpType::WaveJump
    } else {
        JumpType::BJump
    })
}

/// The surface on the last column upstream of the drop is above the toe's foot level.
fn raised_over_edge(profile: &Profile, channel: &Channel, step_x: f64) -> bool {
    let Some(i) = profile.column_of(channel, step_x - 0.5 * channel.spacing) else {
        return false;
    };
    let x = profile.x[i];
    x < step_x && toe_levels(channel, x).is_some_and(|(foot, _)| profile.eta[i] > foot)
}

/// Overall label of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunLabel {
    AJump,
    WaveJump,
    BJump,
    AWave,
    BWave,
    AB,
}

impl RunLabel {
    /// The label written to the metadata.
    pub fn as_str(self) -> &'static str {
        match self {
            RunLabel::AJump => "A-jump",
            RunLabel::WaveJump => "wave jump",
            RunLabel::BJump => "B-jump",
            RunLabel::AWave => "A-wave",
            RunLabel::BWave => "B-wave",
            RunLabel::AB => "A-B",
        }
    }
}

/// The overall character of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub label: RunLabel,
    /// Fraction of frames in each state of the debounced sequence, indexed by code.
    pub fractions: [f64; 3],
    /// State changes in the debounced sequence.
    pub alternations: usize,
    /// The debounced sequence.
    pub debounced: Vec<JumpType>,
}

/// Median spacing of `t` (1 when there are fewer than two samples).
fn median_interval(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if d.is_empty() {
        return 1.0;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Debounces a state sequence sampled at times `t`: runs shorter than
/// `min_duration` are absorbed by the longer neighbour (the earlier one on a
/// tie), the shortest (earliest on a tie) first.
pub fn debounce(t: &[f64], states: &[JumpType], min_duration: f64) -> Vec<JumpType> {
    assert_eq!(t.len(), states.len(), "one time per state");
    let dt = median_interval(t);
    let min_frames = min_duration / dt * (1.0 - 1e-9);
    // Run-length encoding: (state, frames).
    let mut runs: Vec<(JumpType, usize)> = Vec::new();
    for &s in states {
        match runs.last_mut() {
            Some((last, n)) if *last == s => *n += 1,
            _ => runs.push((s, 1)),
        }
    }
    while runs.len() > 1 {
        let Some(k) = (0..runs.len())
            .filter(|&k| (runs[k].1 as f64) < min_frames)
            .min_by_key(|&k| runs[k].1)
        else {
            break;
        };
        let left = k.checked_sub(1).map(|i| runs[i].1);
        let right = runs.get(k + 1).map(|r| r.1);
        let target = match (left, right) {
            (Some(l), Some(r)) if r > l => k + 1,
            (Some(_), _) => k - 1,
            (None, _) => k + 1,
        };
        runs[k].0 = runs[target].0;
        // Merge equal neighbours.
        let mut merged: Vec<(JumpType, usize)> = Vec::with_capacity(runs.len());
        for r in runs {
            match merged.last_mut() {
                Some((s, n)) if *s == r.0 => *n += r.1,
                _ => merged.push(r),
            }
        }
        runs = merged;
    }
    runs.into_iter().flat_map(|(s, n)| std::iter::repeat_n(s, n)).collect()
}

/// Debounces the states and labels the run (see the module documentation);
/// `None` for an empty sequence.
pub fn summarise(t: &[f64], states: &[JumpType]) -> Option<RunSummary> {
    if states.is_empty() {
        return None;
    }
    let debounced = debounce(t, states, DEBOUNCE_SECONDS);
    let mut counts = [0usize; 3];
    for &s in &debounced {
        counts[s as usize] += 1;
    }
    let n = debounced.len() as f64;
    let fractions = counts.map(|c| c as f64 / n);
    let alternations = debounced.windows(2).filter(|w| w[0] != w[1]).count();
    let [a, w, b] = fractions;
    let label = if a > PURE_STATE_FRACTION {
        RunLabel::AJump
    } else if w > PURE_STATE_FRACTION {
        RunLabel::WaveJump
    } else if b > PURE_STATE_FRACTION {
        RunLabel::BJump
    } else if w < 1.0 - PURE_STATE_FRACTION {
        RunLabel::AB
    } else if a >= b {
        RunLabel::AWave
    } else {
        RunLabel::BWave
    };
    Some(RunSummary {
        label,
        fractions,
        alternations,
        debounced,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Field;
    use crate::surface::{find_toe, surface_profile};
    use crate::test_support::{channel, lattice};
    use proptest::prelude::*;
    use JumpType::{AJump as A, BJump as B, WaveJump as W};

    /// A jump with its toe at the drop (supercritical on the upper bed,
    /// tailwater below the drop, still) and a solid-body roller of angular
    /// velocity `omega` (positive: anti-clockwise) in a disc beside the
    /// drop's face, clear of the bed layer.
    fn roller_flow(omega: f64) -> Frame {
        let c = channel();
        let step = c.step_x.unwrap();
        let mut frame = lattice(&c, |x| {
            if x < step {
                c.bed(x) + c.y1
            } else {
                c.tailwater_surface()
            }
        });
        let (xc, yc, radius) = (step + 0.2, c.bed_lower + 0.5 * c.yt, 0.5 * c.yt - 0.012);
        for j in 0..frame.len() {
            let (x, y) = (frame.x[j], frame.y[j]);
            if x < step {
                frame.u[j] = c.v1;
            } else if (x - xc).powi(2) + (y - yc).powi(2) < radius * radius {
                frame.u[j] = -omega * (y - yc);
                frame.v[j] = omega * (x - xc);
                frame.vort[j] = 2.0 * omega;
            }
        }
        frame
    }

    fn classify_frame(frame: &Frame) -> (Option<JumpType>, Option<f64>, Roller) {
        let c = channel();
        let field = Field::new(frame, c.h, c.spacing);
        let profile = surface_profile(&field, &c);
        let toe = find_toe(&profile, &c);
        let r = roller(frame, &profile, &c).unwrap();
        (classify(toe, &profile, Some(&r), &c), toe, r)
    }

    #[test]
    fn clockwise_roller_behind_the_drop_is_a_wave_jump() {
        let (kind, toe, r) = classify_frame(&roller_flow(-10.0));
        assert_eq!(kind, Some(W));
        assert!(toe.unwrap() >= channel().step_x.unwrap() - channel().spacing);
        assert!(r.circulation < 0.0 && r.near_bed_u.unwrap() < 0.0, "{r:?}");
    }

    #[test]
    fn anticlockwise_roller_behind_the_drop_is_a_b_jump() {
        let (kind, _, r) = classify_frame(&roller_flow(10.0));
        assert_eq!(kind, Some(B));
        assert!(r.circulation > 0.0, "{r:?}");
    }

    #[test]
    fn circulation_is_the_area_integral_of_vorticity() {
        // Solid-body rotation: Gamma = 2 omega * disc area (lattice-counted).
        let omega = -4.0;
        let frame = roller_flow(omega);
        let (_, _, r) = classify_frame(&frame);
        let disc = frame.vort.iter().filter(|&&w| w != 0.0).count();
        assert!(r.particles >= disc);
        let expected = 2.0 * omega * disc as f64 * 1e-4;
        assert!(
            (r.circulation - expected).abs() < 1e-12,
            "{} vs {expected}",
            r.circulation
        );
    }

    #[test]
    fn weak_roller_falls_back_on_near_bed_velocity() {
        let c = channel();
        let step = c.step_x.unwrap();
        let mut frame = roller_flow(0.0);
        for j in 0..frame.len() {
            if frame.x[j] >= step && frame.y[j] < 0.02 {
                frame.u[j] = -0.1;
            }
        }
        assert_eq!(classify_frame(&frame).0, Some(W));
        for j in 0..frame.len() {
            if frame.x[j] >= step && frame.y[j] < 0.02 {
                frame.u[j] = 0.8;
            }
        }
        assert_eq!(classify_frame(&frame).0, Some(B));
    }

    #[test]
    fn toe_upstream_of_the_drop_is_an_a_jump() {
        let c = channel();
        let x0 = 0.3;
        let mut frame = lattice(&c, |x| if x < x0 { c.bed(x) + c.y1 } else { c.tailwater_surface() });
        // Even with a clockwise roller below the drop.
        for j in 0..frame.len() {
            if frame.x[j] > 0.5 {
                frame.vort[j] = -5.0;
            }
        }
        let (kind, toe, _) = classify_frame(&frame);
        assert!((toe.unwrap() - x0).abs() <= c.spacing);
        assert_eq!(kind, Some(A));
    }

    #[test]
    fn upstream_bump_that_falls_before_the_drop_is_not_an_a_jump() {
        let c = channel();
        let mut frame = lattice(&c, |x| {
            if (0.2..0.3).contains(&x) || x >= 0.5 {
                c.tailwater_surface()
            } else {
                c.bed(x) + c.y1
            }
        });
        for j in 0..frame.len() {
            if frame.x[j] > 0.5 {
                frame.vort[j] = -5.0;
            }
        }
        assert_eq!(classify_frame(&frame).0, Some(W));
    }

    #[test]
    fn flat_bed_has_no_type() {
        let mut c = channel();
        c.step_x = None;
        c.step_height = 0.0;
        let frame = lattice(&c, |x| if x < 0.8 { c.y1 } else { c.yt });
        let field = Field::new(&frame, c.h, c.spacing);
        let profile = surface_profile(&field, &c);
        assert!(roller(&frame, &profile, &c).is_none());
        assert_eq!(classify(find_toe(&profile, &c), &profile, None, &c), None);
    }

    fn times(n: usize) -> Vec<f64> {
        (0..n).map(|i| 10.0 + 0.1 * i as f64).collect()
    }

    fn seq(parts: &[(JumpType, usize)]) -> Vec<JumpType> {
        parts.iter().flat_map(|&(s, n)| std::iter::repeat_n(s, n)).collect()
    }

    #[test]
    fn debounce_absorbs_short_runs() {
        // 0.1 s frames, 1 s debounce: runs under 10 frames go.
        let s = seq(&[(B, 30), (W, 3), (B, 30), (W, 40), (A, 9), (W, 12), (B, 10)]);
        let d = debounce(&times(s.len()), &s, 1.0);
        assert_eq!(d, seq(&[(B, 63), (W, 61), (B, 10)]));
        // A flicker at the start joins the following run.
        let s = seq(&[(A, 2), (W, 50)]);
        assert_eq!(debounce(&times(52), &s, 1.0), seq(&[(W, 52)]));
        // Nothing long enough: everything merges into one state.
        let s = seq(&[(A, 2), (W, 3), (B, 1)]);
        assert_eq!(debounce(&times(6), &s, 1.0), seq(&[(W, 6)]));
        assert!(debounce(&[], &[], 1.0).is_empty());
    }

    #[test]
    fn labels_of_constructed_sequences() {
        let label = |parts: &[(JumpType, usize)]| {
            let s = seq(parts);
            summarise(&times(s.len()), &s).unwrap()
        };
        let r = label(&[(A, 95), (W, 5)]);
        assert_eq!((r.label, r.alternations), (RunLabel::AJump, 0));
        assert_eq!(r.fractions, [1.0, 0.0, 0.0]);

        let r = label(&[(A, 91), (W, 9)]);
        assert_eq!((r.label, r.alternations), (RunLabel::AJump, 0));
        let r = label(&[(A, 85), (W, 15)]);
        assert_eq!((r.label, r.alternations), (RunLabel::AWave, 1));
        assert_eq!(r.fractions, [0.85, 0.15, 0.0]);

        let r = label(&[(W, 50), (B, 50), (W, 50), (B, 50)]);
        assert_eq!((r.label, r.alternations), (RunLabel::BWave, 3));
        assert_eq!(r.fractions, [0.0, 0.5, 0.5]);

        let r = label(&[(A, 40), (W, 30), (A, 40), (W, 30), (B, 20)]);
        assert_eq!((r.label, r.alternations), (RunLabel::AWave, 4));

        let r = label(&[(W, 100)]);
        assert_eq!(r.label, RunLabel::WaveJump);
        let r = label(&[(B, 200), (W, 4), (B, 10)]);
        assert_eq!((r.label, r.alternations), (RunLabel::BJump, 0));

        let r = label(&[(A, 50), (B, 50), (W, 5)]);
        assert_eq!(r.label, RunLabel::AB);
        assert!(summarise(&[], &[]).is_none());
    }

    proptest! {
        #[test]
        fn debounced_runs_are_long_enough_and_length_is_kept(
            codes in proptest::collection::vec(0u8..3, 1..300),
        ) {
            let s: Vec<JumpType> = codes.iter().map(|&c| JumpType::ALL[c as usize]).collect();
            let d = debounce(&times(s.len()), &s, 1.0);
            prop_assert_eq!(d.len(), s.len());
            let mut runs = vec![1usize];
            for w in d.windows(2) {
                if w[0] == w[1] { *runs.last_mut().unwrap() += 1 } else { runs.push(1) }
            }
            if runs.len() > 1 {
                prop_assert!(runs.iter().all(|&n| n >= 10), "{:?}", runs);
            }
            // Every debounced state occurs in the input.
            prop_assert!(d.iter().all(|x| s.contains(x)));
        }
    }
}
