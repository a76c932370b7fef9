//! Coarse, short versions of the validation ladder, each asserting its
//! physics against the reference with a stated tolerance (the full ladder is
//! `make validate`). Also: serial and parallel runs are bitwise equal.

use std::path::Path;

use super::{one_thread, root};
use sph_core::Simulation;
use sph_run::frames_reader::read_frames;
use sph_run::scenes::build_scene;
use sph_run::validation::score_run;
use sph_run::{load_case, run_case, Case, RunOutcome};

fn case(name: &str, set: &[&str]) -> Case {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    load_case(&root().join("cases/validation").join(format!("{name}.toml")), &set).unwrap()
}

/// Run and score; returns (metric, error) pairs and the run's record.
fn run_and_score(c: &Case, dir: &Path) -> (Vec<(String, f64)>, sph_run::RunInfo) {
    let opts = one_thread(dir);
    let info = match run_case(c, &opts).unwrap() {
        RunOutcome::Finished(info) => info,
        RunOutcome::Stopped(_, e) => panic!("{}: stopped: {e}", c.name),
        RunOutcome::Interrupted(_) => unreachable!("no interrupt flag"),
    };
    let frames = read_frames(&dir.join("frames.parquet")).unwrap();
    let scores = score_run(c, &frames, &root().join("data")).unwrap();
    (scores.into_iter().map(|s| (s.metric, s.error)).collect(), info)
}

fn metric(scores: &[(String, f64)], name: &str) -> f64 {
    scores
        .iter()
        .find(|(m, _)| m == name)
        .unwrap_or_else(|| panic!("no metric {name}"))
        .1
}

/// Still water with the paper cases' numerics, 0.02 m spacing, 1.5 s:
/// bed pressure within 1 % of the weight of the water, max speed below
/// 0.25 % of sqrt(g H) (measured 0.03 %), nothing pushed off a wall.
#[test]
fn hydrostatic_tank_holds_its_pressure() {
    let dir = tempfile::tempdir().unwrap();
    let c = case(
        "hydrostatic",
        &["particles.spacing=0.02", "time.end=1.5", "output.interval=0.1"],
    );
    let (s, info) = run_and_score(&c, dir.path());
    assert!(metric(&s, "bed pressure") < 0.01, "{s:?}");
    assert!(metric(&s, "max speed") < 0.0025, "{s:?}");
    assert_eq!(info.wall_pushes, 0);
}

/// What holds that water still: without the density diffusion, the
/// artificial viscosity and the density relaxation the acoustic transient
/// does not decay and max |v| passes 0.25 % of sqrt(g H) within 1.5 s
/// (measured 0.52 %).
#[test]
fn without_the_damping_terms_still_water_moves() {
    let dir = tempfile::tempdir().unwrap();
    let c = case(
        "hydrostatic",
        &[
            "particles.spacing=0.02",
            "time.end=1.5",
            "output.interval=0.1",
            "numerics.density_diffusion=0",
            "numerics.artificial_viscosity=0",
            "numerics.density_relaxation.enabled=false",
        ],
    );
    let (s, _) = run_and_score(&c, dir.path());
    assert!(metric(&s, "max speed") > 0.0025, "{s:?}");
}

/// Poiseuille at L/10: u(y) within 3 % (L2) of the series at t = 0.1 L^2/nu.
#[test]
fn poiseuille_transient_matches_series() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("poiseuille", &["particles.spacing=1e-4", "time.end=0.2"]);
    let (s, _) = run_and_score(&c, dir.path());
    assert!(metric(&s, "L2 u(y) t=0.1L2/nu") < 0.03, "{s:?}");
}

/// Taylor-Green at L/25 up to t = 0.1: kinetic energy within 1 % of
/// exp(-16 pi^2 t / Re) times its initial value.
#[test]
fn taylor_green_early_decay() {
    let c = case("taylor_green", &["particles.spacing=0.04", "time.end=0.1"]);
    let mut sim = Simulation::new(build_scene(&c).scene).unwrap();
    let ke0 = sim.kinetic_energy();
    sim.advance_to(0.1).unwrap();
    let expected = ke0 * (-16.0 * std::f64::consts::PI.powi(2) * 0.1 / 100.0).exp();
    let rel = (sim.kinetic_energy() - expected).abs() / expected;
    assert!(rel < 0.01, "KE off by {rel}");
}

/// Taylor-Green at L/25 over 1 s: the kinetic-energy decay rate (fit over
/// 0.1-1 s) within 3 % of 16 pi^2 / Re (measured 0.07 % with the case's
/// shifting; 21 % without it, when the lattice strings at the hyperbolic
/// points after 0.15 s).
#[test]
fn taylor_green_decay_rate_with_shifting() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("taylor_green", &["particles.spacing=0.04"]);
    let (s, _) = run_and_score(&c, dir.path());
    assert!(metric(&s, "KE decay rate") < 0.03, "{s:?}");
}

/// Dam break at a/20: the front within 10 % of Martin & Moyce on average
/// for 0.8 <= T <= 2.5.
#[test]
fn dam_break_front_follows_martin_moyce() {
    let dir = tempfile::tempdir().unwrap();
    let c = case("dam_break", &["particles.spacing=0.005715"]);
    let (s, _) = run_and_score(&c, dir.path());
    assert!(metric(&s, "front 0.8<=T<=2.5") < 0.10, "{s:?}");
}

/// One thread and two threads give bitwise the same state.
#[test]
fn serial_and_parallel_are_bitwise_equal() {
    let c = case("dam_break", &["particles.spacing=0.005715", "time.end=0.03"]);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut sim = Simulation::new(build_scene(&c).scene).unwrap();
            sim.advance_to(0.03).unwrap();
            let p = sim.particles();
            let n = p.n_real;
            (
                p.id[..n].to_vec(),
                p.pos[..n].to_vec(),
                p.vel[..n].to_vec(),
                p.rho[..n].to_vec(),
            )
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.0, b.0);
    assert!(a
        .1
        .iter()
        .zip(&b.1)
        .all(|(x, y)| x.x.to_bits() == y.x.to_bits() && x.y.to_bits() == y.y.to_bits()));
    assert!(a
        .2
        .iter()
        .zip(&b.2)
        .all(|(x, y)| x.x.to_bits() == y.x.to_bits() && x.y.to_bits() == y.y.to_bits()));
    assert!(a.3.iter().zip(&b.3).all(|(x, y)| x.to_bits() == y.to_bits()));
}
