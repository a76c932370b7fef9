//! Reading `reports/validation/summary.csv`.

use std::path::Path;

use crate::error::{Error, Result};

/// One row of the validation summary.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// Case name.
    pub case: String,
    /// Spacing [m].
    pub spacing: f64,
    /// Fluid particles.
    pub particles: f64,
    /// Wall time of the step loop [s].
    pub wall_s: f64,
    /// Metric name.
    pub metric: String,
    /// Error (relative).
    pub error: f64,
}

/// Parse the summary CSV at `path`; the header must name the columns
/// `case, spacing, particles, steps, wall_s, metric, error`.
pub fn read_summary(path: &Path) -> Result<Vec<SummaryRow>> {
    let text_error = |message: String| Error::Text {
        path: path.to_path_buf(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|error| Error::Open {
        path: path.to_path_buf(),
        error,
    })?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| text_error("empty file".to_string()))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| text_error(format!("missing column `{name}`")))
    };
    let (c_case, c_dx, c_n, c_wall, c_metric, c_err) = (
        col("case")?,
        col("spacing")?,
        col("particles")?,
        col("wall_s")?,
        col("metric")?,
        col("error")?,
    );
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let needed = [c_case, c_dx, c_n, c_wall, c_metric, c_err]
            .into_iter()
            .max()
            .unwrap_or(0);
        if f.len() <= needed {
            return Err(text_error(format!("line {}: expected {} fields", k + 2, header.len())));
        }
        let num = |c: usize, name: &str| {
            f[c].trim()
                .parse::<f64>()
                .map_err(|_| text_error(format!("line {}: column `{name}`: not a number: {}", k + 2, f[c])))
        };
        rows.push(SummaryRow {
            case: f[c_case].trim().to_string(),
            spacing: num(c_dx, "spacing")?,
            particles: num(c_n, "particles")?,
            wall_s: num(c_wall, "wall_s")?,
            metric: f[c_metric].trim().to_string(),
            error: num(c_err, "error")?,
        });
    }
    Ok(rows)
}
