//! Free-surface elevation and jump toe.
//!
//! ## Free surface `eta(x)`
//! Along the vertical line through `x`, from the local bed upward, the
//! colour function `C(y)` (see [`crate::field`]) is sampled every
//! [`SAMPLE_STEP_SPACINGS`] spacings up to `2h` above the highest particle
//! near the line; each crossing of [`COLOUR_THRESHOLD`] is refined by
//! bisection. This gives the wet segments of the line (`C >= 0.5`). To be
//! robust against the spray and voids of an aerated roller:
//! - segments thinner than [`MIN_WATER_SPACINGS`] spacings are dropped
//!   (droplets, lone particles: a single particle never reaches `C = 0.5`);
//! - starting from the lowest segment, the next one up is joined while the
//!   dry gap between them is at most [`MAX_AIR_GAP_SPACINGS`] spacings
//!   (entrained voids);
//! - `eta` is the top of the joined body of water; a line with no water
//!   gives `eta = bed`.
//!
//! `eta` is an absolute elevation (y \[m\]), not a depth. On a particle
//! lattice whose top row lies `spacing/2` below a level `S`, `C(S)` is half
//! the interior value, so `eta` is `S` to within a small fraction of a
//! spacing.
//!
//! ## Jump toe
//! The surface is evaluated on columns of width `spacing` between
//! `x_inflow` and `x_outflow` (the column centres). With the supercritical
//! reference `eta_s(x)` ([`Channel::supercritical_surface`]: `bed + y1`,
//! below the drop the free-falling jet) and the tailwater surface
//! `eta_t = bed_lower + yt`, the rise is `R(x) = eta_t - eta_s(x)`:
//! 1. detection: scanning downstream, the first column where `eta` exceeds
//!    `eta_s + TOE_DETECT_FRACTION R` on [`TOE_CONFIRM_COLUMNS`]
//!    consecutive columns;
//! 2. foot: from there upstream while `eta > eta_s + TOE_FOOT_FRACTION R`;
//!    the toe is where `eta - (eta_s + TOE_FOOT_FRACTION R)` crosses zero,
//!    interpolated linearly between the two column centres that bracket it.
//!
//! Columns where the rise is smaller than [`MIN_RISE_SPACINGS`] spacings
//! (tailwater at or below the supercritical surface, e.g. over a drop
//! higher than `yt - y1`) can hold neither a detection nor a foot. The same
//! rule serves a toe on the upper bed (A-jump) and below the drop (B-jump,
//! wave jump). No detection: no toe in this frame.

use crate::field::Field;
use crate::geometry::Channel;

/// Colour-function level that marks the free surface.
pub const COLOUR_THRESHOLD: f64 = 0.5;
/// Sampling step of the colour function along a vertical line \[spacings\].
pub const SAMPLE_STEP_SPACINGS: f64 = 0.25;
/// Bisection steps refining each threshold crossing.
pub const BISECTION_STEPS: usize = 8;
/// Wet segments thinner than this are spray \[spacings\].
pub const MIN_WATER_SPACINGS: f64 = 1.0;
/// Dry gaps up to this thickness inside the water are entrained voids \[spacings\].
pub const MAX_AIR_GAP_SPACINGS: f64 = 2.0;

/// Fraction of the rise from supercritical to tailwater surface that detects the jump.
pub const TOE_DETECT_FRACTION: f64 = 0.5;
/// Fraction of the rise that marks the toe (the foot of the rising surface).
pub const TOE_FOOT_FRACTION: f64 = 0.2;
/// Consecutive columns above the detection level needed to detect the jump.
pub const TOE_CONFIRM_COLUMNS: usize = 2;
/// Columns whose rise is below this \[spacings\] cannot hold the toe.
pub const MIN_RISE_SPACINGS: f64 = 1.0;

/// The colour function along one vertical line.
#[derive(Debug, Clone)]
pub struct VerticalLine<'f> {
    field: &'f Field<'f>,
    /// Particles within `2h` of the line: (y, dx^2), sorted by y.
    ys: Vec<f64>,
    dx2: Vec<f64>,
}

impl<'f> VerticalLine<'f> {
    /// The line through `x`.
    pub fn new(field: &'f Field<'f>, x: f64) -> Self {
        let frame = field.frame();
        let mut pts: Vec<(f64, f64)> = field
            .strip(x)
            .into_iter()
            .map(|j| (frame.y[j], (frame.x[j] - x).powi(2)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (ys, dx2) = pts.into_iter().unzip();
        Self { field, ys, dx2 }
    }

    /// Highest particle near the line.
    pub fn top(&self) -> Option<f64> {
        self.ys.last().copied()
    }

    /// Colour function at height `y` on the line.
    pub fn colour(&self, y: f64) -> f64 {
        let kernel = self.field.kernel();
        let r = kernel.support();
        let lo = self.ys.partition_point(|&yj| yj <= y - r);
        let mut c = 0.0;
        for k in lo..self.ys.len() {
            let dy = self.ys[k] - y;
            if dy >= r {
                break;
            }
            c += kernel.w_r2(self.dx2[k] + dy * dy);
        }
        c * self.field.volume()
    }

    /// Height of the threshold crossing between `a` and `b` (on opposite sides).
    fn crossing(&self, mut a: f64, mut b: f64) -> f64 {
        let wet_a = self.colour(a) >= COLOUR_THRESHOLD;
        for _ in 0..BISECTION_STEPS {
            let m = 0.5 * (a + b);
            if (self.colour(m) >= COLOUR_THRESHOLD) == wet_a {
                a = m;
            } else {
                b = m;
            }
        }
        let (ca, cb) = (self.colour(a), self.colour(b));
        if ca == cb {
            return 0.5 * (a + b);
        }
        (a + (COLOUR_THRESHOLD - ca) / (cb - ca) * (b - a)).clamp(a.min(b), a.max(b))
    }

    /// Wet segments `(bottom, top)` of the line above `bed`, bottom to top.
    pub fn wet_segments(&self, bed: f64, spacing: f64) -> Vec<(f64, f64)> {
        let mut segments = Vec::new();
        let Some(top) = self.top() else {
            return segments;
        };
        let end = top + self.field.kernel().support();
        if end <= bed {
            return segments;
        }
        let step = SAMPLE_STEP_SPACINGS * spacing;
        let n = ((end - bed) / step).ceil() as usize;
        let mut prev = bed;
        let mut wet = self.colour(bed) >= COLOUR_THRESHOLD;
        let mut bottom = bed;
        for k in 1..=n {
            let y = (bed + k as f64 * step).min(end);
            let now = self.colour(y) >= COLOUR_THRESHOLD;
            if now != wet {
                let c = self.crossing(prev, y);
                if now {
                    bottom = c;
                } else {
                    segments.push((bottom, c));
                }
                wet = now;
            }
            prev = y;
        }
        if wet {
            segments.push((bottom, end));
        }
        segments
    }
}

/// Top of the body of water resting on the bed, from the wet segments of a
/// vertical line (see the module documentation); `bed` when there is none.
pub fn surface_from_segments(segments: &[(f64, f64)], bed: f64, spacing: f64) -> f64 {
    let mut water = segments
        .iter()
        .filter(|(lo, hi)| hi - lo >= MIN_WATER_SPACINGS * spacing);
    let Some(&(_, mut top)) = water.next() else {
        return bed;
    };
    for &(lo, hi) in water {
        if lo - top > MAX_AIR_GAP_SPACINGS * spacing {
            break;
        }
        top = hi;
    }
    top
}

/// Free-surface elevation at `x` \[m\].
pub fn surface_elevation(field: &Field, channel: &Channel, x: f64) -> f64 {
    let bed = channel.bed(x);
    let line = VerticalLine::new(field, x);
    surface_from_segments(&line.wet_segments(bed, channel.spacing), bed, channel.spacing)
}

/// Surface elevation on the columns of width `spacing` between inflow and
/// outflow.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Column centres \[m\].
    pub x: Vec<f64>,
    /// Surface elevation \[m\].
    pub eta: Vec<f64>,
}

impl Profile {
    /// The column holding `x`, if inside the fluid region.
    pub fn column_of(&self, channel: &Channel, x: f64) -> Option<usize> {
        let i = ((x - channel.x_inflow) / channel.spacing).floor();
        (i >= 0.0 && (i as usize) < self.x.len()).then_some(i as usize)
    }
}

/// The surface profile of a frame.
pub fn surface_profile(field: &Field, channel: &Channel) -> Profile {
    let x: Vec<f64> = (0..channel.column_count()).map(|i| channel.column_x(i)).collect();
    let eta = x.iter().map(|&xi| surface_elevation(field, channel, xi)).collect();
    Profile { x, eta }
}

/// Detection and foot levels of the toe criterion at `x`, or `None` where
/// the rise is too small to hold a toe.
pub fn toe_levels(channel: &Channel, x: f64) -> Option<(f64, f64)> {
    let base = channel.supercritical_surface(x);
    let rise = channel.tailwater_surface() - base;
    (rise >= MIN_RISE_SPACINGS * channel.spacing)
        .then_some((base + TOE_FOOT_FRACTION * rise, base + TOE_DETECT_FRACTION * rise))
}

/// The jump toe of a surface profile (see the module documentation).
pub fn find_toe(profile: &Profile, channel: &Channel) -> Option<f64> {
    let n = profile.x.len();
    let levels: Vec<Option<(f64, f64)>> = profile.x.iter().map(|&x| toe_levels(channel, x)).collect();
    let above_detect = |i: usize| levels[i].is_some_and(|(_, detect)| profile.eta[i] > detect);
    let detected = (0..n).find(|&i| i + TOE_CONFIRM_COLUMNS <= n && (i..i + TOE_CONFIRM_COLUMNS).all(above_detect))?;
    let excess = |i: usize| levels[i].map(|(foot, _)| profile.eta[i] - foot);
    let mut j = detected;
    while j > 0 && excess(j - 1).is_some_and(|e| e > 0.0) {
        j -= 1;
    }
    let dx = profile.x.get(1).map_or(channel.spacing, |x1| x1 - profile.x[0]);
    if j == 0 {
        return Some(profile.x[0]);
    }
    let after = excess(j).expect("column j is above its foot level");
    match excess(j - 1) {
        Some(before) => Some(profile.x[j - 1] + dx * (-before) / (after - before)),
        None => Some(profile.x[j] - 0.5 * dx),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Frame;
    use crate::test_support::{channel, lattice};

    fn toe_of(frame: &Frame) -> (Option<f64>, Profile) {
        let c = channel();
        let field = Field::new(frame, c.h, c.spacing);
        let profile = surface_profile(&field, &c);
        (find_toe(&profile, &c), profile)
    }

    #[test]
    fn lattice_surface_is_found_to_a_fraction_of_a_spacing() {
        let c = channel();
        let frame = lattice(&c, |_| 0.12);
        let field = Field::new(&frame, c.h, c.spacing);
        for x in [0.2, 0.33, 1.0, 1.5] {
            let eta = surface_elevation(&field, &c, x);
            assert!((eta - 0.12).abs() < 0.1 * c.spacing, "x = {x}: {eta}");
        }
        // Above the water, and beyond the fluid: dry.
        assert_eq!(surface_elevation(&field, &c, 2.5), c.bed(2.5));
    }

    #[test]
    fn spray_is_ignored_and_small_voids_bridged() {
        let spacing = 0.01;
        let segs = [(0.0, 0.10), (0.115, 0.16), (0.21, 0.215)];
        assert_eq!(surface_from_segments(&segs, 0.0, spacing), 0.16);
        let segs = [(0.0, 0.10), (0.135, 0.16)];
        assert_eq!(surface_from_segments(&segs, 0.0, spacing), 0.10);
        assert_eq!(surface_from_segments(&[(0.02, 0.025)], 0.0, spacing), 0.0);
        assert_eq!(surface_from_segments(&[], 0.03, spacing), 0.03);

        // A lone particle and a pair above the water leave the surface alone.
        let c = channel();
        let mut frame = lattice(&c, |_| 0.12);
        for (x, y) in [(1.005, 0.16), (1.005, 0.19), (1.015, 0.19)] {
            frame.push(crate::field::Particle {
                x,
                y,
                rho: 1000.0,
                ..Default::default()
            });
        }
        let field = Field::new(&frame, c.h, c.spacing);
        let eta = surface_elevation(&field, &c, 1.005);
        assert!((eta - 0.12).abs() < 0.1 * c.spacing, "{eta}");
    }

    #[test]
    fn toe_on_the_upper_bed() {
        // Supercritical depth y1 on the upper bed up to x0, tailwater beyond.
        let c = channel();
        let x0 = 0.32;
        let frame = lattice(&c, |x| if x < x0 { c.bed(x) + c.y1 } else { c.tailwater_surface() });
        let (toe, _) = toe_of(&frame);
        let toe = toe.expect("toe found");
        assert!((toe - x0).abs() <= c.spacing, "{toe}");
    }

    #[test]
    fn toe_below_the_drop() {
        // The jet at depth y1 on the lower bed from the drop to x0.
        let c = channel();
        let x0 = 0.83;
        let frame = lattice(&c, |x| if x < x0 { c.bed(x) + c.y1 } else { c.tailwater_surface() });
        let (toe, profile) = toe_of(&frame);
        let toe = toe.expect("toe found");
        assert!((toe - x0).abs() <= c.spacing, "{toe}");
        // The surface over the jet is at lower bed + y1.
        let i = profile.column_of(&c, 0.7).unwrap();
        assert!((profile.eta[i] - c.y1).abs() < 0.1 * c.spacing, "{}", profile.eta[i]);
    }

    #[test]
    fn toe_with_a_sloping_front_is_at_the_foot() {
        // A gentle rise (30 % of the way to the tailwater over 0.1 m) before
        // a steep front: the toe is where the rise reaches 20 %, on the
        // gentle part, not where the jump is detected.
        let c = channel();
        let x0 = 1.0;
        let top = c.tailwater_surface();
        let frame = lattice(&c, |x| {
            let s = c.bed(x) + c.y1;
            if x < x0 {
                s
            } else if x < x0 + 0.1 {
                s + 0.3 * (top - s) * (x - x0) / 0.1
            } else {
                top
            }
        });
        let (toe, _) = toe_of(&frame);
        let toe = toe.expect("toe found");
        let foot = x0 + TOE_FOOT_FRACTION / 0.3 * 0.1;
        assert!((toe - foot).abs() <= 2.0 * c.spacing, "{toe} vs {foot}");
    }

    #[test]
    fn no_jump_no_toe() {
        let c = channel();
        let frame = lattice(&c, |x| c.bed(x) + c.y1);
        assert_eq!(toe_of(&frame).0, None);
        // Flooded to the inflow: the toe is at the first column.
        let frame = lattice(&c, |_| c.tailwater_surface());
        assert_eq!(toe_of(&frame).0, Some(c.column_x(0)));
    }
}
