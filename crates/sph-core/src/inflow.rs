//! Supercritical inflow layer (paper Sec. 3, after Federico et al. 2012).
//!
//! A layer of particles on a regular grid upstream of the inflow section
//! moves at the constant velocity V1 and carries the hydrostatic pressure
//! of the head y1. Particles that cross the section become ordinary fluid;
//! a new column enters at the upstream end of the layer each time the last
//! one has moved a column spacing, so the grid stays regular and the
//! discharge is exactly q = V1 y1.
//!
//! The layer has `rows` = round(y1 / Sigma) rows spaced dy = y1 / rows, so
//! that its depth is y1 exactly, and columns spaced Sigma^2 / dy, so that
//! every particle carries the same area Sigma^2 as the rest of the fluid.
//! Its width is 2h plus one column spacing: the fluid just downstream of
//! the section always sees a full kernel support of layer particles, even
//! just before a new column is due.

use crate::eos::LinearEos;
use crate::math::{Real, Vec2};
use crate::particles::ParticleInit;

/// The inflow layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inflow {
    /// Inflow section [m]: layer particles downstream of it become fluid.
    pub section_x: Real,
    /// Bed elevation under the layer [m].
    pub bed: Real,
    /// Inflow depth y1 [m].
    pub depth: Real,
    /// Inflow velocity V1 [m/s] (positive: towards +x).
    pub velocity: Real,
}

impl Inflow {
    /// Number of particle rows over the depth.
    pub fn rows(&self, spacing: Real) -> usize {
        ((self.depth / spacing).round() as usize).max(1)
    }

    /// Vertical spacing dy of the rows [m].
    pub fn row_spacing(&self, spacing: Real) -> Real {
        self.depth / self.rows(spacing) as Real
    }

    /// Horizontal spacing of the columns [m], Sigma^2 / dy.
    pub fn column_spacing(&self, spacing: Real) -> Real {
        spacing * spacing / self.row_spacing(spacing)
    }

    /// Width of the layer upstream of the section [m].
    pub fn width(&self, spacing: Real, h: Real) -> Real {
        2.0 * h + self.column_spacing(spacing)
    }

    /// Time between two new columns [s].
    pub fn column_interval(&self, spacing: Real) -> Real {
        self.column_spacing(spacing) / self.velocity
    }

    /// Hydrostatic pressure of the head y1 at elevation `y` [Pa].
    pub fn pressure(&self, y: Real, eos: &LinearEos, gravity: Vec2) -> Real {
        eos.p0 + eos.rho0 * gravity.y.abs() * (self.bed + self.depth - y).max(0.0)
    }

    /// The prescribed velocity [m/s].
    pub fn velocity_vector(&self) -> Vec2 {
        Vec2::new(self.velocity, 0.0)
    }

    /// One column of layer particles at `x`.
    pub fn column(&self, x: Real, spacing: Real, eos: &LinearEos, gravity: Vec2) -> Vec<ParticleInit> {
        let dy = self.row_spacing(spacing);
        (0..self.rows(spacing))
            .map(|j| {
                let y = self.bed + (j as Real + 0.5) * dy;
                let rho = eos.density(self.pressure(y, eos, gravity));
                ParticleInit {
                    pos: Vec2::new(x, y),
                    vel: self.velocity_vector(),
                    rho,
                    mass: rho * spacing * spacing,
                }
            })
            .collect()
    }

    /// x of the columns of the initial layer, from the section upstream.
    pub fn initial_columns(&self, spacing: Real, h: Real) -> Vec<Real> {
        let dxc = self.column_spacing(spacing);
        let start = self.section_x - self.width(spacing, h);
        let mut xs = Vec::new();
        let mut x = self.section_x - 0.5 * dxc;
        while x >= start - 1e-12 {
            xs.push(x);
            x -= dxc;
        }
        xs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_t1() -> Inflow {
        Inflow {
            section_x: 0.0,
            bed: 0.032,
            depth: 0.035,
            velocity: 1.93,
        }
    }

    #[test]
    fn layer_carries_the_inflow_discharge_with_uniform_particle_area() {
        let inflow = paper_t1();
        let dx = 0.01;
        let dy = inflow.row_spacing(dx);
        assert_eq!(inflow.rows(dx), 4);
        assert!((dy * 4.0 - 0.035).abs() < 1e-15);
        // Area per particle equals Sigma^2.
        assert!((dy * inflow.column_spacing(dx) - dx * dx).abs() < 1e-15);
        // Discharge: rows * area / (column interval) / 1 = V1 y1.
        let q = inflow.rows(dx) as Real * dy * inflow.column_spacing(dx) / inflow.column_interval(dx);
        assert!((q - 1.93 * 0.035).abs() < 1e-12);
    }

    #[test]
    fn layer_is_wider_than_the_kernel_support() {
        let inflow = paper_t1();
        let (dx, h) = (0.01, 0.015);
        let cols = inflow.initial_columns(dx, h);
        let dxc = inflow.column_spacing(dx);
        let upstream = cols.last().copied().unwrap();
        // The last column minus the spacing lies before the start, so the
        // layer reaches 2h upstream of the section until the next column is due.
        assert!(inflow.section_x - (upstream - 0.5 * dxc) >= 2.0 * h);
        assert!(upstream - dxc < inflow.section_x - inflow.width(dx, h));
    }

    #[test]
    fn hydrostatic_pressure_of_the_head() {
        let inflow = paper_t1();
        let eos = LinearEos {
            rho0: 1000.0,
            c0: 30.0,
            p0: 0.0,
        };
        let g = Vec2::new(0.0, -9.81);
        assert!((inflow.pressure(0.032, &eos, g) - 1000.0 * 9.81 * 0.035).abs() < 1e-9);
        assert_eq!(inflow.pressure(0.2, &eos, g), 0.0);
    }
}
