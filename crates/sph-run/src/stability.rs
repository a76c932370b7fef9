//! The stability matrix (`make stability`): stiff and extreme variants of
//! the paper and validation cases, each run to its end or to a diagnosed
//! stop, summarised in `reports/stability.md`.
//!
//! The matrix is a TOML file (`cases/stability/matrix.toml`): a list of
//! `[[case]]` entries, each a base case file, the `--set` overrides that make
//! it stiff, and one line on what it stresses. The driver
//! (`sph-stability`) runs each as a child `sph-run` process, so a panic or
//! a crash is seen and reported rather than taking the driver down, and
//! reads the outcome back from the exit code, stderr and `run.json`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::Deserialize;

use crate::frames_reader::read_frames;
use crate::run_info::RunSummary;

/// One entry of the matrix.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StabilityCase {
    /// Run name (the output folder under the runs directory).
    pub name: String,
    /// Base case file, relative to the repository root.
    pub base: PathBuf,
    /// What the case stresses, one line.
    pub stresses: String,
    /// `section.key=value` overrides.
    #[serde(default)]
    pub set: Vec<String>,
}

/// The matrix file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Matrix {
    /// Free text placed under the table of the report (what the matrix
    /// found, written by whoever ran it last).
    #[serde(default)]
    pub findings: String,
    /// The cases, in report order.
    #[serde(rename = "case")]
    pub cases: Vec<StabilityCase>,
}

/// Read and check a matrix file.
pub fn load_matrix(path: &Path) -> Result<Matrix> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let m: Matrix = toml::from_str(&text).map_err(|e| {
        let msg = e.message().to_string();
        anyhow::anyhow!("{}: {}", path.display(), msg)
    })?;
    let mut names = std::collections::HashSet::new();
    for c in &m.cases {
        if !names.insert(c.name.as_str()) {
            bail!("{}: case name `{}` appears twice", path.display(), c.name);
        }
    }
    Ok(m)
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Reached `time.end`.
    Completed,
    /// The solver stopped it with a diagnosis (exit 3).
    Stopped(String),
    /// The case was refused before any work (exit 2).
    Refused(String),
    /// Anything else: a panic (exit 101), a signal, an I/O error.
    Crashed(String),
}

impl Outcome {
    /// From the child's exit code and the last line of its stderr.
    pub fn from_exit(code: Option<i32>, last_line: &str) -> Self {
        // "error: T1: stopped: <diagnosis>; files in DIR are readable" -> the diagnosis.
        let mut line = last_line.trim();
        line = line.strip_prefix("error: ").unwrap_or(line);
        if let Some(at) = line.find(": stopped: ") {
            line = &line[at + ": stopped: ".len()..];
        }
        if let Some(at) = line.rfind("; files in ") {
            line = &line[..at];
        }
        let line = line.to_string();
        match code {
            Some(0) => Outcome::Completed,
            Some(3) => Outcome::Stopped(line),
            Some(2) => Outcome::Refused(line),
            Some(c) => Outcome::Crashed(format!("exit code {c}: {line}")),
            None => Outcome::Crashed(format!("killed by a signal: {line}")),
        }
    }

    fn label(&self) -> String {
        match self {
            Outcome::Completed => "completed".into(),
            Outcome::Stopped(s) => format!("stopped: {s}"),
            Outcome::Refused(s) => format!("refused: {s}"),
            Outcome::Crashed(s) => format!("CRASHED: {s}"),
        }
    }
}

/// What the report says about one run.
#[derive(Debug, Clone)]
pub struct StabilityRow {
    /// The matrix entry.
    pub case: StabilityCase,
    /// How it ended.
    pub outcome: Outcome,
    /// From `run.json` of the run, if it got that far.
    pub info: Option<RunSummary>,
    /// Fluid particles in the last frame over the first, minus 1 (the mass
    /// change of the water in the domain: every particle has the same mass
    /// within a case).
    pub mass_change: Option<f64>,
    /// Mean rho/rho0 over the last frame minus that over the first.
    pub density_drift: Option<f64>,
}

/// Mass change and mean density drift between the first and last frames.
pub fn frame_balance(frames: &Path, rho0: f64) -> Result<(f64, f64)> {
    let frames = read_frames(frames)?;
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else {
        bail!("{}: no frames", frames.len());
    };
    let mean = |r: &[f64]| r.iter().sum::<f64>() / (r.len().max(1) as f64 * rho0);
    Ok((
        last.rho.len() as f64 / first.rho.len().max(1) as f64 - 1.0,
        mean(&last.rho) - mean(&first.rho),
    ))
}

fn cell(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map_or_else(|| "-".into(), f)
}

/// The Markdown report.
pub fn report(matrix_path: &Path, matrix: &Matrix, rows: &[StabilityRow]) -> String {
    let mut s = String::new();
    s.push_str("# Stability matrix\n\n");
    s.push_str(&format!(
        "Generated by `make stability` (`sph-stability {}`): each case is a base case \
         with the overrides shown, run by `sph-run` to its end or to a diagnosed stop. \
         max dev is the largest |rho/rho0 - 1| of a fluid particle, checked every \
         neighbour epoch; mass is the change of the fluid particle count (all of equal \
         mass) from the first frame to the last; drift the change of the mean rho/rho0 \
         over the same frames; dt min and max the step sizes taken; wall the step-loop \
         wall time on one thread.\n\n",
        matrix_path.display()
    ));
    s.push_str("| case | stresses | overrides | outcome | t reached [s] | max dev | mass | drift | dt min [s] | dt max [s] | wall [s] |\n");
    s.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let i = r.info.as_ref();
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.case.name,
            r.case.stresses,
            r.case
                .set
                .iter()
                .map(|x| format!("`{x}`"))
                .collect::<Vec<_>>()
                .join(" "),
            r.outcome.label().replace('|', "/"),
            cell(i.map(|i| i.sim_time), |v| format!("{v:.2}")),
            cell(i.map(|i| i.max_density_deviation), |v| format!("{:.2} %", 100.0 * v)),
            cell(r.mass_change, |v| format!("{:+.2} %", 100.0 * v)),
            cell(r.density_drift, |v| format!("{:+.2} %", 100.0 * v)),
            cell(i.filter(|i| i.steps > 0).map(|i| i.dt_min), |v| format!("{v:.2e}")),
            cell(i.filter(|i| i.steps > 0).map(|i| i.dt_max), |v| format!("{v:.2e}")),
            cell(i.map(|i| i.wall_s), |v| format!("{v:.0}")),
        ));
    }
    let crashed = rows.iter().filter(|r| matches!(r.outcome, Outcome::Crashed(_))).count();
    s.push_str(&format!(
        "\n{} cases: {} completed, {} stopped with a diagnosis, {} refused, {} crashed.\n",
        rows.len(),
        rows.iter().filter(|r| r.outcome == Outcome::Completed).count(),
        rows.iter().filter(|r| matches!(r.outcome, Outcome::Stopped(_))).count(),
        rows.iter().filter(|r| matches!(r.outcome, Outcome::Refused(_))).count(),
        crashed
    ));
    if !matrix.findings.trim().is_empty() {
        s.push_str("\n## Findings\n\n");
        s.push_str(matrix.findings.trim());
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcome_from_exit_codes() {
        assert_eq!(Outcome::from_exit(Some(0), ""), Outcome::Completed);
        assert_eq!(Outcome::from_exit(Some(3), "x\n"), Outcome::Stopped("x".into()));
        let line = "error: T1: stopped: density 1317.0 kg/m^3 of particle 194 is outside the band, t = 0.07 s; files in runs/x are readable";
        assert_eq!(
            Outcome::from_exit(Some(3), line),
            Outcome::Stopped("density 1317.0 kg/m^3 of particle 194 is outside the band, t = 0.07 s".into())
        );
        assert_eq!(Outcome::from_exit(Some(2), "bad"), Outcome::Refused("bad".into()));
        assert!(matches!(Outcome::from_exit(Some(101), "panicked"), Outcome::Crashed(_)));
        assert!(matches!(Outcome::from_exit(None, ""), Outcome::Crashed(_)));
    }

    #[test]
    fn the_committed_matrix_parses_and_its_bases_exist() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let m = load_matrix(&root.join("cases/stability/matrix.toml")).unwrap();
        assert!(m.cases.len() >= 12);
        for c in &m.cases {
            assert!(root.join(&c.base).exists(), "{}: no base {}", c.name, c.base.display());
            // Every override names a key of the right type; a value may be
            // refused on its merits (that is what some cases are for).
            match crate::load_case(&root.join(&c.base), &c.set) {
                Ok(_) | Err(crate::CaseError::Invalid { .. }) => {}
                Err(e) => panic!("{}: {e}", c.name),
            }
        }
    }

    #[test]
    fn duplicate_names_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.toml");
        let entry = "[[case]]\nname = \"a\"\nbase = \"x.toml\"\nstresses = \"s\"\n";
        std::fs::write(&p, format!("{entry}{entry}")).unwrap();
        let e = load_matrix(&p).unwrap_err().to_string();
        assert!(e.contains("`a` appears twice"), "{e}");
    }
}
