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

/// Laminar viscous acceleration of i due to j [m/s^2] in the form of Morris,
/// Fox & Zhu (1997), second-order accurate for the Laplacian:
/// m_j (mu_i + mu_j)/(rho_i rho_j) (r_ij . gradW_ij)/(r_ij^2 + 0.01 h^2) v_ij,
/// with mu = rho nu. `f` is the kernel gradient factor (gradW = f r).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn laminar_viscous_acceleration(
    mass_j: Real,
    nu: Real,
    rho_i: Real,
    rho_j: Real,
    r_sq: Real,
    f: Real,
    eta_sq: Real,
    vel_ij: Vec2,
) -> Vec2 {
    eddy_viscous_acceleration(mass_j, nu, nu, rho_i, rho_j, r_sq, f, eta_sq, vel_ij)
}

/// Viscous acceleration with a viscosity that varies from particle to
/// particle (laminar plus eddy, nu = nu_L + nu_T) [m^2/s]: the Morris form
/// m_j (mu_i + mu_j)/(rho_i rho_j) (r_ij . gradW_ij)/(r_ij^2 + 0.01 h^2) v_ij
/// with mu = rho nu. It is the SPH divergence of the turbulent stress
/// T = 2 mu_T S of paper Eq. 1 for a divergence-free velocity field,
/// symmetric in i and j (momentum is conserved), and it reads a wall ghost
/// through its source's eddy viscosity and its no-slip velocity alone, with
/// no need to reflect a stress tensor.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn eddy_viscous_acceleration(
    mass_j: Real,
    nu_i: Real,
    nu_j: Real,
    rho_i: Real,
    rho_j: Real,
    r_sq: Real,
    f: Real,
    eta_sq: Real,
    vel_ij: Vec2,
) -> Vec2 {
    let coeff = mass_j * (rho_i * nu_i + rho_j * nu_j) / (rho_i * rho_j) * f * r_sq / (r_sq + eta_sq);
    coeff * vel_ij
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
    let vr = vel_ij.dot(&rij);
    if vr >= 0.0 {
        return Vec2::zeros();
    }
    let pi = -alpha_c0_h * vr / (r_sq + eta_sq) * 2.0 / (rho_i + rho_j);
    -mass_j * pi * grad
}
