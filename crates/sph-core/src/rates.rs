//! The fused interaction pass of one stage: pressure and viscous
//! accelerations, density rate, the Shepard-averaged velocity for XSPH, and
//! (where a scene uses them) the moment matrix of the gradient
//! renormalisation and the velocity gradient of the turbulence models.
//!
//! **Every particle gathers.** Each particle evaluates the pairs of its
//! full neighbour list and writes only its own sums: its real neighbours
//! four at a time through the vector lanes of [`lanes`] (two sweeps over
//! the lane groups: where each pair stands, then its terms), the rest of
//! its list and its images through the scalar [`pair`]. With
//! `PairPrecision::Single` the real neighbours go eight at a time through
//! the single-precision lanes of [`lanes_f32`] instead, the last group
//! filled up with [`lanes::PADDING`]. A pair of real
//! particles is so evaluated twice, once from each side, but nothing is
//! scattered, and the sums get their terms in an order fixed by the
//! particle order alone, whatever the number of threads.
//!
//! The pair loop reads one packed record per neighbour ([`PairData`]: the
//! divisions p/rho^2, m/rho and rho nu done once per particle, not once per
//! pair) and is monomorphised over the terms a scene uses (bits of `TERMS`),
//! so a term that is off is not even a branch in the loop.
//!
//! **The reference: each pair once, scalar.** Every term of a pair of real
//! particles is odd or even in the pair, so a pass can evaluate a pair once,
//! from the half list of its lower index (`NeighbourList::upper_split`),
//! and add its terms to both particles (in blocks of B consecutive indices,
//! B at least the lists' reach, the even blocks in parallel, then the odd
//! ones, for the same thread independence). Until session 21 that was the
//! pass, with the lanes scattering their four j-sums back; gathering
//! instead costs the second evaluation but saves the scatter, and measured
//! x1.0-1.04 on T1 with the mixing length, x1.10-1.13 with k-epsilon
//! (three more sums per side) and x1.10-1.30 on the dam break, whose light
//! pair had kept the scalar loop (BENCHMARKS.md "Session 21"). The scalar
//! pass of each pair once stays as the tests' reference: an implementation
//! that shares only [`pair`] with the lanes' pass, against which the tests
//! hold it for every set of terms.
//!
//! Sums that need the renormalisation L_i = M_i^-1 of particle i are
//! accumulated unrenormalised and corrected once at the end, because L_i
//! does not depend on the neighbour: sum_j m_j v_ij . (L_i gradW_ij) =
//! L_i : B_i with B_i = sum_j m_j v_ij gradW_ij^T, and the velocity gradient
//! sum_j V_j (v_j - v_i) (L_i gradW_ij)^T = A_i L_i^T. One neighbour loop
//! therefore serves continuity, momentum and the turbulence models.

mod lanes;
mod lanes_f32;

pub use lanes_f32::{pack_f32, PairData32};

use rayon::prelude::*;

use crate::continuity::divergence_term;
use crate::kernel::WendlandC2;
use crate::math::{Mat2, Real, Vec2};
use crate::momentum::{artificial_viscosity, pressure_coefficient, viscous_coefficient, VISCOUS_ETA_SQ};
use crate::neighbours::NeighbourList;
use crate::particles::Particles;
use crate::renormalise::correction_from_moment;
use crate::velocity_gradient::VelocityGradient;
use crate::xsph::ShepardSum;

/// What the pair loop reads of one particle (real or image), packed so that
/// a neighbour costs one gather of 104 bytes instead of one per field.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct PairData {
    /// Position [m].
    pub pos: Vec2,
    /// Velocity [m/s].
    pub vel: Vec2,
    /// Velocity for the viscous term and the velocity gradient [m/s]: a
    /// real particle's own velocity ([`pack`] sees to it, and the lanes
    /// rely on it), an image's that of its wall (no-slip ghosts: -v).
    pub vel_visc: Vec2,
    /// Mass [kg/m].
    pub mass: Real,
    /// Volume m / rho [m^2/m].
    pub vol: Real,
    /// p / rho^2 [Pa m^6/kg^2].
    pub p_over_rho2: Real,
    /// Dynamic viscosity rho (nu + nu_T) [Pa s].
    pub mu: Real,
    /// Density [kg/m^3].
    pub rho: Real,
    /// 1 / rho [m^3/kg].
    pub inv_rho: Real,
    /// Particle id (an image carries its source's id).
    pub id: u32,
}

// The lanes load two neighbouring fields of a record at once
// (`lanes::Pair`): those pairs must stay side by side.
const _: () = {
    use std::mem::offset_of;
    assert!(offset_of!(PairData, vol) == offset_of!(PairData, mass) + 8);
    assert!(offset_of!(PairData, mu) == offset_of!(PairData, p_over_rho2) + 8);
};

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
            vel_visc: if j < p.n_real { p.vel[j] } else { p.vel_visc[j] },
            mass: p.mass[j],
            vol: p.mass[j] / rho,
            p_over_rho2: p.p[j] / (rho * rho),
            mu: rho * (viscosity + p.nu_t[j]),
            rho,
            inv_rho: 1.0 / rho,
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
    /// Single-precision records of the particles ([`pack_f32`]): if not
    /// empty, the real pairs go through the single-precision lanes.
    pub data32: &'a [PairData32],
    /// Reference density [kg/m^3] (the single-precision records hold
    /// rho - rho0).
    pub rho0: Real,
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
    /// Compute the velocity gradient (and the moment matrix it needs), which
    /// the turbulence models read; the mixing length reads it once a step.
    pub velocity_gradient: bool,
    /// Also sum the k-epsilon diffusion and eps average (needs
    /// `eddy_viscosity` and `velocity_gradient`).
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

/// The optional terms of a `TERMS` value, decoded once for the scalar
/// pair, the lanes and the pass.
#[derive(Clone, Copy)]
struct TermSet {
    viscous: bool,
    av: bool,
    renorm: bool,
    diffusion: bool,
    gradient: bool,
    keps: bool,
    /// The moment matrix M_i (for the renormalisation or the gradient).
    moments: bool,
}

impl TermSet {
    #[inline(always)]
    const fn of(terms: u8) -> Self {
        let renorm = terms & RENORMALISE != 0;
        let gradient = terms & VELOCITY_GRADIENT != 0;
        Self {
            viscous: terms & VISCOUS != 0,
            av: terms & ARTIFICIAL_VISCOSITY != 0,
            renorm,
            diffusion: terms & DENSITY_DIFFUSION != 0,
            gradient,
            keps: terms & K_EPSILON != 0,
            moments: renorm || gradient,
        }
    }
}

/// Run the pass for every real particle.
pub fn compute_rates(input: &PassInput, terms: &RateTerms, out: PassOutput) -> RateMaxima {
    dispatch::<true>(input, terms, out)
}

/// [`compute_rates`] (`LANES`: the gather with the lanes) or the reference
/// pass, each pair once and scalar (the module's note).
fn dispatch<const LANES: bool>(input: &PassInput, terms: &RateTerms, out: PassOutput) -> RateMaxima {
    let bit = |on: bool, b: u8| if on { b } else { 0 };
    let flags = bit(terms.viscosity > 0.0 || terms.eddy_viscosity, VISCOUS)
        | bit(terms.alpha_c0_h > 0.0, ARTIFICIAL_VISCOSITY)
        | bit(terms.renormalise, RENORMALISE)
        | bit(terms.delta_c0_h > 0.0, DENSITY_DIFFUSION)
        | bit(terms.velocity_gradient, VELOCITY_GRADIENT)
        | bit(
            terms.k_epsilon && terms.eddy_viscosity && terms.velocity_gradient,
            K_EPSILON,
        );
    macro_rules! with_flags {
        ($($f:literal)*) => {
            match flags {
                $($f => run::<$f, LANES>(input, terms, out),)*
                _ => unreachable!("term flags {flags}"),
            }
        };
    }
    // k-epsilon comes only with the eddy viscosity: 49 = 32 + 16 + 1, and so on.
    with_flags!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31
                49 51 53 55 57 59 61 63)
}

/// The sums of one particle, accumulated from both sides of its pairs.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairSums {
    acc: Vec2,
    drho: Real,
    /// sum_j m_j v_ij gradW_ij^T (renormalised continuity).
    b: Mat2,
    /// Moment matrix M_i.
    m: Mat2,
    /// sum_j V_j (v_j - v_i) gradW_ij^T (velocity gradient).
    a: Mat2,
    shepard: ShepardSum,
    support: Real,
    grad_c: Vec2,
    dk: Real,
    de: Real,
    eps_sum: Real,
}

/// Fewest particles a thread takes at a time in the gather, and the
/// smallest block of the reference pass (a block must also be at least the
/// neighbour lists' reach, so that its pairs touch only itself and the
/// next block).
const MIN_BLOCK: usize = 64;

/// What one pair adds to the sums of i and, with `BOTH` (a real
/// neighbour; an image is not integrated), of j.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair<const TERMS: u8, const BOTH: bool>(
    di: &PairData,
    dj: &PairData,
    kei: &KEpsData,
    kej: &KEpsData,
    terms: &RateTerms,
    k: &WendlandC2,
    si: &mut PairSums,
    sj: &mut PairSums,
) {
    let TermSet {
        viscous,
        av,
        renorm,
        diffusion,
        gradient,
        keps,
        moments,
    } = TermSet::of(TERMS);
    let h_sq = k.h() * k.h();
    let rij = di.pos - dj.pos;
    let r_sq = rij.norm_squared();
    // (Skipping the skin's pairs beyond the support costs a mispredicted
    // branch one time in six, but measured cheaper than running every term
    // on them with W = F = 0.)
    if r_sq >= k.support_sq() {
        return;
    }
    let (w, f) = k.value_and_gradient_factor(r_sq);
    let grad = rij * f;
    let vij = di.vel - dj.vel;
    let rho_sum = di.rho + dj.rho;
    // The pair's one division: the artificial viscosity and the density
    // diffusion divide by r^2 + 0.01 h^2, the viscous terms by r^2 + eta^2,
    // the artificial viscosity and k-epsilon by rho_i + rho_j; one
    // reciprocal of the product of those the scene's terms use gives each.
    let den_a = if av || diffusion { r_sq + 0.01 * h_sq } else { 1.0 };
    let den_v = if viscous { r_sq + VISCOUS_ETA_SQ * h_sq } else { 1.0 };
    let den_rho = if av || keps { rho_sum } else { 1.0 };
    let inv = 1.0 / (den_a * den_v * den_rho);
    let inv_a = inv * den_v * den_rho;
    let inv_v = inv * den_a * den_rho;
    let inv_rho_sum = inv * den_a * den_v;
    let mut c = pressure_coefficient(di.p_over_rho2, dj.p_over_rho2);
    if av {
        c += artificial_viscosity(terms.alpha_c0_h, vij, rij, inv_a * inv_rho_sum);
    }
    let mut acc_i = -dj.mass * c * grad;
    let mut acc_j = di.mass * c * grad;
    let (mut dk, mut de) = (0.0, 0.0);
    if viscous {
        let vij_visc = di.vel_visc - dj.vel_visc;
        let mu = viscous_coefficient(di.mu + dj.mu, r_sq, f, inv_v);
        acc_i += (dj.vol * mu * di.inv_rho) * vij_visc;
        acc_j -= (di.vol * mu * dj.inv_rho) * vij_visc;
        if keps {
            // The k and eps diffusion with the eddy viscosity (sigma applied
            // by the model), in the viscous form.
            let cke = 2.0 * (kei.nu_t + kej.nu_t) * inv_rho_sum * f * r_sq * inv_v;
            dk = cke * (kei.k - kej.k);
            de = cke * (kei.eps - kej.eps);
        }
    }
    let div = divergence_term(vij, grad);
    let outer = if renorm { vij * grad.transpose() } else { Mat2::zeros() };
    // M_i = sum_j V_j gradW_ij (x_j - x_i)^T = -sum_j V_j F r r^T.
    let rr = if moments {
        f * (rij * rij.transpose())
    } else {
        Mat2::zeros()
    };
    let dvv = if gradient {
        (dj.vel_visc - di.vel_visc) * grad.transpose()
    } else {
        Mat2::zeros()
    };
    // Density diffusion of the departure from hydrostatic density (delta-SPH
    // with the hydrostatic part taken out, so still water and a free surface
    // are left alone); antisymmetric in the pair.
    let dd = if diffusion {
        let psi = (di.rho - dj.rho) - terms.hydrostatic_density_gradient.dot(&rij);
        2.0 * terms.delta_c0_h * psi * f * r_sq * inv_a
    } else {
        0.0
    };
    let t = PairTerms {
        outer,
        div,
        dd,
        rr,
        dvv,
        dk,
        de,
        w,
        grad,
    };
    let own_image = !BOTH && dj.id == di.id;
    add_side::<TERMS>(si, &t, acc_i, dj.mass, dj.vol, 1.0, dj.vel, kej.eps, own_image);
    if BOTH {
        add_side::<TERMS>(sj, &t, acc_j, di.mass, di.vol, -1.0, di.vel, kei.eps, false);
    }
}

/// The terms of one pair that both sides receive, before each side's
/// mass, volume and sign.
struct PairTerms {
    outer: Mat2,
    div: Real,
    dd: Real,
    rr: Mat2,
    dvv: Mat2,
    dk: Real,
    de: Real,
    w: Real,
    grad: Vec2,
}

/// Add a pair's terms to one side: i (sign +1) or j (sign -1), with the
/// other side's mass, volume, velocity and eps. (A function, not a
/// closure in [`pair`]: the compiler left the closure out of line once
/// `rates` also had the lanes, and the scalar pass ran 20 % slower.)
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add_side<const TERMS: u8>(
    s: &mut PairSums,
    t: &PairTerms,
    acc: Vec2,
    m_other: Real,
    vol_other: Real,
    sign: Real,
    vel_other: Vec2,
    eps_other: Real,
    own_image: bool,
) {
    let TermSet {
        renorm,
        diffusion,
        gradient,
        keps,
        moments,
        ..
    } = TermSet::of(TERMS);
    s.acc += acc;
    if renorm {
        s.b += m_other * t.outer;
    } else {
        s.drho += m_other * t.div;
    }
    if diffusion {
        s.drho += sign * t.dd * vol_other;
    }
    if moments {
        s.m -= vol_other * t.rr;
    }
    if gradient {
        s.a += vol_other * t.dvv;
    }
    if keps {
        s.dk += sign * m_other * t.dk;
        s.de += sign * m_other * t.de;
        s.eps_sum += vol_other * t.w * eps_other;
    }
    s.shepard.add(vol_other, t.w, vel_other);
    s.grad_c += sign * vol_other * t.grad;
    if !own_image {
        s.support += vol_other * t.w;
    }
}

thread_local! {
    /// Each thread's [`lanes::Geometry`] of the lane groups of the particle
    /// it gathers (the lists' stride bounds it; reused, so no allocation
    /// per particle).
    static GEOMETRY: std::cell::RefCell<Vec<lanes::Geometry>> = const { std::cell::RefCell::new(Vec::new()) };
    /// The same for the single-precision lanes.
    static GEOMETRY_F32: std::cell::RefCell<Vec<lanes_f32::Geometry>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Particle i's pairs with its real neighbours `reals` through the
/// single-precision lanes, eight at a time, the last group filled up with
/// the padding record (massless and far: it adds nothing), into `si`.
#[inline(always)]
fn single_precision_lanes<'a, const TERMS: u8>(
    i: usize,
    reals: &[u32],
    input: &PassInput<'a>,
    terms: &RateTerms,
    ke: &impl Fn(usize) -> &'a KEpsData,
    si: &mut PairSums,
) {
    const L: usize = lanes_f32::LANES;
    let (data, data32, k) = (input.data, input.data32, input.kernel);
    let (di, kei) = (&data[i], ke(i));
    let own = lanes_f32::Own::new(di, &data32[i], kei);
    let mut sums = lanes_f32::LaneSums::default();
    let groups = reals.chunks_exact(L);
    let tail = groups.remainder();
    let js = |group: &[u32]| -> [usize; L] { std::array::from_fn(|l| group[l] as usize) };
    GEOMETRY_F32.with_borrow_mut(|geo| {
        geo.clear();
        geo.extend(groups.clone().map(|g| {
            let js = js(g);
            lanes_f32::geometry::<TERMS>(di, &own, &js.map(|j| &data[j]), &js.map(|j| &data32[j]), k, input.rho0)
        }));
        for (group, g) in groups.zip(geo.iter()) {
            let js = js(group);
            lanes_f32::pair_lanes::<TERMS>(&own, js.map(|j| &data32[j]), g, js.map(ke), terms, &mut sums);
        }
    });
    if !tail.is_empty() {
        let (none, pad32) = (KEpsData::default(), PairData32::default());
        let d: [&PairData; L] = std::array::from_fn(|l| tail.get(l).map_or(&lanes::PADDING, |&j| &data[j as usize]));
        let d32: [&PairData32; L] = std::array::from_fn(|l| tail.get(l).map_or(&pad32, |&j| &data32[j as usize]));
        let kes: [&KEpsData; L] = std::array::from_fn(|l| tail.get(l).map_or(&none, |&j| ke(j as usize)));
        let g = lanes_f32::geometry::<TERMS>(di, &own, &d, &d32, k, input.rho0);
        lanes_f32::pair_lanes::<TERMS>(&own, d32, &g, kes, terms, &mut sums);
    }
    sums.add_to::<TERMS>(si);
}

fn run<const TERMS: u8, const LANES: bool>(input: &PassInput, terms: &RateTerms, out: PassOutput) -> RateMaxima {
    let keps = TermSet::of(TERMS).keps;
    let k = input.kernel;
    let w0 = k.value(0.0);
    let data = input.data;
    let n = out.acc.len();
    let nl = input.nl;
    let none = KEpsData::default();
    let ke = |j: usize| if keps { &input.k_eps[j] } else { &none };
    // Each sum starts with the particle's own terms.
    let own = |i: usize| {
        let di = &data[i];
        PairSums {
            acc: terms.gravity,
            shepard: ShepardSum::with_self(di.vol, w0, di.vel),
            eps_sum: if keps { di.vol * w0 * ke(i).eps } else { 0.0 },
            ..PairSums::default()
        }
    };
    if LANES && !input.data32.is_empty() {
        finish::<TERMS>(data, out, |i| {
            let mut si = own(i);
            let (di, kei) = (&data[i], ke(i));
            let (reals, images) = nl.split(i);
            single_precision_lanes::<TERMS>(i, reals, input, terms, &ke, &mut si);
            let mut unused = PairSums::default();
            for &j in images {
                let j = j as usize;
                pair::<TERMS, false>(di, &data[j], kei, ke(j), terms, k, &mut si, &mut unused);
            }
            si
        })
    } else if LANES {
        // The sums live only while the particle's outputs are written.
        finish::<TERMS>(data, out, |i| {
            let mut si = own(i);
            let di = &data[i];
            let kei = ke(i);
            let (reals, images) = nl.split(i);
            let groups = reals.chunks_exact(lanes::LANES);
            let rest = groups.remainder();
            if groups.len() > 0 {
                let mut lane_sums = lanes::LaneSums::default();
                let js = |group: &[u32]| -> [usize; lanes::LANES] { std::array::from_fn(|l| group[l] as usize) };
                GEOMETRY.with_borrow_mut(|geo| {
                    geo.clear();
                    geo.extend(
                        groups
                            .clone()
                            .map(|g| lanes::geometry::<TERMS>(di, &js(g).map(|j| &data[j]), k)),
                    );
                    for (group, g) in groups.zip(geo.iter()) {
                        let js = js(group);
                        lanes::pair_lanes::<TERMS>(di, js.map(|j| &data[j]), g, kei, js.map(ke), terms, &mut lane_sums);
                    }
                });
                lane_sums.add_to::<TERMS>(&mut si);
            }
            let mut unused = PairSums::default();
            for &j in rest.iter().chain(images) {
                let j = j as usize;
                pair::<TERMS, false>(di, &data[j], kei, ke(j), terms, k, &mut si, &mut unused);
            }
            si
        })
    } else {
        let mut sums: Vec<PairSums> = (0..n).into_par_iter().map(own).collect();
        each_pair_once::<TERMS>(input, terms, &mut sums, ke);
        finish::<TERMS>(data, out, |i| sums[i])
    }
}

/// The reference pass (the module's note): every pair once, from the half
/// list of its lower index, added to both particles. Blocks of B
/// consecutive particles, B at least the lists' reach, so that a block's
/// pairs touch only itself and the next block: the even blocks run in
/// parallel (block 2c owns chunk [2cB, 2cB + 2B) of the sums), then the odd
/// ones. Each sum therefore gets its terms in an order fixed by the
/// particle order alone, whatever the number of threads.
fn each_pair_once<'a, const TERMS: u8>(
    input: &PassInput<'a>,
    terms: &RateTerms,
    sums: &mut [PairSums],
    ke: impl Fn(usize) -> &'a KEpsData + Sync,
) {
    let (data, nl, k) = (input.data, input.nl, input.kernel);
    let n = sums.len();
    let block = nl.reach().max(MIN_BLOCK);
    let run_block = |first: usize, chunk: &mut [PairSums]| {
        let last = (first + block).min(n);
        for i in first..last {
            let di = &data[i];
            let kei = ke(i);
            let mut si = chunk[i - first];
            let (reals, images) = nl.upper_split(i);
            for &j in reals {
                let j = j as usize;
                pair::<TERMS, true>(di, &data[j], kei, ke(j), terms, k, &mut si, &mut chunk[j - first]);
            }
            let mut unused = PairSums::default();
            for &j in images {
                let j = j as usize;
                pair::<TERMS, false>(di, &data[j], kei, ke(j), terms, k, &mut si, &mut unused);
            }
            chunk[i - first] = si;
        }
    };
    sums.par_chunks_mut(2 * block)
        .enumerate()
        .for_each(|(c, chunk)| run_block(2 * c * block, chunk));
    if n > block {
        sums[block..]
            .par_chunks_mut(2 * block)
            .enumerate()
            .for_each(|(c, chunk)| run_block((2 * c + 1) * block, chunk));
    }
}

/// Per particle: apply the renormalisation and write the outputs.
/// `sum_of(i)`: particle i's sums (gathered there, or read from the
/// reference pass's array).
fn finish<const TERMS: u8>(
    data: &[PairData],
    out: PassOutput,
    sum_of: impl Fn(usize) -> PairSums + Sync,
) -> RateMaxima {
    let TermSet {
        renorm,
        gradient,
        keps,
        moments,
        ..
    } = TermSet::of(TERMS);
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
        .with_min_len(MIN_BLOCK)
        .map(
            |(i, ((((acc_out, drho_out), (sm_out, support_out)), grad_c_out), ((l_out, g_out), ke_out)))| {
                let s = &sum_of(i);
                let mut drho = s.drho;
                if moments {
                    let l = correction_from_moment(s.m);
                    if renorm {
                        drho += l.component_mul(&s.b).sum();
                    }
                    *l_out = l;
                    if gradient {
                        *g_out = VelocityGradient {
                            gradient: s.a * l.transpose(),
                            unity_gradient: s.grad_c.norm(),
                        };
                    }
                }
                *acc_out = s.acc;
                *drho_out = drho;
                *sm_out = s.shepard.average();
                if keps {
                    *ke_out = KEpsSums {
                        diffusion_k: s.dk,
                        diffusion_eps: s.de,
                        eps_average: s.eps_sum / s.shepard.weight,
                    };
                }
                *support_out = s.support;
                *grad_c_out = s.grad_c;
                RateMaxima {
                    speed: data[i].vel.norm(),
                    acc: s.acc.norm(),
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
    use crate::scene::PairPrecision;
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

    /// Every output of a pass.
    struct Outputs {
        acc: Vec<Vec2>,
        drho: Vec<Real>,
        smoothed_vel: Vec<Vec2>,
        support: Vec<Real>,
        grad_c: Vec<Vec2>,
        correction: Vec<Mat2>,
        gradient: Vec<VelocityGradient>,
        k_eps: Vec<KEpsSums>,
    }

    /// One pass with (`LANES`) or without the lanes.
    fn run_pass<const LANES: bool>(
        data: &[PairData],
        data32: &[PairData32],
        k_eps: &[KEpsData],
        nl: &NeighbourList,
        kernel: &WendlandC2,
        terms: &RateTerms,
        n: usize,
    ) -> Outputs {
        let mut o = Outputs {
            acc: vec![Vec2::zeros(); n],
            drho: vec![0.0; n],
            smoothed_vel: vec![Vec2::zeros(); n],
            support: vec![0.0; n],
            grad_c: vec![Vec2::zeros(); n],
            correction: vec![Mat2::zeros(); n],
            gradient: vec![VelocityGradient::default(); n],
            k_eps: vec![KEpsSums::default(); n],
        };
        dispatch::<LANES>(
            &PassInput {
                data,
                k_eps,
                nl,
                kernel,
                data32,
                rho0: 1000.0,
            },
            terms,
            PassOutput {
                acc: &mut o.acc,
                drho: &mut o.drho,
                smoothed_vel: &mut o.smoothed_vel,
                fluid_support: &mut o.support,
                concentration_gradient: &mut o.grad_c,
                correction: &mut o.correction,
                gradient: &mut o.gradient,
                k_eps: &mut o.k_eps,
            },
        );
        o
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
            velocity_gradient: true,
            k_epsilon: true,
            alpha_c0_h: 0.0,
            renormalise,
            delta_c0_h: 0.0,
            hydrostatic_density_gradient: Vec2::zeros(),
        };
        run_pass::<true>(&data, &[], &k_eps_data, nl, kernel, &terms, n)
    }

    /// A disordered strip of 40 x 16 particles sorted by cell, with mirror
    /// images of its lowest rows below y = 0 (images of i itself among
    /// them), random velocities, densities, pressures, nu_T, k and eps; the
    /// kernel and the neighbour lists (reach above the smallest block).
    fn strip() -> (Particles, WendlandC2, NeighbourList) {
        let dx = 0.01;
        let kernel = WendlandC2::new(1.5 * dx);
        let mut seed = 4242u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut p = Particles::default();
        // A long strip, so that the blocks are many and the reach matters.
        let (nx, ny) = (40, 16);
        for i in 0..nx {
            for j in 0..ny {
                let pos = Vec2::new((i as f64 + 0.5 + 0.3 * rnd()) * dx, (j as f64 + 0.5 + 0.3 * rnd()) * dx);
                let init = ParticleInit {
                    pos,
                    vel: Vec2::new(rnd(), rnd()),
                    rho: 1000.0 * (1.0 + 0.02 * rnd()),
                    mass: 1000.0 * dx * dx * (1.0 + 0.1 * rnd()),
                };
                p.push_real(init, (i * ny + j) as u32, 500.0 * rnd());
                let k = p.len() - 1;
                p.nu_t[k] = 1e-4 * (1.0 + rnd());
                p.k[k] = 1e-3 * (1.0 + rnd());
                p.eps[k] = 1e-3 * (1.0 + rnd());
            }
        }
        // Reals sorted by cell, as the solver keeps them.
        let mut grid = CellGrid::default();
        grid.build(&p.pos, 2.2 * kernel.h()).unwrap();
        let order = grid.entries().to_vec();
        let mut scratch = crate::particles::PermuteScratch::default();
        p.permute_real(&order, &mut scratch);
        let n = p.len();
        p.vel_visc = p.vel.clone();
        // Mirror images of the first rows below the bed.
        let sources: Vec<usize> = (0..n).filter(|&i| p.pos[i].y < 2.2 * kernel.h()).collect();
        p.push_image_slots(sources.len());
        for (k, &s) in sources.iter().enumerate() {
            let m = n + k;
            p.pos[m] = Vec2::new(p.pos[s].x, -p.pos[s].y);
            p.vel[m] = Vec2::new(p.vel[s].x, -p.vel[s].y);
            p.vel_visc[m] = -p.vel[s];
            p.rho[m] = p.rho[s];
            p.p[m] = p.p[s];
            p.mass[m] = p.mass[s];
            p.id[m] = p.id[s];
            p.nu_t[m] = p.nu_t[s];
            p.k[m] = p.k[s];
            p.eps[m] = p.eps[s];
        }
        grid.build(&p.pos, 2.2 * kernel.h()).unwrap();
        let mut nl = NeighbourList::default();
        nl.build(&grid, &p.pos, n, 2.2 * kernel.h(), 40);
        assert!(
            nl.reach() > MIN_BLOCK && 4 * nl.reach() < n,
            "reach {} of {n}",
            nl.reach()
        );
        (p, kernel, nl)
    }

    impl Outputs {
        /// Every output, one number per particle in each column.
        fn columns(self) -> Vec<Vec<Real>> {
            let o = self;
            let v2 = |v: &[Vec2], c: usize| v.iter().map(|x| x[c]).collect::<Vec<_>>();
            let mut out = vec![v2(&o.acc, 0), v2(&o.acc, 1), o.drho];
            out.extend([v2(&o.smoothed_vel, 0), v2(&o.smoothed_vel, 1), o.support]);
            out.extend([v2(&o.grad_c, 0), v2(&o.grad_c, 1)]);
            for c in 0..4 {
                out.push(o.correction.iter().map(|m| m[c]).collect());
                out.push(o.gradient.iter().map(|g| g.gradient[c]).collect());
            }
            out.push(o.gradient.iter().map(|g| g.unity_gradient).collect());
            out.push(o.k_eps.iter().map(|k| k.diffusion_k).collect());
            out.push(o.k_eps.iter().map(|k| k.diffusion_eps).collect());
            out.push(o.k_eps.iter().map(|k| k.eps_average).collect());
            out
        }
    }

    /// A real particle's record carries its own velocity as the viscous
    /// velocity (the lanes read only the velocity), whatever stands in
    /// `Particles::vel_visc`; an image keeps its wall's.
    #[test]
    fn the_record_of_a_real_particle_has_its_velocity_as_the_viscous_one() {
        let (mut p, _, _) = strip();
        let n = p.n_real;
        p.vel_visc[3] = Vec2::new(7.0, -7.0);
        let mut data = Vec::new();
        pack(&p, 1e-3, &mut data);
        assert_eq!(data[3].vel_visc, p.vel[3]);
        assert!((0..n).all(|i| data[i].vel_visc == data[i].vel));
        assert!(p.len() > n);
        assert!((n..p.len()).all(|m| data[m].vel_visc == p.vel_visc[m] && data[m].vel_visc != data[m].vel));
    }

    /// The gather pass with the lanes (four real neighbours at a time)
    /// gives every output of the reference, each pair once and scalar, to
    /// round-off, for each of the 64 ways of switching the six optional
    /// terms, on the strip with wall images (images of i itself among
    /// them): the two differ only in the order of the additions.
    #[test]
    fn lanes_equal_the_scalar_pair_for_every_term_set() {
        let worst = lanes_against_the_scalar_pair(PairPrecision::Double, 1e-11);
        assert!(
            worst > 0.0,
            "the lanes gave the reference's bits: the test compares nothing"
        );
    }

    /// The single-precision lanes (eight real neighbours at a time) give
    /// every output of the double-precision reference to single precision,
    /// for every term set: within 2e-6 of each output's largest value
    /// (measured 3.1e-7: f32's unit round-off 6e-8 times the cancellation
    /// of the pair sums on this strip of random velocities and pressures; a
    /// wrong or missing factor in a term shows as an O(1) error). And not
    /// to the bits of the double lanes: the single-precision path did run.
    #[test]
    fn single_precision_lanes_equal_the_scalar_pair_to_single_precision() {
        let worst = lanes_against_the_scalar_pair(PairPrecision::Single, 2e-6);
        assert!(
            worst > 1e-9,
            "differences of {worst:e} only: the single-precision lanes did not run"
        );
    }

    /// The largest relative difference of any output of the gather with
    /// the lanes at `precision` from the reference over the 64 term sets,
    /// each asserted within `tolerance` of the output's largest value.
    fn lanes_against_the_scalar_pair(precision: PairPrecision, tolerance: Real) -> Real {
        let (p, kernel, nl) = strip();
        let n = p.n_real;
        let mut data = Vec::new();
        pack(&p, 1e-3, &mut data);
        let mut data32 = Vec::new();
        if precision == PairPrecision::Single {
            pack_f32(&data, 1000.0, &mut data32);
        }
        let mut ke_data = Vec::new();
        pack_k_epsilon(&p, &mut ke_data);
        let width = if precision == PairPrecision::Single {
            lanes_f32::LANES
        } else {
            lanes::LANES
        };
        let grouped = (0..n).filter(|&i| nl.split(i).0.len() >= 4 * width).count();
        assert!(grouped > n / 2, "only {grouped} of {n} particles have four lane groups");
        let mut worst_relative: Real = 0.0;
        for set in 0..64u32 {
            let on = |b: u32| set & (1 << b) != 0;
            let terms = RateTerms {
                gravity: Vec2::new(0.3, -9.81),
                viscosity: if on(0) { 1e-3 } else { 0.0 },
                eddy_viscosity: on(1),
                velocity_gradient: on(1),
                k_epsilon: on(2),
                alpha_c0_h: if on(3) { 0.03 } else { 0.0 },
                renormalise: on(4),
                delta_c0_h: if on(5) { 0.03 } else { 0.0 },
                hydrostatic_density_gradient: Vec2::new(0.0, -1000.0 * 9.81 / 400.0),
            };
            let lane = run_pass::<true>(&data, &data32, &ke_data, &nl, &kernel, &terms, n).columns();
            let scalar = run_pass::<false>(&data, &[], &ke_data, &nl, &kernel, &terms, n).columns();
            for (field, (a, b)) in lane.iter().zip(&scalar).enumerate() {
                let scale = b.iter().fold(Real::MIN_POSITIVE, |m, x| m.max(x.abs()));
                let worst = a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, Real::max);
                assert!(
                    worst <= tolerance * scale,
                    "term set {set:06b}, output {field}: lanes differ by {worst:e} (scale {scale:e})"
                );
                worst_relative = worst_relative.max(worst / scale);
            }
        }
        worst_relative
    }

    /// Both passes (the gather with the lanes, and the reference: each
    /// pair once, applied to both particles, in colour blocks) give every
    /// output of the plain gather over the full lists, written here from
    /// the paper's formulas, on a disordered patch with wall images below
    /// y = 0 (images of i itself among them), with every term on; and the
    /// same bits on 1 and 2 threads.
    #[test]
    fn both_passes_equal_the_formulas_over_full_lists() {
        let (p, kernel, nl) = strip();
        let n = p.n_real;
        let dx = 0.01;

        let nu = 1e-3;
        let mut data = Vec::new();
        pack(&p, nu, &mut data);
        let mut ke_data = Vec::new();
        pack_k_epsilon(&p, &mut ke_data);
        let gravity = Vec2::new(0.3, -9.81);
        let g_rho = Vec2::new(0.0, -1000.0 * 9.81 / 400.0);
        for renormalise in [false, true] {
            let terms = RateTerms {
                gravity,
                viscosity: nu,
                eddy_viscosity: true,
                velocity_gradient: true,
                k_epsilon: true,
                alpha_c0_h: 0.1 * 20.0 * kernel.h(),
                renormalise,
                delta_c0_h: 0.1 * 20.0 * kernel.h(),
                hydrostatic_density_gradient: g_rho,
            };
            for lanes in [true, false] {
                let run_pass = |threads: usize| {
                    let mut o = (
                        vec![Vec2::zeros(); n],
                        vec![0.0; n],
                        vec![Vec2::zeros(); n],
                        vec![0.0; n],
                        vec![Vec2::zeros(); n],
                        vec![Mat2::zeros(); n],
                        vec![VelocityGradient::default(); n],
                        vec![KEpsSums::default(); n],
                    );
                    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
                    pool.install(|| {
                        let pass = if lanes { dispatch::<true> } else { dispatch::<false> };
                        pass(
                            &PassInput {
                                data: &data,
                                k_eps: &ke_data,
                                nl: &nl,
                                kernel: &kernel,
                                data32: &[],
                                rho0: 1000.0,
                            },
                            &terms,
                            PassOutput {
                                acc: &mut o.0,
                                drho: &mut o.1,
                                smoothed_vel: &mut o.2,
                                fluid_support: &mut o.3,
                                concentration_gradient: &mut o.4,
                                correction: &mut o.5,
                                gradient: &mut o.6,
                                k_eps: &mut o.7,
                            },
                        )
                    });
                    o
                };
                let one = run_pass(1);
                let two = run_pass(2);
                assert!(one.0 == two.0 && one.1 == two.1 && one.2 == two.2 && one.7 == two.7);

                let h_sq = kernel.h() * kernel.h();
                let close_v = |a: Vec2, b: Vec2, scale: Real| (a - b).norm() <= 1e-10 * scale;
                for i in 0..n {
                    let (xi, vi, ri) = (p.pos[i], p.vel[i], p.rho[i]);
                    let (mut acc, mut drho, mut b, mut m) = (gravity, 0.0, Mat2::zeros(), Mat2::zeros());
                    let (mut wv, mut ws) = (
                        p.mass[i] / ri * kernel.value(0.0) * vi,
                        p.mass[i] / ri * kernel.value(0.0),
                    );
                    let (mut support, mut grad_c, mut dk) = (0.0, Vec2::zeros(), 0.0);
                    let (mut acc_scale, mut drho_scale) = (gravity.norm(), 0.0);
                    for &j in nl.of(i) {
                        let j = j as usize;
                        let rij = xi - p.pos[j];
                        let r = rij.norm();
                        if r >= kernel.support() {
                            continue;
                        }
                        let (w, f) = kernel.value_and_gradient_factor(r * r);
                        let grad = rij * f;
                        let (vj, rj, mj) = (p.vel[j], p.rho[j], p.mass[j]);
                        let vij = vi - vj;
                        let pi_ij = -20.0 * 0.1 * kernel.h() * vij.dot(&rij).min(0.0)
                            / (r * r + 0.01 * h_sq)
                            / (0.5 * (ri + rj));
                        let pressure = -mj * (p.p[i] / (ri * ri) + p.p[j] / (rj * rj) + pi_ij) * grad;
                        let mu_sum = ri * (nu + p.nu_t[i]) + rj * (nu + p.nu_t[j]);
                        let visc =
                            mj / rj * mu_sum / ri * f * r * r / (r * r + VISCOUS_ETA_SQ * h_sq) * (vi - p.vel_visc[j]);
                        acc += pressure + visc;
                        acc_scale += pressure.norm() + visc.norm();
                        if renormalise {
                            b += mj * vij * grad.transpose();
                        } else {
                            drho += mj * vij.dot(&grad);
                        }
                        let psi = ri - rj - g_rho.dot(&rij);
                        drho += 2.0 * 0.1 * 20.0 * kernel.h() * psi * f * r * r / (r * r + 0.01 * h_sq) * mj / rj;
                        drho_scale += (mj * vij.dot(&grad)).abs();
                        m -= mj / rj * f * rij * rij.transpose();
                        wv += mj / rj * w * vj;
                        ws += mj / rj * w;
                        if p.id[j] != p.id[i] {
                            support += mj / rj * w;
                        }
                        grad_c += mj / rj * grad;
                        dk += mj * 2.0 * (p.nu_t[i] + p.nu_t[j]) / (ri + rj) * f * r * r
                            / (r * r + VISCOUS_ETA_SQ * h_sq)
                            * (p.k[i] - p.k[j]);
                    }
                    if renormalise {
                        drho += correction_from_moment(m).component_mul(&b).sum();
                    }
                    assert!(close_v(one.0[i], acc, acc_scale), "acc {i}: {} vs {acc}", one.0[i]);
                    assert!(
                        (one.1[i] - drho).abs() <= 1e-9 * drho_scale,
                        "drho {i}: {} vs {drho}",
                        one.1[i]
                    );
                    assert!(close_v(one.2[i], wv / ws, vi.norm() + 1.0), "XSPH average {i}");
                    assert!((one.3[i] - support).abs() <= 1e-12, "support {i}");
                    assert!(close_v(one.4[i], grad_c, 1.0 / dx), "concentration gradient {i}");
                    assert!(
                        (one.7[i].diffusion_k - dk).abs() <= 1e-9 * (1.0 + dk.abs()),
                        "k diffusion {i}"
                    );
                }
            }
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
