//! Measurement behind BENCHMARKS.md "Session 15: what the pair loop leaves":
//! the symmetric pair pass of T1's terms (pressure, artificial and eddy
//! viscosity, continuity, density diffusion, moment matrix, velocity
//! gradient, Shepard sums, support, concentration gradient) on a jittered
//! 200 x 16 lattice at h = 1.5 spacings, three ways:
//! - `pair`: the scalar f64 loop of `sph_core::rates` (the reference);
//! - `pair4_full`: four neighbours in AVX2 lanes for everything, the
//!   support test a mask, lane sums for i and a scatter per lane for j;
//! - `pair4`: the kernel and the pair coefficients in lanes, the sums of
//!   i and j accumulated lane by lane in scalar code;
//! - `pair32`: the scalar loop in f32.
//! Run: `cd tools/pair_lanes && RUSTFLAGS="-C target-cpu=native" cargo run --release`.
#[derive(Clone, Copy, Default)]
#[repr(C)]
struct D {
    x: f64,
    y: f64,
    u: f64,
    v: f64,
    uv: f64,
    vv: f64,
    mass: f64,
    vol: f64,
    por2: f64,
    rho: f64,
    inv_rho: f64,
    mu: f64,
    id: u32,
}
#[derive(Clone, Copy, Default)]
struct S {
    ax: f64,
    ay: f64,
    drho: f64,
    m: [f64; 4],
    a: [f64; 4],
    shx: f64,
    shy: f64,
    shw: f64,
    sup: f64,
    gcx: f64,
    gcy: f64,
}
struct K {
    inv_h: f64,
    alpha: f64,
    h_sq: f64,
    support_sq: f64,
}
const ETA: f64 = 1e-4;
#[inline(always)]
fn pair(di: &D, dj: &D, k: &K, avc: f64, dc: f64, hg: f64, si: &mut S, sj: &mut S) {
    let rx = di.x - dj.x;
    let ry = di.y - dj.y;
    let r_sq = rx * rx + ry * ry;
    if r_sq >= k.support_sq {
        return;
    }
    let q = r_sq.sqrt() * k.inv_h;
    let a = 1.0 - 0.5 * q;
    let a3 = a * a * a;
    let w = k.alpha * a3 * a * (2.0 * q + 1.0);
    let f = -5.0 * k.alpha * a3 * k.inv_h * k.inv_h;
    let gx = rx * f;
    let gy = ry * f;
    let vx = di.u - dj.u;
    let vy = di.v - dj.v;
    let rho_sum = di.rho + dj.rho;
    let den_a = r_sq + 0.01 * k.h_sq;
    let den_v = r_sq + ETA * k.h_sq;
    let inv = 1.0 / (den_a * den_v * rho_sum);
    let inv_a = inv * den_v * rho_sum;
    let inv_v = inv * den_a * rho_sum;
    let inv_rs = inv * den_a * den_v;
    let mut c = di.por2 + dj.por2;
    c += -2.0 * avc * (vx * rx + vy * ry).min(0.0) * inv_a * inv_rs;
    let mut aix = -dj.mass * c * gx;
    let mut aiy = -dj.mass * c * gy;
    let mut ajx = di.mass * c * gx;
    let mut ajy = di.mass * c * gy;
    let vvx = di.uv - dj.uv;
    let vvy = di.vv - dj.vv;
    let mu = (di.mu + dj.mu) * f * r_sq * inv_v;
    aix += dj.vol * mu * di.inv_rho * vvx;
    aiy += dj.vol * mu * di.inv_rho * vvy;
    ajx -= di.vol * mu * dj.inv_rho * vvx;
    ajy -= di.vol * mu * dj.inv_rho * vvy;
    let div = vx * gx + vy * gy;
    let rr = [f * rx * rx, f * rx * ry, f * ry * rx, f * ry * ry];
    let dvv = [-vvx * gx, -vvx * gy, -vvy * gx, -vvy * gy];
    let psi = (di.rho - dj.rho) - hg * ry;
    let dd = 2.0 * dc * psi * f * r_sq * inv_a;
    let add = |s: &mut S, ax: f64, ay: f64, mo: f64, vo: f64, sign: f64, ux: f64, uy: f64, own: bool| {
        s.ax += ax;
        s.ay += ay;
        s.drho += mo * div;
        s.drho += sign * dd * vo;
        for l in 0..4 {
            s.m[l] -= vo * rr[l];
            s.a[l] += vo * dvv[l];
        }
        s.shx += vo * w * ux;
        s.shy += vo * w * uy;
        s.shw += vo * w;
        s.gcx += sign * vo * gx;
        s.gcy += sign * vo * gy;
        if !own {
            s.sup += vo * w;
        }
    };
    add(si, aix, aiy, dj.mass, dj.vol, 1.0, dj.u, dj.v, false);
    add(sj, ajx, ajy, di.mass, di.vol, -1.0, di.u, di.v, false);
}

#[derive(Clone, Copy, Default)]
#[repr(C)]
struct D32 {
    x: f32,
    y: f32,
    u: f32,
    v: f32,
    uv: f32,
    vv: f32,
    mass: f32,
    vol: f32,
    por2: f32,
    rho: f32,
    inv_rho: f32,
    mu: f32,
    id: u32,
}
#[derive(Clone, Copy, Default)]
struct S32 {
    ax: f32,
    ay: f32,
    drho: f32,
    m: [f32; 4],
    a: [f32; 4],
    shx: f32,
    shy: f32,
    shw: f32,
    sup: f32,
    gcx: f32,
    gcy: f32,
}
struct K32 {
    inv_h: f32,
    alpha: f32,
    h_sq: f32,
    support_sq: f32,
}
const ETA32: f32 = 1e-4;
#[inline(always)]
fn pair32(di: &D32, dj: &D32, k: &K32, avc: f32, dc: f32, hg: f32, si: &mut S32, sj: &mut S32) {
    let rx = di.x - dj.x;
    let ry = di.y - dj.y;
    let r_sq = rx * rx + ry * ry;
    if r_sq >= k.support_sq {
        return;
    }
    let q = r_sq.sqrt() * k.inv_h;
    let a = 1.0 - 0.5 * q;
    let a3 = a * a * a;
    let w = k.alpha * a3 * a * (2.0 * q + 1.0);
    let f = -5.0 * k.alpha * a3 * k.inv_h * k.inv_h;
    let gx = rx * f;
    let gy = ry * f;
    let vx = di.u - dj.u;
    let vy = di.v - dj.v;
    let rho_sum = di.rho + dj.rho;
    let den_a = r_sq + 0.01 * k.h_sq;
    let den_v = r_sq + ETA32 * k.h_sq;
    let inv = 1.0 / (den_a * den_v * rho_sum);
    let inv_a = inv * den_v * rho_sum;
    let inv_v = inv * den_a * rho_sum;
    let inv_rs = inv * den_a * den_v;
    let mut c = di.por2 + dj.por2;
    c += -2.0 * avc * (vx * rx + vy * ry).min(0.0) * inv_a * inv_rs;
    let mut aix = -dj.mass * c * gx;
    let mut aiy = -dj.mass * c * gy;
    let mut ajx = di.mass * c * gx;
    let mut ajy = di.mass * c * gy;
    let vvx = di.uv - dj.uv;
    let vvy = di.vv - dj.vv;
    let mu = (di.mu + dj.mu) * f * r_sq * inv_v;
    aix += dj.vol * mu * di.inv_rho * vvx;
    aiy += dj.vol * mu * di.inv_rho * vvy;
    ajx -= di.vol * mu * dj.inv_rho * vvx;
    ajy -= di.vol * mu * dj.inv_rho * vvy;
    let div = vx * gx + vy * gy;
    let rr = [f * rx * rx, f * rx * ry, f * ry * rx, f * ry * ry];
    let dvv = [-vvx * gx, -vvx * gy, -vvy * gx, -vvy * gy];
    let psi = (di.rho - dj.rho) - hg * ry;
    let dd = 2.0 * dc * psi * f * r_sq * inv_a;
    let add = |s: &mut S32, ax: f32, ay: f32, mo: f32, vo: f32, sign: f32, ux: f32, uy: f32, own: bool| {
        s.ax += ax;
        s.ay += ay;
        s.drho += mo * div;
        s.drho += sign * dd * vo;
        for l in 0..4 {
            s.m[l] -= vo * rr[l];
            s.a[l] += vo * dvv[l];
        }
        s.shx += vo * w * ux;
        s.shy += vo * w * uy;
        s.shw += vo * w;
        s.gcx += sign * vo * gx;
        s.gcy += sign * vo * gy;
        if !own {
            s.sup += vo * w;
        }
    };
    add(si, aix, aiy, dj.mass, dj.vol, 1.0, dj.u, dj.v, false);
    add(sj, ajx, ajy, di.mass, di.vol, -1.0, di.u, di.v, false);
}

const L: usize = 4;
type V = [f64; L];
#[inline(always)]
fn map<F: Fn(usize) -> f64>(f: F) -> V {
    let mut o = [0.0; L];
    for l in 0..L {
        o[l] = f(l);
    }
    o
}
#[inline(always)]
fn pair4(
    di: &D,
    dj: [&D; L],
    valid: [bool; L],
    k: &K,
    avc: f64,
    dc: f64,
    hg: f64,
    si: &mut S,
    sums: &mut [S],
    js: [usize; L],
) {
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
    let c = map(|l| di.por2 + dj[l].por2 - 2.0 * avc * (vx[l] * rx[l] + vy[l] * ry[l]).min(0.0) * inv_a[l] * inv_rs[l]);
    let vvx = map(|l| di.uv - dj[l].uv);
    let vvy = map(|l| di.vv - dj[l].vv);
    let mu = map(|l| (di.mu + dj[l].mu) * f[l] * r_sq[l] * inv_v[l]);
    let div = map(|l| vx[l] * gx[l] + vy[l] * gy[l]);
    let psi = map(|l| (di.rho - dj[l].rho) - hg * ry[l]);
    let dd = map(|l| 2.0 * dc * psi[l] * f[l] * r_sq[l] * inv_a[l]);
    // accumulate per lane, scalar, from the lane arrays
    for l in 0..L {
        if !valid[l] {
            continue;
        }
        let dj = dj[l];
        let (gx, gy, c, mu, div, dd, w, f, rx, ry, vvx, vvy) = (
            gx[l], gy[l], c[l], mu[l], div[l], dd[l], w[l], f[l], rx[l], ry[l], vvx[l], vvy[l],
        );
        let rr = [f * rx * rx, f * rx * ry, f * ry * rx, f * ry * ry];
        let dvv = [-vvx * gx, -vvx * gy, -vvy * gx, -vvy * gy];
        let s = &mut *si;
        s.ax += -dj.mass * c * gx + dj.vol * mu * di.inv_rho * vvx;
        s.ay += -dj.mass * c * gy + dj.vol * mu * di.inv_rho * vvy;
        s.drho += dj.mass * div + dd * dj.vol;
        for m in 0..4 {
            s.m[m] -= dj.vol * rr[m];
            s.a[m] += dj.vol * dvv[m];
        }
        s.shx += dj.vol * w * dj.u;
        s.shy += dj.vol * w * dj.v;
        s.shw += dj.vol * w;
        s.sup += dj.vol * w;
        s.gcx += dj.vol * gx;
        s.gcy += dj.vol * gy;
        let s = &mut sums[js[l]];
        s.ax += di.mass * c * gx - di.vol * mu * dj.inv_rho * vvx;
        s.ay += di.mass * c * gy - di.vol * mu * dj.inv_rho * vvy;
        s.drho += di.mass * div - dd * di.vol;
        for m in 0..4 {
            s.m[m] -= di.vol * rr[m];
            s.a[m] += di.vol * dvv[m];
        }
        s.shx += di.vol * w * di.u;
        s.shy += di.vol * w * di.v;
        s.shw += di.vol * w;
        s.sup += di.vol * w;
        s.gcx -= di.vol * gx;
        s.gcy -= di.vol * gy;
    }
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair4_full(
    di: &D,
    dj: [&D; L],
    valid: [bool; L],
    k: &K,
    avc: f64,
    dc: f64,
    hg: f64,
    si: &mut [V; 17],
    sums: &mut [S],
    js: [usize; L],
) {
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
    let c = map(|l| di.por2 + dj[l].por2 - 2.0 * avc * (vx[l] * rx[l] + vy[l] * ry[l]).min(0.0) * inv_a[l] * inv_rs[l]);
    let vvx = map(|l| di.uv - dj[l].uv);
    let vvy = map(|l| di.vv - dj[l].vv);
    let mu = map(|l| (di.mu + dj[l].mu) * f[l] * r_sq[l] * inv_v[l]);
    let div = map(|l| vx[l] * gx[l] + vy[l] * gy[l]);
    let psi = map(|l| (di.rho - dj[l].rho) - hg * ry[l]);
    let dd = map(|l| 2.0 * dc * psi[l] * f[l] * r_sq[l] * inv_a[l]);
    let mj = map(|l| dj[l].mass);
    let vj = map(|l| dj[l].vol);
    let ci: [V; 17] = [
        map(|l| -mj[l] * c[l] * gx[l] + vj[l] * mu[l] * di.inv_rho * vvx[l]),
        map(|l| -mj[l] * c[l] * gy[l] + vj[l] * mu[l] * di.inv_rho * vvy[l]),
        map(|l| mj[l] * div[l] + dd[l] * vj[l]),
        map(|l| -vj[l] * f[l] * rx[l] * rx[l]),
        map(|l| -vj[l] * f[l] * rx[l] * ry[l]),
        map(|l| -vj[l] * f[l] * ry[l] * rx[l]),
        map(|l| -vj[l] * f[l] * ry[l] * ry[l]),
        map(|l| -vj[l] * vvx[l] * gx[l]),
        map(|l| -vj[l] * vvx[l] * gy[l]),
        map(|l| -vj[l] * vvy[l] * gx[l]),
        map(|l| -vj[l] * vvy[l] * gy[l]),
        map(|l| vj[l] * w[l] * dj[l].u),
        map(|l| vj[l] * w[l] * dj[l].v),
        map(|l| vj[l] * w[l]),
        map(|l| vj[l] * w[l]),
        map(|l| vj[l] * gx[l]),
        map(|l| vj[l] * gy[l]),
    ];
    for r in 0..17 {
        for l in 0..L {
            si[r][l] += ci[r][l];
        }
    }
    let cj: [V; 17] = [
        map(|l| di.mass * c[l] * gx[l] - di.vol * mu[l] * dj[l].inv_rho * vvx[l]),
        map(|l| di.mass * c[l] * gy[l] - di.vol * mu[l] * dj[l].inv_rho * vvy[l]),
        map(|l| di.mass * div[l] - dd[l] * di.vol),
        map(|l| -di.vol * f[l] * rx[l] * rx[l]),
        map(|l| -di.vol * f[l] * rx[l] * ry[l]),
        map(|l| -di.vol * f[l] * ry[l] * rx[l]),
        map(|l| -di.vol * f[l] * ry[l] * ry[l]),
        map(|l| -di.vol * vvx[l] * gx[l]),
        map(|l| -di.vol * vvx[l] * gy[l]),
        map(|l| -di.vol * vvy[l] * gx[l]),
        map(|l| -di.vol * vvy[l] * gy[l]),
        map(|l| di.vol * w[l] * di.u),
        map(|l| di.vol * w[l] * di.v),
        map(|l| di.vol * w[l]),
        map(|l| di.vol * w[l]),
        map(|l| -di.vol * gx[l]),
        map(|l| -di.vol * gy[l]),
    ];
    for l in 0..L {
        if !valid[l] {
            continue;
        }
        let s = &mut sums[js[l]];
        s.ax += cj[0][l];
        s.ay += cj[1][l];
        s.drho += cj[2][l];
        for m in 0..4 {
            s.m[m] += cj[3 + m][l];
            s.a[m] += cj[7 + m][l];
        }
        s.shx += cj[11][l];
        s.shy += cj[12][l];
        s.shw += cj[13][l];
        s.sup += cj[14][l];
        s.gcx += cj[15][l];
        s.gcy += cj[16][l];
    }
}

fn main() {
    let dx = 0.01;
    let h = 1.5 * dx;
    let k = K {
        inv_h: 1.0 / h,
        alpha: 7.0 / (4.0 * std::f64::consts::PI * h * h),
        h_sq: h * h,
        support_sq: 4.0 * h * h,
    };
    let (nx, ny) = (200usize, 16usize);
    let mut data = Vec::new();
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 33) as f64) / (1u64 << 31) as f64 - 0.5
    };
    for i in 0..nx {
        for j in 0..ny {
            let x = (i as f64 + 0.5 + 0.2 * rnd()) * dx;
            let y = (j as f64 + 0.5 + 0.2 * rnd()) * dx;
            data.push(D {
                x,
                y,
                u: 1.0 + 0.1 * rnd(),
                v: 0.1 * rnd(),
                uv: 1.0,
                vv: 0.0,
                mass: 0.1,
                vol: 1e-4,
                por2: 1e-3 * (1.0 + rnd()),
                rho: 1000.0 + rnd(),
                inv_rho: 1e-3,
                mu: 1.0,
                id: 0,
            });
        }
    }
    let n = data.len();
    // half lists with skin 0.1 h... brute force within column-major order
    let reach_r = 2.0 * h * 1.1;
    let mut lists: Vec<Vec<u32>> = vec![Vec::new(); n];
    for i in 0..n {
        for j in i + 1..(i + 5 * ny).min(n) {
            let rx = data[i].x - data[j].x;
            let ry = data[i].y - data[j].y;
            if rx * rx + ry * ry < reach_r * reach_r {
                lists[i].push(j as u32);
            }
        }
    }
    let tot: usize = lists.iter().map(|l| l.len()).sum();
    println!("n {n}, half pairs/particle {:.1}", tot as f64 / n as f64);
    let reps = 2000;
    let mut sums = vec![S::default(); n];
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        for s in sums.iter_mut() {
            *s = S::default();
        }
        for i in 0..n {
            let mut si = sums[i];
            for &j in &lists[i] {
                let j = j as usize;
                let (a, b) = sums.split_at_mut(j);
                let _ = a;
                pair(&data[i], &data[j], &k, 0.009, 0.045, 0.01, &mut si, &mut b[0]);
            }
            sums[i] = si;
        }
    }
    let ts = t0.elapsed().as_secs_f64();
    let ref_s = sums.clone();
    let mut sums2 = vec![S::default(); n];
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        for s in sums2.iter_mut() {
            *s = S::default();
        }
        for i in 0..n {
            let di = data[i];
            let mut acc = sums2[i];
            let lst = &lists[i];
            let mut c = 0;
            while c < lst.len() {
                let mut js = [i; L];
                let mut valid = [false; L];
                for l in 0..L {
                    if c + l < lst.len() {
                        js[l] = lst[c + l] as usize;
                        valid[l] = true;
                    }
                }
                let djs: [&D; L] = std::array::from_fn(|l| &data[js[l]]);
                pair4(&di, djs, valid, &k, 0.009, 0.045, 0.01, &mut acc, &mut sums2, js);
                c += L;
            }
            sums2[i] = acc;
        }
    }
    let tv = t0.elapsed().as_secs_f64();
    let mut sums3 = vec![S::default(); n];
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        for s in sums3.iter_mut() {
            *s = S::default();
        }
        for i in 0..n {
            let di = data[i];
            let mut acc = [[0.0; L]; 17];
            let lst = &lists[i];
            let mut c = 0;
            while c < lst.len() {
                let mut js = [i; L];
                let mut valid = [false; L];
                for l in 0..L {
                    if c + l < lst.len() {
                        js[l] = lst[c + l] as usize;
                        valid[l] = true;
                    }
                }
                let djs: [&D; L] = std::array::from_fn(|l| &data[js[l]]);
                pair4_full(&di, djs, valid, &k, 0.009, 0.045, 0.01, &mut acc, &mut sums3, js);
                c += L;
            }
            let s = &mut sums3[i];
            let r = |q: usize| acc[q].iter().sum::<f64>();
            s.ax += r(0);
            s.ay += r(1);
            s.drho += r(2);
            for m in 0..4 {
                s.m[m] += r(3 + m);
                s.a[m] += r(7 + m);
            }
            s.shx += r(11);
            s.shy += r(12);
            s.shw += r(13);
            s.sup += r(14);
            s.gcx += r(15);
            s.gcy += r(16);
        }
    }
    let tf = t0.elapsed().as_secs_f64();
    let mut ef: f64 = 0.0;
    for i in 0..n {
        ef = ef.max((ref_s[i].ax - sums3[i].ax).abs() / (ref_s[i].ax.abs() + 1e-3));
    }
    println!(
        "full lanes {:.1} ns/particle x{:.2} of scalar, max rel diff of ax {ef:.2e}",
        tf / (reps * n) as f64 * 1e9,
        ts / tf
    );
    let d32: Vec<D32> = data
        .iter()
        .map(|d| D32 {
            x: d.x as f32,
            y: d.y as f32,
            u: d.u as f32,
            v: d.v as f32,
            uv: d.uv as f32,
            vv: d.vv as f32,
            mass: d.mass as f32,
            vol: d.vol as f32,
            por2: d.por2 as f32,
            rho: d.rho as f32,
            inv_rho: d.inv_rho as f32,
            mu: d.mu as f32,
            id: 0,
        })
        .collect();
    let k32 = K32 {
        inv_h: k.inv_h as f32,
        alpha: k.alpha as f32,
        h_sq: k.h_sq as f32,
        support_sq: k.support_sq as f32,
    };
    let mut s32 = vec![S32::default(); n];
    let t0 = std::time::Instant::now();
    for _ in 0..reps {
        for s in s32.iter_mut() {
            *s = S32::default();
        }
        for i in 0..n {
            let mut si = s32[i];
            for &j in &lists[i] {
                let j = j as usize;
                let (_a, b) = s32.split_at_mut(j);
                pair32(&d32[i], &d32[j], &k32, 0.009, 0.045, 0.01, &mut si, &mut b[0]);
            }
            s32[i] = si;
        }
    }
    let t32 = t0.elapsed().as_secs_f64();
    let mut e32: f64 = 0.0;
    for i in 0..n {
        e32 = e32.max((ref_s[i].ax - s32[i].ax as f64).abs() / (ref_s[i].ax.abs() + 1e-3));
    }
    println!(
        "f32 scalar {:.1} ns/particle x{:.2} of f64, max rel diff of ax {e32:.2e}",
        t32 / (reps * n) as f64 * 1e9,
        ts / t32
    );
    let mut err: f64 = 0.0;
    for i in 0..n {
        err = err.max((ref_s[i].ax - sums2[i].ax).abs() / (ref_s[i].ax.abs() + 1e-9));
        err = err.max((ref_s[i].a[1] - sums2[i].a[1]).abs() / (ref_s[i].a[1].abs() + 1e-9));
    }
    println!(
        "scalar {:.1} ns/particle, kernel lanes {:.1} ns/particle, x{:.2}, max rel diff {err:.2e}",
        ts / (reps * n) as f64 * 1e9,
        tv / (reps * n) as f64 * 1e9,
        ts / tv
    );
}
