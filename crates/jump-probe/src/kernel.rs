//! The Wendland C2 kernel in two dimensions, support radius `2h` (the
//! solver's kernel, DIGEST.md "Numerical set-up").
//!
//! `W(r, h) = 7 / (4 pi h^2) (1 - q/2)^4 (2 q + 1)` for `q = r/h < 2`, zero
//! beyond; it integrates to one over the plane.

use std::f64::consts::PI;

/// Wendland C2 kernel for a fixed smoothing length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wendland2D {
    h: f64,
    norm: f64,
}

impl Wendland2D {
    /// Kernel with smoothing length `h` \[m\] (support `2h`).
    pub fn new(h: f64) -> Self {
        Self {
            h,
            norm: 7.0 / (4.0 * PI * h * h),
        }
    }

    /// Smoothing length \[m\].
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Support radius `2h` \[m\].
    pub fn support(&self) -> f64 {
        2.0 * self.h
    }

    /// `W` at distance `r` \[1/m^2\].
    pub fn w(&self, r: f64) -> f64 {
        let q = r / self.h;
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        let a2 = a * a;
        self.norm * a2 * a2 * (2.0 * q + 1.0)
    }

    /// `W` at squared distance `r2`.
    pub fn w_r2(&self, r2: f64) -> f64 {
        self.w(r2.sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_to_one_and_vanishes_at_the_support() {
        let k = Wendland2D::new(0.015);
        // Midpoint rule on the radial integral 2 pi r W(r) dr.
        let n = 200_000;
        let dr = k.support() / n as f64;
        let total: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                2.0 * PI * r * k.w(r) * dr
            })
            .sum();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        assert_eq!(k.w(k.support()), 0.0);
        assert_eq!(k.w(1.0), 0.0);
        assert!((k.w(0.0) - 7.0 / (4.0 * PI * 0.015 * 0.015)).abs() < 1e-9);
        assert_eq!(k.w_r2(0.01 * 0.01), k.w(0.01));
    }
}
