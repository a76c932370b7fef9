//! The paper report: `results.csv` (`quantity, test, paper, project`) and
//! `REPORT.md` (the same rows in sections, the regime numbers of each test,
//! the runs with wall time and particle count, the validation ladder, and
//! every figure found under the output folder embedded by relative link).
//!
//! It reads `runs/<case>/run.json`, the metadata of
//! `runs/<case>/probes.parquet` (`run_label`, `fraction_*`) and
//! `runs/<case>/stats.parquet` for the cases of [`CASES`], and the
//! validation summary. A missing case, file or summary never fails the
//! report: the cell says "not run" (or "not analysed (no FILE)"), so the
//! report can be regenerated at any stage of `make reproduce-paper`. A
//! file that is present but malformed is an error naming file and column.

pub(crate) mod cases;
mod markdown;
mod results;

use std::path::{Path, PathBuf};

pub use cases::{load_case, CaseData, RunJson, CASES};
pub use markdown::{collect_figures, relative_link, report_markdown, Figure, Inputs, Validation};
pub use results::{csv_field, measured_tailwater, result_rows, results_csv, ResultRow, NOT_RUN, SECTIONS};

use crate::error::Result;
use crate::summary::read_summary;
use crate::svg::write_atomic;

/// The two files written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportPaths {
    pub results: PathBuf,
    pub report: PathBuf,
}

/// Writes `out/results.csv` and `out/REPORT.md` from `runs` and the
/// validation summary at `validation`; `command` is quoted in the report.
pub fn write_report(runs: &Path, validation: &Path, out: &Path, command: &str) -> Result<ReportPaths> {
    let cases: Vec<CaseData> = CASES.iter().map(|c| load_case(runs, c)).collect::<Result<_>>()?;
    let rows = result_rows(&cases);
    let validation_rows = if validation.is_file() {
        Validation::Rows(read_summary(validation)?)
    } else {
        Validation::NotRun(validation.to_path_buf())
    };
    let results = write_atomic(&out.join("results.csv"), &results_csv(&rows))?;
    let validation_dir = validation.parent().filter(|p| p.is_dir());
    let figures = collect_figures(out, validation_dir);
    let markdown = report_markdown(&Inputs {
        command: command.to_string(),
        cases: &cases,
        rows: &rows,
        validation: &validation_rows,
        figures: &figures,
    });
    let report = write_atomic(&out.join("REPORT.md"), &markdown)?;
    Ok(ReportPaths { results, report })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{probes_rows, write_long, write_stats};

    /// runs/T1a: everything; runs/T2: run.json only; runs/T1b: stats only.
    fn runs_fixture(runs: &Path) {
        let t1 = runs.join("T1a");
        std::fs::create_dir_all(&t1).unwrap();
        std::fs::write(
            t1.join("run.json"),
            r#"{"case":"T1a","spacing":0.01,"fluid_particles":3012.4,"wall_s":1234.5,"sim_time":80.0,
                "finished":true,"geometry":{"walls":[],"channel":{"bed_lower":0.0,"yt":0.1663,"spacing":0.01}}}"#,
        )
        .unwrap();
        write_long(
            &t1.join("probes.parquet"),
            &probes_rows(&[0.07], 3),
            "t",
            "value",
            &[
                ("run_label", "B-wave"),
                ("fraction_a_jump", "0"),
                ("fraction_wave_jump", "0.4"),
                ("fraction_b_jump", "0.6"),
            ],
        );
        write_stats(
            &t1.join("stats.parquet"),
            &[
                ("peak_f", "eta_up", None, 0.0987),
                ("A2/A1", "eta_up", None, 0.11),
                ("mean", "eta_down", None, 0.1702),
                ("mean", "face_load", None, 1.38),
                ("r(p,u)", "p,u", Some(0.07), -0.7),
                ("r(p,v)", "p,v", Some(0.07), f64::NAN),
                ("peak_f", "p", Some(0.26), 0.1),
                ("A1", "p", Some(0.26), 50.0),
            ],
        );
        std::fs::create_dir_all(runs.join("T2")).unwrap();
        std::fs::write(runs.join("T2/run.json"), r#"{"case":"T2","wall_s":10.0}"#).unwrap();
        std::fs::create_dir_all(runs.join("T1b")).unwrap();
        write_stats(
            &runs.join("T1b/stats.parquet"),
            &[("peak_f", "p", Some(0.26), 0.08), ("A1", "p", Some(0.26), 70.0)],
        );
    }

    fn lines(text: &str) -> Vec<&str> {
        text.lines().collect()
    }

    #[test]
    fn results_put_project_numbers_beside_the_paper_and_mark_missing_runs() {
        let dir = tempfile::tempdir().unwrap();
        let runs = dir.path().join("runs");
        runs_fixture(&runs);
        let out = dir.path().join("reports/paper");
        std::fs::create_dir_all(out.join("T1")).unwrap();
        std::fs::write(out.join("T1/pressure.svg"), "<svg><title>T1: bed &amp; p</title></svg>").unwrap();
        let validation = dir.path().join("reports/validation/summary.csv");
        let paths = write_report(&runs, &validation, &out, "jump-chart report").unwrap();

        let csv = std::fs::read_to_string(&paths.results).unwrap();
        let l = lines(&csv);
        assert_eq!(l[0], "quantity,test,paper,project");
        for expected in [
            "jump type,T1,B-wave,B-wave",
            "jump type,T2,A-wave,not analysed (no probes.parquet)",
            "jump type,T3,A-wave,not run",
            "jump type,T6,B-jump,not run",
            "frames A-jump/wave jump/B-jump,T1,B <-> wave,0.00/0.40/0.60",
            "peak f eta_up [Hz],T1,about 0.1,0.0987",
            "peak f eta_down [Hz],T1,about 0.1,n/a",
            "peak f eta_up [Hz],T2,a peak,not analysed (no stats.parquet)",
            "A2/A1 eta_up,T1,0.105,0.110",
            "A3/A1 eta_down,T2,1.056,not analysed (no stats.parquet)",
            "\"r(p,u) d = 7 cm\",T1,-0.72,-0.700",
            "\"r(p,v) d = 7 cm\",T1,0.85,n/a",
            "\"r(u,v) d = 7 cm\",T2,-0.96,not analysed (no stats.parquet)",
            "peak f p d = 26 cm [Hz],T1a,\"a peak, closer to B32\",0.100",
            "A1 p d = 26 cm [Pa],T1b,higher than T1a,70.0",
            "peak f of T1b below T1a's,T1b,yes,yes",
            "A1 of T1b above T1a's,T1b,yes,yes",
            "\"jump type, spacing 0.015 m\",T1-dx015,no oscillation,not run",
            "yt measured [m],T1,0.1663,0.1702",
            "\"face load k, mean after spin-up (paper: needed by the momentum balance)\",T1,1.67,1.38",
            "\"face load k, mean after spin-up (paper: needed by the momentum balance)\",T6,1.63,not run",
            "yt imposed [m],T1,0.1663,0.1663",
            "yt measured [m],T2,0.1765,n/a",
            "fluid particles,T1,about 3000,3012",
            "fluid particles,T1-dx005,about 9000,not run",
            "wall time [s],T1a,,1234.5",
            "wall time [s],T2,,10.0",
            "wall time [s],T1b,,no run.json",
        ] {
            assert!(l.contains(&expected), "missing row {expected:?} in\n{csv}");
        }
        // 7 types + 7 fractions + 7 face loads + 4 elevation + 8 ratios + 8 pressure + 6 r
        // + 6 turbulence + 6 resolution + 14 tailwater + 22 runs, and the header.
        assert_eq!(l.len(), 1 + 7 + 7 + 7 + 4 + 8 + 8 + 6 + 6 + 6 + 14 + 22);
        assert!(l.iter().all(|r| r.matches(',').count() >= 3));

        let md = std::fs::read_to_string(&paths.report).unwrap();
        assert!(md.contains("| jump type | T1 | B-wave | B-wave |"), "{md}");
        assert!(md.contains("| A3/A1 eta_down | T2 | 1.056 |"));
        assert!(
            md.contains("| T1 | 3.29 | 0.91 | 4.75 | 4.54 | 5.22 | 1.67 (2.95) | B-wave |"),
            "{md}"
        );
        assert!(md.contains("| T1a | 0.01 | 3012 | 1234.5 | 80.0 | yes |"), "{md}");
        assert!(md.contains("| T3 | not run |"));
        assert!(md.contains("not run ("), "validation summary absent: {md}");
        assert!(md.contains("![T1: bed & p](T1/pressure.svg)"), "{md}");
        assert!(md.contains("Not run: T3, T4, T5, T6, T7, T1-dx015, T1-dx005."), "{md}");
    }

    #[test]
    fn an_empty_runs_folder_gives_not_run_everywhere() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("paper");
        let validation = dir.path().join("validation/summary.csv");
        std::fs::create_dir_all(validation.parent().unwrap()).unwrap();
        std::fs::write(
            &validation,
            "case,spacing,particles,steps,wall_s,metric,error,order\ntank,0.02,200,10,1.5,bed pressure,1.6e-3,\n",
        )
        .unwrap();
        std::fs::write(
            validation.with_file_name("tank_error_vs_wall.svg"),
            "<svg><title>tank</title></svg>",
        )
        .unwrap();
        let paths = write_report(&dir.path().join("no-runs"), &validation, &out, "x").unwrap();
        let csv = std::fs::read_to_string(&paths.results).unwrap();
        let body: Vec<&str> = csv.lines().skip(1).collect();
        assert!(body.iter().all(|r| r.ends_with(",not run")), "{csv}");
        let md = std::fs::read_to_string(&paths.report).unwrap();
        assert!(
            md.contains("| tank | 0.02 | 200 | 1.50 | bed pressure | 1.600e-3 |"),
            "{md}"
        );
        assert!(md.contains("![tank](../validation/tank_error_vs_wall.svg)"), "{md}");
        assert!(md.contains("Cases run: none."));
    }

    #[test]
    fn a_malformed_stats_file_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let runs = dir.path().join("runs");
        std::fs::create_dir_all(runs.join("T4")).unwrap();
        std::fs::write(runs.join("T4/stats.parquet"), b"not parquet").unwrap();
        let err = write_report(&runs, &dir.path().join("v.csv"), &dir.path().join("out"), "x").unwrap_err();
        assert!(
            err.to_string()
                .contains("T4/stats.parquet: not a readable parquet file"),
            "{err}"
        );
    }

    #[test]
    fn csv_fields_with_commas_are_quoted() {
        assert_eq!(csv_field("r(p,u)"), "\"r(p,u)\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("plain"), "plain");
    }
}
