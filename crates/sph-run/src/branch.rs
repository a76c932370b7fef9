//! `sph-run CASE --start-from RUN`: a run that starts from another run's
//! checkpoint (or, if it has finished, the last state it kept with
//! `--keep-final-state`), a branch. The particles, the open boundaries' state (inflow
//! clock, outflow head, tailgate) and the time come from `RUN/checkpoint.bin`;
//! everything else (numerics, turbulence model, end time, output) from this
//! case. So a spun-up flow can be carried on with other numerics without
//! paying for the spin-up again: the study's T1 at 0.005 m past 40 s with
//! another closure, say.
//!
//! The geometry must be the source's to the bit (walls, channel, bounds:
//! the `geometry` key of its frames' metadata against this case's), and so
//! must the `[particles]` table (spacing, h / spacing: from the source's
//! case text in the same metadata), or the particles would sit in another
//! channel or carry another mass; a k-epsilon branch needs a source that
//! carried k and epsilon; the branch must end after it starts. A branch of
//! the same case as its source continues it exactly as `--resume` would
//! (test `tests/suite/branch.rs`).

use std::fs::File;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use parquet::file::reader::{FileReader, SerializedFileReader};
use serde_json::Value;
use sph_core::StepStats;

use crate::case::{Case, TurbulenceModel};
use crate::checkpoint::{RunCheckpoint, FILE, FINAL};
use crate::parted::{part_path, parts_dir};

/// The checkpoint of `src` to start a branch of `case` from (its
/// `started_from` and `first_frame` set for this run), checked against
/// this case's `geometry` (as written in the frames' metadata), particles,
/// turbulence model and end.
pub fn load_source(src: &Path, case: &Case, geometry: &Value) -> Result<RunCheckpoint> {
    let (file, mut c) = match RunCheckpoint::load(src)? {
        Some(c) => (src.join(FILE), c),
        None => match RunCheckpoint::load_file(&src.join(FINAL))? {
            Some(c) => (src.join(FINAL), c),
            None => bail!(
                "{}: no checkpoint to start from (a finished run keeps its last state only with --keep-final-state)",
                src.join(FILE).display()
            ),
        },
    };
    let (path, theirs) = source_metadata(src)?;
    let here = serde_json::json!({ "geometry": geometry, "particles": serde_json::to_value(&case.particles)? });
    if let Some(diff) = first_difference("", &theirs, &here) {
        bail!(
            "{}: {diff}: a branch must keep its source's walls, channel and particles",
            path.display()
        );
    }
    if case.turbulence.model == TurbulenceModel::KEpsilon {
        let p = &c.solver.particles;
        if !(0..p.n_real).all(|i| p.k[i] > 0.0 && p.eps[i] > 0.0) {
            bail!(
                "{}: turbulence.model = \"k_epsilon\": the source carried no k and epsilon (start k-epsilon from t = 0)",
                file.display()
            );
        }
    }
    let t = c.solver.time;
    if t >= case.time.end {
        bail!(
            "{}: t = {t} s, at or past this case's time.end = {} s",
            file.display(),
            case.time.end
        );
    }
    // The branch's run.json counts its own particles created and removed,
    // wall contacts and extremes (the source's are in its own); the step
    // count goes on, as it paces the every-n-steps passes (pressure
    // smoothing, density relaxation).
    c.solver.stats = StepStats {
        steps: c.solver.stats.steps,
        ..StepStats::default()
    };
    c.solver.open.created = 0;
    c.solver.open.removed = 0;
    let shown = std::path::absolute(src).unwrap_or_else(|_| src.to_path_buf());
    c.started_from = Some(format!("{} at t = {t} s", shown.display()));
    // This run's frames start after t, at this case's interval.
    c.first_frame = (t / case.output.interval + 1e-6).floor() as u64 + 1;
    Ok(c)
}

/// The `geometry` and the case's `particles` table from the metadata of
/// `src`'s frames (frames.parquet if the run has finished writing it, else
/// its first part: a run with a checkpoint has closed it), as
/// `{"geometry": .., "particles": ..}`.
fn source_metadata(src: &Path) -> Result<(PathBuf, Value)> {
    let file = src.join("frames.parquet");
    let path = if file.exists() {
        file
    } else {
        part_path(&parts_dir(&file), 0)
    };
    let opened = File::open(&path)
        .with_context(|| format!("{}: no frames to read the source's geometry from", path.display()))?;
    let reader =
        SerializedFileReader::new(opened).with_context(|| format!("{}: not a Parquet file", path.display()))?;
    let key = |name: &str| -> Result<String> {
        let value = reader
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .and_then(|kv| kv.iter().find(|k| k.key == name))
            .and_then(|k| k.value.clone());
        value.with_context(|| format!("{}: metadata key {name}: missing", path.display()))
    };
    let geometry: Value = serde_json::from_str(&key("geometry")?)
        .with_context(|| format!("{}: metadata key geometry", path.display()))?;
    let case: toml::Value =
        toml::from_str(&key("case")?).with_context(|| format!("{}: metadata key case", path.display()))?;
    let particles = serde_json::to_value(case.get("particles"))?;
    Ok((
        path,
        serde_json::json!({ "geometry": geometry, "particles": particles }),
    ))
}

/// The first place where `a` (the source's) and `b` (this case's) differ,
/// as `path: A there, B here`; None if they are equal.
fn first_difference(at: &str, a: &Value, b: &Value) -> Option<String> {
    let join = |k: &str| {
        if at.is_empty() {
            k.to_string()
        } else {
            format!("{at}.{k}")
        }
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter().find_map(|k| match (x.get(k), y.get(k)) {
                (Some(u), Some(v)) => first_difference(&join(k), u, v),
                (u, v) => Some(format!("{}: {} there, {} here", join(k), shown(u), shown(v))),
            })
        }
        (Value::Array(x), Value::Array(y)) if x.len() != y.len() => {
            Some(format!("{at}: {} entries there, {} here", x.len(), y.len()))
        }
        (Value::Array(x), Value::Array(y)) => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(i, (u, v))| first_difference(&format!("{at}[{i}]"), u, v)),
        _ if a == b => None,
        _ => Some(format!("{at}: {a} there, {b} here")),
    }
}

fn shown(v: Option<&Value>) -> String {
    v.map_or_else(|| "absent".to_string(), Value::to_string)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_first_difference_is_named_by_its_path() {
        let a =
            json!({"walls": [{"points": [[0.0, 0.032], [0.5, 0.032]]}], "channel": {"spacing": 0.005, "h": 0.0075}});
        assert_eq!(first_difference("", &a, &a.clone()), None);
        let mut b = a.clone();
        b["channel"]["spacing"] = json!(0.01);
        assert_eq!(
            first_difference("", &a, &b).unwrap(),
            "channel.spacing: 0.005 there, 0.01 here"
        );
        let mut c = a.clone();
        c["walls"][0]["points"][1][0] = json!(0.6);
        assert_eq!(
            first_difference("", &a, &c).unwrap(),
            "walls[0].points[1][0]: 0.5 there, 0.6 here"
        );
        let mut d = a.clone();
        d["channel"].as_object_mut().unwrap().remove("h");
        assert_eq!(
            first_difference("", &a, &d).unwrap(),
            "channel.h: 0.0075 there, absent here"
        );
    }
}
