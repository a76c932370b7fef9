//! Four real neighbours of a particle at once: the pair terms of
//! [`super::pair`] with every per-pair quantity an `f64x4`, four lanes of
//! one AVX2 register (the square root and the pair's one division
//! included). Only particle i receives the terms: the lanes serve the
//! gather pass, where every particle evaluates the pairs of its full list
//! (see the note of [`super`]).
//!
//! The terms are those of the scalar pair, written once more lane-wise;
//! the test `lanes_equal_the_scalar_pair_for_every_term_set` holds the two
//! together for every set of terms a scene can switch on. What differs is
//! only the order of the additions: particle i sums its pairs lane by lane
//! and adds the four lane sums at the end of its list ([`LaneSums::add_to`]),
//! so the sums agree with the scalar loop's to round-off, not bit for bit,
//! and stay independent of the thread count (the order is still fixed by
//! the particle order alone).
//!
//! A lane outside the support keeps its arithmetic but is multiplied by a
//! kernel value and gradient factor of zero, which zeroes every term (each
//! carries W or F): a mask instead of the scalar loop's branch, so that
//! the four lanes stay in step.
//!
//! A particle's lane groups go in two sweeps: first the [`Geometry`] of
//! every group (the neighbours' positions and densities, the square root
//! of the kernel and the one division), then the terms. In one sweep each
//! group's chain of load, square root and division stood in front of its
//! own terms, longer than the out-of-order window reaches: the two sweeps
//! gave T1 x1.08 and the dam break x1.12 on one thread, with the same
//! arithmetic (the frames are the same to the bit).
//!
//! The loop is bound by its loads more than by its arithmetic (session 23,
//! from the machine code: about 90 loads a group against as many vector
//! operations), so fields read together sit side by side in the record and
//! come in as one 16-byte load per neighbour ([`gather_pair`]).
//!
//! (A first version with `[f64; 4]` arrays and closures, left to the
//! compiler's vectoriser, came out in two-lane and scalar instructions with
//! the lane arrays spilled to the stack, 15-40 % slower than the scalar
//! loop; the explicit vector type leaves it no choice.)

use wide::f64x4;

use super::{KEpsData, PairData, PairSums, RateTerms, TermSet};
use crate::kernel::WendlandC2;
use crate::math::{Mat2, Real, Vec2};
use crate::momentum::VISCOUS_ETA_SQ;

/// Pairs per lane group.
pub const LANES: usize = 4;

/// Where the padding record stands [m]: beyond every kernel support.
const FAR: Real = 1.0e3;

/// The record that fills the lanes of a list's last group beyond its end:
/// far outside every kernel support (W = F = 0) and massless (m = V = 0,
/// p = mu = 0), so that each of its terms is zero twice over and it adds
/// nothing to any sum; its density is 1, so that no term divides by zero.
pub const PADDING: PairData = PairData {
    pos: Vec2::new(FAR, FAR),
    vel: Vec2::new(0.0, 0.0),
    vel_visc: Vec2::new(0.0, 0.0),
    mass: 0.0,
    vol: 0.0,
    p_over_rho2: 0.0,
    mu: 0.0,
    rho: 1.0,
    inv_rho: 1.0,
    id: u32::MAX,
};

type V = f64x4;

/// One field of the four neighbours' records.
#[inline(always)]
fn gather<T>(d: &[&T; LANES], field: impl Fn(&T) -> Real) -> V {
    f64x4::new([field(d[0]), field(d[1]), field(d[2]), field(d[3])])
}

/// Two fields that sit side by side in a [`PairData`] record (the record
/// asserts the order at compile time).
#[derive(Clone, Copy)]
pub(super) enum Pair {
    Pos,
    Vel,
    MassVol,
    PressureMu,
}

impl Pair {
    /// The pair's two values in one record.
    #[inline(always)]
    fn of(self, d: &PairData) -> [Real; 2] {
        match self {
            Pair::Pos => [d.pos.x, d.pos.y],
            Pair::Vel => [d.vel.x, d.vel.y],
            Pair::MassVol => [d.mass, d.vol],
            Pair::PressureMu => [d.p_over_rho2, d.mu],
        }
    }

    /// Byte offset of the pair's first field in the record.
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    #[inline(always)]
    const fn offset(self) -> usize {
        use std::mem::offset_of;
        match self {
            Pair::Pos => offset_of!(PairData, pos),
            Pair::Vel => offset_of!(PairData, vel),
            Pair::MassVol => offset_of!(PairData, mass),
            Pair::PressureMu => offset_of!(PairData, p_over_rho2),
        }
    }
}

// A `Vec2` is its two components, x then y, 16 bytes.
const _: () = assert!(std::mem::size_of::<Vec2>() == 16);

/// Two adjacent fields of the four neighbours' records, as two lane
/// vectors: one 16-byte load per record and three shuffles for both
/// fields, where two [`gather`]s take eight scalar loads and six. The
/// lane loop is bound by its loads (about 90 a group before this), so
/// this is where a gathered field costs least.
#[inline(always)]
pub(super) fn gather_pair(d: &[&PairData; LANES], pair: Pair) -> (V, V) {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    {
        use std::arch::x86_64::{
            __m128d, __m256d, _mm256_castpd128_pd256, _mm256_insertf128_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd,
            _mm_loadu_pd,
        };
        let load = |r: &PairData| -> __m128d {
            // SAFETY: the pointer comes from a reference to the whole
            // record, and the 16 bytes read lie inside it: `offset` is that
            // of a `Vec2` or of the first of two adjacent `Real` fields
            // (asserted beside `PairData`). `_mm_loadu_pd` takes any
            // alignment, and AVX is on at compile time (the cfg above).
            unsafe { _mm_loadu_pd((r as *const PairData).cast::<u8>().add(pair.offset()).cast::<Real>()) }
        };
        let to_lanes = |v: __m256d| -> V {
            // SAFETY: both are four f64 in 32 bytes; `wide::f64x4` is a
            // `repr(C)` wrapper of the AVX register type.
            unsafe { std::mem::transmute::<__m256d, V>(v) }
        };
        // SAFETY: AVX is on at compile time (the cfg above).
        let (even, odd) = unsafe {
            (
                _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(load(d[0])), load(d[2])),
                _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(load(d[1])), load(d[3])),
            )
        };
        // (a0 b0 a2 b2) and (a1 b1 a3 b3) -> (a0 a1 a2 a3) and (b0 b1 b2 b3).
        // SAFETY: as above.
        let (a, b) = unsafe {
            (
                to_lanes(_mm256_unpacklo_pd(even, odd)),
                to_lanes(_mm256_unpackhi_pd(even, odd)),
            )
        };
        debug_assert!(
            {
                let (sa, sb) = gather_pair_by_field(d, pair);
                let bits = |v: V| v.to_array().map(Real::to_bits);
                bits(a) == bits(sa) && bits(b) == bits(sb)
            },
            "the 16-byte loads read other fields than the pair's"
        );
        (a, b)
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
    gather_pair_by_field(d, pair)
}

/// [`gather_pair`] field by field: the portable form, and its check.
#[inline(always)]
fn gather_pair_by_field(d: &[&PairData; LANES], pair: Pair) -> (V, V) {
    let v = d.map(|r| pair.of(r));
    (
        f64x4::new([v[0][0], v[1][0], v[2][0], v[3][0]]),
        f64x4::new([v[0][1], v[1][1], v[2][1], v[3][1]]),
    )
}

/// A lane vector whose lanes add up to a double: four f64 lanes here,
/// eight f32 lanes in [`super::lanes_f32`].
pub trait LaneSum: Copy + Default {
    /// The sum of the lanes, in double precision.
    fn sum(self) -> Real;
}

impl LaneSum for f64x4 {
    #[inline(always)]
    fn sum(self) -> Real {
        self.reduce_add()
    }
}

/// What a group of pairs adds to one side, lane by lane; a 2 x 2 matrix is
/// four lane vectors in the order 00, 01, 10, 11, the symmetric moment
/// matrix three (00, 01, 11).
#[derive(Debug, Clone, Copy, Default)]
pub struct LaneSums<V = f64x4> {
    pub(super) acc: [V; 2],
    pub(super) drho: V,
    pub(super) b: [V; 4],
    pub(super) m: [V; 3],
    pub(super) a: [V; 4],
    pub(super) weighted: [V; 2],
    pub(super) weight: V,
    pub(super) grad_c: [V; 2],
    pub(super) dk: V,
    pub(super) de: V,
    pub(super) eps_sum: V,
}

impl<V: LaneSum> LaneSums<V> {
    /// Add the lanes' sums to particle i's sums (at the end of its list).
    /// Between real particles the support and the Shepard weight receive
    /// the same terms.
    #[inline(always)]
    pub fn add_to<const TERMS: u8>(&self, s: &mut PairSums) {
        let t = TermSet::of(TERMS);
        let lane = |v: V| v.sum();
        let mat = |m: &[V; 4]| Mat2::new(lane(m[0]), lane(m[1]), lane(m[2]), lane(m[3]));
        let vec = |v: &[V; 2]| Vec2::new(lane(v[0]), lane(v[1]));
        s.acc += vec(&self.acc);
        if t.renorm {
            s.b += mat(&self.b);
        }
        if !t.renorm || t.diffusion {
            s.drho += lane(self.drho);
        }
        if t.moments {
            let [m00, m01, m11] = self.m.map(lane);
            s.m += Mat2::new(m00, m01, m01, m11);
        }
        if t.gradient {
            s.a += mat(&self.a);
        }
        if t.keps {
            s.dk += lane(self.dk);
            s.de += lane(self.de);
            s.eps_sum += lane(self.eps_sum);
        }
        let weight = lane(self.weight);
        s.shepard.weighted += vec(&self.weighted);
        s.shepard.weight += weight;
        s.support += weight;
        s.grad_c += vec(&self.grad_c);
    }
}

/// The per-pair quantities of four pairs (the scalar pair's names).
#[derive(Clone, Copy)]
struct PairLanes {
    rx: V,
    ry: V,
    w: V,
    f: V,
    gx: V,
    gy: V,
    vx: V,
    vy: V,
    c: V,
    mu: V,
    dk: V,
    de: V,
    div: V,
    dd: V,
}

/// Where four pairs (i, j_l) stand, and what of them needs a long chain of
/// latency: the separation x_i - x_j, its square, the kernel value and
/// gradient factor (a square root), the neighbours' density and the pair
/// denominators' reciprocals (one division). The gather computes these for
/// all of a particle's lane groups first and the terms after
/// ([`pair_lanes`]), so that each group's chain of neighbour load, square
/// root and division no longer stalls its own terms.
#[derive(Clone, Copy)]
pub struct Geometry {
    rx: V,
    ry: V,
    r_sq: V,
    w: V,
    f: V,
    rho_j: V,
    /// 1 / (r^2 + 0.01 h^2) (artificial viscosity, density diffusion).
    inv_a: V,
    /// 1 / (r^2 + eta^2 h^2) (viscous terms).
    inv_v: V,
    /// 1 / (rho_i + rho_j).
    inv_rho_sum: V,
}

/// The [`Geometry`] of the pairs (i, j_l); a reciprocal the terms do not
/// use is left at 1.
#[inline(always)]
pub fn geometry<const TERMS: u8>(di: &PairData, dj: &[&PairData; LANES], k: &WendlandC2) -> Geometry {
    let t = TermSet::of(TERMS);
    let one = f64x4::ONE;
    let h_sq = k.h() * k.h();
    let (xj, yj) = gather_pair(dj, Pair::Pos);
    let rx = di.pos.x - xj;
    let ry = di.pos.y - yj;
    let r_sq = rx * rx + ry * ry;
    let (w, f) = k.values_and_gradient_factors(r_sq);
    let rho_j = gather(dj, |d| d.rho);
    let den_a = if t.av || t.diffusion { r_sq + 0.01 * h_sq } else { one };
    let den_v = if t.viscous { r_sq + VISCOUS_ETA_SQ * h_sq } else { one };
    let den_rho = if t.av || t.keps { di.rho + rho_j } else { one };
    let inv = one / (den_a * den_v * den_rho);
    Geometry {
        rx,
        ry,
        r_sq,
        w,
        f,
        rho_j,
        inv_a: inv * den_v * den_rho,
        inv_v: inv * den_a * den_rho,
        inv_rho_sum: inv * den_a * den_v,
    }
}

/// Four pairs (i, j_l) of real particles, at `geo`: their terms are added
/// to i's lane sums `si` (the j_l take the pairs from their own lists).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_lanes<const TERMS: u8>(
    di: &PairData,
    dj: [&PairData; LANES],
    geo: &Geometry,
    kei: &KEpsData,
    kej: [&KEpsData; LANES],
    terms: &RateTerms,
    si: &mut LaneSums,
) {
    let t = TermSet::of(TERMS);
    let Geometry {
        rx,
        ry,
        r_sq,
        w,
        f,
        rho_j,
        inv_a,
        inv_v,
        inv_rho_sum,
    } = *geo;
    let gx = rx * f;
    let gy = ry * f;
    let (vxj, vyj) = gather_pair(&dj, Pair::Vel);
    let (p_over_rho2_j, mu_j) = gather_pair(&dj, Pair::PressureMu);
    let (m_j, vol_j) = gather_pair(&dj, Pair::MassVol);
    let vx = di.vel.x - vxj;
    let vy = di.vel.y - vyj;
    let mut c = di.p_over_rho2 + p_over_rho2_j;
    if t.av {
        c += -2.0 * terms.alpha_c0_h * (vx * rx + vy * ry).min(f64x4::ZERO) * (inv_a * inv_rho_sum);
    }
    let zero = f64x4::ZERO;
    let mu = if t.viscous {
        (di.mu + mu_j) * f * r_sq * inv_v
    } else {
        zero
    };
    let (dk, de) = if t.keps {
        let cke = 2.0 * (kei.nu_t + gather(&kej, |e| e.nu_t)) * inv_rho_sum * f * r_sq * inv_v;
        (
            cke * (kei.k - gather(&kej, |e| e.k)),
            cke * (kei.eps - gather(&kej, |e| e.eps)),
        )
    } else {
        (zero, zero)
    };
    let div = vx * gx + vy * gy;
    let dd = if t.diffusion {
        let g = terms.hydrostatic_density_gradient;
        let psi = (di.rho - rho_j) - (g.x * rx + g.y * ry);
        2.0 * terms.delta_c0_h * psi * f * r_sq * inv_a
    } else {
        zero
    };
    let pairs = PairLanes {
        rx,
        ry,
        w,
        f,
        gx,
        gy,
        vx,
        vy,
        c,
        mu,
        dk,
        de,
        div,
        dd,
    };
    add_side_i::<TERMS>(
        si,
        &pairs,
        f64x4::splat(di.inv_rho),
        m_j,
        vol_j,
        [vxj, vyj],
        if t.keps { gather(&kej, |e| e.eps) } else { zero },
    );
}

/// Add what four pairs give particle i to its lane sums `s`:
/// `own_inv_rho` is i's 1/rho; `m`, `vol`, `vel`, `eps` are the
/// neighbours', lane by lane. Each term is formed whole, then added.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn add_side_i<const TERMS: u8>(s: &mut LaneSums, p: &PairLanes, own_inv_rho: V, m: V, vol: V, vel: [V; 2], eps: V) {
    let t = TermSet::of(TERMS);
    // s += k x y^T, a 2 x 2 matrix as four lanes in the order 00, 01, 10, 11.
    let add_outer = |s: &mut [V; 4], k: V, x: [V; 2], y: [V; 2]| {
        s[0] += k * (x[0] * y[0]);
        s[1] += k * (x[0] * y[1]);
        s[2] += k * (x[1] * y[0]);
        s[3] += k * (x[1] * y[1]);
    };
    let mc = m * p.c;
    let mut acc = [-(mc * p.gx), -(mc * p.gy)];
    if t.viscous {
        let visc = vol * p.mu * own_inv_rho;
        // Between real particles the viscous velocity is the velocity
        // (the note of `PairData::vel_visc`).
        acc[0] += visc * p.vx;
        acc[1] += visc * p.vy;
    }
    s.acc[0] += acc[0];
    s.acc[1] += acc[1];
    if t.renorm {
        add_outer(&mut s.b, m, [p.vx, p.vy], [p.gx, p.gy]);
    }
    if !t.renorm || t.diffusion {
        let mut drho = if t.renorm { f64x4::ZERO } else { m * p.div };
        if t.diffusion {
            drho += p.dd * vol;
        }
        s.drho += drho;
    }
    if t.moments {
        // -V F r r^T is symmetric, and its two off-diagonal products are
        // the same bits (x y = y x): one sum for both.
        let k = -vol * p.f;
        s.m[0] += k * (p.rx * p.rx);
        s.m[1] += k * (p.rx * p.ry);
        s.m[2] += k * (p.ry * p.ry);
    }
    if t.gradient {
        add_outer(&mut s.a, vol, [-p.vx, -p.vy], [p.gx, p.gy]);
    }
    if t.keps {
        s.dk += m * p.dk;
        s.de += m * p.de;
        s.eps_sum += vol * p.w * eps;
    }
    let weight = vol * p.w;
    s.weight += weight;
    s.weighted[0] += weight * vel[0];
    s.weighted[1] += weight * vel[1];
    s.grad_c[0] += vol * p.gx;
    s.grad_c[1] += vol * p.gy;
}
