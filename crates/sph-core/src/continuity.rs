//! Continuity equation with the renormalised kernel gradient (paper Eq. 1):
//! Drho_i/Dt = sum_j m_j (v_i - v_j) . gradW^_ij.
//!
//! A pair's v_ij . gradW_ij is the same seen from j (both factors change
//! sign): i gains m_j times it and j m_i times it (the reference pass of
//! `rates` takes it once for both; the gather computes it from each side); with
//! renormalisation L_i is applied once per particle to the sum
//! B_i = sum_j m_j v_ij gradW_ij^T (see `rates`).

use crate::math::{Real, Vec2};

/// v_ij . gradW_ij [1/s]: Drho_i/Dt gains m_j times it, Drho_j/Dt m_i times it.
#[inline]
pub fn divergence_term(vel_ij: Vec2, grad: Vec2) -> Real {
    vel_ij.dot(&grad)
}
