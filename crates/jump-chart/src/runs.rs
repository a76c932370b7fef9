//! Finding a case's files under one or more runs folders.
//!
//! A runs folder holds one folder per case (`runs/T1/probes.parquet`,
//! `runs/T1/run.json`, ...). A folder given directly may also be a case
//! folder itself (`runs/T1`), in which case its name is the case. `T1` and
//! `T1a` are the same run (T1 is T1a, the mixing-length run): each is
//! looked for under the other's name when its own is missing.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::paper::JumpType;
use crate::probes::{read_probes_metadata, RUN_LABEL_KEY};

/// The names a case may be stored under, preferred first.
pub fn aliases(case: &str) -> Vec<&str> {
    match case {
        "T1" => vec!["T1", "T1a"],
        "T1a" => vec!["T1a", "T1"],
        other => vec![other],
    }
}

/// The folder of `case` under the first of `dirs` that has one (by
/// [`aliases`]), or a folder of `dirs` named like the case.
pub fn find_case_dir(dirs: &[PathBuf], case: &str) -> Option<PathBuf> {
    for name in aliases(case) {
        for dir in dirs {
            let nested = dir.join(name);
            if nested.is_dir() {
                return Some(nested);
            }
            if dir.file_name().is_some_and(|n| n == name) && dir.is_dir() {
                return Some(dir.clone());
            }
        }
    }
    None
}

/// The path of `file` of `case` under the first of `dirs` that has it.
pub fn find_case_file(dirs: &[PathBuf], case: &str, file: &str) -> Option<PathBuf> {
    for name in aliases(case) {
        for dir in dirs {
            let nested = dir.join(name).join(file);
            if nested.is_file() {
                return Some(nested);
            }
            let direct = dir.join(file);
            if dir.file_name().is_some_and(|n| n == name) && direct.is_file() {
                return Some(direct);
            }
        }
    }
    None
}

/// The simulated type of each of `cases` found under `dirs`, from the
/// `run_label` key of its probes.parquet. A probes file without the key
/// is an error naming file and key; a case without probes is left out.
pub fn simulated_types(dirs: &[PathBuf], cases: &[&str]) -> Result<Vec<(String, JumpType)>> {
    let mut found = Vec::new();
    for case in cases {
        let Some(path) = find_case_file(dirs, case, "probes.parquet") else {
            continue;
        };
        found.push((case.to_string(), run_label(&path)?));
    }
    Ok(found)
}

/// The `run_label` of the probes file at `path`.
pub fn run_label(path: &Path) -> Result<JumpType> {
    let metadata = read_probes_metadata(path)?;
    metadata
        .get(RUN_LABEL_KEY)
        .map(|label| JumpType::parse(label))
        .ok_or_else(|| Error::BadKey {
            path: path.to_path_buf(),
            key: RUN_LABEL_KEY.to_string(),
            message: "missing from the key-value metadata".to_string(),
        })
}
