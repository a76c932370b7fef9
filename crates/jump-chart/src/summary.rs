//! Reading `reports/validation/summary.csv`.

use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};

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
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| anyhow!("{}: empty file", path.display()))?
        .split(',')
        .collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| anyhow!("{}: missing column `{name}`", path.display()))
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
        if f.len() < header.len() - 1 {
            bail!("{}: line {}: expected {} fields", path.display(), k + 2, header.len());
        }
        let num = |c: usize, name: &str| {
            f[c].trim().parse::<f64>().map_err(|_| {
                anyhow!(
                    "{}: line {}: column `{name}`: not a number: {}",
                    path.display(),
                    k + 2,
                    f[c]
                )
            })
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
