//! What the report reads of one case folder: `run.json`, the key-value
//! metadata of `probes.parquet` and the rows of `stats.parquet`. A file
//! that is absent is `None` (the report says "not run" or "not analysed");
//! a file that is present but malformed is an error naming it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::analysis_tables::{read_stats, Stats};
use crate::error::{Error, Result};
use crate::geometry::{from_value, Geometry, GEOMETRY_KEY};
use crate::paper::JumpType;
use crate::probes::{read_probes_metadata, RUN_LABEL_KEY};
use crate::runs::find_case_dir;

/// The cases of the study: the seven tests, the two turbulence models of
/// T1 (T1 is T1a) and the coarse and fine resolutions of T1.
pub const CASES: [&str; 11] = [
    "T1", "T2", "T3", "T4", "T5", "T6", "T7", "T1a", "T1b", "T1-dx015", "T1-dx005",
];

/// `run.json` of a case.
#[derive(Debug, Clone)]
pub struct RunJson {
    pub path: PathBuf,
    pub value: Value,
}

impl RunJson {
    /// A top-level number.
    pub fn number(&self, key: &str) -> Option<f64> {
        self.value.get(key).and_then(Value::as_f64)
    }

    /// A top-level string, or "n/a" (a run.json written before the key
    /// existed, as `cpu` before session 33).
    pub fn text(&self, key: &str) -> String {
        self.value
            .get(key)
            .and_then(Value::as_str)
            .map_or_else(|| "n/a".to_string(), str::to_string)
    }

    /// `finished`: `true`, or the reason the run stopped.
    pub fn finished(&self) -> String {
        match self.value.get("finished") {
            Some(Value::Bool(true)) => "yes".to_string(),
            Some(Value::Bool(false)) => "no".to_string(),
            Some(Value::String(s)) => s.clone(),
            Some(other) => other.to_string(),
            None => "n/a".to_string(),
        }
    }

    /// `git_revision`: the solver's commit (first 7 characters, and
    /// "-dirty" for a build of uncommitted sources), or "n/a".
    pub fn revision(&self) -> String {
        let Some(r) = self.value.get("git_revision").and_then(Value::as_str) else {
            return "n/a".to_string();
        };
        let short: String = r.chars().take(7).collect();
        if r.ends_with("-dirty") {
            format!("{short}-dirty")
        } else {
            short
        }
    }

    /// The recorded geometry, if any.
    pub fn geometry(&self) -> Result<Option<Geometry>> {
        self.value
            .get(GEOMETRY_KEY)
            .filter(|g| !g.is_null())
            .map(|g| from_value(&self.path, g))
            .transpose()
    }
}

/// Everything the report uses of one case.
#[derive(Debug, Clone)]
pub struct CaseData {
    pub name: String,
    /// The case folder, `None` when the case was not run.
    pub dir: Option<PathBuf>,
    pub run: Option<RunJson>,
    pub probes: Option<BTreeMap<String, String>>,
    pub stats: Option<Stats>,
}

impl CaseData {
    /// Whether anything of the case exists.
    pub fn was_run(&self) -> bool {
        self.run.is_some() || self.probes.is_some() || self.stats.is_some()
    }

    /// The simulated type from the probes metadata.
    pub fn run_label(&self) -> Option<JumpType> {
        self.probes
            .as_ref()
            .and_then(|m| m.get(RUN_LABEL_KEY))
            .map(|l| JumpType::parse(l))
    }

    /// A number from the probes metadata.
    pub fn probes_number(&self, key: &str) -> Option<f64> {
        self.probes.as_ref()?.get(key)?.trim().parse().ok()
    }
}

/// Reads and parses `path` (one error line naming it when it cannot).
pub(crate) fn read_run_json(path: &Path) -> Result<RunJson> {
    let text = std::fs::read_to_string(path).map_err(|error| Error::Open {
        path: path.to_path_buf(),
        error,
    })?;
    let value = serde_json::from_str(&text).map_err(|e| Error::Text {
        path: path.to_path_buf(),
        message: format!("not JSON: {e}"),
    })?;
    Ok(RunJson {
        path: path.to_path_buf(),
        value,
    })
}

/// Loads `case` from the runs folder `runs`.
pub fn load_case(runs: &Path, case: &str) -> Result<CaseData> {
    let dir = find_case_dir(&[runs.to_path_buf()], case);
    let file = |name: &str| dir.as_ref().map(|d| d.join(name)).filter(|p| p.is_file());
    Ok(CaseData {
        name: case.to_string(),
        run: file("run.json").map(|p| read_run_json(&p)).transpose()?,
        probes: file("probes.parquet").map(|p| read_probes_metadata(&p)).transpose()?,
        stats: file("stats.parquet").map(|p| read_stats(&p)).transpose()?,
        dir,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn revision_is_short_and_keeps_the_dirty_mark() {
        let run = |v: &str| RunJson {
            path: PathBuf::from("run.json"),
            value: serde_json::from_str(v).unwrap(),
        };
        assert_eq!(run(r#"{"git_revision":"c3ba0417b1a2"}"#).revision(), "c3ba041");
        assert_eq!(
            run(r#"{"git_revision":"c3ba0417b1a2-dirty"}"#).revision(),
            "c3ba041-dirty"
        );
        assert_eq!(run("{}").revision(), "n/a");
    }

    #[test]
    fn a_text_field_that_is_absent_or_not_a_string_reads_n_a() {
        let run = |v: &str| RunJson {
            path: PathBuf::from("run.json"),
            value: serde_json::from_str(v).unwrap(),
        };
        assert_eq!(run(r#"{"cpu":"AMD EPYC x 2"}"#).text("cpu"), "AMD EPYC x 2");
        assert_eq!(run(r#"{"cpu":7}"#).text("cpu"), "n/a");
        assert_eq!(run("{}").text("cpu"), "n/a");
    }
}
