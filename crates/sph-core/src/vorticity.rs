//! Vorticity omega = dv/dx - du/dy [1/s] from renormalised velocity gradients.

use rayon::prelude::*;

use crate::kernel::WendlandC2;
use crate::math::{Real, Vec2};
use crate::neighbours::NeighbourList;
use crate::renormalise::{correction_from_moment, moment_matrix};

/// Vorticity of every particle with a neighbour list into `out`.
pub fn vorticity(
    pos: &[Vec2],
    vel: &[Vec2],
    rho: &[Real],
    mass: &[Real],
    nl: &NeighbourList,
    kernel: &WendlandC2,
    out: &mut [Real],
) {
    out.par_iter_mut().enumerate().for_each(|(i, w_out)| {
        let l = correction_from_moment(moment_matrix(i, pos, rho, mass, nl, kernel));
        let (xi, vi) = (pos[i], vel[i]);
        let mut curl = 0.0;
        for &j in nl.of(i) {
            let j = j as usize;
            let r = xi - pos[j];
            let r_sq = r.norm_squared();
            if r_sq >= kernel.support_sq() {
                continue;
            }
            let g = l * (r * kernel.gradient_factor(r_sq.sqrt()));
            let dv = vel[j] - vi;
            curl += mass[j] / rho[j] * (dv.y * g.x - dv.x * g.y);
        }
        *w_out = curl;
    });
}
