//! Open boundaries in the step loop: the inflow layer and the outflow
//! buffer together (see [`crate::inflow`] and [`crate::outflow`]).
//!
//! Within a step, buffer particles are moved with their prescribed
//! velocity and get their prescribed pressure after each stage; at the end
//! of a step particles change role when they cross a section. Particles are
//! created and removed only when neighbour lists are rebuilt (the solver
//! forces a rebuild when a new inflow column is due), so lists never point
//! at a particle that no longer exists.

use crate::eos::LinearEos;
use crate::inflow::Inflow;
use crate::math::{Real, Vec2};
use crate::outflow::{Outflow, StationField, TailgateState};
use crate::particles::{Kind, Particles};
use crate::state::OpenState;

/// Inflow and outflow of a scene and the state of the inflow layer.
#[derive(Debug, Clone)]
pub struct OpenBoundaries {
    /// Inflow layer, if any.
    pub inflow: Option<Inflow>,
    /// Outflow buffer, if any.
    pub outflow: Option<Outflow>,
    /// k and eps given to created inflow particles.
    pub inflow_turbulence: (Real, Real),
    /// x of the most upstream inflow column [m].
    last_column_x: Real,
    /// Next particle id.
    next_id: u32,
    /// Particles created so far.
    pub created: u64,
    /// Particles removed so far.
    pub removed: u64,
    /// State of the outflow's level control.
    pub tailgate: TailgateState,
    /// Scratch of the level measurement.
    scratch: Vec<(u32, Real)>,
}

impl OpenBoundaries {
    /// Set up for the initial particles (whose ids are `0..n_initial`),
    /// marking those inside a buffer with its kind. Without initial layer
    /// particles the layer fills itself from the section upstream.
    pub fn new(
        inflow: Option<Inflow>,
        outflow: Option<Outflow>,
        particles: &mut Particles,
        n_initial: usize,
        spacing: Real,
    ) -> Self {
        for i in 0..particles.n_real {
            let x = particles.pos[i].x;
            if inflow.is_some_and(|f| x < f.section_x) {
                particles.kind[i] = Kind::Inflow;
            } else if outflow.is_some_and(|f| x >= f.section_x) {
                particles.kind[i] = Kind::Outflow;
            }
        }
        let mut last_column_x = (0..particles.n_real)
            .filter(|&i| particles.kind[i] == Kind::Inflow)
            .map(|i| particles.pos[i].x)
            .fold(Real::INFINITY, Real::min);
        if let Some(f) = &inflow {
            if !last_column_x.is_finite() {
                last_column_x = f.section_x + 0.5 * f.column_spacing(spacing);
            }
        }
        Self {
            inflow,
            outflow,
            inflow_turbulence: (0.0, 0.0),
            last_column_x,
            next_id: n_initial as u32,
            created: 0,
            removed: 0,
            tailgate: TailgateState::default(),
            scratch: Vec::new(),
        }
    }

    /// Let the outflow's tailgate (if any) adjust the buffer head from the
    /// depth at its station at `time` [s].
    pub fn control_level(&mut self, p: &Particles, spacing: Real, time: Real, eos: &LinearEos, gravity: Vec2) {
        let Some(out) = self.outflow.as_mut() else { return };
        let Some(gate) = out.tailgate else { return };
        let n = p.n_real;
        let surface = gate.measure(&p.pos[..n], out.bed, spacing, &mut self.scratch);
        let depth = if gate.momentum {
            let field = StationField {
                pos: &p.pos[..n],
                vel: &p.vel[..n],
                p: &p.p[..n],
                mass: &p.mass[..n],
                rho: &p.rho[..n],
            };
            gate.measure_momentum(&field, eos, gravity.norm())
        } else {
            surface
        };
        gate.update(&mut self.tailgate, out, depth, surface, time);
    }

    /// The running state (for a checkpoint).
    pub fn state(&self) -> OpenState {
        OpenState {
            last_column_x: self.last_column_x,
            next_id: self.next_id,
            created: self.created,
            removed: self.removed,
            outflow_head: self.outflow.map(|o| (o.depth, o.velocity)),
            tailgate: self.tailgate,
        }
    }

    /// Carry on from a saved state.
    pub fn restore(&mut self, s: &OpenState) {
        self.last_column_x = s.last_column_x;
        self.next_id = s.next_id;
        self.created = s.created;
        self.removed = s.removed;
        if let (Some(out), Some((depth, velocity))) = (self.outflow.as_mut(), s.outflow_head) {
            out.depth = depth;
            out.velocity = velocity;
        }
        self.tailgate = s.tailgate;
    }

    /// The outflow buffer's current head [m] (None: no outflow).
    pub fn outflow_head(&self) -> Option<Real> {
        self.outflow.map(|o| o.depth)
    }

    /// True when the scene has neither buffer.
    pub fn is_empty(&self) -> bool {
        self.inflow.is_none() && self.outflow.is_none()
    }

    /// Set velocity, pressure and density of every buffer particle to the
    /// prescribed values, and its position to `pos0 + dt v` (all stages
    /// move buffer particles with their own prescribed velocity).
    pub fn prescribe(&self, p: &mut Particles, pos0: &[Vec2], dt: Real, eos: &LinearEos, gravity: Vec2) {
        for (i, &x0) in pos0.iter().enumerate().take(p.n_real) {
            let Some((v, pressure)) = self.prescribed(p.kind[i], p.pos[i].y, eos, gravity) else {
                continue;
            };
            p.vel[i] = v;
            p.pos[i] = x0 + dt * v;
            p.p[i] = pressure;
            p.rho[i] = eos.density(pressure);
        }
    }

    /// Restore the prescribed pressure (after a filter touched it).
    pub fn restore_pressure(&self, p: &mut Particles, eos: &LinearEos, gravity: Vec2) {
        for i in 0..p.n_real {
            if let Some((_, pressure)) = self.prescribed(p.kind[i], p.pos[i].y, eos, gravity) {
                p.p[i] = pressure;
                p.rho[i] = eos.density(pressure);
            }
        }
    }

    /// Velocity and pressure a particle of `kind` at elevation `y` is held
    /// at (None: fluid, which is free).
    fn prescribed(&self, kind: Kind, y: Real, eos: &LinearEos, gravity: Vec2) -> Option<(Vec2, Real)> {
        match kind {
            Kind::Fluid => None,
            Kind::Inflow => {
                let inflow = self.inflow.as_ref().expect("inflow particle without inflow");
                Some((inflow.velocity_vector(), inflow.pressure(y, eos, gravity)))
            }
            Kind::Outflow => {
                let out = self.outflow.as_ref().expect("outflow particle without outflow");
                Some((out.velocity_vector(), out.pressure(y, eos, gravity)))
            }
        }
    }

    /// End of a step of size `dt`: layer particles past the inflow section
    /// become fluid, fluid past the outflow section joins the buffer (with
    /// its frozen velocity and pressure).
    pub fn end_of_step(&mut self, p: &mut Particles, dt: Real, eos: &LinearEos, gravity: Vec2) {
        if let Some(inflow) = &self.inflow {
            self.last_column_x += dt * inflow.velocity;
        }
        for i in 0..p.n_real {
            match p.kind[i] {
                Kind::Inflow => {
                    if p.pos[i].x >= self.inflow.as_ref().unwrap().section_x {
                        p.kind[i] = Kind::Fluid;
                    }
                }
                Kind::Fluid => {
                    if let Some(out) = &self.outflow {
                        if p.pos[i].x >= out.section_x {
                            p.kind[i] = Kind::Outflow;
                            p.vel[i] = out.velocity_vector();
                            p.p[i] = out.pressure(p.pos[i].y, eos, gravity);
                            p.rho[i] = eos.density(p.p[i]);
                        }
                    }
                }
                Kind::Outflow => {}
            }
        }
    }

    /// Whether a new inflow column is due (the solver then rebuilds).
    pub fn column_due(&self, spacing: Real, h: Real) -> bool {
        self.inflow.as_ref().is_some_and(|inflow| {
            self.last_column_x - inflow.column_spacing(spacing) >= inflow.section_x - inflow.width(spacing, h)
        })
    }

    /// Remove particles that left the outflow buffer and create the due
    /// inflow columns. Images must already be dropped.
    pub fn exchange(&mut self, p: &mut Particles, spacing: Real, h: Real, eos: &LinearEos, gravity: Vec2) {
        if let Some(out) = self.outflow {
            let removed = p.retain_real(|p, i| !(p.kind[i] == Kind::Outflow && out.has_left(p.pos[i])));
            self.removed += removed as u64;
        }
        while self.column_due(spacing, h) {
            let inflow = self.inflow.unwrap();
            let x = self.last_column_x - inflow.column_spacing(spacing);
            for init in inflow.column(x, spacing, eos, gravity) {
                let pressure = inflow.pressure(init.pos.y, eos, gravity);
                p.push_real_kind(init, self.next_id, pressure, Kind::Inflow);
                let last = p.n_real - 1;
                (p.k[last], p.eps[last]) = self.inflow_turbulence;
                self.next_id += 1;
                self.created += 1;
            }
            self.last_column_x = x;
        }
    }
}
