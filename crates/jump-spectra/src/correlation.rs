//! Pearson correlation of bed pressure and near-bed velocity.
//!
//! For each station `d` that has all three of `p`, `u` and `v`, the samples
//! are aligned on the time stamps that **all three** series share (after
//! spin-up), so the three coefficients `r(p,u)`, `r(p,v)`, `r(u,v)` describe
//! the same instants. Two time stamps count as the same when they differ by
//! less than 1e-6 of the smallest sample spacing of the series involved, which
//! absorbs rounding in hand-written files. The raw samples are used: no
//! resampling, no window.

/// Pearson's r of two equally long samples, computed in two passes
/// (means first) for accuracy. `None` when there are fewer than two pairs,
/// the lengths differ, or either sample is constant.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let (da, db) = (a - mx, b - my);
        sxy += da * db;
        sxx += da * da;
        syy += db * db;
    }
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    Some((sxy / (sxx.sqrt() * syy.sqrt())).clamp(-1.0, 1.0))
}

/// Aligns several series, each given as (sorted times, values), on the time
/// stamps present in all of them. Returns the common times and, per series,
/// the values at those times.
pub fn align(series: &[(&[f64], &[f64])]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut out = vec![Vec::new(); series.len()];
    let mut times = Vec::new();
    if series.is_empty() || series.iter().any(|(t, _)| t.is_empty()) {
        return (times, out);
    }
    let tol = 1e-6 * min_spacing(series);
    let mut idx = vec![0usize; series.len()];
    'outer: loop {
        // The latest of the current heads is the candidate time.
        let mut target = f64::NEG_INFINITY;
        for (s, &i) in series.iter().zip(&idx) {
            target = target.max(s.0[i]);
        }
        // Advance every series to the first time >= target - tol.
        let mut all_match = true;
        for (s, i) in series.iter().zip(idx.iter_mut()) {
            while s.0[*i] < target - tol {
                *i += 1;
                if *i == s.0.len() {
                    break 'outer;
                }
            }
            if s.0[*i] > target + tol {
                all_match = false;
            }
        }
        if all_match {
            times.push(series[0].0[idx[0]]);
            for ((s, i), o) in series.iter().zip(idx.iter_mut()).zip(out.iter_mut()) {
                o.push(s.1[*i]);
                *i += 1;
            }
            if series.iter().zip(&idx).any(|(s, &i)| i == s.0.len()) {
                break;
            }
        }
    }
    (times, out)
}

/// Smallest positive spacing between consecutive times of any series
/// (1 when no series has two samples).
fn min_spacing(series: &[(&[f64], &[f64])]) -> f64 {
    let m = series
        .iter()
        .flat_map(|(t, _)| t.windows(2).map(|w| w[1] - w[0]))
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    if m.is_finite() {
        m
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Deterministic pseudo-random numbers in [-1, 1) (64-bit LCG, top bits).
    fn noise(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    #[test]
    fn exact_linear_relations() {
        let x: Vec<f64> = (0..50).map(|i| (i as f64 * 0.3).sin() + 0.01 * i as f64).collect();
        let up: Vec<f64> = x.iter().map(|v| 3.0 * v + 1.0).collect();
        let down: Vec<f64> = x.iter().map(|v| -0.5 * v + 7.0).collect();
        assert!((pearson(&x, &up).unwrap() - 1.0).abs() < 1e-12);
        assert!((pearson(&x, &down).unwrap() + 1.0).abs() < 1e-12);
    }

    #[test]
    fn correlated_anticorrelated_independent() {
        let n = 5000;
        let base = noise(1, n);
        let other = noise(2, n);
        let small = noise(3, n);
        let corr: Vec<f64> = base.iter().zip(&small).map(|(a, e)| 2.0 * a + 0.05 * e).collect();
        let anti: Vec<f64> = base.iter().zip(&small).map(|(a, e)| -a + 0.05 * e).collect();
        let r_c = pearson(&base, &corr).unwrap();
        let r_a = pearson(&base, &anti).unwrap();
        let r_i = pearson(&base, &other).unwrap();
        assert!(r_c > 0.99, "{r_c}");
        assert!(r_a < -0.99, "{r_a}");
        assert!(r_i.abs() < 0.1, "{r_i}");
    }

    #[test]
    fn known_value() {
        // x = 1..5, y = (2, 1, 4, 3, 5): r = 0.8 exactly.
        let r = pearson(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 1.0, 4.0, 3.0, 5.0]).unwrap();
        assert!((r - 0.8).abs() < 1e-12, "{r}");
    }

    #[test]
    fn undefined_cases() {
        assert_eq!(pearson(&[1.0], &[2.0]), None);
        assert_eq!(pearson(&[1.0, 2.0], &[2.0]), None);
        assert_eq!(pearson(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
    }

    #[test]
    fn align_keeps_only_shared_times() {
        let ta = [0.0, 0.1, 0.2, 0.3, 0.4];
        let tb = [0.1, 0.2 + 1e-12, 0.4, 0.5];
        let tc = [0.0, 0.1, 0.2, 0.35, 0.4];
        let va = [10.0, 11.0, 12.0, 13.0, 14.0];
        let vb = [21.0, 22.0, 24.0, 25.0];
        let vc = [30.0, 31.0, 32.0, 33.5, 34.0];
        let (t, v) = align(&[(&ta, &va), (&tb, &vb), (&tc, &vc)]);
        assert_eq!(t, [0.1, 0.2, 0.4]);
        assert_eq!(v[0], [11.0, 12.0, 14.0]);
        assert_eq!(v[1], [21.0, 22.0, 24.0]);
        assert_eq!(v[2], [31.0, 32.0, 34.0]);
    }

    #[test]
    fn align_disjoint_is_empty() {
        let (t, v) = align(&[(&[0.0, 1.0], &[1.0, 2.0]), (&[0.5, 1.5], &[1.0, 2.0])]);
        assert!(t.is_empty() && v.iter().all(Vec::is_empty));
    }

    proptest! {
        #[test]
        fn r_is_bounded_and_symmetric(
            pairs in proptest::collection::vec((-1e3f64..1e3, -1e3f64..1e3), 2..200)
        ) {
            let (x, y): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
            if let Some(r) = pearson(&x, &y) {
                prop_assert!((-1.0..=1.0).contains(&r));
                let back = pearson(&y, &x).unwrap();
                prop_assert!((r - back).abs() < 1e-12);
            }
        }
    }
}
