//! The probes' rows close at exact multiples of the probe interval, whatever
//! the step sizes, and the step sequence does not depend on the probes.

use sph_core::{LinearEos, ParticleInit, Periodic, PointProbe, ProbeRows, Scene, Simulation, Vec2};

fn still_water(probes: bool) -> Scene {
    let dx = 0.01;
    let eos = LinearEos {
        rho0: 1000.0,
        c0: 10.0,
        p0: 0.0,
    };
    let mut scene = Scene::with_defaults(dx, eos);
    scene.gravity = Vec2::zeros();
    scene.periodic = Periodic {
        x: Some((0.0, 0.1)),
        y: Some((0.0, 0.1)),
    };
    for i in 0..10 {
        for j in 0..10 {
            let pos = Vec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            scene.particles.push(ParticleInit {
                pos,
                vel: Vec2::new(0.2, 0.0),
                rho: 1000.0,
                mass: 0.1,
            });
        }
    }
    if probes {
        let at = Vec2::new(0.05, 0.05);
        scene.probes = vec![PointProbe { at, datum: at }];
        scene.probe_interval = Some(0.007);
    }
    scene
}

#[test]
fn rows_end_on_multiples_of_the_interval_and_leave_the_steps_alone() {
    let mut with = Simulation::new(still_water(true)).unwrap();
    let mut without = Simulation::new(still_water(false)).unwrap();
    let mut rows = ProbeRows::default();
    with.take_probe_rows(&mut rows);
    assert_eq!(rows.times, [0.0], "the start: one instantaneous row");
    let mut times = Vec::new();
    for frame in 1..=3 {
        let t = 0.02 * frame as f64;
        with.advance_to(t).unwrap();
        without.advance_to(t).unwrap();
        with.take_probe_rows(&mut rows);
        times.extend_from_slice(&rows.times);
        // A uniform stream at 0.2 m/s: every row reads it.
        for (_, r) in rows.iter() {
            let r = r[0].unwrap();
            assert!((r.vel.x - 0.2).abs() < 1e-9 && r.wet == 1.0, "{r:?}");
        }
    }
    // Multiples of 0.007 up to 0.06, plus a partial row at each frame time
    // that is not one (0.02, 0.04, 0.06).
    let expected = [0.007, 0.014, 0.02, 0.021, 0.028, 0.035, 0.04, 0.042, 0.049, 0.056, 0.06];
    assert_eq!(times.len(), expected.len(), "{times:?}");
    for (t, e) in times.iter().zip(expected) {
        assert!((t - e).abs() < 1e-12, "{times:?}");
    }
    assert_eq!(with.stats().steps, without.stats().steps);
    let (a, b) = (with.particles(), without.particles());
    assert!(
        a.pos.iter().zip(&b.pos).all(|(x, y)| x == y),
        "the probes changed the run"
    );
}
