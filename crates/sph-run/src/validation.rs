//! The validation ladder: each case's error against its analytic or
//! experimental reference, computed from the run's own `frames.parquet`.
//!
//! Metrics (all relative, dimensionless):
//! - tank: `bed pressure`: |p_bed - w| / w, where p_bed is the intercept at
//!   y = 0 of a least-squares line p(y) through the particles of the middle
//!   half of the tank, averaged over the second half of the run, and w is the
//!   weight of the water per unit bed length (rho0 g H up to the
//!   compressibility of the weakly compressible fluid); `max speed`: the
//!   largest |v| after 0.5 s over sqrt(g H) (a target, not an error: < 1 %).
//! - poiseuille: `L2 u(y) t=0.1L2/nu` and `L2 u(y) steady`: relative L2
//!   norm of u - u_exact over all particles (Morris et al. 1997 series).
//! - taylor_green: `KE decay rate`: least-squares slope of ln KE over the
//!   last 90 % of the run against -16 pi^2 nu / L^2.
//! - dam_break: `front 0.8<=T<=2.5`: mean of |Z - Z_MM| / Z_MM at the Martin
//!   & Moyce points with T <= 2.6 (Z interpolated between frames), and
//!   `front bias` (signed mean, reported, not a target); `front release
//!   lag [T]`: the delay of the experiment's release that fits the run best
//!   (T units, not an error) and `front after lag`: the mean error left.

use std::path::Path;

use anyhow::{bail, Context, Result};

use crate::case::{Case, SceneSection};
use crate::frames_reader::Frame;

/// One scored quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    /// Metric name.
    pub metric: String,
    /// Relative error (or ratio, for targets).
    pub error: f64,
}

fn score(metric: &str, error: f64) -> Score {
    Score {
        metric: metric.to_string(),
        error,
    }
}

/// Score a finished run of `case`.
pub fn score_run(case: &Case, frames: &[Frame], data_dir: &Path) -> Result<Vec<Score>> {
    if frames.len() < 2 {
        bail!("{}: fewer than two frames to score", case.name);
    }
    let dx = case.particles.spacing;
    let g = case.fluid.gravity[1].abs();
    Ok(match &case.scene {
        SceneSection::Tank { width, depth, .. } => tank(frames, dx, g, *width, *depth),
        SceneSection::Poiseuille { gap, force, .. } => {
            poiseuille(frames, (*gap / dx).round() * dx, *force, case.fluid.viscosity)
        }
        SceneSection::TaylorGreen {
            side,
            velocity,
            reynolds,
        } => taylor_green(frames, dx, (*side / dx).round() * dx, velocity * side / reynolds),
        SceneSection::DamBreak { column_width, .. } => dam_break(frames, dx, g, *column_width, data_dir)?,
        SceneSection::Channel { .. } => crate::channel_metrics::score_channel(case, frames)?,
    })
}

fn tank(frames: &[Frame], dx: f64, g: f64, width: f64, depth: f64) -> Vec<Score> {
    let weight = g * frames[0].rho.iter().sum::<f64>() * dx * dx / width;
    let t_end = frames.last().map_or(0.0, |f| f.t);
    let mut p_bed = Vec::new();
    let mut vmax: f64 = 0.0;
    for f in frames {
        if f.t >= 0.5 {
            for (u, v) in f.u.iter().zip(&f.v) {
                vmax = vmax.max(u.hypot(*v));
            }
        }
        if f.t >= 0.5 * t_end {
            let pts: Vec<(f64, f64)> = (0..f.x.len())
                .filter(|&i| (f.x[i] - 0.5 * width).abs() < 0.25 * width)
                .map(|i| (f.y[i], f.p[i]))
                .collect();
            p_bed.push(line_fit(&pts).0);
        }
    }
    let p = p_bed.iter().sum::<f64>() / p_bed.len().max(1) as f64;
    vec![
        score("bed pressure", (p - weight).abs() / weight),
        score("max speed", vmax / (g * depth).sqrt()),
    ]
}

/// Least-squares line y = a + b x through (x, y) points: (a, b).
pub fn line_fit(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), &(x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (sxx, sxy) = pts.iter().fold((0.0, 0.0), |(a, b), &(x, y)| {
        (a + (x - mx) * (x - mx), b + (x - mx) * (y - my))
    });
    let b = sxy / sxx;
    (my - b * mx, b)
}

/// Morris et al. (1997) series for Poiseuille flow started from rest [m/s].
pub fn poiseuille_exact(y: f64, t: f64, gap: f64, force: f64, nu: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let mut u = force / (2.0 * nu) * y * (gap - y);
    for n in 0..200 {
        let k = (2 * n + 1) as f64;
        u -= 4.0 * force * gap * gap / (nu * pi.powi(3) * k.powi(3))
            * (k * pi * y / gap).sin()
            * (-k * k * pi * pi * nu * t / (gap * gap)).exp();
    }
    u
}

fn poiseuille(frames: &[Frame], gap: f64, force: f64, nu: f64) -> Vec<Score> {
    let l2 = |f: &Frame| {
        let (mut num, mut den) = (0.0, 0.0);
        for (y, u) in f.y.iter().zip(&f.u) {
            let ue = poiseuille_exact(*y, f.t, gap, force, nu);
            num += (u - ue).powi(2);
            den += ue * ue;
        }
        (num / den).sqrt()
    };
    let t_transient = 0.1 * gap * gap / nu;
    let transient = frames
        .iter()
        .min_by(|a, b| (a.t - t_transient).abs().total_cmp(&(b.t - t_transient).abs()))
        .expect("frames");
    vec![
        score("L2 u(y) t=0.1L2/nu", l2(transient)),
        score("L2 u(y) steady", l2(frames.last().expect("frames"))),
    ]
}

fn taylor_green(frames: &[Frame], dx: f64, side: f64, nu: f64) -> Vec<Score> {
    // Mass from the initial density and the lattice volume dx^2, by id.
    let mass: Vec<f64> = frames[0].rho.iter().map(|r| r * dx * dx).collect();
    let t_end = frames.last().map_or(0.0, |f| f.t);
    let pts: Vec<(f64, f64)> = frames
        .iter()
        .filter(|f| f.t >= 0.1 * t_end)
        .map(|f| {
            let ke: f64 = (0..f.u.len())
                .map(|i| 0.5 * mass[i] * (f.u[i] * f.u[i] + f.v[i] * f.v[i]))
                .sum();
            (f.t, ke.ln())
        })
        .collect();
    let expected = -16.0 * std::f64::consts::PI.powi(2) * nu / (side * side);
    let slope = line_fit(&pts).1;
    vec![score("KE decay rate", ((slope - expected) / expected).abs())]
}

/// Read a reference CSV from `data/` (lines starting with `#` are comments).
pub fn read_reference(path: &Path) -> Result<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.chars().next().is_some_and(|c| c.is_alphabetic()) {
            continue;
        }
        let mut it = line.split(',').map(|s| s.trim().parse::<f64>());
        match (it.next(), it.next()) {
            (Some(Ok(a)), Some(Ok(b))) => out.push((a, b)),
            _ => bail!("{}: line {}: expected two numbers", path.display(), k + 1),
        }
    }
    Ok(out)
}

/// Leading-edge position [m] of the fluid on the bed: the largest x of a
/// particle that has another particle within 2 dx (drops that left the
/// front are not the front).
pub fn front_position(f: &Frame, dx: f64) -> f64 {
    let mut idx: Vec<usize> = (0..f.x.len()).collect();
    idx.sort_by(|&a, &b| f.x[b].total_cmp(&f.x[a]));
    for (k, &i) in idx.iter().enumerate() {
        let near = idx[k + 1..]
            .iter()
            .take_while(|&&j| f.x[i] - f.x[j] < 2.0 * dx)
            .any(|&j| (f.y[i] - f.y[j]).abs() < 2.0 * dx);
        if near {
            return f.x[i];
        }
    }
    f.x.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
}

fn dam_break(frames: &[Frame], dx: f64, g: f64, a: f64, data_dir: &Path) -> Result<Vec<Score>> {
    let reference = read_reference(&data_dir.join("martin_moyce_1952.csv"))?;
    let scale = (2.0 * g / a).sqrt();
    let series: Vec<(f64, f64)> = frames
        .iter()
        .map(|f| (f.t * scale, front_position(f, dx) / a))
        .collect();
    let points: Vec<(f64, f64)> = reference
        .iter()
        .copied()
        .filter(|(t, _)| (0.8..=2.6).contains(t))
        .collect();
    let Some((abs, signed)) = front_errors(&series, &points, 0.0) else {
        bail!("dam break: the run does not cover 0.8 <= T <= 2.5");
    };
    let (lag, after_lag) = release_lag(&series, &points);
    Ok(vec![
        score("front 0.8<=T<=2.5", abs),
        score("front bias", signed),
        score("front release lag [T]", lag),
        score("front after lag", after_lag),
    ])
}

/// Mean |Z - Z_ref| / Z_ref and its signed mean over the reference points,
/// the run's front taken at T - `lag`; None if no point is covered.
fn front_errors(series: &[(f64, f64)], points: &[(f64, f64)], lag: f64) -> Option<(f64, f64)> {
    let (mut abs_sum, mut signed_sum, mut n) = (0.0, 0.0, 0);
    for &(t_ref, z_ref) in points {
        let Some(z) = interpolate(series, t_ref - lag) else {
            continue;
        };
        abs_sum += ((z - z_ref) / z_ref).abs();
        signed_sum += (z - z_ref) / z_ref;
        n += 1;
    }
    (n > 0).then(|| (abs_sum / n as f64, signed_sum / n as f64))
}

/// The delay of the experiment's release, in T: the lag in [0, 0.5] (steps
/// of 0.005) that brings the run's front nearest the reference points, with
/// the mean error that is left. The real column's gate takes a finite time
/// to clear it, the model's column starts at once.
fn release_lag(series: &[(f64, f64)], points: &[(f64, f64)]) -> (f64, f64) {
    (0..=100)
        .map(|k| 0.005 * k as f64)
        .filter_map(|lag| front_errors(series, points, lag).map(|(abs, _)| (lag, abs)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((f64::NAN, f64::NAN))
}

fn interpolate(series: &[(f64, f64)], t: f64) -> Option<f64> {
    series.windows(2).find(|w| w[0].0 <= t && t <= w[1].0).map(|w| {
        let s = (t - w[0].0) / (w[1].0 - w[0].0);
        w[0].1 + s * (w[1].1 - w[0].1)
    })
}

/// One row of `summary.csv`.
#[derive(Debug, Clone)]
pub struct SummaryRow {
    /// Case name.
    pub case: String,
    /// Spacing [m].
    pub spacing: f64,
    /// Fluid particles.
    pub particles: f64,
    /// Steps.
    pub steps: u64,
    /// Wall time of the step loop [s].
    pub wall_s: f64,
    /// Metric.
    pub metric: String,
    /// Error.
    pub error: f64,
    /// Observed order against the next coarser spacing (None for the coarsest).
    pub order: Option<f64>,
}

/// Fill in observed orders log(e_coarse/e_fine)/log(dx_coarse/dx_fine).
pub fn observed_orders(rows: &mut [SummaryRow]) {
    for k in 0..rows.len() {
        let prev = (0..k).rev().find(|&j| {
            rows[j].case == rows[k].case && rows[j].metric == rows[k].metric && rows[j].spacing > rows[k].spacing
        });
        rows[k].order = prev.map(|j| (rows[j].error / rows[k].error).ln() / (rows[j].spacing / rows[k].spacing).ln());
    }
}

/// Rows of a `summary.csv` written by [`summary_csv`]; `Err` names the line.
pub fn parse_summary_csv(text: &str) -> Result<Vec<SummaryRow>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == "case,spacing,particles,steps,wall_s,metric,error,order" => {}
        _ => return Err("line 1: not a validation summary (header case,spacing,...,order)".into()),
    }
    let mut rows = Vec::new();
    for (k, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let bad = |what: &str| format!("line {}: {what}", k + 1);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 8 {
            return Err(bad(&format!("{} fields, expected 8", f.len())));
        }
        let num = |i: usize, name: &str| {
            f[i].trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("{name} `{}` is not a number", f[i])))
        };
        rows.push(SummaryRow {
            case: f[0].to_string(),
            spacing: num(1, "spacing")?,
            particles: num(2, "particles")?,
            steps: f[3]
                .trim()
                .parse()
                .map_err(|_| bad(&format!("steps `{}` is not a count", f[3])))?,
            wall_s: num(4, "wall_s")?,
            metric: f[5].to_string(),
            error: num(6, "error")?,
            order: None,
        });
    }
    Ok(rows)
}

/// The rows of an earlier summary with those of a new ladder run put in:
/// every (case, spacing) the new run scored replaces all of its old rows, the
/// others are kept. Cases in the order they first appear (old, then new),
/// each coarse to fine, so that [`observed_orders`] finds the coarser rung.
pub fn merge_summary(old: Vec<SummaryRow>, new: Vec<SummaryRow>) -> Vec<SummaryRow> {
    let replaced = |r: &SummaryRow| new.iter().any(|n| n.case == r.case && n.spacing == r.spacing);
    let mut rows: Vec<SummaryRow> = old.into_iter().filter(|r| !replaced(r)).collect();
    rows.extend(new);
    let mut cases: Vec<String> = Vec::new();
    for r in &rows {
        if !cases.contains(&r.case) {
            cases.push(r.case.clone());
        }
    }
    let rank = |c: &str| cases.iter().position(|x| x == c).unwrap_or(usize::MAX);
    // A stable sort keeps each rung's metrics in the order they were scored.
    rows.sort_by(|a, b| rank(&a.case).cmp(&rank(&b.case)).then(b.spacing.total_cmp(&a.spacing)));
    // Every row's order is set again, the kept ones' too.
    observed_orders(&mut rows);
    rows
}

/// `summary.csv` text.
pub fn summary_csv(rows: &[SummaryRow]) -> String {
    let mut s = String::from("case,spacing,particles,steps,wall_s,metric,error,order\n");
    for r in rows {
        let order = r.order.map_or(String::new(), |o| format!("{o:.2}"));
        s.push_str(&format!(
            "{},{},{:.0},{},{:.2},{},{:.4e},{}\n",
            r.case, r.spacing, r.particles, r.steps, r.wall_s, r.metric, r.error, order
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(case: &str, spacing: f64, metric: &str, error: f64) -> SummaryRow {
        SummaryRow {
            case: case.into(),
            spacing,
            particles: 100.0,
            steps: 10,
            wall_s: 1.5,
            metric: metric.into(),
            error,
            order: None,
        }
    }

    #[test]
    fn a_summary_reads_back_what_it_wrote() {
        let mut rows = vec![row("a", 0.02, "depth", 0.04), row("a", 0.01, "depth", 0.01)];
        observed_orders(&mut rows);
        let back = parse_summary_csv(&summary_csv(&rows)).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!((back[1].case.as_str(), back[1].spacing, back[1].steps), ("a", 0.01, 10));
        assert_eq!(back[1].metric, "depth");
        assert!((back[1].error - 0.01).abs() < 1e-12);
        let e = parse_summary_csv("case,spacing,particles,steps,wall_s,metric,error,order\na,0.01,1,2,3,m,x,\n")
            .unwrap_err();
        assert!(e.starts_with("line 2: error `x`"), "{e}");
        assert!(parse_summary_csv("x,y\n").unwrap_err().starts_with("line 1"));
    }

    #[test]
    fn a_partial_ladder_run_replaces_only_its_own_rungs() {
        let old = vec![
            row("a", 0.02, "depth", 0.04),
            row("a", 0.01, "depth", 0.01),
            row("b", 0.02, "front", 0.3),
            row("b", 0.02, "lag", 0.2),
        ];
        // b rerun at its coarse rung with one metric gone; a new case c.
        let new = vec![row("b", 0.02, "front", 0.1), row("c", 0.05, "x", 1.0)];
        let rows = merge_summary(old, new);
        let keys: Vec<(&str, f64, &str)> = rows
            .iter()
            .map(|r| (r.case.as_str(), r.spacing, r.metric.as_str()))
            .collect();
        assert_eq!(
            keys,
            vec![
                ("a", 0.02, "depth"),
                ("a", 0.01, "depth"),
                ("b", 0.02, "front"),
                ("c", 0.05, "x")
            ]
        );
        assert!((rows[2].error - 0.1).abs() < 1e-12);
        // Orders recomputed: a's fine rung is second order against its coarse one.
        assert!((rows[1].order.unwrap() - 2.0).abs() < 1e-9);
        assert!(rows[0].order.is_none() && rows[2].order.is_none());
    }

    #[test]
    fn poiseuille_series_limits() {
        let (l, f, nu) = (1e-3, 2e-4, 1e-6);
        // At rest at t = 0, parabolic with u_max = F L^2 / (8 nu) at steady state.
        assert!(poiseuille_exact(0.5 * l, 0.0, l, f, nu).abs() < 1e-8 * 2.5e-5);
        assert!((poiseuille_exact(0.5 * l, 100.0, l, f, nu) - 2.5e-5).abs() < 1e-12);
    }

    #[test]
    fn line_fit_recovers_a_line() {
        let pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 3.0 - 2.0 * i as f64)).collect();
        let (a, b) = line_fit(&pts);
        assert!((a - 3.0).abs() < 1e-12 && (b + 2.0).abs() < 1e-12);
    }

    #[test]
    fn release_lag_recovers_a_delayed_reference() {
        // A front Z = 1 + T^2 / 2 against a reference released 0.2 later.
        let series: Vec<(f64, f64)> = (0..400)
            .map(|k| 0.01 * k as f64)
            .map(|t| (t, 1.0 + 0.5 * t * t))
            .collect();
        let points: Vec<(f64, f64)> = [0.9, 1.3, 2.0, 2.5]
            .iter()
            .map(|&t: &f64| (t, 1.0 + 0.5 * (t - 0.2) * (t - 0.2)))
            .collect();
        let (abs, signed) = front_errors(&series, &points, 0.0).unwrap();
        assert!(abs > 0.1 && (signed - abs).abs() < 1e-12, "{abs} {signed}");
        let (lag, left) = release_lag(&series, &points);
        assert!((lag - 0.2).abs() < 1e-9 && left < 1e-3, "{lag} {left}");
    }

    #[test]
    fn front_ignores_a_lone_drop() {
        let mut f = Frame::default();
        for i in 0..10 {
            f.x.push(i as f64 * 0.01);
            f.y.push(0.005);
        }
        f.x.push(0.5);
        f.y.push(0.005);
        assert!((front_position(&f, 0.01) - 0.09).abs() < 1e-12);
    }
}
