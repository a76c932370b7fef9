//! Flow between plates at y = 0 and y = L driven by a body force F along x,
//! periodic in x, starting from rest (Morris, Fox & Zhu 1997).

use sph_core::{Periodic, Scene, Slip, Vec2, Wall};

use super::fill_rectangle;

/// Returns the gap L [m].
pub fn build(scene: &mut Scene, gap: f64, length: f64, force: f64) -> f64 {
    let dx = scene.spacing;
    let length = (length / dx).round() * dx;
    let gap = (gap / dx).round() * dx;
    scene.gravity = Vec2::new(force, 0.0);
    scene.periodic = Periodic {
        x: Some((0.0, length)),
        y: None,
    };
    // Plates longer than the period, so that periodic copies get ghosts too.
    let over = 4.0 * scene.h;
    scene.walls.push(Wall {
        points: vec![Vec2::new(-over, 0.0), Vec2::new(length + over, 0.0)],
        slip: Slip::NoSlip,
    });
    scene.walls.push(Wall {
        points: vec![Vec2::new(length + over, gap), Vec2::new(-over, gap)],
        slip: Slip::NoSlip,
    });
    let rho0 = scene.eos.rho0;
    fill_rectangle(&mut scene.particles, (0.0, 0.0), (length, gap), dx, |_| {
        (Vec2::zeros(), rho0)
    });
    scene.bounds = (Vec2::new(-length, -dx), Vec2::new(2.0 * length, gap + dx));
    gap
}
