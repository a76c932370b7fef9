//! # sph-core: weakly compressible SPH for free-surface channel flows
//!
//! The method of De Padova, Mossa & Sibilla (2017), "SPH Modelling of
//! Hydraulic Jump Oscillations at an Abrupt Drop" (Water 9, 790), one module
//! per term: Wendland C2 kernel, linear equation of state, continuity with
//! renormalised kernel gradients, symmetric pressure gradient, laminar (and
//! turbulent) stresses, the two-stage XSPH predictor-corrector, pressure
//! smoothing of the non-hydrostatic pressure (and, not in the paper, the
//! relaxation of the carried density towards the kernel sum inside the
//! fluid and towards the air's at its surface), ghost-particle walls and
//! periodic boundaries, the inflow layer and outflow buffer of an open
//! channel, and the mixing-length and k-epsilon eddy viscosities. The crate
//! does no I/O: a [`Scene`] goes in, a [`Simulation`] advances it, and the
//! caller reads the particle arrays.
//!
//! Modules, by the paper's method: `kernel`, `eos`, `continuity`,
//! `momentum` (pressure, laminar and eddy viscous, artificial viscosity),
//! `renormalise`, `xsph`, `pressure_smoothing`, `density_relaxation`,
//! `velocity_gradient`,
//! `mixing_length`, `k_epsilon`, `turbulence`; boundaries: `images`,
//! `ghost_walls`, `wall_function` (log-law shear of a smooth wall behind
//! free-slip ghosts), `periodic`, `inflow`, `outflow`, `buffers`; the step
//! loop: `neighbours`, `rates` (the fused pair pass: one gather over each
//! particle's neighbours per stage gives the accelerations, the density
//! rate, the XSPH average, the renormalisation matrix and the velocity
//! gradient the turbulence models read; `rates::lanes` takes four real
//! neighbours at a time in vector lanes, `rates::lanes_f32` eight in
//! single precision where a scene asks for it), `timestep`, `solver`, `par`
//! (how finely the parallel loops split, and [`HotWorkers`], the busy wait
//! of the other workers during a run);
//! output: `vorticity`, `point_probes`
//! (pressure and velocity at fixed points averaged over every step of an
//! output interval, free of the acoustic noise a frame samples).
//!
//! ```
//! use sph_core::{LinearEos, ParticleInit, Periodic, Scene, Simulation, Vec2};
//!
//! // A periodic box of still water without gravity stays still.
//! let dx = 0.1;
//! let mut scene = Scene::with_defaults(dx, LinearEos { rho0: 1000.0, c0: 10.0, p0: 0.0 });
//! scene.gravity = Vec2::zeros();
//! scene.periodic = Periodic { x: Some((0.0, 1.0)), y: Some((0.0, 1.0)) };
//! for i in 0..10 {
//!     for j in 0..10 {
//!         let pos = Vec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
//!         scene.particles.push(ParticleInit { pos, vel: Vec2::zeros(), rho: 1000.0, mass: 1000.0 * dx * dx });
//!     }
//! }
//! let mut sim = Simulation::new(scene).unwrap();
//! sim.advance_to(0.05).unwrap();
//! assert!(sim.kinetic_energy() < 1e-12);
//! ```

mod buffers;
mod continuity;
mod density_relaxation;
mod eos;
mod error;
mod ghost_walls;
mod images;
mod inflow;
mod k_epsilon;
mod kernel;
mod math;
mod mixing_length;
mod momentum;
mod neighbours;
mod outflow;
mod par;
mod particles;
mod periodic;
mod point_probes;
mod pressure_smoothing;
mod rates;
mod renormalise;
mod scene;
mod solver;
mod state;
mod timestep;
mod turbulence;
mod velocity_gradient;
mod vorticity;
mod wall_function;
mod xsph;

pub use density_relaxation::DensityRelaxation;
pub use eos::LinearEos;
pub use error::SphError;
pub use ghost_walls::{GhostWalls, Slip, Wall};
pub use images::{HalfPlane, ImageMap, ImageSet, Sight};
pub use inflow::Inflow;
pub use k_epsilon::KEpsilon;
pub use kernel::WendlandC2;
pub use math::{Mat2, Real, Vec2};
pub use mixing_length::MixingLength;
pub use neighbours::{CellGrid, NeighbourList};
pub use outflow::{momentum_depth, Outflow, StationField, Tailgate, TailgateRamp, TailgateState};
pub use par::HotWorkers;
pub use particles::{Kind, ParticleInit, Particles};
pub use periodic::Periodic;
pub use point_probes::{PointProbe, PointProbes, ProbeReading, ProbeRows, MIN_SUPPORT as PROBE_MIN_SUPPORT};
pub use pressure_smoothing::PressureSmoothing;
pub use rates::RateMaxima;
pub use renormalise::{correction_from_moment, moment_matrix, MIN_EIGENVALUE};
pub use scene::{PairPrecision, Scene};
pub use solver::{PhaseTimes, Simulation, StepStats, GRAZING_DEPTH};
pub use state::{OpenState, SolverState};
pub use timestep::TimeStepControl;
pub use turbulence::Turbulence;
pub use velocity_gradient::VelocityGradient;
pub use wall_function::WallFunction;
