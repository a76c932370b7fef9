//! Error against wall-clock time, log-log, one figure per validation case.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::Result;
use crate::summary::SummaryRow;
use crate::svg::{render, write_svg, COLOURS};

/// Draw the figure of `case` from `rows` as SVG text.
pub fn error_against_wall_time(case: &str, rows: &[SummaryRow]) -> Result<String> {
    let rows: Vec<&SummaryRow> = rows
        .iter()
        .filter(|r| r.case == case && r.error > 0.0 && r.wall_s > 0.0)
        .collect();
    render(&format!("{case}: error against run time"), (720, 480), |root| {
        let (mut t0, mut t1, mut e0, mut e1) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
        for r in &rows {
            t0 = t0.min(r.wall_s);
            t1 = t1.max(r.wall_s);
            e0 = e0.min(r.error);
            e1 = e1.max(r.error);
        }
        if rows.is_empty() {
            (t0, t1, e0, e1) = (0.1, 10.0, 1e-3, 1.0);
        }
        let mut chart = ChartBuilder::on(root)
            .margin(14)
            .x_label_area_size(48)
            .y_label_area_size(70)
            .build_cartesian_2d((t0 / 2.0..t1 * 2.0).log_scale(), (e0 / 2.0..e1 * 2.0).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("wall-clock time of the step loop [s]")
            .y_desc("relative error [-] (a metric named with [unit]: its value)")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        let mut metrics: Vec<&str> = rows.iter().map(|r| r.metric.as_str()).collect();
        metrics.sort();
        metrics.dedup();
        for (k, metric) in metrics.iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            let mut pts: Vec<&&SummaryRow> = rows.iter().filter(|r| r.metric == *metric).collect();
            pts.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|r| (r.wall_s, r.error)),
                    colour.stroke_width(2),
                ))?
                .label(metric.to_string())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
            chart.draw_series(pts.iter().map(|r| Circle::new((r.wall_s, r.error), 4, colour.filled())))?;
            chart.draw_series(pts.iter().map(|r| {
                Text::new(
                    format!("dx={} m", r.spacing),
                    (r.wall_s, r.error),
                    ("sans-serif", 12).into_font(),
                )
            }))?;
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()?;
        Ok(())
    })
}

/// Write `DIR/<case>_error_vs_wall.svg` for every case in `rows`.
pub fn write_validation_figures(rows: &[SummaryRow], dir: &Path) -> Result<Vec<PathBuf>> {
    let mut cases: Vec<&str> = rows.iter().map(|r| r.case.as_str()).collect();
    cases.sort();
    cases.dedup();
    cases
        .into_iter()
        .map(|case| {
            write_svg(
                &dir.join(format!("{case}_error_vs_wall.svg")),
                &error_against_wall_time(case, rows)?,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(dx: f64, wall: f64, err: f64, metric: &str) -> SummaryRow {
        SummaryRow {
            case: "tank".into(),
            spacing: dx,
            particles: 1.0,
            wall_s: wall,
            metric: metric.into(),
            error: err,
        }
    }

    /// The figure is well-formed SVG with a title, labelled axes and one
    /// marker per row.
    #[test]
    fn figure_has_title_axes_and_points() {
        let rows = vec![
            row(0.02, 1.0, 0.1, "a"),
            row(0.01, 4.0, 0.03, "a"),
            row(0.01, 4.0, 0.05, "b"),
        ];
        let svg = error_against_wall_time("tank", &rows).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("tank: error against run time"));
        assert!(
            svg.contains("wall-clock time of the step loop [s]")
                && svg.contains("relative error [-] (a metric named with [unit]: its value)")
        );
        assert_eq!(svg.matches("<circle").count(), 3);
        // Balanced tags: every opened element is closed.
        let opened = svg.matches("<text").count();
        assert_eq!(opened, svg.matches("</text>").count());
    }
}
