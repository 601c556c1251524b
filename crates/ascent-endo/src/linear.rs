//! Linear solvers for the Newton step J d = −E (§5.2 eq. 10) of the block-structured system of
//! [`crate::transcription`]: (a) faer's sparse LU with the symbolic factorisation computed once
//! and reused ([`SparseLuSolver`]), and (b) a dedicated banded Gaussian elimination with
//! partial pivoting that exploits the staircase structure ([`BandedSolver`], §5.3).

mod banded;
mod sparse;

pub use banded::BandedSolver;
pub use sparse::SparseLuSolver;

use crate::transcription::BlockJacobian;

/// Which linear solver Newton uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearSolverKind {
    /// faer sparse LU with symbolic reuse.
    SparseLu,
    /// Banded (staircase) Gaussian elimination with partial pivoting.
    Banded,
}

/// Failure of a linear solve.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinearError {
    /// A zero pivot (or a factorisation failure) at the given column.
    #[error("singular matrix (zero pivot at column {column})")]
    Singular {
        /// Column of the failing pivot (0 when the backend does not say).
        column: usize,
    },
    /// The matrix has a different size than the solver was built for.
    #[error("dimension mismatch: expected {expected}, got {got}")]
    Dimension {
        /// Expected unknowns.
        expected: usize,
        /// Given unknowns.
        got: usize,
    },
}

/// A solver of J x = b for a [`BlockJacobian`]; may keep state (symbolic analysis) between
/// calls with the same structure.
pub trait BlockSolver {
    /// Solves J x = b; `b` is overwritten with x.
    fn solve(&mut self, jac: &BlockJacobian, b: &mut [f64]) -> Result<(), LinearError>;
}

/// Either solver, chosen at run time.
#[derive(Debug)]
pub enum AnySolver {
    /// See [`SparseLuSolver`].
    Sparse(SparseLuSolver),
    /// See [`BandedSolver`].
    Banded(BandedSolver),
}

impl AnySolver {
    /// A fresh solver of the given kind.
    pub fn new(kind: LinearSolverKind) -> Self {
        match kind {
            LinearSolverKind::SparseLu => Self::Sparse(SparseLuSolver::new()),
            LinearSolverKind::Banded => Self::Banded(BandedSolver::new()),
        }
    }
}

impl AnySolver {
    /// Factorises `jac` and keeps the factors ([`BandedSolver::factorize`]).
    pub fn factorize(&mut self, jac: &BlockJacobian) -> Result<(), LinearError> {
        match self {
            Self::Sparse(s) => s.factorize(jac),
            Self::Banded(s) => s.factorize(jac),
        }
    }

    /// Solves with the kept factors ([`BandedSolver::solve_factored`]).
    pub fn solve_factored(&self, b: &mut [f64]) -> Result<(), LinearError> {
        match self {
            Self::Sparse(s) => s.solve_factored(b),
            Self::Banded(s) => s.solve_factored(b),
        }
    }

    /// The kind of this solver.
    pub fn kind(&self) -> LinearSolverKind {
        match self {
            Self::Sparse(_) => LinearSolverKind::SparseLu,
            Self::Banded(_) => LinearSolverKind::Banded,
        }
    }
}

impl BlockSolver for AnySolver {
    fn solve(&mut self, jac: &BlockJacobian, b: &mut [f64]) -> Result<(), LinearError> {
        match self {
            Self::Sparse(s) => s.solve(jac, b),
            Self::Banded(s) => s.solve(jac, b),
        }
    }
}

/// Visits every structural entry (row, column, value) of the block Jacobian in the row order
/// [E₀; E₁ … E_M; B_f] (shared by both solvers).
pub(crate) fn for_each_entry(jac: &BlockJacobian, mut f: impl FnMut(usize, usize, f64)) {
    use crate::transcription::NY;
    let m = jac.n_intervals();
    for i in 0..6 {
        f(i, i, 1.0);
    }
    for k in 1..=m {
        let row0 = 6 + NY * (k - 1);
        for r in 0..NY {
            for c in 0..NY {
                f(row0 + r, NY * (k - 1) + c, jac.lower[k - 1][(r, c)]);
            }
            for c in 0..NY {
                f(row0 + r, NY * k + c, jac.upper[k - 1][(r, c)]);
            }
        }
    }
    let row0 = 6 + NY * m;
    for r in 0..6 {
        for c in 0..NY {
            f(row0 + r, NY * m + c, jac.terminal[(r, c)]);
        }
    }
}
