//! faer sparse LU for the Newton step, with the symbolic factorisation computed on the first
//! call and reused while the structure (number of intervals) is unchanged
//! (`SymbolicLu::try_new` once, `Lu::try_new_with_symbolic` per iteration; ecosystem.md §2).

use super::{BlockSolver, LinearError, for_each_entry};
use crate::transcription::{BlockJacobian, NY};
use faer::prelude::*;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, SymbolicSparseColMat, Triplet};

/// Symbolic state reused across iterations.
#[derive(Debug)]
struct Symbolic {
    n: usize,
    pattern: SymbolicSparseColMat<usize>,
    lu: SymbolicLu<usize>,
    /// `order[pos]` = index (in [`for_each_entry`] order) of the entry stored at `pos` of the
    /// column-major value array.
    order: Vec<usize>,
}

/// Sparse LU solver (module doc). Keeps its last numeric LU for [`Self::solve_factored`].
#[derive(Debug, Default)]
pub struct SparseLuSolver {
    symbolic: Option<Symbolic>,
    values: Vec<f64>,
    numeric: Option<(usize, Box<Lu<usize, f64>>)>,
}

impl SparseLuSolver {
    /// A solver without symbolic analysis yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn analyse(&mut self, jac: &BlockJacobian, n: usize) -> Result<(), LinearError> {
        let mut trips = Vec::new();
        let mut count = 0usize;
        for_each_entry(jac, |i, j, _| {
            count += 1;
            trips.push(Triplet::new(i, j, count as f64));
        });
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trips)
            .map_err(|_| LinearError::Singular { column: 0 })?;
        let order = a.val().iter().map(|&v| v as usize - 1).collect();
        let pattern = a.symbolic().to_owned().map_err(|_| LinearError::Singular { column: 0 })?;
        let lu =
            SymbolicLu::try_new(a.symbolic()).map_err(|_| LinearError::Singular { column: 0 })?;
        self.symbolic = Some(Symbolic { n, pattern, lu, order });
        Ok(())
    }
}

impl SparseLuSolver {
    /// Numerically factorises `jac` (symbolic analysis reused) and keeps the factors.
    pub fn factorize(&mut self, jac: &BlockJacobian) -> Result<(), LinearError> {
        let n = NY * (jac.n_intervals() + 1);
        self.numeric = None;
        if self.symbolic.as_ref().is_none_or(|s| s.n != n) {
            self.analyse(jac, n)?;
        }
        let Some(sym) = self.symbolic.as_ref() else {
            return Err(LinearError::Singular { column: 0 });
        };
        self.values.clear();
        let vals = &mut self.values;
        for_each_entry(jac, |_, _, v| vals.push(v));
        let ordered: Vec<f64> = sym.order.iter().map(|&i| self.values[i]).collect();
        let a = SparseColMat::<usize, f64>::new(sym.pattern.clone(), ordered);
        let lu = Lu::try_new_with_symbolic(sym.lu.clone(), a.as_ref())
            .map_err(|_| LinearError::Singular { column: 0 })?;
        self.numeric = Some((n, Box::new(lu)));
        Ok(())
    }

    /// Solves with the factors of the last successful [`Self::factorize`]; `b` is overwritten
    /// with x. Error if there are no factors or `b` has another size.
    pub fn solve_factored(&self, b: &mut [f64]) -> Result<(), LinearError> {
        let Some((n, lu)) = self.numeric.as_ref() else {
            return Err(LinearError::Dimension { expected: 0, got: b.len() });
        };
        let n = *n;
        if b.len() != n {
            return Err(LinearError::Dimension { expected: n, got: b.len() });
        }
        let rhs = Col::<f64>::from_fn(n, |i| b[i]);
        let x = lu.solve(&rhs);
        for i in 0..n {
            b[i] = x[i];
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(LinearError::Singular { column: 0 });
        }
        Ok(())
    }
}

impl BlockSolver for SparseLuSolver {
    fn solve(&mut self, jac: &BlockJacobian, b: &mut [f64]) -> Result<(), LinearError> {
        let n = NY * (jac.n_intervals() + 1);
        if b.len() != n {
            return Err(LinearError::Dimension { expected: n, got: b.len() });
        }
        self.factorize(jac)?;
        self.solve_factored(b)
    }
}
