//! Log-law wall function: the shear stress of a smooth wall on the fluid
//! next to it, for walls too coarsely resolved for their boundary layer.
//!
//! Why: at the paper's 0.010 m spacing the first particle row of the
//! supercritical stream sits at y+ = y u_tau / nu of about 470, deep in the
//! log layer. Mirrored no-slip ghosts put the zero velocity half a spacing
//! below that row and the SPH viscous term then takes a linear profile over
//! one spacing, about twice the friction of the real wall (session 3: F1
//! fell from 3.29 to 2.99 in 0.35 m, where a smooth flume loses about
//! 0.16); free-slip ghosts take none. The regime at the drop depends on it
//! (T1: 74 % A-jump with no-slip ghosts, 93 % B-jump with free-slip ones).
//!
//! The wall's ghosts are mirrored free-slip (no shear through the SPH
//! viscous term); instead, each fluid particle at distance `y < 2 dx` from
//! a wall-function segment gets the tangential acceleration
//!
//!   a_i = - u_tau(U_i, y_i)^2 w(y_i) t_i,   w(y) = (2 dx - y) / (2 dx^2),
//!
//! with `U_i` its speed along the wall, `t_i` the unit vector of that
//! motion, and `u_tau` from the smooth-wall log law
//! `U / u_tau = ln(E y u_tau / nu) / kappa` (kappa = 0.41, E = 9.0), or the
//! viscous sublayer `U / u_tau = y u_tau / nu` where y+ < 11.27, where the
//! two meet. The weight `w` spreads the wall stress `rho u_tau^2` over the
//! first two rows: for rows at `dx/2` and `3 dx/2` (where the mirrored
//! ghosts keep them) `dx (w(dx/2) + w(3dx/2)) = 1`, so the force per unit
//! wall length is `rho u_tau^2`. In a log-law profile every row gives the
//! same `u_tau`. The force is explicit and weak: the time it would take to
//! stop a particle, `dx (ln(E y+) / kappa)^2 / U`, is about 2 s in T1.

use crate::math::{Real, Vec2};

/// Smooth-wall log-law constant E [-].
pub const LOG_LAW_E: Real = 9.0;
/// y+ where the viscous sublayer and the log law meet, ln(E y+) = kappa y+
/// for E = 9.0, kappa = 0.41.
pub const SUBLAYER_Y_PLUS: Real = 11.2659;

/// The wall function of a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallFunction {
    /// von Karman constant [-].
    pub kappa: Real,
    /// Laminar kinematic viscosity [m^2/s].
    pub nu: Real,
    /// Particle spacing dx [m]: the stress is spread over 2 dx.
    pub spacing: Real,
}

impl WallFunction {
    /// Smooth wall, kappa = 0.41, for fluid of viscosity `nu` at spacing `dx`.
    pub fn smooth(nu: Real, dx: Real) -> Self {
        Self {
            kappa: 0.41,
            nu: nu.max(1e-9),
            spacing: dx,
        }
    }

    /// Thickness of the layer that carries the stress [m].
    pub fn layer(&self) -> Real {
        2.0 * self.spacing
    }

    /// Friction velocity [m/s] of speed `u` [m/s] at distance `y` [m].
    pub fn friction_velocity(&self, u: Real, y: Real) -> Real {
        if u <= 0.0 {
            return 0.0;
        }
        let y = y.max(1e-3 * self.spacing);
        // Viscous sublayer: u = u_tau^2 y / nu.
        let laminar = (self.nu * u / y).sqrt();
        if laminar * y / self.nu <= SUBLAYER_Y_PLUS {
            return laminar;
        }
        // Log law by Newton's method on g(s) = s ln(E y s / nu) - kappa u,
        // from the sublayer's meeting point (below the root, g convex): a
        // fixed count of iterations, so the result is deterministic.
        let a = LOG_LAW_E * y / self.nu;
        let mut s = SUBLAYER_Y_PLUS * self.nu / y;
        for _ in 0..8 {
            let l = (a * s).ln();
            s -= (s * l - self.kappa * u) / (l + 1.0);
        }
        s
    }

    /// Acceleration [m/s^2] of a particle at distance `y` from a wall with
    /// unit tangent `tangent`, moving with `vel`; zero beyond the layer.
    pub fn acceleration(&self, vel: Vec2, y: Real, tangent: Vec2) -> Vec2 {
        let layer = self.layer();
        if y.is_nan() || y >= layer {
            return Vec2::zeros();
        }
        let ut = vel.dot(&tangent);
        let speed = ut.abs();
        if speed == 0.0 {
            return Vec2::zeros();
        }
        let u_tau = self.friction_velocity(speed, y);
        let w = (layer - y.max(0.0)) / (layer * self.spacing);
        tangent * (-ut.signum() * u_tau * u_tau * w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_velocity_satisfies_the_log_law_and_the_sublayer() {
        let wf = WallFunction::smooth(1e-6, 0.01);
        for (u, y) in [(1.93, 0.005), (0.3, 0.005), (2.5, 0.015), (0.05, 0.01)] {
            let s = wf.friction_velocity(u, y);
            let y_plus = y * s / wf.nu;
            assert!(y_plus > SUBLAYER_Y_PLUS, "{u} {y}: y+ {y_plus}");
            let back = s * (LOG_LAW_E * y_plus).ln() / wf.kappa;
            assert!((back / u - 1.0).abs() < 1e-10, "u = {u}, y = {y}: log law gives {back}");
        }
        // T1's first row: u_tau 0.095 m/s at y+ about 470, a friction
        // factor 8 (u_tau / U)^2 = 0.019 (a smooth flume at Re = 2.7e5).
        let s = wf.friction_velocity(1.93, 0.005);
        assert!((s - 0.0947).abs() < 0.001, "{s}");
        // Slow flow close to the wall: the viscous sublayer.
        let (u, y) = (1e-3, 1e-3);
        let s = wf.friction_velocity(u, y);
        assert!((s * s * y / wf.nu - u).abs() < 1e-12 * u.max(1.0), "{s}");
        assert!(y * s / wf.nu <= SUBLAYER_Y_PLUS);
        // Continuous where the two meet.
        let y = 0.005;
        let u_meet = SUBLAYER_Y_PLUS * wf.nu / y * SUBLAYER_Y_PLUS;
        let below = wf.friction_velocity(u_meet * (1.0 - 1e-9), y);
        let above = wf.friction_velocity(u_meet * (1.0 + 1e-9), y);
        assert!((below / above - 1.0).abs() < 1e-3, "{below} {above}");
        assert_eq!(wf.friction_velocity(0.0, y), 0.0);
        let y_plus = SUBLAYER_Y_PLUS;
        assert!(((LOG_LAW_E * y_plus).ln() - wf.kappa * y_plus).abs() < 1e-4);
    }

    #[test]
    fn acceleration_opposes_the_tangential_motion_and_carries_the_wall_stress() {
        let (dx, u) = (0.01, 1.5);
        let wf = WallFunction::smooth(1e-6, dx);
        let t = Vec2::new(1.0, 0.0);
        // Rows at dx/2 and 3 dx/2 in a log-law profile (the same u_tau):
        // the force per unit wall length, sum of rho dx^2 a over a column of
        // width dx, divided by dx, is rho u_tau^2.
        let u_tau = wf.friction_velocity(u, 0.5 * dx);
        let u_row2 = u_tau * (LOG_LAW_E * 1.5 * dx * u_tau / wf.nu).ln() / wf.kappa;
        let a0 = wf.acceleration(Vec2::new(u, 0.3), 0.5 * dx, t);
        let a1 = wf.acceleration(Vec2::new(u_row2, 0.0), 1.5 * dx, t);
        assert!(a0.y == 0.0 && a0.x < 0.0);
        let stress = -(a0.x + a1.x) * dx; // per unit density
        assert!(
            (stress / (u_tau * u_tau) - 1.0).abs() < 1e-6,
            "{stress} vs {}",
            u_tau * u_tau
        );
        // Reversed motion, reversed force; none beyond the layer.
        let back = wf.acceleration(Vec2::new(-u, 0.0), 0.5 * dx, t);
        assert!((back.x + a0.x).abs() < 1e-15);
        assert_eq!(wf.acceleration(Vec2::new(u, 0.0), 2.0 * dx, t), Vec2::zeros());
        // Normal motion is not resisted.
        assert_eq!(wf.acceleration(Vec2::new(0.0, 1.0), 0.5 * dx, t), Vec2::zeros());
    }
}
