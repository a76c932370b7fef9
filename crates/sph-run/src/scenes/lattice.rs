//! Particles on a square lattice.

use sph_core::{LinearEos, ParticleInit, Vec2};

/// Fill [x0, x1] x [y0, y1] with particles at cell centres of spacing `dx`,
/// each with `init(pos)` giving (velocity, density); mass rho dx^2.
pub fn fill_rectangle(
    out: &mut Vec<ParticleInit>,
    (x0, y0): (f64, f64),
    (x1, y1): (f64, f64),
    dx: f64,
    mut init: impl FnMut(Vec2) -> (Vec2, f64),
) {
    let nx = ((x1 - x0) / dx).round() as usize;
    let ny = ((y1 - y0) / dx).round() as usize;
    for j in 0..ny {
        for i in 0..nx {
            let pos = Vec2::new(x0 + (i as f64 + 0.5) * dx, y0 + (j as f64 + 0.5) * dx);
            let (vel, rho) = init(pos);
            // Mass from the local density, so that every particle starts with
            // the volume dx^2 it really occupies on the lattice.
            out.push(ParticleInit {
                pos,
                vel,
                rho,
                mass: rho * dx * dx,
            });
        }
    }
}

/// Density of still water at height `y` under a free surface at `surface`.
pub fn hydrostatic_density(eos: &LinearEos, g: f64, surface: f64, y: f64) -> f64 {
    eos.density(eos.p0 + eos.rho0 * g * (surface - y))
}
