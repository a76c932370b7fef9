//! The sluice gate over the inflow section (`scene.inflow_gate`).
//!
//! A roller that travels up the stream (an A-jump above its limit: T2, T3,
//! T5 in sessions 4-9) used to spill over the inflow layer and run off the
//! upstream end of the bed, which stopped the run ("particle ... behind a
//! wall at (-0.118, 0.032) m", T5 at 43.5 s, T2 at 37.2 s). With the gate
//! it piles up against the gate as in a flume. The stream itself passes
//! under the lip and never reaches the gate: a run without a roller there
//! is the same, bit for bit, with or without it.

use super::root;
use sph_core::{ParticleInit, Simulation, Vec2};
use sph_run::load_case;
use sph_run::scenes::build_scene;

/// T5 at 0.015 m, dry, with or without the gate.
fn t5_scene(gate: bool) -> sph_core::Scene {
    let set: Vec<String> = [
        "particles.spacing=0.015".to_string(),
        "scene.initially_dry=true".to_string(),
        format!("scene.inflow_gate={gate}"),
    ]
    .to_vec();
    let case = load_case(&root().join("cases/T5.toml"), &set).unwrap();
    build_scene(&case).scene
}

/// A pool at rest standing on the upper bed against the inflow section,
/// its surface 0.12 m above the upper bed, 0.15 m long: the shape of a
/// roller that has reached the inflow.
fn add_pool(scene: &mut sph_core::Scene) -> usize {
    let dx = scene.spacing;
    let (bed, depth) = (0.032, 0.12);
    let (rho0, g) = (scene.eos.rho0, 9.81);
    let mut n = 0;
    for i in 0..(0.15 / dx).round() as usize {
        for j in 0..(depth / dx).round() as usize {
            let pos = Vec2::new((i as f64 + 0.5) * dx, bed + (j as f64 + 0.5) * dx);
            let rho = scene.eos.density(scene.eos.p0 + rho0 * g * (bed + depth - pos.y));
            scene.particles.push(ParticleInit {
                pos,
                vel: Vec2::zeros(),
                rho,
                mass: rho * dx * dx,
            });
            n += 1;
        }
    }
    n
}

/// Fluid particles upstream of the inflow section and above the gate's lip
/// (s + y1), the most at any of the instants 0.02, 0.04, .. 0.3 s: the
/// pool's upper part spills over the inflow layer without the gate (a dam
/// break running upstream, front speed about 2 sqrt(g H) = 2 m/s; by 0.1 s
/// it is 0.04 m upstream of the section), none with it.
#[test]
fn the_gate_holds_a_roller_that_reaches_the_inflow() {
    let spilled = |gate: bool| {
        let mut scene = t5_scene(gate);
        let pool = add_pool(&mut scene);
        assert!(pool > 20);
        let lip = 0.032 + 0.0319;
        let mut sim = Simulation::new(scene).unwrap();
        let mut most = 0;
        for k in 1..=15 {
            sim.advance_to(0.02 * k as f64).unwrap();
            let p = sim.particles();
            let now = (0..p.n_real)
                .filter(|&i| p.kind[i] == sph_core::Kind::Fluid && p.pos[i].x < 0.0 && p.pos[i].y > lip)
                .count();
            most = most.max(now);
        }
        most
    };
    let without = spilled(false);
    let with = spilled(true);
    assert!(
        without >= 10,
        "without the gate only {without} particles spilled upstream"
    );
    assert_eq!(with, 0, "{with} particles passed the gate");
}

/// With no fluid above the lip the gate has no images: 0.5 s of the dry
/// start (the stream running down the empty channel) is bitwise the same.
#[test]
fn a_stream_under_the_gate_does_not_feel_it() {
    let run = |gate: bool| {
        let mut sim = Simulation::new(t5_scene(gate)).unwrap();
        sim.advance_to(0.5).unwrap();
        let p = sim.particles();
        (0..p.n_real)
            .map(|i| (p.pos[i].x, p.pos[i].y, p.vel[i].x))
            .collect::<Vec<_>>()
    };
    let (without, with) = (run(false), run(true));
    assert!(without.len() > 100);
    assert_eq!(without, with);
}
