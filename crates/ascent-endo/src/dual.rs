//! Dual-number plumbing: a tiny 3-vector over any `DualNum<Primitive = f64>` type and the
//! *local Taylor wrappers* that let f64-only models (atmosphere, aerodynamics, wind) take part
//! in forward-mode automatic differentiation.
//!
//! # Why a wrapper
//! `ascent_models` atmosphere and aero models are plain `f64` functions that return their value
//! and analytic first derivatives. To differentiate the Hamiltonian (costate equations, App. A)
//! and the right-hand side f (Newton Jacobian, §5.2) with num-dual, every model output must be a
//! dual number whose derivative parts follow the chain rule. For an input `x: D` with real part
//! x₀ and infinitesimal part dx = x − x₀, the wrapper returns the second-order Taylor polynomial
//!
//! ```text
//! f(x) ≈ f(x₀) + f'(x₀) dx + ½ f''(x₀) dx²          (univariate: ρ(h), p(h), a(h))
//! C(M, α) ≈ C + C_M dM + C_α dα + ½(C_MM dM² + 2 C_Mα dM dα + C_αα dα²)   (aero)
//! ```
//!
//! The truncation is *exact* for every dual type used here: first-order duals carry no dx²
//! term, and the hyper-dual `HyperDualSVec64<9, 6>` of the AD Jacobian (like the nested
//! `DualVec<DualSVec64<9>, 6>` it replaced) carries only mixed second derivatives ε₁ε₂. The models give f and f' analytically; **f'' is the central difference of
//! the analytic f'** (steps [`ALT_STEP_M`], [`MACH_STEP`], [`ALPHA_STEP_RAD`]) and is only
//! computed when the dual type carries second derivatives (`NDERIV ≥ 2`, or `≥ 1` for outputs
//! that are themselves first derivatives such as C_α). The interpolants are C¹, so f'' is
//! piecewise continuous; across a table knot the difference returns the mean of the two sides.

use num_dual::DualNum;

/// Altitude step (m) of the central difference of dρ/dh, dp/dh, da/dh: relative truncation
/// error (δ/H)² ≈ 2e-6 for a scale height H ≥ 7 km.
pub const ALT_STEP_M: f64 = 10.0;
/// Mach step of the central differences of ∂C/∂M and ∂C/∂α.
pub const MACH_STEP: f64 = 1e-4;
/// α step (rad) of the central differences of ∂C/∂M and ∂C/∂α.
pub const ALPHA_STEP_RAD: f64 = 1e-5;

/// A 3-vector of dual numbers (r, V, p_r, p_V components).
#[derive(Debug, Clone, Copy)]
pub struct V3<D>(pub [D; 3]);

impl<D: DualNum<Primitive = f64> + Copy> V3<D> {
    /// From an f64 vector (zero derivative parts).
    pub fn constant(v: &nalgebra::Vector3<f64>) -> Self {
        Self([D::from(v[0]), D::from(v[1]), D::from(v[2])])
    }
    /// Components from a slice of three duals.
    pub fn from_slice(s: &[D]) -> Self {
        Self([s[0], s[1], s[2]])
    }
    /// Real parts.
    pub fn re(&self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.0[0].re(), self.0[1].re(), self.0[2].re())
    }
    /// Dot product.
    pub fn dot(&self, o: &Self) -> D {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// Cross product.
    pub fn cross(&self, o: &Self) -> Self {
        let [a, b, c] = self.0;
        let [x, y, z] = o.0;
        Self([b * z - c * y, c * x - a * z, a * y - b * x])
    }
    /// Euclidean norm.
    pub fn norm(&self) -> D {
        self.dot(self).sqrt()
    }
    /// Scaled by a dual.
    pub fn scale(&self, s: D) -> Self {
        Self([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
    /// Sum.
    pub fn add(&self, o: &Self) -> Self {
        Self([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
    /// Difference.
    pub fn sub(&self, o: &Self) -> Self {
        Self([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
    /// Map each component through `f` (used to lift into nested duals).
    pub fn map<E>(&self, f: impl Fn(D) -> E) -> V3<E> {
        V3([f(self.0[0]), f(self.0[1]), f(self.0[2])])
    }
}

/// Whether a dual type carries derivatives of order ≥ `order`.
pub fn carries<D: DualNum<Primitive = f64>>(order: usize) -> bool {
    D::NDERIV >= order
}

/// Univariate second-order Taylor polynomial at x₀ = `x.re()` (module doc).
pub fn taylor1d<D: DualNum<Primitive = f64> + Copy>(x: D, f0: f64, f1: f64, f2: f64) -> D {
    if !carries::<D>(1) {
        return D::from(f0);
    }
    let dx = x - x.re();
    dx * f1 + dx * dx * (0.5 * f2) + f0
}

/// Bivariate second-order Taylor polynomial at (`m.re()`, `a.re()`): value `f`, gradient
/// `(fm, fa)`, Hessian `(fmm, fma, faa)` (module doc).
pub fn taylor2d<D: DualNum<Primitive = f64> + Copy>(
    m: D,
    a: D,
    f: f64,
    grad: (f64, f64),
    hess: (f64, f64, f64),
) -> D {
    if !carries::<D>(1) {
        return D::from(f);
    }
    let dm = m - m.re();
    let da = a - a.re();
    dm * grad.0
        + da * grad.1
        + (dm * dm * hess.0 + dm * da * (2.0 * hess.1) + da * da * hess.2) * 0.5
        + f
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual2_64, DualNum};

    /// The univariate wrapper reproduces the first two derivatives of a known function.
    #[test]
    fn taylor1d_matches_exp_derivatives() {
        let x0 = 0.3_f64;
        let x = Dual2_64::from_re(x0).derivative();
        let y = taylor1d(x, x0.exp(), x0.exp(), x0.exp());
        assert!((y.re - x0.exp()).abs() < 1e-15);
        assert!((y.v1 - x0.exp()).abs() < 1e-15);
        assert!((y.v2 - x0.exp()).abs() < 1e-15);
    }

    /// Plain f64 inputs get the value only.
    #[test]
    fn taylor_on_f64_is_value() {
        assert_eq!(taylor1d(2.0_f64, 5.0, 1.0, 1.0), 5.0);
        assert_eq!(taylor2d(2.0_f64, 1.0, 5.0, (1.0, 1.0), (1.0, 1.0, 1.0)), 5.0);
        let _ = f64::NDERIV;
    }
}
