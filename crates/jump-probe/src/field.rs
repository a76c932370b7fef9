//! One frame of particles and SPH interpolation on it.
//!
//! A [`Frame`] holds the particles of one output time as structure of
//! arrays. A [`Field`] puts a uniform cell grid (cell size at least the
//! kernel support `2h`, column-major so that the particles of a vertical
//! strip of cells are contiguous) over a frame and answers:
//! - the colour function `C(x) = sum_j V W(x - x_j)` with the nominal
//!   particle volume `V = spacing^2` (about 1 inside the fluid, 1/2 on a
//!   free surface, 0 outside);
//! - Shepard-normalised interpolation
//!   `f(x) = sum_j f_j W_j / rho_j / sum_j W_j / rho_j` (the particle volume
//!   `m / rho_j` with a common mass, which cancels). Where the colour is
//!   below [`SHEPARD_MIN_COLOUR`] the point is taken as dry and no value is
//!   returned.

use crate::geometry::GRAVITY;
use crate::kernel::Wendland2D;

/// Below this colour-function value a point counts as outside the fluid and
/// [`Field::shepard`] returns `None` (a single particle reaches about 0.25).
pub const SHEPARD_MIN_COLOUR: f64 = 0.1;

/// One particle's fields.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Particle {
    pub x: f64,
    pub y: f64,
    pub u: f64,
    pub v: f64,
    pub p: f64,
    pub rho: f64,
    pub vort: f64,
}

/// The fluid particles of one frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    /// Simulated time \[s\].
    pub t: f64,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub p: Vec<f64>,
    pub rho: Vec<f64>,
    pub vort: Vec<f64>,
}

impl Frame {
    /// An empty frame at time `t`.
    pub fn new(t: f64) -> Self {
        Self { t, ..Self::default() }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when the frame holds no particle.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Removes all particles, keeping the allocations.
    pub fn clear(&mut self) {
        for v in [
            &mut self.x,
            &mut self.y,
            &mut self.u,
            &mut self.v,
            &mut self.p,
            &mut self.rho,
            &mut self.vort,
        ] {
            v.clear();
        }
    }

    /// Appends a particle.
    pub fn push(&mut self, q: Particle) {
        self.x.push(q.x);
        self.y.push(q.y);
        self.u.push(q.u);
        self.v.push(q.v);
        self.p.push(q.p);
        self.rho.push(q.rho);
        self.vort.push(q.vort);
    }

    /// Particle `j`'s pressure carried hydrostatically to the height `y`,
    /// `p_j + rho_j g (y_j - y)` \[Pa\]: interpolated, exact for a
    /// hydrostatic field whatever part of the kernel the walls cut off.
    pub fn pressure_carried_to(&self, j: usize, y: f64) -> f64 {
        self.p[j] + self.rho[j] * GRAVITY * (self.y[j] - y)
    }

    /// The particle at index `j`.
    pub fn particle(&self, j: usize) -> Particle {
        Particle {
            x: self.x[j],
            y: self.y[j],
            u: self.u[j],
            v: self.v[j],
            p: self.p[j],
            rho: self.rho[j],
            vort: self.vort[j],
        }
    }
}

/// Largest number of grid cells along one axis, and in total; a frame with a
/// stray particle far away gets coarser cells instead of a huge grid.
const MAX_CELLS_PER_AXIS: f64 = 1.0e6;
const MAX_CELLS: f64 = 1.0e6;

/// A frame with a neighbour grid and the kernel, ready for interpolation.
#[derive(Debug)]
pub struct Field<'a> {
    frame: &'a Frame,
    kernel: Wendland2D,
    volume: f64,
    cell: f64,
    x0: f64,
    y0: f64,
    nx: usize,
    ny: usize,
    /// `start[c]..start[c + 1]` indexes `order` for cell `c = cx * ny + cy`.
    start: Vec<usize>,
    order: Vec<usize>,
}

impl<'a> Field<'a> {
    /// Grid over `frame` for smoothing length `h` and particle spacing `spacing`.
    pub fn new(frame: &'a Frame, h: f64, spacing: f64) -> Self {
        let kernel = Wendland2D::new(h);
        let n = frame.len();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for j in 0..n {
            x0 = x0.min(frame.x[j]);
            x1 = x1.max(frame.x[j]);
            y0 = y0.min(frame.y[j]);
            y1 = y1.max(frame.y[j]);
        }
        if n == 0 {
            (x0, x1, y0, y1) = (0.0, 0.0, 0.0, 0.0);
        }
        let (wx, wy) = (x1 - x0, y1 - y0);
        let cell = kernel
            .support()
            .max((wx * wy / MAX_CELLS).sqrt())
            .max(wx.max(wy) / MAX_CELLS_PER_AXIS);
        let nx = (wx / cell).floor() as usize + 1;
        let ny = (wy / cell).floor() as usize + 1;
        let cell_of = |j: usize| {
            let cx = (((frame.x[j] - x0) / cell) as usize).min(nx - 1);
            let cy = (((frame.y[j] - y0) / cell) as usize).min(ny - 1);
            cx * ny + cy
        };
        // Counting sort of the particles by cell.
        let mut start = vec![0usize; nx * ny + 1];
        for j in 0..n {
            start[cell_of(j) + 1] += 1;
        }
        for c in 0..nx * ny {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0usize; n];
        for j in 0..n {
            let c = cell_of(j);
            order[fill[c]] = j;
            fill[c] += 1;
        }
        Self {
            frame,
            kernel,
            volume: spacing * spacing,
            cell,
            x0,
            y0,
            nx,
            ny,
            start,
            order,
        }
    }

    /// The frame this field interpolates.
    pub fn frame(&self) -> &'a Frame {
        self.frame
    }

    /// The kernel.
    pub fn kernel(&self) -> Wendland2D {
        self.kernel
    }

    /// Nominal particle volume `spacing^2` \[m^2\].
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// Cell index range `[lo, hi]` covering `[a - r, a + r]` along an axis
    /// with origin `o` and `n` cells, or `None` if it misses the grid.
    fn range(&self, a: f64, o: f64, n: usize) -> Option<(usize, usize)> {
        let r = self.kernel.support();
        let lo = ((a - r - o) / self.cell).floor();
        let hi = ((a + r - o) / self.cell).floor();
        if self.frame.is_empty() || hi < 0.0 || lo > (n - 1) as f64 || lo.is_nan() || hi.is_nan() {
            return None;
        }
        Some((lo.max(0.0) as usize, (hi as usize).min(n - 1)))
    }

    /// Calls `f(j, r^2)` for every particle `j` closer than `2h` to `(px, py)`.
    pub fn for_each_neighbour(&self, px: f64, py: f64, mut f: impl FnMut(usize, f64)) {
        let (Some((cx0, cx1)), Some((cy0, cy1))) = (self.range(px, self.x0, self.nx), self.range(py, self.y0, self.ny))
        else {
            return;
        };
        let r2max = self.kernel.support().powi(2);
        for cx in cx0..=cx1 {
            let base = cx * self.ny;
            for &j in &self.order[self.start[base + cy0]..self.start[base + cy1 + 1]] {
                let dx = self.frame.x[j] - px;
                let dy = self.frame.y[j] - py;
                let r2 = dx * dx + dy * dy;
                if r2 < r2max {
                    f(j, r2);
                }
            }
        }
    }

    /// Particles whose horizontal distance from `px` is below `2h`, as
    /// indices (any order).
    pub fn strip(&self, px: f64) -> Vec<usize> {
        let Some((cx0, cx1)) = self.range(px, self.x0, self.nx) else {
            return Vec::new();
        };
        let r = self.kernel.support();
        self.order[self.start[cx0 * self.ny]..self.start[(cx1 + 1) * self.ny]]
            .iter()
            .copied()
            .filter(|&j| (self.frame.x[j] - px).abs() < r)
            .collect()
    }

    /// Colour function at `(px, py)`.
    pub fn colour(&self, px: f64, py: f64) -> f64 {
        let mut c = 0.0;
        self.for_each_neighbour(px, py, |_, r2| c += self.kernel.w_r2(r2));
        c * self.volume
    }

    /// Shepard-normalised interpolation of `value(j)` at `(px, py)`; `None`
    /// where the colour function is below [`SHEPARD_MIN_COLOUR`].
    pub fn shepard(&self, px: f64, py: f64, value: impl Fn(usize) -> f64) -> Option<f64> {
        self.shepard_of(px, py, |_| true, value)
    }

    /// [`Field::shepard`] over the neighbours `j` with `keep(j)` only (the
    /// colour too): the particles on one side of a solid, say.
    pub fn shepard_of(
        &self,
        px: f64,
        py: f64,
        keep: impl Fn(usize) -> bool,
        value: impl Fn(usize) -> f64,
    ) -> Option<f64> {
        let (mut colour, mut num, mut den) = (0.0, 0.0, 0.0);
        self.for_each_neighbour(px, py, |j, r2| {
            if !keep(j) {
                return;
            }
            let w = self.kernel.w_r2(r2);
            colour += w;
            let wv = w / self.frame.rho[j];
            num += wv * value(j);
            den += wv;
        });
        (colour * self.volume >= SHEPARD_MIN_COLOUR && den > 0.0).then(|| num / den)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const DX: f64 = 0.01;
    const H: f64 = 0.015;

    /// A regular lattice of `nx` by `ny` particles at `((i + 1/2) dx, (k + 1/2) dx)`
    /// carrying the linear field `f = 3 + 20 x - 7 y` in `p` and `u`.
    fn lattice(nx: usize, ny: usize, rho: impl Fn(f64, f64) -> f64) -> Frame {
        let mut f = Frame::new(0.0);
        for i in 0..nx {
            for k in 0..ny {
                let x = (i as f64 + 0.5) * DX;
                let y = (k as f64 + 0.5) * DX;
                let value = 3.0 + 20.0 * x - 7.0 * y;
                f.push(Particle {
                    x,
                    y,
                    u: value,
                    v: -value,
                    p: value,
                    rho: rho(x, y),
                    vort: 0.0,
                });
            }
        }
        f
    }

    fn brute_force_neighbours(frame: &Frame, px: f64, py: f64) -> Vec<usize> {
        (0..frame.len())
            .filter(|&j| (frame.x[j] - px).powi(2) + (frame.y[j] - py).powi(2) < (2.0 * H).powi(2))
            .collect()
    }

    #[test]
    fn shepard_is_exact_for_a_linear_field_on_a_lattice() {
        let frame = lattice(20, 20, |_, _| 1000.0);
        let field = Field::new(&frame, H, DX);
        // Points of symmetry of the lattice well inside it: a particle, the
        // centre of a lattice cell, the middle of a lattice edge.
        for (px, py) in [(0.095, 0.105), (0.10, 0.10), (0.10, 0.095), (0.125, 0.06)] {
            let exact = 3.0 + 20.0 * px - 7.0 * py;
            let p = field.shepard(px, py, |j| frame.p[j]).unwrap();
            let v = field.shepard(px, py, |j| frame.v[j]).unwrap();
            assert!((p - exact).abs() < 1e-12, "({px}, {py}): {p} vs {exact}");
            assert!((v + exact).abs() < 1e-12, "({px}, {py}): {v} vs {}", -exact);
        }
        // Density symmetric about the point keeps it exact.
        let frame = lattice(20, 20, |x, y| 1000.0 + (x - 0.1).powi(2) + (y - 0.1).powi(2));
        let field = Field::new(&frame, H, DX);
        let p = field.shepard(0.1, 0.1, |j| frame.p[j]).unwrap();
        assert!((p - (3.0 + 2.0 - 0.7)).abs() < 1e-12, "{p}");
    }

    #[test]
    fn colour_is_one_inside_a_half_on_an_edge_and_dry_outside() {
        let frame = lattice(20, 20, |_, _| 1000.0);
        let field = Field::new(&frame, H, DX);
        let inside = field.colour(0.1, 0.1);
        assert!((inside - 1.0).abs() < 0.01, "{inside}");
        // The lattice is symmetric about y = 0.2 (rows at 0.195, 0.205, ...).
        let edge = field.colour(0.1, 0.2);
        let full = field.colour(0.1, 0.1);
        assert!((edge - 0.5 * full).abs() < 1e-12, "{edge} vs {full}");
        assert_eq!(field.colour(0.1, 0.3), 0.0);
        assert!(field.shepard(0.1, 0.3, |j| frame.p[j]).is_none());
        assert!(field.shepard(0.1, 0.226, |j| frame.p[j]).is_none());
    }

    #[test]
    fn empty_frame_answers_dry() {
        let frame = Frame::new(1.0);
        let field = Field::new(&frame, H, DX);
        assert_eq!(field.colour(0.0, 0.0), 0.0);
        assert!(field.shepard(0.0, 0.0, |_| 1.0).is_none());
        assert!(field.strip(0.0).is_empty());
    }

    #[test]
    fn a_far_stray_particle_keeps_the_grid_small_and_correct() {
        let mut frame = lattice(10, 10, |_, _| 1000.0);
        frame.push(Particle {
            x: 1.0e9,
            y: -3.0e8,
            rho: 1000.0,
            ..Particle::default()
        });
        let field = Field::new(&frame, H, DX);
        assert!(field.nx * field.ny <= 4_000_000);
        let mut got = Vec::new();
        field.for_each_neighbour(0.05, 0.05, |j, _| got.push(j));
        got.sort_unstable();
        assert_eq!(got, brute_force_neighbours(&frame, 0.05, 0.05));
    }

    proptest! {
        #[test]
        fn neighbours_match_brute_force_and_shepard_keeps_constants(
            pts in proptest::collection::vec((0.0f64..0.3, 0.0f64..0.2), 1..200),
            px in -0.05f64..0.35,
            py in -0.05f64..0.25,
        ) {
            let mut frame = Frame::new(0.0);
            for &(x, y) in &pts {
                frame.push(Particle { x, y, p: 4.25, rho: 990.0 + 20.0 * x, ..Particle::default() });
            }
            let field = Field::new(&frame, H, DX);
            let mut got = Vec::new();
            field.for_each_neighbour(px, py, |j, _| got.push(j));
            got.sort_unstable();
            prop_assert_eq!(got, brute_force_neighbours(&frame, px, py));
            if let Some(p) = field.shepard(px, py, |j| frame.p[j]) {
                prop_assert!((p - 4.25).abs() < 1e-12);
            }
            let mut strip = field.strip(px);
            strip.sort_unstable();
            let expected: Vec<usize> = (0..frame.len()).filter(|&j| (frame.x[j] - px).abs() < 2.0 * H).collect();
            prop_assert_eq!(strip, expected);
        }
    }
}
