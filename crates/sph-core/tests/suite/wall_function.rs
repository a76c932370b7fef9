//! The wall function on a uniform stream over a flat bed, periodic in x,
//! without gravity: the ghosts are free-slip, so the only force with a net
//! x component is the wall function's, and the stream's momentum must fall
//! at the rate of the log-law wall stress spread over the first two rows.

use sph_core::{LinearEos, ParticleInit, Periodic, Scene, Simulation, Slip, Vec2, Wall, WallFunction};

const DX: f64 = 0.01;
const DEPTH: f64 = 0.06;
const LENGTH: f64 = 0.3;
const U: f64 = 1.0;

fn stream(slip: Slip) -> Scene {
    let eos = LinearEos {
        rho0: 1000.0,
        c0: 20.0,
        p0: 0.0,
    };
    let mut scene = Scene::with_defaults(DX, eos);
    scene.gravity = Vec2::zeros();
    scene.pressure_smoothing = None;
    scene.periodic = Periodic {
        x: Some((0.0, LENGTH)),
        y: None,
    };
    // Bed and lid, so that the layer keeps its rows without gravity.
    scene.walls.push(Wall {
        points: vec![Vec2::new(-1.0, 0.0), Vec2::new(LENGTH + 1.0, 0.0)],
        slip,
    });
    scene.walls.push(Wall {
        points: vec![Vec2::new(LENGTH + 1.0, DEPTH), Vec2::new(-1.0, DEPTH)],
        slip: Slip::FreeSlip,
    });
    let (nx, ny) = ((LENGTH / DX).round() as usize, (DEPTH / DX).round() as usize);
    for j in 0..ny {
        for i in 0..nx {
            scene.particles.push(ParticleInit {
                pos: Vec2::new((i as f64 + 0.5) * DX, (j as f64 + 0.5) * DX),
                vel: Vec2::new(U, 0.0),
                rho: 1000.0,
                mass: 1000.0 * DX * DX,
            });
        }
    }
    scene
}

fn momentum(sim: &Simulation) -> f64 {
    let p = sim.particles();
    (0..p.n_real).map(|i| p.mass[i] * p.vel[i].x).sum()
}

#[test]
fn a_uniform_stream_loses_momentum_at_the_log_law_wall_stress() {
    let t_end = 0.05;
    let mut free = Simulation::new(stream(Slip::FreeSlip)).unwrap();
    let p0 = momentum(&free);
    free.advance_to(t_end).unwrap();
    assert!(
        (momentum(&free) / p0 - 1.0).abs() < 1e-9,
        "free slip keeps the momentum"
    );

    let mut sim = Simulation::new(stream(Slip::WallFunction)).unwrap();
    sim.advance_to(t_end).unwrap();
    let rate = (p0 - momentum(&sim)) / t_end;
    // Rows at dx/2 and 3 dx/2 with the speed U (it falls by under 1 % here).
    let wf = WallFunction::smooth(1e-6, DX);
    let per_column: f64 = [0.5 * DX, 1.5 * DX]
        .iter()
        .map(|&y| -wf.acceleration(Vec2::new(U, 0.0), y, Vec2::new(1.0, 0.0)).x)
        .sum();
    let expected = 1000.0 * DX * DX * (LENGTH / DX) * per_column;
    assert!(
        (rate / expected - 1.0).abs() < 0.02,
        "momentum loss {rate} N/m against {expected} N/m"
    );
    // That is about the wall stress rho u_tau^2 of the first row over the bed.
    let u_tau = wf.friction_velocity(U, 0.5 * DX);
    let stress = 1000.0 * u_tau * u_tau * LENGTH;
    assert!((rate / stress - 1.0).abs() < 0.25, "{rate} vs {stress}");
    // The stream stays a stream: no particle was pushed off the bed.
    assert_eq!(sim.stats().wall_pushes, 0);
}
