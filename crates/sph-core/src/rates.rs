//! The fused interaction pass of one stage: pressure and viscous
//! accelerations, density rate, the Shepard-averaged velocity for XSPH, and
//! (where a scene uses them) the moment matrix of the gradient
//! renormalisation and the velocity gradient of the turbulence models.
//!
//! The pair loop reads one packed record per neighbour ([`PairData`]: the
//! divisions p/rho^2, m/rho and rho nu done once per particle, not once per
//! pair) and is monomorphised over the terms a scene uses (bits of `TERMS`),
//! so a term that is off is not even a branch in the loop.
//!
//! Sums that need the renormalisation L_i = M_i^-1 of particle i are
//! accumulated unrenormalised and corrected once at the end, because L_i
//! does not depend on the neighbour: sum_j m_j v_ij . (L_i gradW_ij) =
//! L_i : B_i with B_i = sum_j m_j v_ij gradW_ij^T, and the velocity gradient
//! sum_j V_j (v_j - v_i) (L_i gradW_ij)^T = A_i L_i^T. One neighbour loop
//! therefore serves continuity, momentum and the turbulence models.

use rayon::prelude::*;

use crate::continuity::density_rate;
use crate::kernel::WendlandC2;
use crate::math::{Mat2, Real, Vec2};
use crate::momentum::{artificial_viscous_acceleration, pressure_acceleration, viscous_acceleration};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::renormalise::correction_from_moment;
use crate::velocity_gradient::VelocityGradient;
use crate::xsph::ShepardSum;

/// What the pair loop reads of one particle (real or image), packed so that
/// a neighbour costs one gather of 96 bytes instead of one per field.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct PairData {
    /// Position [m].
    pub pos: Vec2,
    /// Velocity [m/s].
    pub vel: Vec2,
    /// Velocity for the viscous term and the velocity gradient [m/s]
    /// (no-slip ghosts: -v).
    pub vel_visc: Vec2,
    /// Mass [kg/m].
    pub mass: Real,
    /// Volume m / rho [m^2/m].
    pub vol: Real,
    /// p / rho^2 [Pa m^6/kg^2].
    pub p_over_rho2: Real,
    /// Density [kg/m^3].
    pub rho: Real,
    /// Dynamic viscosity rho (nu + nu_T) [Pa s].
    pub mu: Real,
    /// Particle id (an image carries its source's id).
    pub id: u32,
}

/// Fill `out` with the packed record of every particle (images included);
/// `viscosity` is the laminar kinematic viscosity, to which nu_T is added.
pub fn pack(particles: &Particles, viscosity: Real, out: &mut Vec<PairData>) {
    let p = particles;
    out.resize(p.len(), PairData::default());
    out.par_iter_mut().enumerate().for_each(|(j, d)| {
        let rho = p.rho[j];
        *d = PairData {
            pos: p.pos[j],
            vel: p.vel[j],
            vel_visc: p.vel_visc[j],
            mass: p.mass[j],
            vol: p.mass[j] / rho,
            p_over_rho2: p.p[j] / (rho * rho),
            rho,
            mu: rho * (viscosity + p.nu_t[j]),
            id: p.id[j],
        };
    });
}

/// What the k-epsilon terms of the pair loop read of one particle.
#[derive(Debug, Clone, Copy, Default)]
pub struct KEpsData {
    /// k [m^2/s^2].
    pub k: Real,
    /// eps [m^2/s^3].
    pub eps: Real,
    /// Eddy viscosity nu_T [m^2/s].
    pub nu_t: Real,
}

/// Fill `out` with the k-epsilon record of every particle (images included).
pub fn pack_k_epsilon(particles: &Particles, out: &mut Vec<KEpsData>) {
    let p = particles;
    out.resize(p.len(), KEpsData::default());
    out.par_iter_mut().enumerate().for_each(|(j, d)| {
        *d = KEpsData {
            k: p.k[j],
            eps: p.eps[j],
            nu_t: p.nu_t[j],
        };
    });
}

/// The neighbour sums of the k-epsilon equations of one particle.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KEpsSums {
    /// Diffusion of k, sum_j m_j 2 (nu_i + nu_j) / (rho_i + rho_j) F r^2/(r^2 + eta^2) (k_i - k_j) [m^2/s^3].
    pub diffusion_k: Real,
    /// The same for eps [m^2/s^4].
    pub diffusion_eps: Real,
    /// Shepard average of eps around i [m^2/s^3].
    pub eps_average: Real,
}

/// Read-only inputs of a pass.
pub struct PassInput<'a> {
    /// Packed particles, images included ([`pack`]).
    pub data: &'a [PairData],
    /// k, eps and nu_T, images included ([`pack_k_epsilon`]; read only
    /// with `RateTerms::k_epsilon`, may be empty otherwise).
    pub k_eps: &'a [KEpsData],
    /// Neighbour lists of the real particles.
    pub nl: &'a NeighbourList,
    /// Kernel.
    pub kernel: &'a WendlandC2,
}

/// Constant coefficients of the rate terms.
#[derive(Debug, Clone, Copy)]
pub struct RateTerms {
    /// Body force [m/s^2].
    pub gravity: Vec2,
    /// Laminar kinematic viscosity [m^2/s] (0 and no eddy viscosity: term off).
    pub viscosity: Real,
    /// Add the per-particle eddy viscosity nu_T to the laminar one, and
    /// compute the velocity gradient the turbulence models read.
    pub eddy_viscosity: bool,
    /// Also sum the k-epsilon diffusion and eps average (needs `eddy_viscosity`).
    pub k_epsilon: bool,
    /// alpha c0 h of the artificial viscosity [m^2/s] (0: term off).
    pub alpha_c0_h: Real,
    /// Use L_i gradW in the continuity equation.
    pub renormalise: bool,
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
    /// (shifting reads it; its norm times h is the mixing length's surface
    /// indicator).
    pub concentration_gradient: &'a mut [Vec2],
    /// Gradient correction L_i (written only when the scene renormalises or
    /// has an eddy viscosity, but always one entry per real particle).
    pub correction: &'a mut [Mat2],
    /// Renormalised velocity gradient (written only when the scene has an
    /// eddy viscosity, but always one entry per real particle).
    pub gradient: &'a mut [VelocityGradient],
    /// k-epsilon sums (written only with `RateTerms::k_epsilon`, but always
    /// one entry per real particle).
    pub k_eps: &'a mut [KEpsSums],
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

/// Optional terms of the pass, as bits of the `TERMS` parameter of [`run`].
/// Laminar (and eddy) viscous stress.
const VISCOUS: u8 = 1;
/// Monaghan artificial viscosity.
const ARTIFICIAL_VISCOSITY: u8 = 2;
/// Renormalised gradient in continuity.
const RENORMALISE: u8 = 4;
/// Density diffusion.
const DENSITY_DIFFUSION: u8 = 8;
/// Velocity gradient for the turbulence models.
const VELOCITY_GRADIENT: u8 = 16;
/// k-epsilon diffusion and eps average (only with the velocity gradient and
/// the viscous term).
const K_EPSILON: u8 = 32;

/// Run the pass for every real particle.
pub fn compute_rates(input: &PassInput, terms: &RateTerms, out: PassOutput) -> RateMaxima {
    let bit = |on: bool, b: u8| if on { b } else { 0 };
    let flags = bit(terms.viscosity > 0.0 || terms.eddy_viscosity, VISCOUS)
        | bit(terms.alpha_c0_h > 0.0, ARTIFICIAL_VISCOSITY)
        | bit(terms.renormalise, RENORMALISE)
        | bit(terms.delta_c0_h > 0.0, DENSITY_DIFFUSION)
        | bit(terms.eddy_viscosity, VELOCITY_GRADIENT)
        | bit(terms.k_epsilon && terms.eddy_viscosity, K_EPSILON);
    macro_rules! with_flags {
        ($($f:literal)*) => {
            match flags {
                $($f => run::<$f>(input, terms, out),)*
                _ => unreachable!("term flags {flags}"),
            }
        };
    }
    // k-epsilon comes only with the eddy viscosity: 49 = 32 + 16 + 1, and so on.
    with_flags!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31
                49 51 53 55 57 59 61 63)
}

fn run<const TERMS: u8>(input: &PassInput, terms: &RateTerms, out: PassOutput) -> RateMaxima {
    let viscous = TERMS & VISCOUS != 0;
    let av = TERMS & ARTIFICIAL_VISCOSITY != 0;
    let renorm = TERMS & RENORMALISE != 0;
    let diffusion = TERMS & DENSITY_DIFFUSION != 0;
    let gradient = TERMS & VELOCITY_GRADIENT != 0;
    let keps = TERMS & K_EPSILON != 0;
    let moments = renorm || gradient;
    let k = input.kernel;
    let w0 = k.value(0.0);
    let eta_sq = 0.01 * k.h() * k.h();
    let visc_eta_sq = crate::momentum::VISCOUS_ETA_SQ * k.h() * k.h();
    let supp_sq = k.support_sq();
    let data = input.data;
    out.acc
        .par_iter_mut()
        .zip(out.drho.par_iter_mut())
        .zip(out.smoothed_vel.par_iter_mut().zip(out.fluid_support.par_iter_mut()))
        .zip(out.concentration_gradient.par_iter_mut())
        .zip(
            out.correction
                .par_iter_mut()
                .zip(out.gradient.par_iter_mut())
                .zip(out.k_eps.par_iter_mut()),
        )
        .enumerate()
        .map(
            |(i, ((((acc_out, drho_out), (sm_out, support_out)), grad_c_out), ((l_out, g_out), ke_out)))| {
                let di = &data[i];
                let (xi, vi, rho_i) = (di.pos, di.vel, di.rho);
                let inv_rho_i = 1.0 / rho_i;
                let mut acc = terms.gravity;
                let mut drho = 0.0;
                let mut b = Mat2::zeros();
                let mut m = Mat2::zeros();
                let mut a = Mat2::zeros();
                let mut shepard = ShepardSum::with_self(di.vol, w0, vi);
                let mut support = 0.0;
                let mut grad_c = Vec2::zeros();
                let ke_i = if keps { input.k_eps[i] } else { KEpsData::default() };
                let (mut dk, mut de) = (0.0, 0.0);
                let mut eps_sum = if keps { di.vol * w0 * ke_i.eps } else { 0.0 };
                for &j in input.nl.of(i) {
                    let dj = &data[j as usize];
                    let rij = xi - dj.pos;
                    let r_sq = rij.norm_squared();
                    // (Skipping the skin's pairs beyond the support costs a
                    // mispredicted branch one time in six, but measured cheaper
                    // than running every term on them with W = F = 0.)
                    if r_sq >= supp_sq {
                        continue;
                    }
                    let (w, f) = k.value_and_gradient_factor(r_sq);
                    let grad = rij * f;
                    let vij = vi - dj.vel;
                    acc += pressure_acceleration(dj.mass, di.p_over_rho2, dj.p_over_rho2, grad);
                    if viscous {
                        let vij_visc = vi - dj.vel_visc;
                        acc += viscous_acceleration(dj.vol, di.mu + dj.mu, inv_rho_i, r_sq, f, visc_eta_sq, vij_visc);
                        if keps {
                            // The k and eps diffusion with the eddy viscosity
                            // (sigma applied by the model), in the viscous form.
                            let ke_j = &input.k_eps[j as usize];
                            let c = dj.mass * 2.0 * (ke_i.nu_t + ke_j.nu_t) / (rho_i + dj.rho) * f * r_sq
                                / (r_sq + visc_eta_sq);
                            dk += c * (ke_i.k - ke_j.k);
                            de += c * (ke_i.eps - ke_j.eps);
                            eps_sum += dj.vol * w * ke_j.eps;
                        }
                    }
                    if av {
                        acc += artificial_viscous_acceleration(
                            dj.mass,
                            terms.alpha_c0_h,
                            rho_i,
                            dj.rho,
                            vij,
                            rij,
                            r_sq,
                            eta_sq,
                            grad,
                        );
                    }
                    if renorm {
                        b += (dj.mass * vij) * grad.transpose();
                    } else {
                        drho += density_rate(dj.mass, vij, grad);
                    }
                    if moments {
                        // M_i = sum_j V_j gradW_ij (x_j - x_i)^T = -sum_j V_j F r r^T.
                        m -= (dj.vol * f) * (rij * rij.transpose());
                    }
                    if gradient {
                        a += (dj.vol * (dj.vel_visc - di.vel_visc)) * grad.transpose();
                    }
                    if diffusion {
                        // Density diffusion of the departure from hydrostatic
                        // density (delta-SPH with the hydrostatic part taken
                        // out, so still water and a free surface are left alone).
                        let psi = (rho_i - dj.rho) - terms.hydrostatic_density_gradient.dot(&rij);
                        drho += 2.0 * terms.delta_c0_h * psi * f * r_sq / (r_sq + eta_sq) * dj.vol;
                    }
                    shepard.add(dj.vol, w, dj.vel);
                    grad_c += grad * dj.vol;
                    if dj.id != di.id {
                        support += dj.vol * w;
                    }
                }
                if moments {
                    let l = correction_from_moment(m);
                    if renorm {
                        drho += l.component_mul(&b).sum();
                    }
                    *l_out = l;
                    if gradient {
                        *g_out = VelocityGradient {
                            gradient: a * l.transpose(),
                            unity_gradient: grad_c.norm(),
                        };
                    }
                }
                *acc_out = acc;
                *drho_out = drho;
                *sm_out = shepard.average();
                if keps {
                    *ke_out = KEpsSums {
                        diffusion_k: dk,
                        diffusion_eps: de,
                        eps_average: eps_sum / shepard.weight,
                    };
                }
                *support_out = support;
                *grad_c_out = grad_c;
                RateMaxima {
                    speed: vi.norm(),
                    acc: acc.norm(),
                }
            },
        )
        .reduce(RateMaxima::default, RateMaxima::merge)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbours::CellGrid;
    use crate::particles::ParticleInit;
    use crate::renormalise::correction_matrices;
    use crate::velocity_gradient::reference::{velocity_gradients, GradientInput};

    /// A disordered patch of fluid in the linear velocity field v = G x.
    fn patch(g: Mat2) -> (Particles, WendlandC2, NeighbourList) {
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let mut seed = 777u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut particles = Particles::default();
        for i in 0..24 {
            for j in 0..24 {
                let pos = Vec2::new((i as f64 + 0.4 * rnd()) * dx, (j as f64 + 0.4 * rnd()) * dx);
                let init = ParticleInit {
                    pos,
                    vel: g * pos,
                    rho: 1000.0,
                    mass: 1000.0 * dx * dx,
                };
                particles.push_real(init, (i * 24 + j) as u32, 0.0);
            }
        }
        particles.vel_visc = particles.vel.clone();
        // k and eps fields varying in space, nu_T from them.
        let model = crate::k_epsilon::KEpsilon::default();
        for i in 0..particles.len() {
            let x = particles.pos[i];
            particles.k[i] = 1e-3 * (1.0 + 20.0 * x.x + 5.0 * x.y * x.y);
            particles.eps[i] = 2e-3 * (1.0 + 10.0 * x.y + 3.0 * x.x * x.y);
            particles.nu_t[i] = model.eddy_viscosity(particles.k[i], particles.eps[i]);
        }
        let mut grid = CellGrid::default();
        grid.build(&particles.pos, kernel.support()).unwrap();
        let mut nl = NeighbourList::default();
        nl.build(&grid, &particles.pos, particles.len(), kernel.support(), 40);
        (particles, kernel, nl)
    }

    struct Outputs {
        drho: Vec<Real>,
        correction: Vec<Mat2>,
        gradient: Vec<VelocityGradient>,
        k_eps: Vec<KEpsSums>,
    }

    fn pass(particles: &Particles, kernel: &WendlandC2, nl: &NeighbourList, renormalise: bool) -> Outputs {
        let n = particles.len();
        let mut data = Vec::new();
        pack(particles, 1e-6, &mut data);
        let mut k_eps_data = Vec::new();
        pack_k_epsilon(particles, &mut k_eps_data);
        let terms = RateTerms {
            gravity: Vec2::zeros(),
            viscosity: 1e-6,
            eddy_viscosity: true,
            k_epsilon: true,
            alpha_c0_h: 0.0,
            renormalise,
            delta_c0_h: 0.0,
            hydrostatic_density_gradient: Vec2::zeros(),
        };
        let (mut acc, mut drho, mut sm, mut support, mut grad_c) = (
            vec![Vec2::zeros(); n],
            vec![0.0; n],
            vec![Vec2::zeros(); n],
            vec![0.0; n],
            vec![Vec2::zeros(); n],
        );
        let mut correction = vec![Mat2::zeros(); n];
        let mut gradient = vec![VelocityGradient::default(); n];
        let mut k_eps = vec![KEpsSums::default(); n];
        compute_rates(
            &PassInput {
                data: &data,
                k_eps: &k_eps_data,
                nl,
                kernel,
            },
            &terms,
            PassOutput {
                acc: &mut acc,
                drho: &mut drho,
                smoothed_vel: &mut sm,
                fluid_support: &mut support,
                concentration_gradient: &mut grad_c,
                correction: &mut correction,
                gradient: &mut gradient,
                k_eps: &mut k_eps,
            },
        );
        Outputs {
            drho,
            correction,
            gradient,
            k_eps,
        }
    }

    /// The fused pass gives the same L_i and velocity gradient as the
    /// stand-alone loops (to round-off), the exact gradient of a linear
    /// field where the support is full, and with renormalisation the exact
    /// continuity rate -rho div v there, which the plain gradient misses.
    #[test]
    fn fused_pass_matches_stand_alone_loops_and_is_exact_for_linear_fields() {
        let g = Mat2::new(0.3, -1.2, 0.7, 0.5);
        let (particles, kernel, nl) = patch(g);
        let n = particles.len();
        let fused = pass(&particles, &kernel, &nl, true);
        let plain = pass(&particles, &kernel, &nl, false);
        let mut ref_grad = vec![VelocityGradient::default(); n];
        let mut ref_l = vec![Mat2::zeros(); n];
        let input = GradientInput {
            pos: &particles.pos,
            vel_visc: &particles.vel_visc,
            rho: &particles.rho,
            mass: &particles.mass,
            nl: &nl,
            kernel: &kernel,
        };
        velocity_gradients(&input, &mut ref_grad, &mut ref_l);
        let mut l_alone = vec![Mat2::zeros(); n];
        correction_matrices(
            &particles.pos,
            &particles.rho,
            &particles.mass,
            &nl,
            &kernel,
            &mut l_alone,
        );
        let div = g.trace();
        let (mut interior, mut worst_plain) = (0, 0.0f64);
        for i in 0..n {
            assert!((fused.correction[i] - ref_l[i]).norm() <= 1e-12 * ref_l[i].norm());
            assert!((fused.correction[i] - l_alone[i]).norm() <= 1e-12 * l_alone[i].norm());
            let (a, b) = (fused.gradient[i], ref_grad[i]);
            assert!(
                (a.gradient - b.gradient).norm() <= 1e-12 * (1.0 + b.gradient.norm()),
                "particle {i}"
            );
            assert!((a.unity_gradient - b.unity_gradient).abs() <= 1e-9 * (1.0 + b.unity_gradient));
            let x = particles.pos[i];
            if (0.04..0.19).contains(&x.x) && (0.04..0.19).contains(&x.y) {
                interior += 1;
                assert!(
                    (a.gradient - g).norm() < 1e-9 * g.norm(),
                    "particle {i}: {}",
                    a.gradient
                );
                let exact = -1000.0 * div;
                assert!(
                    (fused.drho[i] - exact).abs() < 1e-9 * exact.abs(),
                    "particle {i}: {}",
                    fused.drho[i]
                );
                worst_plain = worst_plain.max((plain.drho[i] - exact).abs() / exact.abs());
            }
        }
        assert!(interior > 150);

        // The k-epsilon rates from the fused sums equal the stand-alone loop's.
        let model = crate::k_epsilon::KEpsilon::default();
        let strain_sq: Vec<Real> = ref_grad.iter().map(|g| g.strain_magnitude().powi(2)).collect();
        let mut reference = vec![crate::k_epsilon::KEpsRates::default(); n];
        let input = crate::k_epsilon::KEpsInput {
            pos: &particles.pos,
            rho: &particles.rho,
            mass: &particles.mass,
            nu_t: &particles.nu_t,
            k: &particles.k,
            eps: &particles.eps,
            strain_sq: &strain_sq,
            nl: &nl,
            kernel: &kernel,
        };
        crate::k_epsilon::k_epsilon_rates(&model, &input, &mut reference);
        let mut diffusing = 0;
        for i in 0..n {
            let (p, s) = (&particles, &fused.k_eps[i]);
            let got = model.rates(p.k[i], p.eps[i], p.nu_t[i], strain_sq[i], s);
            let want = reference[i];
            let close = |a: Real, b: Real| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
            assert!(close(got.k_source, want.k_source), "particle {i}: {got:?} vs {want:?}");
            assert!(
                close(got.eps_source, want.eps_source),
                "particle {i}: {got:?} vs {want:?}"
            );
            assert!(close(got.eps_sink, want.eps_sink) && close(got.k_sink, want.k_sink));
            diffusing += (s.diffusion_k.abs() > 1e-9) as usize;
        }
        assert!(
            diffusing > n / 2,
            "the k field does not diffuse: the comparison has no teeth"
        );
        assert!(
            worst_plain > 0.02,
            "the plain rate is nearly exact too ({worst_plain}): the test has no teeth"
        );
    }
}
