//! First-order kernel-gradient renormalisation (Randles & Libersky 1996;
//! paper Sec. 3, "gradW^").
//!
//! M_i = sum_j V_j gradW_ij (x_j - x_i)^T and gradW^_ij = M_i^-1 gradW_ij make
//! the SPH gradient of any linear field exact. Where M_i is ill-conditioned
//! (free surface, splashes, few neighbours) the inverse would amplify noise,
//! so the plain gradient is kept there: the correction is used only when the
//! smallest eigenvalue of M_i is at least [`MIN_EIGENVALUE`] (a particle with
//! full support has M_i = I; one on a flat free surface about I/2).

#[cfg(test)]
use rayon::prelude::*;

use crate::kernel::WendlandC2;
use crate::math::{Mat2, Real, Vec2};
use crate::neighbours::NeighbourList;

/// Smallest eigenvalue of M_i for which the correction is applied.
pub const MIN_EIGENVALUE: Real = 0.25;

/// The matrix M_i of particle `i` (not yet inverted).
#[inline]
pub fn moment_matrix(
    i: usize,
    pos: &[Vec2],
    rho: &[Real],
    mass: &[Real],
    nl: &NeighbourList,
    kernel: &WendlandC2,
) -> Mat2 {
    let xi = pos[i];
    let mut m = Mat2::zeros();
    for &j in nl.of(i) {
        let j = j as usize;
        let r = xi - pos[j];
        let r_sq = r.norm_squared();
        if r_sq >= kernel.support_sq() {
            continue;
        }
        let f = kernel.gradient_factor(r_sq.sqrt());
        // gradW_ij (x_j - x_i)^T = F r (-r)^T
        m -= (mass[j] / rho[j] * f) * (r * r.transpose());
    }
    m
}

/// The correction L_i = M_i^-1, or the identity where M_i is ill-conditioned.
#[inline]
pub fn correction_from_moment(m: Mat2) -> Mat2 {
    // M is symmetric: eigenvalues from trace and determinant.
    let tr = m[(0, 0)] + m[(1, 1)];
    let det = m.determinant();
    let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
    let lambda_min = 0.5 * tr - disc;
    if lambda_min >= MIN_EIGENVALUE {
        let inv = 1.0 / det;
        Mat2::new(m[(1, 1)] * inv, -m[(0, 1)] * inv, -m[(1, 0)] * inv, m[(0, 0)] * inv)
    } else {
        Mat2::identity()
    }
}

/// Fill `out[i]` with L_i for the particles that have a neighbour list (the
/// stand-alone loop; the step loop gets L_i from the fused pair pass).
#[cfg(test)]
pub fn correction_matrices(
    pos: &[Vec2],
    rho: &[Real],
    mass: &[Real],
    nl: &NeighbourList,
    kernel: &WendlandC2,
    out: &mut [Mat2],
) {
    out.par_iter_mut().enumerate().for_each(|(i, l)| {
        *l = correction_from_moment(moment_matrix(i, pos, rho, mass, nl, kernel));
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::CellGrid;

    /// On a disordered particle set the corrected gradient of a linear field
    /// is exact (to round-off) for every particle with full support.
    #[test]
    fn exact_for_linear_field_on_disordered_particles() {
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let mut pos = Vec::new();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for i in 0..30 {
            for j in 0..30 {
                pos.push(Vec2::new((i as f64 + 0.4 * rnd()) * dx, (j as f64 + 0.4 * rnd()) * dx));
            }
        }
        let n = pos.len();
        let rho = vec![1000.0; n];
        let mass = vec![1000.0 * dx * dx; n];
        let mut grid = CellGrid::default();
        grid.build(&pos, kernel.support()).unwrap();
        let mut nl = NeighbourList::default();
        nl.build(&grid, &pos, n, kernel.support(), 40);
        let mut l = vec![Mat2::identity(); n];
        correction_matrices(&pos, &rho, &mass, &nl, &kernel, &mut l);
        let c = Vec2::new(2.0, -3.0);
        let field = |x: Vec2| 0.7 + c.dot(&x);
        let mut checked = 0;
        let mut worst_plain: f64 = 0.0;
        for i in 0..n {
            let xi = pos[i];
            let interior = (0.06..0.23).contains(&xi.x) && (0.06..0.23).contains(&xi.y);
            if !interior {
                continue;
            }
            let mut g = Vec2::zeros();
            let mut plain = Vec2::zeros();
            for &j in nl.of(i) {
                let j = j as usize;
                let gw = kernel.gradient(xi - pos[j]);
                let df = field(pos[j]) - field(xi);
                g += mass[j] / rho[j] * df * (l[i] * gw);
                plain += mass[j] / rho[j] * df * gw;
            }
            assert!((g - c).norm() < 1e-9, "particle {i}: {g} vs {c}");
            worst_plain = worst_plain.max((plain - c).norm() / c.norm());
            checked += 1;
        }
        assert!(checked > 200);
        // The uncorrected gradient is visibly wrong on this set: the test has teeth.
        assert!(worst_plain > 0.05, "plain gradient error only {worst_plain}");
    }

    #[test]
    fn falls_back_to_identity_when_ill_conditioned() {
        let m = Mat2::new(1.0, 0.0, 0.0, 0.1);
        assert_eq!(correction_from_moment(m), Mat2::identity());
        let m = Mat2::new(0.8, 0.1, 0.1, 0.9);
        assert!((correction_from_moment(m) * m - Mat2::identity()).norm() < 1e-12);
    }
}
