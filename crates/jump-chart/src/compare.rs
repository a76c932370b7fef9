//! Spectra of several runs overlaid: one signal at one station, one line
//! per run (Fig. 9: T1a mixing length against T1b k-epsilon at 26 cm;
//! the resolution study T1-dx015 / T1 / T1-dx005).

use std::path::PathBuf;

use plotters::prelude::*;

use crate::analysis_tables::{read_spectra, Spectrum};
use crate::error::{Error, Result};
use crate::spectra::{amplitude_top, F_MAX};
use crate::svg::{line_panel, render, Axes, Line, COLOURS};
use crate::table::station_name;

/// The amplitude axis description of a signal, with its unit.
pub fn amplitude_desc(signal: &str) -> String {
    let unit = match signal {
        "p" => "Pa",
        "u" | "v" => "m/s",
        "eta_up" | "eta_down" | "toe_x" => "m",
        _ => "signal units",
    };
    format!("amplitude of {signal} [{unit}]")
}

/// Reads the spectrum of `signal` at `d` from each `(label, file)`; a file
/// without it is an error naming the file, the series and what it has.
pub fn load_runs(runs: &[(String, PathBuf)], signal: &str, d: Option<f64>) -> Result<Vec<(String, Spectrum)>> {
    runs.iter()
        .map(|(label, path)| {
            let spectra = read_spectra(path)?;
            let found = spectra.get(signal, d).cloned().ok_or_else(|| {
                let has: Vec<String> = spectra.of_signal(signal).map(|s| station_name(s.d)).collect();
                let what = if has.is_empty() {
                    let mut signals: Vec<&str> = spectra.spectra.iter().map(|s| s.signal.as_str()).collect();
                    signals.sort_unstable();
                    signals.dedup();
                    format!("no spectrum of `{signal}` (the file has: {})", signals.join(", "))
                } else if d.is_none() {
                    format!(
                        "`{signal}` has a spectrum per station ({}): choose one with --d",
                        has.join(", ")
                    )
                } else {
                    format!(
                        "no spectrum of `{signal}` at {} (`{signal}` has: {})",
                        station_name(d),
                        has.join(", ")
                    )
                };
                Error::NoData {
                    path: path.clone(),
                    what,
                }
            })?;
            Ok((label.clone(), found))
        })
        .collect()
}

/// The overlay of `runs` as SVG text, 0-2 Hz.
pub fn compare_svg(title: &str, signal: &str, runs: &[(String, Spectrum)]) -> Result<String> {
    let points: Vec<Vec<(f64, f64)>> = runs
        .iter()
        .map(|(_, s)| {
            s.f.iter()
                .copied()
                .zip(s.amplitude.iter().copied())
                .filter(|(f, _)| *f <= F_MAX)
                .collect()
        })
        .collect();
    let lines: Vec<Line> = runs
        .iter()
        .zip(&points)
        .enumerate()
        .map(|(k, ((label, _), pts))| Line {
            label: label.clone(),
            points: pts,
            colour: COLOURS[k % COLOURS.len()],
        })
        .collect();
    let y_desc = amplitude_desc(signal);
    let axes = Axes {
        caption: None,
        x_desc: "frequency f [Hz]",
        y_desc: &y_desc,
        x: 0.0..F_MAX,
        y: 0.0..amplitude_top(points.iter().flatten().map(|p| p.1)),
    };
    render(title, (960, 560), |area| line_panel(area, &axes, &lines))
}

/// Default title: `amplitude spectra of p at d = 26 cm: T1a, T1b`.
pub fn default_title(signal: &str, d: Option<f64>, labels: &[&str]) -> String {
    let at = d.map_or_else(String::new, |d| format!(" at {}", crate::stations::station_caption(d)));
    format!("amplitude spectra of {signal}{at}: {}", labels.join(", "))
}

/// Colour of the `k`-th run (for tests and legends).
pub fn run_colour(k: usize) -> RGBColor {
    COLOURS[k % COLOURS.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{write_long, Svg};

    #[test]
    fn overlays_one_line_per_run_with_a_legend() {
        let dir = tempfile::tempdir().unwrap();
        let mut runs = Vec::new();
        for (k, label) in ["T1a", "T1b"].iter().enumerate() {
            let path = dir.path().join(format!("{label}.parquet"));
            let rows: Vec<_> = (0..=60)
                .flat_map(|i| {
                    let f = 0.05 * f64::from(i);
                    [
                        ("p", Some(0.26), f, 10.0 * (k + 1) as f64 / (1.0 + f)),
                        ("p", Some(0.07), f, 1.0),
                    ]
                })
                .collect();
            write_long(&path, &rows, "f", "amplitude", &[]);
            runs.push((label.to_string(), path));
        }
        let loaded = load_runs(&runs, "p", Some(0.26)).unwrap();
        let title = default_title("p", Some(0.26), &["T1a", "T1b"]);
        assert_eq!(title, "amplitude spectra of p at d = 26 cm: T1a, T1b");
        let svg = Svg::parse(compare_svg(&title, "p", &loaded).unwrap());
        svg.assert_title(&title);
        svg.assert_text("frequency f [Hz]");
        svg.assert_text("amplitude of p [Pa]");
        svg.assert_text("T1a");
        svg.assert_text("T1b");
        // 0..=2 Hz at 0.05 Hz: 41 points per run, plus a legend glyph each.
        assert_eq!(svg.polylines_coloured(run_colour(0)), [2, 41]);
        assert_eq!(svg.polylines_coloured(run_colour(1)), [2, 41]);

        let err = load_runs(&runs, "p", Some(0.2)).unwrap_err().to_string();
        assert!(
            err.ends_with("T1a.parquet: no spectrum of `p` at d = 0.2 m (`p` has: d = 0.07 m, d = 0.26 m)"),
            "{err}"
        );
        let err = load_runs(&runs, "p", None).unwrap_err().to_string();
        assert!(
            err.ends_with("T1a.parquet: `p` has a spectrum per station (d = 0.07 m, d = 0.26 m): choose one with --d"),
            "{err}"
        );
        let err = load_runs(&runs, "bogus", None).unwrap_err().to_string();
        assert!(
            err.ends_with("T1a.parquet: no spectrum of `bogus` (the file has: p)"),
            "{err}"
        );
    }
}
