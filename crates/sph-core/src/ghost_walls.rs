//! Walls as ghost (mirror) particles for polylines of straight segments.
//!
//! A wall is a polyline with the fluid on its left-hand side. Each fluid
//! particle within the image radius of a segment, and level with it (its
//! projection falls on the segment), gets a mirror image across that
//! segment. Every particle then sees the solid filled with mass exactly once:
//! - at a convex corner (the edge of a step) the solid square next to the
//!   edge lies behind both faces, and both faces' images fill it; each real
//!   particle sees the images of one face only, the face it stands further
//!   in front of ([`crate::images::Sight`]): the fluid below the edge sees
//!   its own mirror in the step face, the stream above it its own mirror in
//!   the upper bed, so both faces stay impermeable up to the edge and
//!   neither side feels the other's motion through the solid.
//!   (Splitting the square along the bisector instead, each point to the
//!   nearer face, left the particles beside the face near the edge without
//!   their own mirror; still water over a step then started to move. Both
//!   faces' images at half mass, seen by all, put the stream's mirror
//!   beside the still fluid under the edge.)
//! - at a concave corner (the foot of a step, the corners of a tank) the
//!   wedge opposite the corner is level with neither face, and is filled by
//!   point reflections of the fluid through the corner (the composition of
//!   the two mirrors), kept where the corner point is the nearest wall point.
//!
//! Corners are assumed to be right angles or flatter; sharper concave
//! corners would need more images.

use crate::images::{HalfPlane, ImageMap, ImageSet, Sight};
use crate::math::{cross, Mat2, Real, Vec2};

/// Boundary condition of a wall for the velocity of its ghosts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slip {
    /// Zero velocity at the wall (ghost velocity = -v).
    NoSlip,
    /// Zero normal velocity, no shear (ghost velocity = mirror of v).
    FreeSlip,
    /// Free-slip ghosts, and the shear stress of a smooth wall's log law on
    /// the fluid next to it (see `wall_function`).
    WallFunction,
}

/// A wall: a polyline of at least two points [m], fluid on the left.
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    /// Vertices in order; the fluid lies to the left when walking along.
    pub points: Vec<Vec2>,
    /// Velocity condition.
    pub slip: Slip,
}

#[derive(Debug, Clone, Copy)]
struct Segment {
    start: Vec2,
    dir: Vec2,
    normal: Vec2,
    len: Real,
    no_slip: bool,
    wall_function: bool,
    /// The start is a free end (no other segment of the wall meets it).
    free_start: bool,
    /// The end is a free end.
    free_end: bool,
}

impl Segment {
    /// Parameter along the segment and distance to the clamped foot point.
    #[inline]
    fn closest(&self, x: Vec2) -> (Real, Real) {
        let (t, d_sq) = self.closest_sq(x);
        (t, d_sq.sqrt())
    }

    /// [`Self::closest`] with the distance squared (the same bits once
    /// rooted: nalgebra's norm is the root of the squared norm).
    #[inline]
    fn closest_sq(&self, x: Vec2) -> (Real, Real) {
        let t = self.dir.dot(&(x - self.start));
        let tc = t.clamp(0.0, self.len);
        let foot = self.start + self.dir * tc;
        (t, (x - foot).norm_squared())
    }

    /// Whether the parameter `t` along the segment lies beyond one of its
    /// free ends (where the wall has no back).
    #[inline]
    fn past_free_end(&self, t: Real) -> bool {
        (t < 0.0 && self.free_start) || (t > self.len && self.free_end)
    }

    /// The segment's line, the fluid in front.
    fn line(&self) -> HalfPlane {
        HalfPlane {
            point: self.start,
            normal: self.normal,
        }
    }
}

/// A convex corner (the edge of a step) and the wall that arrives at it:
/// the line a separated shear layer leaves along.
#[derive(Debug, Clone, Copy)]
struct ConvexEdge {
    point: Vec2,
    /// Direction of the arriving segment (walking order).
    dir: Vec2,
    /// Its normal, towards the fluid.
    normal: Vec2,
}

#[derive(Debug, Clone, Copy)]
struct ConcaveCorner {
    point: Vec2,
    map: ImageMap,
}

/// The walls of a scene, prepared for ghost generation.
#[derive(Debug, Clone, Default)]
pub struct GhostWalls {
    segments: Vec<Segment>,
    corners: Vec<ConcaveCorner>,
    edges: Vec<ConvexEdge>,
}

/// Where a point's nearest wall point lies.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Nearest {
    Interior(usize),
    Point(Vec2),
}

impl GhostWalls {
    /// Prepare `walls`; zero-length segments are dropped.
    pub fn new(walls: &[Wall]) -> Self {
        let mut segments = Vec::new();
        let mut corners = Vec::new();
        let mut edges = Vec::new();
        for wall in walls {
            let no_slip = wall.slip == Slip::NoSlip;
            let wall_function = wall.slip == Slip::WallFunction;
            let first = segments.len();
            for pair in wall.points.windows(2) {
                let d = pair[1] - pair[0];
                let len = d.norm();
                if len <= 1e-12 {
                    continue;
                }
                let dir = d / len;
                segments.push(Segment {
                    start: pair[0],
                    dir,
                    normal: Vec2::new(-dir.y, dir.x),
                    len,
                    no_slip,
                    wall_function,
                    free_start: true,
                    free_end: true,
                });
            }
            for k in first + 1..segments.len() {
                segments[k - 1].free_end = false;
                segments[k].free_start = false;
            }
            let closed = wall.points.len() > 2 && (wall.points[0] - wall.points[wall.points.len() - 1]).norm() <= 1e-12;
            if closed && segments.len() > first {
                segments[first].free_start = false;
                let last = segments.len() - 1;
                segments[last].free_end = false;
            }
            for k in first + 1..segments.len() {
                let (a, b) = (segments[k - 1], segments[k]);
                // A left turn puts the fluid inside an angle below 180 degrees.
                if cross(a.dir, b.dir) > 1e-12 {
                    let point = b.start;
                    let ma = ImageMap::mirror(point, a.normal, no_slip);
                    let mb = ImageMap::mirror(point, b.normal, no_slip);
                    let mut map = mb.after(&ma);
                    if no_slip {
                        map.viscous = -Mat2::identity();
                    }
                    corners.push(ConcaveCorner { point, map });
                } else if cross(a.dir, b.dir) < -1e-12 {
                    edges.push(ConvexEdge {
                        point: b.start,
                        dir: a.dir,
                        normal: a.normal,
                    });
                }
            }
        }
        Self {
            segments,
            corners,
            edges,
        }
    }

    /// True when the scene has no wall.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// True when some wall has a wall function.
    pub fn has_wall_function(&self) -> bool {
        self.segments.iter().any(|s| s.wall_function)
    }

    /// The nearest wall-function segment whose foot point from `x` lies on
    /// it, on the fluid side and closer than `range`: its distance [m] and
    /// unit tangent.
    pub fn nearest_wall_function(&self, x: Vec2, range: Real) -> Option<(Real, Vec2)> {
        let mut best: Option<(Real, Vec2)> = None;
        for s in self.segments.iter().filter(|s| s.wall_function) {
            let r = x - s.start;
            let (t, d) = (s.dir.dot(&r), s.normal.dot(&r));
            if (0.0..=s.len).contains(&t) && d > -1e-12 && d < range && best.is_none_or(|(b, _)| d < b) {
                best = Some((d.max(0.0), s.dir));
            }
        }
        best
    }

    /// Distance [m] from `x` to the nearest wall, leaving out a segment
    /// whose nearest point to `x` is a free end (the lip of a gate): the
    /// length scale of the mixing-length model. The stream under a gate
    /// keeps the distance to its bed, and a gate no fluid reaches changes
    /// nothing.
    pub fn wall_distance(&self, x: Vec2) -> Option<Real> {
        // The least square, rooted once: the root is monotonic and
        // correctly rounded, so this is the least of the rooted distances
        // to the bit.
        self.segments
            .iter()
            .filter_map(|s| {
                let (t, d_sq) = s.closest_sq(x);
                (!s.past_free_end(t)).then_some(d_sq)
            })
            .reduce(Real::min)
            .map(Real::sqrt)
    }

    /// The mixing length [m] of the free shear layer that separates at a
    /// convex edge, at `x` downstream of it: l = beta xi + kappa |zeta|,
    /// with xi the distance past the edge along the wall that arrives at it
    /// and zeta the distance from that wall's line (the layer's axis); the
    /// least over the edges `x` is downstream of, None if none. A
    /// cap on the wall-distance mixing length kappa y_wall: on the layer's
    /// axis it grows as a mixing layer's (l about 0.07 of a width that
    /// grows at 0.1-0.2 of the distance: beta about 0.01), where the wall
    /// distance to the edge gives kappa xi, 30-40 times more. On the
    /// vertical above the edge it equals kappa zeta, the wall-distance
    /// length of the stream arriving there, and below the edge the face's
    /// own wall distance takes over (the smaller of the two is used), so
    /// that l stays continuous. The wall that arrives at the edge is the
    /// one before it in the polyline's order: a channel's walls are written
    /// in the flow's direction.
    pub fn shear_layer_length(&self, x: Vec2, beta: Real, kappa: Real) -> Option<Real> {
        self.edges
            .iter()
            .filter_map(|e| {
                let r = x - e.point;
                let xi = e.dir.dot(&r);
                (xi > 0.0).then(|| beta * xi + kappa * e.normal.dot(&r).abs())
            })
            .reduce(Real::min)
    }

    /// Signed distance [m] of `x` from the nearest wall segment, positive on
    /// the fluid side (used to detect particles that crossed a wall).
    pub fn signed_distance(&self, x: Vec2) -> Option<Real> {
        self.nearest_segment(x)
            .map(|(dist, side, _)| if side < 0.0 { -dist } else { dist })
    }

    /// Distance to the nearest wall point, on which side of the wall `x`
    /// lies (negative: behind), and the segment to mirror across.
    ///
    /// Where several segments are equally near, they share the nearest
    /// point, a vertex; the side is then read from the sum of their normals
    /// (the vertex pseudo-normal), which is right for convex and concave
    /// corners alike and also on the prolongation of a face. The segment
    /// returned is the one `x` is furthest behind.
    fn nearest_segment(&self, x: Vec2) -> Option<(Real, Real, &Segment)> {
        // Each segment's foot is found once (the first CACHED of them kept
        // for the second loop, the rest, if any, found again there).
        const CACHED: usize = 16;
        let mut cache = [(0.0, 0.0); CACHED];
        let closest = |k: usize, cache: &[(Real, Real); CACHED]| {
            if k < CACHED {
                cache[k]
            } else {
                self.segments[k].closest(x)
            }
        };
        let mut best: Option<(Real, usize)> = None;
        for (k, s) in self.segments.iter().enumerate() {
            let c = s.closest(x);
            if k < CACHED {
                cache[k] = c;
            }
            if best.is_none_or(|(b, _)| c.1 < b - 1e-12) {
                best = Some((c.1, k));
            }
        }
        let (dist, first_k) = best?;
        let first = &self.segments[first_k];
        let side_of = |s: &Segment| s.normal.dot(&(x - s.start));
        let mut normal_sum = Vec2::zeros();
        let mut ties = 0;
        let mut deepest = first;
        for (k, s) in self.segments.iter().enumerate() {
            let (_, d) = closest(k, &cache);
            if d <= dist + 1e-12 {
                ties += 1;
                normal_sum += s.normal;
                if side_of(s) < side_of(deepest) {
                    deepest = s;
                }
            }
        }
        let (t, _) = closest(first_k, &cache);
        if ties == 1 {
            // Beyond a free end (the lip of a gate, the end of a bed) the
            // wall has no back: a point there is in front of it.
            if first.past_free_end(t) {
                return Some((dist, dist, first));
            }
            return Some((dist, side_of(first), first));
        }
        let vertex = first.start + first.dir * t.clamp(0.0, first.len);
        Some((dist, normal_sum.dot(&(x - vertex)), deepest))
    }

    /// If `x` is behind the wall, put it back by mirroring it across the
    /// nearest segment and remove the velocity component into the wall.
    /// Returns how far behind the wall it was [m], if it was. Mirror ghosts repel a particle from its own
    /// image only weakly once it is closer than about h/4 to the wall (the
    /// kernel gradient vanishes at zero distance), so a fast, thin front can
    /// reach the wall; this keeps such a particle in the fluid, and the
    /// solver counts how often it happens.
    pub fn push_back(&self, x: &mut Vec2, v: &mut Vec2) -> Option<Real> {
        let mut first_depth = None;
        // At a concave corner one mirror can leave the point behind the
        // other face; a second (at most a third) mirror puts it in front.
        for _ in 0..3 {
            let (_, vertex_side, s) = self.nearest_segment(*x)?;
            let side = s.normal.dot(&(*x - s.start));
            if vertex_side >= 0.0 || side >= 0.0 {
                break;
            }
            first_depth.get_or_insert(-side);
            *x -= 2.0 * side * s.normal;
            let vn = v.dot(&s.normal);
            if vn < 0.0 {
                *v -= vn * s.normal;
            }
        }
        first_depth
    }

    fn nearest(&self, x: Vec2) -> Nearest {
        let mut best = Real::INFINITY;
        let mut found = Nearest::Point(x);
        for (k, s) in self.segments.iter().enumerate() {
            let (t, dist) = s.closest(x);
            if dist < best - 1e-10 {
                best = dist;
                found = if t > 0.0 && t < s.len {
                    Nearest::Interior(k)
                } else {
                    Nearest::Point(s.start + s.dir * t.clamp(0.0, s.len))
                };
            }
        }
        found
    }

    /// Append to `images` the ghosts of one candidate particle at `x`, whose
    /// own map from its real source is `base` (identity for a real particle).
    pub fn add_ghosts(&self, source: u32, base: &ImageMap, x: Vec2, radius: Real, images: &mut ImageSet) {
        for (k, s) in self.segments.iter().enumerate() {
            let side = s.normal.dot(&(x - s.start));
            let t = s.dir.dot(&(x - s.start));
            if !(0.0..radius).contains(&side) || !(0.0..=s.len).contains(&t) {
                continue;
            }
            let mut mirror = ImageMap::mirror(s.start, s.normal, s.no_slip);
            let ghost = mirror.apply(x);
            // Where two faces of a convex edge both fill the solid next to
            // it, a particle sees the images of one of them.
            if let Some(r) = self.rival(k, ghost, radius) {
                mirror.sight = Some(Sight {
                    own: s.line(),
                    rival: self.segments[r].line(),
                    wins_ties: k < r,
                });
            }
            images.push(source, mirror.after(base));
        }
        for c in &self.corners {
            if (x - c.point).norm() >= radius {
                continue;
            }
            let ghost = c.map.apply(x);
            if let Nearest::Point(p) = self.nearest(ghost) {
                if (p - c.point).norm() < 1e-10 {
                    images.push(source, c.map.after(base));
                }
            }
        }
    }

    /// Another segment than `own` (an index) whose mirror images also fill the solid
    /// point `q`: `q` lies behind it, within `radius` of it, and level with
    /// it (its projection falls on the segment).
    fn rival(&self, own: usize, q: Vec2, radius: Real) -> Option<usize> {
        self.segments.iter().enumerate().position(|(k, s)| {
            let side = s.normal.dot(&(q - s.start));
            let t = s.dir.dot(&(q - s.start));
            k != own && side < 0.0 && -side < radius && (0.0..=s.len).contains(&t)
        })
    }
}

/// Identity map: a real particle seen as its own image.
pub fn identity_map() -> ImageMap {
    ImageMap {
        position: Mat2::identity(),
        offset: Vec2::zeros(),
        velocity: Mat2::identity(),
        viscous: Mat2::identity(),
        hydrostatic: false,
        sight: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Upper bed at y = s up to x = 1, step face down to y = 0, lower bed.
    fn step(s: Real) -> GhostWalls {
        GhostWalls::new(&[Wall {
            points: vec![
                Vec2::new(-1.0, s),
                Vec2::new(1.0, s),
                Vec2::new(1.0, 0.0),
                Vec2::new(3.0, 0.0),
            ],
            slip: Slip::NoSlip,
        }])
    }

    /// Fluid on a lattice around the step; its ghosts must fill the solid
    /// near the walls exactly once as every fluid particle sees them: the
    /// ghosts a particle sees cover each solid lattice site within its
    /// reach once, and no ghost lands in the fluid.
    #[test]
    fn step_ghosts_tile_the_solid_once_for_every_viewer() {
        let dx = 0.01;
        let s = 0.04;
        let walls = step(s);
        let radius = 0.03;
        let in_fluid = |x: Vec2| if x.x < 1.0 { x.y > s } else { x.y > 0.0 };
        let mut fluid = Vec::new();
        for i in -40..40 {
            for j in -20..20 {
                let x = Vec2::new(1.0 + (i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                if in_fluid(x) {
                    fluid.push(x);
                }
            }
        }
        let mut images = ImageSet::default();
        for (k, &x) in fluid.iter().enumerate() {
            walls.add_ghosts(k as u32, &identity_map(), x, radius, &mut images);
        }
        let ghosts: Vec<(Vec2, ImageMap)> = images
            .sources
            .iter()
            .zip(&images.maps)
            .map(|(&s, m)| (m.apply(fluid[s as usize]), *m))
            .collect();
        for (g, _) in &ghosts {
            assert!(!in_fluid(*g), "ghost {g:?} inside the fluid");
        }
        // Both faces fill the 3 x 3 square next to the convex edge.
        assert_eq!(ghosts.iter().filter(|(_, m)| m.sight.is_some()).count(), 18);
        let key = |x: Vec2| ((x.x / dx).floor() as i64, (x.y / dx).floor() as i64);
        let mut viewers = 0;
        for &v in fluid.iter().filter(|v| (*v - Vec2::new(1.0, s)).norm() < 0.06) {
            viewers += 1;
            let mut counts = std::collections::HashMap::new();
            for (g, m) in &ghosts {
                if (*g - v).norm() < radius && m.sight.is_none_or(|s| s.seen_from(v)) {
                    *counts.entry(key(*g)).or_insert(0) += 1;
                }
            }
            // Every solid site within the viewer's reach (and the wall's) is
            // covered once.
            for i in -10..10 {
                for j in -10..10 {
                    let x = Vec2::new(1.0 + (i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                    let d = walls.signed_distance(x).unwrap();
                    if !in_fluid(x) && -d < radius - 1e-9 && (x - v).norm() < radius - 1e-9 {
                        assert_eq!(counts.get(&key(x)), Some(&1), "site {x:?} seen from {v:?}");
                    }
                }
            }
            assert!(counts.values().all(|&c| c == 1), "a site seen twice from {v:?}");
        }
        assert!(viewers > 30);
        // The still fluid under the edge sees the step face's mirror of
        // itself, the stream over the upper bed its mirror in the bed.
        let seen = |v: Vec2| {
            ghosts
                .iter()
                .filter(|(g, m)| (*g - v).norm() < radius && m.sight.is_some_and(|s| s.seen_from(v)))
                .map(|(_, m)| m.sight.unwrap().own.normal)
                .collect::<Vec<_>>()
        };
        let below = seen(Vec2::new(1.005, 0.025));
        assert!(!below.is_empty() && below.iter().all(|n| n.x > 0.99));
        let above = seen(Vec2::new(0.985, 0.045));
        assert!(!above.is_empty() && above.iter().all(|n| n.y > 0.99));
    }

    /// A particle that a step carried just behind both faces of the step's
    /// foot (a concave corner) is put back in front of both.
    #[test]
    fn push_back_clears_both_faces_of_a_concave_corner() {
        let walls = step(0.04);
        for start in [
            Vec2::new(0.99999, -0.00001),
            Vec2::new(0.9999, -0.00002),
            Vec2::new(1.0, -1e-7),
        ] {
            let (mut x, mut v) = (start, Vec2::new(-0.3, -0.2));
            assert!(
                walls.signed_distance(x).unwrap() < 0.0,
                "{start:?} not seen behind the wall"
            );
            assert!(walls.push_back(&mut x, &mut v).is_some(), "{start:?}");
            assert!(walls.signed_distance(x).unwrap() >= 0.0, "{start:?} -> {x:?}");
            assert!(x.x >= 1.0 && x.y >= 0.0, "{start:?} -> {x:?}");
            assert!(v.y >= 0.0, "velocity into the bed left: {v:?}");
        }
        // Behind the upper bed next to the convex edge.
        let (mut x, mut v) = (Vec2::new(0.9999, 0.03999), Vec2::new(0.0, -1.0));
        assert!(walls.push_back(&mut x, &mut v).is_some());
        assert!(walls.signed_distance(x).unwrap() >= 0.0 && v.y == 0.0);
    }

    #[test]
    fn signed_distance_sign() {
        let walls = step(0.04);
        // On the prolongation of the face above the convex edge: fluid.
        assert!((walls.signed_distance(Vec2::new(1.0, 0.0928)).unwrap() - 0.0528).abs() < 1e-12);
        assert!(walls.signed_distance(Vec2::new(1.0 - 1e-12, 0.0928)).unwrap() > 0.0);
        // Below the lower bed's prolongation under the concave foot: solid.
        assert!(walls.signed_distance(Vec2::new(1.0, -1e-7)).unwrap() < 0.0);
        assert!(walls.signed_distance(Vec2::new(0.99, -0.01)).unwrap() < 0.0);
        // In the fan of the convex edge: fluid.
        assert!(walls.signed_distance(Vec2::new(1.01, 0.05)).unwrap() > 0.0);
        assert!((walls.signed_distance(Vec2::new(0.5, 0.1)).unwrap() - 0.06).abs() < 1e-12);
        assert!(walls.signed_distance(Vec2::new(0.5, 0.02)).unwrap() < 0.0);
        assert!(walls.signed_distance(Vec2::new(1.5, 0.02)).unwrap() > 0.0);
    }

    /// The shear layer's length at a step: none upstream of the edge,
    /// beta xi on the layer's axis, continuous with the wall-distance
    /// length kappa y_wall of the stream on the vertical above the edge,
    /// and below kappa y_wall next to the face; a tank has no convex edge.
    #[test]
    fn shear_layer_length_at_a_step() {
        let (s, xs, beta, kappa) = (0.032, 0.5, 0.01, 0.41);
        let walls = GhostWalls::new(&[Wall {
            points: vec![
                Vec2::new(-0.1, s),
                Vec2::new(xs, s),
                Vec2::new(xs, 0.0),
                Vec2::new(2.0, 0.0),
            ],
            slip: Slip::FreeSlip,
        }]);
        assert_eq!(walls.shear_layer_length(Vec2::new(0.3, 0.05), beta, kappa), None);
        let on_axis = walls.shear_layer_length(Vec2::new(xs + 0.1, s), beta, kappa).unwrap();
        assert!((on_axis - beta * 0.1).abs() < 1e-12, "{on_axis}");
        // Just past the vertical above the edge, against the stream's own
        // wall-distance length just before it.
        for z in [0.005, 0.02, 0.08] {
            let after = walls
                .shear_layer_length(Vec2::new(xs + 1e-9, s + z), beta, kappa)
                .unwrap();
            let before = kappa * walls.wall_distance(Vec2::new(xs - 1e-9, s + z)).unwrap();
            assert!((after - before).abs() < 1e-8, "z = {z}: {after} vs {before}");
        }
        // Below the edge, by the face, the face's distance is the smaller.
        let x = Vec2::new(xs + 0.002, 0.02);
        let l = walls.shear_layer_length(x, beta, kappa).unwrap();
        assert!(kappa * walls.wall_distance(x).unwrap() < l);
        let tank = GhostWalls::new(&[Wall {
            points: vec![
                Vec2::new(0.0, 1.0),
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(1.0, 1.0),
            ],
            slip: Slip::NoSlip,
        }]);
        assert_eq!(tank.shear_layer_length(Vec2::new(0.5, 0.5), beta, kappa), None);
    }

    /// A gate hanging from above to a lip at y = 0.06: a point behind its
    /// line but below the lip (the stream passing under it) is in front of
    /// the wall and is not put back; one behind the gate above the lip is.
    #[test]
    fn a_free_end_has_no_back() {
        let walls = GhostWalls::new(&[Wall {
            points: vec![Vec2::new(0.0, 0.4), Vec2::new(0.0, 0.06)],
            slip: Slip::FreeSlip,
        }]);
        let under = Vec2::new(-0.007, 0.056);
        assert!((walls.signed_distance(under).unwrap() - 0.007_f64.hypot(0.004)).abs() < 1e-12);
        let (mut x, mut v) = (under, Vec2::new(-1.0, 0.0));
        assert!(walls.push_back(&mut x, &mut v).is_none());
        assert_eq!((x, v), (under, Vec2::new(-1.0, 0.0)));
        let (mut x, mut v) = (Vec2::new(-0.002, 0.1), Vec2::new(-1.0, 0.0));
        assert!((walls.push_back(&mut x, &mut v).unwrap() - 0.002).abs() < 1e-12);
        assert!((x - Vec2::new(0.002, 0.1)).norm() < 1e-12 && v.x == 0.0);
        // The mixing length's wall distance leaves the lip out, not the face.
        assert_eq!(walls.wall_distance(Vec2::new(0.003, 0.05)), None);
        assert!((walls.wall_distance(Vec2::new(0.003, 0.1)).unwrap() - 0.003).abs() < 1e-12);
    }
}
