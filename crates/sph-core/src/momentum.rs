//! Momentum equation (paper Eq. 1): the symmetric, momentum-conserving
//! pressure term of Monaghan (1992) with the plain kernel gradient, the
//! laminar viscous term and an optional Monaghan artificial viscosity.

use crate::math::{Real, Vec2};

/// Regularisation eta^2 / h^2 of the viscous terms' 1 / (r^2 + eta^2).
/// Morris et al. use 0.01, which lowers a nearest-neighbour term by
/// r^2 / (r^2 + eta^2) = 0.978 at h = 1.5 spacings: Poiseuille ran 1.8 %
/// too fast at the steady state at every resolution. With the Wendland
/// kernel r . gradW / r^2 is finite at r = 0, so the term needs almost no
/// regularisation; 1e-4 keeps the bias below 0.02 %. (The artificial
/// viscosity keeps 0.01: its (v . r) / (r^2 + eta^2) grows as 1 / r.)
pub const VISCOUS_ETA_SQ: Real = 1e-4;

/// Pressure acceleration of i due to j [m/s^2]:
/// -m_j (p_i/rho_i^2 + p_j/rho_j^2) gradW_ij, with `p_over_rho2` = p/rho^2.
#[inline]
pub fn pressure_acceleration(mass_j: Real, p_over_rho2_i: Real, p_over_rho2_j: Real, grad: Vec2) -> Vec2 {
    -mass_j * (p_over_rho2_i + p_over_rho2_j) * grad
}

/// Viscous acceleration of i due to j [m/s^2] (Morris et al. 1997 with the
/// eddy viscosity of paper Eq. 1):
/// V_j (mu_i + mu_j) / rho_i F_ij r^2 / (r^2 + eta^2) v_ij, with mu = rho
/// (nu + nu_T) the dynamic viscosity, V_j = m_j / rho_j, and F the kernel's
/// gradient factor (gradW = F r, F < 0). `mu_sum` is mu_i + mu_j.
#[inline]
pub fn viscous_acceleration(
    vol_j: Real,
    mu_sum: Real,
    inv_rho_i: Real,
    r_sq: Real,
    f: Real,
    eta_sq: Real,
    vel_ij: Vec2,
) -> Vec2 {
    (vol_j * mu_sum * inv_rho_i * f * r_sq / (r_sq + eta_sq)) * vel_ij
}

/// Monaghan (1992) artificial viscosity, active only for approaching pairs:
/// -m_j Pi_ij gradW_ij with Pi_ij = -alpha c0 h (v_ij.r_ij)/(r_ij^2+0.01h^2) / rho_ij.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn artificial_viscous_acceleration(
    mass_j: Real,
    alpha_c0_h: Real,
    rho_i: Real,
    rho_j: Real,
    vel_ij: Vec2,
    rij: Vec2,
    r_sq: Real,
    eta_sq: Real,
    grad: Vec2,
) -> Vec2 {
    // Branch-free (whether a pair approaches is a coin toss the branch
    // predictor loses) and one division:
    // Pi_ij = -2 alpha c0 h min(v.r, 0) / ((r^2 + eta^2)(rho_i + rho_j)).
    let vr = vel_ij.dot(&rij).min(0.0);
    let pi = -2.0 * alpha_c0_h * vr / ((r_sq + eta_sq) * (rho_i + rho_j));
    -mass_j * pi * grad
}
