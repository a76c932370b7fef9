//! A water column of width a and height `column_height` released at t = 0
//! in a tank (Martin & Moyce 1952; Koshizuka & Oka 1996).

use sph_core::{Scene, Slip, Vec2};

use super::{fill_rectangle, hydrostatic_density, open_tank};

/// Returns the column width a [m].
pub fn build(scene: &mut Scene, a: f64, height: f64, tank_length: f64, tank_height: f64) -> f64 {
    let dx = scene.spacing;
    let g = -scene.gravity.y;
    let eos = scene.eos;
    let height = (height / dx).round() * dx;
    scene.walls.push(open_tank(0.0, tank_length, tank_height, Slip::NoSlip));
    fill_rectangle(&mut scene.particles, (0.0, 0.0), (a, height), dx, |x| {
        (Vec2::zeros(), hydrostatic_density(&eos, g, height, x.y))
    });
    scene.bounds = (Vec2::new(-dx, -dx), Vec2::new(tank_length + dx, 20.0 * tank_height));
    a
}
