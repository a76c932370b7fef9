//! Taylor-Green vortex in a periodic box of side L, no gravity:
//! u = -U cos(kx) sin(ky), v = U sin(kx) cos(ky), p = -rho U^2/4 (cos 2kx + cos 2ky),
//! k = 2 pi / L; kinetic energy decays as exp(-16 pi^2 t / Re) for L = 1.

use sph_core::{Periodic, Scene, Vec2};

use super::fill_rectangle;

/// Returns the box side L [m]. Sets nu = U L / Re.
pub fn build(scene: &mut Scene, side: f64, velocity: f64, reynolds: f64) -> f64 {
    let dx = scene.spacing;
    let side = (side / dx).round() * dx;
    scene.gravity = Vec2::zeros();
    scene.viscosity = velocity * side / reynolds;
    scene.periodic = Periodic {
        x: Some((0.0, side)),
        y: Some((0.0, side)),
    };
    let k = 2.0 * std::f64::consts::PI / side;
    let eos = scene.eos;
    fill_rectangle(&mut scene.particles, (0.0, 0.0), (side, side), dx, |x| {
        let vel = Vec2::new(
            -velocity * (k * x.x).cos() * (k * x.y).sin(),
            velocity * (k * x.x).sin() * (k * x.y).cos(),
        );
        let p = -eos.rho0 * velocity * velocity / 4.0 * ((2.0 * k * x.x).cos() + (2.0 * k * x.y).cos());
        (vel, eos.density(eos.p0 + p))
    });
    scene.bounds = (Vec2::new(-side, -side), Vec2::new(2.0 * side, 2.0 * side));
    side
}
