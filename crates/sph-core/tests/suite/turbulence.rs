//! Eddy viscosity of the turbulence models on a constructed shear flow
//! u = gamma y over a no-slip bed, periodic in x, free surface on top.

use sph_core::{
    KEpsilon, LinearEos, MixingLength, ParticleInit, Periodic, Scene, Simulation, Slip, Turbulence, Vec2, Wall,
};

const DX: f64 = 0.01;
const SHEAR: f64 = 4.0;
const DEPTH: f64 = 0.2;
const LENGTH: f64 = 0.3;

fn shear_scene(turbulence: Turbulence) -> Scene {
    let eos = LinearEos {
        rho0: 1000.0,
        c0: 30.0,
        p0: 0.0,
    };
    let mut scene = Scene::with_defaults(DX, eos);
    scene.gravity = Vec2::zeros();
    scene.pressure_smoothing = None;
    scene.periodic = Periodic {
        x: Some((0.0, LENGTH)),
        y: None,
    };
    scene.walls.push(Wall {
        points: vec![Vec2::new(-1.0, 0.0), Vec2::new(LENGTH + 1.0, 0.0)],
        slip: Slip::NoSlip,
    });
    let (nx, ny) = ((LENGTH / DX).round() as usize, (DEPTH / DX).round() as usize);
    for j in 0..ny {
        for i in 0..nx {
            let pos = Vec2::new((i as f64 + 0.5) * DX, (j as f64 + 0.5) * DX);
            scene.particles.push(ParticleInit {
                pos,
                vel: Vec2::new(SHEAR * pos.y, 0.0),
                rho: 1000.0,
                mass: 1000.0 * DX * DX,
            });
        }
    }
    scene.turbulence = Some(turbulence);
    scene
}

#[test]
fn mixing_length_gives_kappa_y_squared_times_shear_and_falls_at_the_surface() {
    let model = MixingLength::prandtl(1.0);
    let sim = Simulation::new(shear_scene(Turbulence::MixingLength(model))).unwrap();
    let p = sim.particles();
    let (mut interior, mut surface) = (0, 0);
    for i in 0..p.n_real {
        let y = p.pos[i].y;
        let exact = (0.41 * y).powi(2) * SHEAR;
        if y < DEPTH - 3.0 * DX {
            // Full support (the bed's ghosts complete it): the renormalised
            // gradient of the linear field is exact, so nu_T is analytic.
            assert!(
                (p.nu_t[i] - exact).abs() < 1e-6 * exact,
                "y = {y}: nu_T {} vs {exact}",
                p.nu_t[i]
            );
            interior += 1;
        } else if y > DEPTH - DX {
            // Top row: the free-surface damping cuts nu_T by two orders.
            assert!(
                p.nu_t[i] < 0.01 * exact,
                "surface y = {y}: nu_T {} vs {exact}",
                p.nu_t[i]
            );
            surface += 1;
        }
    }
    assert!(
        interior > 400 && surface == 30,
        "{interior} interior, {surface} surface"
    );
}

/// The mixing length's nu_T lags the flow by at most one step: resumed with
/// the shear doubled (a resume keeps the lagged nu_T of the old shear), one
/// step brings nu_T to the analytic value of the new shear, twice the old
/// one. (Only the evaluation at the end of a step renews nu_T; a step
/// that renewed it nowhere would leave it at the old shear's value.)
#[test]
fn mixing_length_nu_t_follows_a_change_of_shear_within_one_step() {
    let model = MixingLength::prandtl(1.0);
    let scene = shear_scene(Turbulence::MixingLength(model));
    let sim = Simulation::new(scene.clone()).unwrap();
    let mut state = sim.state();
    for v in state.particles.vel.iter_mut() {
        *v *= 2.0;
    }
    let mut sim = Simulation::resume(scene, &state).unwrap();
    let interior = |sim: &Simulation| {
        let p = sim.particles();
        (0..p.n_real)
            .filter(|&i| p.pos[i].y < DEPTH - 3.0 * DX)
            .map(|i| (p.pos[i].y, p.nu_t[i]))
            .collect::<Vec<_>>()
    };
    let old_shear = |y: f64| (0.41 * y).powi(2) * SHEAR;
    for (y, nu) in interior(&sim) {
        assert!(
            (nu - old_shear(y)).abs() < 1e-6 * old_shear(y),
            "resumed: nu_T {nu} at y = {y}"
        );
    }
    sim.step(1e-5).unwrap();
    let after = interior(&sim);
    assert!(after.len() > 400);
    for (y, nu) in after {
        let exact = 2.0 * old_shear(y);
        assert!(
            (nu - exact).abs() < 1e-3 * exact,
            "after a step: nu_T {nu} at y = {y}, new shear's {exact}"
        );
    }
}

#[test]
fn k_epsilon_eddy_viscosity_and_production_on_a_uniform_shear() {
    let model = KEpsilon::default();
    let (k_in, eps_in) = (1e-3, 1e-3);
    let sim_turb = Turbulence::KEpsilon { model, k_in, eps_in };
    let mut sim = Simulation::new(shear_scene(sim_turb)).unwrap();
    let nu_exact = 0.09 * k_in * k_in / eps_in;
    let dt = 1e-5;
    sim.step(dt).unwrap();
    let p = sim.particles();
    let mut checked = 0;
    for i in 0..p.n_real {
        let y = p.pos[i].y;
        if !(3.0 * DX..DEPTH - 3.0 * DX).contains(&y) {
            continue;
        }
        assert!((p.nu_t[i] - nu_exact).abs() < 1e-3 * nu_exact, "nu_T {}", p.nu_t[i]);
        assert!(p.k[i] > 0.0 && p.eps[i] > 0.0);
        // Uniform k, eps: no diffusion; dk/dt = nu_T gamma^2 - eps.
        let rate = (p.k[i] - k_in) / dt;
        let expected = nu_exact * SHEAR * SHEAR - eps_in;
        assert!(
            (rate - expected).abs() < 0.02 * expected.abs(),
            "dk/dt {rate} vs {expected}"
        );
        checked += 1;
    }
    assert!(checked > 300);
}

#[test]
fn k_and_eps_stay_positive_where_shear_is_strong_and_turbulence_weak() {
    // Near-zero initial turbulence in a strong shear: production swamps the
    // tiny k, and the implicit sinks keep both fields positive.
    let model = KEpsilon::default();
    let sim_turb = Turbulence::KEpsilon {
        model,
        k_in: 1e-9,
        eps_in: 1e-9,
    };
    let mut sim = Simulation::new(shear_scene(sim_turb)).unwrap();
    sim.advance_to(0.02).unwrap();
    let p = sim.particles();
    for i in 0..p.n_real {
        assert!(p.k[i] > 0.0 && p.k[i].is_finite(), "k {}", p.k[i]);
        assert!(p.eps[i] > 0.0 && p.eps[i].is_finite(), "eps {}", p.eps[i]);
    }
}
