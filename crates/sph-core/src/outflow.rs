//! Subcritical outflow buffer (paper Sec. 3).
//!
//! A fluid particle that crosses the outflow section takes the velocity Vt
//! and the hydrostatic pressure of the tailwater head yt at its elevation;
//! both stay frozen (as do k and epsilon) while it crosses the buffer, 2h
//! wide, so the fluid upstream of the section sees a full kernel support of
//! buffer particles. A particle that leaves the buffer is removed.
//!
//! In the mean the buffer passes Vt times the depth that arrives at it, so
//! with Vt = q / yt mass conservation alone holds the tailwater at yt; the
//! frozen hydrostatic pressure transmits the matching momentum flux.

use crate::eos::LinearEos;
use crate::math::{Real, Vec2};

/// The outflow buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outflow {
    /// Outflow section [m]: fluid downstream of it joins the buffer.
    pub section_x: Real,
    /// Buffer width [m] (at least 2h).
    pub width: Real,
    /// Bed elevation under the buffer [m].
    pub bed: Real,
    /// Tailwater depth yt [m].
    pub depth: Real,
    /// Tailwater velocity Vt [m/s].
    pub velocity: Real,
    /// Hold the level like a tailgate: buffer particles above the tailwater
    /// surface (bed + yt) spill and are removed at once.
    pub weir: bool,
}

impl Outflow {
    /// Hydrostatic pressure of the head yt at elevation `y` [Pa], never below p0.
    pub fn pressure(&self, y: Real, eos: &LinearEos, gravity: Vec2) -> Real {
        eos.p0 + eos.rho0 * gravity.y.abs() * (self.bed + self.depth - y).max(0.0)
    }

    /// The frozen velocity [m/s].
    pub fn velocity_vector(&self) -> Vec2 {
        Vec2::new(self.velocity, 0.0)
    }

    /// Whether a buffer particle at `x` has left the buffer (downstream,
    /// or over the weir).
    pub fn has_left(&self, x: Vec2) -> bool {
        x.x > self.section_x + self.width || (self.weir && x.y > self.bed + self.depth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tailwater_pressure_and_exit() {
        let out = Outflow {
            section_x: 1.97,
            width: 0.03,
            bed: 0.0,
            depth: 0.1663,
            velocity: 0.406,
            weir: false,
        };
        let eos = LinearEos {
            rho0: 1000.0,
            c0: 30.0,
            p0: 0.0,
        };
        let g = Vec2::new(0.0, -9.81);
        assert!((out.pressure(0.0, &eos, g) - 9810.0 * 0.1663).abs() < 1e-9);
        assert_eq!(out.pressure(0.3, &eos, g), 0.0);
        assert!(!out.has_left(Vec2::new(1.99, 0.1)));
        assert!(out.has_left(Vec2::new(2.0001, 0.1)));
        // Only with the weir does a particle above the tailwater surface spill.
        assert!(!out.has_left(Vec2::new(1.98, 0.17)));
        let weir = Outflow { weir: true, ..out };
        assert!(weir.has_left(Vec2::new(1.98, 0.17)));
        assert!(!weir.has_left(Vec2::new(1.98, 0.16)));
    }
}
