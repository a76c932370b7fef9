//! The simulation: state, neighbour epochs and the two-stage XSPH
//! predictor-corrector of the paper (Monaghan 1989), second order in time.
//!
//! One step of size dt, from (x, v, rho)^n:
//! 1. rates a^n, (Drho/Dt)^n and the Shepard velocity <v>^n at t^n;
//! 2. predictor: v* = v^n + dt/2 a^n, rho* = rho^n + dt/2 Drho^n,
//!    x* = x^n + dt/2 [phi <v>^n + (1 - phi) v^n];
//! 3. rates at the half step (x*, v*, rho*);
//! 4. corrector: v^{n+1} = v^n + dt a*, rho^{n+1} = rho^n + dt Drho*,
//!    x^{n+1} = x^n + dt [phi <v>* + (1 - phi) (v^n + v^{n+1})/2]
//!    (paper Eq. 2 with the mid-step velocity, which keeps second order);
//! 5. open boundaries: buffer particles keep their prescribed velocity and
//!    pressure at each stage, and change role at the sections;
//! 6. pressure smoothing, if the scene has it.
//!
//! Pressure follows density through the equation of state at every stage.
//! With k-epsilon, k and eps advance with the same two stages (implicit
//! sinks, see [`crate::k_epsilon`]).

use std::time::Instant;

use rayon::prelude::*;

use crate::buffers::OpenBoundaries;
use crate::density_relaxation::{kernel_density_and_surface, lattice_sum, relax};
use crate::error::SphError;
use crate::ghost_walls::{identity_map, GhostWalls};
use crate::images::ImageSet;
use crate::k_epsilon::{KEpsRates, KEpsilon};
use crate::kernel::WendlandC2;
use crate::math::{Mat2, Real, Vec2};
use crate::mixing_length::MixingLength;
use crate::neighbours::{CellGrid, NeighbourList};
use crate::particles::{Kind, Particles, PermuteScratch};
use crate::point_probes::{PointProbes, ProbeField, ProbeRows};
use crate::pressure_smoothing::{blend, smoothed_pressure};
use crate::rates::{
    compute_rates, pack, pack_f32, pack_k_epsilon, KEpsData, KEpsSums, PairData, PairData32, PassInput, PassOutput,
    RateMaxima, RateTerms,
};
use crate::scene::{PairPrecision, Scene};
use crate::state::SolverState;
use crate::turbulence::Turbulence;
use crate::velocity_gradient::VelocityGradient;
use crate::vorticity::vorticity;
use crate::wall_function::WallFunction;
use crate::xsph::transport_velocity;

/// Depth behind a wall, in particle spacings, below which a put-back
/// particle counts as a wall contact rather than a wall crossing.
pub const GRAZING_DEPTH: Real = 0.01;

/// Fluid support (sum_j V_j W_ij without i) above which a particle is inside
/// the fluid and may be shifted; about 0.75 in the bulk, 0.3 at a free surface.
const SHIFT_MIN_SUPPORT: Real = 0.6;

/// Running statistics of the time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStats {
    /// Steps taken.
    pub steps: u64,
    /// Smallest step [s].
    pub dt_min: Real,
    /// Largest step [s].
    pub dt_max: Real,
    /// Neighbour-list rebuilds.
    pub rebuilds: u64,
    /// Times a particle reached a wall and was put back (see
    /// [`GhostWalls::push_back`]); zero in a healthy run.
    pub wall_pushes: u64,
    /// Times a particle was found on a wall, behind it by less than
    /// [`GRAZING_DEPTH`] spacings, and put back: a particle sliding along
    /// the wall, where its mirror image no longer repels it.
    pub wall_contacts: u64,
    /// Density resets of particles with almost no fluid around them
    /// (see `Scene::spray_threshold`).
    pub spray_resets: u64,
    /// Particles created by the inflow layer.
    pub created: u64,
    /// Particles removed by the outflow buffer.
    pub removed: u64,
    /// Largest |rho / rho0 - 1| of a fluid particle seen so far, checked at
    /// every neighbour epoch (every few steps) [-].
    pub max_density_deviation: Real,
}

impl Default for StepStats {
    /// Nothing counted yet (the smallest step infinite).
    fn default() -> Self {
        Self {
            steps: 0,
            dt_min: Real::INFINITY,
            dt_max: 0.0,
            rebuilds: 0,
            wall_pushes: 0,
            wall_contacts: 0,
            spray_resets: 0,
            created: 0,
            removed: 0,
            max_density_deviation: 0.0,
        }
    }
}

/// Wall time spent in each phase of the step loop [s], summed over the run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    /// Neighbour epochs: sorting, images, cell grid, lists (and buffer exchange).
    pub neighbours: f64,
    /// Turbulence around the pair pass: eddy viscosity, images' nu_T,
    /// k-epsilon rates.
    pub turbulence: f64,
    /// The fused pair pass (packing its inputs; pressure, viscous, density
    /// rate, XSPH sums, renormalisation and velocity gradient).
    pub interactions: f64,
    /// Pressure smoothing and density relaxation.
    pub smoothing: f64,
    /// Predictor and corrector updates, image updates, buffers, wall push-back.
    pub integration: f64,
    /// Point probes (sampled after every step; zero without probes).
    pub probes: f64,
}

impl PhaseTimes {
    /// The phases by name, in the order of the step.
    pub fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("neighbours", self.neighbours),
            ("turbulence", self.turbulence),
            ("interactions", self.interactions),
            ("smoothing", self.smoothing),
            ("integration", self.integration),
            ("probes", self.probes),
        ]
    }
}

/// A running simulation.
pub struct Simulation {
    scene: Scene,
    kernel: WendlandC2,
    walls: GhostWalls,
    terms: RateTerms,
    particles: Particles,
    images: ImageSet,
    /// The real particles' grid (they are sorted by its cells).
    grid: CellGrid,
    /// The images' grid, on the same lattice (empty: no image).
    image_grid: CellGrid,
    nl: NeighbourList,
    permute: PermuteScratch,
    order: Vec<u32>,
    near_wall: Vec<u32>,
    list_radius: Real,
    moved_since_rebuild: Real,
    // Per-step scratch, one entry per real particle.
    pos0: Vec<Vec2>,
    vel0: Vec<Vec2>,
    rho0: Vec<Real>,
    acc: Vec<Vec2>,
    drho: Vec<Real>,
    smoothed_vel: Vec<Vec2>,
    fluid_support: Vec<Real>,
    concentration_gradient: Vec<Vec2>,
    correction: Vec<Mat2>,
    pair_data: Vec<PairData>,
    /// Single-precision records for the single-precision lanes (empty
    /// without them).
    pair_data32: Vec<PairData32>,
    k_eps_data: Vec<KEpsData>,
    k_eps_sums: Vec<KEpsSums>,
    /// Scratch of the pressure smoothing (the smoothed pressures).
    scratch: Vec<Real>,
    /// Density relaxation: kernel-sum density of the real particles and
    /// surface flags of all (images take their source's).
    kernel_density: Vec<Real>,
    surface: Vec<bool>,
    /// Sigma^2 sum W over the initial lattice (the relaxation's target scale).
    lattice_sum: Real,
    open: OpenBoundaries,
    gradients: Vec<VelocityGradient>,
    keps_rates: Vec<KEpsRates>,
    k0: Vec<Real>,
    eps0: Vec<Real>,
    nu_t_max: Real,
    wall_function: Option<WallFunction>,
    probes: PointProbes,
    phases: PhaseTimes,
    maxima: RateMaxima,
    time: Real,
    stats: StepStats,
}

impl Simulation {
    /// Set up the scene: particles, images, neighbour lists and the rates
    /// at t = 0 (which fix the first time step).
    pub fn new(scene: Scene) -> Result<Self, SphError> {
        scene.validate()?;
        let kernel = WendlandC2::new(scene.h);
        let walls = GhostWalls::new(&scene.walls);
        let wall_function = walls
            .has_wall_function()
            .then(|| WallFunction::smooth(scene.viscosity, scene.spacing));
        let terms = RateTerms {
            gravity: scene.gravity,
            viscosity: scene.viscosity,
            eddy_viscosity: scene.turbulence.is_some(),
            velocity_gradient: scene.turbulence.is_some(),
            k_epsilon: matches!(scene.turbulence, Some(Turbulence::KEpsilon { .. })),
            alpha_c0_h: scene.artificial_viscosity * scene.eos.c0 * scene.h,
            renormalise: scene.renormalise,
            delta_c0_h: scene.density_diffusion * scene.eos.c0 * scene.h,
            hydrostatic_density_gradient: scene.gravity * (scene.eos.rho0 / (scene.eos.c0 * scene.eos.c0)),
        };
        let mut particles = Particles::default();
        for (k, init) in scene.particles.iter().enumerate() {
            particles.push_real(*init, k as u32, scene.eos.pressure(init.rho));
        }
        let mut open = OpenBoundaries::new(
            scene.inflow,
            scene.outflow,
            &mut particles,
            scene.particles.len(),
            scene.spacing,
        );
        if let Some(Turbulence::KEpsilon { k_in, eps_in, .. }) = scene.turbulence {
            particles.k.fill(k_in);
            particles.eps.fill(eps_in);
            open.inflow_turbulence = (k_in, eps_in);
        }
        let list_radius = kernel.support() * (1.0 + scene.skin);
        let mut sim = Self {
            kernel,
            walls,
            terms,
            particles,
            images: ImageSet::default(),
            grid: CellGrid::default(),
            image_grid: CellGrid::default(),
            nl: NeighbourList::default(),
            permute: PermuteScratch::default(),
            order: Vec::new(),
            near_wall: Vec::new(),
            list_radius,
            moved_since_rebuild: 0.0,
            pos0: Vec::new(),
            vel0: Vec::new(),
            rho0: Vec::new(),
            acc: Vec::new(),
            drho: Vec::new(),
            smoothed_vel: Vec::new(),
            fluid_support: Vec::new(),
            concentration_gradient: Vec::new(),
            correction: Vec::new(),
            pair_data: Vec::new(),
            pair_data32: Vec::new(),
            k_eps_data: Vec::new(),
            k_eps_sums: Vec::new(),
            scratch: Vec::new(),
            kernel_density: Vec::new(),
            surface: Vec::new(),
            lattice_sum: lattice_sum(&kernel, scene.spacing),
            open,
            gradients: Vec::new(),
            keps_rates: Vec::new(),
            k0: Vec::new(),
            eps0: Vec::new(),
            nu_t_max: 0.0,
            wall_function,
            probes: PointProbes::new(&scene.probes, scene.probe_interval),
            phases: PhaseTimes::default(),
            maxima: RateMaxima::default(),
            time: 0.0,
            stats: StepStats::default(),
            scene,
        };
        sim.rebuild()?;
        sim.rates(true)?;
        if matches!(sim.scene.turbulence, Some(Turbulence::MixingLength(_))) {
            // The first pass had no nu_T yet: take the rates at t = 0 again
            // with the nu_T of the state at t = 0.
            sim.rates(true)?;
        }
        Ok(sim)
    }

    /// The scene as built.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Simulated time [s].
    pub fn time(&self) -> Real {
        self.time
    }

    /// Step statistics.
    pub fn stats(&self) -> StepStats {
        StepStats {
            created: self.open.created,
            removed: self.open.removed,
            ..self.stats
        }
    }

    /// The particle arrays; only `0..n_real` are fluid.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// Number of fluid particles (buffer particles excluded).
    pub fn n_fluid(&self) -> usize {
        if self.open.is_empty() {
            return self.particles.n_real;
        }
        self.particles.kind.iter().filter(|&&k| k == Kind::Fluid).count()
    }

    /// Number of real particles: fluid and buffer.
    pub fn n_real(&self) -> usize {
        self.particles.n_real
    }

    /// Wall time per phase of the step loop so far.
    pub fn phase_times(&self) -> PhaseTimes {
        self.phases
    }

    /// Largest eddy viscosity at the last rate evaluation [m^2/s].
    pub fn max_eddy_viscosity(&self) -> Real {
        self.nu_t_max
    }

    /// Head of the outflow buffer [m] (moves only under a tailgate).
    pub fn outflow_head(&self) -> Option<Real> {
        self.open.outflow_head()
    }

    /// Number of image particles (ghosts, periodic copies) of this epoch.
    pub fn n_images(&self) -> usize {
        self.images.len()
    }

    /// Largest speed and acceleration at the last rate evaluation.
    pub fn maxima(&self) -> RateMaxima {
        self.maxima
    }

    /// The kernel.
    pub fn kernel(&self) -> &WendlandC2 {
        &self.kernel
    }

    /// Largest stable step [s] for the current state.
    pub fn stable_dt(&self) -> Real {
        self.scene.time_step.stable_dt(
            self.scene.h,
            self.scene.eos.c0,
            self.scene.viscosity + self.nu_t_max,
            self.maxima.speed,
            self.maxima.acc,
        )
    }

    /// Advance exactly to `t_target` [s] with stable steps of equal size
    /// (so frames fall on exact output times). Returns the steps taken.
    pub fn advance_to(&mut self, t_target: Real) -> Result<u64, SphError> {
        let mut taken = 0;
        loop {
            let remaining = t_target - self.time;
            let dt_stable = self.stable_dt();
            if remaining <= 1e-6 * dt_stable {
                self.time = self.time.max(t_target);
                return Ok(taken);
            }
            let dt_acoustic = self.scene.time_step.cfl * self.scene.h / self.scene.eos.c0;
            if dt_stable.is_nan() || dt_stable < 1e-3 * dt_acoustic {
                return Err(SphError::TimeStepCollapse {
                    dt: dt_stable,
                    time: self.time,
                    step: self.stats.steps,
                });
            }
            let dt = if remaining <= dt_stable {
                remaining
            } else if remaining < 2.0 * dt_stable {
                0.5 * remaining
            } else {
                dt_stable
            };
            self.step(dt)?;
            taken += 1;
        }
    }

    /// Start a new neighbour epoch now (sort, images, lists, rates). The
    /// runner calls it at every output frame, so that a checkpoint taken
    /// there holds everything the run carries on with ([`SolverState`]).
    pub fn new_epoch(&mut self) -> Result<(), SphError> {
        let started = Instant::now();
        self.rebuild()?;
        self.phases.neighbours += started.elapsed().as_secs_f64();
        self.rates(false)
    }

    /// Snapshot of the state carried from epoch to epoch; bitwise faithful
    /// when taken right after [`Self::new_epoch`].
    pub fn state(&self) -> SolverState {
        SolverState {
            time: self.time,
            stats: self.stats,
            particles: self.particles.real_only(),
            open: self.open.state(),
        }
    }

    /// Set up `scene` and carry on from `state` (taken from a simulation of
    /// the same scene right after [`Self::new_epoch`]).
    pub fn resume(scene: Scene, state: &SolverState) -> Result<Self, SphError> {
        let mut sim = Self::new(scene)?;
        sim.particles = state.particles.real_only();
        sim.open.restore(&state.open);
        sim.time = state.time;
        sim.new_epoch()?;
        sim.stats = state.stats;
        Ok(sim)
    }

    /// Take one step of size `dt` [s].
    pub fn step(&mut self, dt: Real) -> Result<(), SphError> {
        let started = Instant::now();
        let n = self.particles.n_real;
        let eos = self.scene.eos;
        let phi = self.scene.xsph;
        self.pos0.clear();
        self.pos0.extend_from_slice(&self.particles.pos[..n]);
        self.vel0.clear();
        self.vel0.extend_from_slice(&self.particles.vel[..n]);
        self.rho0.clear();
        self.rho0.extend_from_slice(&self.particles.rho[..n]);
        let keps = self.scene.turbulence.filter(|t| t.has_k_epsilon()).is_some();
        if keps {
            self.k0.clear();
            self.k0.extend_from_slice(&self.particles.k[..n]);
            self.eps0.clear();
            self.eps0.extend_from_slice(&self.particles.eps[..n]);
        }

        // Predictor with the rates at t^n (already computed).
        let half = 0.5 * dt;
        {
            let p = &mut self.particles;
            let (pos, vel, rho, pr) = (&mut p.pos[..n], &mut p.vel[..n], &mut p.rho[..n], &mut p.p[..n]);
            pos.par_iter_mut()
                .zip(vel.par_iter_mut())
                .zip(rho.par_iter_mut().zip(pr.par_iter_mut()))
                .enumerate()
                .for_each(|(i, ((x, v), (r, pp)))| {
                    let v0 = self.vel0[i];
                    *x = self.pos0[i] + half * transport_velocity(phi, self.smoothed_vel[i], v0);
                    *v = v0 + half * self.acc[i];
                    *r = self.rho0[i] + half * self.drho[i];
                    *pp = eos.pressure(*r);
                });
        }
        self.advance_turbulence(half);
        if !self.open.is_empty() {
            self.open
                .prescribe(&mut self.particles, &self.pos0, half, &eos, self.scene.gravity);
        }
        self.images.update(&mut self.particles, &eos, self.scene.gravity);
        self.phases.integration += started.elapsed().as_secs_f64();
        // The mixing length's nu_T is renewed once a step, by the evaluation
        // at t^{n+1} (see `rates`).
        self.rates(false)?;

        // Corrector with the half-step rates.
        let started = Instant::now();
        let (shift_a, h) = (self.scene.shifting, self.scene.h);
        let moved = {
            let p = &mut self.particles;
            let (pos, vel, rho, pr) = (&mut p.pos[..n], &mut p.vel[..n], &mut p.rho[..n], &mut p.p[..n]);
            pos.par_iter_mut()
                .zip(vel.par_iter_mut())
                .zip(rho.par_iter_mut().zip(pr.par_iter_mut()))
                .enumerate()
                .map(|(i, ((x, v), (r, pp)))| {
                    let v0 = self.vel0[i];
                    let v1 = v0 + dt * self.acc[i];
                    let mut step = dt * transport_velocity(phi, self.smoothed_vel[i], 0.5 * (v0 + v1));
                    if shift_a > 0.0 && self.fluid_support[i] > SHIFT_MIN_SUPPORT {
                        let d = -shift_a * h * v1.norm() * dt * self.concentration_gradient[i];
                        let len = d.norm();
                        step += if len > 0.1 * h { d * (0.1 * h / len) } else { d };
                    }
                    *x = self.pos0[i] + step;
                    *v = v1;
                    *r = self.rho0[i] + dt * self.drho[i];
                    *pp = eos.pressure(*r);
                    step.norm()
                })
                .reduce(|| 0.0, Real::max)
        };
        self.moved_since_rebuild += moved;
        self.relax_spray();
        self.advance_turbulence(dt);
        if !self.open.is_empty() {
            let g = self.scene.gravity;
            self.open.prescribe(&mut self.particles, &self.pos0, dt, &eos, g);
            self.open.end_of_step(&mut self.particles, dt, &eos, g);
        }
        self.keep_off_walls();
        self.images.update(&mut self.particles, &eos, self.scene.gravity);

        self.time += dt;
        self.stats.steps += 1;
        self.stats.dt_min = self.stats.dt_min.min(dt);
        self.stats.dt_max = self.stats.dt_max.max(dt);

        self.phases.integration += started.elapsed().as_secs_f64();
        if let Some(ps) = self.scene.pressure_smoothing {
            if self.stats.steps.is_multiple_of(ps.interval as u64) {
                let started = Instant::now();
                self.smooth_pressure(blend(&ps, eos.c0, dt, self.scene.h));
                self.phases.smoothing += started.elapsed().as_secs_f64();
            }
        }
        if let Some(dr) = self.scene.density_relaxation {
            if self.stats.steps.is_multiple_of(dr.interval as u64) {
                let started = Instant::now();
                self.relax_density(dr.blend(dt));
                self.phases.smoothing += started.elapsed().as_secs_f64();
            }
        }
        // A new neighbour epoch once some particle may have used half the skin.
        if self.moved_since_rebuild > 0.5 * (self.list_radius - self.kernel.support())
            || self.open.column_due(self.scene.spacing, self.scene.h)
        {
            let started = Instant::now();
            self.rebuild()?;
            self.phases.neighbours += started.elapsed().as_secs_f64();
        }
        // Rates at t^{n+1}: the next predictor's, and the next time step's maxima.
        self.rates(true)?;
        if !self.probes.is_empty() {
            let time = self.time;
            self.with_probes(|probes, field| probes.after_step(field, time, dt));
        }
        Ok(())
    }

    /// Runs `f` on the probes and the field they read, timed as the
    /// `probes` phase.
    fn with_probes(&mut self, f: impl FnOnce(&mut PointProbes, &ProbeField)) {
        let started = Instant::now();
        let field = ProbeField {
            particles: &self.particles,
            grid: &self.grid,
            kernel: &self.kernel,
            gravity: self.scene.gravity,
        };
        f(&mut self.probes, &field);
        self.phases.probes += started.elapsed().as_secs_f64();
    }

    /// The point probes' rows closed since the last call, each the mean
    /// over its steps (see [`PointProbes`] and [`Scene::probe_interval`]);
    /// steps since the last boundary close a row now, and with no step
    /// since the last call (the start of a run) the row holds the
    /// instantaneous readings.
    pub fn take_probe_rows(&mut self, out: &mut ProbeRows) {
        let time = self.time;
        self.with_probes(|probes, field| probes.take_rows(field, time, out));
    }

    /// A fluid particle with almost no fluid around it (a drop in the air,
    /// or one left in the air pocket under a plunging jet) is at the
    /// pressure of the air: its density is reset to that of p0. Without
    /// this, the continuity equation keeps whatever density such a particle
    /// had (it has no neighbours to change it), and at a concave corner,
    /// where three of its neighbours are its own images, a compressed
    /// particle stayed compressed until the run stopped (rho 1.3 rho0 at
    /// the foot of the drop on every paper case).
    fn relax_spray(&mut self) {
        let Some(threshold) = self.scene.spray_threshold else {
            return;
        };
        let eos = self.scene.eos;
        let rho_air = eos.density(eos.p0);
        let p = &mut self.particles;
        for i in 0..p.n_real {
            if self.fluid_support[i] < threshold && p.kind[i] == Kind::Fluid {
                p.rho[i] = rho_air;
                p.p[i] = eos.p0;
                self.stats.spray_resets += 1;
            }
        }
    }

    /// Advance k and eps of the fluid particles by `dt` from the start of
    /// the step with the latest rates (buffer particles keep theirs).
    fn advance_turbulence(&mut self, dt: Real) {
        let Some(Turbulence::KEpsilon { model, .. }) = self.scene.turbulence else {
            return;
        };
        let p = &mut self.particles;
        for i in 0..p.n_real {
            if p.kind[i] != Kind::Fluid {
                continue;
            }
            (p.k[i], p.eps[i]) = model.advance(self.k0[i], self.eps0[i], &self.keps_rates[i], dt);
        }
    }

    /// Put back any particle near a wall that a step carried behind it;
    /// count crossings and grazing contacts apart.
    fn keep_off_walls(&mut self) {
        let p = &mut self.particles;
        for &i in &self.near_wall {
            let i = i as usize;
            if let Some(depth) = self.walls.push_back(&mut p.pos[i], &mut p.vel[i]) {
                if depth > GRAZING_DEPTH * self.scene.spacing {
                    self.stats.wall_pushes += 1;
                } else {
                    self.stats.wall_contacts += 1;
                }
            }
        }
    }

    /// Move the carried density of the fluid particles with full support a
    /// fraction `alpha` towards their kernel sum, and that of those at a
    /// surface towards the air's (see `density_relaxation`).
    fn relax_density(&mut self, alpha: Real) {
        let n = self.particles.n_real;
        let total = self.particles.len();
        self.kernel_density.resize(n, 0.0);
        self.surface.resize(total, false);
        let p = &self.particles;
        kernel_density_and_surface(
            &p.pos,
            &p.mass,
            &p.rho,
            &self.nl,
            &self.kernel,
            self.scene.spacing,
            &mut self.kernel_density,
            &mut self.surface[..n],
        );
        for (k, &src) in self.images.sources.iter().enumerate() {
            self.surface[n + k] = self.surface[src as usize];
        }
        let eos = self.scene.eos;
        let air = eos.density(eos.p0);
        let p = &mut self.particles;
        let kind = &p.kind;
        relax(
            &p.pos,
            &self.nl,
            &self.kernel,
            &self.kernel_density,
            &self.surface,
            self.lattice_sum,
            air,
            alpha,
            |i| kind[i] == Kind::Fluid,
            &mut p.rho[..n],
        );
        // Only fluid densities moved; the buffers keep their prescribed pressure.
        for i in (0..n).filter(|&i| kind[i] == Kind::Fluid) {
            p.p[i] = eos.pressure(p.rho[i]);
        }
        self.images.update(&mut self.particles, &eos, self.scene.gravity);
    }

    fn smooth_pressure(&mut self, alpha: Real) {
        let n = self.particles.n_real;
        self.scratch.resize(n, 0.0);
        let p = &self.particles;
        smoothed_pressure(
            &p.pos,
            &p.rho,
            &p.p,
            &p.mass,
            &self.nl,
            &self.kernel,
            &self.scene.eos,
            self.scene.gravity,
            alpha,
            &mut self.scratch,
        );
        let eos = self.scene.eos;
        let p = &mut self.particles;
        p.p[..n].copy_from_slice(&self.scratch);
        for (r, &pp) in p.rho[..n].iter_mut().zip(&self.scratch) {
            *r = eos.density(pp);
        }
        if !self.open.is_empty() {
            self.open.restore_pressure(p, &eos, self.scene.gravity);
        }
        self.images.update(&mut self.particles, &eos, self.scene.gravity);
    }

    /// Evaluate the rates of the current state into the scratch arrays: one
    /// fused pair pass ([`compute_rates`]), with the turbulence model around it.
    ///
    /// The mixing length's nu_T depends on the velocity gradient, which the
    /// pass itself computes: the pass uses the nu_T of an earlier evaluation
    /// and leaves the new one for the next, instead of paying a second
    /// neighbour loop per stage. Only the evaluation at the end of a step
    /// (`update_eddy_viscosity`) computes the gradient and nu_T, so the
    /// midpoint pass runs without the gradient's sums and the per-particle
    /// wall distances: nu_T is half a step old at the midpoint and one step
    /// old at the end of the step (turbulent time scales are 10^3 steps).
    /// The recomputation at a new neighbour epoch, at the same state as the
    /// evaluation before it, keeps the lagged nu_T too, so a run resumed from
    /// a checkpoint there carries on bitwise. k-epsilon's production needs
    /// the gradient at every stage: its passes always compute it, and its
    /// nu_T comes from k and eps of the current state, not lagged.
    fn rates(&mut self, update_eddy_viscosity: bool) -> Result<(), SphError> {
        let n = self.particles.n_real;
        self.acc.resize(n, Vec2::zeros());
        self.drho.resize(n, 0.0);
        self.smoothed_vel.resize(n, Vec2::zeros());
        self.fluid_support.resize(n, 0.0);
        self.concentration_gradient.resize(n, Vec2::zeros());
        self.correction.resize(n, Mat2::identity());
        self.gradients.resize(n, VelocityGradient::default());
        let started = Instant::now();
        if let Some(turbulence) = self.scene.turbulence {
            let p = &mut self.particles;
            if let Turbulence::KEpsilon { model, .. } = turbulence {
                p.nu_t[..n]
                    .par_iter_mut()
                    .zip(p.k[..n].par_iter().zip(p.eps[..n].par_iter()))
                    .for_each(|(nu, (&k, &eps))| *nu = model.eddy_viscosity(k, eps));
                self.nu_t_max = p.nu_t[..n].iter().copied().fold(0.0, Real::max);
            }
            self.images.update_turbulence(p);
            if let Turbulence::KEpsilon { .. } = turbulence {
                pack_k_epsilon(p, &mut self.k_eps_data);
            }
        }
        self.phases.turbulence += started.elapsed().as_secs_f64();

        let started = Instant::now();
        let terms = RateTerms {
            velocity_gradient: self.terms.velocity_gradient && (update_eddy_viscosity || self.terms.k_epsilon),
            ..self.terms
        };
        pack(&self.particles, self.scene.viscosity, &mut self.pair_data);
        if self.scene.pair_precision == PairPrecision::Single {
            pack_f32(&self.pair_data, self.scene.eos.rho0, &mut self.pair_data32);
        }
        self.k_eps_sums.resize(n, KEpsSums::default());
        let input = PassInput {
            data: &self.pair_data,
            k_eps: &self.k_eps_data,
            nl: &self.nl,
            kernel: &self.kernel,
            data32: &self.pair_data32,
            rho0: self.scene.eos.rho0,
        };
        self.maxima = compute_rates(
            &input,
            &terms,
            PassOutput {
                acc: &mut self.acc,
                drho: &mut self.drho,
                smoothed_vel: &mut self.smoothed_vel,
                fluid_support: &mut self.fluid_support,
                concentration_gradient: &mut self.concentration_gradient,
                correction: &mut self.correction,
                gradient: &mut self.gradients,
                k_eps: &mut self.k_eps_sums,
            },
        );
        self.phases.interactions += started.elapsed().as_secs_f64();
        if let Some(wf) = self.wall_function {
            self.wall_shear(&wf);
        }
        if !(self.maxima.speed.is_finite() && self.maxima.acc.is_finite()) {
            return Err(self.first_non_finite());
        }

        let started = Instant::now();
        match self.scene.turbulence {
            Some(Turbulence::MixingLength(ml)) if update_eddy_viscosity => self.mixing_length(&ml),
            Some(Turbulence::KEpsilon { model, .. }) => self.k_epsilon(&model),
            _ => {}
        }
        self.phases.turbulence += started.elapsed().as_secs_f64();
        Ok(())
    }

    /// Add the wall function's shear to the accelerations of the fluid
    /// particles next to a wall-function wall (all of them are in
    /// `near_wall`, whose reach is the list radius, beyond the 2 dx layer).
    fn wall_shear(&mut self, wf: &WallFunction) {
        let p = &self.particles;
        let mut acc_max = self.maxima.acc;
        for &i in &self.near_wall {
            let i = i as usize;
            if p.kind[i] != Kind::Fluid {
                continue;
            }
            if let Some((y, tangent)) = self.walls.nearest_wall_function(p.pos[i], wf.layer()) {
                self.acc[i] += wf.acceleration(p.vel[i], y, tangent);
                acc_max = acc_max.max(self.acc[i].norm());
            }
        }
        self.maxima.acc = acc_max;
    }

    /// nu_T of every real particle from the velocity gradients of the pass
    /// just done (used by the next pass).
    fn mixing_length(&mut self, ml: &MixingLength) {
        let n = self.particles.n_real;
        let h = self.scene.h;
        let (walls, gradients) = (&self.walls, &self.gradients);
        let p = &mut self.particles;
        p.nu_t[..n]
            .par_iter_mut()
            .zip(p.pos[..n].par_iter().zip(gradients.par_iter()))
            .for_each(|(nu, (&x, g))| {
                let wall = walls.wall_distance(x).unwrap_or(Real::INFINITY);
                let cap = if ml.shear_layer > 0.0 {
                    walls
                        .shear_layer_length(x, ml.shear_layer, ml.kappa)
                        .unwrap_or(Real::INFINITY)
                } else {
                    Real::INFINITY
                };
                *nu = ml.eddy_viscosity(wall, cap, h * g.unity_gradient, g.strain_magnitude());
            });
        self.nu_t_max = p.nu_t[..n].iter().copied().fold(0.0, Real::max);
    }

    /// The k and eps rates from the strain and the neighbour sums of the
    /// pass just done.
    fn k_epsilon(&mut self, model: &KEpsilon) {
        let n = self.particles.n_real;
        let p = &self.particles;
        self.keps_rates.resize(n, KEpsRates::default());
        self.keps_rates.par_iter_mut().enumerate().for_each(|(i, r)| {
            let strain_sq = self.gradients[i].strain_magnitude().powi(2);
            *r = model.rates(p.k[i], p.eps[i], p.nu_t[i], strain_sq, &self.k_eps_sums[i]);
        });
    }

    fn first_non_finite(&self) -> SphError {
        let p = &self.particles;
        for i in 0..p.n_real {
            let (field, bad) = if !(p.pos[i].x.is_finite() && p.pos[i].y.is_finite()) {
                ("position", true)
            } else if !(p.vel[i].x.is_finite() && p.vel[i].y.is_finite()) {
                ("velocity", true)
            } else if !p.rho[i].is_finite() {
                ("density", true)
            } else if !(self.acc[i].x.is_finite() && self.acc[i].y.is_finite()) {
                ("acceleration", true)
            } else {
                ("", false)
            };
            if bad {
                return SphError::NonFinite {
                    field,
                    time: self.time,
                    step: self.stats.steps,
                    id: p.id[i],
                    x: p.pos[i].x,
                    y: p.pos[i].y,
                };
            }
        }
        SphError::NonFinite {
            field: "rate maxima",
            time: self.time,
            step: self.stats.steps,
            id: 0,
            x: 0.0,
            y: 0.0,
        }
    }

    /// Start a new neighbour epoch: wrap periodic particles, check the
    /// state, sort by cell, regenerate images and rebuild the lists.
    fn rebuild(&mut self) -> Result<(), SphError> {
        self.stats.rebuilds += 1;
        self.moved_since_rebuild = 0.0;
        self.particles.truncate_images();
        self.images.clear();
        if !self.open.is_empty() {
            let (dx, h, eos, g) = (self.scene.spacing, self.scene.h, self.scene.eos, self.scene.gravity);
            self.open
                .control_level(&self.particles, dx, self.time, &self.scene.eos, self.scene.gravity);
            self.open.exchange(&mut self.particles, dx, h, &eos, g);
        }
        let n = self.particles.n_real;
        if !self.scene.periodic.is_empty() {
            for x in &mut self.particles.pos[..n] {
                self.scene.periodic.wrap(x);
            }
        }
        self.check_state()?;
        let escaped = |sim: &Self| {
            let i = (0..n)
                .find(|&i| {
                    let x = sim.particles.pos[i];
                    !(x.x.is_finite() && x.y.is_finite())
                })
                .unwrap_or(0);
            let x = sim.particles.pos[i];
            SphError::Escaped {
                id: sim.particles.id[i],
                x: x.x,
                y: x.y,
                time: sim.time,
                step: sim.stats.steps,
            }
        };
        // Sort the real particles by cell.
        if self.grid.build(&self.particles.pos[..n], self.list_radius).is_none() {
            return Err(escaped(self));
        }
        self.order.clear();
        self.order.extend_from_slice(self.grid.entries());
        self.particles.permute_real(&self.order, &mut self.permute);
        self.grid.renumber_sorted();

        // Images: periodic copies first, then wall ghosts of real and periodic particles.
        let radius = self.list_radius;
        if !self.scene.periodic.is_empty() {
            for i in 0..n {
                self.scene
                    .periodic
                    .add_images(i as u32, self.particles.pos[i], radius, &mut self.images);
            }
        }
        self.near_wall.clear();
        if !self.walls.is_empty() {
            let id = identity_map();
            let (walls, pos) = (&self.walls, &self.particles.pos[..n]);
            // In parallel pieces, joined in particle order: the same images
            // in the same order whatever the number of threads.
            // Each piece: its ghosts, its particles near a wall, and its
            // first particle behind a wall (found with the same wall
            // distance, so `check_state` does not compute it again).
            type Piece = (ImageSet, Vec<u32>, Option<(usize, Real)>);
            let pieces: Vec<Piece> = (0..n)
                .into_par_iter()
                .with_min_len(512)
                .fold(
                    || (ImageSet::default(), Vec::new(), None),
                    |(mut ghosts, mut near, mut behind), i| {
                        walls.add_ghosts(i as u32, &id, pos[i], radius, &mut ghosts);
                        // Every particle within reach of a wall is watched, also one
                        // near a convex edge whose mirror images all fell to the other face.
                        if let Some(d) = walls.signed_distance(pos[i]) {
                            if d < radius {
                                near.push(i as u32);
                            }
                            if d < 0.0 && behind.is_none() {
                                behind = Some((i, -d));
                            }
                        }
                        (ghosts, near, behind)
                    },
                )
                .collect();
            if let Some((i, depth)) = pieces.iter().find_map(|piece| piece.2) {
                let (x, id) = (self.particles.pos[i], self.particles.id[i]);
                return Err(SphError::BehindWall {
                    id,
                    depth,
                    x: x.x,
                    y: x.y,
                    time: self.time,
                    step: self.stats.steps,
                });
            }
            for (ghosts, near, _) in pieces {
                self.images.append(ghosts);
                self.near_wall.extend(near);
            }
            let n_periodic = self.images.len();
            for k in 0..n_periodic {
                let (s, m) = (self.images.sources[k], self.images.maps[k]);
                let x = m.apply(self.particles.pos[s as usize]);
                self.walls.add_ghosts(s, &m, x, radius, &mut self.images);
            }
        }
        self.particles.push_image_slots(self.images.len());
        self.images
            .update(&mut self.particles, &self.scene.eos, self.scene.gravity);

        // The images in a grid of their own on the sorting grid's lattice.
        if self.images.is_empty() {
            self.image_grid.clear();
        } else if self
            .image_grid
            .build_aligned(&self.particles.pos[n..], self.list_radius, Some(self.grid.origin()))
            .is_none()
        {
            return Err(escaped(self));
        }
        let hint = (std::f64::consts::PI * (self.list_radius / self.scene.spacing).powi(2) * 1.6) as usize;
        let (pos, maps) = (&self.particles.pos, &self.images.maps);
        let sees = |i: usize, j: usize| maps[j - n].sight.is_none_or(|s| s.seen_from(pos[i]));
        self.nl
            .build_sorted(&self.grid, &self.image_grid, pos, n, self.list_radius, hint, sees);
        Ok(())
    }

    /// Escapes and density outside the band (a particle behind a wall is
    /// found with the wall distances of the ghost loop in `rebuild`).
    fn check_state(&mut self) -> Result<(), SphError> {
        let p = &self.particles;
        let rho0 = self.scene.eos.rho0;
        let deviation = (0..p.n_real)
            .filter(|&i| p.kind[i] == Kind::Fluid)
            .map(|i| (p.rho[i] / rho0 - 1.0).abs())
            .fold(0.0, Real::max);
        self.stats.max_density_deviation = self.stats.max_density_deviation.max(deviation);
        let p = &self.particles;
        let (lo, hi) = self.scene.bounds;
        let band = self.scene.density_band * self.scene.eos.rho0;
        for i in 0..p.n_real {
            let x = p.pos[i];
            let (id, time, step) = (p.id[i], self.time, self.stats.steps);
            if !(x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y) {
                return Err(SphError::Escaped {
                    id,
                    x: x.x,
                    y: x.y,
                    time,
                    step,
                });
            }
            if (p.rho[i] - self.scene.eos.rho0).abs() > band || !p.rho[i].is_finite() {
                return Err(SphError::DensityOutOfBand {
                    rho: p.rho[i],
                    id,
                    x: x.x,
                    y: x.y,
                    time,
                    step,
                });
            }
        }
        Ok(())
    }

    /// Vorticity dv/dx - du/dy [1/s] of every fluid particle into `out`,
    /// with renormalised gradients.
    pub fn vorticity(&self, out: &mut Vec<Real>) {
        let p = &self.particles;
        out.resize(p.n_real, 0.0);
        vorticity(&p.pos, &p.vel, &p.rho, &p.mass, &self.nl, &self.kernel, out);
    }

    /// Kinetic energy per unit width of the fluid [J/m].
    pub fn kinetic_energy(&self) -> Real {
        let p = &self.particles;
        (0..p.n_real).map(|i| 0.5 * p.mass[i] * p.vel[i].norm_squared()).sum()
    }
}
