//! Vorticity snapshots (Figs 5-8, 10-12): the particles of one frame as
//! dots coloured by vorticity on a fixed, symmetric, diverging scale
//! (blue clockwise, negative; red anti-clockwise, positive; white zero),
//! with a colour bar, the walls (bed and step) from the geometry, and x, y
//! in metres at equal scale.
//!
//! The scale is the same for every snapshot (`--vort-range`, default
//! +-30 1/s) so that snapshots compare; values beyond it saturate. A
//! particle takes the colour of its cell of the colour bar (64 cells), so
//! the bar reads exactly, and the dots of one cell are one `<path>` of
//! zero-length round-capped strokes: about 12 bytes a particle, against
//! 95 for a `<circle>` (a T4 snapshot: 280 kB -> about 40 kB).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::Result;
use crate::frames::{Snapshot, Snapshots};
use crate::geometry::{parse_geometry, Geometry, GEOMETRY_KEY};
use crate::svg::{hex, render, short_number, titled, write_svg, Area, DrawResult, CAPTION_FONT};

/// Default half-range of the colour scale \[1/s\].
pub const DEFAULT_RANGE: f64 = 30.0;
/// Colour of the walls.
pub const WALL_COLOUR: RGBColor = RGBColor(60, 60, 60);
/// Cells of the colour bar.
pub const COLOUR_BAR_CELLS: usize = 64;

const WIDTH: u32 = 1400;
const COLOUR_BAR_WIDTH: u32 = 150;
const MARGIN: u32 = 10;
const X_LABEL_AREA: u32 = 44;
const Y_LABEL_AREA: u32 = 64;

/// Stops of the diverging scale at -1, -0.5, 0, 0.5, 1: ColorBrewer RdBu
/// reversed (negative blue), with a light grey centre instead of white so
/// that still water stays visible on the white page.
const STOPS: [(u8, u8, u8); 5] = [
    (5, 48, 97),
    (67, 147, 195),
    (221, 221, 221),
    (214, 96, 77),
    (103, 0, 31),
];

/// The colour of `value` on the scale `[-range, range]`; values beyond saturate.
pub fn diverging(value: f64, range: f64) -> RGBColor {
    let s = if value.is_finite() && range > 0.0 {
        (value / range).clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let pos = (s + 1.0) * 2.0; // 0..4 over the four intervals
    let i = (pos.floor() as usize).min(3);
    let w = pos - i as f64;
    let lerp = |a: u8, b: u8| (f64::from(a) + w * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// Ranges with equal metres per pixel on both axes that cover `x` and `y`
/// on a plot of `width` x `height` pixels, centred on the data.
pub fn equal_aspect(
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    (width, height): (u32, u32),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
    let per_px = ((x.end - x.start) / w).max((y.end - y.start) / h).max(1e-12);
    let (cx, cy) = (0.5 * (x.start + x.end), 0.5 * (y.start + y.end));
    let (hx, hy) = (0.5 * per_px * w, 0.5 * per_px * h);
    (cx - hx..cx + hx, cy - hy..cy + hy)
}

/// The extent of the particles and walls, padded by 2 %; walls count in y
/// only up to the highest particle (a sluice gate reaching to the top of
/// the domain would otherwise leave most of the picture empty).
fn extent(snapshot: &Snapshot, geometry: &Geometry) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let xs = snapshot
        .x
        .iter()
        .copied()
        .chain(geometry.walls.iter().flatten().map(|p| p.0));
    let top = snapshot
        .y
        .iter()
        .copied()
        .filter(|y| y.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let ys = snapshot
        .y
        .iter()
        .copied()
        .chain(geometry.walls.iter().flatten().map(move |p| p.1.min(top)));
    let span = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v
            .filter(|a| a.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), a| (l.min(a), h.max(a)));
        if lo.is_finite() {
            let pad = 0.02 * (hi - lo).max(1e-3);
            lo - pad..hi + pad
        } else {
            0.0..1.0
        }
    };
    (span(&mut xs.into_iter()), span(&mut ys.into_iter()))
}

/// Height of the figure that gives the plot the data's aspect, within reason.
fn figure_height(x: &std::ops::Range<f64>, y: &std::ops::Range<f64>) -> u32 {
    let plot_w = f64::from(WIDTH - COLOUR_BAR_WIDTH - 2 * MARGIN - Y_LABEL_AREA);
    let plot_h = (plot_w * (y.end - y.start) / (x.end - x.start)).clamp(160.0, 1000.0);
    plot_h as u32 + 2 * MARGIN + X_LABEL_AREA + 60
}

/// The colour-bar cell of `value` on `[-range, range]` (values beyond, and
/// non-finite ones, go to the end cells and the middle cell).
pub fn colour_cell(value: f64, range: f64) -> usize {
    if !value.is_finite() || range <= 0.0 {
        return COLOUR_BAR_CELLS / 2;
    }
    let s = ((value / range).clamp(-1.0, 1.0) + 1.0) * 0.5;
    ((s * COLOUR_BAR_CELLS as f64) as usize).min(COLOUR_BAR_CELLS - 1)
}

/// The colour of cell `k`: the scale at the cell's middle.
pub fn cell_colour(k: usize, range: f64) -> RGBColor {
    let cell = 2.0 * range / COLOUR_BAR_CELLS as f64;
    diverging(-range + cell * (k as f64 + 0.5), range)
}

/// Draws one snapshot as SVG text.
pub fn snapshot_svg(title: &str, snapshot: &Snapshot, geometry: &Geometry, range: f64) -> Result<String> {
    let (x, y) = extent(snapshot, geometry);
    // The particles and walls are written as raw SVG (see the module
    // documentation) and go on top of what plotters draws, walls last.
    let mut overlay = String::new();
    let svg = render(title, (WIDTH, figure_height(&x, &y)), |area| {
        let (w, _) = area.dim_in_pixel();
        let (field, bar) = area.split_horizontally(w.saturating_sub(COLOUR_BAR_WIDTH));
        overlay = draw_field(&field, snapshot, geometry, range, x, y)?;
        draw_colour_bar(&bar, range)
    })?;
    Ok(match svg.rfind("</svg>") {
        Some(end) => format!("{}{overlay}{}", &svg[..end], &svg[end..]),
        None => svg,
    })
}

fn draw_field(
    area: &Area,
    snapshot: &Snapshot,
    geometry: &Geometry,
    range: f64,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> DrawResult<String> {
    let build = |xr: std::ops::Range<f64>, yr: std::ops::Range<f64>| {
        ChartBuilder::on(area)
            .margin(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(xr, yr)
    };
    // Building draws nothing: a first chart tells the plot's size in pixels.
    let plot_px = build(x.clone(), y.clone())?.plotting_area().dim_in_pixel();
    let (xr, yr) = equal_aspect(x, y, plot_px);
    let per_px = (xr.end - xr.start) / f64::from(plot_px.0.max(1));
    let mut chart = build(xr, yr)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .x_desc("x [m]")
        .y_desc("y [m]")
        .x_label_formatter(&|v| short_number(*v))
        .y_label_formatter(&|v| short_number(*v))
        .draw()?;
    let spacing = geometry
        .channel
        .as_ref()
        .and_then(|c| c.spacing)
        .unwrap_or_else(|| estimated_spacing(snapshot));
    let diameter = 2 * (0.5 * spacing / per_px).round().clamp(1.0, 8.0) as i32;
    let mut cells: BTreeMap<usize, String> = BTreeMap::new();
    for ((&px, &py), &w) in snapshot.x.iter().zip(&snapshot.y).zip(&snapshot.vort) {
        let (u, v) = chart.backend_coord(&(px, py));
        let _ = write!(cells.entry(colour_cell(w, range)).or_default(), "M{u} {v}h0");
    }
    let mut overlay = String::new();
    for (k, d) in &cells {
        let _ = writeln!(
            overlay,
            "<path fill=\"none\" stroke=\"{}\" stroke-width=\"{diameter}\" stroke-linecap=\"round\" d=\"{d}\"/>",
            hex(cell_colour(*k, range))
        );
    }
    for wall in &geometry.walls {
        let points: Vec<String> = wall
            .iter()
            .map(|p| {
                let (u, v) = chart.backend_coord(p);
                format!("{u},{v}")
            })
            .collect();
        let _ = writeln!(
            overlay,
            "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"3\" points=\"{}\"/>",
            hex(WALL_COLOUR),
            points.join(" ")
        );
    }
    Ok(overlay)
}

/// A spacing from the particle count when the geometry has none: the side
/// of the square each particle would fill in its bounding box.
fn estimated_spacing(s: &Snapshot) -> f64 {
    let span = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &a| (l.min(a), h.max(a)));
        (hi - lo).max(0.0)
    };
    let n = s.x.len().max(1) as f64;
    (span(&s.x) * span(&s.y) / n).sqrt().max(1e-6)
}

fn draw_colour_bar(area: &Area, range: f64) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .caption("vort [1/s]", CAPTION_FONT)
        .margin(MARGIN)
        .margin_left(4)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..1.0, -range..range)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 13))
        .y_desc("vorticity (clockwise < 0) [1/s]")
        .y_label_formatter(&|v| short_number(*v))
        .draw()?;
    let cell = 2.0 * range / COLOUR_BAR_CELLS as f64;
    chart.draw_series((0..COLOUR_BAR_CELLS).map(|k| {
        let lo = -range + cell * k as f64;
        Rectangle::new([(0.0, lo), (1.0, lo + cell)], cell_colour(k, range).filled())
    }))?;
    Ok(())
}

/// The geometry of a frames file, from its metadata; `None` when the key is absent.
pub fn frames_geometry(snapshots: &Snapshots) -> Result<Option<Geometry>> {
    snapshots
        .metadata
        .get(GEOMETRY_KEY)
        .map(|text| parse_geometry(&snapshots.path, text))
        .transpose()
}

/// The file name of the snapshot asked for at `t` s: `vorticity_t6s.svg`.
pub fn file_name(requested: f64) -> String {
    format!("vorticity_t{}s.svg", short_number(requested))
}

/// Draws every snapshot into `dir`.
pub fn write_snapshots(
    snapshots: &Snapshots,
    geometry: &Geometry,
    dir: &Path,
    prefix: Option<&str>,
    range: f64,
) -> Result<Vec<PathBuf>> {
    snapshots
        .snapshots
        .iter()
        .map(|s| {
            let title = titled(prefix, &format!("vorticity at t = {:.2} s", s.t));
            let svg = snapshot_svg(&title, s, geometry, range)?;
            write_svg(&dir.join(file_name(s.requested)), &svg)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::read_snapshots;
    use crate::test_support::{write_parquet, Col, Svg};

    #[test]
    fn colour_scale_is_symmetric_and_saturates() {
        assert_eq!(diverging(0.0, 30.0), RGBColor(221, 221, 221));
        assert_eq!(diverging(-30.0, 30.0), RGBColor(5, 48, 97));
        assert_eq!(diverging(-300.0, 30.0), RGBColor(5, 48, 97));
        assert_eq!(diverging(30.0, 30.0), RGBColor(103, 0, 31));
        assert_eq!(diverging(15.0, 30.0), RGBColor(214, 96, 77));
        let (neg, pos) = (diverging(-10.0, 30.0), diverging(10.0, 30.0));
        assert!(neg.2 > neg.0 && pos.0 > pos.2, "blue below zero, red above");
    }

    #[test]
    fn equal_aspect_gives_equal_metres_per_pixel() {
        let (x, y) = equal_aspect(0.0..2.0, 0.0..0.4, (1000, 400));
        let per_x = (x.end - x.start) / 1000.0;
        let per_y = (y.end - y.start) / 400.0;
        assert!((per_x - per_y).abs() < 1e-12);
        assert!(x.start <= 0.0 && x.end >= 2.0 && y.start <= 0.0 && y.end >= 0.4);
        assert!((x.end - x.start - 2.0).abs() < 1e-12, "the wider side fits exactly");
    }

    /// Three frames of 4 particles; the one nearest each requested time is drawn.
    fn frames(dir: &Path, geometry: Option<&str>) -> PathBuf {
        let path = dir.join("frames.parquet");
        let mut cols: [Vec<f64>; 8] = Default::default();
        let mut ids = Vec::new();
        for (k, t) in [0.0, 6.0, 9.0].iter().enumerate() {
            for i in 0..4u32 {
                let v = [
                    *t,
                    0.1 + 0.2 * f64::from(i),
                    0.05 + 0.01 * k as f64,
                    1.0,
                    0.0,
                    500.0,
                    1000.0,
                    -30.0 + 20.0 * f64::from(i),
                ];
                for (c, x) in cols.iter_mut().zip(v) {
                    c.push(x);
                }
                ids.push(i);
            }
        }
        let [t, x, y, u, v, p, rho, vort] = cols;
        let meta: Vec<(&str, &str)> = geometry.map(|g| vec![("geometry", g)]).unwrap_or_default();
        write_parquet(
            &path,
            vec![
                ("t", Col::Number(t)),
                ("id", Col::Id(ids)),
                ("x", Col::Number(x)),
                ("y", Col::Number(y)),
                ("u", Col::Number(u)),
                ("v", Col::Number(v)),
                ("p", Col::Number(p)),
                ("rho", Col::Number(rho)),
                ("vort", Col::Number(vort)),
            ],
            &meta,
        );
        path
    }

    #[test]
    fn snapshots_draw_every_particle_the_walls_and_a_colour_bar() {
        let dir = tempfile::tempdir().unwrap();
        let geometry = r#"{"walls":[{"points":[[0,0.032],[0.5,0.032],[0.5,0],[1,0]],"slip":"no_slip"}],
                           "channel":{"spacing":0.01}}"#;
        let path = frames(dir.path(), Some(geometry));
        let snaps = read_snapshots(&path, &[6.2, 8.9]).unwrap();
        assert_eq!(snaps.frame_times, [0.0, 6.0, 9.0]);
        assert_eq!(snaps.snapshots.iter().map(|s| s.t).collect::<Vec<_>>(), [6.0, 9.0]);
        let g = frames_geometry(&snaps).unwrap().unwrap();
        let out = dir.path().join("fig");
        let written = write_snapshots(&snaps, &g, &out, Some("T1a"), 30.0).unwrap();
        assert_eq!(
            written,
            [out.join("vorticity_t6.2s.svg"), out.join("vorticity_t8.9s.svg")]
        );

        let svg = Svg::read(&written[0]);
        svg.assert_title("T1a: vorticity at t = 6.00 s");
        svg.assert_text("x [m]");
        svg.assert_text("y [m]");
        svg.assert_text("vort [1/s]");
        svg.assert_text("vorticity (clockwise < 0) [1/s]");
        assert_eq!(svg.dots(), 4, "one dot per particle");
        // A particle takes its colour-bar cell's colour: vort -30 (the first
        // particle) the first cell's, -10 the cell holding -10.
        assert_eq!(svg.dots_coloured(cell_colour(0, 30.0)), 1);
        assert_eq!(svg.dots_coloured(cell_colour(colour_cell(-10.0, 30.0), 30.0)), 1);
        assert_eq!(svg.polylines_coloured(WALL_COLOUR), [4]);
        assert!(svg.count("rect") >= COLOUR_BAR_CELLS);
    }

    /// Frames at 0, 6 and 9 s (an interval of 4.5 s): 13 s is drawn as the
    /// last frame, 14 s and -5 s are refused rather than drawn under their names.
    #[test]
    fn a_time_beyond_the_record_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = frames(dir.path(), None);
        assert_eq!(read_snapshots(&path, &[13.0]).unwrap().snapshots[0].t, 9.0);
        for t in [14.0, -5.0] {
            let err = read_snapshots(&path, &[6.0, t]).unwrap_err().to_string();
            assert_eq!(
                err,
                format!(
                    "{}: t = {t} s is outside the frames' record, t = 0 to 9 s",
                    path.display()
                )
            );
        }
    }

    #[test]
    fn a_missing_vort_column_is_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frames.parquet");
        write_parquet(
            &path,
            vec![
                ("t", Col::Number(vec![0.0])),
                ("x", Col::Number(vec![0.0])),
                ("y", Col::Number(vec![0.0])),
            ],
            &[],
        );
        let err = read_snapshots(&path, &[0.0]).unwrap_err();
        assert_eq!(
            err.to_string(),
            format!("{}: missing column `vort` (expected Float64)", path.display())
        );
    }
}
