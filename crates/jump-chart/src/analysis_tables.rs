//! `spectra.parquet` and `stats.parquet` (jump-spectra).
//!
//! - spectra: `signal` utf8, `d` f64 nullable \[m\], `f` f64 \[Hz\],
//!   `amplitude` f64 [signal units, single-sided];
//! - stats: `quantity` utf8 (`peak_f`, `A1`, `A2/A1`, `A3/A1`, `r(p,u)`,
//!   `r(p,v)`, `r(u,v)`, `mean`, `rms`), `signal` utf8, `d` f64 nullable,
//!   `value` f64 (NaN where undefined). Correlation rows carry the pair as
//!   signal: `"p,u"`, `"p,v"`, `"u,v"`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::table::{cmp_station, same_station, Kind, Table};

/// One amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    pub signal: String,
    /// Station \[m\], `None` where it does not apply.
    pub d: Option<f64>,
    /// Frequencies \[Hz\], ascending.
    pub f: Vec<f64>,
    /// Single-sided amplitudes [signal units].
    pub amplitude: Vec<f64>,
}

/// A spectra file.
#[derive(Debug, Clone)]
pub struct Spectra {
    pub path: PathBuf,
    /// Sorted by signal, then `d` (null first).
    pub spectra: Vec<Spectrum>,
}

impl Spectra {
    /// The spectrum of `signal` at station `d`.
    pub fn get(&self, signal: &str, d: Option<f64>) -> Option<&Spectrum> {
        self.spectra.iter().find(|s| s.signal == signal && same_station(s.d, d))
    }

    /// Every spectrum of `signal`, by ascending `d`.
    pub fn of_signal<'a>(&'a self, signal: &'a str) -> impl Iterator<Item = &'a Spectrum> + 'a {
        self.spectra.iter().filter(move |s| s.signal == signal)
    }
}

/// Reads a spectra file.
pub fn read_spectra(path: &Path) -> Result<Spectra> {
    let table = Table::open(
        path,
        &[
            ("signal", Kind::Text),
            ("d", Kind::Number),
            ("f", Kind::Number),
            ("amplitude", Kind::Number),
        ],
    )?;
    let mut groups: BTreeMap<(String, Option<u64>), Spectrum> = BTreeMap::new();
    table.for_each_batch(|b| {
        for i in 0..b.rows {
            let signal = b.text_at(0, i)?;
            let d = b.optional_at(1, i).map(|d| d + 0.0);
            let f = b.number_at(2, i)?;
            let amplitude = b.number_at(3, i)?;
            let s = groups
                .entry((signal.to_string(), d.map(f64::to_bits)))
                .or_insert_with(|| Spectrum {
                    signal: signal.to_string(),
                    d,
                    f: Vec::new(),
                    amplitude: Vec::new(),
                });
            s.f.push(f);
            s.amplitude.push(amplitude);
        }
        Ok(())
    })?;
    let mut spectra: Vec<Spectrum> = groups
        .into_values()
        .map(|mut s| {
            let mut pairs: Vec<(f64, f64)> = s.f.iter().copied().zip(s.amplitude.iter().copied()).collect();
            pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
            (s.f, s.amplitude) = pairs.into_iter().unzip();
            s
        })
        .collect();
    spectra.sort_by(|a, b| a.signal.cmp(&b.signal).then_with(|| cmp_station(a.d, b.d)));
    Ok(Spectra {
        path: path.to_path_buf(),
        spectra,
    })
}

/// One row of stats.parquet.
#[derive(Debug, Clone, PartialEq)]
pub struct Stat {
    pub quantity: String,
    pub signal: String,
    pub d: Option<f64>,
    pub value: f64,
}

/// A stats file.
#[derive(Debug, Clone)]
pub struct Stats {
    pub path: PathBuf,
    pub rows: Vec<Stat>,
}

impl Stats {
    /// The value of `quantity` for `signal` at station `d`; `None` when the
    /// row is absent or its value is NaN.
    pub fn get(&self, quantity: &str, signal: &str, d: Option<f64>) -> Option<f64> {
        self.rows
            .iter()
            .find(|r| r.quantity == quantity && r.signal == signal && same_station(r.d, d))
            .map(|r| r.value)
            .filter(|v| v.is_finite())
    }

    /// The correlation `pair` (`"p,u"`, `"p,v"`, `"u,v"`) against `d`,
    /// ascending, NaN values left out.
    pub fn correlation(&self, pair: &str) -> Vec<(f64, f64)> {
        let quantity = format!("r({pair})");
        let mut pts: Vec<(f64, f64)> = self
            .rows
            .iter()
            .filter(|r| r.quantity == quantity && r.value.is_finite())
            .filter_map(|r| r.d.map(|d| (d, r.value)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts
    }
}

/// Reads a stats file.
pub fn read_stats(path: &Path) -> Result<Stats> {
    let table = Table::open(
        path,
        &[
            ("quantity", Kind::Text),
            ("signal", Kind::Text),
            ("d", Kind::Number),
            ("value", Kind::Number),
        ],
    )?;
    let mut rows = Vec::new();
    table.for_each_batch(|b| {
        for i in 0..b.rows {
            rows.push(Stat {
                quantity: b.text_at(0, i)?.to_string(),
                signal: b.text_at(1, i)?.to_string(),
                d: b.optional_at(2, i).map(|d| d + 0.0),
                value: b.optional_at(3, i).unwrap_or(f64::NAN),
            });
        }
        Ok(())
    })?;
    Ok(Stats {
        path: path.to_path_buf(),
        rows,
    })
}
