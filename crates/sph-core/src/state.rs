//! The state a run carries from one neighbour epoch to the next: what a
//! checkpoint must hold to carry on bitwise as if never stopped.
//!
//! A snapshot is taken right after [`Simulation::new_epoch`], when the
//! particles are sorted by cell and nothing but the real particles, the
//! open boundaries and the clock carries over (images, lists and rates are
//! rebuilt from them, and rebuilding an already sorted set is the identity).
//!
//! [`Simulation::new_epoch`]: crate::Simulation::new_epoch

use crate::math::Real;
use crate::outflow::TailgateState;
use crate::particles::{Kind, Particles};
use crate::solver::StepStats;

/// Real particles, clock and open-boundary state of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverState {
    /// Simulated time [s].
    pub time: Real,
    /// Step statistics.
    pub stats: StepStats,
    /// The real particles (no images).
    pub particles: Particles,
    /// Open boundaries.
    pub open: OpenState,
}

/// The open boundaries' running state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OpenState {
    /// x of the most upstream inflow column [m].
    pub last_column_x: Real,
    /// Next particle id.
    pub next_id: u32,
    /// Particles created.
    pub created: u64,
    /// Particles removed.
    pub removed: u64,
    /// Outflow head and velocity [m], [m/s] (they move under a tailgate).
    pub outflow_head: Option<(Real, Real)>,
    /// The tailgate's controller.
    pub tailgate: TailgateState,
}

impl Kind {
    /// Stable code of a kind (for checkpoints).
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The kind of a code (None: not a kind).
    pub fn from_code(c: u8) -> Option<Self> {
        match c {
            0 => Some(Kind::Fluid),
            1 => Some(Kind::Inflow),
            2 => Some(Kind::Outflow),
            _ => None,
        }
    }
}
