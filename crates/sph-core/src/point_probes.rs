//! Time-averaged point probes: pressure and velocity at fixed points,
//! sampled after every step and averaged over the interval between two
//! reads.
//!
//! Why: in a weakly compressible run the pressure carries acoustic waves
//! of tens to hundreds of hertz (a 0.2 m deep channel at c0 = 30 m/s rings
//! at c0 / 4 y, about 40 Hz, and the particle scale at c0 / 2h, 1 kHz). A
//! 10 Hz frame samples them instantaneously and folds them onto the 0-5 Hz
//! band in which the jump oscillates (the session-4 T1 run: bed-pressure
//! rms 2.8 kPa against a 0.7 kPa mean, peaks at 3-5 Hz). Averaging every
//! step over the frame interval T is a box-car filter: a component of
//! frequency f keeps |sin(pi f T) / (pi f T)| of its amplitude, under 1 %
//! at 40 Hz for T = 0.1 s, and the average itself is what a pressure
//! transducer with a response time of T reads.
//!
//! Each probe is a point `at` and a pressure datum `datum`: the value is the
//! Shepard average, with the kernel weights of `at`, over the fluid
//! particles j (buffer particles and images left out) of
//! - `p_j - rho_j g . (x_j - datum)` (the pressure carried hydrostatically
//!   to the datum: exact for a hydrostatic field, also with the one-sided
//!   support next to a bed, so a probe 0.5 spacing above the bed with its
//!   datum on the bed reads the bed pressure);
//! - `u_j`, `v_j`.
//!
//! Shepard weights are `V_j W(|at - x_j|)`, `V_j = m_j / rho_j`. A step in
//! which the weights sum to less than [`MIN_SUPPORT`] (a dry point) does
//! not enter the average; a probe dry for the whole interval reads `None`.
//! A scene without probes pays nothing.

use rayon::prelude::*;

use crate::kernel::WendlandC2;
use crate::math::{Real, Vec2};
use crate::neighbours::CellGrid;
use crate::particles::{Kind, Particles};

/// Below this Shepard weight sum a probe counts as dry in that step (a
/// flat free surface has about 0.5, one lone particle about 0.25).
pub const MIN_SUPPORT: Real = 0.1;

/// A probe: the kernel centre and the datum the pressure is carried to [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointProbe {
    /// Kernel centre [m].
    pub at: Vec2,
    /// Point the pressure is carried to hydrostatically [m].
    pub datum: Vec2,
}

/// One probe's reading averaged over an interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeReading {
    /// Pressure at the datum [Pa].
    pub p: Real,
    /// Velocity at the kernel centre [m/s].
    pub vel: Vec2,
    /// Fraction of the interval's time the probe was wet [-].
    pub wet: Real,
}

/// The probes of a scene and their running sums.
#[derive(Debug, Clone, Default)]
pub struct PointProbes {
    probes: Vec<PointProbe>,
    /// Per probe: time-weighted sums of p, u, v and the wet time.
    sums: Vec<[Real; 4]>,
    /// Time summed since the last read [s].
    span: Real,
}

impl PointProbes {
    /// Probes at `probes`, sums empty.
    pub fn new(probes: &[PointProbe]) -> Self {
        Self {
            probes: probes.to_vec(),
            sums: vec![[0.0; 4]; probes.len()],
            span: 0.0,
        }
    }

    /// True when the scene has no probe.
    pub fn is_empty(&self) -> bool {
        self.probes.is_empty()
    }

    /// Number of probes.
    pub fn len(&self) -> usize {
        self.probes.len()
    }

    /// Add the instantaneous readings of the state in `particles` with
    /// weight `dt` [s]. `grid` must hold every particle of `particles`
    /// with cells of at least the kernel support plus the distance any
    /// particle moved since it was built. Probes are independent, so the
    /// parallel loop gives the same sums for any thread count.
    pub fn accumulate(&mut self, particles: &Particles, grid: &CellGrid, kernel: &WendlandC2, gravity: Vec2, dt: Real) {
        let n_real = particles.n_real;
        let support_sq = kernel.support_sq();
        self.probes
            .par_iter()
            .zip(self.sums.par_iter_mut())
            .with_min_len(32)
            .for_each(|(probe, sum)| {
                let mut acc = [0.0; 4];
                grid.for_each_near(probe.at, |j| {
                    let j = j as usize;
                    if j >= n_real || particles.kind[j] != Kind::Fluid {
                        return;
                    }
                    let x = particles.pos[j];
                    let r_sq = (probe.at - x).norm_squared();
                    if r_sq >= support_sq {
                        return;
                    }
                    let rho = particles.rho[j];
                    let w = particles.mass[j] / rho * kernel.value(r_sq.sqrt());
                    acc[0] += w * (particles.p[j] - rho * gravity.dot(&(x - probe.datum)));
                    acc[1] += w * particles.vel[j].x;
                    acc[2] += w * particles.vel[j].y;
                    acc[3] += w;
                });
                if acc[3] >= MIN_SUPPORT {
                    let scale = dt / acc[3];
                    sum[0] += scale * acc[0];
                    sum[1] += scale * acc[1];
                    sum[2] += scale * acc[2];
                    sum[3] += dt;
                }
            });
        self.span += dt;
    }

    /// True when nothing was accumulated since the last read.
    pub fn is_fresh(&self) -> bool {
        self.span == 0.0
    }

    /// The averages since the last read, one per probe (`None`: dry the
    /// whole interval), and start a new interval.
    pub fn take(&mut self, out: &mut Vec<Option<ProbeReading>>) {
        out.clear();
        for sum in &mut self.sums {
            out.push((sum[3] > 0.0).then(|| ProbeReading {
                p: sum[0] / sum[3],
                vel: Vec2::new(sum[1] / sum[3], sum[2] / sum[3]),
                wet: if self.span > 0.0 { sum[3] / self.span } else { 1.0 },
            }));
            *sum = [0.0; 4];
        }
        self.span = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleInit;

    /// A hydrostatic lattice of depth `depth` over the bed y = 0, moving
    /// with u = a + b y.
    fn lattice(dx: Real, depth: Real, a: Real, b: Real) -> Particles {
        let (rho0, c0, g) = (1000.0, 30.0, 9.81);
        let mut p = Particles::default();
        let (nx, ny) = ((1.0 / dx) as usize, (depth / dx).round() as usize);
        for i in 0..nx {
            for j in 0..ny {
                let pos = Vec2::new((i as Real + 0.5) * dx, (j as Real + 0.5) * dx);
                let pressure = rho0 * g * (depth - pos.y);
                let rho = rho0 + pressure / (c0 * c0);
                let init = ParticleInit {
                    pos,
                    vel: Vec2::new(a + b * pos.y, 0.0),
                    rho,
                    mass: rho0 * dx * dx,
                };
                p.push_real(init, (i * ny + j) as u32, pressure);
            }
        }
        p
    }

    #[test]
    fn bed_pressure_of_a_hydrostatic_lattice_and_a_linear_velocity_are_exact() {
        let (dx, depth) = (0.01, 0.1);
        let kernel = WendlandC2::new(1.5 * dx);
        let particles = lattice(dx, depth, 0.5, 3.0);
        let mut grid = CellGrid::default();
        grid.build(&particles.pos, 1.1 * kernel.support()).unwrap();
        let x = 0.503;
        let mut probes = PointProbes::new(&[
            PointProbe {
                at: Vec2::new(x, 0.5 * dx),
                datum: Vec2::new(x, 0.0),
            },
            PointProbe {
                at: Vec2::new(x, 0.05),
                datum: Vec2::new(x, 0.05),
            },
            PointProbe {
                at: Vec2::new(x, 0.3),
                datum: Vec2::new(x, 0.3),
            },
            // Far outside the grid, on either side.
            PointProbe {
                at: Vec2::new(5.0, 5.0),
                datum: Vec2::zeros(),
            },
            PointProbe {
                at: Vec2::new(-3.0, -0.5),
                datum: Vec2::zeros(),
            },
        ]);
        let g = Vec2::new(0.0, -9.81);
        probes.accumulate(&particles, &grid, &kernel, g, 0.25);
        probes.accumulate(&particles, &grid, &kernel, g, 0.75);
        let mut out = Vec::new();
        probes.take(&mut out);
        let bed = out[0].unwrap();
        let exact = 1000.0 * 9.81 * depth;
        // rho_j g (y_j - bed) with the particle's own density: exact to
        // the compressibility, (rho - rho0) / rho0 = 1.1e-3 here.
        assert!(
            (bed.p / exact - 1.0).abs() < 2e-3,
            "bed pressure {} against {exact}",
            bed.p
        );
        let mid = out[1].unwrap();
        assert!((mid.p / (1000.0 * 9.81 * 0.05) - 1.0).abs() < 2e-3, "{}", mid.p);
        // Shepard interpolation is exact for a linear field where the
        // support is full and symmetric; the volumes m / rho_j fall by
        // 1e-5 per spacing with depth here, which leaves 2e-6 m/s.
        assert!((mid.vel.x - (0.5 + 3.0 * 0.05)).abs() < 1e-5, "{}", mid.vel.x);
        assert!(mid.vel.y.abs() < 1e-12);
        assert_eq!(mid.wet, 1.0);
        assert!(out[2].is_none(), "a point in the air is dry");
        assert!(out[3].is_none() && out[4].is_none(), "points outside the grid are dry");
        // The sums start again.
        assert!(probes.is_fresh());
        probes.take(&mut out);
        assert!(out.iter().all(Option::is_none));
    }

    #[test]
    fn the_average_is_the_time_weighted_mean_of_the_samples() {
        let (dx, depth) = (0.01, 0.1);
        let kernel = WendlandC2::new(1.5 * dx);
        let mut particles = lattice(dx, depth, 0.0, 0.0);
        let mut grid = CellGrid::default();
        grid.build(&particles.pos, 1.1 * kernel.support()).unwrap();
        let at = Vec2::new(0.5, 0.05);
        let mut probes = PointProbes::new(&[PointProbe { at, datum: at }]);
        let g = Vec2::zeros();
        // p = +1000 for 0.1 s, -1000 for 0.3 s, u = 1 then 3: means -500 and 2.5.
        for (value, u, dt) in [(1000.0, 1.0, 0.1), (-1000.0, 3.0, 0.3)] {
            particles.p.iter_mut().for_each(|p| *p = value);
            particles.vel.iter_mut().for_each(|v| v.x = u);
            probes.accumulate(&particles, &grid, &kernel, g, dt);
        }
        let mut out = Vec::new();
        probes.take(&mut out);
        let r = out[0].unwrap();
        assert!((r.p + 500.0).abs() < 1e-9, "{}", r.p);
        assert!((r.vel.x - 2.5).abs() < 1e-12, "{}", r.vel.x);
    }
}
