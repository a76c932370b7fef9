//! Explicit time-step limits: acoustic CFL, viscous diffusion and body force
//! (Monaghan 1992; Morris et al. 1997).

use crate::math::Real;

/// Coefficients of the three time-step limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepControl {
    /// Acoustic CFL number: dt <= cfl h / (c0 + |v|max).
    pub cfl: Real,
    /// Viscous number: dt <= viscous h^2 / nu.
    pub viscous: Real,
    /// Force number: dt <= force sqrt(h / |a|max).
    pub force: Real,
    /// Hard upper bound [s].
    pub max: Real,
}

impl Default for TimeStepControl {
    fn default() -> Self {
        Self {
            cfl: 0.25,
            viscous: 0.125,
            force: 0.25,
            max: Real::INFINITY,
        }
    }
}

impl TimeStepControl {
    /// Largest stable step [s] for the given state.
    pub fn stable_dt(&self, h: Real, c0: Real, nu: Real, max_speed: Real, max_acc: Real) -> Real {
        let mut dt = self.cfl * h / (c0 + max_speed);
        if nu > 0.0 {
            dt = dt.min(self.viscous * h * h / nu);
        }
        if max_acc > 0.0 {
            dt = dt.min(self.force * (h / max_acc).sqrt());
        }
        dt.min(self.max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tightest_limit_wins() {
        let c = TimeStepControl::default();
        // Paper case: h = 0.015 m, c0 = 30 m/s -> acoustic limit 1.25e-4 s.
        let dt = c.stable_dt(0.015, 30.0, 1e-6, 0.0, 9.81);
        assert!((dt - 0.25 * 0.015 / 30.0).abs() < 1e-15);
        // Morris Poiseuille: viscous limit dominates.
        let dt = c.stable_dt(1e-4, 1.25e-3, 1e-6, 0.0, 0.0);
        assert!((dt - 0.125 * 1e-8 / 1e-6).abs() < 1e-15);
    }
}
