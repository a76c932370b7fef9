//! Wendland C2 kernel in two dimensions (Wendland 1995), support radius 2h.
//!
//! W(q) = 7 / (4 pi h^2) (1 - q/2)^4 (2q + 1), q = r / h, 0 <= q <= 2.

use wide::{f32x8, f64x4, CmpLt};

use crate::math::{Real, Vec2};

/// The 2D Wendland C2 kernel for a fixed smoothing length `h` [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WendlandC2 {
    h: Real,
    inv_h: Real,
    alpha: Real,
    support_sq: Real,
}

impl WendlandC2 {
    /// Kernel with smoothing length `h` [m] (support radius `2h`).
    pub fn new(h: Real) -> Self {
        assert!(h > 0.0 && h.is_finite(), "smoothing length must be positive");
        Self {
            h,
            inv_h: 1.0 / h,
            alpha: 7.0 / (4.0 * std::f64::consts::PI * h * h),
            support_sq: 4.0 * h * h,
        }
    }

    /// Smoothing length h [m].
    pub fn h(&self) -> Real {
        self.h
    }

    /// Support radius 2h [m].
    pub fn support(&self) -> Real {
        2.0 * self.h
    }

    /// Square of the support radius [m^2].
    pub fn support_sq(&self) -> Real {
        self.support_sq
    }

    /// W(r) [1/m^2]; zero outside the support.
    #[inline]
    pub fn value(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        let a2 = a * a;
        self.alpha * a2 * a2 * (2.0 * q + 1.0)
    }

    /// F(r) = (dW/dr) / r [1/m^4], so that grad_i W(x_i - x_j) = F(r) (x_i - x_j).
    /// Finite at r = 0 (Wendland C2 has no cusp) and negative inside the support.
    #[inline]
    pub fn gradient_factor(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        -5.0 * self.alpha * a * a * a * self.inv_h * self.inv_h
    }

    /// Value and gradient factor from the squared distance, the form the
    /// interaction loops use (one square root per pair).
    #[inline]
    pub fn value_and_gradient_factor(&self, r_sq: Real) -> (Real, Real) {
        let q = r_sq.sqrt() * self.inv_h;
        if q >= 2.0 {
            return (0.0, 0.0);
        }
        let a = 1.0 - 0.5 * q;
        let a3 = a * a * a;
        (
            self.alpha * a3 * a * (2.0 * q + 1.0),
            -5.0 * self.alpha * a3 * self.inv_h * self.inv_h,
        )
    }

    /// [`Self::value_and_gradient_factor`] of four squared distances at
    /// once, in the lanes of one vector register (the pair loop's lanes),
    /// the support a mask instead of a branch.
    #[inline(always)]
    pub fn values_and_gradient_factors(&self, r_sq: f64x4) -> (f64x4, f64x4) {
        let q = r_sq.sqrt() * self.inv_h;
        let inside = q.cmp_lt(f64x4::splat(2.0));
        let a = 1.0 - 0.5 * q;
        let a3 = a * a * a;
        let w = self.alpha * a3 * a * (2.0 * q + 1.0);
        let f = -5.0 * self.alpha * a3 * self.inv_h * self.inv_h;
        (inside.blend(w, f64x4::ZERO), inside.blend(f, f64x4::ZERO))
    }

    /// [`Self::values_and_gradient_factors`] of eight squared distances in
    /// single precision (the single-precision lanes).
    #[inline(always)]
    pub fn values_and_gradient_factors_f32(&self, r_sq: f32x8) -> (f32x8, f32x8) {
        let q = r_sq.sqrt() * (self.inv_h as f32);
        let inside = q.cmp_lt(f32x8::splat(2.0));
        let a = 1.0 - 0.5 * q;
        let a3 = a * a * a;
        let w = (self.alpha as f32) * a3 * a * (2.0 * q + 1.0);
        let f = (-5.0 * self.alpha * self.inv_h * self.inv_h) as f32 * a3;
        (inside.blend(w, f32x8::ZERO), inside.blend(f, f32x8::ZERO))
    }

    /// grad_i W(x_i - x_j) for the separation `rij = x_i - x_j`.
    #[inline]
    pub fn gradient(&self, rij: Vec2) -> Vec2 {
        rij * self.gradient_factor(rij.norm())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lane form gives the scalar form's value and gradient factor to
    /// the bit, zero outside the support included.
    #[test]
    fn lanes_equal_the_scalar_kernel() {
        let k = WendlandC2::new(0.015);
        let r_sq: [Real; 8] = [
            0.0,
            1e-6,
            2.5e-4,
            8.9e-4,
            k.support_sq(),
            2.0 * k.support_sq(),
            1e-5,
            3e-4,
        ];
        for four in r_sq.chunks(4) {
            let (w, f) = k.values_and_gradient_factors(f64x4::new(four.try_into().unwrap()));
            let (w, f) = (w.to_array(), f.to_array());
            for l in 0..4 {
                assert_eq!((w[l], f[l]), k.value_and_gradient_factor(four[l]), "r^2 = {}", four[l]);
            }
        }
        let (w, f) = k.values_and_gradient_factors(f64x4::new([r_sq[4], r_sq[5], 0.0, 0.0]));
        assert_eq!((&w.to_array()[..2], &f.to_array()[..2]), (&[0.0; 2][..], &[0.0; 2][..]));
    }

    /// Integral of W over the plane, by polar quadrature: must be 1.
    #[test]
    fn normalised_to_one() {
        let k = WendlandC2::new(0.015);
        let n = 20_000;
        let dr = k.support() / n as f64;
        let integral: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                2.0 * std::f64::consts::PI * r * k.value(r) * dr
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-6, "integral {integral}");
    }

    /// The analytic gradient matches a central finite difference of W.
    #[test]
    fn gradient_matches_finite_difference() {
        let k = WendlandC2::new(0.02);
        for i in 1..40 {
            let r = i as f64 * 0.001;
            let eps = 1e-7;
            let fd = (k.value(r + eps) - k.value(r - eps)) / (2.0 * eps);
            let an = k.gradient_factor(r) * r;
            assert!((fd - an).abs() < 1e-5 * (1.0 + an.abs()), "r={r} fd={fd} an={an}");
        }
        assert_eq!(k.value(0.04), 0.0);
        assert_eq!(k.gradient_factor(0.041), 0.0);
    }

    /// On a lattice, sum_j V_j W_ij is close to 1 and sum_j V_j gradW_ij vanishes.
    #[test]
    fn lattice_partition_of_unity() {
        let dx = 0.01;
        let k = WendlandC2::new(1.5 * dx);
        let mut sum = 0.0;
        let mut grad = Vec2::zeros();
        for i in -5..=5 {
            for j in -5..=5 {
                let r = Vec2::new(i as f64 * dx + 0.1 * dx, j as f64 * dx);
                sum += dx * dx * k.value(r.norm());
                grad += dx * dx * k.gradient(r);
            }
        }
        assert!((sum - 1.0).abs() < 0.01, "sum {sum}");
        // Relative to the kernel-gradient scale 1/h: a small residual.
        assert!(grad.norm() * k.h() < 0.05, "grad {grad}");
    }
}
