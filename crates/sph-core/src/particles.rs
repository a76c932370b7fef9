//! Particle storage as structure-of-arrays.
//!
//! Indices `0..n_real` are real particles (fluid, owned by the integrator);
//! indices `n_real..len()` are images (wall ghosts and periodic copies) whose
//! state is copied from a real source particle through an [`ImageMap`].
//!
//! [`ImageMap`]: crate::images::ImageMap

use crate::math::{Real, Vec2};

/// One particle, as the scene builder hands it to the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleInit {
    /// Position [m].
    pub pos: Vec2,
    /// Velocity [m/s].
    pub vel: Vec2,
    /// Density [kg/m^3].
    pub rho: Real,
    /// Mass per unit width [kg/m].
    pub mass: Real,
}

/// What drives a real particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(u8)]
pub enum Kind {
    /// Ordinary fluid, moved by the integrator.
    #[default]
    Fluid,
    /// In the inflow layer: velocity and head prescribed.
    Inflow,
    /// In the outflow buffer: velocity and head frozen.
    Outflow,
}

/// Structure-of-arrays particle state. Every Vec has length `len()`,
/// except `kind`, which covers the real particles only.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Position [m].
    pub pos: Vec<Vec2>,
    /// Velocity [m/s].
    pub vel: Vec<Vec2>,
    /// Velocity seen by the viscous term [m/s]: equal to `vel` for real
    /// particles, the no-slip ghost velocity for wall images.
    pub vel_visc: Vec<Vec2>,
    /// Density [kg/m^3].
    pub rho: Vec<Real>,
    /// Pressure [Pa].
    pub p: Vec<Real>,
    /// Mass per unit width [kg/m].
    pub mass: Vec<Real>,
    /// Stable identifier of a real particle; an image carries its source's id.
    pub id: Vec<u32>,
    /// Eddy viscosity nu_T [m^2/s] (zero without a turbulence model).
    pub nu_t: Vec<Real>,
    /// Turbulent kinetic energy k [m^2/s^2] (k-epsilon only, else zero).
    pub k: Vec<Real>,
    /// Dissipation rate epsilon [m^2/s^3] (k-epsilon only, else zero).
    pub eps: Vec<Real>,
    /// Role of each real particle (length `n_real`).
    pub kind: Vec<Kind>,
    /// Number of real particles (the leading block).
    pub n_real: usize,
}

impl Particles {
    /// Total count, images included.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there is no particle at all.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Number of images (ghosts and periodic copies).
    pub fn n_images(&self) -> usize {
        self.len() - self.n_real
    }

    /// Append a real particle; only valid while there are no images.
    pub fn push_real(&mut self, init: ParticleInit, id: u32, p: Real) {
        self.push_real_kind(init, id, p, Kind::Fluid);
    }

    /// Append a real particle of a given kind; only valid while there are no images.
    pub fn push_real_kind(&mut self, init: ParticleInit, id: u32, p: Real, kind: Kind) {
        debug_assert_eq!(self.n_real, self.len(), "images must be dropped first");
        self.nu_t.push(0.0);
        self.k.push(0.0);
        self.eps.push(0.0);
        self.kind.push(kind);
        self.pos.push(init.pos);
        self.vel.push(init.vel);
        self.vel_visc.push(init.vel);
        self.rho.push(init.rho);
        self.p.push(p);
        self.mass.push(init.mass);
        self.id.push(id);
        self.n_real += 1;
    }

    /// Drop all images, keeping the real particles.
    pub fn truncate_images(&mut self) {
        let n = self.n_real;
        self.pos.truncate(n);
        self.vel.truncate(n);
        self.vel_visc.truncate(n);
        self.rho.truncate(n);
        self.p.truncate(n);
        self.mass.truncate(n);
        self.id.truncate(n);
        self.nu_t.truncate(n);
        self.k.truncate(n);
        self.eps.truncate(n);
    }

    /// A copy of the real particles alone.
    pub fn real_only(&self) -> Particles {
        let n = self.n_real;
        Particles {
            pos: self.pos[..n].to_vec(),
            vel: self.vel[..n].to_vec(),
            vel_visc: self.vel_visc[..n].to_vec(),
            rho: self.rho[..n].to_vec(),
            p: self.p[..n].to_vec(),
            mass: self.mass[..n].to_vec(),
            id: self.id[..n].to_vec(),
            nu_t: self.nu_t[..n].to_vec(),
            k: self.k[..n].to_vec(),
            eps: self.eps[..n].to_vec(),
            kind: self.kind[..n].to_vec(),
            n_real: n,
        }
    }

    /// Keep only the real particles for which `keep` is true (images must
    /// be dropped first). Returns how many were removed.
    pub fn retain_real(&mut self, keep: impl Fn(&Particles, usize) -> bool) -> usize {
        debug_assert_eq!(self.n_real, self.len(), "images must be dropped first");
        let mut w = 0;
        for r in 0..self.n_real {
            if !keep(self, r) {
                continue;
            }
            if w != r {
                self.pos[w] = self.pos[r];
                self.vel[w] = self.vel[r];
                self.vel_visc[w] = self.vel_visc[r];
                self.rho[w] = self.rho[r];
                self.p[w] = self.p[r];
                self.mass[w] = self.mass[r];
                self.id[w] = self.id[r];
                self.nu_t[w] = self.nu_t[r];
                self.k[w] = self.k[r];
                self.eps[w] = self.eps[r];
                self.kind[w] = self.kind[r];
            }
            w += 1;
        }
        let removed = self.n_real - w;
        self.n_real = w;
        self.truncate_images();
        self.kind.truncate(w);
        removed
    }

    /// Grow the arrays by `count` image slots (values filled later).
    pub fn push_image_slots(&mut self, count: usize) {
        let n = self.len() + count;
        self.pos.resize(n, Vec2::zeros());
        self.vel.resize(n, Vec2::zeros());
        self.vel_visc.resize(n, Vec2::zeros());
        self.rho.resize(n, 0.0);
        self.p.resize(n, 0.0);
        self.mass.resize(n, 0.0);
        self.id.resize(n, u32::MAX);
        self.nu_t.resize(n, 0.0);
        self.k.resize(n, 0.0);
        self.eps.resize(n, 0.0);
    }

    /// Reorder the real particles by `order` (new index k takes old index
    /// `order[k]`), using `scratch` buffers to avoid allocation.
    pub fn permute_real(&mut self, order: &[u32], scratch: &mut PermuteScratch) {
        debug_assert_eq!(order.len(), self.n_real);
        permute(&mut self.pos, order, &mut scratch.vec2);
        permute(&mut self.vel, order, &mut scratch.vec2);
        permute(&mut self.rho, order, &mut scratch.real);
        permute(&mut self.p, order, &mut scratch.real);
        permute(&mut self.mass, order, &mut scratch.real);
        permute(&mut self.id, order, &mut scratch.index);
        permute(&mut self.nu_t, order, &mut scratch.real);
        permute(&mut self.k, order, &mut scratch.real);
        permute(&mut self.eps, order, &mut scratch.real);
        permute(&mut self.kind, order, &mut scratch.kind);
    }
}

/// Reusable buffers for [`Particles::permute_real`].
#[derive(Debug, Clone, Default)]
pub struct PermuteScratch {
    /// Scratch for vector fields.
    pub vec2: Vec<Vec2>,
    /// Scratch for scalar fields.
    pub real: Vec<Real>,
    /// Scratch for index fields.
    pub index: Vec<u32>,
    /// Scratch for particle kinds.
    pub kind: Vec<Kind>,
}

/// Apply `order` to the first `order.len()` entries of `data`.
pub fn permute<T: Copy>(data: &mut [T], order: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(order.iter().map(|&k| data[k as usize]));
    data[..order.len()].copy_from_slice(scratch);
}
