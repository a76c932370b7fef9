//! Still water of depth H in a rectangular tank (hydrostatic validation).

use sph_core::{Scene, Slip, Vec2};

use super::{fill_rectangle, hydrostatic_density, open_tank};

/// Returns the water depth H [m].
pub fn build(scene: &mut Scene, width: f64, depth: f64, height: f64) -> f64 {
    let dx = scene.spacing;
    let depth = (depth / dx).round() * dx;
    let g = -scene.gravity.y;
    let eos = scene.eos;
    scene.walls.push(open_tank(0.0, width, height, Slip::NoSlip));
    fill_rectangle(&mut scene.particles, (0.0, 0.0), (width, depth), dx, |x| {
        (Vec2::zeros(), hydrostatic_density(&eos, g, depth, x.y))
    });
    scene.bounds = (Vec2::new(-dx, -dx), Vec2::new(width + dx, 10.0 * height));
    depth
}
