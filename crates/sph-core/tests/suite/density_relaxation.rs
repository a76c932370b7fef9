//! Density relaxation: still water whose particles sit further apart than
//! their mass and carried density say (as the submerged stream of a jump
//! does, see `density_relaxation`) settles, with the relaxation, to the
//! depth its mass fills, M / (rho0 width); without it the plain continuity
//! equation keeps the extra volume for ever. (The three surface rows, whose
//! kernel sums are truncated, are left alone and keep theirs.)

use sph_core::{DensityRelaxation, LinearEos, ParticleInit, Scene, Simulation, Slip, Vec2, Wall};

const DX: f64 = 0.01;
/// The lattice is 5 % wider than the particles' volume: 10 % more area.
const STRETCH: f64 = 1.05;
const COLUMNS: usize = 20;
const ROWS: usize = 10;

/// Mean depth (top particle of each column plus half a spacing) and the
/// mass depth of the tank after `t_end`.
fn settled_depth(relaxation: Option<DensityRelaxation>, t_end: f64) -> (f64, f64) {
    let eos = LinearEos {
        rho0: 1000.0,
        c0: 20.0,
        p0: 0.0,
    };
    let a = STRETCH * DX;
    let width = COLUMNS as f64 * a;
    let mut scene = Scene::with_defaults(DX, eos);
    scene.renormalise = false;
    scene.pressure_smoothing = None;
    scene.artificial_viscosity = 0.1;
    scene.density_relaxation = relaxation;
    scene.walls.push(Wall {
        points: vec![
            Vec2::new(0.0, 0.3),
            Vec2::new(0.0, 0.0),
            Vec2::new(width, 0.0),
            Vec2::new(width, 0.3),
        ],
        slip: Slip::FreeSlip,
    });
    let g = 9.81;
    let height = ROWS as f64 * a;
    let mut mass = 0.0;
    for i in 0..COLUMNS {
        for j in 0..ROWS {
            let pos = Vec2::new((i as f64 + 0.5) * a, (j as f64 + 0.5) * a);
            let rho = eos.density(eos.rho0 * g * (height - pos.y));
            // Mass for a particle of side DX: the volume m / rho is DX^2.
            scene.particles.push(ParticleInit {
                pos,
                vel: Vec2::zeros(),
                rho,
                mass: rho * DX * DX,
            });
            mass += rho * DX * DX;
        }
    }
    scene.bounds = (Vec2::new(-0.1, -0.1), Vec2::new(0.4, 0.5));
    let mut sim = Simulation::new(scene).unwrap();
    sim.advance_to(t_end).unwrap();
    let p = sim.particles();
    let mut top = [f64::NEG_INFINITY; COLUMNS];
    for i in 0..p.n_real {
        let c = ((p.pos[i].x / a) as usize).min(COLUMNS - 1);
        top[c] = top[c].max(p.pos[i].y);
    }
    // Leave out the columns at the walls (the lattice's corners).
    let inner = &top[2..COLUMNS - 2];
    let depth = inner.iter().sum::<f64>() / inner.len() as f64 + 0.5 * DX;
    (depth, mass / (eos.rho0 * width))
}

#[test]
fn stretched_still_water_settles_to_the_depth_its_mass_fills() {
    let relaxation = DensityRelaxation {
        time: 0.05,
        interval: 10,
    };
    let a = STRETCH * DX;
    // The walls keep 20 columns at spacing a, so the relaxed rows compress
    // vertically to a row height DX^2 / a (each particle's area back to
    // DX^2); the three surface rows are left alone (their kernel sums are
    // truncated) and keep row height a. Measured: 0.09817-0.09822 m from
    // 0.3 to 1.2 s, the mass depth 0.09536 m, the start 0.105 m.
    let expected = (ROWS - 3) as f64 * DX * DX / a + 3.0 * a;
    let (depth, mass_depth) = settled_depth(Some(relaxation), 0.6);
    assert!(
        ((depth - expected) / expected).abs() < 0.005,
        "depth {depth:.5} m, expected {expected:.5} m (mass depth {mass_depth:.5} m)"
    );
    assert!((depth - mass_depth) / mass_depth < 0.035);
    // Without the relaxation the water keeps all its extra volume: the
    // lattice's 10 rows of height a.
    let (depth, _) = settled_depth(None, 0.6);
    let kept = ROWS as f64 * a;
    assert!(
        ((depth - kept) / kept).abs() < 0.005,
        "without relaxation: depth {depth:.5} m, the lattice's {kept:.5} m"
    );
}
