//! Errors of the solver: invalid scenes and diagnosed blow-ups.

use crate::math::Real;

/// What went wrong, with enough context to find the particle.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SphError {
    /// The scene cannot be simulated as described.
    #[error("invalid scene: {0}")]
    InvalidScene(String),
    /// A NaN or infinite value appeared.
    #[error("non-finite {field} at t = {time:.6} s, step {step}, particle {id} at ({x:.4}, {y:.4}) m")]
    NonFinite {
        /// Which field.
        field: &'static str,
        /// Simulated time [s].
        time: Real,
        /// Step number.
        step: u64,
        /// Particle id.
        id: u32,
        /// Position [m].
        x: Real,
        /// Position [m].
        y: Real,
    },
    /// A particle got behind a wall.
    #[error("particle {id} is {depth:.2e} m behind a wall at ({x:.4}, {y:.4}) m, t = {time:.6} s, step {step}")]
    BehindWall {
        /// Particle id.
        id: u32,
        /// Distance behind the wall [m].
        depth: Real,
        /// Position [m].
        x: Real,
        /// Position [m].
        y: Real,
        /// Simulated time [s].
        time: Real,
        /// Step number.
        step: u64,
    },
    /// A particle left the domain box.
    #[error("particle {id} left the domain at ({x:.4}, {y:.4}) m, t = {time:.6} s, step {step}")]
    Escaped {
        /// Particle id.
        id: u32,
        /// Position [m].
        x: Real,
        /// Position [m].
        y: Real,
        /// Simulated time [s].
        time: Real,
        /// Step number.
        step: u64,
    },
    /// Density far outside the weakly compressible band.
    #[error("density {rho:.1} kg/m^3 of particle {id} at ({x:.4}, {y:.4}) m is outside the band, t = {time:.6} s, step {step}")]
    DensityOutOfBand {
        /// Density [kg/m^3].
        rho: Real,
        /// Particle id.
        id: u32,
        /// Position [m].
        x: Real,
        /// Position [m].
        y: Real,
        /// Simulated time [s].
        time: Real,
        /// Step number.
        step: u64,
    },
    /// The stable time step fell below the floor.
    #[error("time step collapsed to {dt:.3e} s at t = {time:.6} s, step {step}")]
    TimeStepCollapse {
        /// Time step [s].
        dt: Real,
        /// Simulated time [s].
        time: Real,
        /// Step number.
        step: u64,
    },
}
