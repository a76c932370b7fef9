//! Standard k-epsilon model (Launder & Spalding 1974; paper Eq. 4).
//!
//! nu_T = c_mu k^2 / eps, and for each particle
//!   Dk/Dt   = P_k + D_k - eps,
//!   Deps/Dt = C_eps1 (eps/k) P_k + D_eps - C_eps2 (eps/k) <eps>,
//! with the production P_k = nu_T |S|^2 (|S|^2 = 2 S:S), the Shepard average
//! <eps> = sum_j V_j eps_j W^_ij of the paper's sink, and the diffusion
//!   D_phi = (1/sigma_phi) sum_j m_j 2 (nu_T,i + nu_T,j)/(rho_i + rho_j)
//!           (phi_i - phi_j) F_ij r_ij^2 / (r_ij^2 + eta^2),
//! where gradW_ij = F_ij r_ij. This is the paper's pair form written with
//! the factor that makes it the Laplacian (the same as the laminar viscous
//! term, checked by the Poiseuille rung); the extraction loses the sign
//! inside the sum and the factor 2. The plain, symmetric kernel gradient is
//! used so that diffusion conserves k and eps exactly; eta is the viscous
//! term's (`momentum::VISCOUS_ETA_SQ`).
//!
//! The step loop sums D_k, D_eps and <eps> in the fused pair pass
//! (`rates`) and turns them into rates with [`KEpsilon::rates`];
//! [`k_epsilon_rates`] here is the stand-alone loop, kept as the reference
//! the fused pass is tested against.
//!
//! Positivity: the sinks are integrated implicitly,
//!   k^{n+1} = (k^n + dt (P_k + D_k)) / (1 + dt eps/k),
//! and both fields are floored at small positive values.

#[cfg(test)]
use rayon::prelude::*;

#[cfg(test)]
use crate::kernel::WendlandC2;
use crate::math::Real;
#[cfg(test)]
use crate::math::Vec2;
#[cfg(test)]
use crate::neighbours::NeighbourList;
use crate::rates::KEpsSums;

/// Constants of the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KEpsilon {
    /// c_mu [-].
    pub c_mu: Real,
    /// sigma_k [-].
    pub sigma_k: Real,
    /// sigma_eps [-].
    pub sigma_eps: Real,
    /// C_eps1 [-].
    pub c_eps1: Real,
    /// C_eps2 [-].
    pub c_eps2: Real,
    /// Floor of k [m^2/s^2].
    pub k_min: Real,
    /// Floor of eps [m^2/s^3].
    pub eps_min: Real,
}

impl Default for KEpsilon {
    fn default() -> Self {
        Self {
            c_mu: 0.09,
            sigma_k: 1.0,
            sigma_eps: 1.3,
            c_eps1: 1.44,
            c_eps2: 1.92,
            k_min: 1e-10,
            eps_min: 1e-12,
        }
    }
}

impl KEpsilon {
    /// Eddy viscosity [m^2/s].
    pub fn eddy_viscosity(&self, k: Real, eps: Real) -> Real {
        self.c_mu * k * k / eps
    }

    /// k and eps of a stream of speed `speed` [m/s] with turbulence
    /// intensity `intensity` [-] and mixing length `length` [m]:
    /// k = 3/2 (I U)^2, eps = c_mu^(3/4) k^(3/2) / l.
    pub fn stream_values(&self, speed: Real, intensity: Real, length: Real) -> (Real, Real) {
        let k = (1.5 * (intensity * speed).powi(2)).max(self.k_min);
        let eps = (self.c_mu.powf(0.75) * k.powf(1.5) / length).max(self.eps_min);
        (k, eps)
    }

    /// The rates of one particle from its k, eps, nu_T, strain |S|^2 and
    /// neighbour sums.
    pub fn rates(&self, k: Real, eps: Real, nu_t: Real, strain_sq: Real, sums: &KEpsSums) -> KEpsRates {
        let production = nu_t * strain_sq;
        KEpsRates {
            k_source: production + sums.diffusion_k / self.sigma_k,
            k_sink: eps / k,
            eps_source: self.c_eps1 * eps / k * production + sums.diffusion_eps / self.sigma_eps,
            eps_sink: self.c_eps2 * sums.eps_average / k,
        }
    }

    /// One implicit-sink update of (k, eps) over `dt` from (k0, eps0).
    pub fn advance(&self, k0: Real, eps0: Real, rates: &KEpsRates, dt: Real) -> (Real, Real) {
        let k = ((k0 + dt * rates.k_source) / (1.0 + dt * rates.k_sink)).max(self.k_min);
        let eps = ((eps0 + dt * rates.eps_source) / (1.0 + dt * rates.eps_sink)).max(self.eps_min);
        (k, eps)
    }
}

/// Rates of one particle, split for the implicit sink.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KEpsRates {
    /// P_k + D_k [m^2/s^3].
    pub k_source: Real,
    /// eps / k [1/s].
    pub k_sink: Real,
    /// C_eps1 (eps/k) P_k + D_eps [m^2/s^4].
    pub eps_source: Real,
    /// C_eps2 <eps> / k [1/s].
    pub eps_sink: Real,
}

/// Inputs of the stand-alone k-epsilon pass (images included in every slice).
#[cfg(test)]
pub struct KEpsInput<'a> {
    /// Positions [m].
    pub pos: &'a [Vec2],
    /// Densities [kg/m^3].
    pub rho: &'a [Real],
    /// Masses [kg/m].
    pub mass: &'a [Real],
    /// Eddy viscosities [m^2/s].
    pub nu_t: &'a [Real],
    /// k [m^2/s^2].
    pub k: &'a [Real],
    /// eps [m^2/s^3].
    pub eps: &'a [Real],
    /// |S|^2 = 2 S:S of the real particles [1/s^2].
    pub strain_sq: &'a [Real],
    /// Neighbour lists.
    pub nl: &'a NeighbourList,
    /// Kernel.
    pub kernel: &'a WendlandC2,
}

/// Rates of every real particle into `out`.
#[cfg(test)]
pub fn k_epsilon_rates(model: &KEpsilon, input: &KEpsInput, out: &mut [KEpsRates]) {
    let kern = input.kernel;
    let eta_sq = crate::momentum::VISCOUS_ETA_SQ * kern.h() * kern.h();
    let w0 = kern.value(0.0);
    out.par_iter_mut().enumerate().for_each(|(i, o)| {
        let xi = input.pos[i];
        let (ki, ei, nui, rhoi) = (input.k[i], input.eps[i], input.nu_t[i], input.rho[i]);
        let vol_i = input.mass[i] / rhoi;
        let (mut dk, mut de) = (0.0, 0.0);
        let (mut eps_sum, mut weight) = (vol_i * w0 * ei, vol_i * w0);
        for &j in input.nl.of(i) {
            let j = j as usize;
            let r = xi - input.pos[j];
            let r_sq = r.norm_squared();
            if r_sq >= kern.support_sq() {
                continue;
            }
            let (w, f) = kern.value_and_gradient_factor(r_sq);
            let c = input.mass[j] * 2.0 * (nui + input.nu_t[j]) / (rhoi + input.rho[j]) * f * r_sq / (r_sq + eta_sq);
            dk += c * (ki - input.k[j]);
            de += c * (ei - input.eps[j]);
            let vol_j = input.mass[j] / input.rho[j];
            eps_sum += vol_j * w * input.eps[j];
            weight += vol_j * w;
        }
        let sums = KEpsSums {
            diffusion_k: dk,
            diffusion_eps: de,
            eps_average: eps_sum / weight,
        };
        *o = model.rates(ki, ei, nui, input.strain_sq[i], &sums);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inflow_turbulence_of_the_paper() {
        let m = KEpsilon::default();
        // T1: V1 = 1.93 m/s, 10 % intensity, l = 0.5 y1 = 0.0175 m.
        let (k, eps) = m.stream_values(1.93, 0.1, 0.0175);
        assert!((k - 1.5 * 0.193f64.powi(2)).abs() < 1e-12);
        assert!((eps - 0.09f64.powf(0.75) * k.powf(1.5) / 0.0175).abs() < 1e-12);
        // nu_T = c_mu k^2/eps = c_mu^(1/4) sqrt(k) l.
        let nu = m.eddy_viscosity(k, eps);
        assert!((nu - 0.09f64.powf(0.25) * k.sqrt() * 0.0175).abs() < 1e-12);
    }

    #[test]
    fn decay_without_production_stays_positive_and_follows_the_analytic_law() {
        // Homogeneous decay: dk/dt = -eps, deps/dt = -C2 eps^2/k, whose
        // solution is k = k0 (1 + t/tau)^(-n), n = 1/(C2 - 1), tau = n k0/eps0.
        let m = KEpsilon::default();
        let (k0, e0) = (1e-2, 1e-2);
        let (mut k, mut e) = (k0, e0);
        let dt = 1e-4;
        let steps = 20_000;
        for _ in 0..steps {
            let r = KEpsRates {
                k_source: 0.0,
                k_sink: e / k,
                eps_source: 0.0,
                eps_sink: m.c_eps2 * e / k,
            };
            (k, e) = m.advance(k, e, &r, dt);
            assert!(k > 0.0 && e > 0.0);
        }
        let n = 1.0 / (m.c_eps2 - 1.0);
        let tau = n * k0 / e0;
        let t = dt * steps as Real;
        let exact = k0 * (1.0 + t / tau).powf(-n);
        assert!((k / exact - 1.0).abs() < 0.01, "k {k} vs {exact}");
    }

    #[test]
    fn a_huge_time_step_cannot_make_k_negative() {
        let m = KEpsilon::default();
        let r = KEpsRates {
            k_source: -1.0,
            k_sink: 100.0,
            eps_source: -5.0,
            eps_sink: 100.0,
        };
        let (k, e) = m.advance(1e-3, 1e-3, &r, 1.0);
        assert!(k >= m.k_min && e >= m.eps_min);
    }
}
