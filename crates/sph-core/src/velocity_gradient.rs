//! Velocity gradient and strain rate of every fluid particle, for the
//! turbulence models (paper Eq. 3 and 4).
//!
//! G_i = sum_j V_j (v_j - v_i) (L_i gradW_ij)^T with the renormalised
//! gradient, exact for a linear velocity field. It uses the viscous image
//! velocity, so a no-slip wall shows its shear. Alongside it comes the plain
//! SPH gradient of the constant one, Gamma_i = sum_j V_j gradW_ij, which
//! vanishes in the interior and grows near a free surface (the mixing
//! length's damping reads it).
//!
//! The step loop gets both from the fused pair pass (`rates`, as A_i L_i^T
//! with A_i the uncorrected sum); [`velocity_gradients`] here is the plain
//! stand-alone loop, kept as the reference the fused pass is tested against.

use crate::math::{Mat2, Real};

/// Velocity gradient of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityGradient {
    /// G = dv_a/dx_b [1/s].
    pub gradient: Mat2,
    /// |sum_j V_j gradW_ij| [1/m].
    pub unity_gradient: Real,
}

impl Default for VelocityGradient {
    fn default() -> Self {
        Self {
            gradient: Mat2::zeros(),
            unity_gradient: 0.0,
        }
    }
}

impl VelocityGradient {
    /// Rate-of-strain tensor S = (G + G^T) / 2 [1/s].
    pub fn strain(&self) -> Mat2 {
        0.5 * (self.gradient + self.gradient.transpose())
    }

    /// Strain-rate magnitude |S| = sqrt(2 S:S) [1/s].
    pub fn strain_magnitude(&self) -> Real {
        let s = self.strain();
        (2.0 * (s[(0, 0)].powi(2) + s[(1, 1)].powi(2) + 2.0 * s[(0, 1)].powi(2))).sqrt()
    }
}

/// The stand-alone loop, the reference of the fused pass's tests.
#[cfg(test)]
pub mod reference {
    use rayon::prelude::*;

    use super::VelocityGradient;
    use crate::kernel::WendlandC2;
    use crate::math::{Mat2, Real, Vec2};
    use crate::neighbours::NeighbourList;
    use crate::renormalise::correction_from_moment;

    /// Inputs of the stand-alone pass.
    pub struct GradientInput<'a> {
        /// Positions [m], images included.
        pub pos: &'a [Vec2],
        /// Viscous velocities [m/s] (images: the no-slip ghost velocity).
        pub vel_visc: &'a [Vec2],
        /// Densities [kg/m^3].
        pub rho: &'a [Real],
        /// Masses [kg/m].
        pub mass: &'a [Real],
        /// Neighbour lists.
        pub nl: &'a NeighbourList,
        /// Kernel.
        pub kernel: &'a WendlandC2,
    }

    /// Reference loop: fill `out[i]` and `correction[i]` (L_i) for every particle with a
    /// neighbour list.
    pub fn velocity_gradients(input: &GradientInput, out: &mut [VelocityGradient], correction: &mut [Mat2]) {
        let k = input.kernel;
        out.par_iter_mut()
            .zip(correction.par_iter_mut())
            .enumerate()
            .for_each(|(i, (o, l_out))| {
                let (xi, vi) = (input.pos[i], input.vel_visc[i]);
                let mut a = Mat2::zeros();
                let mut m = Mat2::zeros();
                let mut unity = Vec2::zeros();
                for &j in input.nl.of(i) {
                    let j = j as usize;
                    let r = xi - input.pos[j];
                    let r_sq = r.norm_squared();
                    if r_sq >= k.support_sq() {
                        continue;
                    }
                    let vol = input.mass[j] / input.rho[j];
                    let f = k.gradient_factor(r_sq.sqrt());
                    let grad = r * f;
                    a += vol * (input.vel_visc[j] - vi) * grad.transpose();
                    // M_i = sum_j V_j gradW_ij (x_j - x_i)^T, as in `renormalise`.
                    m -= (vol * f) * (r * r.transpose());
                    unity += vol * grad;
                }
                let l = correction_from_moment(m);
                *l_out = l;
                *o = VelocityGradient {
                    gradient: a * l.transpose(),
                    unity_gradient: unity.norm(),
                };
            });
    }
}
