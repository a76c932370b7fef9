//! Validation metrics of the open-channel rungs, from the run's frames.
//!
//! - Uniform supercritical channel (tailwater depth = inflow depth):
//!   `depth x=0.5`, `depth x=1.0` (|<eta - bed> - y_ref| / y_ref, with
//!   y_ref = y1 on a free-slip or no-slip bed, the frictionless reference,
//!   and on a `wall_function` bed the depth of the gradually varied flow
//!   with smooth-wall friction, [`friction_depth`]),
//!   `discharge x=0.5`, `discharge x=1.0` (|<q> - V1 y1| / (V1 y1)),
//!   averaged over 2 s <= t <= 12 s, and `count drift`
//!   (max |N - <N>| / <N> of the fluid particle count after 2 s).
//! - Classical jump (tailwater above the inflow depth), at the station 1 m
//!   downstream of the mean toe (or 0.3 m upstream of the outflow section
//!   if that is nearer), averaged over the frames after 2 s:
//!   `depth 1m past toe` (|<depth> - yt| / yt), `momentum 1m past toe`
//!   (|<M> - M1| / M1, M = sum((u^2 + p / rho0) V) / w the momentum flux
//!   per unit width and density, M1 = V1^2 y1 + g y1^2 / 2 the inflow's:
//!   Belanger's balance itself, which holds wherever the bed is
//!   frictionless), `velocity non-uniformity 1m past toe` (beta - 1, beta =
//!   <sum(u^2 V) / w> <depth> / <q>^2 the momentum coefficient: Belanger
//!   assumes beta = 1 downstream, and with M kept a flow with beta > 1 is
//!   shallower than yt by about (beta - 1) F2^2 / (1 - F2^2)), and `toe
//!   outside` (fraction of frames whose toe is closer than 0.1 m to the
//!   inflow section, or not found before the outflow buffer).
//! - Submerged backward-facing step (`subcritical_inflow` over a drop):
//!   `reattachment length [s]` (x_R / s, reported) and `reattachment vs
//!   7 s` (|x_R / s - 7| / 7), with x_R the distance from the face to where
//!   the near-bed u (particles within 1.5 spacings of the lower bed,
//!   averaged over the frames after 5 s in columns one spacing wide) turns
//!   from upstream to downstream for good ([`reattachment_length`]); 7 +- 1
//!   step heights is the turbulent experiments' value (Eaton & Johnston
//!   1981).
//!
//! The depth at a section is the water's volume in a strip of width
//! w = 2 Sigma over w, sum(V) / w with V = m / rho = rho0 Sigma^2 / rho:
//! on a disordered free surface the highest particle of a column misses the
//! top row in some frames (in the tailwater of the classical jump at
//! 0.01 m it read 2.0 % below the water's volume). The toe's surface of a
//! column of width Sigma is the highest particle plus Sigma/2. The
//! discharge through a section is sum(u V) / w over the same strip, with
//! V = Sigma^2 (every particle's area at start).

use anyhow::{bail, Result};

use crate::case::{BedCondition, Case, SceneSection};
use crate::frames_reader::Frame;
use crate::validation::Score;

const SPIN_UP: f64 = 2.0;
const AVERAGE_END: f64 = 12.0;
/// Spin-up of the backward-facing step [s]: the bubble forms within about
/// 5 s (its length over 5-10 s is that of 10-40 s at 0.010 m).
const STEP_SPIN_UP: f64 = 5.0;
/// Reattachment length of turbulent backward-facing steps [step heights]
/// (Eaton & Johnston 1981: 4.9-8.2 in the experiments reviewed, most 7 +- 1).
const REATTACHMENT_REFERENCE: f64 = 7.0;

/// Reattachment length [m] behind a drop at `step_x` on a lower bed at
/// y = 0: the near-bed u (particles with y < 1.5 dx), averaged over
/// `frames` in columns of width dx from the face to `x_end`, turns from
/// negative to positive for good at the first column whose u is negative
/// and whose next three are positive; x_R is that column's downstream
/// edge minus `step_x`. None if it never does.
pub fn reattachment_length(frames: &[&Frame], step_x: f64, dx: f64, x_end: f64) -> Option<f64> {
    let n = ((x_end - step_x) / dx).floor().max(0.0) as usize;
    let (mut sum, mut count) = (vec![0.0; n], vec![0usize; n]);
    for f in frames {
        for k in 0..f.x.len() {
            let c = (f.x[k] - step_x) / dx;
            if f.y[k] < 1.5 * dx && c >= 0.0 && (c as usize) < n {
                sum[c as usize] += f.u[k];
                count[c as usize] += 1;
            }
        }
    }
    let u: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect();
    (0..n.saturating_sub(3))
        .find(|&i| u[i] < 0.0 && u[i + 1..i + 4].iter().all(|&v| v > 0.0))
        .map(|i| (i + 1) as f64 * dx)
}

fn bed_at(step_x: Option<f64>, step_height: f64, x: f64) -> f64 {
    match step_x {
        Some(xs) if x < xs && step_height > 0.0 => step_height,
        _ => 0.0,
    }
}

/// Free-surface elevation [m] of the column around `x0`, if it has water.
pub fn surface(f: &Frame, x0: f64, dx: f64) -> Option<f64> {
    let top = (0..f.x.len())
        .filter(|&i| (f.x[i] - x0).abs() < 0.5 * dx)
        .map(|i| f.y[i])
        .fold(f64::NEG_INFINITY, f64::max);
    top.is_finite().then_some(top + 0.5 * dx)
}

/// Depth [m] of the water at the section `x0`: the volume of the
/// particles in the strip of width 2 `dx` around it over the strip's width
/// (V = rho0 dx^2 / rho).
pub fn volume_depth(f: &Frame, x0: f64, dx: f64, rho0: f64) -> f64 {
    let w = 2.0 * dx;
    let volume: f64 = (0..f.x.len())
        .filter(|&i| (f.x[i] - x0).abs() < 0.5 * w)
        .map(|i| rho0 * dx * dx / f.rho[i])
        .sum();
    volume / w
}

/// Fluxes per unit width through the section at `x0` over the strip of
/// width 2 `dx` (V = rho0 dx^2 / rho): (depth [m], discharge [m^2/s],
/// sum(u^2 V) / w [m^3/s^2], sum(p / rho0 V) / w [m^3/s^2]).
pub fn section_fluxes(f: &Frame, x0: f64, dx: f64, rho0: f64) -> [f64; 4] {
    let w = 2.0 * dx;
    let mut sums = [0.0; 4];
    for i in (0..f.x.len()).filter(|&i| (f.x[i] - x0).abs() < 0.5 * w) {
        let vol = rho0 * dx * dx / f.rho[i];
        sums[0] += vol;
        sums[1] += f.u[i] * vol;
        sums[2] += f.u[i] * f.u[i] * vol;
        sums[3] += f.p[i] / rho0 * vol;
    }
    sums.map(|s| s / w)
}

/// Discharge per unit width [m^2/s] through the section at `x0`.
pub fn discharge(f: &Frame, x0: f64, dx: f64) -> f64 {
    let w = 2.0 * dx;
    let flux: f64 = (0..f.x.len())
        .filter(|&i| (f.x[i] - x0).abs() < 0.5 * w)
        .map(|i| f.u[i] * dx * dx)
        .sum();
    flux / w
}

/// Jump toe [m]: the first column downstream of the inflow whose depth
/// exceeds y1 + (yt - y1)/4.
pub fn toe(f: &Frame, dx: f64, bed: impl Fn(f64) -> f64, y1: f64, yt: f64, x_end: f64) -> Option<f64> {
    let threshold = y1 + 0.25 * (yt - y1);
    let mut x = 0.5 * dx;
    while x < x_end {
        if let Some(s) = surface(f, x, dx) {
            if s - bed(x) > threshold {
                return Some(x);
            }
        }
        x += dx;
    }
    None
}

/// Depth [m] at `x` [m] of a supercritical stream entering a smooth,
/// horizontal, wide channel at depth `y1` [m] and speed `v1` [m/s]: the
/// gradually varied flow dy/dx = -S_f / (1 - F^2), S_f = u_tau^2 / (g y),
/// with u_tau from the depth-averaged smooth-wall log law
/// U / u_tau = (ln(E y u_tau / nu) - 1) / kappa (kappa = 0.41, E = 9.0),
/// integrated with RK4 in 1 mm steps (backwards for `x` < 0: the depth
/// the stream had `-x` upstream). For T1's stream (y1 = 0.035 m,
/// V1 = 1.93 m/s) the friction factor 8 (u_tau / U)^2 is 0.016 and the
/// depth grows by 3.1 % in 0.5 m and 6.3 % in 1.0 m.
pub fn friction_depth(y1: f64, v1: f64, nu: f64, x: f64) -> f64 {
    const G: f64 = 9.81;
    let q = y1 * v1;
    // The depth mean of the log law, (ln(E y u_tau / nu) - 1) / kappa, is
    // the log law itself at y / e: the wall function's friction velocity.
    let wall = sph_core::WallFunction::smooth(nu, y1);
    let u_tau = |u: f64, y: f64| wall.friction_velocity(u, y / std::f64::consts::E);
    let slope = |y: f64| {
        let u = q / y;
        let ut = u_tau(u, y);
        let f2 = u * u / (G * y);
        -(ut * ut / (G * y)) / (1.0 - f2)
    };
    let steps = (x.abs() / 1e-3).ceil().max(1.0) as usize;
    let h = x / steps as f64;
    let mut y = y1;
    for _ in 0..steps {
        let k1 = slope(y);
        let k2 = slope(y + 0.5 * h * k1);
        let k3 = slope(y + 0.5 * h * k2);
        let k4 = slope(y + h * k3);
        y += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    }
    y
}

/// Depth [m] and velocity [m/s] the smooth-bed stream had `distance` [m]
/// upstream of a section where it is `y` deep at `v` (same discharge):
/// [`friction_depth`] integrated backwards.
pub fn upstream_flow(y: f64, v: f64, nu: f64, distance: f64) -> (f64, f64) {
    let depth = friction_depth(y, v, nu, -distance);
    (depth, y * v / depth)
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Score a channel run.
pub fn score_channel(case: &Case, frames: &[Frame]) -> Result<Vec<Score>> {
    let SceneSection::Channel {
        length,
        step_x,
        step_height,
        inflow_depth: y1,
        inflow_velocity: v1,
        tailwater_depth: yt,
        bed: bed_condition,
        subcritical_inflow,
        ..
    } = &case.scene
    else {
        bail!("{}: not a channel case", case.name);
    };
    let friction = *bed_condition == BedCondition::WallFunction;
    let (y1, v1, yt) = (*y1, *v1, *yt);
    let dx = case.particles.spacing;
    let rho0 = case.fluid.rho0;
    let x_outflow = length - 2.0 * case.particles.h_over_spacing * dx;
    let bed = |x: f64| bed_at(*step_x, *step_height, x);
    // The frames from `spin_up` on; a run that ends before has too few.
    let since = |spin_up: f64| -> Result<Vec<&Frame>> {
        let kept: Vec<&Frame> = frames.iter().filter(|f| f.t >= spin_up - 1e-9).collect();
        if kept.len() < 2 {
            bail!("{}: the run ends before the {spin_up} s spin-up is over", case.name);
        }
        Ok(kept)
    };
    let after = since(SPIN_UP)?;
    let s = |metric: &str, error: f64| Score {
        metric: metric.into(),
        error,
    };
    let mut out = Vec::new();
    if let (true, Some(xs)) = (*subcritical_inflow, step_x.filter(|_| *step_height > 0.0)) {
        let settled = since(STEP_SPIN_UP)?;
        let steps = reattachment_length(&settled, xs, dx, x_outflow - 0.3).map_or(f64::NAN, |x| x / step_height);
        out.push(s("reattachment length [s]", steps));
        out.push(s(
            "reattachment vs 7 s",
            (steps - REATTACHMENT_REFERENCE).abs() / REATTACHMENT_REFERENCE,
        ));
    } else if (yt - y1).abs() <= 0.01 * y1 {
        let window: Vec<&Frame> = after.iter().copied().filter(|f| f.t <= AVERAGE_END + 1e-9).collect();
        for x0 in [0.5, 1.0] {
            let depths: Vec<f64> = window.iter().map(|f| volume_depth(f, x0, dx, rho0)).collect();
            let q: Vec<f64> = window.iter().map(|f| discharge(f, x0, dx)).collect();
            let reference = if friction {
                friction_depth(y1, v1, case.fluid.viscosity, x0)
            } else {
                y1
            };
            out.push(s(
                &format!("depth x={x0:.1}"),
                (mean(&depths) - reference).abs() / reference,
            ));
            out.push(s(
                &format!("discharge x={x0:.1}"),
                (mean(&q) - v1 * y1).abs() / (v1 * y1),
            ));
        }
    } else {
        let toes: Vec<Option<f64>> = after.iter().map(|f| toe(f, dx, bed, y1, yt, x_outflow - 0.1)).collect();
        let outside = toes.iter().filter(|t| t.is_none_or(|x| x < 0.1)).count();
        let found: Vec<f64> = toes.iter().flatten().copied().collect();
        let mean_toe = mean(&found);
        let station = (mean_toe + 1.0).min(x_outflow - 0.3);
        let fluxes: Vec<[f64; 4]> = after.iter().map(|f| section_fluxes(f, station, dx, rho0)).collect();
        let [depth, q, u2, p] = [0, 1, 2, 3].map(|k| mean(&fluxes.iter().map(|s| s[k]).collect::<Vec<_>>()));
        let g = -case.fluid.gravity[1];
        let m1 = v1 * v1 * y1 + 0.5 * g * y1 * y1;
        out.push(s("depth 1m past toe", (depth - yt).abs() / yt));
        out.push(s("momentum 1m past toe", (u2 + p - m1).abs() / m1));
        out.push(s("velocity non-uniformity 1m past toe", u2 * depth / (q * q) - 1.0));
        out.push(s("toe outside", outside as f64 / after.len() as f64));
    }
    let counts: Vec<f64> = after.iter().map(|f| f.x.len() as f64).collect();
    let n_mean = mean(&counts);
    let drift = counts.iter().map(|n| (n - n_mean).abs()).fold(0.0, f64::max) / n_mean;
    out.push(s("count drift", drift));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layer(depth_of: impl Fn(f64) -> f64, dx: f64, length: f64) -> Frame {
        let mut f = Frame::default();
        let mut x = 0.5 * dx;
        while x < length {
            let mut y = 0.5 * dx;
            while y < depth_of(x) {
                f.x.push(x);
                f.y.push(y);
                f.u.push(1.0);
                f.v.push(0.0);
                f.p.push(1000.0 * 9.81 * (depth_of(x) - y));
                f.rho.push(1000.0);
                y += dx;
            }
            x += dx;
        }
        f
    }

    #[test]
    fn friction_depth_follows_the_gradually_varied_flow_of_a_smooth_channel() {
        // Against an explicit Euler integration of the same law in 0.1 mm
        // steps (a different integrator, done apart).
        let (y1, v1, nu) = (0.035, 1.93, 1e-6);
        let y05 = friction_depth(y1, v1, nu, 0.5);
        assert!((y05 / y1 - 1.0313).abs() < 0.001, "{y05}");
        let y10 = friction_depth(y1, v1, nu, 1.0);
        assert!((y10 / y1 - 1.0630).abs() < 0.001, "{y10}");
        assert_eq!(friction_depth(y1, v1, nu, 0.0), y1);
        // A slower stream is closer to critical: it deepens faster.
        assert!(friction_depth(0.05, 1.2, nu, 0.5) / 0.05 > y05 / y1);
        // Backwards: the depth 0.5 m upstream that grows into y1 at the drop.
        let (up, v_up) = upstream_flow(y1, v1, nu, 0.5);
        assert!(up < y1 && (y1 / up - 1.0313).abs() < 0.002, "{up}");
        assert!((up * v_up - y1 * v1).abs() < 1e-15);
        let back = friction_depth(up, v_up, nu, 0.5);
        assert!((back / y1 - 1.0).abs() < 1e-6, "{back}");
    }

    #[test]
    fn reattachment_of_a_constructed_bubble() {
        // A lower bed from x = 0.5 m: near-bed u = -0.1 m/s over 0.5-0.7 m
        // (the bubble), +0.2 m/s beyond. A column that flickers downstream
        // inside the bubble (0.55 m) does not end it, and an isolated
        // upstream-going column further on (0.9 m, a passing eddy) does not
        // move the reattachment: x_R = 0.20 m.
        let dx = 0.01;
        let mut f = layer(|_| 0.1, dx, 1.5);
        let column = |x: f64, at: f64| x > at && x < at + dx;
        for k in 0..f.x.len() {
            let x = f.x[k];
            f.u[k] = if x < 0.5 || column(x, 0.55) {
                0.5
            } else if x < 0.7 || column(x, 0.9) {
                -0.1
            } else {
                0.2
            };
        }
        let xr = reattachment_length(&[&f, &f], 0.5, dx, 1.4).unwrap();
        assert!((xr - 0.20).abs() < 1e-9, "{xr}");
        // No reverse flow at all: no bubble.
        let plain = layer(|_| 0.1, dx, 1.5);
        assert_eq!(reattachment_length(&[&plain], 0.5, dx, 1.4), None);
        // The repository's rung scores it in step heights against 7, from
        // the frames after its 5 s spin-up.
        let case = crate::case::load_repo_case("validation/backward_step.toml", &[]).unwrap();
        let frames: Vec<Frame> = [4.0, 6.0, 7.0].iter().map(|&t| Frame { t, ..f.clone() }).collect();
        let scores = score_channel(&case, &frames).unwrap();
        let get = |m: &str| scores.iter().find(|s| s.metric == m).unwrap().error;
        assert!((get("reattachment length [s]") - 0.20 / 0.032).abs() < 1e-9);
        assert!((get("reattachment vs 7 s") - (7.0 - 6.25) / 7.0).abs() < 1e-9);
    }

    #[test]
    fn surface_discharge_and_toe_of_a_constructed_jump() {
        let dx = 0.01;
        let f = layer(|x| if x < 0.6 { 0.04 } else { 0.15 }, dx, 1.5);
        assert!((surface(&f, 0.3, dx).unwrap() - 0.04).abs() < 1e-9);
        assert!((surface(&f, 1.0, dx).unwrap() - 0.15).abs() < 1e-9);
        // u = 1 m/s over 4 rows of area dx^2 in a strip of 2 columns.
        assert!((discharge(&f, 0.3, dx) - 0.04).abs() < 1e-9);
        let t = toe(&f, dx, |_| 0.0, 0.04, 0.15, 1.4).unwrap();
        assert!((t - 0.605).abs() < dx, "toe {t}");
    }

    #[test]
    fn section_fluxes_of_a_hydrostatic_layer_are_its_depth_discharge_and_momentum() {
        // 15 rows at u = 1 m/s with hydrostatic pressure: the midpoint rule
        // is exact for the linear pressure, so M = U^2 y + g y^2 / 2.
        let dx = 0.01;
        let f = layer(|_| 0.15, dx, 1.0);
        let [depth, q, u2, p] = section_fluxes(&f, 0.5, dx, 1000.0);
        assert!((depth - 0.15).abs() < 1e-12, "{depth}");
        assert!((volume_depth(&f, 0.5, dx, 1000.0) - depth).abs() < 1e-15);
        assert!((q - 0.15).abs() < 1e-12 && (u2 - 0.15).abs() < 1e-12, "{q} {u2}");
        assert!((p - 0.5 * 9.81 * 0.15 * 0.15).abs() < 1e-12, "{p}");
        // Denser water fills less volume: 1 % denser, 1 % shallower.
        let mut dense = f.clone();
        dense.rho.iter_mut().for_each(|r| *r = 1010.0);
        let shallower = volume_depth(&dense, 0.5, dx, 1000.0);
        assert!((shallower - 0.15 / 1.01).abs() < 1e-12, "{shallower}");
        // A missing top particle lowers the highest-particle surface by a
        // row but the volume depth by half a row (the strip is 2 columns).
        let mut gap = f.clone();
        let top = (0..gap.x.len())
            .filter(|&i| (gap.x[i] - 0.505).abs() < 1e-9)
            .max_by(|&a, &b| gap.y[a].total_cmp(&gap.y[b]))
            .unwrap();
        for c in [&mut gap.x, &mut gap.y, &mut gap.u, &mut gap.v, &mut gap.p, &mut gap.rho] {
            c.remove(top);
        }
        assert!((surface(&gap, 0.505, dx).unwrap() - 0.14).abs() < 1e-9);
        assert!((volume_depth(&gap, 0.5, dx, 1000.0) - 0.145).abs() < 1e-12);
    }
}
