//! Neighbour search: a uniform cell grid and fixed-stride Verlet lists.
//!
//! The grid has cells of the list radius (support 2h plus a skin), numbered
//! along the grid's shorter side first (a channel's cells run up each
//! column of the flow, then to the next column), so that the particles of
//! neighbouring cells sit close in index as well as in memory once the real
//! particles are reordered by cell (counting sort, stable, so the order is
//! deterministic). Each real particle then gathers the indices of all
//! particles (images included) within the list radius from its 3x3 block of
//! cells, in ascending order: the neighbours after it in index come last,
//! which is the half list of the symmetric pair pass, and the list records
//! how far ahead in index they reach. The list stays valid until some
//! particle may have moved half the skin; the solver tracks that bound.

use rayon::prelude::*;

use crate::math::{Real, Vec2};

/// Uniform grid over a bounding box with cells of side `cell` [m].
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    origin: Vec2,
    cell: Real,
    nx: usize,
    ny: usize,
    /// Cells numbered column by column (key = ix ny + iy) when the grid is
    /// wider than tall, row by row (key = iy nx + ix) otherwise.
    columns: bool,
    /// `cell_start[c]..cell_start[c + 1]` indexes `entries` for cell `c`.
    cell_start: Vec<u32>,
    /// Particle indices grouped by cell, ascending within a cell.
    entries: Vec<u32>,
    keys: Vec<u32>,
    cursor: Vec<u32>,
}

/// Largest grid the search accepts (a particle far outside the domain would
/// otherwise make the grid explode; the solver reports it instead).
pub const MAX_CELLS: usize = 64 << 20;

impl CellGrid {
    /// Empty the grid (it then holds no cell, and every search finds
    /// nothing).
    pub fn clear(&mut self) {
        self.cell_start.clear();
        self.entries.clear();
        self.keys.clear();
    }

    /// Cell side [m].
    pub fn cell(&self) -> Real {
        self.cell
    }

    /// Lower corner of cell 0 [m].
    pub fn origin(&self) -> Vec2 {
        self.origin
    }

    /// Build the grid over `pos`. Returns the number of cells, or `None` if
    /// the bounding box is too large for [`MAX_CELLS`] or not finite.
    pub fn build(&mut self, pos: &[Vec2], cell: Real) -> Option<usize> {
        self.build_aligned(pos, cell, None)
    }

    /// [`Self::build`] with the cell boundaries on the lattice of a grid
    /// whose origin was `anchor` (same cell side), so that particles sorted
    /// by that grid's cells are sorted by this one's too, as long as the
    /// two number cells the same way (then [`NeighbourList::build`] need
    /// not sort them). `None`: the box's own origin.
    pub fn build_aligned(&mut self, pos: &[Vec2], cell: Real, anchor: Option<Vec2>) -> Option<usize> {
        let (lo, hi) = bounding_box(pos)?;
        let own = lo - Vec2::new(cell, cell) * 0.5;
        self.origin = match anchor {
            Some(a) if a.iter().all(|v| v.is_finite()) => {
                let back = |o: Real, a: Real| a + ((o - a) / cell).floor() * cell;
                Vec2::new(back(own.x, a.x), back(own.y, a.y))
            }
            _ => own,
        };
        self.cell = cell;
        let span = hi - self.origin;
        let nx = (span.x / cell).floor() as usize + 2;
        let ny = (span.y / cell).floor() as usize + 2;
        if nx.checked_mul(ny).is_none_or(|n| n > MAX_CELLS) {
            return None;
        }
        self.nx = nx;
        self.ny = ny;
        self.columns = nx > ny;
        let ncell = nx * ny;
        let mut keys = std::mem::take(&mut self.keys);
        keys.clear();
        keys.extend(pos.iter().map(|&x| self.key_unchecked(x) as u32));
        self.keys = keys;
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &k in &self.keys {
            self.cell_start[k as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.entries.clear();
        self.entries.resize(pos.len(), 0);
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.cell_start);
        for (i, &k) in self.keys.iter().enumerate() {
            let slot = &mut self.cursor[k as usize];
            self.entries[*slot as usize] = i as u32;
            *slot += 1;
        }
        Some(ncell)
    }

    #[inline]
    fn key_unchecked(&self, x: Vec2) -> usize {
        let ix = (((x.x - self.origin.x) / self.cell) as usize).min(self.nx - 1);
        let iy = (((x.y - self.origin.y) / self.cell) as usize).min(self.ny - 1);
        if self.columns {
            ix * self.ny + iy
        } else {
            iy * self.nx + ix
        }
    }

    /// Cell key of every particle of the last build.
    pub fn keys(&self) -> &[u32] {
        &self.keys
    }

    /// Particle indices of the grid, grouped by cell.
    pub fn entries(&self) -> &[u32] {
        &self.entries
    }

    /// After the caller has put the particles in the grid's order (particle
    /// `k` of the new order is `entries()[k]` of the old): number them so,
    /// each cell's particles then being one run of consecutive indices.
    pub fn renumber_sorted(&mut self) {
        for (k, e) in self.entries.iter_mut().enumerate() {
            *e = k as u32;
        }
        for c in 0..self.cell_start.len().saturating_sub(1) {
            let (a, b) = (self.cell_start[c] as usize, self.cell_start[c + 1] as usize);
            self.keys[a..b].fill(c as u32);
        }
    }

    /// Visit every particle index in the 3x3 cells around `x` (none if
    /// `x` is more than a cell outside the grid).
    #[inline]
    pub fn for_each_near(&self, x: Vec2, mut f: impl FnMut(u32)) {
        self.for_each_run_near(x, |a, b| {
            for &j in &self.entries[a..b] {
                f(j);
            }
        });
    }

    /// Visit the 3x3 cells around `x` as runs `entries()[a..b]`, one for
    /// each line of three cells (cells of one line are consecutive keys);
    /// after [`Self::renumber_sorted`] a run is the particles `a..b`.
    #[inline]
    pub fn for_each_run_near(&self, x: Vec2, mut f: impl FnMut(usize, usize)) {
        if self.cell_start.is_empty() {
            return;
        }
        let ix = ((x.x - self.origin.x) / self.cell).floor() as isize;
        let iy = ((x.y - self.origin.y) / self.cell).floor() as isize;
        // (major, minor) cell coordinates and counts: cells of one major
        // line are consecutive keys.
        let ((ia, na), (ib, nb)) = if self.columns {
            ((ix, self.nx), (iy, self.ny))
        } else {
            ((iy, self.ny), (ix, self.nx))
        };
        let b0 = (ib - 1).max(0);
        let b1 = (ib + 1).min(nb as isize - 1);
        if b0 > b1 {
            return;
        }
        let (b0, b1) = (b0 as usize, b1 as usize);
        for line in (ia - 1).max(0)..=(ia + 1).min(na as isize - 1) {
            let first = line as usize * nb;
            f(
                self.cell_start[first + b0] as usize,
                self.cell_start[first + b1 + 1] as usize,
            );
        }
    }
}

fn bounding_box(pos: &[Vec2]) -> Option<(Vec2, Vec2)> {
    let mut lo = Vec2::new(Real::INFINITY, Real::INFINITY);
    let mut hi = -lo;
    for x in pos {
        lo = lo.inf(x);
        hi = hi.sup(x);
    }
    (lo.iter().chain(hi.iter()).all(|v| v.is_finite())).then_some((lo, hi))
}

/// Verlet neighbour lists of the first `n` particles, fixed stride.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    stride: usize,
    counts: Vec<u32>,
    /// How many of a particle's neighbours come before it in index.
    lower: Vec<u32>,
    /// How many of them are listed particles (the rest, last, are not).
    listed: Vec<u32>,
    list: Vec<u32>,
    /// Largest j - i over the listed pairs of two listed particles, j > i.
    reach: usize,
}

impl NeighbourList {
    /// Neighbours of particle `i` (never `i` itself), ascending.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        let a = i * self.stride;
        &self.list[a..a + self.counts[i] as usize]
    }

    /// The neighbours of `i` after it in index, ascending, in two parts: the
    /// other listed particles j > i, and the unlisted ones (images), which
    /// the list puts last. Every pair of listed particles appears in exactly
    /// one of these half lists.
    #[inline]
    pub fn upper_split(&self, i: usize) -> (&[u32], &[u32]) {
        let a = i * self.stride;
        let (lower, listed) = (self.lower[i] as usize, self.listed[i] as usize);
        (
            &self.list[a + lower..a + listed],
            &self.list[a + listed..a + self.counts[i] as usize],
        )
    }

    /// All the neighbours of `i` in two parts: the listed particles (below
    /// and above i in index, ascending) and the unlisted ones (images).
    #[inline]
    pub fn split(&self, i: usize) -> (&[u32], &[u32]) {
        let a = i * self.stride;
        let listed = self.listed[i] as usize;
        (
            &self.list[a..a + listed],
            &self.list[a + listed..a + self.counts[i] as usize],
        )
    }

    /// Largest j - i of a pair of listed particles j > i (0 with none): the
    /// half list of a particle reaches no further ahead among them.
    pub fn reach(&self) -> usize {
        self.reach
    }

    /// Number of particles with a list.
    pub fn len(&self) -> usize {
        self.counts.len()
    }

    /// True when no particle has a list.
    pub fn is_empty(&self) -> bool {
        self.counts.is_empty()
    }

    /// Total number of stored pairs (each pair counted from both sides).
    pub fn pairs(&self) -> usize {
        self.counts.iter().map(|&c| c as usize).sum()
    }

    /// Bytes held by the lists.
    pub fn bytes(&self) -> usize {
        (self.list.capacity() + self.counts.capacity() + self.lower.capacity() + self.listed.capacity()) * 4
    }

    /// Rebuild the lists of particles `0..n` against all of `pos`, radius
    /// `radius` [m], using `grid` built over `pos` with cells >= radius.
    pub fn build(&mut self, grid: &CellGrid, pos: &[Vec2], n: usize, radius: Real, hint: usize) {
        self.build_filtered(grid, pos, n, radius, hint, |_, _| true);
    }

    /// [`Self::build`], keeping only the pairs (i, j) for which `keep(i, j)`
    /// holds (the images a particle does not see; see `ImageMap::sight`).
    pub fn build_filtered(
        &mut self,
        grid: &CellGrid,
        pos: &[Vec2],
        n: usize,
        radius: Real,
        hint: usize,
        keep: impl Fn(usize, usize) -> bool + Sync,
    ) {
        debug_assert!(grid.cell() >= radius);
        let r_sq = radius * radius;
        self.fill(n, hint, |i, slots| {
            let stride = slots.len();
            let xi = pos[i];
            let mut found = Found::default();
            grid.for_each_near(xi, |j| {
                let d = xi - pos[j as usize];
                if j as usize != i && d.norm_squared() < r_sq && keep(i, j as usize) {
                    if found.listed + found.others == stride {
                        found.over += 1;
                    } else if (j as usize) < n {
                        slots[found.listed] = j;
                        found.listed += 1;
                    } else {
                        found.others += 1;
                        slots[stride - found.others] = j;
                    }
                }
            });
            // The grid visits cells line by line and, with the particles
            // sorted by a grid on the same lattice, meets the listed ones
            // in ascending order.
            let listed = &mut slots[..found.listed];
            if !listed.is_sorted() {
                listed.sort_unstable();
            }
            found
        });
    }

    /// [`Self::build_filtered`] for real particles `0..n` in the order of
    /// `reals` (a grid over `pos[..n]` alone, [`CellGrid::renumber_sorted`]
    /// done) and images `pos[n..]` in `images` (a grid over them alone on
    /// the same lattice, its indices counted from n; empty: none): each
    /// line of cells is then one run of consecutive real particles, swept
    /// without an index lookup or a branch, and `keep_image(i, j)` filters
    /// the images only. The lists equal `build_filtered`'s over a grid of
    /// all the particles on that lattice.
    #[allow(clippy::too_many_arguments)]
    pub fn build_sorted(
        &mut self,
        reals: &CellGrid,
        images: &CellGrid,
        pos: &[Vec2],
        n: usize,
        radius: Real,
        hint: usize,
        keep_image: impl Fn(usize, usize) -> bool + Sync,
    ) {
        debug_assert!(reals.cell() >= radius && (images.cell_start.is_empty() || images.cell() >= radius));
        let r_sq = radius * radius;
        self.fill(n, hint, |i, slots| {
            let stride = slots.len();
            let xi = pos[i];
            let mut found = Found::default();
            // The runs come line after line in ascending order.
            reals.for_each_run_near(xi, |a, b| {
                if found.listed + (b - a) <= stride {
                    // Write every candidate, keep the ones inside.
                    for (j, x) in pos[a..b].iter().enumerate() {
                        let j = a + j;
                        slots[found.listed] = j as u32;
                        found.listed += ((xi - x).norm_squared() < r_sq && j != i) as usize;
                    }
                } else {
                    for (j, x) in pos[a..b].iter().enumerate() {
                        let j = a + j;
                        if (xi - x).norm_squared() < r_sq && j != i {
                            if found.listed == stride {
                                found.over += 1;
                            } else {
                                slots[found.listed] = j as u32;
                                found.listed += 1;
                            }
                        }
                    }
                }
            });
            images.for_each_near(xi, |e| {
                let j = n + e as usize;
                if (xi - pos[j]).norm_squared() < r_sq && keep_image(i, j) {
                    if found.listed + found.others == stride {
                        found.over += 1;
                    } else {
                        found.others += 1;
                        slots[stride - found.others] = j as u32;
                    }
                }
            });
            found
        });
    }

    /// The lists of particles `0..n`, each filled by `gather(i, slots)`:
    /// its listed (real) neighbours in ascending order from the front of
    /// the `stride` slots, the others (images) from the back, and how many
    /// did not fit. The images are moved behind the listed ones and
    /// sorted, the split and the reach are read off, and the whole is done
    /// again with wider slots if any list overflowed. Every entry is
    /// written for each particle before it is read (a list's slots beyond
    /// its count are never read), so the last epoch's contents need no
    /// clearing.
    fn fill(&mut self, n: usize, hint: usize, gather: impl Fn(usize, &mut [u32]) -> Found + Sync) {
        if self.stride == 0 {
            self.stride = hint.max(8);
        }
        loop {
            let stride = self.stride;
            self.counts.resize(n, 0);
            self.lower.resize(n, 0);
            self.listed.resize(n, 0);
            self.list.resize(n * stride, 0);
            let (overflow, reach) = self
                .list
                .par_chunks_mut(stride)
                .zip(self.counts.par_iter_mut())
                .zip(self.lower.par_iter_mut().zip(self.listed.par_iter_mut()))
                .enumerate()
                .map(|(i, ((slots, count), (lower, listed_end)))| {
                    let Found {
                        listed: ahead,
                        others,
                        over,
                    } = gather(i, slots);
                    let c = ahead + others;
                    slots.copy_within(stride - others..stride, ahead);
                    *count = c as u32;
                    let listed = &mut slots[..c];
                    listed[ahead..].sort_unstable();
                    let below = listed[..ahead].partition_point(|&j| (j as usize) < i);
                    *lower = below as u32;
                    *listed_end = ahead as u32;
                    let reach = if ahead > below {
                        listed[ahead - 1] as usize - i
                    } else {
                        0
                    };
                    (c + over, reach)
                })
                .reduce(|| (0, 0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
            if overflow <= stride {
                self.reach = reach;
                return;
            }
            self.stride = overflow + overflow / 4 + 4;
        }
    }
}

/// What one particle's gather put in its slots (see [`NeighbourList::fill`]).
#[derive(Debug, Default, Clone, Copy)]
struct Found {
    /// Listed neighbours, from the front.
    listed: usize,
    /// Other neighbours (images), from the back.
    others: usize,
    /// Neighbours that found no slot.
    over: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The grid search returns exactly the brute-force neighbour set.
        #[test]
        fn equals_brute_force(pts in proptest::collection::vec((0.0f64..1.0, -0.5f64..0.3), 1..300),
                              radius in 0.02f64..0.3) {
            let pos: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
            let mut grid = CellGrid::default();
            grid.build(&pos, radius).unwrap();
            let mut nl = NeighbourList::default();
            let n = pos.len() / 2 + 1;
            nl.build(&grid, &pos, n, radius, 4);
            for i in 0..n {
                let got: Vec<u32> = nl.of(i).to_vec();
                let want: Vec<u32> = (0..pos.len() as u32)
                    .filter(|&j| j as usize != i && (pos[i] - pos[j as usize]).norm_squared() < radius * radius)
                    .collect();
                prop_assert_eq!(&got, &want);
                let upper: Vec<u32> = want.iter().copied().filter(|&j| j as usize > i).collect();
                let (reals, images) = nl.upper_split(i);
                prop_assert_eq!([reals, images].concat(), upper);
                prop_assert!(reals.iter().all(|&j| (j as usize) < n) && images.iter().all(|&j| j as usize >= n));
                let (listed, unlisted) = nl.split(i);
                prop_assert_eq!([listed, unlisted].concat(), want.clone());
                prop_assert!(listed.iter().all(|&j| (j as usize) < n) && unlisted == images);
                for &j in reals {
                    prop_assert!(j as usize - i <= nl.reach());
                }
            }
            let reached = (0..n).any(|i| nl.upper_split(i).0.iter().any(|&j| j as usize == i + nl.reach()));
            prop_assert!(nl.reach() == 0 || reached);
        }
    }

    proptest! {
        /// The sorted build (reals in runs of their own grid, images in
        /// theirs) gives the same lists as the build over one grid of all
        /// the particles, with the same image filter.
        #[test]
        fn sorted_build_equals_the_build_over_all(pts in proptest::collection::vec((0.0f64..1.0, 0.0f64..0.3), 2..300),
                                                  ghosts in proptest::collection::vec((-0.1f64..1.1, -0.1f64..0.0), 0..60),
                                                  radius in 0.02f64..0.3) {
            let reals: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
            let n = reals.len();
            let mut grid = CellGrid::default();
            grid.build(&reals, radius).unwrap();
            let mut pos: Vec<Vec2> = grid.entries().iter().map(|&i| reals[i as usize]).collect();
            grid.renumber_sorted();
            pos.extend(ghosts.iter().map(|&(x, y)| Vec2::new(x, y)));
            let mut image_grid = CellGrid::default();
            if pos.len() > n {
                image_grid.build_aligned(&pos[n..], radius, Some(grid.origin())).unwrap();
            }
            // Drop every third image pair, as a sight rule would.
            let keep = |i: usize, j: usize| j < n || !(i + j).is_multiple_of(3);
            let mut sorted = NeighbourList::default();
            sorted.build_sorted(&grid, &image_grid, &pos, n, radius, 4, keep);
            let mut all_grid = CellGrid::default();
            all_grid.build_aligned(&pos, radius, Some(grid.origin())).unwrap();
            let mut all = NeighbourList::default();
            all.build_filtered(&all_grid, &pos, n, radius, 4, keep);
            for i in 0..n {
                prop_assert_eq!(sorted.split(i), all.split(i));
                prop_assert_eq!(sorted.upper_split(i), all.upper_split(i));
            }
            prop_assert_eq!(sorted.reach(), all.reach());
            // Probes read the real grid: renumbered, it visits the sorted particles.
            let mut seen = Vec::new();
            grid.for_each_near(pos[0], |j| seen.push(j));
            prop_assert!(seen.is_sorted() && seen.iter().all(|&j| (j as usize) < n) && seen.contains(&0));
        }
    }

    /// Particles sorted by one grid stay sorted by a grid built on its
    /// lattice over a larger set (images below the bed and beside the
    /// walls), so the lists' search meets them in ascending order.
    #[test]
    fn an_aligned_grid_keeps_the_sorted_order() {
        let mut seed = 7u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as Real / (1u64 << 53) as Real
        };
        let cell = 0.033;
        let reals: Vec<Vec2> = (0..2000)
            .map(|_| Vec2::new(0.05 + 1.9 * rnd(), 0.01 + 0.3 * rnd()))
            .collect();
        let mut grid = CellGrid::default();
        grid.build(&reals, cell).unwrap();
        let mut pos: Vec<Vec2> = grid.entries().iter().map(|&i| reals[i as usize]).collect();
        let n = pos.len();
        pos.extend((0..300).map(|_| Vec2::new(2.0 * rnd() - 0.04, -0.03 * rnd())));
        let anchor = grid.origin();
        grid.build_aligned(&pos, cell, Some(anchor)).unwrap();
        let shift = (anchor - grid.origin()) / cell;
        assert!(
            shift.iter().all(|s| (s - s.round()).abs() < 1e-9 && *s >= 0.0),
            "shift {shift:?} cells"
        );
        assert!(grid.keys()[..n].is_sorted(), "the real particles are out of order");
        let mut unaligned = CellGrid::default();
        unaligned.build(&pos, cell).unwrap();
        assert!(
            !unaligned.keys()[..n].is_sorted(),
            "the test does not need the alignment"
        );
    }

    #[test]
    fn refuses_runaway_bounding_box() {
        let pos = vec![Vec2::new(0.0, 0.0), Vec2::new(1e9, 1e9)];
        assert!(CellGrid::default().build(&pos, 0.01).is_none());
        let pos = vec![Vec2::new(0.0, Real::NAN)];
        assert!(CellGrid::default().build(&pos, 0.01).is_none());
    }
}
