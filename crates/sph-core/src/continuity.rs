//! Continuity equation with the renormalised kernel gradient (paper Eq. 1):
//! Drho_i/Dt = sum_j m_j (v_i - v_j) . gradW^_ij.

use crate::math::{Real, Vec2};

/// Contribution of neighbour j to Drho_i/Dt [kg/m^3/s] with the gradient
/// `grad` (plain gradW_ij, or L_i gradW_ij; the fused pass applies L_i once
/// per particle instead, see `rates`).
#[inline]
pub fn density_rate(mass_j: Real, vel_ij: Vec2, grad_corrected: Vec2) -> Real {
    mass_j * vel_ij.dot(&grad_corrected)
}
