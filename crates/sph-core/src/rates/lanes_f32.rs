//! Eight real neighbours of a particle at once, in single precision: the
//! pair terms of [`super::lanes`] with every per-pair quantity an `f32x8`,
//! eight lanes of one AVX register. The state stays in double precision;
//! only the pair terms are single, and each particle's lane sums are added
//! in double precision at the end of its list.
//!
//! Where a pair stands is found in double precision (the separation of the
//! two double positions, then rounded once), so that the separation keeps
//! seven digits however far from the origin the pair is; the densities
//! come as departures from the reference density, so that rho_i - rho_j of
//! the density diffusion keeps its digits too. The neighbours' other
//! fields come from a 32-byte single-precision record ([`PairData32`]),
//! two 16-byte loads a neighbour for all of them.

use wide::{f32x8, f64x4};

use super::lanes::{gather_pair, LaneSum, Pair};
use super::{KEpsData, PairData, RateTerms, TermSet};
use crate::kernel::WendlandC2;
use crate::math::Real;
use crate::momentum::VISCOUS_ETA_SQ;

/// Pairs per lane group.
pub const LANES: usize = 8;

type V = f32x8;

/// What the single-precision lanes read of one particle besides its
/// position: two 16-byte chunks, (vx, vy, m, V) and (p/rho^2, mu,
/// rho - rho0, unused).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(16))]
pub struct PairData32 {
    /// Velocity [m/s].
    pub vel: [f32; 2],
    /// Mass [kg/m].
    pub mass: f32,
    /// Volume m / rho [m^2/m].
    pub vol: f32,
    /// p / rho^2 [Pa m^6/kg^2].
    pub p_over_rho2: f32,
    /// Dynamic viscosity rho (nu + nu_T) [Pa s].
    pub mu: f32,
    /// rho - rho0 [kg/m^3].
    pub rho_dev: f32,
    unused: f32,
}

const _: () = assert!(std::mem::size_of::<PairData32>() == 32);

/// Fill `out` with the single-precision record of every particle of `data`.
pub fn pack_f32(data: &[PairData], rho0: Real, out: &mut Vec<PairData32>) {
    use rayon::prelude::*;
    out.resize(data.len(), PairData32::default());
    out.par_iter_mut().zip(data.par_iter()).for_each(|(o, d)| {
        *o = PairData32 {
            vel: [d.vel.x as f32, d.vel.y as f32],
            mass: d.mass as f32,
            vol: d.vol as f32,
            p_over_rho2: d.p_over_rho2 as f32,
            mu: d.mu as f32,
            rho_dev: (d.rho - rho0) as f32,
            unused: 0.0,
        };
    });
}

/// One field of the eight neighbours' records.
#[inline(always)]
fn gather<T>(d: &[&T; LANES], field: impl Fn(&T) -> f32) -> V {
    f32x8::new(d.map(field))
}

/// The four fields of chunk `c` (0: vx, vy, m, V; 1: p/rho^2, mu,
/// rho - rho0, unused) of the eight records, as four lane vectors: eight
/// 16-byte loads and a 4 x 8 transpose.
#[inline(always)]
fn chunk(d: &[&PairData32; LANES], c: usize) -> [V; 4] {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    {
        use std::arch::x86_64::{
            __m128, __m256, _mm256_castps128_ps256, _mm256_insertf128_ps, _mm256_shuffle_ps, _mm256_unpackhi_ps,
            _mm256_unpacklo_ps, _mm_load_ps,
        };
        let load = |r: &PairData32| -> __m128 {
            // SAFETY: the record is 32 bytes, 16-byte aligned (`repr(align(16))`),
            // and chunk c is its bytes 16 c .. 16 c + 16. AVX is on at
            // compile time (the cfg above).
            unsafe { _mm_load_ps((r as *const PairData32).cast::<f32>().add(4 * c)) }
        };
        let to_lanes = |v: __m256| -> V {
            // SAFETY: both are eight f32 in 32 bytes; `wide::f32x8` is a
            // `repr(C)` wrapper of the AVX register type.
            unsafe { std::mem::transmute::<__m256, V>(v) }
        };
        // SAFETY: AVX is on at compile time (the cfg above).
        let lanes = unsafe {
            let t = |a: usize| _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(load(d[a])), load(d[a + 4]));
            let (t0, t1, t2, t3) = (t(0), t(1), t(2), t(3));
            // Per 128-bit half: (a0 a1 b0 b1), (c0 c1 d0 d1), (a2 a3 b2 b3), (c2 c3 d2 d3).
            let (u0, u1) = (_mm256_unpacklo_ps(t0, t1), _mm256_unpackhi_ps(t0, t1));
            let (u2, u3) = (_mm256_unpacklo_ps(t2, t3), _mm256_unpackhi_ps(t2, t3));
            let s = |x: __m256, y: __m256, hi: bool| -> __m256 {
                if hi {
                    _mm256_shuffle_ps::<0xEE>(x, y)
                } else {
                    _mm256_shuffle_ps::<0x44>(x, y)
                }
            };
            [s(u0, u2, false), s(u0, u2, true), s(u1, u3, false), s(u1, u3, true)].map(to_lanes)
        };
        debug_assert!(
            {
                let by_field = chunk_by_field(d, c);
                (0..4).all(|f| lanes[f].to_array().map(f32::to_bits) == by_field[f].to_array().map(f32::to_bits))
            },
            "the transposed loads read other fields than chunk {c}'s"
        );
        lanes
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
    chunk_by_field(d, c)
}

/// [`chunk`] field by field: the portable form, and its check.
#[inline(always)]
fn chunk_by_field(d: &[&PairData32; LANES], c: usize) -> [V; 4] {
    let f = |r: &PairData32| -> [f32; 4] {
        if c == 0 {
            [r.vel[0], r.vel[1], r.mass, r.vol]
        } else {
            [r.p_over_rho2, r.mu, r.rho_dev, r.unused]
        }
    };
    let v = d.map(f);
    std::array::from_fn(|k| f32x8::new(std::array::from_fn(|l| v[l][k])))
}

/// Two f64x4 (lanes 0-3 and 4-7) as one f32x8, each value rounded once.
#[inline(always)]
fn narrow(lo: f64x4, hi: f64x4) -> V {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    {
        use std::arch::x86_64::{__m256, __m256d, _mm256_castps128_ps256, _mm256_cvtpd_ps, _mm256_insertf128_ps};
        // SAFETY: `wide`'s f64x4 and f32x8 are `repr(C)` wrappers of the
        // AVX register types, and AVX is on at compile time (the cfg).
        unsafe {
            let (lo, hi) = (
                std::mem::transmute::<f64x4, __m256d>(lo),
                std::mem::transmute::<f64x4, __m256d>(hi),
            );
            let v = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(_mm256_cvtpd_ps(lo)), _mm256_cvtpd_ps(hi));
            std::mem::transmute::<__m256, V>(v)
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
    {
        let (a, b) = (lo.to_array(), hi.to_array());
        f32x8::new(std::array::from_fn(
            |l| if l < 4 { a[l] as f32 } else { b[l - 4] as f32 },
        ))
    }
}

impl LaneSum for V {
    /// The eight lanes widened to double and added.
    #[inline(always)]
    fn sum(self) -> Real {
        let a = self.to_array();
        let lo = f64x4::new([a[0] as f64, a[1] as f64, a[2] as f64, a[3] as f64]);
        let hi = f64x4::new([a[4] as f64, a[5] as f64, a[6] as f64, a[7] as f64]);
        (lo + hi).reduce_add()
    }
}

/// What a group of pairs adds to one side, lane by lane.
pub type LaneSums = super::lanes::LaneSums<V>;

/// Particle i's values in every lane.
#[derive(Clone, Copy)]
pub struct Own {
    vx: V,
    vy: V,
    p_over_rho2: V,
    mu: V,
    rho_dev: V,
    inv_rho: V,
    nu_t: V,
    k: V,
    eps: V,
}

impl Own {
    /// From i's records.
    #[inline(always)]
    pub fn new(di: &PairData, di32: &PairData32, kei: &KEpsData) -> Self {
        Self {
            vx: V::splat(di32.vel[0]),
            vy: V::splat(di32.vel[1]),
            p_over_rho2: V::splat(di32.p_over_rho2),
            mu: V::splat(di32.mu),
            rho_dev: V::splat(di32.rho_dev),
            inv_rho: V::splat(di.inv_rho as f32),
            nu_t: V::splat(kei.nu_t as f32),
            k: V::splat(kei.k as f32),
            eps: V::splat(kei.eps as f32),
        }
    }
}

/// Where eight pairs (i, j_l) stand (the fields of [`super::lanes::Geometry`],
/// with rho_i - rho_j for rho_j).
#[derive(Clone, Copy)]
pub struct Geometry {
    rx: V,
    ry: V,
    r_sq: V,
    w: V,
    f: V,
    rho_diff: V,
    inv_a: V,
    inv_v: V,
    inv_rho_sum: V,
}

/// The [`Geometry`] of the pairs (i, j_l): the separations in double
/// precision, rounded once; a reciprocal the terms do not use is left at 1.
#[inline(always)]
pub fn geometry<const TERMS: u8>(
    di: &PairData,
    own: &Own,
    dj: &[&PairData; LANES],
    dj32: &[&PairData32; LANES],
    k: &WendlandC2,
    rho0: Real,
) -> Geometry {
    let t = TermSet::of(TERMS);
    let one = f32x8::ONE;
    let h_sq = k.h() * k.h();
    let half = |a: usize| [dj[a], dj[a + 1], dj[a + 2], dj[a + 3]];
    let (x_lo, y_lo) = gather_pair(&half(0), Pair::Pos);
    let (x_hi, y_hi) = gather_pair(&half(4), Pair::Pos);
    let (rx_lo, ry_lo) = (di.pos.x - x_lo, di.pos.y - y_lo);
    let (rx_hi, ry_hi) = (di.pos.x - x_hi, di.pos.y - y_hi);
    let r_sq = narrow(rx_lo * rx_lo + ry_lo * ry_lo, rx_hi * rx_hi + ry_hi * ry_hi);
    let (rx, ry) = (narrow(rx_lo, rx_hi), narrow(ry_lo, ry_hi));
    let (w, f) = k.values_and_gradient_factors_f32(r_sq);
    let rho_dev_j = gather(dj32, |d| d.rho_dev);
    let den_a = if t.av || t.diffusion {
        r_sq + (0.01 * h_sq) as f32
    } else {
        one
    };
    let den_v = if t.viscous {
        r_sq + (VISCOUS_ETA_SQ * h_sq) as f32
    } else {
        one
    };
    let den_rho = if t.av || t.keps {
        V::splat((2.0 * rho0) as f32) + (own.rho_dev + rho_dev_j)
    } else {
        one
    };
    let inv = one / (den_a * den_v * den_rho);
    Geometry {
        rx,
        ry,
        r_sq,
        w,
        f,
        rho_diff: own.rho_dev - rho_dev_j,
        inv_a: inv * den_v * den_rho,
        inv_v: inv * den_a * den_rho,
        inv_rho_sum: inv * den_a * den_v,
    }
}

/// Eight pairs (i, j_l) of real particles, at `geo`: their terms are added
/// to i's lane sums `s` (the j_l take the pairs from their own lists).
#[inline(always)]
pub fn pair_lanes<const TERMS: u8>(
    own: &Own,
    dj32: [&PairData32; LANES],
    geo: &Geometry,
    kej: [&KEpsData; LANES],
    terms: &RateTerms,
    s: &mut LaneSums,
) {
    let t = TermSet::of(TERMS);
    let Geometry {
        rx,
        ry,
        r_sq,
        w,
        f,
        rho_diff,
        inv_a,
        inv_v,
        inv_rho_sum,
    } = *geo;
    let zero = f32x8::ZERO;
    let gx = rx * f;
    let gy = ry * f;
    let [vxj, vyj, m, vol] = chunk(&dj32, 0);
    let [p_over_rho2_j, mu_j, _, _] = chunk(&dj32, 1);
    let vx = own.vx - vxj;
    let vy = own.vy - vyj;
    let mut c = own.p_over_rho2 + p_over_rho2_j;
    if t.av {
        c += (-2.0 * terms.alpha_c0_h) as f32 * (vx * rx + vy * ry).min(zero) * (inv_a * inv_rho_sum);
    }
    let mu = if t.viscous {
        (own.mu + mu_j) * f * r_sq * inv_v
    } else {
        zero
    };
    let div = vx * gx + vy * gy;
    let mc = m * c;
    let mut acc = [-(mc * gx), -(mc * gy)];
    if t.viscous {
        let visc = vol * mu * own.inv_rho;
        acc[0] += visc * vx;
        acc[1] += visc * vy;
    }
    s.acc[0] += acc[0];
    s.acc[1] += acc[1];
    let add_outer = |s: &mut [V; 4], k: V, x: [V; 2], y: [V; 2]| {
        s[0] += k * (x[0] * y[0]);
        s[1] += k * (x[0] * y[1]);
        s[2] += k * (x[1] * y[0]);
        s[3] += k * (x[1] * y[1]);
    };
    if t.renorm {
        add_outer(&mut s.b, m, [vx, vy], [gx, gy]);
    }
    if !t.renorm || t.diffusion {
        let mut drho = if t.renorm { zero } else { m * div };
        if t.diffusion {
            let g = terms.hydrostatic_density_gradient;
            let psi = rho_diff - (g.x as f32 * rx + g.y as f32 * ry);
            let dd = (2.0 * terms.delta_c0_h) as f32 * psi * f * r_sq * inv_a;
            drho += dd * vol;
        }
        s.drho += drho;
    }
    if t.moments {
        let k = -vol * f;
        s.m[0] += k * (rx * rx);
        s.m[1] += k * (rx * ry);
        s.m[2] += k * (ry * ry);
    }
    if t.gradient {
        add_outer(&mut s.a, vol, [-vx, -vy], [gx, gy]);
    }
    if t.keps {
        let nu_t_j = gather(&kej, |e| e.nu_t as f32);
        let eps_j = gather(&kej, |e| e.eps as f32);
        let cke = 2.0 * (own.nu_t + nu_t_j) * inv_rho_sum * f * r_sq * inv_v;
        s.dk += m * (cke * (own.k - gather(&kej, |e| e.k as f32)));
        s.de += m * (cke * (own.eps - eps_j));
        s.eps_sum += vol * w * eps_j;
    }
    let weight = vol * w;
    s.weight += weight;
    s.weighted[0] += weight * vxj;
    s.weighted[1] += weight * vyj;
    s.grad_c[0] += vol * gx;
    s.grad_c[1] += vol * gy;
}
