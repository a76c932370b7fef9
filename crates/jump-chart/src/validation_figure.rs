//! Error against wall-clock time, log-log, one figure per validation case.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::summary::SummaryRow;
use crate::svg::{log_log_panel, render, write_svg, MarkedLine};

/// Draw the figure of `case` from `rows` as SVG text.
pub fn error_against_wall_time(case: &str, rows: &[SummaryRow]) -> Result<String> {
    let rows: Vec<&SummaryRow> = rows.iter().filter(|r| r.case == case).collect();
    let mut metrics: Vec<&str> = rows.iter().map(|r| r.metric.as_str()).collect();
    metrics.sort();
    metrics.dedup();
    let lines: Vec<MarkedLine> = metrics
        .iter()
        .map(|metric| MarkedLine {
            label: metric.to_string(),
            points: rows
                .iter()
                .filter(|r| r.metric == *metric)
                .map(|r| (r.wall_s, r.error, format!("dx={} m", r.spacing)))
                .collect(),
        })
        .collect();
    render(&format!("{case}: error against run time"), (720, 480), |root| {
        log_log_panel(
            root,
            "wall-clock time of the step loop [s]",
            "relative error [-] (a metric named with [unit]: its value)",
            &lines,
        )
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
            row(0.01, 4.0, 0.0, "toe outside"),
        ];
        let svg = error_against_wall_time("tank", &rows).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("tank: error against run time"));
        assert!(
            svg.contains("wall-clock time of the step loop [s]")
                && svg.contains("relative error [-] (a metric named with [unit]: its value)")
        );
        assert_eq!(svg.matches("<circle").count(), 3);
        // A metric that is 0 everywhere has no point on a log axis, and no legend entry.
        assert!(!svg.contains("toe outside"), "{svg}");
        // Balanced tags: every opened element is closed.
        let opened = svg.matches("<text").count();
        assert_eq!(opened, svg.matches("</text>").count());
    }
}
