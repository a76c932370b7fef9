//! Image particles: one mechanism for ghost walls and periodic boundaries.
//!
//! An image is a copy of a real source particle moved by an affine map
//! (mirror across a wall, point reflection through a concave corner,
//! translation by a period, or a composition of these). Its velocity is the
//! source's through a linear map (no-slip: -v, free-slip: the mirror of v,
//! periodic: v) and, for wall images, its pressure is the source's plus the
//! hydrostatic difference rho0 g . (x_image - x_source), so that a fluid at
//! rest next to a wall feels no spurious force. Wall-image pressure is
//! clamped at the background pressure p0: without it a particle under
//! tension at the tip of a dam-break front was pulled through the bed.
//!
//! An image carries its source's volume m/rho, not its mass: a ghost deep below a step that
//! mirrors a particle near the surface is denser than its source, and
//! giving it the source's mass left still water beside the foot of a step
//! with a spurious horizontal push.
//!
//! An image has two velocities. The kinematic one (the mirror of v across
//! the wall, for any wall) enters continuity and XSPH: it makes the normal
//! velocity vanish at the wall without inventing a relative motion along it.
//! The viscous one (-v for a no-slip wall, the mirror of v for a free-slip
//! wall) enters only the viscous term, where it puts zero velocity on the
//! wall. Using -v in continuity as well turns the tangential motion of the
//! first fluid row into a spurious compression; it made a still tank go
//! unstable along its side walls within two seconds.

use rayon::prelude::*;

use crate::eos::LinearEos;
use crate::math::{Mat2, Real, Vec2};
use crate::particles::Particles;

/// How an image is obtained from its source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageMap {
    /// Position map: x_image = position * x_source + offset.
    pub position: Mat2,
    /// Offset of the position map [m].
    pub offset: Vec2,
    /// Kinematic velocity map: v_image = velocity * v_source.
    pub velocity: Mat2,
    /// Velocity map for the viscous term only.
    pub viscous: Mat2,
    /// Whether the image pressure gets the hydrostatic correction (walls).
    pub hydrostatic: bool,
    /// Which real particles see the image (None: all within reach); see
    /// [`Sight`].
    pub sight: Option<Sight>,
}

/// The side of a line: `normal . (x - point)` > 0 is in front.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// A point of the line [m].
    pub point: Vec2,
    /// Unit normal, pointing to the front.
    pub normal: Vec2,
}

impl HalfPlane {
    /// Signed distance of `x` in front of the line [m].
    #[inline]
    pub fn side(&self, x: Vec2) -> Real {
        self.normal.dot(&(x - self.point))
    }
}

/// Who sees a wall image in the solid next to a convex edge, where the
/// mirror images of both faces land: the image of face `own` is seen by a
/// real particle only if the particle stands further in front of `own` than
/// in front of `rival`, the other face. Every particle thus sees the solid
/// square filled once, by the mirror of one face: the fluid below the edge
/// its own mirror in the step face, the stream above it its own mirror in
/// the upper bed. (With both sets at half weight seen by all, the fluid in
/// the corner under the edge saw half of the face as the mirror of the
/// stream, moving at the stream's speed: a steady spurious compression that
/// left the corner half empty and its particles at 10 times the
/// hydrostatic pressure on every paper run.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sight {
    /// The face whose mirror image this is.
    pub own: HalfPlane,
    /// The other face that fills the same solid point.
    pub rival: HalfPlane,
    /// Whether `own` takes a particle standing equally far in front of both
    /// (on the bisector; exactly one of the two faces does).
    pub wins_ties: bool,
}

impl Sight {
    /// Whether a real particle at `x` sees the image.
    #[inline]
    pub fn seen_from(&self, x: Vec2) -> bool {
        let (own, rival) = (self.own.side(x), self.rival.side(x));
        own > rival || (own == rival && self.wins_ties)
    }
}

impl ImageMap {
    /// Translation by `shift` (periodic copy).
    pub fn translation(shift: Vec2) -> Self {
        Self {
            position: Mat2::identity(),
            offset: shift,
            velocity: Mat2::identity(),
            viscous: Mat2::identity(),
            hydrostatic: false,
            sight: None,
        }
    }

    /// Mirror across the line through `point` with unit normal `normal`.
    /// `no_slip` selects v -> -v, otherwise the normal component flips.
    pub fn mirror(point: Vec2, normal: Vec2, no_slip: bool) -> Self {
        let reflect = Mat2::identity() - 2.0 * normal * normal.transpose();
        Self {
            position: reflect,
            offset: 2.0 * normal * normal.dot(&point),
            velocity: reflect,
            viscous: if no_slip { -Mat2::identity() } else { reflect },
            hydrostatic: true,
            sight: None,
        }
    }

    /// `self` applied after `first`.
    pub fn after(&self, first: &ImageMap) -> Self {
        Self {
            position: self.position * first.position,
            offset: self.position * first.offset + self.offset,
            velocity: self.velocity * first.velocity,
            viscous: self.viscous * first.viscous,
            hydrostatic: self.hydrostatic || first.hydrostatic,
            sight: self.sight.or(first.sight),
        }
    }

    /// Image of the position `x`.
    #[inline]
    pub fn apply(&self, x: Vec2) -> Vec2 {
        self.position * x + self.offset
    }
}

/// The images of the current neighbour-list epoch: for image `k`, particle
/// `n_real + k` is `maps[k]` applied to real particle `sources[k]`.
#[derive(Debug, Clone, Default)]
pub struct ImageSet {
    /// Source (real particle index) of each image.
    pub sources: Vec<u32>,
    /// Map of each image.
    pub maps: Vec<ImageMap>,
}

impl ImageSet {
    /// Number of images.
    pub fn len(&self) -> usize {
        self.sources.len()
    }

    /// True when there is no image.
    pub fn is_empty(&self) -> bool {
        self.sources.is_empty()
    }

    /// Remove all images.
    pub fn clear(&mut self) {
        self.sources.clear();
        self.maps.clear();
    }

    /// Add an image of `source` through `map`.
    pub fn push(&mut self, source: u32, map: ImageMap) {
        self.sources.push(source);
        self.maps.push(map);
    }

    /// Add the images of `other` after this set's.
    pub fn append(&mut self, mut other: ImageSet) {
        self.sources.append(&mut other.sources);
        self.maps.append(&mut other.maps);
    }

    /// Copy position, velocity, pressure, density and mass from the sources
    /// into the image slots of `particles` (which must already exist).
    pub fn update(&self, particles: &mut Particles, eos: &LinearEos, gravity: Vec2) {
        let n_real = particles.n_real;
        let (real_pos, image_pos) = particles.pos.split_at_mut(n_real);
        let (real_vel, image_vel) = particles.vel.split_at_mut(n_real);
        let (real_visc, image_visc) = particles.vel_visc.split_at_mut(n_real);
        real_visc.copy_from_slice(real_vel);
        let (real_p, image_p) = particles.p.split_at_mut(n_real);
        let (real_rho, image_rho) = particles.rho.split_at_mut(n_real);
        let (real_mass, image_mass) = particles.mass.split_at_mut(n_real);
        let (real_id, image_id) = particles.id.split_at_mut(n_real);
        image_pos
            .par_iter_mut()
            .zip(image_vel.par_iter_mut().zip(image_visc.par_iter_mut()))
            .zip(image_p.par_iter_mut())
            .zip(image_rho.par_iter_mut())
            .zip(image_mass.par_iter_mut())
            .zip(image_id.par_iter_mut())
            .zip(self.sources.par_iter().zip(self.maps.par_iter()))
            .with_min_len(crate::par::LIGHT)
            .for_each(|((((((x, (v, vv)), p), rho), m), id), (&s, map))| {
                let s = s as usize;
                let xs = real_pos[s];
                *x = map.apply(xs);
                *v = map.velocity * real_vel[s];
                *vv = map.viscous * real_vel[s];
                *p = if map.hydrostatic {
                    // A wall only pushes: a ghost never pulls fluid towards the
                    // wall, whatever tension the fluid next to it is under.
                    (real_p[s] + eos.rho0 * gravity.dot(&(*x - xs))).max(eos.p0)
                } else {
                    real_p[s]
                };
                *rho = eos.density(*p);
                // The image keeps its source's volume (a mirror preserves
                // area): where its pressure, and so its density, differ from
                // the source's, so does its mass.
                *m = real_mass[s] / real_rho[s] * *rho;
                *id = real_id[s];
            });
    }
}

impl ImageSet {
    /// Copy the turbulence fields (nu_T, k, epsilon) from the sources into
    /// the image slots; only scenes with a turbulence model call it.
    pub fn update_turbulence(&self, particles: &mut Particles) {
        let n_real = particles.n_real;
        for field in [&mut particles.nu_t, &mut particles.k, &mut particles.eps] {
            let (real, image) = field.split_at_mut(n_real);
            image
                .par_iter_mut()
                .zip(self.sources.par_iter())
                .with_min_len(crate::par::LIGHT)
                .for_each(|(x, &s)| *x = real[s as usize]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_across_bed_and_composition() {
        let bed = ImageMap::mirror(Vec2::new(0.0, 0.1), Vec2::new(0.0, 1.0), true);
        let x = Vec2::new(0.3, 0.13);
        let xi = bed.apply(x);
        assert!((xi - Vec2::new(0.3, 0.07)).norm() < 1e-15);
        assert_eq!(bed.viscous * Vec2::new(1.0, 2.0), Vec2::new(-1.0, -2.0));
        assert_eq!(bed.velocity * Vec2::new(1.0, 2.0), Vec2::new(1.0, -2.0));
        let wall = ImageMap::mirror(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), false);
        assert_eq!(wall.velocity * Vec2::new(1.0, 2.0), Vec2::new(-1.0, 2.0));
        // Double mirror through the corner (0, 0.1) is a point reflection.
        let both = wall.after(&bed);
        let xc = both.apply(x);
        assert!((xc - Vec2::new(-0.3, 0.07)).norm() < 1e-15);
        let shift = ImageMap::translation(Vec2::new(1.0, 0.0));
        assert!((shift.after(&bed).apply(x) - Vec2::new(1.3, 0.07)).norm() < 1e-15);
    }
}
