//! `probes.parquet` (jump-probe): `signal` utf8, `d` f64 nullable \[m\],
//! `t` f64 \[s\], `value` f64 \[SI\], grouped into one series per
//! `(signal, d)`, each sorted by time.
//!
//! A null `value` is a gap and is skipped; a null `signal` or `t` is refused.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::table::{cmp_station, same_station, Kind, Table};

/// Metadata key holding the jump type of the whole run (jump-probe).
pub const RUN_LABEL_KEY: &str = "run_label";

/// One probe series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub signal: String,
    /// Distance downstream of the time-averaged toe \[m\]; `None` where it
    /// does not apply.
    pub d: Option<f64>,
    /// Sample times \[s\], ascending.
    pub t: Vec<f64>,
    /// Values [signal units], same length as `t`.
    pub value: Vec<f64>,
}

/// A probes file.
#[derive(Debug, Clone)]
pub struct Probes {
    pub path: PathBuf,
    pub metadata: BTreeMap<String, String>,
    /// Sorted by signal, then `d` (null first).
    pub series: Vec<Series>,
}

impl Probes {
    /// The series of `signal` at station `d`, if present.
    pub fn get(&self, signal: &str, d: Option<f64>) -> Option<&Series> {
        self.series.iter().find(|s| s.signal == signal && same_station(s.d, d))
    }

    /// Every series of `signal`, by ascending `d`.
    pub fn of_signal<'a>(&'a self, signal: &'a str) -> impl Iterator<Item = &'a Series> + 'a {
        self.series.iter().filter(move |s| s.signal == signal)
    }

    /// The run's jump type as recorded by jump-probe.
    pub fn run_label(&self) -> Option<&str> {
        self.metadata.get(RUN_LABEL_KEY).map(|s| s.trim())
    }
}

/// The contract columns of a probes file.
const COLUMNS: [(&str, Kind); 4] = [
    ("signal", Kind::Text),
    ("d", Kind::Number),
    ("t", Kind::Number),
    ("value", Kind::Number),
];

/// The key-value metadata of a probes file, its schema checked; no data is read.
pub fn read_probes_metadata(path: &Path) -> Result<BTreeMap<String, String>> {
    Ok(Table::open(path, &COLUMNS)?.metadata().clone())
}

/// Reads a probes file; only its four contract columns are read.
pub fn read_probes(path: &Path) -> Result<Probes> {
    let table = Table::open(path, &COLUMNS)?;
    let metadata = table.metadata().clone();
    let mut groups: BTreeMap<(String, Option<u64>), Series> = BTreeMap::new();
    table.for_each_batch(|b| {
        for i in 0..b.rows {
            let signal = b.text_at(0, i)?;
            let d = b.optional_at(1, i).map(|d| d + 0.0);
            let t = b.number_at(2, i)?;
            let Some(value) = b.optional_at(3, i) else {
                continue;
            };
            let key = (signal.to_string(), d.map(f64::to_bits));
            let s = groups.entry(key).or_insert_with(|| Series {
                signal: signal.to_string(),
                d,
                t: Vec::new(),
                value: Vec::new(),
            });
            s.t.push(t);
            s.value.push(value);
        }
        Ok(())
    })?;
    let mut series: Vec<Series> = groups.into_values().map(sorted_by_time).collect();
    series.sort_by(|a, b| a.signal.cmp(&b.signal).then_with(|| cmp_station(a.d, b.d)));
    Ok(Probes {
        path: path.to_path_buf(),
        metadata,
        series,
    })
}

fn sorted_by_time(mut s: Series) -> Series {
    if s.t.windows(2).any(|w| w[1] < w[0]) {
        let mut pairs: Vec<(f64, f64)> = s.t.iter().copied().zip(s.value.iter().copied()).collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        (s.t, s.value) = pairs.into_iter().unzip();
    }
    s
}
