//! Spray relaxation: a particle with almost no fluid around it is at the
//! pressure of the air, whatever density it carried; the fluid is not.

use sph_core::{LinearEos, ParticleInit, Scene, Simulation, Slip, Vec2, Wall};

#[test]
fn a_compressed_particle_alone_in_a_corner_returns_to_the_air_pressure() {
    let dx = 0.01;
    let eos = LinearEos {
        rho0: 1000.0,
        c0: 30.0,
        p0: 0.0,
    };
    let mut scene = Scene::with_defaults(dx, eos);
    scene.pressure_smoothing = None;
    scene.spray_threshold = Some(0.15);
    // A concave corner: left wall and bed.
    scene.walls.push(Wall {
        points: vec![Vec2::new(0.0, 1.0), Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)],
        slip: Slip::NoSlip,
    });
    // The lone particle in the corner, compressed by 20 %: its three images
    // are copies of itself, so continuity alone would keep it at 1200.
    let lone = ParticleInit {
        pos: Vec2::new(0.004, 0.004),
        vel: Vec2::zeros(),
        rho: 1200.0,
        mass: 1000.0 * dx * dx,
    };
    scene.particles.push(lone);
    // A block of still water far from it, which must be left alone.
    for i in 0..10 {
        for j in 0..10 {
            let pos = Vec2::new(0.5 + (i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            scene.particles.push(ParticleInit {
                pos,
                vel: Vec2::zeros(),
                rho: 1000.5,
                mass: 1000.5 * dx * dx,
            });
        }
    }
    let mut sim = Simulation::new(scene).unwrap();
    sim.step(1e-5).unwrap();
    let p = sim.particles();
    let k = (0..p.n_real).find(|&k| p.id[k] == 0).unwrap();
    assert_eq!(p.rho[k], 1000.0, "lone particle kept {}", p.rho[k]);
    assert_eq!(p.p[k], 0.0);
    // Interior of the block untouched by the reset (density changed only
    // by the continuity equation, by far less than 0.5 kg/m^3).
    for i in 0..p.n_real {
        let x = p.pos[i];
        if (0.53..0.57).contains(&x.x) && (0.03..0.07).contains(&x.y) {
            assert!((p.rho[i] - 1000.5).abs() < 0.1, "block particle {} at {x:?}", p.rho[i]);
        }
    }
    assert_eq!(sim.stats().spray_resets, 1);
}
