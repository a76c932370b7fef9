//! A particle behind a wall stops the run with an error that names it.

use sph_core::{LinearEos, ParticleInit, Scene, Simulation, Slip, SphError, Vec2, Wall};

#[test]
fn a_particle_under_the_bed_is_reported_with_its_depth() {
    let dx = 0.01;
    let eos = LinearEos {
        rho0: 1000.0,
        c0: 30.0,
        p0: 0.0,
    };
    let mut scene = Scene::with_defaults(dx, eos);
    scene.walls.push(Wall {
        points: vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)],
        slip: Slip::NoSlip,
    });
    let water = |pos| ParticleInit {
        pos,
        vel: Vec2::zeros(),
        rho: 1000.0,
        mass: 1000.0 * dx * dx,
    };
    for i in 0..20 {
        for j in 0..5 {
            scene
                .particles
                .push(water(Vec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx)));
        }
    }
    // Particle 100, 3 mm under the bed among the water's mirror images.
    scene.particles.push(water(Vec2::new(0.105, -0.003)));
    match Simulation::new(scene) {
        Err(SphError::BehindWall { id, depth, x, y, .. }) => {
            assert_eq!(id, 100);
            assert!((depth - 0.003).abs() < 1e-12, "depth {depth}");
            assert!((x - 0.105).abs() < 1e-12 && (y + 0.003).abs() < 1e-12);
        }
        other => panic!("expected a wall crossing, got {:?}", other.map(|_| ())),
    }
}
