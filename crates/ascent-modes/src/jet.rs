//! First-order jets for the analytic Jacobians of the named modes.
//!
//! A [`Jet`] carries a scalar value and its exact gradient with respect to the 12 terminal
//! variables (r, v, p_r, p_v) (packing of [`crate::Terminal::to_vector`]); a [`Jet3`] carries a
//! 3-vector and its 3×12 Jacobian. The operations implement the product rules
//! d(a·b) = aᵀdb + bᵀda, d(a×b) = da×b + a×db, d|a| = âᵀda, d(1/s) = −ds/s², written out by
//! hand, so every Jacobian of §9 is exact (no differencing, no external AD). The named modes
//! write their residuals once, in the report's notation, and get value and Jacobian together.
//!
//! The gradient width `N` is a const parameter: 12 (the default) carries the Jacobian, 0 carries
//! none, so [`crate::TerminalConditions::residual`] evaluates the same expressions on values
//! only (bit-identical values, about ten times fewer instructions than with the gradient).

use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::Terminal;

/// Gradient row with respect to (r, v, p_r, p_v) (N = 12), or nothing (N = 0).
pub(crate) type Row<const N: usize = 12> = SMatrix<f64, 1, N>;
/// 3×12 Jacobian block with respect to (r, v, p_r, p_v) (N = 12), or nothing (N = 0).
pub(crate) type Block<const N: usize = 12> = SMatrix<f64, 3, N>;

/// Scalar value with its exact gradient.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Jet<const N: usize = 12> {
    pub v: f64,
    pub d: Row<N>,
}

/// 3-vector value with its exact 3×12 Jacobian.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Jet3<const N: usize = 12> {
    pub v: Vector3<f64>,
    pub d: Block<N>,
}

/// Skew-symmetric cross-product matrix: `skew(a) b = a × b`.
pub(crate) fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

impl<const N: usize> Jet<N> {
    pub fn add(self, o: Self) -> Self {
        Self { v: self.v + o.v, d: self.d + o.d }
    }
    pub fn sub(self, o: Self) -> Self {
        Self { v: self.v - o.v, d: self.d - o.d }
    }
    pub fn mul(self, o: Self) -> Self {
        Self { v: self.v * o.v, d: self.d * o.v + o.d * self.v }
    }
    pub fn scale(self, c: f64) -> Self {
        Self { v: self.v * c, d: self.d * c }
    }
    pub fn add_const(self, c: f64) -> Self {
        Self { v: self.v + c, d: self.d }
    }
    /// s^n for integer n, d(s^n) = n s^(n−1) ds.
    pub fn powi(self, n: i32) -> Self {
        Self { v: self.v.powi(n), d: self.d * (f64::from(n) * self.v.powi(n - 1)) }
    }
}

impl<const N: usize> Jet3<N> {
    pub fn constant(v: Vector3<f64>) -> Self {
        Self { v, d: Block::zeros() }
    }
    /// One of the four terminal sub-vectors (block index 0 = r, 1 = v, 2 = p_r, 3 = p_v).
    fn variable(v: Vector3<f64>, block: usize) -> Self {
        Self { v, d: Block::from_fn(|i, j| if j == 3 * block + i { 1.0 } else { 0.0 }) }
    }
    /// The four terminal sub-vectors as jets: (r, v, p_r, p_v).
    pub fn terminal(t: &Terminal) -> [Self; 4] {
        [
            Self::variable(t.r, 0),
            Self::variable(t.v, 1),
            Self::variable(t.p_r, 2),
            Self::variable(t.p_v, 3),
        ]
    }
    /// a·b.
    pub fn dot(self, o: Self) -> Jet<N> {
        Jet { v: self.v.dot(&o.v), d: self.v.transpose() * o.d + o.v.transpose() * self.d }
    }
    /// a×b: d(a×b) = da×b + a×db = −skew(b) da + skew(a) db.
    pub fn cross(self, o: Self) -> Self {
        Self { v: self.v.cross(&o.v), d: skew(&self.v) * o.d - skew(&o.v) * self.d }
    }
    /// ½ a·a.
    pub fn half_norm_sq(self) -> Jet<N> {
        Jet { v: 0.5 * self.v.norm_squared(), d: self.v.transpose() * self.d }
    }
    /// |a|: d|a| = âᵀ da.
    pub fn norm(self) -> Jet<N> {
        let n = self.v.norm();
        Jet { v: n, d: (self.v / n).transpose() * self.d }
    }
}

/// Stack six scalar jets into (residual, Jacobian).
pub(crate) fn stack<const N: usize>(
    rows: [Jet<N>; 6],
) -> (nalgebra::Vector6<f64>, SMatrix<f64, 6, N>) {
    let mut f = nalgebra::Vector6::zeros();
    let mut j = SMatrix::<f64, 6, N>::zeros();
    for (i, row) in rows.iter().enumerate() {
        f[i] = row.v;
        j.set_row(i, &row.d);
    }
    (f, j)
}
