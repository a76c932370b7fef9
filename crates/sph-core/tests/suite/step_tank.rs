//! Still water over the abrupt drop: a closed tank whose bed has a step
//! (a convex edge and a concave foot). If the corner ghosts left a gap or
//! covered a region twice, the water next to the corners would be pushed
//! at once; at t = 0 it must feel only hydrostatic forces.
//!
//! The step height (0.03 m) is a whole number of spacings so that the
//! lattice over the upper bed is level with the bed, as in the channel
//! scene, whose layers are laid out from each bed.
//!
//! Known limitation, pinned here: the first particle row over the upper
//! bed slowly starts to slide towards the edge (an exponentially growing
//! mode from about 0.4 s); the largest speed over 0.5-2 s reaches 4.8 % of
//! sqrt(g H) (each particle sees one face's mirror in the solid square next
//! to the edge, `sph_core::Sight`); with both faces' mirrors at half mass
//! seen by all it was 6.4 %, with the square split along the bisector
//! about 15 %; a flat tank of the same depths stays below 0.02 %. The 6 %
//! bound below guards the improvement; the sliding mode itself is an open
//! issue.

use sph_core::{LinearEos, PairPrecision, ParticleInit, Scene, Simulation, Slip, Vec2, Wall};

const DX: f64 = 0.01;
const STEP_X: f64 = 0.15;
const STEP: f64 = 0.03;
const LENGTH: f64 = 0.3;
const DEPTH: f64 = 0.1;

fn step_tank() -> Scene {
    let eos = LinearEos {
        rho0: 1000.0,
        c0: 20.0,
        p0: 0.0,
    };
    let mut scene = Scene::with_defaults(DX, eos);
    scene.walls.push(Wall {
        points: vec![
            Vec2::new(0.0, 0.3),
            Vec2::new(0.0, STEP),
            Vec2::new(STEP_X, STEP),
            Vec2::new(STEP_X, 0.0),
            Vec2::new(LENGTH, 0.0),
            Vec2::new(LENGTH, 0.3),
        ],
        slip: Slip::NoSlip,
    });
    let g = 9.81;
    for i in 0..(LENGTH / DX).round() as usize {
        for j in 0..(DEPTH / DX).round() as usize {
            let pos = Vec2::new((i as f64 + 0.5) * DX, (j as f64 + 0.5) * DX);
            if pos.x < STEP_X && pos.y < STEP {
                continue;
            }
            let rho = eos.density(eos.rho0 * g * (DEPTH - pos.y));
            scene.particles.push(ParticleInit {
                pos,
                vel: Vec2::zeros(),
                rho,
                mass: rho * DX * DX,
            });
        }
    }
    scene.bounds = (Vec2::new(-0.1, -0.1), Vec2::new(0.4, 0.5));
    scene
}

/// At t = 0 no particle below the surface rows feels a horizontal force
/// (the ghosts at both corners complete a hydrostatic field).
#[test]
fn corner_ghosts_balance_still_water_at_start() {
    let mut sim = Simulation::new(step_tank()).unwrap();
    let dt = 1e-6;
    sim.step(dt).unwrap();
    let p = sim.particles();
    for i in 0..p.n_real {
        if p.pos[i].y < DEPTH - 2.0 * DX {
            let ax = p.vel[i].x / dt;
            assert!(ax.abs() < 1e-6 * 9.81, "a_x = {ax} m/s^2 at {:?}", p.pos[i]);
        }
    }
}

/// 2 s of still water over the step: the largest speed after 0.5 s stays
/// below 6 % of sqrt(g H) (see the module note), no particle crosses a wall,
/// and the pressure beside both corners is hydrostatic within 5 % of rho0 g H.
#[test]
fn water_over_the_step_stays_nearly_still() {
    still_water_over_the_step(PairPrecision::Double);
}

/// The same with the pair terms in single precision: the same bounds, and
/// the largest speed within a factor two of the double run's (single's
/// round-off does not stir still water).
#[test]
fn water_over_the_step_stays_nearly_still_in_single_precision() {
    let single = still_water_over_the_step(PairPrecision::Single);
    let double = still_water_over_the_step(PairPrecision::Double);
    assert!(
        single < 2.0 * double && single != double,
        "max speed {single} m/s in single against {double} m/s in double"
    );
}

/// Run the still-water check at `precision`; the largest speed after 0.5 s.
fn still_water_over_the_step(precision: PairPrecision) -> f64 {
    let mut scene = step_tank();
    scene.pair_precision = precision;
    let mut sim = Simulation::new(scene).unwrap();
    let scale = (9.81 * DEPTH).sqrt();
    let mut worst: f64 = 0.0;
    for k in 1..=20 {
        sim.advance_to(0.1 * k as f64).unwrap();
        if k >= 5 {
            worst = worst.max(sim.maxima().speed);
        }
    }
    assert!(
        worst < 0.06 * scale,
        "max speed {worst} m/s = {:.2} % of sqrt(gH)",
        100.0 * worst / scale
    );
    let stats = sim.stats();
    assert_eq!(stats.wall_pushes, 0);
    let p = sim.particles();
    let weight = 1000.0 * 9.81 * DEPTH;
    let mut near_corners = 0;
    for i in 0..p.n_real {
        let x = p.pos[i];
        let near_edge = (x - Vec2::new(STEP_X, STEP)).norm() < 2.5 * DX;
        let near_foot = (x - Vec2::new(STEP_X, 0.0)).norm() < 2.5 * DX;
        if near_edge || near_foot {
            let exact = 1000.0 * 9.81 * (DEPTH - x.y);
            assert!(
                (p.p[i] - exact).abs() < 0.05 * weight,
                "p at {x:?}: {} vs {exact} Pa",
                p.p[i]
            );
            near_corners += 1;
        }
    }
    assert!(near_corners > 10);
    worst
}

/// The step's solid separates the stream over the upper bed from the still
/// water at the foot: a particle at the foot, out of reach of every real
/// particle of the stream, must not feel the stream through the ghosts
/// that fill the solid square under the edge. With both faces' mirrors
/// seen by all, it saw the stream's mirror in the upper bed there, moving
/// with the stream: on the paper runs the corner under the edge was then
/// half empty (0.4 particles per spacing^2) and at 3-4 times the
/// hydrostatic pressure, pushing the jumps upstream.
#[test]
fn a_stream_over_the_edge_does_not_reach_the_foot_through_the_solid() {
    let advance = |stream: f64| {
        let mut scene = step_tank();
        for p in scene.particles.iter_mut() {
            if p.pos.x < STEP_X {
                p.vel = Vec2::new(stream, 0.0);
            }
        }
        let mut sim = Simulation::new(scene).unwrap();
        sim.step(1e-6).unwrap();
        let p = sim.particles();
        let mut foot: Vec<(u32, f64, Vec2)> = (0..p.n_real)
            .filter(|&i| p.pos[i].x > STEP_X && p.pos[i].x < STEP_X + 2.0 * DX && p.pos[i].y < DX)
            .map(|i| (p.id[i], p.rho[i], p.vel[i]))
            .collect();
        foot.sort_by_key(|f| f.0);
        foot
    };
    let (still, streaming) = (advance(0.0), advance(1.0));
    assert_eq!(still.len(), 2);
    for (a, b) in still.iter().zip(&streaming) {
        assert_eq!(a.0, b.0);
        // Over one step of 1e-6 s the stream changes the foot particle's
        // density by 0.022 kg/m^3 when it sees the stream's mirror (a rate
        // of 2.2e4 kg/m^3/s), by 5e-7 without (second order: its still
        // neighbours higher up do feel the stream).
        assert!((a.1 - b.1).abs() < 1e-5, "drho {} kg/m^3", b.1 - a.1);
        assert!((a.2 - b.2).norm() < 1e-6, "dv {:?} m/s", b.2 - a.2);
    }
}
