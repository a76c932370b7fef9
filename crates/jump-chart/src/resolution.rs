//! The resolution study's error against cost: T1 at its three spacings
//! (T1-dx015, T1, T1-dx005), each run's error in the two numbers of the
//! study that have a reference, against what the run cost.
//!
//! - **face load**: the run's mean load of the step face (jump-probe's
//!   `face_load`, stats.parquet) against the load T1's 1-D momentum
//!   balance needs ([`face_load_needed`], REFERENCES.md);
//! - **tailwater depth**: the measured tailwater ([`measured_tailwater`])
//!   against Table 1's yt.
//!
//! The cost is the run's fluid particles times its steps (run.json's
//! `fluid_particles` and `steps`): wall time is that over a rate that
//! belongs to the processor, and the study's runs ran on different ones
//! (the report's runs table, `cpu`), so wall times of different runs do
//! not compare; each point is labelled with its own wall time.

use std::path::Path;

use crate::error::Result;
use crate::paper::test_named;
use crate::regime::face_load_needed;
use crate::report::{load_case, measured_tailwater, CaseData};
use crate::svg::{log_log_panel, render, MarkedLine};

/// The study's cases, coarse to fine.
pub const RESOLUTION_CASES: [&str; 3] = ["T1-dx015", "T1", "T1-dx005"];

/// The metrics drawn, in legend order.
pub const METRICS: [&str; 2] = [
    "face load k against the momentum balance's",
    "tailwater depth against Table 1's yt",
];

/// One run of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolutionPoint {
    /// The case, e.g. `T1-dx005`.
    pub case: String,
    /// Particle spacing \[m\].
    pub spacing: f64,
    /// Fluid particles times steps \[-\].
    pub cost: f64,
    /// Wall time of the run \[s\].
    pub wall_s: f64,
    /// Relative error of each of [`METRICS`], `None` where the run has no value.
    pub errors: [Option<f64>; 2],
}

/// The points of the cases that have a run.json with spacing, particles and
/// steps; the errors from their stats (T1's references for every spacing).
pub fn resolution_points(cases: &[CaseData]) -> Vec<ResolutionPoint> {
    let t1 = test_named("T1").expect("T1 is in Table 1");
    let needed = face_load_needed(t1.froude(), t1.relative_drop(), t1.tailwater_ratio());
    RESOLUTION_CASES
        .iter()
        .filter_map(|name| {
            let c = cases.iter().find(|c| c.name == *name)?;
            let run = c.run.as_ref()?;
            let (spacing, particles, steps) = (
                run.number("spacing")?,
                run.number("fluid_particles")?,
                run.number("steps")?,
            );
            let face = c.stats.as_ref().and_then(|s| s.get("mean", "face_load", None));
            let tailwater = measured_tailwater(c).map(|(v, _)| v);
            Some(ResolutionPoint {
                case: c.name.clone(),
                spacing,
                cost: particles * steps,
                wall_s: run.number("wall_s").unwrap_or(f64::NAN),
                errors: [
                    face.map(|k| ((k - needed) / needed).abs()),
                    tailwater.map(|y| ((y - t1.yt) / t1.yt).abs()),
                ],
            })
        })
        .collect()
}

/// The figure as SVG text: relative error against cost, log-log, one line
/// per metric, each point labelled with its spacing and wall time.
pub fn error_against_cost_svg(points: &[ResolutionPoint]) -> Result<String> {
    let lines: Vec<MarkedLine> = METRICS
        .iter()
        .enumerate()
        .map(|(k, metric)| MarkedLine {
            label: metric.to_string(),
            points: points
                .iter()
                .filter_map(|p| Some((p.cost, p.errors[k]?, format!("{} m, {:.0} s", p.spacing, p.wall_s))))
                .collect(),
        })
        .collect();
    render("T1 at three spacings: error against cost", (760, 500), |root| {
        log_log_panel(root, "cost: fluid particles x steps [-]", "relative error [-]", &lines)
    })
}

/// The points of the study's cases found under `runs` (none when no case
/// has a run.json).
pub fn load_points(runs: &Path) -> Result<Vec<ResolutionPoint>> {
    let cases: Vec<CaseData> = RESOLUTION_CASES
        .iter()
        .map(|c| load_case(runs, c))
        .collect::<Result<_>>()?;
    Ok(resolution_points(&cases))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::write_stats;

    fn case(runs: &Path, name: &str, spacing: f64, particles: f64, steps: u64, face: f64, eta_down: f64) {
        let dir = runs.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("run.json"),
            format!(
                r#"{{"case":"{name}","spacing":{spacing},"fluid_particles":{particles},"steps":{steps},
                    "wall_s":100.0,"geometry":{{"walls":[],"channel":{{"bed_lower":0.0,"yt":0.1663,"spacing":{spacing}}}}}}}"#
            ),
        )
        .unwrap();
        write_stats(
            &dir.join("stats.parquet"),
            &[("mean", "face_load", None, face), ("mean", "eta_down", None, eta_down)],
        );
    }

    /// The errors are measured against T1's momentum balance (k = 1.67)
    /// and Table 1's yt = 0.1663 m, the cost is particles x steps, and a
    /// case without a run.json is left out.
    #[test]
    fn points_carry_the_errors_against_t1s_references() {
        let dir = tempfile::tempdir().unwrap();
        let runs = dir.path();
        let t1 = test_named("T1").unwrap();
        let needed = face_load_needed(t1.froude(), t1.relative_drop(), t1.tailwater_ratio());
        assert!((needed - 1.67).abs() < 0.005, "{needed}");
        case(runs, "T1", 0.01, 2500.0, 600_000, needed * 0.9, 0.1663 * 1.02);
        case(runs, "T1-dx005", 0.005, 10_000.0, 1_200_000, needed * 1.05, 0.1663);
        let points = load_points(runs).unwrap();
        let svg = error_against_cost_svg(&points).unwrap();
        assert_eq!(points.len(), 2);
        let (coarse, fine) = (&points[0], &points[1]);
        assert_eq!((coarse.case.as_str(), fine.case.as_str()), ("T1", "T1-dx005"));
        assert_eq!(coarse.cost, 1.5e9);
        assert!((coarse.errors[0].unwrap() - 0.10).abs() < 1e-12);
        assert!((coarse.errors[1].unwrap() - 0.02).abs() < 1e-12);
        assert!((fine.errors[0].unwrap() - 0.05).abs() < 1e-12);
        assert_eq!(fine.errors[1], Some(0.0));
        // A zero error has no place on a log axis: three markers of four.
        assert_eq!(svg.matches("<circle").count(), 3);
        assert!(svg.contains("<title>T1 at three spacings: error against cost</title>"));
        assert!(svg.contains("cost: fluid particles x steps [-]") && svg.contains("relative error [-]"));
        assert!(svg.contains("0.005 m, 100 s"), "{svg}");
    }

    #[test]
    fn no_runs_give_an_empty_but_labelled_figure() {
        let dir = tempfile::tempdir().unwrap();
        let points = load_points(dir.path()).unwrap();
        assert!(points.is_empty());
        let svg = error_against_cost_svg(&points).unwrap();
        assert!(svg.contains("relative error [-]"));
        assert_eq!(svg.matches("<circle").count(), 0);
        // No legend entry for a metric without a point.
        assert!(!svg.contains(METRICS[0]), "{svg}");
    }
}
