//! Helpers for the unit tests: a channel and particle lattices on it.

use crate::field::{Frame, Particle};
use crate::geometry::Channel;

/// A channel like the paper's, with round numbers: drop of 0.03 m at
/// x = 0.5 m, y1 = 0.04 m, yt = 0.16 m, spacing 0.01 m, h = 0.015 m.
pub fn channel() -> Channel {
    Channel {
        x_inflow: 0.0,
        x_outflow: 2.0,
        bed_lower: 0.0,
        step_x: Some(0.5),
        step_height: 0.03,
        y1: 0.04,
        v1: 1.9,
        yt: 0.16,
        vt: Some(0.475),
        spacing: 0.01,
        h: 0.015,
    }
}

/// A square lattice of particles at the surface-column centres
/// `x_inflow + (i + 1/2) spacing`, in rows `bed + (k + 1/2) spacing` below
/// `surface(x)` (so the water reaches `surface(x)` rounded to a spacing),
/// at rest with `rho = 1000`.
pub fn lattice(c: &Channel, surface: impl Fn(f64) -> f64) -> Frame {
    let mut f = Frame::new(0.0);
    for i in 0..c.column_count() {
        let x = c.column_x(i);
        let bed = c.bed(x);
        let top = surface(x);
        let mut k = 0;
        loop {
            let y = bed + (k as f64 + 0.5) * c.spacing;
            if y >= top - 1e-9 {
                break;
            }
            f.push(Particle {
                x,
                y,
                rho: 1000.0,
                ..Particle::default()
            });
            k += 1;
        }
    }
    f
}
