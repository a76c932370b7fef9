//! The load of the drop's face, the quantity that decides the jump type.
//!
//! The momentum balance between the upper bed and the tailwater
//! (REFERENCES.md, "Jump at an abrupt drop") has one free term, the force
//! `P_s` of the step face on the water below the edge. It is written here as
//! a factor `k` of the B-jump limit's load, the face loaded hydrostatically
//! from the upstream surface `y1 + s` above the lower bed:
//!
//! ```text
//! k = P_s / (rho_w g s (2 y1 + s) / 2)
//! ```
//!
//! `k = 1` on the B-jump limit, `k = 1/2` on the minimum B-jump's; a steady
//! jump at a given tailwater needs the `k` that closes its momentum balance,
//! so the measured `k` against the needed one checks the run's momentum and
//! shows how the corner under the edge carries it (0: a dry corner under a
//! falling nappe).
//!
//! ## Method
//! `P_s` is the integral over `bed_lower < y < bed_lower + s` of the
//! pressure at `FACE_OFFSET_SPACINGS` spacings downstream of the face, by
//! the midpoint rule on `FACE_POINTS_PER_SPACING` points per spacing of
//! height (at least `MIN_FACE_POINTS`). At each point the pressure is the
//! Shepard average, over the particles downstream of the face's plane (the
//! stream over the upper bed is on the other side of the solid), of each
//! particle's pressure carried hydrostatically to the point, `p_j + rho_j g
//! (y_j - y)`: exact for a hydrostatic field although the kernel's support
//! is cut by the face and the bed. A point with no water around it (the
//! colour of those particles below
//! [`SHEPARD_MIN_COLOUR`](crate::field::SHEPARD_MIN_COLOUR)) is dry and
//! carries no load.

use crate::field::Field;
use crate::geometry::{Channel, GRAVITY};

/// Distance of the integration line downstream of the face \[spacings\].
pub const FACE_OFFSET_SPACINGS: f64 = 0.5;
/// Integration points per spacing of the face's height.
pub const FACE_POINTS_PER_SPACING: f64 = 2.0;
/// Fewest integration points over the face.
pub const MIN_FACE_POINTS: usize = 4;
/// Density of the B-jump limit's reference load \[kg/m^3\].
pub const WATER_DENSITY: f64 = 1000.0;

/// The B-jump limit's load of the face, `rho_w g s (2 y1 + s) / 2` \[N/m\].
pub fn b_limit_load(channel: &Channel) -> f64 {
    let s = channel.step_height;
    WATER_DENSITY * GRAVITY * s * (2.0 * channel.y1 + s) / 2.0
}

/// Pressure at `(x, y)` from the particles with `x_j >= x_face` (see the
/// module documentation); `None` where dry.
fn pressure_beside_face(field: &Field, x_face: f64, x: f64, y: f64) -> Option<f64> {
    let frame = field.frame();
    field.shepard_of(x, y, |j| frame.x[j] >= x_face, |j| frame.pressure_carried_to(j, y))
}

/// The face's load `P_s` \[N/m\]; `None` with a flat bed.
pub fn face_force(field: &Field, channel: &Channel) -> Option<f64> {
    let x_face = channel.step_x?;
    let s = channel.step_height;
    if s <= 0.0 {
        return None;
    }
    let n = ((FACE_POINTS_PER_SPACING * s / channel.spacing).ceil() as usize).max(MIN_FACE_POINTS);
    let dy = s / n as f64;
    let x = x_face + FACE_OFFSET_SPACINGS * channel.spacing;
    let force = (0..n)
        .map(|i| channel.bed_lower + (i as f64 + 0.5) * dy)
        .map(|y| pressure_beside_face(field, x_face, x, y).unwrap_or(0.0) * dy)
        .sum();
    Some(force)
}

/// The face's load as the factor `k` of the B-jump limit's; `None` with a
/// flat bed.
pub fn face_load(field: &Field, channel: &Channel) -> Option<f64> {
    face_force(field, channel).map(|f| f / b_limit_load(channel))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Frame;
    use crate::test_support::{channel, lattice};

    /// The lattice of a still pool with its surface at `level` downstream
    /// of the drop and the upper bed's stream at `upstream`, hydrostatic:
    /// `p = rho g (surface - y)` in each column.
    fn hydrostatic(c: &Channel, upstream: f64, level: f64) -> Frame {
        let step_x = c.step_x.unwrap();
        let surface = |x: f64| if x < step_x { upstream } else { level };
        let mut frame = lattice(c, surface);
        for j in 0..frame.len() {
            let top = surface(frame.x[j]);
            frame.p[j] = 1000.0 * GRAVITY * (top - frame.y[j]);
        }
        frame
    }

    #[test]
    fn a_hydrostatic_pool_loads_the_face_with_its_depth() {
        // The lower bed at 0 and raised by 0.1 m (levels are absolute).
        for bed in [0.0, 0.1] {
            let c = Channel {
                bed_lower: bed,
                ..channel()
            };
            pool_loads_the_face(&c);
        }
    }

    fn pool_loads_the_face(c: &Channel) {
        let c = c.clone();
        let s = c.step_height;
        let b = c.bed_lower;
        // The pool's surface on the upstream surface (y1 + s): k = 1, the
        // B-jump limit's load, whatever the stream over the edge carries.
        for (depth, upstream_p) in [(s + c.y1, 0.0), (0.16, 0.0), (0.16, 5.0e3)] {
            let level = b + depth;
            let mut frame = hydrostatic(&c, b + s + c.y1, level);
            for j in 0..frame.len() {
                if frame.x[j] < c.step_x.unwrap() {
                    frame.p[j] += upstream_p;
                }
            }
            let field = Field::new(&frame, c.h, c.spacing);
            let expected = 1000.0 * GRAVITY * (depth * s - s * s / 2.0);
            let force = face_force(&field, &c).unwrap();
            // The lattice's surface is at a whole number of spacings: the
            // pressure is exact for its own surface, which `level` is.
            assert!(
                (force - expected).abs() < 1e-9 * expected,
                "bed {b}, depth {depth}: {force} N/m against {expected} N/m"
            );
        }
        let frame = hydrostatic(&c, b + s + c.y1, b + s + c.y1);
        let k = face_load(&Field::new(&frame, c.h, c.spacing), &c).unwrap();
        assert!((k - 1.0).abs() < 1e-9, "k = {k} on the B-jump limit's level");
    }

    #[test]
    fn a_dry_corner_carries_no_load_and_a_flat_bed_has_no_face() {
        let c = channel();
        let step_x = c.step_x.unwrap();
        // Water on the upper bed and far downstream only: the corner under
        // the edge is air.
        let mut frame = hydrostatic(&c, c.step_height + c.y1, 0.16);
        let keep: Vec<usize> = (0..frame.len())
            .filter(|&j| frame.x[j] < step_x || frame.x[j] > step_x + 0.1)
            .collect();
        let mut dry = Frame::new(0.0);
        for j in keep {
            dry.push(frame.particle(j));
        }
        let k = face_load(&Field::new(&dry, c.h, c.spacing), &c).unwrap();
        assert_eq!(k, 0.0);
        // A stray particle 2.5 spacings from the integration line (colour
        // about 1e-3 there, below the threshold) leaves the corner dry.
        dry.push(crate::field::Particle {
            x: step_x + 3.0 * c.spacing,
            y: 0.5 * c.step_height,
            p: 1.0e4,
            rho: 1000.0,
            ..Default::default()
        });
        let k = face_load(&Field::new(&dry, c.h, c.spacing), &c).unwrap();
        assert_eq!(k, 0.0);
        frame.clear();
        let flat = Channel {
            step_x: None,
            step_height: 0.0,
            ..c
        };
        assert_eq!(face_load(&Field::new(&frame, c.h, c.spacing), &flat), None);
    }
}
