//! Dense LU factorisation with partial pivoting for the dog-leg's Gauss–Newton step: in place
//! on a column-major copy of J, the elimination written as column updates (contiguous, so the
//! compiler vectorises them), with the pivots exposed for the conditioning test of
//! [`super::gauss_newton_step`]. Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 3.4.1.

use nalgebra::{DMatrix, DVector};

/// PA = LU of a square matrix, L unit lower and U upper triangular stored in one matrix.
pub(super) struct Lu {
    n: usize,
    /// Column-major L (below the diagonal) and U (on and above it).
    a: Vec<f64>,
    /// Row swapped with row k at step k.
    perm: Vec<usize>,
}

impl Lu {
    /// Factorises `m` (square). A zero pivot column is left as is (its pivot is 0).
    pub(super) fn new(m: &DMatrix<f64>) -> Self {
        let n = m.nrows();
        let mut a = m.as_slice().to_vec();
        let mut perm = Vec::with_capacity(n);
        for k in 0..n {
            let (mut p, mut big) = (k, a[k + k * n].abs());
            for i in k + 1..n {
                let v = a[i + k * n].abs();
                if v > big {
                    (p, big) = (i, v);
                }
            }
            perm.push(p);
            if p != k {
                for j in 0..n {
                    a.swap(k + j * n, p + j * n);
                }
            }
            let pivot = a[k + k * n];
            if pivot == 0.0 {
                continue;
            }
            for i in k + 1..n {
                a[i + k * n] /= pivot;
            }
            let (left, right) = a.split_at_mut((k + 1) * n);
            let lcol = &left[k * n + k + 1..(k + 1) * n];
            for col in right.chunks_exact_mut(n) {
                let akj = col[k];
                if akj != 0.0 {
                    for (x, l) in col[k + 1..].iter_mut().zip(lcol) {
                        *x -= l * akj;
                    }
                }
            }
        }
        Self { n, a, perm }
    }

    /// min |u_kk| / max |u_kk| (0 for a zero matrix).
    pub(super) fn pivot_ratio(&self) -> f64 {
        let d = (0..self.n).map(|k| self.a[k + k * self.n].abs());
        let (lo, hi) = d.fold((f64::INFINITY, 0.0_f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
        if hi > 0.0 { lo / hi } else { 0.0 }
    }

    /// Solves A x = b.
    pub(super) fn solve(&self, b: &DVector<f64>) -> DVector<f64> {
        let n = self.n;
        let a = &self.a;
        let mut x = b.clone();
        for (k, &p) in self.perm.iter().enumerate() {
            x.swap_rows(k, p);
        }
        for k in 0..n {
            let xk = x[k];
            if xk != 0.0 {
                for i in k + 1..n {
                    x[i] -= a[i + k * n] * xk;
                }
            }
        }
        for k in (0..n).rev() {
            x[k] /= a[k + k * n];
            let xk = x[k];
            for i in 0..k {
                x[i] -= a[i + k * n] * xk;
            }
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting_and_reports_its_pivots() {
        // a₁₁ = 0 forces a row swap at the first step.
        let m = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0]);
        let x_true = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let lu = Lu::new(&m);
        let x = lu.solve(&(&m * &x_true));
        assert!((x - x_true).amax() < 1e-14);
        assert!(lu.pivot_ratio() > 0.1);
        let singular = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(Lu::new(&singular).pivot_ratio() < 1e-15);
    }
}
