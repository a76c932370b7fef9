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

/// Steps between two samples: at the paper's c0 = 30 m/s and 0.010 m
/// spacing, a sample every 0.5 ms (2 kHz), well above the acoustic band the
/// averages have to remove.
pub const STRIDE: u32 = 4;

/// The state a sample reads: the particles, a cell grid holding all of
/// them (cells of at least the support plus the distance any particle moved
/// since the grid was built), the kernel and gravity.
#[derive(Clone, Copy)]
pub struct ProbeField<'a> {
    pub particles: &'a Particles,
    pub grid: &'a CellGrid,
    pub kernel: &'a WendlandC2,
    pub gravity: Vec2,
}

/// Completed rows: their end times and, row after row, one reading per
/// probe (`None`: dry the whole row).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProbeRows {
    /// End time of each row [s].
    pub times: Vec<Real>,
    /// `times.len() x probes` readings, row-major.
    pub readings: Vec<Option<ProbeReading>>,
}

impl ProbeRows {
    /// Drop every row, keeping the capacity.
    pub fn clear(&mut self) {
        self.times.clear();
        self.readings.clear();
    }

    /// The rows as (end time, one reading per probe).
    pub fn iter(&self) -> impl Iterator<Item = (Real, &[Option<ProbeReading>])> {
        let per_row = self.readings.len() / self.times.len().max(1);
        self.times.iter().copied().zip(self.readings.chunks(per_row.max(1)))
    }
}

/// The probes of a scene, their running sums and the row clock.
///
/// After every step ([`PointProbes::after_step`]) the probes are sampled
/// every [`STRIDE`] steps, each sample standing for the steps since the
/// previous one; with a row interval, a row closes at every multiple of it:
/// the step that crosses the boundary is sampled and its weight split
/// between the closing row and the next, so rows end at exact times whatever
/// the step sizes, and the step sequence does not depend on the probes.
#[derive(Debug, Clone, Default)]
pub struct PointProbes {
    probes: Vec<PointProbe>,
    /// Per probe: time-weighted sums of p, u, v and the wet time.
    sums: Vec<[Real; 4]>,
    /// Time summed since the last row [s].
    span: Real,
    /// Row interval [s] (None: rows only when taken).
    interval: Option<Real>,
    /// Time stepped since the last sample [s], and the steps.
    pending: Real,
    steps: u32,
    /// The multiple of `interval` that ends the current row (None: to be
    /// found from the time the row starts).
    row_end: Option<u64>,
    /// Rows closed since the last take.
    rows: ProbeRows,
}

impl PointProbes {
    /// Probes at `probes` with rows every `interval` [s], sums empty.
    pub fn new(probes: &[PointProbe], interval: Option<Real>) -> Self {
        Self {
            probes: probes.to_vec(),
            sums: vec![[0.0; 4]; probes.len()],
            interval,
            ..Self::default()
        }
    }

    /// True when the scene has no probe.
    pub fn is_empty(&self) -> bool {
        self.probes.is_empty()
    }

    /// Account for a step of size `dt` [s] that ended at `time` [s] in the
    /// state `field`.
    pub fn after_step(&mut self, field: &ProbeField, time: Real, dt: Real) {
        self.pending += dt;
        self.steps += 1;
        let Some(interval) = self.interval else {
            if self.steps == STRIDE {
                self.sample(field, self.pending);
            }
            return;
        };
        let tol = 1e-9 * time.abs().max(1.0);
        // A row starts at or just after a boundary (the run's start, a
        // take, a resume): it ends at the next multiple.
        let k = *self
            .row_end
            .get_or_insert_with(|| ((time - self.pending + tol) / interval).floor() as u64 + 1);
        let end = k as Real * interval;
        if time >= end - tol {
            // Within the tolerance the step ends on the boundary.
            let after = if time - end > tol { time - end } else { 0.0 };
            self.sample(field, self.pending - after);
            self.close_row(end);
            self.row_end = Some(k + 1);
            if after > 0.0 {
                self.sample(field, after);
            }
        } else if self.steps == STRIDE {
            self.sample(field, self.pending);
        }
    }

    /// Move the rows closed since the last call into `out` (replacing its
    /// rows); steps since the last boundary are closed into a row at `time`,
    /// and with no step since the last call (the start of a run) the row
    /// holds the instantaneous readings of `field`.
    pub fn take_rows(&mut self, field: &ProbeField, time: Real, out: &mut ProbeRows) {
        if self.pending > 0.0 {
            self.sample(field, self.pending);
        }
        if self.span > 0.0 || self.rows.times.is_empty() {
            if self.span == 0.0 {
                self.sample(field, 1.0);
            }
            self.close_row(time);
        }
        out.clear();
        out.times.append(&mut self.rows.times);
        out.readings.append(&mut self.rows.readings);
        self.row_end = None;
    }

    fn sample(&mut self, field: &ProbeField, weight: Real) {
        self.accumulate(field, weight);
        self.pending = 0.0;
        self.steps = 0;
    }

    fn close_row(&mut self, end: Real) {
        self.rows.times.push(end);
        let span = self.span;
        for sum in &mut self.sums {
            self.rows.readings.push((sum[3] > 0.0).then(|| ProbeReading {
                p: sum[0] / sum[3],
                vel: Vec2::new(sum[1] / sum[3], sum[2] / sum[3]),
                wet: if span > 0.0 { sum[3] / span } else { 1.0 },
            }));
            *sum = [0.0; 4];
        }
        self.span = 0.0;
    }

    /// Add the instantaneous readings of `field` with weight `dt` [s].
    /// Probes are independent, so the parallel loop gives the same sums
    /// for any thread count.
    fn accumulate(&mut self, field: &ProbeField, dt: Real) {
        let ProbeField {
            particles,
            grid,
            kernel,
            gravity,
        } = *field;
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleInit;

    /// A hydrostatic lattice of depth `depth` over the bed y = 0, moving
    /// with u = a + b y, of a fluid with speed of sound `c0`.
    fn lattice(dx: Real, depth: Real, a: Real, b: Real, c0: Real) -> Particles {
        let (rho0, g) = (1000.0, 9.81);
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

    fn grid_of(particles: &Particles, kernel: &WendlandC2) -> CellGrid {
        let mut grid = CellGrid::default();
        grid.build(&particles.pos, 1.1 * kernel.support()).unwrap();
        grid
    }

    fn probe(at: Vec2, datum: Vec2) -> PointProbe {
        PointProbe { at, datum }
    }

    #[test]
    fn bed_pressure_of_a_hydrostatic_lattice_and_a_linear_velocity_are_exact() {
        let (dx, depth, x) = (0.01, 0.1, 0.503);
        let kernel = WendlandC2::new(1.5 * dx);
        let g = Vec2::new(0.0, -9.81);
        let probes = [
            probe(Vec2::new(x, 0.5 * dx), Vec2::new(x, 0.0)),
            probe(Vec2::new(x, 0.05), Vec2::new(x, 0.05)),
            probe(Vec2::new(x, 0.3), Vec2::new(x, 0.3)),
            // Far outside the grid, on either side.
            probe(Vec2::new(5.0, 5.0), Vec2::zeros()),
            probe(Vec2::new(-3.0, -0.5), Vec2::zeros()),
        ];
        let mut rows = ProbeRows::default();
        // Nearly incompressible (c0 = 1e6 m/s): equal volumes, so the
        // Shepard average is exact for the linear velocity and the bed
        // pressure; at c0 = 30 m/s the volumes m / rho_j fall by 1e-5 per
        // spacing with depth, and the pressure carried down with each
        // particle's own density is exact to the compressibility, 1.1e-3.
        for (c0, tol_p, tol_u) in [(1e6, 1e-9, 1e-9), (30.0, 2e-3, 1e-5)] {
            let particles = lattice(dx, depth, 0.5, 3.0, c0);
            let grid = grid_of(&particles, &kernel);
            let field = ProbeField {
                particles: &particles,
                grid: &grid,
                kernel: &kernel,
                gravity: g,
            };
            let mut p = PointProbes::new(&probes, None);
            p.sample(&field, 0.25);
            p.sample(&field, 0.75);
            p.take_rows(&field, 1.0, &mut rows);
            let (t, out) = rows.iter().next().unwrap();
            assert_eq!((t, rows.times.len()), (1.0, 1));
            let exact = 1000.0 * 9.81 * depth;
            let bed = out[0].unwrap();
            assert!(
                (bed.p / exact - 1.0).abs() < tol_p,
                "c0 {c0}: bed pressure {} against {exact}",
                bed.p
            );
            let mid = out[1].unwrap();
            assert!((mid.p / (1000.0 * 9.81 * 0.05) - 1.0).abs() < tol_p, "{}", mid.p);
            assert!((mid.vel.x - (0.5 + 3.0 * 0.05)).abs() < tol_u, "c0 {c0}: {}", mid.vel.x);
            assert!(mid.vel.y.abs() < 1e-12);
            assert_eq!(mid.wet, 1.0);
            assert!(out[2].is_none(), "a point in the air is dry");
            assert!(out[3].is_none() && out[4].is_none(), "points outside the grid are dry");
            // The sums start again: with no step since, the next row holds
            // the instantaneous readings, here the same (to rounding: the
            // weights were 0.25 + 0.75, now 1).
            let first = out.to_vec();
            p.take_rows(&field, 1.0, &mut rows);
            assert_eq!(rows.times, [1.0]);
            for (a, b) in rows.readings.iter().zip(&first) {
                assert_eq!(a.is_some(), b.is_some());
                if let (Some(a), Some(b)) = (a, b) {
                    assert!(
                        (a.p - b.p).abs() < 1e-9 && (a.vel - b.vel).norm() < 1e-12,
                        "{a:?} {b:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_average_is_the_time_weighted_mean_of_the_samples() {
        let (dx, depth) = (0.01, 0.1);
        let kernel = WendlandC2::new(1.5 * dx);
        let mut particles = lattice(dx, depth, 0.0, 0.0, 30.0);
        let grid = grid_of(&particles, &kernel);
        let at = Vec2::new(0.5, 0.05);
        let mut probes = PointProbes::new(&[probe(at, at)], None);
        // p = +1000 for 0.1 s, -1000 for 0.3 s, u = 1 then 3: means -500 and 2.5.
        for (value, u, dt) in [(1000.0, 1.0, 0.1), (-1000.0, 3.0, 0.3)] {
            particles.p.iter_mut().for_each(|p| *p = value);
            particles.vel.iter_mut().for_each(|v| v.x = u);
            let field = ProbeField {
                particles: &particles,
                grid: &grid,
                kernel: &kernel,
                gravity: Vec2::zeros(),
            };
            probes.sample(&field, dt);
        }
        let field = ProbeField {
            particles: &particles,
            grid: &grid,
            kernel: &kernel,
            gravity: Vec2::zeros(),
        };
        let mut rows = ProbeRows::default();
        probes.take_rows(&field, 0.4, &mut rows);
        let r = rows.readings[0].unwrap();
        assert!((r.p + 500.0).abs() < 1e-9, "{}", r.p);
        assert!((r.vel.x - 2.5).abs() < 1e-12, "{}", r.vel.x);
    }
}
