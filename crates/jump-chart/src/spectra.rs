//! Amplitude spectra of one run (Figs 13-14 surface elevation up- and
//! downstream, 17 and 19 bed pressure at 7, 10, 20 and 100 cm) on a 0-2 Hz
//! axis, each with its dominant peak (`peak_f`, `A1` of stats.parquet)
//! marked, and the correlation coefficients against distance (Figs 24-25).
//!
//! Files written into the output folder, each only when its data exist:
//! `elevation_spectra.svg`, `pressure_spectra.svg`, `correlation.svg`.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::analysis_tables::{Spectra, Spectrum, Stats};
use crate::error::{Error, Result};
use crate::stations::{select_stations, station_caption};
use crate::svg::{
    draw_axes, draw_legend, render, short_number, titled, write_svg, Area, DrawResult, CAPTION_FONT, COLOURS,
};

/// Upper end of the frequency axis \[Hz\] (as in the paper).
pub const F_MAX: f64 = 2.0;
/// Colour of the peak markers.
pub const PEAK_COLOUR: RGBColor = RGBColor(214, 39, 40);
const WIDTH: u32 = 960;
const PANEL_HEIGHT: u32 = 240;
const TITLE_HEIGHT: u32 = 40;

/// One spectrum panel: caption, spectrum, marked peak `(f, A1)`.
pub struct SpectrumPanel<'a> {
    pub caption: String,
    pub spectrum: &'a Spectrum,
    pub peak: Option<(f64, f64)>,
}

/// The part of `s` on the frequency axis (up to the first bin past F_MAX).
fn on_axis(s: &Spectrum) -> Vec<(f64, f64)> {
    let end =
        s.f.iter()
            .position(|&f| f > F_MAX)
            .map_or(s.f.len(), |i| (i + 1).min(s.f.len()));
    s.f[..end]
        .iter()
        .copied()
        .zip(s.amplitude[..end].iter().copied())
        .collect()
}

/// Upper end of an amplitude axis covering `values`.
pub fn amplitude_top(values: impl Iterator<Item = f64>) -> f64 {
    let top = values.filter(|v| v.is_finite()).fold(0.0f64, f64::max);
    if top > 0.0 {
        top * 1.12
    } else {
        1.0
    }
}

/// Stacked spectrum panels, one per series.
pub fn spectrum_panels_svg(title: &str, y_desc: &str, panels: &[SpectrumPanel]) -> Result<String> {
    let n = panels.len().max(1) as u32;
    render(title, (WIDTH, TITLE_HEIGHT + n * PANEL_HEIGHT), |area| {
        for (sub, panel) in area.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
            draw_spectrum(sub, y_desc, panel)?;
        }
        Ok(())
    })
}

fn draw_spectrum(area: &Area, y_desc: &str, panel: &SpectrumPanel) -> DrawResult {
    let pts = on_axis(panel.spectrum);
    let top = amplitude_top(pts.iter().map(|p| p.1).chain(panel.peak.map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.caption, CAPTION_FONT)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..F_MAX, 0.0..top)?;
    draw_axes(&mut chart, "frequency f [Hz]", y_desc)?;
    let colour = COLOURS[0];
    chart
        .draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?
        .label("amplitude spectrum")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
    if let Some((f, a)) = panel.peak.filter(|(f, _)| (0.0..=F_MAX).contains(f)) {
        chart
            .draw_series(std::iter::once(Circle::new((f, a), 5, PEAK_COLOUR.filled())))?
            .label(format!("peak f = {} Hz, A1 = {}", short_number(f), short_number(a)))
            .legend(|(x, y)| Circle::new((x + 9, y), 5, PEAK_COLOUR.filled()));
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(())
}

/// The three correlation pairs, their stats signal and legend label.
pub const PAIRS: [(&str, &str); 3] = [("p,u", "r(p,u)"), ("p,v", "r(p,v)"), ("u,v", "r(u,v)")];

/// Pearson r of the pairs against d (in cm), lines with markers.
pub fn correlation_svg(title: &str, stats: &Stats) -> Result<String> {
    let series: Vec<(&str, Vec<(f64, f64)>)> = PAIRS
        .iter()
        .map(|(pair, label)| {
            let pts = stats
                .correlation(pair)
                .into_iter()
                .map(|(d, r)| (d * 100.0, r))
                .collect();
            (*label, pts)
        })
        .collect();
    let d_max = series
        .iter()
        .flat_map(|(_, p)| p.iter().map(|q| q.0))
        .fold(0.0f64, f64::max);
    let x_max = if d_max > 0.0 { d_max * 1.05 } else { 120.0 };
    render(title, (WIDTH, TITLE_HEIGHT + 2 * PANEL_HEIGHT), |area| {
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(72)
            .build_cartesian_2d(0.0..x_max, -1.05..1.05)?;
        draw_axes(
            &mut chart,
            "distance from the time-averaged toe d [cm]",
            "Pearson correlation coefficient r [-]",
        )?;
        for (k, (label, pts)) in series.iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))?
                .label(*label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    })
}

fn peak(stats: Option<&Stats>, signal: &str, d: Option<f64>) -> Option<(f64, f64)> {
    let stats = stats?;
    Some((stats.get("peak_f", signal, d)?, stats.get("A1", signal, d)?))
}

/// Draws every spectra figure into `dir`; `prefix` starts each title,
/// `stations` picks the pressure panels.
pub fn write_spectra_figures(
    spectra: &Spectra,
    stats: &Stats,
    dir: &Path,
    prefix: Option<&str>,
    stations: Option<&[f64]>,
) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let elevation: Vec<SpectrumPanel> = [
        ("eta_up", "upstream of the jump (eta_up)"),
        ("eta_down", "downstream of the jump (eta_down)"),
    ]
    .iter()
    .filter_map(|(signal, caption)| {
        spectra.get(signal, None).map(|s| SpectrumPanel {
            caption: caption.to_string(),
            spectrum: s,
            peak: peak(Some(stats), signal, None),
        })
    })
    .collect();
    if !elevation.is_empty() {
        let title = titled(prefix, "amplitude spectra of the surface elevation (Figs 13, 14)");
        let svg = spectrum_panels_svg(&title, "amplitude [m]", &elevation)?;
        written.push(write_svg(&dir.join("elevation_spectra.svg"), &svg)?);
    }
    let available: Vec<f64> = spectra.of_signal("p").filter_map(|s| s.d).collect();
    if !available.is_empty() {
        let chosen = select_stations(&spectra.path, "p", &available, stations)?;
        let panels: Vec<SpectrumPanel> = chosen
            .iter()
            .filter_map(|&d| {
                spectra.get("p", Some(d)).map(|s| SpectrumPanel {
                    caption: station_caption(d),
                    spectrum: s,
                    peak: peak(Some(stats), "p", Some(d)),
                })
            })
            .collect();
        let title = titled(prefix, "amplitude spectra of the bed pressure (Figs 17, 19)");
        let svg = spectrum_panels_svg(&title, "amplitude [Pa]", &panels)?;
        written.push(write_svg(&dir.join("pressure_spectra.svg"), &svg)?);
    }
    if PAIRS.iter().any(|(pair, _)| !stats.correlation(pair).is_empty()) {
        let title = titled(
            prefix,
            "correlation of p, u and v against distance from the toe (Figs 24, 25)",
        );
        written.push(write_svg(
            &dir.join("correlation.svg"),
            &correlation_svg(&title, stats)?,
        )?);
    }
    if written.is_empty() {
        return Err(Error::NoData {
            path: spectra.path.clone(),
            what: format!(
                "no spectrum of eta_up, eta_down or p, and {} has no r(p,u), r(p,v) or r(u,v)",
                stats.path.display()
            ),
        });
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis_tables::{read_spectra, read_stats};
    use crate::test_support::{write_long, write_stats, LongRows, Svg};

    /// Spectra with 0.05 Hz bins up to 5 Hz (41 bins on the 0-2 Hz axis).
    fn spectra_rows() -> LongRows {
        let mut rows = Vec::new();
        for k in 0..=100 {
            let f = 0.05 * f64::from(k);
            let bump = (-((f - 0.1) / 0.05).powi(2)).exp();
            rows.push(("eta_up", None, f, 0.01 * bump));
            rows.push(("eta_down", None, f, 0.02 * bump));
            for d in [0.07, 0.10, 0.20, 0.26, 1.00] {
                rows.push(("p", Some(d), f, 40.0 * bump));
            }
        }
        rows
    }

    fn fixture(dir: &Path) -> (Spectra, Stats) {
        let s = dir.join("spectra.parquet");
        write_long(&s, &spectra_rows(), "f", "amplitude", &[]);
        let t = dir.join("stats.parquet");
        write_stats(
            &t,
            &[
                ("peak_f", "eta_up", None, 0.1),
                ("A1", "eta_up", None, 0.01),
                ("peak_f", "p", Some(0.07), 0.1),
                ("A1", "p", Some(0.07), 40.0),
                ("r(p,u)", "p,u", Some(0.07), -0.7),
                ("r(p,u)", "p,u", Some(0.10), -0.6),
                ("r(p,u)", "p,u", Some(0.20), f64::NAN),
                ("r(p,v)", "p,v", Some(0.07), 0.8),
                ("r(p,v)", "p,v", Some(0.10), 0.5),
                ("r(u,v)", "u,v", Some(0.07), -0.8),
                ("mean", "p", Some(0.07), 1500.0),
            ],
        );
        (read_spectra(&s).unwrap(), read_stats(&t).unwrap())
    }

    #[test]
    fn spectra_figures_have_titles_axes_bins_and_peaks() {
        let dir = tempfile::tempdir().unwrap();
        let (spectra, stats) = fixture(dir.path());
        let out = dir.path().join("fig");
        let written = write_spectra_figures(&spectra, &stats, &out, Some("T1"), None).unwrap();
        assert_eq!(written.len(), 3);

        let e = Svg::read(&out.join("elevation_spectra.svg"));
        e.assert_title("T1: amplitude spectra of the surface elevation (Figs 13, 14)");
        e.assert_text("frequency f [Hz]");
        e.assert_text("amplitude [m]");
        e.assert_text("upstream of the jump (eta_up)");
        e.assert_text("peak f = 0.1 Hz, A1 = 0.01");
        // Bins 0..=2 Hz plus the first past it, one line per panel.
        assert_eq!(e.polylines().iter().filter(|&&n| n == 42).count(), 2);
        // One peak marker (eta_up has stats, eta_down none) plus its legend glyph.
        assert_eq!(e.count_coloured(PEAK_COLOUR), 2);

        let p = Svg::read(&out.join("pressure_spectra.svg"));
        p.assert_text("amplitude [Pa]");
        for caption in ["d = 7 cm", "d = 10 cm", "d = 20 cm", "d = 100 cm"] {
            p.assert_text(caption);
        }
        assert!(!p.texts().iter().any(|t| t == "d = 26 cm"));
        assert_eq!(p.polylines().iter().filter(|&&n| n == 42).count(), 4);

        let r = Svg::read(&out.join("correlation.svg"));
        r.assert_text("distance from the time-averaged toe d [cm]");
        r.assert_text("Pearson correlation coefficient r [-]");
        for label in ["r(p,u)", "r(p,v)", "r(u,v)"] {
            r.assert_text(label);
        }
        // Five finite r values (the NaN left out): one marker each; each
        // pair a line through its points and a two-point legend glyph.
        assert_eq!(r.count("circle"), 5);
        assert_eq!(r.polylines_coloured(COLOURS[0]), [2, 2]);
        assert_eq!(r.polylines_coloured(COLOURS[1]), [2, 2]);
        assert_eq!(r.polylines_coloured(COLOURS[2]), [1, 2]);
    }

    #[test]
    fn frequency_axis_ends_at_two_hertz() {
        let dir = tempfile::tempdir().unwrap();
        let (spectra, _) = fixture(dir.path());
        let pts = on_axis(spectra.get("eta_up", None).unwrap());
        assert_eq!(pts.len(), 42);
        assert!(pts[40].0 <= F_MAX && pts[41].0 > F_MAX);
    }
}
