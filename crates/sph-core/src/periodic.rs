//! Periodic boundaries in x and/or y, as translated images of the particles
//! within the image radius of a periodic edge (corners get both shifts).

use crate::images::{ImageMap, ImageSet};
use crate::math::{Real, Vec2};

/// Periodic extents; `None` means not periodic in that direction.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Periodic {
    /// [x_min, x_max) [m].
    pub x: Option<(Real, Real)>,
    /// [y_min, y_max) [m].
    pub y: Option<(Real, Real)>,
}

impl Periodic {
    /// True when neither direction is periodic.
    pub fn is_empty(&self) -> bool {
        self.x.is_none() && self.y.is_none()
    }

    /// Bring `x` back inside the periodic box.
    pub fn wrap(&self, x: &mut Vec2) {
        if let Some((lo, hi)) = self.x {
            x.x = wrap1(x.x, lo, hi);
        }
        if let Some((lo, hi)) = self.y {
            x.y = wrap1(x.y, lo, hi);
        }
    }

    /// Append the periodic images of particle `source` at `x`.
    pub fn add_images(&self, source: u32, x: Vec2, radius: Real, images: &mut ImageSet) {
        let sx = shifts(self.x, x.x, radius);
        let sy = shifts(self.y, x.y, radius);
        for &dx in sx.iter().flatten() {
            for &dy in sy.iter().flatten() {
                if dx != 0.0 || dy != 0.0 {
                    images.push(source, ImageMap::translation(Vec2::new(dx, dy)));
                }
            }
        }
    }
}

fn wrap1(v: Real, lo: Real, hi: Real) -> Real {
    let l = hi - lo;
    let mut w = lo + (v - lo).rem_euclid(l);
    if w >= hi {
        w -= l;
    }
    w
}

/// Shifts that copy a coordinate `v` across the edges of [lo, hi).
fn shifts(range: Option<(Real, Real)>, v: Real, radius: Real) -> [Option<Real>; 3] {
    let mut out = [Some(0.0), None, None];
    if let Some((lo, hi)) = range {
        let l = hi - lo;
        if v < lo + radius {
            out[1] = Some(l);
        }
        if v > hi - radius {
            out[2] = Some(-l);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_particle_has_three_images() {
        let per = Periodic {
            x: Some((0.0, 1.0)),
            y: Some((0.0, 1.0)),
        };
        let mut images = ImageSet::default();
        per.add_images(0, Vec2::new(0.01, 0.99), 0.05, &mut images);
        assert_eq!(images.len(), 3);
        let mut pts: Vec<Vec2> = images.maps.iter().map(|m| m.apply(Vec2::new(0.01, 0.99))).collect();
        pts.sort_by(|a, b| a.x.partial_cmp(&b.x).unwrap().then(a.y.partial_cmp(&b.y).unwrap()));
        assert!((pts[0] - Vec2::new(0.01, -0.01)).norm() < 1e-12);
        assert!((pts[2] - Vec2::new(1.01, 0.99)).norm() < 1e-12);
        let mut x = Vec2::new(1.02, -0.01);
        per.wrap(&mut x);
        assert!((x - Vec2::new(0.02, 0.99)).norm() < 1e-12);
    }
}
