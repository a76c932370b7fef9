//! Relaxation of the carried density towards the kernel-sum density inside
//! the fluid (not in the paper; see `cases/README.md`, "Density
//! relaxation").
//!
//! With the plain kernel gradient, the continuity equation is the time
//! derivative of the kernel sum: Drho_i/Dt = sum_j m_j v_ij . gradW_ij =
//! d/dt sum_j m_j W_ij. The offset D_i = rho_i - sum_j m_j W_ij is therefore
//! a constant of each particle's motion, fixed where the particle was
//! created. A particle created at a free surface (every particle of a thin
//! supercritical stream) has a truncated kernel sum and the right density,
//! so D_i is about 0.2 rho0; when the jump submerges it, it keeps that
//! offset, and the submerged fluid settles with its kernel sum 15-20 %
//! below its carried density: it fills 15-20 % more volume than its mass,
//! the tailwater is that much too sparse, the outflow buffer removes less
//! mass than the inflow brings in and the jump is pushed upstream.
//!
//! Inside the fluid, where the kernel support is full, the kernel sum is the
//! density the particle arrangement has. Every `interval` steps this module
//! moves the carried density of such particles a fraction
//! alpha = interval dt / tau of the way to it:
//!   rho_i <- rho_i + alpha (sum_j m_j W_ij / S - rho_i),
//! so D_i decays with time constant tau, slowly against the acoustic time
//! h / c0 (no pressure shock) and fast against the time a submerged particle
//! spends in the tailwater. S = Sigma^2 sum W over the square lattice of the
//! initial spacing Sigma (1.005 for h = 1.5 Sigma) makes the initial lattice
//! an exact fixed point, so still water is left alone.
//!
//! At the free surface itself the kernel sum says nothing (it is truncated),
//! but the pressure is known: the air's. A particle that rises from the
//! interior to the surface keeps its interior offset, so its carried density
//! falls with its truncated kernel sum (tension); the surface rows then
//! pulled together and the measured surface sat 2-3 % below the depth of the
//! water's volume (classical jump, 0.01 m). So a fluid particle at a surface
//! relaxes, with the same alpha, towards the density of p0: the top row
//! sits half a spacing below the surface, where the hydrostatic pressure is
//! rho0 g Sigma / 2 (50 Pa at 0.01 m), against the 1e5 Pa that a kernel
//! deficit of 0.1 means at c0 = 30 m/s. Particles between (rows 1 and 2)
//! keep what continuity gives them.
//!
//! "Where the support is full": a particle is at a surface where the
//! normalised concentration gradient h |sum_j V_j gradW_ij| / sum_j V_j W_ij
//! exceeds [`SURFACE_GRADIENT`] (0.84 on the top row of a flat surface,
//! 0.12 one row below it, 0.1-0.2 inside a lattice jittered by 0.1 Sigma);
//! a particle whose number density Sigma^2 sum_j W_ij is below
//! [`SURFACE_NUMBER_DENSITY`], or that has fewer than [`SURFACE_NEIGHBOURS`]
//! neighbours (a clump), is also at a surface (a thin sheet or filament has no gradient across it: with the
//! gradient alone, T2 relaxed such a particle to its truncated kernel sum,
//! 0.70 rho0, and stopped at 33.4 s);
//! a fluid particle relaxes only if neither it nor any particle within its
//! support (wall images take their source's flag) is at a surface. That
//! excludes the two rows the kernel truncates and the third (the top row
//! lies inside its support; the fourth's support ends on it), and everything
//! around a splash, a cavity or the air pocket under a plunging jet.

use rayon::prelude::*;

use crate::kernel::WendlandC2;
use crate::math::{Real, Vec2};
use crate::neighbours::NeighbourList;

/// Normalised concentration gradient above which a particle is at a surface.
pub const SURFACE_GRADIENT: Real = 0.4;

/// Number density Sigma^2 sum_j W_ij (i included, Sigma the initial
/// spacing) below which a particle is at a surface whatever its gradient: a
/// thin sheet or filament of water has no concentration gradient across it
/// (its two sides cancel) but a truncated support (one row alone: 0.44). A
/// flat surface's top row has 0.75, the lattice 1.005, and the submerged
/// stream that the relaxation has to reach 0.8-0.85. (The carried volumes
/// m/rho would not do: that stream's sum_j V_j W_ij is 0.8-0.85 too, and
/// with a threshold of 0.8 on it the relaxation left T1's tailwater at
/// kernel/carried 0.80-0.90.)
pub const SURFACE_NUMBER_DENSITY: Real = 0.6;

/// Fewest neighbours within the support (i excluded) of a particle that is
/// not at a surface. A full support holds 28 on the lattice of h = 1.5
/// Sigma, the row under a flat surface 23, the submerged stream (27 %
/// sparser) about 22; a clump of three particles pressed together in the
/// roller had its number density from its own overlap (3 Sigma^2 W(0) =
/// 0.74) and no gradient, was taken for interior and relaxed to its
/// kernel sum, 0.79 rho0 (T1 at 51.6 and 64.7 s, session 8).
pub const SURFACE_NEIGHBOURS: usize = 12;

/// Parameters of the relaxation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DensityRelaxation {
    /// Time constant tau [s].
    pub time: Real,
    /// Apply every `interval` steps.
    pub interval: u32,
}

impl Default for DensityRelaxation {
    fn default() -> Self {
        Self {
            time: 0.1,
            interval: 10,
        }
    }
}

impl DensityRelaxation {
    /// Blend factor alpha of one application after steps of `dt` [s].
    pub fn blend(&self, dt: Real) -> Real {
        (self.interval as Real * dt / self.time).min(1.0)
    }
}

/// Sigma^2 sum_j W(|x_j|) over the square lattice of spacing `spacing`
/// (origin included): the kernel sum over volume of a particle with full
/// support in the initial arrangement.
pub fn lattice_sum(kernel: &WendlandC2, spacing: Real) -> Real {
    let reach = (kernel.support() / spacing).ceil() as i32;
    let mut sum = 0.0;
    for a in -reach..=reach {
        for b in -reach..=reach {
            let r = spacing * Real::from(a).hypot(Real::from(b));
            sum += kernel.value(r);
        }
    }
    sum * spacing * spacing
}

/// Kernel-sum density sum_j m_j W_ij and the surface flag of each of the
/// first `density.len()` (real) particles, from their full neighbour lists;
/// `spacing` is the initial particle spacing Sigma.
#[allow(clippy::too_many_arguments)]
pub fn kernel_density_and_surface(
    pos: &[Vec2],
    mass: &[Real],
    rho: &[Real],
    nl: &NeighbourList,
    kernel: &WendlandC2,
    spacing: Real,
    density: &mut [Real],
    surface: &mut [bool],
) {
    let w0 = kernel.value(0.0);
    let supp_sq = kernel.support_sq();
    let h = kernel.h();
    density
        .par_iter_mut()
        .zip(surface.par_iter_mut())
        .enumerate()
        .for_each(|(i, (d, s))| {
            let xi = pos[i];
            let mut sum_m = mass[i] * w0;
            let mut sum_v = mass[i] / rho[i] * w0;
            let mut sum_w = w0;
            let mut count = 0;
            let mut grad = Vec2::zeros();
            for &j in nl.of(i) {
                let j = j as usize;
                let r = xi - pos[j];
                let r_sq = r.norm_squared();
                if r_sq >= supp_sq {
                    continue;
                }
                let (w, f) = kernel.value_and_gradient_factor(r_sq);
                let v = mass[j] / rho[j];
                sum_m += mass[j] * w;
                sum_v += v * w;
                sum_w += w;
                count += 1;
                grad += (v * f) * r;
            }
            *d = sum_m;
            *s = h * grad.norm() > SURFACE_GRADIENT * sum_v
                || spacing * spacing * sum_w < SURFACE_NUMBER_DENSITY
                || count < SURFACE_NEIGHBOURS;
        });
}

/// How many particles one application moved towards each target.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Relaxed {
    /// Interior particles, towards their kernel sum.
    pub interior: usize,
    /// Surface particles, towards the density of the air's pressure.
    pub surface: usize,
}

/// Move the carried density of every particle `i` with `relaxes(i)` a
/// fraction `alpha` towards `density[i] / lattice` if its support holds no
/// surface particle, or towards `air_density` if it is itself at a surface;
/// `surface` covers all particles, images included.
#[allow(clippy::too_many_arguments)]
pub fn relax(
    pos: &[Vec2],
    nl: &NeighbourList,
    kernel: &WendlandC2,
    density: &[Real],
    surface: &[bool],
    lattice: Real,
    air_density: Real,
    alpha: Real,
    relaxes: impl Fn(usize) -> bool + Sync,
    rho: &mut [Real],
) -> Relaxed {
    let supp_sq = kernel.support_sq();
    let (interior, at_surface) = rho
        .par_iter_mut()
        .enumerate()
        .map(|(i, r)| {
            if !relaxes(i) {
                return (0, 0);
            }
            if surface[i] {
                *r += alpha * (air_density - *r);
                return (0, 1);
            }
            let xi = pos[i];
            let near_surface = nl
                .of(i)
                .iter()
                .any(|&j| surface[j as usize] && (xi - pos[j as usize]).norm_squared() < supp_sq);
            if near_surface {
                return (0, 0);
            }
            *r += alpha * (density[i] / lattice - *r);
            (1, 0)
        })
        .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    Relaxed {
        interior,
        surface: at_surface,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::CellGrid;

    /// A lattice block of `nx` x `ny` particles of spacing `dx`, density
    /// `rho`, mass rho0 dx^2, with its neighbour lists.
    fn block(nx: usize, ny: usize, dx: Real, rho: Real) -> (Vec<Vec2>, Vec<Real>, Vec<Real>, NeighbourList) {
        let mut pos = Vec::new();
        for a in 0..nx {
            for b in 0..ny {
                pos.push(Vec2::new((a as Real + 0.5) * dx, (b as Real + 0.5) * dx));
            }
        }
        let n = pos.len();
        let mut grid = CellGrid::default();
        let radius = 3.0 * dx * 1.1;
        grid.build(&pos, radius).unwrap();
        let mut nl = NeighbourList::default();
        nl.build(&grid, &pos, n, radius, 32);
        (pos, vec![1000.0 * dx * dx; n], vec![rho; n], nl)
    }

    /// Kernel-sum densities and surface flags of all particles (initial spacing `dx`).
    fn flags(
        pos: &[Vec2],
        mass: &[Real],
        rho: &[Real],
        nl: &NeighbourList,
        kernel: &WendlandC2,
        dx: Real,
    ) -> (Vec<Real>, Vec<bool>) {
        let n = pos.len();
        let (mut d, mut surf) = (vec![0.0; n], vec![false; n]);
        kernel_density_and_surface(pos, mass, rho, nl, kernel, dx, &mut d, &mut surf);
        (d, surf)
    }

    /// One application of the relaxation at initial spacing `dx`, air at 1000 kg/m^3.
    #[allow(clippy::too_many_arguments)]
    fn relax_at(
        pos: &[Vec2],
        nl: &NeighbourList,
        kernel: &WendlandC2,
        dx: Real,
        (d, surf): &(Vec<Real>, Vec<bool>),
        alpha: Real,
        relaxes: impl Fn(usize) -> bool + Sync,
        rho: &mut [Real],
    ) -> Relaxed {
        relax(
            pos,
            nl,
            kernel,
            d,
            surf,
            lattice_sum(kernel, dx),
            1000.0,
            alpha,
            relaxes,
            rho,
        )
    }

    #[test]
    fn the_lattice_sum_of_the_default_smoothing_length_is_the_kernel_sum_inside_a_block() {
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let s = lattice_sum(&kernel, dx);
        // The lattice over-integrates the Wendland kernel at h = 1.5 dx by half a percent.
        assert!((s - 1.00514).abs() < 2e-5, "lattice sum {s}");
        let (pos, mass, rho, nl) = block(12, 12, dx, 1000.0);
        let (d, surf) = flags(&pos, &mass, &rho, &nl, &kernel, dx);
        let centre = 6 * 12 + 6;
        assert!((d[centre] / 1000.0 - s).abs() < 1e-12);
        assert!(!surf[centre]);
    }

    #[test]
    fn only_the_edge_rows_of_a_block_are_surface_and_the_relaxation_leaves_a_lattice_alone() {
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let (pos, mass, rho0, nl) = block(14, 14, dx, 1000.0);
        let f = flags(&pos, &mass, &rho0, &nl, &kernel, dx);
        let at = |a: usize, b: usize| a * 14 + b;
        for a in 0..14 {
            for b in 0..14 {
                let edge = a == 0 || b == 0 || a == 13 || b == 13;
                assert_eq!(f.1[at(a, b)], edge, "particle ({a}, {b})");
            }
        }
        let mut rho = rho0.clone();
        let relaxed = relax_at(&pos, &nl, &kernel, dx, &f, 1.0, |_| true, &mut rho);
        // Rows 1 and 2 (a surface particle closer than 2h = 3 dx) stay
        // out: 8 x 8 relax to their kernel sum, the 52 edge particles to
        // the air's density.
        assert_eq!(
            relaxed,
            Relaxed {
                interior: 64,
                surface: 52
            }
        );
        for (i, r) in rho.iter().enumerate() {
            assert!((r - 1000.0).abs() < 1e-9, "particle {i}: {r}");
        }
    }

    #[test]
    fn an_expanded_interior_relaxes_to_its_kernel_sum_and_the_surface_keeps_its_density() {
        // The block's particles sit 10 % further apart than their mass and
        // carried density say (the submerged stream of a jump): the interior
        // density falls to rho0 / 1.21, a fraction alpha per application.
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let (pos, _, rho0, nl) = block(14, 14, 1.1 * dx, 1000.0);
        let mass = vec![1000.0 * dx * dx; pos.len()];
        let f = flags(&pos, &mass, &rho0, &nl, &kernel, dx);
        let mut rho = rho0.clone();
        let alpha = 0.25;
        relax_at(&pos, &nl, &kernel, dx, &f, alpha, |_| true, &mut rho);
        let centre = 7 * 14 + 7;
        let lattice = lattice_sum(&kernel, dx);
        let target = 1000.0 / 1.21 * lattice_sum(&kernel, 1.1 * dx) / lattice;
        assert!((f.0[centre] / lattice - target).abs() < 1e-9);
        assert!((rho[centre] - (1000.0 + alpha * (target - 1000.0))).abs() < 1e-9);
        assert_eq!(rho[0], 1000.0);
        assert_eq!(rho[2 * 14 + 7], 1000.0);
    }

    #[test]
    fn every_particle_of_a_thin_sheet_is_at_a_surface() {
        // One row and two rows alone: no gradient across them, but truncated supports.
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        for rows in [1, 2] {
            let (pos, mass, rho, nl) = block(20, rows, dx, 1000.0);
            let (_, surf) = flags(&pos, &mass, &rho, &nl, &kernel, dx);
            assert!(surf.iter().all(|&s| s), "{rows} rows: {surf:?}");
        }
    }

    #[test]
    fn a_clump_of_three_is_at_a_surface() {
        // Three particles pressed within a tenth of a spacing of each other,
        // nothing else near: no gradient, number density 0.74 from their
        // own overlap, two neighbours each.
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let pos = vec![Vec2::new(0.5, 0.5), Vec2::new(0.5005, 0.5), Vec2::new(0.50025, 0.5004)];
        let mut grid = CellGrid::default();
        let radius = 3.3 * dx;
        grid.build(&pos, radius).unwrap();
        let mut nl = NeighbourList::default();
        nl.build(&grid, &pos, 3, radius, 8);
        let (d, surf) = flags(&pos, &[0.1; 3], &[1000.0; 3], &nl, &kernel, dx);
        assert_eq!(surf, vec![true; 3]);
        assert!(
            dx * dx * d[0] / 0.1 > SURFACE_NUMBER_DENSITY,
            "the number density alone would miss it"
        );
    }

    #[test]
    fn a_surface_particle_in_tension_relaxes_to_the_air_and_its_neighbours_below_keep_theirs() {
        // The top row of a block carries the density of its truncated kernel
        // sum (a particle risen from the interior): 0.75 rho0, p = -5.6e4 Pa
        // at c0 = 30 m/s.
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let (pos, mass, mut rho, nl) = block(14, 14, dx, 1000.0);
        let top = |a: usize| a * 14 + 13;
        for a in 0..14 {
            rho[top(a)] = 750.0;
            rho[top(a) - 1] = 990.0;
        }
        let f = flags(&pos, &mass, &rho, &nl, &kernel, dx);
        assert!(f.1[top(7)] && !f.1[top(7) - 1]);
        let alpha = 0.1;
        relax_at(&pos, &nl, &kernel, dx, &f, alpha, |_| true, &mut rho);
        assert!((rho[top(7)] - (750.0 + alpha * 250.0)).abs() < 1e-9);
        assert_eq!(rho[top(7) - 1], 990.0);
        // Not a fluid particle: left alone.
        let mut rho2 = vec![750.0; pos.len()];
        let none = relax_at(&pos, &nl, &kernel, dx, &f, alpha, |_| false, &mut rho2);
        assert_eq!(none, Relaxed::default());
        assert!(rho2.iter().all(|&r| r == 750.0));
    }
}
