//! Linear (Tait, gamma = 1) equation of state of the weakly compressible fluid
//! (paper Eq. 1): p - p0 = c0^2 (rho - rho0).

use crate::math::Real;

/// Linear equation of state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearEos {
    /// Reference density rho0 [kg/m^3].
    pub rho0: Real,
    /// Numerical speed of sound c0 [m/s].
    pub c0: Real,
    /// Background pressure p0 [Pa] (pressure at rho = rho0).
    pub p0: Real,
}

impl LinearEos {
    /// Pressure [Pa] at density `rho` [kg/m^3].
    #[inline]
    pub fn pressure(&self, rho: Real) -> Real {
        self.p0 + self.c0 * self.c0 * (rho - self.rho0)
    }

    /// Density [kg/m^3] at pressure `p` [Pa].
    #[inline]
    pub fn density(&self, p: Real) -> Real {
        self.rho0 + (p - self.p0) / (self.c0 * self.c0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_and_density_are_inverse() {
        let eos = LinearEos {
            rho0: 1000.0,
            c0: 30.0,
            p0: 0.0,
        };
        assert_eq!(eos.pressure(1000.0), 0.0);
        // 1 % compression at c0 = 30 m/s is 9 kPa.
        assert!((eos.pressure(1010.0) - 9000.0).abs() < 1e-9);
        assert!((eos.density(eos.pressure(1003.7)) - 1003.7).abs() < 1e-9);
    }
}
