//! Momentum equation (paper Eq. 1): the symmetric, momentum-conserving
//! pressure term of Monaghan (1992) with the plain kernel gradient, the
//! laminar viscous term and an optional Monaghan artificial viscosity.
//!
//! Each term is written as the coefficient of a pair, which the symmetric
//! pair pass (`rates`) evaluates once and applies to both particles: the
//! pressure and artificial viscosity give i the acceleration
//! -m_j c_ij gradW_ij and j the opposite +m_i c_ij gradW_ij (equal and
//! opposite forces m_i m_j c_ij gradW_ij); the viscous term gives i
//! V_j / rho_i mu_ij v_ij and j -V_i / rho_j mu_ij v_ij.

use crate::math::{Real, Vec2};

/// Regularisation eta^2 / h^2 of the viscous terms' 1 / (r^2 + eta^2).
/// Morris et al. use 0.01, which lowers a nearest-neighbour term by
/// r^2 / (r^2 + eta^2) = 0.978 at h = 1.5 spacings: Poiseuille ran 1.8 %
/// too fast at the steady state at every resolution. With the Wendland
/// kernel r . gradW / r^2 is finite at r = 0, so the term needs almost no
/// regularisation; 1e-4 keeps the bias below 0.02 %. (The artificial
/// viscosity keeps 0.01: its (v . r) / (r^2 + eta^2) grows as 1 / r.)
pub const VISCOUS_ETA_SQ: Real = 1e-4;

/// Pressure coefficient of a pair, p_i/rho_i^2 + p_j/rho_j^2, from the
/// particles' p/rho^2: i gets -m_j c gradW_ij.
#[inline]
pub fn pressure_coefficient(p_over_rho2_i: Real, p_over_rho2_j: Real) -> Real {
    p_over_rho2_i + p_over_rho2_j
}

/// Viscous coefficient of a pair (Morris et al. 1997 with the eddy
/// viscosity of paper Eq. 1): (mu_i + mu_j) F_ij r^2 / (r^2 + eta^2), with
/// mu = rho (nu + nu_T) the dynamic viscosity and F the kernel's gradient
/// factor (gradW = F r, F < 0); `reciprocal` is 1 / (r^2 + eta^2), which
/// the pair loop shares with other terms. i gets V_j / rho_i times it
/// times v_ij.
#[inline]
pub fn viscous_coefficient(mu_sum: Real, r_sq: Real, f: Real, reciprocal: Real) -> Real {
    mu_sum * f * r_sq * reciprocal
}

/// Monaghan (1992) artificial viscosity Pi_ij, active only for approaching
/// pairs: Pi_ij = -alpha c0 h (v_ij.r_ij)/(r_ij^2+0.01h^2) / rho_ij, added to
/// the pressure coefficient, with rho_ij the mean density; `reciprocal`
/// is 1 / ((r^2 + 0.01 h^2)(rho_i + rho_j)), so that
/// Pi_ij = -2 alpha c0 h min(v.r, 0) reciprocal. Branch-free: whether a
/// pair approaches is a coin toss the branch predictor loses.
#[inline]
pub fn artificial_viscosity(alpha_c0_h: Real, vel_ij: Vec2, rij: Vec2, reciprocal: Real) -> Real {
    -2.0 * alpha_c0_h * vel_ij.dot(&rij).min(0.0) * reciprocal
}
