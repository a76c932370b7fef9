//! The pipeline: probes in, spectra and statistics out.
//!
//! [`analyse`] is pure (no files written); [`run`] reads the input, calls it
//! and writes the outputs.

use std::path::{Path, PathBuf};

use serde_json::json;

use crate::correlation::{align, pearson};
use crate::error::{Error, Result};
use crate::harmonics::{harmonics, Harmonics};
use crate::output::{sort_spectra, sort_stats, write_outputs, OutputPaths, Quantity, SpectrumRow, StatRow};
use crate::probes_io::{read_probes, Probes, Series, SeriesKey};
use crate::sampling::make_uniform;
use crate::spectrum::{amplitude_spectrum, mean, rms_about_mean, Spectrum, Window};

/// Signals that are categorical and get no spectrum.
pub const SKIPPED_SIGNALS: &[&str] = &["jump_type"];

/// Fewest samples (after spin-up) a series must have.
pub const MIN_SAMPLES: usize = 4;

/// What the caller chooses.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Options {
    /// Samples with `t` below this are left out \[s\]. `None`: the input's
    /// `spin_up` key-value metadata if present, else 0.
    pub spin_up: Option<f64>,
    /// Taper applied before the FFT.
    pub window: Window,
    /// The dominant peak is searched at or below this frequency \[Hz\]
    /// (`None`: up to Nyquist). The spectra are written in full and the
    /// harmonics may lie above it. The paper's spectra span 0-2 Hz; above
    /// that, the bed pressure of a weakly compressible channel is acoustic
    /// noise with no single mode (T4, T6 at 50 Hz: 30-90 Pa per bin from 2
    /// to 25 Hz), whose largest bin would otherwise be `peak_f`.
    pub max_frequency: Option<f64>,
}

/// Where the spin-up that was used came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpinUpSource {
    /// Given by the caller (`--spin-up`).
    Option,
    /// The input file's `spin_up` key-value metadata.
    Metadata,
    /// Neither: 0.
    Default,
}

impl SpinUpSource {
    pub fn describe(self) -> &'static str {
        match self {
            SpinUpSource::Option => "--spin-up",
            SpinUpSource::Metadata => "input metadata spin_up",
            SpinUpSource::Default => "default (no spin_up metadata)",
        }
    }
}

/// Everything computed for one series.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesResult {
    pub key: SeriesKey,
    /// Samples kept after spin-up (before any resampling).
    pub samples: usize,
    /// Time of the first and last sample kept \[s\].
    pub t_range: (f64, f64),
    /// Whether the series was resampled onto a uniform grid.
    pub resampled: bool,
    /// The spectrum (its `n`, `dt` and `df` describe the analysed record).
    pub spectrum: Spectrum,
    /// Dominant peak and harmonics; `None` for a constant series.
    pub harmonics: Option<Harmonics>,
    /// Mean of the analysed (uniform) record.
    pub mean: f64,
    /// RMS of the de-meaned analysed record.
    pub rms: f64,
}

/// Correlations at one station.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrelationResult {
    pub d: Option<f64>,
    /// Number of time stamps shared by `p`, `u` and `v`.
    pub samples: usize,
    pub r_pu: Option<f64>,
    pub r_pv: Option<f64>,
    pub r_uv: Option<f64>,
}

/// Result of [`analyse`].
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub source: PathBuf,
    pub spin_up: f64,
    pub spin_up_source: SpinUpSource,
    pub window: Window,
    /// Upper end of the dominant-peak search \[Hz\] (`None`: Nyquist).
    pub max_frequency: Option<f64>,
    /// Sorted by series key.
    pub series: Vec<SeriesResult>,
    /// Sorted by `d` (null first).
    pub correlations: Vec<CorrelationResult>,
    /// Things the user should know (resampling, dropped rows, undefined
    /// values), one line each, in a deterministic order.
    pub notes: Vec<String>,
}

/// Result of [`run`].
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub analysis: Analysis,
    pub outputs: OutputPaths,
}

/// Reads `input`, analyses it and writes `spectra.parquet` and
/// `stats.parquet` into `out_dir` (all-or-nothing).
pub fn run(input: &Path, out_dir: &Path, options: &Options) -> Result<Report> {
    for name in [crate::output::SPECTRA_FILE, crate::output::STATS_FILE] {
        let out = out_dir.join(name);
        if let (Ok(a), Ok(b)) = (input.canonicalize(), out.canonicalize()) {
            if a == b {
                return Err(Error::InvalidOption(format!(
                    "the output {} is the input probes file; writing it would destroy the probes",
                    out.display()
                )));
            }
        }
    }
    let probes = read_probes(input)?;
    let analysis = analyse(&probes, options)?;
    let outputs = write_outputs(
        out_dir,
        &analysis.spectrum_rows(),
        &analysis.stat_rows(),
        &analysis.metadata(),
    )?;
    Ok(Report { analysis, outputs })
}

/// Computes spectra, peaks, harmonic ratios, mean, rms and the p-u-v
/// correlations of every series in `probes`.
pub fn analyse(probes: &Probes, options: &Options) -> Result<Analysis> {
    let (spin_up, spin_up_source) = match options.spin_up {
        Some(s) if s.is_finite() && s >= 0.0 => (s, SpinUpSource::Option),
        Some(s) => {
            return Err(Error::InvalidOption(format!(
                "--spin-up must be a finite number of seconds >= 0, got {s}"
            )))
        }
        None => match probes.spin_up_from_metadata()? {
            Some(s) => (s, SpinUpSource::Metadata),
            None => (0.0, SpinUpSource::Default),
        },
    };

    if let Some(f) = options.max_frequency {
        if !(f.is_finite() && f > 0.0) {
            return Err(Error::InvalidOption(format!(
                "--max-frequency must be a finite frequency > 0 Hz, got {f}"
            )));
        }
    }

    let mut notes = Vec::new();
    if probes.dropped_values > 0 {
        notes.push(format!(
            "{} row(s) with a null or non-finite `value` were left out",
            probes.dropped_values
        ));
    }

    let analysed: Vec<&Series> = probes
        .series
        .iter()
        .filter(|s| !SKIPPED_SIGNALS.contains(&s.key.signal.as_str()))
        .collect();
    if analysed.is_empty() {
        let reason = if probes.rows == 0 {
            "the table has no rows".to_string()
        } else {
            format!("only {}", SKIPPED_SIGNALS.join(", "))
        };
        return Err(Error::NoSeries {
            path: probes.source.clone(),
            reason,
        });
    }

    let series_error = |key: &SeriesKey, problem: String| Error::Series {
        path: probes.source.clone(),
        series: key.to_string(),
        problem,
    };

    let mut results = Vec::with_capacity(analysed.len());
    for s in &analysed {
        let first = s.t.partition_point(|&t| t < spin_up);
        let (t, v) = (&s.t[first..], &s.value[first..]);
        if t.is_empty() {
            let problem = match s.t.last() {
                Some(last) => {
                    format!("no samples at t >= spin-up {spin_up} s (last sample at t = {last} s)")
                }
                None => "no samples".to_string(),
            };
            return Err(series_error(&s.key, problem));
        }
        if t.len() < MIN_SAMPLES {
            return Err(series_error(
                &s.key,
                format!(
                    "only {} sample(s) at t >= spin-up {spin_up} s, need at least {MIN_SAMPLES}",
                    t.len()
                ),
            ));
        }
        let uniform = make_uniform(t, v);
        if uniform.resampled {
            notes.push(format!(
                "series {}: sampling is not uniform (spacing {} to {} s); resampled linearly onto {} points at the median spacing {} s",
                s.key,
                uniform.spacing_range.0,
                uniform.spacing_range.1,
                uniform.value.len(),
                uniform.dt
            ));
        }
        let spectrum = amplitude_spectrum(&uniform.value, uniform.dt, options.window);
        let h = harmonics(&spectrum, options.max_frequency);
        match &h {
            None if options.max_frequency.is_some_and(|f| f < spectrum.df) => {
                return Err(Error::InvalidOption(format!(
                    "--max-frequency {} Hz lies below the first frequency of series {}'s spectrum, df = {} Hz (a record of {} s)",
                    options.max_frequency.unwrap_or_default(),
                    s.key,
                    spectrum.df,
                    1.0 / spectrum.df
                )))
            }
            None => notes.push(format!(
                "series {}: constant after spin-up; peak_f and the harmonic ratios are NaN",
                s.key
            )),
            Some(h) => {
                let overlaps = h.overlaps_fundamental(&spectrum);
                if overlaps {
                    notes.push(format!(
                        "series {}: peak at {} Hz is only {:.1} cycles in the record (df = {} Hz); the harmonic windows that reach into the main peak give NaN ratios",
                        s.key,
                        h.fundamental.frequency,
                        h.fundamental.frequency / spectrum.df,
                        spectrum.df
                    ));
                }
                if !overlaps && (h.second.is_none() || h.third.is_none()) {
                    notes.push(format!(
                        "series {}: 2 or 3 x peak_f ({} Hz) lies above the Nyquist frequency {} Hz; that ratio is NaN",
                        s.key,
                        h.fundamental.frequency,
                        0.5 / spectrum.dt
                    ));
                }
            }
        }
        results.push(SeriesResult {
            key: s.key.clone(),
            samples: t.len(),
            t_range: (t[0], t[t.len() - 1]),
            resampled: uniform.resampled,
            mean: mean(&uniform.value),
            rms: rms_about_mean(&uniform.value),
            spectrum,
            harmonics: h,
        });
    }

    let correlations = correlations(probes, spin_up, &mut notes);

    Ok(Analysis {
        source: probes.source.clone(),
        spin_up,
        spin_up_source,
        window: options.window,
        max_frequency: options.max_frequency,
        series: results,
        correlations,
        notes,
    })
}

/// p-u-v correlations at every `d` that has all three.
fn correlations(probes: &Probes, spin_up: f64, notes: &mut Vec<String>) -> Vec<CorrelationResult> {
    let after = |s: &Series| {
        let first = s.t.partition_point(|&t| t < spin_up);
        (s.t[first..].to_vec(), s.value[first..].to_vec())
    };
    let mut out = Vec::new();
    for p in probes.series.iter().filter(|s| s.key.signal == "p") {
        let d = p.key.d;
        let (Some(u), Some(v)) = (probes.get("u", d), probes.get("v", d)) else {
            continue;
        };
        let (pt, pv) = after(p);
        let (ut, uv) = after(u);
        let (vt, vv) = after(v);
        let (times, values) = align(&[(&pt, &pv), (&ut, &uv), (&vt, &vv)]);
        let r = |a: usize, b: usize| pearson(&values[a], &values[b]);
        let result = CorrelationResult {
            d,
            samples: times.len(),
            r_pu: r(0, 1),
            r_pv: r(0, 2),
            r_uv: r(1, 2),
        };
        let station = match d {
            Some(d) => format!("d = {d} m"),
            None => "no d".to_string(),
        };
        if times.len() < 3 {
            notes.push(format!(
                "correlation at {station}: p, u and v share only {} time stamp(s) after spin-up; r is NaN",
                times.len()
            ));
        } else if result.r_pu.is_none() || result.r_pv.is_none() || result.r_uv.is_none() {
            notes.push(format!(
                "correlation at {station}: a constant series makes some r undefined (NaN)"
            ));
        }
        out.push(result);
    }
    out
}

impl Analysis {
    /// Rows of `spectra.parquet`, sorted.
    pub fn spectrum_rows(&self) -> Vec<SpectrumRow> {
        let mut rows: Vec<SpectrumRow> = self
            .series
            .iter()
            .flat_map(|s| {
                s.spectrum
                    .amplitude
                    .iter()
                    .enumerate()
                    .map(|(k, &amplitude)| SpectrumRow {
                        signal: s.key.signal.clone(),
                        d: s.key.d,
                        f: s.spectrum.frequency(k),
                        amplitude,
                    })
            })
            .collect();
        sort_spectra(&mut rows);
        rows
    }

    /// Rows of `stats.parquet`, sorted.
    pub fn stat_rows(&self) -> Vec<StatRow> {
        let mut rows = Vec::new();
        for s in &self.series {
            let mut push = |quantity, value| {
                rows.push(StatRow {
                    quantity,
                    signal: s.key.signal.clone(),
                    d: s.key.d,
                    value,
                })
            };
            let (peak_f, a1, r2, r3) = match &s.harmonics {
                Some(h) => (h.fundamental.frequency, h.fundamental.amplitude, h.ratio2(), h.ratio3()),
                None => (f64::NAN, 0.0, f64::NAN, f64::NAN),
            };
            push(Quantity::PeakF, peak_f);
            push(Quantity::A1, a1);
            push(Quantity::A2OverA1, r2);
            push(Quantity::A3OverA1, r3);
            push(Quantity::Mean, s.mean);
            push(Quantity::Rms, s.rms);
        }
        for c in &self.correlations {
            for (quantity, pair, r) in [
                (Quantity::Rpu, "p,u", c.r_pu),
                (Quantity::Rpv, "p,v", c.r_pv),
                (Quantity::Ruv, "u,v", c.r_uv),
            ] {
                rows.push(StatRow {
                    quantity,
                    signal: pair.to_string(),
                    d: c.d,
                    value: r.unwrap_or(f64::NAN),
                });
            }
        }
        sort_stats(&mut rows);
        rows
    }

    /// The resolution shared by all series, if they share one.
    pub fn common_df(&self) -> Option<f64> {
        let first = self.series.first()?.spectrum.df;
        self.series
            .iter()
            .all(|s| (s.spectrum.df - first).abs() <= 1e-9 * first)
            .then_some(first)
    }

    /// Key-value metadata written into both outputs.
    pub fn metadata(&self) -> Vec<(String, String)> {
        let series: Vec<_> = self
            .series
            .iter()
            .map(|s| {
                json!({
                    "signal": s.key.signal,
                    "d": s.key.d,
                    "samples": s.samples,
                    "t_start": s.t_range.0,
                    "t_end": s.t_range.1,
                    "resampled": s.resampled,
                    "n": s.spectrum.n,
                    "dt": s.spectrum.dt,
                    "duration": s.spectrum.n as f64 * s.spectrum.dt,
                    "df": s.spectrum.df,
                })
            })
            .collect();
        let df = match self.common_df() {
            Some(df) => df.to_string(),
            None => "varies by series, see `series`".to_string(),
        };
        let correction = match self.window {
            Window::Hann => "amplitude = 2|X_k|/sum(w) (|X_k|/sum(w) at DC and Nyquist); sum(w)/N = 0.5 is the Hann coherent gain, so a sine of amplitude A on a bin reads A",
            Window::Rectangular => "amplitude = 2|X_k|/N (|X_k|/N at DC and Nyquist), so a sine of amplitude A on a bin reads A",
        };
        [
            ("generator", format!("jump-spectra {}", env!("CARGO_PKG_VERSION"))),
            ("source", self.source.display().to_string()),
            ("spin_up", self.spin_up.to_string()),
            ("spin_up_source", self.spin_up_source.describe().to_string()),
            ("window", self.window.name().to_string()),
            (
                "peak_search_max_hz",
                self.max_frequency.map_or_else(|| "nyquist".to_string(), |f| f.to_string()),
            ),
            ("amplitude_correction", correction.to_string()),
            ("df", df),
            (
                "peak_refinement",
                "parabola through ln(amplitude) of the peak bin and its neighbours (Gaussian interpolation); A1, A2, A3 divided by the window response at the interpolated offset (scalloping correction); A2, A3 searched within +-1.5 bins of 2 and 3 peak_f".to_string(),
            ),
            (
                "correlation",
                "Pearson r of p, u, v on the time stamps all three share after spin-up; signal holds the pair, e.g. \"p,u\"".to_string(),
            ),
            (
                "units",
                "d [m]; f, peak_f [Hz]; amplitude, A1, mean, rms [signal units]; A2/A1, A3/A1, r [-]".to_string(),
            ),
            ("series", serde_json::Value::Array(series).to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::{SPECTRA_FILE, STATS_FILE};
    use crate::test_support::{read_spectra, read_stats, write_probes, Row};
    use std::f64::consts::PI;

    /// Pressure, velocities and elevations at two stations, 20 Hz for 60 s
    /// plus 5 s of spin-up with a large transient that must be left out.
    fn lab_rows() -> Vec<Row> {
        let mut rows = Vec::new();
        for i in 0..1300 {
            let t = f64::from(i) / 20.0;
            let spin = if t < 5.0 { 100.0 } else { 0.0 };
            let w = (2.0 * PI * 0.25 * t).sin();
            let w2 = (2.0 * PI * 0.5 * t + 0.3).sin();
            let w3 = (2.0 * PI * 0.75 * t + 1.1).sin();
            rows.push(Row::new("eta_up", None, t, 0.2 + 0.01 * w + 0.002 * w2 + spin));
            rows.push(Row::new("jump_type", None, t, 1.0));
            for d in [0.07, 0.2] {
                let noise = (t * 37.0 + d).sin() * (t * 11.0).cos();
                rows.push(Row::new("p", Some(d), t, 1000.0 + 50.0 * w + 5.0 * w3 + spin));
                rows.push(Row::new("u", Some(d), t, 0.5 - 0.1 * w + 0.001 * noise));
                rows.push(Row::new("v", Some(d), t, 0.02 * w + 0.02 * noise));
            }
        }
        rows
    }

    #[test]
    fn round_trip_through_files() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("probes.parquet");
        write_probes(&input, &lab_rows(), &[("spin_up", "5")]);
        let out = dir.path().join("out");
        let report = run(&input, &out, &Options::default()).unwrap();
        assert_eq!(report.analysis.spin_up, 5.0);
        assert_eq!(report.analysis.spin_up_source, SpinUpSource::Metadata);
        assert!(report.analysis.notes.is_empty(), "{:?}", report.analysis.notes);

        // Spectra: 3 p/u/v x 2 stations + eta_up, 60 s at 20 Hz -> 601 bins each.
        let spectra = read_spectra(&out.join(SPECTRA_FILE));
        assert_eq!(spectra.rows.len(), 7 * 601);
        assert_eq!(spectra.rows[0].0, "eta_up");
        assert_eq!(spectra.rows[0].1, None);
        assert!((spectra.rows[1].2 - 1.0 / 60.0).abs() < 1e-15);
        assert!(spectra.rows.iter().all(|r| r.0 != "jump_type"));
        let eta_peak = spectra
            .rows
            .iter()
            .filter(|r| r.0 == "eta_up")
            .max_by(|a, b| a.3.total_cmp(&b.3))
            .unwrap();
        assert!((eta_peak.2 - 0.25).abs() < 1e-12 && (eta_peak.3 - 0.01).abs() < 1e-9);
        assert_eq!(spectra.metadata["window"], "hann");
        assert_eq!(spectra.metadata["spin_up"], "5");
        let df: f64 = spectra.metadata["df"].parse().unwrap();
        assert!((df - 1.0 / 60.0).abs() < 1e-15, "{df}");
        assert!(spectra.metadata["series"].contains("\"resampled\":false"));
        assert!(spectra.metadata["source"].ends_with("probes.parquet"));

        let stats = read_stats(&out.join(STATS_FILE));
        let get = |q: &str, s: &str, d: Option<f64>| -> f64 {
            stats
                .rows
                .iter()
                .find(|r| r.0 == q && r.1 == s && r.2 == d)
                .unwrap_or_else(|| panic!("no row {q} {s} {d:?}"))
                .3
        };
        assert!((get("peak_f", "eta_up", None) - 0.25).abs() < 1e-9);
        assert!((get("A1", "eta_up", None) - 0.01).abs() < 1e-9);
        assert!((get("A2/A1", "eta_up", None) - 0.2).abs() < 1e-6);
        assert!((get("mean", "eta_up", None) - 0.2).abs() < 1e-9);
        assert!((get("rms", "eta_up", None) - (0.01f64.powi(2) / 2.0 + 0.002f64.powi(2) / 2.0).sqrt()).abs() < 1e-9);
        assert!((get("A3/A1", "p", Some(0.07)) - 0.1).abs() < 1e-6);
        assert!(get("r(p,u)", "p,u", Some(0.07)) < -0.99);
        assert!(get("r(p,v)", "p,v", Some(0.2)) > 0.5);
        assert!(get("r(u,v)", "u,v", Some(0.2)) < -0.5);
        // 7 series x 6 quantities + 2 stations x 3 r.
        assert_eq!(stats.rows.len(), 7 * 6 + 2 * 3);
        let order: Vec<(&str, Option<f64>)> = stats.rows.iter().map(|r| (r.1.as_str(), r.2)).collect();
        let mut sorted = order.clone();
        sorted.sort_by(|a, b| a.0.cmp(b.0).then(crate::probes_io::cmp_opt_f64(a.1, b.1)));
        assert_eq!(order, sorted);
        assert_eq!(stats.rows[0].0, "peak_f");
        assert_eq!(stats.rows[5].0, "rms");

        let names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn option_spin_up_overrides_metadata_and_empty_series_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("probes.parquet");
        write_probes(&input, &lab_rows(), &[("spin_up", "5")]);
        let probes = read_probes(&input).unwrap();
        let options = Options {
            spin_up: Some(1000.0),
            window: Window::Hann,
            max_frequency: None,
        };
        let msg = analyse(&probes, &options).unwrap_err().to_string();
        assert!(
            msg.contains("probes.parquet") && msg.contains("no samples at t >= spin-up 1000 s"),
            "{msg}"
        );

        let options = Options {
            spin_up: Some(-1.0),
            window: Window::Hann,
            max_frequency: None,
        };
        assert!(matches!(analyse(&probes, &options), Err(Error::InvalidOption(_))));

        let options = Options {
            spin_up: Some(0.0),
            window: Window::Rectangular,
            max_frequency: None,
        };
        let a = analyse(&probes, &options).unwrap();
        assert_eq!(a.spin_up_source, SpinUpSource::Option);
        // 65 s of record now, transient included.
        assert_eq!(a.series[0].spectrum.n, 1300);
    }

    #[test]
    fn unknown_signals_and_irregular_sampling() {
        // A hand-written series with jittered times: resampled, and noted.
        let rows: Vec<Row> = (0..400)
            .map(|i| {
                let t = i as f64 * 0.1 + if i % 3 == 1 { 0.02 } else { 0.0 };
                Row::new("gauge_7", Some(1.5), t, (2.0 * PI * 0.5 * t).sin())
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("lab.parquet");
        write_probes(&input, &rows, &[]);
        let a = analyse(&read_probes(&input).unwrap(), &Options::default()).unwrap();
        assert_eq!(a.spin_up_source, SpinUpSource::Default);
        assert_eq!(a.notes.len(), 1);
        assert!(
            a.notes[0].contains("gauge_7") && a.notes[0].contains("resampled"),
            "{:?}",
            a.notes
        );
        let h = a.series[0].harmonics.unwrap();
        assert!((h.fundamental.frequency - 0.5).abs() < a.series[0].spectrum.df);
        assert!(a.correlations.is_empty());
    }

    #[test]
    fn only_jump_type_is_refused() {
        let rows: Vec<Row> = (0..10).map(|i| Row::new("jump_type", None, i as f64, 0.0)).collect();
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("probes.parquet");
        write_probes(&input, &rows, &[]);
        let msg = analyse(&read_probes(&input).unwrap(), &Options::default())
            .unwrap_err()
            .to_string();
        assert!(msg.contains("no series to analyse"), "{msg}");
        write_probes(&input, &[], &[]);
        let msg = analyse(&read_probes(&input).unwrap(), &Options::default())
            .unwrap_err()
            .to_string();
        assert!(msg.contains("no rows"), "{msg}");
    }

    #[test]
    fn constant_series_gives_nan_peak_and_note() {
        let rows: Vec<Row> = (0..32).map(|i| Row::new("toe_x", None, i as f64, 3.0)).collect();
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("probes.parquet");
        write_probes(&input, &rows, &[]);
        let a = analyse(&read_probes(&input).unwrap(), &Options::default()).unwrap();
        let stats = a.stat_rows();
        assert!(stats[0].value.is_nan());
        assert_eq!(stats[1].value, 0.0);
        assert_eq!(stats[4].value, 3.0);
        assert!(a.notes[0].contains("constant"));
    }
}
