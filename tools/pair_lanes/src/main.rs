//! Measurement behind BENCHMARKS.md "Session 15: what the pair loop leaves":
//! the symmetric pair pass of T1's terms (pressure, artificial and eddy
//! viscosity, continuity, density diffusion, moment matrix, velocity
//! gradient, Shepard sums, support, concentration gradient) on a jittered
//! 200 x 16 lattice at h = 1.5 spacings, four ways:
//! - `scalar::pair`: the scalar f64 loop of `sph_core::rates` (the reference);
//! - `pair4_full`: four neighbours in AVX2 lanes for everything, the
//!   support test a mask, lane sums for i and a scatter per lane for j;
//! - `pair4`: the kernel and the pair coefficients in lanes, the sums of
//!   i and j accumulated lane by lane by the scalar loop's own code;
//! - `scalar32::pair`: the scalar loop in f32.
//! Run: `cd tools/pair_lanes && RUSTFLAGS="-C target-cpu=native" cargo run --release`.

/// Regularisation eta^2 / h^2 of the viscous term (as `sph_core::momentum`).
const ETA: f64 = 1e-4;
/// Artificial viscosity alpha c0 h, density diffusion delta c0 h, and the
/// hydrostatic density gradient of the constructed state.
const AVC: f64 = 0.009;
const DC: f64 = 0.045;
const HG: f64 = 0.01;

/// The scalar pass in one float type: the particle record, the sums, the
/// kernel constants, a pair's coefficients and their accumulation.
macro_rules! scalar_pass {
    ($module:ident, $t:ty) => {
        mod $module {
            #[derive(Clone, Copy, Default)]
            #[repr(C)]
            pub struct D {
                pub x: $t,
                pub y: $t,
                pub u: $t,
                pub v: $t,
                pub uv: $t,
                pub vv: $t,
                pub mass: $t,
                pub vol: $t,
                pub por2: $t,
                pub rho: $t,
                pub inv_rho: $t,
                pub mu: $t,
                pub id: u32,
            }

            impl D {
                /// From x, y, u, v, uv, vv, mass, vol, p/rho^2, rho, 1/rho, mu.
                pub fn new(f: [f64; 12]) -> Self {
                    let g = f.map(|v| v as $t);
                    Self {
                        x: g[0],
                        y: g[1],
                        u: g[2],
                        v: g[3],
                        uv: g[4],
                        vv: g[5],
                        mass: g[6],
                        vol: g[7],
                        por2: g[8],
                        rho: g[9],
                        inv_rho: g[10],
                        mu: g[11],
                        id: 0,
                    }
                }
            }

            #[derive(Clone, Copy, Default)]
            pub struct S {
                pub ax: $t,
                pub ay: $t,
                pub drho: $t,
                pub m: [$t; 4],
                pub a: [$t; 4],
                pub shx: $t,
                pub shy: $t,
                pub shw: $t,
                pub sup: $t,
                pub gcx: $t,
                pub gcy: $t,
            }

            pub struct K {
                pub inv_h: $t,
                pub alpha: $t,
                pub h_sq: $t,
                pub support_sq: $t,
            }

            impl K {
                pub fn new(h: f64) -> Self {
                    Self {
                        inv_h: (1.0 / h) as $t,
                        alpha: (7.0 / (4.0 * std::f64::consts::PI * h * h)) as $t,
                        h_sq: (h * h) as $t,
                        support_sq: (4.0 * h * h) as $t,
                    }
                }
            }

            /// What a pair adds, before the masses and volumes of each side.
            #[derive(Clone, Copy, Default)]
            pub struct Terms {
                pub rx: $t,
                pub ry: $t,
                pub w: $t,
                pub f: $t,
                pub gx: $t,
                pub gy: $t,
                pub c: $t,
                pub mu: $t,
                pub div: $t,
                pub dd: $t,
                pub vvx: $t,
                pub vvy: $t,
            }

            /// The pair's coefficients (None outside the support).
            #[inline(always)]
            pub fn terms(di: &D, dj: &D, k: &K) -> Option<Terms> {
                let (avc, dc, hg, eta) = (
                    super::AVC as $t,
                    super::DC as $t,
                    super::HG as $t,
                    super::ETA as $t,
                );
                let rx = di.x - dj.x;
                let ry = di.y - dj.y;
                let r_sq = rx * rx + ry * ry;
                if r_sq >= k.support_sq {
                    return None;
                }
                let q = r_sq.sqrt() * k.inv_h;
                let a = 1.0 - 0.5 * q;
                let a3 = a * a * a;
                let w = k.alpha * a3 * a * (2.0 * q + 1.0);
                let f = -5.0 * k.alpha * a3 * k.inv_h * k.inv_h;
                let (gx, gy) = (rx * f, ry * f);
                let (vx, vy) = (di.u - dj.u, di.v - dj.v);
                let rho_sum = di.rho + dj.rho;
                let den_a = r_sq + 0.01 * k.h_sq;
                let den_v = r_sq + eta * k.h_sq;
                let inv = 1.0 / (den_a * den_v * rho_sum);
                let (inv_a, inv_v, inv_rs) = (inv * den_v * rho_sum, inv * den_a * rho_sum, inv * den_a * den_v);
                let c = di.por2 + dj.por2 - 2.0 * avc * (vx * rx + vy * ry).min(0.0) * inv_a * inv_rs;
                let psi = (di.rho - dj.rho) - hg * ry;
                Some(Terms {
                    rx,
                    ry,
                    w,
                    f,
                    gx,
                    gy,
                    c,
                    mu: (di.mu + dj.mu) * f * r_sq * inv_v,
                    div: vx * gx + vy * gy,
                    dd: 2.0 * dc * psi * f * r_sq * inv_a,
                    vvx: di.uv - dj.uv,
                    vvy: di.vv - dj.vv,
                })
            }

            /// Add the pair's terms to both sides.
            #[inline(always)]
            pub fn accumulate(di: &D, dj: &D, t: &Terms, si: &mut S, sj: &mut S) {
                let rr = [
                    t.f * t.rx * t.rx,
                    t.f * t.rx * t.ry,
                    t.f * t.ry * t.rx,
                    t.f * t.ry * t.ry,
                ];
                let dvv = [-t.vvx * t.gx, -t.vvx * t.gy, -t.vvy * t.gx, -t.vvy * t.gy];
                // sign: +1 for i (the pair's r and grad as computed), -1 for j.
                let add = |s: &mut S, own: &D, other: &D, sign: $t| {
                    s.ax += -sign * other.mass * t.c * t.gx + other.vol * t.mu * own.inv_rho * sign * t.vvx;
                    s.ay += -sign * other.mass * t.c * t.gy + other.vol * t.mu * own.inv_rho * sign * t.vvy;
                    s.drho += other.mass * t.div;
                    s.drho += sign * t.dd * other.vol;
                    for m in 0..4 {
                        s.m[m] -= other.vol * rr[m];
                        s.a[m] += other.vol * dvv[m];
                    }
                    s.shx += other.vol * t.w * other.u;
                    s.shy += other.vol * t.w * other.v;
                    s.shw += other.vol * t.w;
                    s.sup += other.vol * t.w;
                    s.gcx += sign * other.vol * t.gx;
                    s.gcy += sign * other.vol * t.gy;
                };
                add(si, di, dj, 1.0);
                add(sj, dj, di, -1.0);
            }

            #[inline(always)]
            pub fn pair(di: &D, dj: &D, k: &K, si: &mut S, sj: &mut S) {
                if let Some(t) = terms(di, dj, k) {
                    accumulate(di, dj, &t, si, sj);
                }
            }

            /// One pass over the half lists.
            pub fn pass(data: &[D], lists: &[Vec<u32>], k: &K, sums: &mut [S]) {
                sums.iter_mut().for_each(|s| *s = S::default());
                for i in 0..data.len() {
                    let mut si = sums[i];
                    for &j in &lists[i] {
                        pair(&data[i], &data[j as usize], k, &mut si, &mut sums[j as usize]);
                    }
                    sums[i] = si;
                }
            }
        }
    };
}

scalar_pass!(scalar, f64);
scalar_pass!(scalar32, f32);

use scalar::{Terms, D, K, S};

const L: usize = 4;
type V = [f64; L];

#[inline(always)]
fn map<F: Fn(usize) -> f64>(f: F) -> V {
    std::array::from_fn(f)
}

/// The coefficients of four pairs in lanes; a lane outside the support or
/// past the list's end has W = F = 0, which zeroes every term.
#[inline(always)]
fn lane_terms(di: &D, dj: [&D; L], valid: [bool; L], k: &K) -> [V; 12] {
    let rx = map(|l| di.x - dj[l].x);
    let ry = map(|l| di.y - dj[l].y);
    let r_sq = map(|l| rx[l] * rx[l] + ry[l] * ry[l]);
    let inside = map(|l| if valid[l] && r_sq[l] < k.support_sq { 1.0 } else { 0.0 });
    let q = map(|l| r_sq[l].sqrt() * k.inv_h);
    let a = map(|l| 1.0 - 0.5 * q[l]);
    let a3 = map(|l| a[l] * a[l] * a[l]);
    let w = map(|l| inside[l] * k.alpha * a3[l] * a[l] * (2.0 * q[l] + 1.0));
    let f = map(|l| inside[l] * -5.0 * k.alpha * a3[l] * k.inv_h * k.inv_h);
    let gx = map(|l| rx[l] * f[l]);
    let gy = map(|l| ry[l] * f[l]);
    let vx = map(|l| di.u - dj[l].u);
    let vy = map(|l| di.v - dj[l].v);
    let rho_sum = map(|l| di.rho + dj[l].rho);
    let den_a = map(|l| r_sq[l] + 0.01 * k.h_sq);
    let den_v = map(|l| r_sq[l] + ETA * k.h_sq);
    let inv = map(|l| 1.0 / (den_a[l] * den_v[l] * rho_sum[l]));
    let inv_a = map(|l| inv[l] * den_v[l] * rho_sum[l]);
    let inv_v = map(|l| inv[l] * den_a[l] * rho_sum[l]);
    let inv_rs = map(|l| inv[l] * den_a[l] * den_v[l]);
    let c = map(|l| di.por2 + dj[l].por2 - 2.0 * AVC * (vx[l] * rx[l] + vy[l] * ry[l]).min(0.0) * inv_a[l] * inv_rs[l]);
    let mu = map(|l| (di.mu + dj[l].mu) * f[l] * r_sq[l] * inv_v[l]);
    let div = map(|l| vx[l] * gx[l] + vy[l] * gy[l]);
    let dd = map(|l| 2.0 * DC * ((di.rho - dj[l].rho) - HG * ry[l]) * f[l] * r_sq[l] * inv_a[l]);
    let vvx = map(|l| di.uv - dj[l].uv);
    let vvy = map(|l| di.vv - dj[l].vv);
    [rx, ry, w, f, gx, gy, c, mu, div, dd, vvx, vvy]
}

/// Lane l's terms out of the lane arrays.
#[inline(always)]
fn lane(t: &[V; 12], l: usize) -> Terms {
    let [rx, ry, w, f, gx, gy, c, mu, div, dd, vvx, vvy] = t.map(|v| v[l]);
    Terms {
        rx,
        ry,
        w,
        f,
        gx,
        gy,
        c,
        mu,
        div,
        dd,
        vvx,
        vvy,
    }
}

/// Coefficients in lanes, sums by the scalar loop's `accumulate`.
#[inline(always)]
fn pair4(di: &D, dj: [&D; L], valid: [bool; L], k: &K, si: &mut S, sums: &mut [S], js: [usize; L]) {
    let t = lane_terms(di, dj, valid, k);
    for l in (0..L).filter(|&l| valid[l]) {
        scalar::accumulate(di, dj[l], &lane(&t, l), si, &mut sums[js[l]]);
    }
}

/// Everything in lanes: 17 lane sums for i, and j's 17 contributions
/// computed in lanes and scattered lane by lane.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair4_full(di: &D, dj: [&D; L], valid: [bool; L], k: &K, si: &mut [V; 17], sums: &mut [S], js: [usize; L]) {
    let [rx, ry, w, f, gx, gy, c, mu, div, dd, vvx, vvy] = lane_terms(di, dj, valid, k);
    // Side "own" sees "other" with the sign of the pair's r (i: +1, j: -1),
    // from lanes of own 1/rho and the other's mass, volume and velocity.
    let side = |sign: f64, inv_rho: V, m: V, vo: V, uo: V, vvo: V| -> [V; 17] {
        [
            map(|l| -sign * m[l] * c[l] * gx[l] + vo[l] * mu[l] * inv_rho[l] * sign * vvx[l]),
            map(|l| -sign * m[l] * c[l] * gy[l] + vo[l] * mu[l] * inv_rho[l] * sign * vvy[l]),
            map(|l| m[l] * div[l] + sign * dd[l] * vo[l]),
            map(|l| -vo[l] * f[l] * rx[l] * rx[l]),
            map(|l| -vo[l] * f[l] * rx[l] * ry[l]),
            map(|l| -vo[l] * f[l] * ry[l] * rx[l]),
            map(|l| -vo[l] * f[l] * ry[l] * ry[l]),
            map(|l| -vo[l] * vvx[l] * gx[l]),
            map(|l| -vo[l] * vvx[l] * gy[l]),
            map(|l| -vo[l] * vvy[l] * gx[l]),
            map(|l| -vo[l] * vvy[l] * gy[l]),
            map(|l| vo[l] * w[l] * uo[l]),
            map(|l| vo[l] * w[l] * vvo[l]),
            map(|l| vo[l] * w[l]),
            map(|l| vo[l] * w[l]),
            map(|l| sign * vo[l] * gx[l]),
            map(|l| sign * vo[l] * gy[l]),
        ]
    };
    let of_j = |field: fn(&D) -> f64| map(|l| field(dj[l]));
    let of_i = |field: fn(&D) -> f64| [field(di); L];
    let ci = side(
        1.0,
        of_i(|d| d.inv_rho),
        of_j(|d| d.mass),
        of_j(|d| d.vol),
        of_j(|d| d.u),
        of_j(|d| d.v),
    );
    for r in 0..17 {
        for l in 0..L {
            si[r][l] += ci[r][l];
        }
    }
    let cj = side(
        -1.0,
        of_j(|d| d.inv_rho),
        of_i(|d| d.mass),
        of_i(|d| d.vol),
        of_i(|d| d.u),
        of_i(|d| d.v),
    );
    for l in (0..L).filter(|&l| valid[l]) {
        add_row(&mut sums[js[l]], |r| cj[r][l]);
    }
}

/// Add 17 values, in `pair4_full`'s order, to a particle's sums.
#[inline(always)]
fn add_row(s: &mut S, v: impl Fn(usize) -> f64) {
    s.ax += v(0);
    s.ay += v(1);
    s.drho += v(2);
    for m in 0..4 {
        s.m[m] += v(3 + m);
        s.a[m] += v(7 + m);
    }
    s.shx += v(11);
    s.shy += v(12);
    s.shw += v(13);
    s.sup += v(14);
    s.gcx += v(15);
    s.gcy += v(16);
}

/// The list of i in chunks of four: the indices (padded with i) and which
/// lanes are real neighbours.
fn chunks(list: &[u32], i: usize) -> impl Iterator<Item = ([usize; L], [bool; L])> + '_ {
    list.chunks(L).map(move |c| {
        (
            std::array::from_fn(|l| c.get(l).map_or(i, |&j| j as usize)),
            std::array::from_fn(|l| l < c.len()),
        )
    })
}

/// Seconds per call of `pass`, over `reps` calls.
fn timed(reps: usize, mut pass: impl FnMut()) -> f64 {
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        pass();
    }
    t0.elapsed().as_secs_f64() / reps as f64
}

/// Largest |a - b| / (|a| + floor) over the particles.
fn max_rel(a: impl Iterator<Item = f64>, b: impl Iterator<Item = f64>, floor: f64) -> f64 {
    a.zip(b)
        .map(|(a, b)| (a - b).abs() / (a.abs() + floor))
        .fold(0.0, f64::max)
}

fn main() {
    let dx = 0.01;
    let h = 1.5 * dx;
    let (nx, ny) = (200usize, 16usize);
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 33) as f64) / (1u64 << 31) as f64 - 0.5
    };
    let mut fields = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            let x = (i as f64 + 0.5 + 0.2 * rnd()) * dx;
            let y = (j as f64 + 0.5 + 0.2 * rnd()) * dx;
            let (u, v) = (1.0 + 0.1 * rnd(), 0.1 * rnd());
            let por2 = 1e-3 * (1.0 + rnd());
            let rho = 1000.0 + rnd();
            fields.push([x, y, u, v, 1.0, 0.0, 0.1, 1e-4, por2, rho, 1e-3, 1.0]);
        }
    }
    let data: Vec<D> = fields.iter().map(|f| D::new(*f)).collect();
    let data32: Vec<scalar32::D> = fields.iter().map(|f| scalar32::D::new(*f)).collect();
    let n = data.len();
    // Half lists in column-major order, the skin 10 % of the support radius.
    let reach = 2.0 * h * 1.1;
    let lists: Vec<Vec<u32>> = (0..n)
        .map(|i| {
            (i + 1..(i + 5 * ny).min(n))
                .filter(|&j| (data[i].x - data[j].x).powi(2) + (data[i].y - data[j].y).powi(2) < reach * reach)
                .map(|j| j as u32)
                .collect()
        })
        .collect();
    let pairs: usize = lists.iter().map(Vec::len).sum();
    println!("n {n}, half pairs/particle {:.1}", pairs as f64 / n as f64);
    let (k, k32) = (K::new(h), scalar32::K::new(h));
    let reps = 2000;
    let ns = |t: f64| t / n as f64 * 1e9;

    let mut reference = vec![S::default(); n];
    let ts = timed(reps, || scalar::pass(&data, &lists, &k, &mut reference));

    let mut kernel_lanes = vec![S::default(); n];
    let tv = timed(reps, || {
        kernel_lanes.iter_mut().for_each(|s| *s = S::default());
        for i in 0..n {
            let mut si = kernel_lanes[i];
            for (js, valid) in chunks(&lists[i], i) {
                pair4(
                    &data[i],
                    js.map(|j| &data[j]),
                    valid,
                    &k,
                    &mut si,
                    &mut kernel_lanes,
                    js,
                );
            }
            kernel_lanes[i] = si;
        }
    });

    let mut full_lanes = vec![S::default(); n];
    let tf = timed(reps, || {
        full_lanes.iter_mut().for_each(|s| *s = S::default());
        for i in 0..n {
            let mut acc = [[0.0; L]; 17];
            for (js, valid) in chunks(&lists[i], i) {
                pair4_full(&data[i], js.map(|j| &data[j]), valid, &k, &mut acc, &mut full_lanes, js);
            }
            add_row(&mut full_lanes[i], |r| acc[r].iter().sum());
        }
    });

    let mut single = vec![scalar32::S::default(); n];
    let t32 = timed(reps, || scalar32::pass(&data32, &lists, &k32, &mut single));

    let ax = |s: &[S]| s.iter().map(|s| s.ax).collect::<Vec<_>>();
    let r_ax = ax(&reference);
    let e_full = max_rel(r_ax.iter().copied(), full_lanes.iter().map(|s| s.ax), 1e-3);
    let e32 = max_rel(r_ax.iter().copied(), single.iter().map(|s| s.ax as f64), 1e-3);
    let e_kernel = max_rel(r_ax.iter().copied(), kernel_lanes.iter().map(|s| s.ax), 1e-9).max(max_rel(
        reference.iter().map(|s| s.a[1]),
        kernel_lanes.iter().map(|s| s.a[1]),
        1e-9,
    ));
    println!(
        "full lanes {:.1} ns/particle x{:.2} of scalar, max rel diff of ax {e_full:.2e}",
        ns(tf),
        ts / tf
    );
    println!(
        "f32 scalar {:.1} ns/particle x{:.2} of f64, max rel diff of ax {e32:.2e}",
        ns(t32),
        ts / t32
    );
    println!(
        "scalar {:.1} ns/particle, kernel lanes {:.1} ns/particle, x{:.2}, max rel diff {e_kernel:.2e}",
        ns(ts),
        ns(tv),
        ts / tv
    );
}
