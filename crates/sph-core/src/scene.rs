//! A scene: everything the solver needs, already in SI units and checked
//! for consistency. Building the scene decides which terms and boundaries
//! exist; what a scene leaves out costs nothing in the step loop.

use crate::density_relaxation::DensityRelaxation;
use crate::eos::LinearEos;
use crate::error::SphError;
use crate::ghost_walls::Wall;
use crate::inflow::Inflow;
use crate::math::{Real, Vec2};
use crate::outflow::Outflow;
use crate::particles::ParticleInit;
use crate::periodic::Periodic;
use crate::point_probes::PointProbe;
use crate::pressure_smoothing::PressureSmoothing;
use crate::timestep::TimeStepControl;
use crate::turbulence::Turbulence;

/// The floating-point precision of the pair terms between real
/// particles, evaluated in vector lanes (`rates`): double (four pairs a
/// register) or single (eight; the separations found in double and rounded
/// once, the densities as departures from rho0, each particle's sums
/// added in double). Pairs with images are always double.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PairPrecision {
    /// f64 lanes.
    #[default]
    Double,
    /// f32 lanes.
    Single,
}

/// A complete description of one simulation.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Initial particle spacing Sigma [m].
    pub spacing: Real,
    /// Smoothing length h [m] (support radius 2h).
    pub h: Real,
    /// Equation of state (rho0, c0, p0).
    pub eos: LinearEos,
    /// Body force [m/s^2] (zero vector: no gravity).
    pub gravity: Vec2,
    /// Laminar kinematic viscosity nu [m^2/s] (0: no viscous term).
    pub viscosity: Real,
    /// Monaghan artificial viscosity alpha [-] (0: off; the paper uses none).
    pub artificial_viscosity: Real,
    /// XSPH coefficient phi_v [-] (paper Eq. 2; 0: particles move with v).
    pub xsph: Real,
    /// Renormalised kernel gradient in the continuity equation.
    pub renormalise: bool,
    /// Particle shifting coefficient A [-] (0: off, as in the paper, whose
    /// jump toe has physical voids): each step a particle inside the fluid
    /// moves by -A h |v| dt sum_j V_j gradW_ij (Fickian shifting in the form
    /// of Skillen et al. 2013), at most 0.1 h.
    pub shifting: Real,
    /// Density diffusion coefficient delta [-] (0: off; delta-SPH of
    /// Molteni & Colagrossi 2009 applied to the departure from the
    /// hydrostatic density, so that still water is an exact equilibrium).
    pub density_diffusion: Real,
    /// Pressure smoothing (None: off).
    pub pressure_smoothing: Option<PressureSmoothing>,
    /// Relaxation of the carried density towards the kernel sum where the
    /// support is full (None: off, as in the paper).
    pub density_relaxation: Option<DensityRelaxation>,
    /// Time-step limits.
    pub time_step: TimeStepControl,
    /// Walls (ghost particles); empty: none.
    pub walls: Vec<Wall>,
    /// Periodic directions.
    pub periodic: Periodic,
    /// Inflow layer (None: closed upstream end). Initial particles upstream
    /// of its section start as layer particles.
    pub inflow: Option<Inflow>,
    /// Outflow buffer (None: closed downstream end). Initial particles
    /// downstream of its section start in the buffer.
    pub outflow: Option<Outflow>,
    /// Turbulence closure (None: laminar viscosity only).
    pub turbulence: Option<Turbulence>,
    /// Fluid support sum_j V_j W_ij (neighbours other than the particle and
    /// its own images) below which a fluid particle counts as spray and its
    /// density is reset to that of p0 (None: never). A flat free surface
    /// has about 0.3, the interior about 0.75.
    pub spray_threshold: Option<Real>,
    /// Domain box [m]: a particle outside it is a blow-up.
    pub bounds: (Vec2, Vec2),
    /// Largest accepted |rho/rho0 - 1| before the run is stopped.
    pub density_band: Real,
    /// Neighbour-list skin as a fraction of the support radius.
    pub skin: Real,
    /// Precision of the pair terms between real particles (the state and
    /// every sum stay double).
    pub pair_precision: PairPrecision,
    /// Time-averaged point probes (empty: none, and no cost).
    pub probes: Vec<PointProbe>,
    /// Interval of the probes' rows [s]: a row closes at every multiple of
    /// it (None: only when the caller takes the rows).
    pub probe_interval: Option<Real>,
    /// Initial particles.
    pub particles: Vec<ParticleInit>,
}

impl Scene {
    /// A scene with the paper's defaults (h = 1.5 Sigma, phi_v = 0.01,
    /// renormalisation on, smoothing on) and no particles or walls yet.
    pub fn with_defaults(spacing: Real, eos: LinearEos) -> Self {
        Self {
            spacing,
            h: 1.5 * spacing,
            eos,
            gravity: Vec2::new(0.0, -9.81),
            viscosity: 1e-6,
            artificial_viscosity: 0.0,
            xsph: 0.01,
            renormalise: true,
            shifting: 0.0,
            density_diffusion: 0.0,
            pressure_smoothing: Some(PressureSmoothing::default()),
            density_relaxation: None,
            time_step: TimeStepControl::default(),
            walls: Vec::new(),
            periodic: Periodic::default(),
            inflow: None,
            outflow: None,
            turbulence: None,
            spray_threshold: None,
            bounds: (Vec2::new(-1e3, -1e3), Vec2::new(1e3, 1e3)),
            density_band: 0.3,
            skin: 0.1,
            pair_precision: PairPrecision::Double,
            probes: Vec::new(),
            probe_interval: None,
            particles: Vec::new(),
        }
    }

    /// Check the scene for values the solver cannot work with.
    pub fn validate(&self) -> Result<(), SphError> {
        let bad = |m: String| Err(SphError::InvalidScene(m));
        if !(self.spacing > 0.0 && self.spacing.is_finite()) {
            return bad(format!("spacing {} must be positive", self.spacing));
        }
        if !(self.h > 0.0 && self.h.is_finite()) {
            return bad(format!("smoothing length {} must be positive", self.h));
        }
        if !(self.eos.c0 > 0.0 && self.eos.rho0 > 0.0) {
            return bad("speed of sound and reference density must be positive".into());
        }
        if self.viscosity < 0.0
            || self.artificial_viscosity < 0.0
            || self.shifting < 0.0
            || self.density_diffusion < 0.0
        {
            return bad("viscosities must not be negative".into());
        }
        if !(0.0..=1.0).contains(&self.xsph) {
            return bad(format!("XSPH coefficient {} must lie in [0, 1]", self.xsph));
        }
        if !(self.skin > 0.0 && self.skin < 1.0) {
            return bad(format!("neighbour skin {} must lie in (0, 1)", self.skin));
        }
        if self.particles.is_empty() {
            return bad("the scene has no fluid particles".into());
        }
        for (axis, range) in [("x", self.periodic.x), ("y", self.periodic.y)] {
            if let Some((lo, hi)) = range {
                if hi - lo < 4.0 * self.h {
                    return bad(format!(
                        "periodic {axis} extent {} is shorter than two supports",
                        hi - lo
                    ));
                }
            }
        }
        if let Some(f) = &self.inflow {
            if !(f.depth > 0.0 && f.velocity > 0.0) {
                return bad(format!(
                    "inflow depth {} and velocity {} must be positive",
                    f.depth, f.velocity
                ));
            }
        }
        if let Some(f) = &self.outflow {
            if !(f.depth > 0.0 && f.velocity > 0.0 && f.width >= 2.0 * self.h - 1e-12) {
                return bad(format!(
                    "outflow depth {}, velocity {} must be positive and width {} at least 2h",
                    f.depth, f.velocity, f.width
                ));
            }
        }
        if let (Some(i), Some(o)) = (&self.inflow, &self.outflow) {
            if o.section_x <= i.section_x + 4.0 * self.h {
                return bad("the outflow section must lie more than two supports downstream of the inflow".into());
            }
        }
        for w in &self.walls {
            if w.points.len() < 2 {
                return bad("a wall needs at least two points".into());
            }
        }
        Ok(())
    }
}
