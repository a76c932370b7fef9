//! Picking snapshots out of `frames.parquet` (sph-run): one row per fluid
//! particle per frame, columns `t` \[s\], `x`, `y` \[m\], `vort` \[1/s\]
//! read here (the others are not touched).
//!
//! Two streaming passes, so a long run never sits in memory whole: the
//! first reads `t` alone to find the frame times, the second keeps the rows
//! of the frames nearest the requested times.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::table::{Kind, Table};

/// One frame's particles.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The time asked for \[s\].
    pub requested: f64,
    /// The frame's time \[s\] (the nearest there is).
    pub t: f64,
    /// Positions \[m\].
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Vorticity \[1/s\], counter-clockwise positive.
    pub vort: Vec<f64>,
}

/// The snapshots of a frames file and its metadata.
#[derive(Debug, Clone)]
pub struct Snapshots {
    pub path: PathBuf,
    pub metadata: BTreeMap<String, String>,
    /// Every frame time in the file, ascending.
    pub frame_times: Vec<f64>,
    /// One per requested time, in the order requested.
    pub snapshots: Vec<Snapshot>,
}

const COLUMNS: [(&str, Kind); 4] = [
    ("t", Kind::Number),
    ("x", Kind::Number),
    ("y", Kind::Number),
    ("vort", Kind::Number),
];

/// The frame time of `frame_times` (ascending, not empty) nearest `want`.
pub fn nearest(frame_times: &[f64], want: f64) -> f64 {
    let i = frame_times.partition_point(|&t| t < want);
    let after = frame_times.get(i).copied();
    let before = i.checked_sub(1).map(|j| frame_times[j]);
    match (before, after) {
        (Some(b), Some(a)) => {
            if want - b <= a - want {
                b
            } else {
                a
            }
        }
        (Some(b), None) => b,
        (None, Some(a)) => a,
        (None, None) => f64::NAN,
    }
}

/// Reads the frames nearest each of `times` from `path`.
pub fn read_snapshots(path: &Path, times: &[f64]) -> Result<Snapshots> {
    // Check every column before reading anything.
    let table = Table::open(path, &COLUMNS)?;
    let metadata = table.metadata().clone();
    drop(table);

    let mut frame_times: Vec<f64> = Vec::new();
    Table::open(path, &COLUMNS[..1])?.for_each_batch(|b| {
        for i in 0..b.rows {
            let t = b.number_at(0, i)?;
            if frame_times.last() != Some(&t) {
                frame_times.push(t);
            }
        }
        Ok(())
    })?;
    frame_times.sort_by(f64::total_cmp);
    frame_times.dedup();
    if frame_times.is_empty() {
        return Err(Error::NoData {
            path: path.to_path_buf(),
            what: "no frames (the file has no rows)".to_string(),
        });
    }

    // A time further than one frame interval outside the record would be
    // drawn as the first or last frame under its own name: refused.
    let (first, last) = (frame_times[0], frame_times[frame_times.len() - 1]);
    let interval = if frame_times.len() > 1 {
        (last - first) / (frame_times.len() - 1) as f64
    } else {
        0.0
    };
    if let Some(&want) = times
        .iter()
        .find(|&&t| !(t >= first - interval - 1e-9 && t <= last + interval + 1e-9))
    {
        return Err(Error::NoData {
            path: path.to_path_buf(),
            what: format!("t = {want} s is outside the frames' record, t = {first} to {last} s"),
        });
    }
    let chosen: Vec<f64> = times.iter().map(|&want| nearest(&frame_times, want)).collect();
    let mut by_time: BTreeMap<u64, Snapshot> = chosen
        .iter()
        .map(|&t| {
            let s = Snapshot {
                requested: t,
                t,
                x: Vec::new(),
                y: Vec::new(),
                vort: Vec::new(),
            };
            (t.to_bits(), s)
        })
        .collect();
    Table::open(path, &COLUMNS)?.for_each_batch(|b| {
        for i in 0..b.rows {
            let t = b.number_at(0, i)?;
            if let Some(s) = by_time.get_mut(&t.to_bits()) {
                s.x.push(b.number_at(1, i)?);
                s.y.push(b.number_at(2, i)?);
                s.vort.push(b.number_at(3, i)?);
            }
        }
        Ok(())
    })?;
    let snapshots = times
        .iter()
        .zip(&chosen)
        .map(|(&requested, t)| Snapshot {
            requested,
            ..by_time[&t.to_bits()].clone()
        })
        .collect();
    Ok(Snapshots {
        path: path.to_path_buf(),
        metadata,
        frame_times,
        snapshots,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_frame_time() {
        let t = [0.0, 0.5, 1.0, 1.5];
        assert_eq!(nearest(&t, 0.7), 0.5);
        assert_eq!(nearest(&t, 0.8), 1.0);
        assert_eq!(nearest(&t, -3.0), 0.0);
        assert_eq!(nearest(&t, 9.0), 1.5);
        assert_eq!(nearest(&t, 1.0), 1.0);
    }
}
