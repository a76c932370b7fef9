//! XSPH particle velocity (paper Eq. 2):
//! v^X_i = phi_v sum_j (m_j/rho_j) v_j W^_ij + (1 - phi_v) v_i,
//! with W^ the Shepard-normalised kernel, so the smoothed part is the
//! Shepard average of the velocity around i (i included).

use crate::math::{Real, Vec2};

/// Running sums of one particle for the Shepard average.
#[derive(Debug, Clone, Copy, Default)]
pub struct ShepardSum {
    /// sum_j V_j v_j W_ij [m/s].
    pub weighted: Vec2,
    /// sum_j V_j W_ij [-].
    pub weight: Real,
}

impl ShepardSum {
    /// Start the sums with the particle's own contribution.
    #[inline]
    pub fn with_self(volume: Real, w0: Real, vel: Vec2) -> Self {
        Self {
            weighted: volume * w0 * vel,
            weight: volume * w0,
        }
    }

    /// Add neighbour j.
    #[inline]
    pub fn add(&mut self, volume_j: Real, w: Real, vel_j: Vec2) {
        self.weighted += volume_j * w * vel_j;
        self.weight += volume_j * w;
    }

    /// The Shepard-averaged velocity.
    #[inline]
    pub fn average(&self) -> Vec2 {
        self.weighted / self.weight
    }
}

/// The XSPH transport velocity from the averaged and own velocities.
#[inline]
pub fn transport_velocity(phi_v: Real, averaged: Vec2, own: Vec2) -> Vec2 {
    phi_v * averaged + (1.0 - phi_v) * own
}
