//! Minimal 3-vector algebra over any dual number (for forward-mode derivatives of elements).

use num_dual::DualNum;

/// A 3-vector of dual numbers.
pub(crate) type V3<D> = [D; 3];

pub(crate) fn dot<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

pub(crate) fn scale<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, s: D) -> V3<D> {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub(crate) fn sub<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn norm<D: DualNum<Primitive = f64> + Copy>(a: V3<D>) -> D {
    dot(a, a).sqrt()
}

/// Constant f64 vector lifted to D.
pub(crate) fn lift<D: DualNum<Primitive = f64> + Copy>(a: &nalgebra::Vector3<f64>) -> V3<D> {
    [D::from(a.x), D::from(a.y), D::from(a.z)]
}
