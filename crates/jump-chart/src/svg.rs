//! Plumbing shared by every figure: drawing into an SVG string, the
//! document `<title>`, the palette, line panels, and atomic writing.

use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{one_line, Error, Result};

/// What a drawing closure returns; plotters' errors are boxed.
pub type DrawResult<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;

/// The root drawing area of a figure.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Series colours (colour-blind-safe first six of the Tableau palette).
pub const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Font of figure titles.
pub const TITLE_FONT: (&str, u32) = ("sans-serif", 22);
/// Font of panel captions.
pub const CAPTION_FONT: (&str, u32) = ("sans-serif", 16);

/// Draws a `width` x `height` figure titled `title` with `draw` and returns
/// the SVG text, with the title also as the document's `<title>`.
pub fn render(title: &str, (width, height): (u32, u32), draw: impl FnOnce(&Area) -> DrawResult) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let drawn = (|| -> DrawResult {
            root.fill(&WHITE)?;
            let body = root.titled(title, TITLE_FONT)?;
            draw(&body)?;
            root.present()?;
            Ok(())
        })();
        drawn.map_err(|e| Error::Draw {
            figure: title.to_string(),
            message: one_line(e),
        })?;
    }
    Ok(with_document_title(&svg, title))
}

/// Inserts `<title>` right after the opening `<svg ...>` tag.
fn with_document_title(svg: &str, title: &str) -> String {
    let Some(end) = svg
        .find("<svg")
        .and_then(|start| svg[start..].find('>').map(|e| start + e + 1))
    else {
        return svg.to_string();
    };
    format!("{}\n<title>{}</title>{}", &svg[..end], xml_escape(title), &svg[end..])
}

/// Escapes text for XML content and attributes.
pub fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// `base` prefixed with `prefix: ` when a prefix is given (the `--title` option).
pub fn titled(prefix: Option<&str>, base: &str) -> String {
    match prefix {
        Some(p) if !p.trim().is_empty() => format!("{}: {base}", p.trim()),
        _ => base.to_string(),
    }
}

/// A chart on linear axes in an SVG figure.
pub type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the mesh of `chart` with its axis descriptions, numbers in [`short_number`] form.
pub fn draw_axes(chart: &mut Chart, x_desc: &str, y_desc: &str) -> DrawResult {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| short_number(*v))
        .y_label_formatter(&|v| short_number(*v))
        .draw()?;
    Ok(())
}

/// Draws the legend of the series labelled so far at `position`, framed, on white.
pub fn draw_legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, position: SeriesLabelPosition) -> DrawResult {
    chart
        .configure_series_labels()
        .position(position)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()?;
    Ok(())
}

/// One named line of a panel.
pub struct Line<'a> {
    pub label: String,
    pub points: &'a [(f64, f64)],
    pub colour: RGBColor,
}

/// Axis descriptions and ranges of a panel.
pub struct Axes<'a> {
    pub caption: Option<String>,
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    pub x: std::ops::Range<f64>,
    pub y: std::ops::Range<f64>,
}

/// Draws `lines` on `area`, with a legend when there is more than one.
pub fn line_panel(area: &Area, axes: &Axes, lines: &[Line]) -> DrawResult {
    let mut builder = ChartBuilder::on(area);
    if let Some(caption) = &axes.caption {
        builder.caption(caption, CAPTION_FONT);
    }
    let mut chart = builder
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(axes.x.clone(), axes.y.clone())?;
    draw_axes(&mut chart, axes.x_desc, axes.y_desc)?;
    let columns = chart.plotting_area().dim_in_pixel().0.max(1) as usize;
    for line in lines {
        let colour = line.colour;
        let points = envelope(line.points, columns);
        let drawn = chart.draw_series(LineSeries::new(points, colour.stroke_width(2)))?;
        if lines.len() > 1 {
            drawn
                .label(line.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
    }
    if lines.len() > 1 {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(())
}

/// One named line of a log-log panel, each point with a text beside it.
pub struct MarkedLine {
    pub label: String,
    pub points: Vec<(f64, f64, String)>,
}

/// Draws `lines` on log-log axes with a marker and its text at every point
/// and a legend: the error-against-cost figures. Points that a log axis
/// cannot place (zero, negative, not finite) are left out, and a line left
/// with none has no legend entry either (a metric that is 0 at every
/// spacing); with no point at all the axes span 1e-1..1e1 and 1e-3..1.
pub fn log_log_panel(area: &Area, x_desc: &str, y_desc: &str, lines: &[MarkedLine]) -> DrawResult {
    let placed = |p: &&(f64, f64, String)| p.0 > 0.0 && p.1 > 0.0 && p.0.is_finite() && p.1.is_finite();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    for (x, y, _) in lines.iter().flat_map(|l| l.points.iter().filter(placed)) {
        (x0, x1, y0, y1) = (x0.min(*x), x1.max(*x), y0.min(*y), y1.max(*y));
    }
    if x1 == 0.0 {
        (x0, x1, y0, y1) = (0.1, 10.0, 1e-3, 1.0);
    }
    // Room on the right for the last point's text.
    let mut chart = ChartBuilder::on(area)
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d((x0 / 2.0..x1 * 3.0).log_scale(), (y0 / 2.0..y1 * 2.0).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| short_number(*v))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    let drawn = lines.iter().filter(|l| l.points.iter().any(|p| placed(&p)));
    for (k, line) in drawn.enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let mut pts: Vec<&(f64, f64, String)> = line.points.iter().filter(placed).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart
            .draw_series(LineSeries::new(pts.iter().map(|p| (p.0, p.1)), colour.stroke_width(2)))?
            .label(line.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        chart.draw_series(pts.iter().map(|p| Circle::new((p.0, p.1), 4, colour.filled())))?;
        chart.draw_series(
            pts.iter()
                .map(|p| Text::new(p.2.clone(), (p.0, p.1), ("sans-serif", 12).into_font())),
        )?;
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()?;
    Ok(())
}

/// The points of a line as drawn on `columns` pixel columns: unchanged when
/// there are at most four per column, else, per column of equal x-width,
/// the first, lowest, highest and last point in x order (M4 decimation).
/// The drawn polyline is the same to the pixel (every column keeps its
/// vertical extent and its joins to the neighbouring columns) with at most
/// 4 points per column: a 70 s bed series at 50 Hz, 3500 points, becomes
/// at most 4 x the plot width.
pub fn envelope(points: &[(f64, f64)], columns: usize) -> Vec<(f64, f64)> {
    let columns = columns.max(1);
    let x0 = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let span = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max) - x0;
    if points.len() <= 4 * columns || !(span.is_finite() && span > 0.0) {
        return points.to_vec();
    }
    let column = |x: f64| (((x - x0) / span * columns as f64) as usize).min(columns - 1);
    let mut out = Vec::with_capacity(4 * columns);
    let mut i = 0;
    while i < points.len() {
        let c = column(points[i].0);
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j + 1 < points.len() && column(points[j + 1].0) == c {
            j += 1;
            if points[j].1 < points[lo].1 {
                lo = j;
            }
            if points[j].1 > points[hi].1 {
                hi = j;
            }
        }
        let mut keep = [i, lo.min(hi), lo.max(hi), j];
        keep.sort_unstable();
        let mut previous = None;
        for k in keep {
            if previous != Some(k) {
                out.push(points[k]);
                previous = Some(k);
            }
        }
        i = j + 1;
    }
    out
}

/// `#RRGGBB`, as plotters writes colours into SVG.
pub fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// A tick label without trailing noise: `0.1`, `2`, `1.5e-4`; rounding
/// residue below 1e-12 (a tick meant to be 0) reads `0`.
pub fn short_number(v: f64) -> String {
    if v.abs() < 1e-12 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// A padded range covering `values` (finite ones), or `fallback` when empty.
pub fn padded_range(values: impl Iterator<Item = f64>, fallback: std::ops::Range<f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return fallback;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1e-3) * 0.1
    };
    lo - pad..hi + pad
}

/// Writes a figure; see [`write_atomic`].
pub fn write_svg(path: &Path, svg: &str) -> Result<PathBuf> {
    write_atomic(path, svg)
}

/// Writes `text` to `path` through `.NAME.partial` beside it and a rename,
/// creating the parent folder, so a reader never sees half a file.
pub fn write_atomic(path: &Path, text: &str) -> Result<PathBuf> {
    let write_error = |p: &Path, e: std::io::Error| Error::Write {
        path: p.to_path_buf(),
        message: one_line(e),
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
    let name = path.file_name().map(|n| n.to_string_lossy()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.partial"));
    std::fs::write(&tmp, text).map_err(|e| write_error(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        write_error(path, e)
    })?;
    Ok(path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_keeps_each_columns_extent_and_order() {
        // 10 000 samples of a fast sine over 100 columns: at most 4 points a
        // column, in x order, with every column's min and max kept.
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|i| {
                let t = f64::from(i) * 0.01;
                (t, (7.3 * t).sin() + 0.001 * t)
            })
            .collect();
        let out = envelope(&pts, 100);
        assert!(out.len() <= 400 && out.len() >= 200, "{}", out.len());
        assert!(out.windows(2).all(|w| w[0].0 < w[1].0));
        assert_eq!((out[0], *out.last().unwrap()), (pts[0], pts[9999]));
        let span = pts[9999].0;
        for c in 0..100 {
            let inside = |p: &&(f64, f64)| ((p.0 / span * 100.0) as usize).min(99) == c;
            let extent = |v: &[(f64, f64)]| {
                v.iter()
                    .filter(inside)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        (lo.min(p.1), hi.max(p.1))
                    })
            };
            assert_eq!(extent(&pts), extent(&out), "column {c}");
        }
        // Short lines are left alone.
        assert_eq!(envelope(&pts[..300], 100), pts[..300].to_vec());
    }

    #[test]
    fn document_title_is_escaped_and_first() {
        let svg = render("a < b & c", (200, 100), |_| Ok(())).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let first = doc.root_element().first_element_child().unwrap();
        assert_eq!(first.tag_name().name(), "title");
        assert_eq!(first.text(), Some("a < b & c"));
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(short_number(0.1), "0.1");
        assert_eq!(short_number(2.0), "2");
        assert_eq!(short_number(-0.0125), "-0.0125");
        assert_eq!(short_number(1.5e-4), "1.5e-4");
        assert_eq!(short_number(-2.2e-16), "0");
    }

    #[test]
    fn write_is_atomic_and_leaves_no_partial() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/fig.svg");
        write_svg(&path, "<svg/>").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "<svg/>");
        assert!(!dir.path().join("sub/.fig.svg.partial").exists());
    }
}
