//! Time series of one run's probes (Figs 16, 18 pressure; 20-23 velocity),
//! plus the surface elevation up- and downstream, the toe position and the
//! jump type over time.
//!
//! Files written into the output folder, each only when its signals exist:
//! `pressure.svg`, `velocity_u.svg`, `velocity_v.svg` (one panel per
//! station), `elevation.svg` (`eta_up` and `eta_down`), `toe.svg`,
//! `jump_type.svg`, `drop.svg` (the roller's `circulation` beside the drop
//! and the `face_load` of its face, against the B-jump limit's k = 1 and,
//! when the title names a test, the k its momentum balance needs).

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::paper::{frame_jump_type, test_named, JumpType};
use crate::probes::{Probes, Series};
use crate::regime::face_load_needed;
use crate::stations::{select_stations, station_caption};
use crate::svg::{line_panel, padded_range, render, titled, write_svg, Area, Axes, DrawResult, Line, COLOURS};

/// Figure width and the height of one panel [px].
const WIDTH: u32 = 960;
const PANEL_HEIGHT: u32 = 230;
const TITLE_HEIGHT: u32 = 40;

fn points(s: &Series) -> Vec<(f64, f64)> {
    s.t.iter().copied().zip(s.value.iter().copied()).collect()
}

/// One panel per station of a per-station signal.
pub fn station_series_svg(title: &str, y_desc: &str, series: &[&Series]) -> Result<String> {
    let panels: Vec<(Option<String>, &Series)> = series.iter().map(|s| (s.d.map(station_caption), *s)).collect();
    panels_svg(title, y_desc, &panels)
}

/// One panel per series, stacked on a common time axis, each captioned.
pub fn panels_svg(title: &str, y_desc: &str, panels: &[(Option<String>, &Series)]) -> Result<String> {
    let n = panels.len().max(1) as u32;
    let t_range = padded_range(panels.iter().flat_map(|(_, s)| s.t.iter().copied()), 0.0..1.0);
    render(title, (WIDTH, TITLE_HEIGHT + n * PANEL_HEIGHT), |area| {
        for (panel, (caption, s)) in area.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
            let pts = points(s);
            let axes = Axes {
                caption: caption.clone(),
                x_desc: "time t [s]",
                y_desc,
                x: t_range.clone(),
                y: padded_range(s.value.iter().copied(), 0.0..1.0),
            };
            let line = Line {
                label: s.signal.clone(),
                points: &pts,
                colour: COLOURS[0],
            };
            line_panel(panel, &axes, &[line])?;
        }
        Ok(())
    })
}

/// The per-frame jump type as a step line against time.
pub fn jump_type_svg(title: &str, series: &Series) -> Result<String> {
    let mut steps = Vec::with_capacity(2 * series.t.len());
    for (k, (&t, &c)) in series.t.iter().zip(&series.value).enumerate() {
        if k > 0 {
            steps.push((t, series.value[k - 1]));
        }
        steps.push((t, c));
    }
    let t_range = padded_range(series.t.iter().copied(), 0.0..1.0);
    render(title, (WIDTH, TITLE_HEIGHT + PANEL_HEIGHT + 40), |area| {
        draw_steps(area, t_range, &steps)
    })
}

fn draw_steps(area: &Area, t_range: std::ops::Range<f64>, steps: &[(f64, f64)]) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(90)
        .build_cartesian_2d(t_range, -0.5..2.5)?;
    chart
        .configure_mesh()
        .x_desc("time t [s]")
        .x_label_formatter(&|v| crate::svg::short_number(*v))
        .y_desc("jump type")
        .y_labels(3)
        .y_label_formatter(&|v: &f64| {
            let near = (v - v.round()).abs() < 1e-6;
            match frame_jump_type(*v) {
                Some(kind) if near => kind.name().to_string(),
                _ => String::new(),
            }
        })
        .draw()?;
    chart.draw_series(LineSeries::new(steps.iter().copied(), COLOURS[0].stroke_width(2)))?;
    Ok(())
}

/// The face load of the B-jump limit (jump-probe's `face_load` unit).
pub const B_LIMIT_FACE_LOAD: f64 = 1.0;

/// Reference lines of [`drop_svg`], known when the figure's title names a
/// test of Table 1.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DropReferences {
    /// The face load the test's momentum balance needs.
    pub needed_k: Option<f64>,
    /// The circulation beyond which the roller's sense decides the jump
    /// type (jump-probe's threshold times v1 y1) \[m^2/s\].
    pub circulation_threshold: Option<f64>,
}

/// The references of the test `name` names (T1 for its variants), with the
/// circulation threshold of the probes file's `method` metadata.
pub fn drop_references(probes: &Probes, name: Option<&str>) -> DropReferences {
    let Some(test) = name.and_then(test_named) else {
        return DropReferences::default();
    };
    let threshold = probes
        .metadata
        .get("method")
        .and_then(|m| serde_json::from_str::<serde_json::Value>(m).ok())
        .and_then(|m| m.get("circulation_threshold").and_then(serde_json::Value::as_f64));
    DropReferences {
        needed_k: Some(face_load_needed(
            test.froude(),
            test.relative_drop(),
            test.tailwater_ratio(),
        )),
        circulation_threshold: threshold.map(|g| g * test.v1 * test.y1),
    }
}

/// The roller beside the drop and its face's load, one panel each (either
/// may be absent), on a common time axis; the load panel carries the B-jump
/// limit's k = 1 and the test's needed k, the circulation panel the
/// thresholds of the jump type, where `refs` has them.
pub fn drop_svg(
    title: &str,
    circulation: Option<&Series>,
    face_load: Option<&Series>,
    refs: &DropReferences,
) -> Result<String> {
    let panels: Vec<&Series> = [circulation, face_load].into_iter().flatten().collect();
    let n = panels.len().max(1) as u32;
    let t_range = padded_range(panels.iter().flat_map(|s| s.t.iter().copied()), 0.0..1.0);
    let level = |v: f64| [(t_range.start, v), (t_range.end, v)];
    let limit = level(B_LIMIT_FACE_LOAD);
    let needed = refs.needed_k.map(level);
    let thresholds = refs.circulation_threshold.map(|g| (level(g), level(-g)));
    render(title, (WIDTH, TITLE_HEIGHT + n * PANEL_HEIGHT), |area| {
        for (panel, s) in area.split_evenly((panels.len().max(1), 1)).iter().zip(&panels) {
            let pts = points(s);
            let is_load = s.signal == "face_load";
            let (caption, y_desc) = if is_load {
                (
                    "load of the drop's face, in units of the B-jump limit's (face_load)",
                    "face load k [-]",
                )
            } else {
                (
                    "roller beside the drop: summed vorticity, < 0 clockwise (circulation)",
                    "circulation [m^2/s]",
                )
            };
            let mut lines = vec![Line {
                label: s.signal.clone(),
                points: &pts,
                colour: COLOURS[0],
            }];
            // Zero in range: the sign of the circulation is the roller's sense.
            let mut y_values: Vec<f64> = s.value.iter().copied().chain([0.0]).collect();
            if is_load {
                lines.push(Line {
                    label: "B-jump limit, k = 1".to_string(),
                    points: &limit,
                    colour: COLOURS[1],
                });
                y_values.push(B_LIMIT_FACE_LOAD);
                if let (Some(k), Some(points)) = (refs.needed_k, &needed) {
                    lines.push(Line {
                        label: format!("needed by the momentum balance, k = {k:.2}"),
                        points,
                        colour: COLOURS[2],
                    });
                    y_values.push(k);
                }
            } else if let (Some(g), Some((above, below))) = (refs.circulation_threshold, &thresholds) {
                lines.push(Line {
                    label: format!("B-jump above +{g:.3}"),
                    points: above,
                    colour: COLOURS[2],
                });
                lines.push(Line {
                    label: format!("wave jump below -{g:.3}"),
                    points: below,
                    colour: COLOURS[1],
                });
                y_values.extend([g, -g]);
            }
            let axes = Axes {
                caption: Some(caption.to_string()),
                x_desc: "time t [s]",
                y_desc,
                x: t_range.clone(),
                y: padded_range(y_values.into_iter(), 0.0..1.0),
            };
            line_panel(panel, &axes, &lines)?;
        }
        Ok(())
    })
}

/// Draws every series figure of `probes` into `dir`; `prefix` starts each
/// title (the `--title` option), `stations` picks the panels.
pub fn write_series_figures(
    probes: &Probes,
    dir: &Path,
    prefix: Option<&str>,
    stations: Option<&[f64]>,
) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let per_station = [
        (
            "p",
            "pressure.svg",
            "bed pressure p at distance d from the toe (Figs 16, 18)",
            "p [Pa]",
        ),
        (
            "u",
            "velocity_u.svg",
            "horizontal velocity u 0.01 m above the bed (Figs 20, 22)",
            "u [m/s]",
        ),
        (
            "v",
            "velocity_v.svg",
            "vertical velocity v 0.01 m above the bed (Figs 21, 23)",
            "v [m/s]",
        ),
    ];
    for (signal, file, what, y_desc) in per_station {
        let available: Vec<f64> = probes.of_signal(signal).filter_map(|s| s.d).collect();
        if available.is_empty() {
            continue;
        }
        let chosen = select_stations(&probes.path, signal, &available, stations)?;
        let series: Vec<&Series> = chosen.iter().filter_map(|&d| probes.get(signal, Some(d))).collect();
        let svg = station_series_svg(&titled(prefix, what), y_desc, &series)?;
        written.push(write_svg(&dir.join(file), &svg)?);
    }
    let elevation: Vec<(Option<String>, &Series)> = [
        ("eta_up", "upstream of the jump (eta_up)"),
        ("eta_down", "downstream of the jump (eta_down)"),
    ]
    .iter()
    .filter_map(|(signal, caption)| probes.get(signal, None).map(|s| (Some(caption.to_string()), s)))
    .collect();
    if !elevation.is_empty() {
        let title = titled(prefix, "free-surface elevation up- and downstream of the jump");
        let svg = panels_svg(&title, "elevation eta [m]", &elevation)?;
        written.push(write_svg(&dir.join("elevation.svg"), &svg)?);
    }
    if let Some(toe) = probes.get("toe_x", None) {
        let title = titled(prefix, "jump toe position");
        let svg = panels_svg(&title, "toe position x [m]", &[(None, toe)])?;
        written.push(write_svg(&dir.join("toe.svg"), &svg)?);
    }
    if let Some(kind) = probes.get("jump_type", None) {
        let title = titled(
            prefix,
            &format!(
                "jump type per frame (0 {}, 1 {}, 2 {})",
                JumpType::AJump,
                JumpType::WaveJump,
                JumpType::BJump
            ),
        );
        written.push(write_svg(&dir.join("jump_type.svg"), &jump_type_svg(&title, kind)?)?);
    }
    let circulation = probes.get("circulation", None);
    let face_load = probes.get("face_load", None);
    if circulation.is_some() || face_load.is_some() {
        let title = titled(prefix, "the roller beside the drop and the load of its face");
        let refs = drop_references(probes, prefix);
        written.push(write_svg(
            &dir.join("drop.svg"),
            &drop_svg(&title, circulation, face_load, &refs)?,
        )?);
    }
    if written.is_empty() {
        return Err(Error::NoData {
            path: probes.path.clone(),
            what: "no series toe_x, eta_up, eta_down, p, u, v, jump_type, circulation or face_load to draw".to_string(),
        });
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::probes::read_probes;
    use crate::test_support::{probes_rows, write_long, Svg};

    fn fixture(dir: &Path, stations: &[f64], n: usize) -> Probes {
        let path = dir.join("probes.parquet");
        write_long(
            &path,
            &probes_rows(stations, n),
            "t",
            "value",
            &[
                ("run_label", "B-wave"),
                ("method", r#"{"circulation_threshold": 0.25}"#),
            ],
        );
        read_probes(&path).unwrap()
    }

    #[test]
    fn writes_every_figure_with_titles_axes_and_all_samples() {
        let dir = tempfile::tempdir().unwrap();
        let probes = fixture(dir.path(), &[0.07, 0.10, 0.20, 0.50, 1.00], 40);
        let out = dir.path().join("fig");
        let written = write_series_figures(&probes, &out, Some("T1"), None).unwrap();
        let names: Vec<String> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "pressure.svg",
                "velocity_u.svg",
                "velocity_v.svg",
                "elevation.svg",
                "toe.svg",
                "jump_type.svg",
                "drop.svg"
            ]
        );

        let p = Svg::read(&out.join("pressure.svg"));
        p.assert_title("T1: bed pressure p at distance d from the toe (Figs 16, 18)");
        p.assert_text("time t [s]");
        p.assert_text("p [Pa]");
        // The paper's four stations, 0.5 m left out; 40 samples each.
        for caption in ["d = 7 cm", "d = 10 cm", "d = 20 cm", "d = 100 cm"] {
            p.assert_text(caption);
        }
        assert!(!p.texts().iter().any(|t| t == "d = 50 cm"));
        assert_eq!(p.polylines().iter().filter(|&&n| n == 40).count(), 4);

        let e = Svg::read(&out.join("elevation.svg"));
        e.assert_text("elevation eta [m]");
        e.assert_text("upstream of the jump (eta_up)");
        e.assert_text("downstream of the jump (eta_down)");
        assert_eq!(e.polylines().iter().filter(|&&n| n == 40).count(), 2);

        let j = Svg::read(&out.join("jump_type.svg"));
        j.assert_text("B-jump");
        j.assert_text("wave jump");
        // A step line has two points per sample but the first.
        assert_eq!(j.polylines().iter().filter(|&&n| n == 79).count(), 1);

        let d = Svg::read(&out.join("drop.svg"));
        d.assert_title("T1: the roller beside the drop and the load of its face");
        d.assert_text("circulation [m^2/s]");
        d.assert_text("face load k [-]");
        d.assert_text("B-jump limit, k = 1");
        // The title names T1: its needed load, and the type thresholds of
        // the probes file's method, 0.25 v1 y1 = 0.0169 m^2/s.
        d.assert_text("needed by the momentum balance, k = 1.67");
        d.assert_text("B-jump above +0.017");
        d.assert_text("wave jump below -0.017");
        // Both series with every sample (the limit is a two-point line).
        assert_eq!(d.polylines().iter().filter(|&&n| n == 40).count(), 2);
        assert!(!out.join(".pressure.svg.partial").exists());
    }

    #[test]
    fn requested_stations_must_exist() {
        let dir = tempfile::tempdir().unwrap();
        let probes = fixture(dir.path(), &[0.07, 0.5], 5);
        let out = dir.path().join("fig");
        let svg = write_series_figures(&probes, &out, None, Some(&[0.5])).unwrap();
        assert_eq!(svg.len(), 7);
        let p = Svg::read(&out.join("pressure.svg"));
        p.assert_title("bed pressure p at distance d from the toe (Figs 16, 18)");
        p.assert_text("d = 50 cm");
        assert_eq!(p.polylines().iter().filter(|&&n| n == 5).count(), 1);
        let err = write_series_figures(&probes, &out, None, Some(&[0.3])).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!(
                "{}: no `p` at d = 0.3 m (stations: 0.07, 0.5)",
                dir.path().join("probes.parquet").display()
            )
        );
    }
}
