//! The fused interaction pass of one stage: pressure and viscous
//! accelerations, density rate, and the Shepard-averaged velocity for XSPH.
//!
//! The pair loop is monomorphised over the terms a scene uses (viscosity
//! mode; artificial viscosity, renormalised continuity, shifting's
//! concentration gradient and density diffusion as bits of `TERMS`), so a
//! term that is off is not even a branch in the loop.

use rayon::prelude::*;

use crate::continuity::density_rate;
use crate::kernel::WendlandC2;
use crate::math::{Mat2, Real, Vec2};
use crate::momentum::{
    artificial_viscous_acceleration, eddy_viscous_acceleration, laminar_viscous_acceleration, pressure_acceleration,
};
use crate::neighbours::NeighbourList;
use crate::xsph::ShepardSum;

/// Read-only inputs of a pass.
pub struct PassInput<'a> {
    /// Positions of all particles, images included [m].
    pub pos: &'a [Vec2],
    /// Velocities [m/s].
    pub vel: &'a [Vec2],
    /// Velocities for the viscous term [m/s] (no-slip ghosts: -v).
    pub vel_visc: &'a [Vec2],
    /// Densities [kg/m^3].
    pub rho: &'a [Real],
    /// Pressures [Pa].
    pub p: &'a [Real],
    /// Masses [kg/m].
    pub mass: &'a [Real],
    /// Eddy viscosities nu_T [m^2/s] (read only by scenes with turbulence).
    pub nu_t: &'a [Real],
    /// Particle ids (an image carries its source's id).
    pub id: &'a [u32],
    /// Neighbour lists of the real particles.
    pub nl: &'a NeighbourList,
    /// Kernel.
    pub kernel: &'a WendlandC2,
    /// Gradient corrections L_i of the real particles (empty if not used).
    pub correction: &'a [Mat2],
}

/// Constant coefficients of the rate terms.
#[derive(Debug, Clone, Copy)]
pub struct RateTerms {
    /// Body force [m/s^2].
    pub gravity: Vec2,
    /// Laminar kinematic viscosity [m^2/s] (0 and no eddy viscosity: term off).
    pub viscosity: Real,
    /// Add the per-particle eddy viscosity nu_T to the laminar one.
    pub eddy_viscosity: bool,
    /// alpha c0 h of the artificial viscosity [m^2/s] (0: term off).
    pub alpha_c0_h: Real,
    /// Use L_i gradW in the continuity equation.
    pub renormalise: bool,
    /// Also sum the gradient of the particle concentration (for shifting).
    pub shifting: bool,
    /// delta c0 h of the density diffusion [m^2/s] (0: term off).
    pub delta_c0_h: Real,
    /// rho0 g / c0^2 [kg/m^4]: the hydrostatic density gradient, which the
    /// density diffusion leaves alone.
    pub hydrostatic_density_gradient: Vec2,
}

/// Outputs of a pass, one entry per real particle.
pub struct PassOutput<'a> {
    /// Dv/Dt [m/s^2].
    pub acc: &'a mut [Vec2],
    /// Drho/Dt [kg/m^3/s].
    pub drho: &'a mut [Real],
    /// Shepard average of the velocity around i [m/s].
    pub smoothed_vel: &'a mut [Vec2],
    /// Fluid around i: sum_j V_j W_ij over the neighbours that are neither
    /// i nor its own images [-]; about 0.75 inside the fluid, 0.3 at a flat
    /// free surface, near 0 for a drop in the air.
    pub fluid_support: &'a mut [Real],
    /// Gradient of the particle concentration, sum_j V_j gradW_ij [1/m]
    /// (written only when `RateTerms::shifting`).
    pub concentration_gradient: &'a mut [Vec2],
}

/// Maxima over the real particles, for the time step and blow-up checks.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RateMaxima {
    /// Largest |v| [m/s].
    pub speed: Real,
    /// Largest |Dv/Dt| [m/s^2].
    pub acc: Real,
}

impl RateMaxima {
    fn merge(self, o: Self) -> Self {
        // NaN-propagating max, so a non-finite state is never hidden.
        let m = |a: Real, b: Real| if a.is_nan() || b.is_nan() { Real::NAN } else { a.max(b) };
        Self {
            speed: m(self.speed, o.speed),
            acc: m(self.acc, o.acc),
        }
    }
}

/// Viscous term off.
const NO_VISCOSITY: u8 = 0;
/// Constant laminar viscosity.
const LAMINAR: u8 = 1;
/// Laminar plus per-particle eddy viscosity.
const EDDY: u8 = 2;

/// Optional terms of the pass, as bits of the `TERMS` parameter of [`run`].
const ARTIFICIAL_VISCOSITY: u8 = 1;
/// Renormalised gradient in continuity.
const RENORMALISE: u8 = 2;
/// Concentration gradient for shifting.
const SHIFTING: u8 = 4;
/// Density diffusion.
const DENSITY_DIFFUSION: u8 = 8;

/// Run the pass for every real particle.
pub fn compute_rates(input: &PassInput, terms: &RateTerms, out: PassOutput) -> RateMaxima {
    let visc = if terms.eddy_viscosity {
        EDDY
    } else if terms.viscosity > 0.0 {
        LAMINAR
    } else {
        NO_VISCOSITY
    };
    let flags = if terms.alpha_c0_h > 0.0 {
        ARTIFICIAL_VISCOSITY
    } else {
        0
    } | if terms.renormalise { RENORMALISE } else { 0 }
        | if terms.shifting { SHIFTING } else { 0 }
        | if terms.delta_c0_h > 0.0 { DENSITY_DIFFUSION } else { 0 };
    macro_rules! with_flags {
        ($v:ident: $($f:literal)*) => {
            match flags {
                $($f => run::<$v, $f>(input, terms, out),)*
                _ => unreachable!("term flags {flags}"),
            }
        };
    }
    match visc {
        NO_VISCOSITY => with_flags!(NO_VISCOSITY: 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15),
        LAMINAR => with_flags!(LAMINAR: 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15),
        EDDY => with_flags!(EDDY: 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15),
        _ => unreachable!("viscosity mode {visc}"),
    }
}

fn run<const VISC: u8, const TERMS: u8>(input: &PassInput, terms: &RateTerms, out: PassOutput) -> RateMaxima {
    let av = TERMS & ARTIFICIAL_VISCOSITY != 0;
    let renorm = TERMS & RENORMALISE != 0;
    let shift = TERMS & SHIFTING != 0;
    let diffusion = TERMS & DENSITY_DIFFUSION != 0;
    let k = input.kernel;
    let w0 = k.value(0.0);
    let eta_sq = 0.01 * k.h() * k.h();
    let visc_eta_sq = crate::momentum::VISCOUS_ETA_SQ * k.h() * k.h();
    let supp_sq = k.support_sq();
    out.acc
        .par_iter_mut()
        .zip(out.drho.par_iter_mut())
        .zip(out.smoothed_vel.par_iter_mut().zip(out.fluid_support.par_iter_mut()))
        .zip(out.concentration_gradient.par_iter_mut())
        .enumerate()
        .map(|(i, (((acc_out, drho_out), (sm_out, support_out)), grad_c_out))| {
            let xi = input.pos[i];
            let vi = input.vel[i];
            let rho_i = input.rho[i];
            let pr_i = input.p[i] / (rho_i * rho_i);
            let li = if renorm { input.correction[i] } else { Mat2::identity() };
            let nu_i = if VISC == EDDY {
                terms.viscosity + input.nu_t[i]
            } else {
                terms.viscosity
            };
            let mut acc = terms.gravity;
            let mut drho = 0.0;
            let mut shepard = ShepardSum::with_self(input.mass[i] / rho_i, w0, vi);
            let id_i = input.id[i];
            let mut support = 0.0;
            let mut grad_c = Vec2::zeros();
            for &j in input.nl.of(i) {
                let j = j as usize;
                let rij = xi - input.pos[j];
                let r_sq = rij.norm_squared();
                if r_sq >= supp_sq {
                    continue;
                }
                let (w, f) = k.value_and_gradient_factor(r_sq);
                let grad = rij * f;
                let mj = input.mass[j];
                let rho_j = input.rho[j];
                let vj = input.vel[j];
                let vij = vi - vj;
                acc += pressure_acceleration(mj, pr_i, input.p[j] / (rho_j * rho_j), grad);
                if VISC == LAMINAR {
                    let vij_visc = vi - input.vel_visc[j];
                    acc +=
                        laminar_viscous_acceleration(mj, terms.viscosity, rho_i, rho_j, r_sq, f, visc_eta_sq, vij_visc);
                } else if VISC == EDDY {
                    let vij_visc = vi - input.vel_visc[j];
                    let nu_j = terms.viscosity + input.nu_t[j];
                    acc += eddy_viscous_acceleration(mj, nu_i, nu_j, rho_i, rho_j, r_sq, f, visc_eta_sq, vij_visc);
                }
                if av {
                    acc += artificial_viscous_acceleration(
                        mj,
                        terms.alpha_c0_h,
                        rho_i,
                        rho_j,
                        vij,
                        rij,
                        r_sq,
                        eta_sq,
                        grad,
                    );
                }
                drho += density_rate(mj, vij, if renorm { li * grad } else { grad });
                if diffusion {
                    // Density diffusion of the departure from hydrostatic
                    // density (delta-SPH with the hydrostatic part taken
                    // out, so still water and a free surface are left alone).
                    let psi = (rho_i - rho_j) - terms.hydrostatic_density_gradient.dot(&rij);
                    drho += 2.0 * terms.delta_c0_h * psi * f * r_sq / (r_sq + eta_sq) * mj / rho_j;
                }
                shepard.add(mj / rho_j, w, vj);
                if shift {
                    grad_c += grad * (mj / rho_j);
                }
                if input.id[j] != id_i {
                    support += mj / rho_j * w;
                }
            }
            *acc_out = acc;
            *drho_out = drho;
            *sm_out = shepard.average();
            *support_out = support;
            if shift {
                *grad_c_out = grad_c;
            }
            RateMaxima {
                speed: vi.norm(),
                acc: acc.norm(),
            }
        })
        .reduce(RateMaxima::default, RateMaxima::merge)
}
