//! Uniform sampling: check, and linear resampling where needed.
//!
//! A series counts as uniformly sampled when every spacing `t[i+1] - t[i]`
//! lies within [`UNIFORM_TOLERANCE`] (relative) of the median spacing. If it
//! does, its spacing is taken as `(t_end - t0) / (N - 1)`. If it
//! does not, it is resampled by linear interpolation onto
//! `t0 + j dt_med, j = 0 ..= floor((t_end - t0) / dt_med)`, with `dt_med`
//! the median spacing, so the record keeps its start, its length and its
//! typical rate.

/// Relative tolerance on the spacing for a series to count as uniform.
pub const UNIFORM_TOLERANCE: f64 = 1e-6;

/// A series on a uniform grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Uniform {
    /// Time of the first sample \[s\].
    pub t0: f64,
    /// Sample spacing \[s\].
    pub dt: f64,
    /// The samples.
    pub value: Vec<f64>,
    /// Whether the input had to be resampled.
    pub resampled: bool,
    /// Smallest and largest spacing of the input \[s\].
    pub spacing_range: (f64, f64),
}

/// Median of the spacings of strictly increasing `t` (at least two samples).
pub fn median_spacing(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    let m = d.len() / 2;
    if d.len() % 2 == 1 {
        d[m]
    } else {
        0.5 * (d[m - 1] + d[m])
    }
}

/// Puts strictly increasing `t` (at least two samples) with values `v` on a
/// uniform grid, resampling linearly if the spacing is not uniform.
pub fn make_uniform(t: &[f64], v: &[f64]) -> Uniform {
    assert!(t.len() >= 2 && t.len() == v.len());
    let dt = median_spacing(t);
    let (lo, hi) = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| (lo.min(d), hi.max(d)));
    let uniform = (hi - dt).abs() <= UNIFORM_TOLERANCE * dt && (dt - lo).abs() <= UNIFORM_TOLERANCE * dt;
    if uniform {
        // The mean spacing is the better estimate of a uniform rate: it does
        // not carry the rounding of one difference.
        return Uniform {
            t0: t[0],
            dt: (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64,
            value: v.to_vec(),
            resampled: false,
            spacing_range: (lo, hi),
        };
    }
    let span = t[t.len() - 1] - t[0];
    let n = (span / dt + 1e-9).floor() as usize + 1;
    let mut value = Vec::with_capacity(n);
    let mut i = 0;
    for j in 0..n {
        let tj = t[0] + j as f64 * dt;
        while i + 2 < t.len() && t[i + 1] < tj {
            i += 1;
        }
        let s = ((tj - t[i]) / (t[i + 1] - t[i])).clamp(0.0, 1.0);
        value.push(v[i] + s * (v[i + 1] - v[i]));
    }
    Uniform {
        t0: t[0],
        dt,
        value,
        resampled: true,
        spacing_range: (lo, hi),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_input_is_kept() {
        let t: Vec<f64> = (0..10).map(|i| 1.0 + 0.1 * i as f64).collect();
        let v: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let u = make_uniform(&t, &v);
        assert!(!u.resampled);
        assert!((u.dt - 0.1).abs() < 1e-12);
        assert_eq!(u.value, v);
    }

    #[test]
    fn jittered_input_is_resampled_linearly() {
        // A ramp v = 2 t sampled unevenly comes back as the same ramp.
        let t = [0.0, 0.1, 0.25, 0.3, 0.4, 0.5, 0.62, 0.7];
        let v: Vec<f64> = t.iter().map(|x| 2.0 * x).collect();
        let u = make_uniform(&t, &v);
        assert!(u.resampled);
        assert!((u.dt - 0.1).abs() < 1e-12);
        assert_eq!(u.value.len(), 8);
        for (j, val) in u.value.iter().enumerate() {
            assert!((val - 2.0 * 0.1 * j as f64).abs() < 1e-12, "{j}: {val}");
        }
        assert!((u.spacing_range.0 - 0.05).abs() < 1e-12);
        assert!((u.spacing_range.1 - 0.15).abs() < 1e-12);
    }

    #[test]
    fn median_of_spacings() {
        assert_eq!(median_spacing(&[0.0, 1.0, 3.0, 4.0]), 1.0);
        assert_eq!(median_spacing(&[0.0, 1.0, 3.0]), 1.5);
    }
}
