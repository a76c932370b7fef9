//! Algebraic mixing-length eddy viscosity (paper Eq. 3).
//!
//! nu_T,i = c_mu l_i^2 |S_i| with |S| = sqrt(2 S:S) and
//! l_i = f_s,i min(kappa y_i, l_max), y_i the distance to the nearest wall.
//!
//! The paper's free-surface damping min(1, |sum_j V_j gradW_ij|^-3) is not
//! dimensionless as printed. We write it as f_s = min(1, (gamma_0 / gamma)^3)
//! with gamma = h |sum_j V_j gradW_ij|, the kernel-gradient of the constant
//! one in units of 1/h: about 0 inside the fluid, about 0.5-1 at a free
//! surface. The printed form in SI units equals gamma_0 = h / (1 m), i.e.
//! 0.015 at the paper's h, which damps at the slightest particle disorder;
//! the default gamma_0 = 0.1 leaves the interior (gamma below 0.05 on a
//! disordered set) undamped and cuts l by a factor 100-1000 in the surface
//! rows.
//!
//! The coefficient: Prandtl's mixing length has c_mu = 1, which in the log
//! layer (l = kappa y, du/dy = u_* / (kappa y)) gives the log law's eddy
//! viscosity nu_T = kappa u_* y and the wall's shear stress u_*^2. The paper
//! prints c_mu = 0.09 (k-epsilon's constant) in Eq. 3, which carries a ninth
//! of that stress; on the held classical jump it left the wall jet
//! undecayed 1 m past the toe (momentum coefficient 1.14 at 0.0135 m, the
//! depth 2.9 % under Belanger; 1.008 and 0.7 % with c_mu = 1), so
//! [`MixingLength::prandtl`] is the default and [`MixingLength::paper`]
//! the printed form (cases/README.md, "Session 13").

use crate::math::Real;

/// Parameters of the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixingLength {
    /// c_mu [-] (Prandtl: 1; the paper prints 0.09).
    pub c_mu: Real,
    /// von Karman constant kappa [-] (0.41).
    pub kappa: Real,
    /// Cut-off length l_max [m] (paper T1a: 0.5 times the downstream depth).
    pub l_max: Real,
    /// Damping threshold gamma_0 [-] of the free-surface factor.
    pub surface_threshold: Real,
    /// Growth beta [-] of the mixing length of a shear layer that separates
    /// at a convex edge (`GhostWalls::shear_layer_length`: l capped by
    /// beta x the distance past the edge on the layer's axis); 0: off, the
    /// wall distance alone (paper Eq. 3).
    pub shear_layer: Real,
}

impl MixingLength {
    /// Prandtl's mixing length (c_mu = 1) with a given cut-off.
    pub fn prandtl(l_max: Real) -> Self {
        Self {
            c_mu: 1.0,
            kappa: 0.41,
            l_max,
            surface_threshold: 0.1,
            shear_layer: 0.0,
        }
    }

    /// The constants as the paper prints them (c_mu = 0.09) with a given cut-off.
    pub fn paper(l_max: Real) -> Self {
        Self {
            c_mu: 0.09,
            ..Self::prandtl(l_max)
        }
    }

    /// Free-surface damping factor for gamma = h |sum_j V_j gradW_ij| [-].
    pub fn surface_damping(&self, gamma: Real) -> Real {
        if gamma <= self.surface_threshold {
            1.0
        } else {
            (self.surface_threshold / gamma).powi(3)
        }
    }

    /// Mixing length [m] at wall distance `wall_distance` [m], at most
    /// `cap` [m] (a shear layer's length; infinite: none).
    pub fn length(&self, wall_distance: Real, cap: Real, gamma: Real) -> Real {
        self.surface_damping(gamma) * (self.kappa * wall_distance).min(self.l_max).min(cap)
    }

    /// Eddy viscosity nu_T [m^2/s].
    pub fn eddy_viscosity(&self, wall_distance: Real, cap: Real, gamma: Real, strain_magnitude: Real) -> Real {
        let l = self.length(wall_distance, cap, gamma);
        self.c_mu * l * l * strain_magnitude
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_layer_and_cut_off() {
        let m = MixingLength::paper(0.08);
        // Interior (gamma 0): l = kappa y below the cut-off.
        assert!((m.length(0.05, Real::INFINITY, 0.0) - 0.41 * 0.05).abs() < 1e-15);
        assert!((m.length(1.0, Real::INFINITY, 0.0) - 0.08).abs() < 1e-15);
        // nu_T = c_mu (kappa y)^2 |S|.
        let nu = m.eddy_viscosity(0.05, Real::INFINITY, 0.0, 10.0);
        assert!((nu - 0.09 * (0.41f64 * 0.05).powi(2) * 10.0).abs() < 1e-15);
        // A shear layer's cap below kappa y wins.
        assert!((m.length(0.05, 0.004, 0.0) - 0.004).abs() < 1e-15);
        // The free-surface row (gamma ~ 0.6) is damped by more than 100.
        assert!(m.surface_damping(0.6) < 1e-2);
    }

    #[test]
    fn prandtl_coefficient_gives_the_log_law_stress() {
        // Log layer: du/dy = u_* / (kappa y); the eddy viscosity must be
        // kappa u_* y and carry the wall's stress u_*^2 at every height below
        // the cut-off. The printed c_mu = 0.09 carries 9 % of it.
        let (prandtl, paper) = (MixingLength::prandtl(1.0), MixingLength::paper(1.0));
        let u_star = 0.05;
        for y in [0.001, 0.01, 0.1] {
            let shear = u_star / (0.41 * y);
            let nu = prandtl.eddy_viscosity(y, Real::INFINITY, 0.0, shear);
            assert!((nu - 0.41 * u_star * y).abs() < 1e-12 * nu, "y = {y}: nu_T {nu}");
            assert!((nu * shear - u_star * u_star).abs() < 1e-12);
            assert!(
                (paper.eddy_viscosity(y, Real::INFINITY, 0.0, shear) * shear / (u_star * u_star) - 0.09).abs() < 1e-12
            );
        }
    }
}
