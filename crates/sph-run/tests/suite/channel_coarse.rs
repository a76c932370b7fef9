//! Short, coarse open-channel runs that can fail: the inflow layer and the
//! outflow buffer hold a uniform supercritical stream, and particles
//! created and removed balance the fluid count exactly.

use super::{one_thread, root};
use sph_run::frames_reader::read_frames;
use sph_run::validation::score_run;
use sph_run::{load_case, run_case, RunOutcome};

/// y1 = 0.035 m at 0.0117 m spacing (3 rows), 3.5 s: depth and discharge
/// at 0.5 m and 1.0 m within 3 % of the inflow values after the 2 s
/// spin-up, fluid count steady within 2 %, nothing through the bed, and
/// every created particle either still present or removed.
#[test]
fn buffers_hold_a_uniform_supercritical_stream() {
    let set: Vec<String> = ["particles.spacing=0.0117", "time.end=3.5", "output.interval=0.1"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let case = load_case(&root().join("cases/validation/uniform_channel.toml"), &set).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = one_thread(dir.path());
    let info = match run_case(&case, &opts).unwrap() {
        RunOutcome::Finished(info) => info,
        RunOutcome::Stopped(_, e) => panic!("stopped: {e}"),
        RunOutcome::Interrupted(_) => unreachable!("no interrupt flag"),
    };
    let frames = read_frames(&dir.path().join("frames.parquet")).unwrap();
    let scores = score_run(&case, &frames, &root().join("data")).unwrap();
    for s in &scores {
        let tolerance = if s.metric == "count drift" { 0.02 } else { 0.03 };
        assert!(
            s.error < tolerance,
            "{}: {:.4} (tolerance {tolerance})",
            s.metric,
            s.error
        );
    }
    assert_eq!(scores.len(), 5, "{scores:?}");
    assert_eq!(info.wall_pushes, 0);
    // The stream really flows through: several domain volumes were exchanged.
    assert!(info.created > 2 * frames[0].x.len() as u64, "created {}", info.created);
    assert!(info.removed > 0);
}

/// The density the continuity equation carries must stay the density of the
/// particle arrangement. On T1 at 0.015 m, 4 s: for particles away from the
/// bed and the surface (no ghosts needed) the kernel-sum density
/// sum_j m_j W_ij over the carried density, averaged over the frames at
/// 2.5-4 s, must be the lattice sum S = 1.00514 of h = 1.5 dx (what an
/// undisturbed lattice reads) within 1 %, with the density relaxation of
/// the channel cases and without their delta-SPH density diffusion
/// (tools/density_ratio.py on a 6 s run read 1.004-1.005 in every frame,
/// session 8). Without the relaxation the ratio drifted down by about
/// 1 % per second (0.952, 0.946, 0.946, 0.950, 0.934, 0.917 at 2.5, 3,
/// 3.5, 4, 5, 6 s): the inflow stream is two or three particles deep at
/// 0.015 m, so all its particles have the free surface's kernel deficit,
/// (rho - sum_j m_j W_ij) / rho0 = +0.21, which plain continuity keeps
/// along a path (its rate is the kernel sum's), and the window filled with
/// submerged stream particles still carrying +0.15-0.19
/// (tools/density_deficit.py, session 7). With the renormalised gradient
/// in continuity the particles packed without a pressure response (packing
/// +16 % in 5 s on T1); with pressure smoothing at theta = 1 every step the
/// ratio fell to 0.880 in these 4 s: all three fail this test.
#[test]
fn continuity_density_tracks_the_particle_arrangement() {
    let (ratio, ratios) = interior_ratio_of_t1(&["numerics.density_diffusion=0"]);
    let lattice = 1.00514;
    assert!(
        (ratio - lattice).abs() < 0.01,
        "kernel-sum / carried density = {ratio:.4} (frames: {ratios:.4?}), lattice {lattice}"
    );
}

/// The same with the paper cases' delta-SPH density diffusion (session 9):
/// the diffusion holds the density hydrostatic from the surface rows while
/// the relaxation pulls it to the arrangement, and the ratio reads
/// 0.991-0.998 of S (T1 at 0.010 m: 0.998-0.999 in its tailwater,
/// tools/jump_track.py); within 1.5 %.
#[test]
fn continuity_density_tracks_the_arrangement_with_density_diffusion() {
    let (ratio, ratios) = interior_ratio_of_t1(&[]);
    let lattice = 1.00514;
    assert!(
        (ratio - lattice).abs() < 0.015,
        "kernel-sum / carried density = {ratio:.4} (frames: {ratios:.4?}), lattice {lattice}"
    );
}

/// T1 at 0.015 m, 4 s from a wet start with `extra` overrides: the mean over
/// the frames at 2.5-4 s of [`interior_ratio`], and the frames' values.
fn interior_ratio_of_t1(extra: &[&str]) -> (f64, Vec<f64>) {
    let set: Vec<String> = [
        "particles.spacing=0.015",
        "time.end=4",
        "output.interval=0.5",
        "scene.initially_dry=false",
    ]
    .iter()
    .chain(extra)
    .map(|s| s.to_string())
    .collect();
    let case = load_case(&root().join("cases/T1.toml"), &set).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = one_thread(dir.path());
    if let RunOutcome::Stopped(_, e) = run_case(&case, &opts).unwrap() {
        panic!("stopped: {e}");
    }
    let frames = read_frames(&dir.path().join("frames.parquet")).unwrap();
    let dx = 0.015;
    let late: Vec<_> = frames.iter().filter(|f| f.t >= 2.5 - 1e-9).collect();
    assert_eq!(late.len(), 4);
    let mut ratios = Vec::new();
    for f in late {
        let (ratio, n) = interior_ratio(f, dx);
        assert!(n > 50, "only {n} interior particles at t = {}", f.t);
        ratios.push(ratio);
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    eprintln!("{extra:?}: interior kernel-sum / carried density {mean:.4} (frames {ratios:.4?})");
    (mean, ratios)
}

/// Mean of kernel-sum over carried density for particles in 0.8 < x < 1.7 m
/// at least one support above the bed and 1.5 supports below the surface,
/// and their number.
fn interior_ratio(f: &sph_run::frames_reader::Frame, dx: f64) -> (f64, usize) {
    let kernel = sph_core::WendlandC2::new(1.5 * dx);
    let support = kernel.support();
    let mass = 1000.0 * dx * dx;
    let surface = |x0: f64| {
        (0..f.x.len())
            .filter(|&k| (f.x[k] - x0).abs() < 2.0 * dx)
            .map(|k| f.y[k])
            .fold(0.0, f64::max)
    };
    let (mut sum, mut n) = (0.0, 0);
    for i in 0..f.x.len() {
        let (x, y) = (f.x[i], f.y[i]);
        if !(0.8..1.7).contains(&x) || y < support || y > surface(x) - 1.5 * support {
            continue;
        }
        let rho_sum: f64 = (0..f.x.len())
            .map(|j| ((f.x[j] - x).powi(2) + (f.y[j] - y).powi(2)).sqrt())
            .filter(|&r| r < support)
            .map(|r| mass * kernel.value(r))
            .sum();
        sum += rho_sum / f.rho[i];
        n += 1;
    }
    (sum / n.max(1) as f64, n)
}
