//! Dedicated elimination of the staircase structure (§5.3, Figs. 5–6): banded Gaussian
//! elimination with row partial pivoting (the algorithm of LAPACK `dgbtf2`/`dgbtrs`, written
//! for our band).
//!
//! # Structure and algorithm
//! With the rows ordered [E₀ (6); E₁ (12); …; E_M (12); B_f (6)] and the unknowns
//! [y₀; …; y_M], row 6 + 12(k−1) + i of E_k touches columns 12(k−1) … 12k + 11, so every entry
//! satisfies −17 ≤ col − row ≤ 17: a band matrix with k_l = k_u = 17 (E₀ and B_f lie inside
//! it). Gaussian elimination with partial pivoting among the k_l rows below the diagonal keeps
//! L inside the lower band and lets U fill to k_l + k_u = 34 super-diagonals. Storage is
//! (2k_l + k_u + 1)·n = 52·12(M+1) numbers; work ≈ 2 n k_l (k_l + k_u) ≈ 21,000·(M+1) flops —
//! linear in M, like the report's block procedure, which it replaces: instead of packing
//! "partially reduced" blocks (Ref. 22's Fig. 6) we let the band storage hold them.
//!
//! # Stability caveats
//! Partial pivoting within the band is the standard, backward-stable-in-practice choice for
//! band systems (growth factor bounded by 2^(k_l+k_u) in theory, small in practice). Unlike a
//! condensing (single-shooting-like) elimination of the defect recursion, it never forms
//! products of the interval transition matrices, so long or unstable arcs do not amplify
//! rounding errors through Φ_M ⋯ Φ_1. Row ordering matters: E₀ first makes the initial-state
//! columns pivot on the identity rows.

use super::{BlockSolver, LinearError, for_each_entry};
use crate::transcription::{BlockJacobian, NY};

/// Lower bandwidth of the staircase.
pub const KL: usize = 17;
/// Upper bandwidth of the staircase (before fill-in).
pub const KU: usize = 17;
const KV: usize = KL + KU;
const LDAB: usize = 2 * KL + KU + 1;

/// Banded LU solver (module doc). Keeps its work arrays between calls, and its last LU
/// factors for [`Self::solve_factored`] (chord Newton, [`crate::newton`]).
#[derive(Debug, Default, Clone)]
pub struct BandedSolver {
    ab: Vec<f64>,
    ipiv: Vec<usize>,
    /// Order of the factorised matrix (0: no valid factors).
    n: usize,
}

impl BandedSolver {
    /// An empty solver.
    pub fn new() -> Self {
        Self::default()
    }

    #[inline]
    fn at(i: usize, j: usize) -> usize {
        j * LDAB + KV + i - j
    }

    fn factor(&mut self, n: usize) -> Result<(), LinearError> {
        let ab = &mut self.ab;
        let mut ju = 0usize;
        for j in 0..n {
            let km = KL.min(n - 1 - j);
            let mut p = j;
            let mut best = ab[Self::at(j, j)].abs();
            for i in j + 1..=j + km {
                let v = ab[Self::at(i, j)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.ipiv[j] = p;
            if best == 0.0 || !best.is_finite() {
                return Err(LinearError::Singular { column: j });
            }
            ju = ju.max((p + KU).min(n - 1));
            if p != j {
                for c in j..=ju {
                    ab.swap(Self::at(p, c), Self::at(j, c));
                }
            }
            let inv = 1.0 / ab[Self::at(j, j)];
            // Column j below the diagonal (rows j+1..=j+km) is contiguous in the band storage,
            // as is the same row range of every later column c: slices, no index arithmetic.
            let lo = Self::at(j + 1, j);
            ab[lo..lo + km].iter_mut().for_each(|v| *v *= inv);
            for c in j + 1..=ju {
                let u = ab[Self::at(j, c)];
                if u != 0.0 {
                    let (head, tail) = ab.split_at_mut(c * LDAB);
                    let l = &head[lo..lo + km];
                    let t0 = Self::at(j + 1, c) - c * LDAB;
                    for (x, &li) in tail[t0..t0 + km].iter_mut().zip(l) {
                        *x -= li * u;
                    }
                }
            }
        }
        Ok(())
    }

    fn substitute(&self, n: usize, b: &mut [f64]) {
        let ab = &self.ab;
        // Forward: L y = P b (unit lower band, column-oriented, contiguous column slices).
        for j in 0..n {
            let p = self.ipiv[j];
            if p != j {
                b.swap(p, j);
            }
            let bj = b[j];
            let km = KL.min(n - 1 - j);
            if bj != 0.0 && km > 0 {
                let lo = Self::at(j + 1, j);
                for (x, &l) in b[j + 1..j + 1 + km].iter_mut().zip(&ab[lo..lo + km]) {
                    *x -= l * bj;
                }
            }
        }
        // Backward: U x = y (upper band of width KV, column-oriented).
        for j in (0..n).rev() {
            b[j] /= ab[Self::at(j, j)];
            let bj = b[j];
            let i0 = j.saturating_sub(KV);
            if bj != 0.0 && i0 < j {
                let lo = Self::at(i0, j);
                for (x, &u) in b[i0..j].iter_mut().zip(&ab[lo..lo + (j - i0)]) {
                    *x -= u * bj;
                }
            }
        }
    }
}

impl BandedSolver {
    /// LU-factorises `jac` and keeps the factors (the work arrays are reused, no allocation
    /// after the first call of a size).
    pub fn factorize(&mut self, jac: &BlockJacobian) -> Result<(), LinearError> {
        let n = NY * (jac.n_intervals() + 1);
        self.n = 0;
        self.ab.clear();
        self.ab.resize(LDAB * n, 0.0);
        self.ipiv.clear();
        self.ipiv.resize(n, 0);
        let ab = &mut self.ab;
        for_each_entry(jac, |i, j, v| ab[Self::at(i, j)] = v);
        self.factor(n)?;
        self.n = n;
        Ok(())
    }

    /// Solves with the factors of the last successful [`Self::factorize`]; `b` is overwritten
    /// with x. Error if there are no factors or `b` has another size.
    pub fn solve_factored(&self, b: &mut [f64]) -> Result<(), LinearError> {
        if self.n == 0 || b.len() != self.n {
            return Err(LinearError::Dimension { expected: self.n, got: b.len() });
        }
        self.substitute(self.n, b);
        Ok(())
    }
}

impl BlockSolver for BandedSolver {
    fn solve(&mut self, jac: &BlockJacobian, b: &mut [f64]) -> Result<(), LinearError> {
        let n = NY * (jac.n_intervals() + 1);
        if b.len() != n {
            return Err(LinearError::Dimension { expected: n, got: b.len() });
        }
        self.factorize(jac)?;
        self.solve_factored(b)
    }
}
