//! Short, coarse open-channel runs that can fail: the inflow layer and the
//! outflow buffer hold a uniform supercritical stream, and particles
//! created and removed balance the fluid count exactly.

use std::path::PathBuf;

use sph_run::frames_reader::read_frames;
use sph_run::validation::score_run;
use sph_run::{load_case, run_case, RunOptions, RunOutcome};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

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
    let opts = RunOptions {
        out: dir.path().to_path_buf(),
        threads: 0,
        vtk: false,
        progress: false,
        case_text: String::new(),
    };
    let info = match run_case(&case, &opts).unwrap() {
        RunOutcome::Finished(info) => info,
        RunOutcome::Stopped(_, e) => panic!("stopped: {e}"),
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
