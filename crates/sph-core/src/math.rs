//! Precision and small vector types, chosen in one place.

/// Floating-point type of every physical field.
pub type Real = f64;
/// A 2D vector (position [m], velocity [m/s], acceleration [m/s^2]).
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2x2 matrix (kernel-gradient correction, velocity gradient, image maps).
pub type Mat2 = nalgebra::Matrix2<Real>;

/// z-component of the 2D cross product `a x b`.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}
