//! The turbulence closure a scene chooses (none, mixing length or
//! k-epsilon), and the eddy viscosity it gives each particle.

use crate::k_epsilon::KEpsilon;
use crate::math::Real;
use crate::mixing_length::MixingLength;

/// Turbulence model of a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Turbulence {
    /// Algebraic mixing length (paper Eq. 3).
    MixingLength(MixingLength),
    /// Standard k-epsilon (paper Eq. 4), with k and eps of the inflow.
    KEpsilon {
        /// Model constants.
        model: KEpsilon,
        /// Initial and inflow k [m^2/s^2].
        k_in: Real,
        /// Initial and inflow eps [m^2/s^3].
        eps_in: Real,
    },
}

impl Turbulence {
    /// Whether the model carries k and eps.
    pub fn has_k_epsilon(&self) -> bool {
        matches!(self, Turbulence::KEpsilon { .. })
    }
}
