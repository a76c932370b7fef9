//! Pressure smoothing of the deviation from hydrostatic pressure
//! (paper Sec. 3, after De Padova et al. 2014 and Sibilla 2008).
//!
//! The filter acts on the piezometric pressure pi = p - rho0 g . x, which is
//! uniform in still water, so hydrostatic pressure is left untouched and only
//! the acoustic noise around it is damped. After a step, every
//! `interval`-th step,
//!   pi_i <- pi_i + alpha (<pi>_i - pi_i),  alpha = min(1, theta c0 dt / h),
//! where <pi>_i = sum_j V_j pi_j W_ij / sum_j V_j W_ij is the Shepard average
//! (i included); the density is then reset from the equation of state so
//! that p and rho stay consistent. Wall images carry the piezometric
//! pressure of their source (their pressure is hydrostatically corrected),
//! so the filter sees no jump at a wall.

use rayon::prelude::*;

use crate::eos::LinearEos;
use crate::kernel::WendlandC2;
use crate::math::{Real, Vec2};
use crate::neighbours::NeighbourList;

/// Parameters of the filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureSmoothing {
    /// theta: strength per acoustic crossing of h [-].
    pub strength: Real,
    /// Apply every `interval` steps (1 = every step).
    pub interval: u32,
}

impl Default for PressureSmoothing {
    fn default() -> Self {
        Self {
            strength: 1.0,
            interval: 1,
        }
    }
}

/// Blend factor alpha for a step `dt` [s], given the interval between applications.
pub fn blend(params: &PressureSmoothing, c0: Real, dt: Real, h: Real) -> Real {
    (params.strength * c0 * dt * params.interval as Real / h).min(1.0)
}

/// Compute the smoothed pressure of every real particle into `out`.
#[allow(clippy::too_many_arguments)]
pub fn smoothed_pressure(
    pos: &[Vec2],
    rho: &[Real],
    p: &[Real],
    mass: &[Real],
    nl: &NeighbourList,
    kernel: &WendlandC2,
    eos: &LinearEos,
    gravity: Vec2,
    alpha: Real,
    out: &mut [Real],
) {
    let w0 = kernel.value(0.0);
    let supp_sq = kernel.support_sq();
    let piezo = |k: usize| p[k] - eos.rho0 * gravity.dot(&pos[k]);
    out.par_iter_mut().enumerate().for_each(|(i, out_p)| {
        let xi = pos[i];
        let pi_i = piezo(i);
        let vi = mass[i] / rho[i] * w0;
        let mut sum = vi * pi_i;
        let mut weight = vi;
        for &j in nl.of(i) {
            let j = j as usize;
            let r_sq = (xi - pos[j]).norm_squared();
            if r_sq >= supp_sq {
                continue;
            }
            let w = mass[j] / rho[j] * kernel.value(r_sq.sqrt());
            sum += w * piezo(j);
            weight += w;
        }
        let smoothed = pi_i + alpha * (sum / weight - pi_i);
        *out_p = smoothed + eos.rho0 * gravity.dot(&xi);
    });
}
