//! The finite-difference transcription of §5.1 (corrected, report-notes.md): unknowns
//! Y = (y₀, …, y_M), y = (r, V, p_r, p_V) ∈ R¹², equations
//!
//! ```text
//! E₀   = x(t₀) − x₀                                          (6 rows, eq. 6)
//! E_k  = y_k − y_{k−1} − h_k f(t_{k−1/2}, (y_k + y_{k−1})/2),  k = 1..M   (12 rows each, eq. 5)
//! E_M+ = B_f(y_M): the six terminal conditions (TerminalConditions)      (6 rows, eq. 7)
//! ```
//!
//! 12(M+1) equations in 12(M+1) unknowns. REPORT TYPO (known, report-notes.md): eqs. (4)–(5)
//! print the midpoint as (y_k − y_{k−1})/2 and k = 1..M−1. Steps h_k are non-uniform so that
//! staging times fall on nodes (§6.1, end): each phase gets its own uniform step.
//!
//! # Jacobian blocks
//! With J = ∂f/∂y at the interval midpoint, ∂E_k/∂y_{k−1} = −I − (h_k/2) J and
//! ∂E_k/∂y_k = I − (h_k/2) J, so one 12×12 J per interval is needed, obtained either by
//! central finite differences of f (the report's choice, §5.2) or by forward-mode AD. The AD
//! block is one pass of f in `HyperDualSVec64<9, 6>` (`costate::rhs_jacobian_hyperdual`):
//! ε₁ carries the derivatives with respect to y (through the α root via one dual Newton
//! correction, [`crate::control`]), ε₂ those of the AD costate with respect to x, and the 9 × 6
//! mixed part is ∂p'/∂y. It replaced nested duals (`DualVec<DualSVec64<9>, 6>` inside a
//! `DualSVec64<9>` pass of f; kept as the test reference), which compute the same numbers
//! (test `hyperdual_jacobian_equals_nested_dual_jacobian`, 1e-12 relative) with 41 % more
//! instructions per block (`docs/benchmarks.md`). The terminal block is the mode's analytic
//! 6×12 Jacobian.
//!
//! The AD Jacobian seeds only the 9 variables f depends on non-trivially, (r, V, p_V): p_r
//! enters H only through p_rᵀV (eq. 21), and neither the control (1_b and α from p_V,
//! eqs. 33–34) nor λ_qα (eq. 40, from ∂H/∂α) involve it, so ∂f/∂p_r is exactly [0; 0; 0; −I]
//! (the p_V' rows of eq. 23) and is filled in analytically (test
//! `ad_jacobian_reduced_seed_matches_full_seed`, against the 12-direction seed).

use crate::control::AlphaHint;
use crate::costate::rhs_hinted;
use crate::dynamics::EndoModel;
use crate::error::EndoError;
use ascent_modes::{Terminal, TerminalConditions};
use nalgebra::{SMatrix, SVector};
#[cfg(test)]
use num_dual::{DualSVec64, jacobian};
use std::cell::Cell;

/// Dimension of y.
pub const NY: usize = 12;
/// 12×12 block.
pub type Block = SMatrix<f64, NY, NY>;

/// How ∂f/∂y is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JacobianMethod {
    /// Central differences of f (report §5.2), relative step [`FD_REL_STEP`].
    FiniteDifference,
    /// Forward-mode AD with num-dual.
    ForwardAd,
}

/// Relative step of the central differences: δ_j = FD_REL_STEP·(1 + |y_j|).
pub const FD_REL_STEP: f64 = 1e-6;

/// A node density tied to mission time: `density_ratio` times more nodes per second before
/// `dense_until_s` than after it (the atmospheric part of the ascent, where the costate rates
/// vary fastest, against the near-vacuum part). Because it is tied to mission time, not to
/// the mesh's own [t₀, t_f], the nodes of consecutive closed-loop cycles move by about the
/// one-second shift of t₀, as on a uniform mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshGrading {
    /// End of the dense part, mission s.
    /// ```text
    /// finite
    /// ```
    pub dense_until_s: f64,
    /// Nodes per second in the dense part / in the rest.
    /// ```text
    /// finite, >= 1
    /// ```
    pub density_ratio: f64,
}

impl MeshGrading {
    /// ∫ density dt over [a_s, b_s].
    fn weight(&self, a_s: f64, b_s: f64) -> f64 {
        let split = self.dense_until_s.clamp(a_s, b_s);
        (split - a_s) * self.density_ratio + (b_s - split)
    }

    /// The time in [a_s, b_s] at which ∫_a density = `w` (0 ≤ w ≤ weight(a, b)).
    fn time_at_weight(&self, a_s: f64, b_s: f64, w: f64) -> f64 {
        let split = self.dense_until_s.clamp(a_s, b_s);
        let w_dense = (split - a_s) * self.density_ratio;
        let t = if w <= w_dense { a_s + w / self.density_ratio } else { split + (w - w_dense) };
        t.clamp(a_s, b_s)
    }

    fn validate(&self) -> Result<(), EndoError> {
        if !self.dense_until_s.is_finite() {
            return Err(EndoError::InvalidParameter {
                name: "mesh grading dense_until_s",
                value: self.dense_until_s,
                allowed: "finite",
            });
        }
        if !(self.density_ratio.is_finite() && self.density_ratio >= 1.0) {
            return Err(EndoError::InvalidParameter {
                name: "mesh grading density_ratio",
                value: self.density_ratio,
                allowed: "finite, >= 1",
            });
        }
        Ok(())
    }
}

/// The time mesh t₀ < … < t_M (nd time), staging times on nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    t_nd: Vec<f64>,
}

impl Mesh {
    /// A mesh of `n_intervals` intervals on [t0_s, tf_s] (mission seconds) with every staging
    /// time of `model` inside (t0, tf) on a node; each phase piece gets a share of the intervals
    /// proportional to its duration (at least one).
    pub fn new(
        model: &EndoModel,
        t0_s: f64,
        tf_s: f64,
        n_intervals: usize,
    ) -> Result<Self, EndoError> {
        Self::graded(model, t0_s, tf_s, n_intervals, None)
    }

    /// As [`Mesh::new`], with the node density of `grading` (`None`: uniform in each phase
    /// piece): each piece gets a share of the intervals proportional to its ∫ density dt, and
    /// its nodes equidistribute ∫ density dt.
    pub fn graded(
        model: &EndoModel,
        t0_s: f64,
        tf_s: f64,
        n_intervals: usize,
        grading: Option<&MeshGrading>,
    ) -> Result<Self, EndoError> {
        if let Some(g) = grading {
            g.validate()?;
        }
        let uniform = MeshGrading { dense_until_s: f64::NEG_INFINITY, density_ratio: 1.0 };
        let g = grading.unwrap_or(&uniform);
        if !(t0_s.is_finite() && tf_s.is_finite() && tf_s > t0_s) {
            return Err(EndoError::InvalidParameter {
                name: "final time (s) (must exceed the initial time)",
                value: tf_s,
                allowed: "finite, > t0",
            });
        }
        let mut breaks = vec![t0_s];
        breaks.extend(model.staging_times_s().into_iter().filter(|&s| s > t0_s && s < tf_s));
        breaks.push(tf_s);
        let pieces = breaks.len() - 1;
        if n_intervals < pieces.max(2) {
            return Err(EndoError::InvalidParameter {
                name: "number of intervals",
                value: n_intervals as f64,
                allowed: ">= max(2, number of phase pieces)",
            });
        }
        let weight = |i: usize| g.weight(breaks[i], breaks[i + 1]);
        let total = g.weight(t0_s, tf_s);
        let mut counts: Vec<usize> = (0..pieces)
            .map(|i| ((weight(i) / total * n_intervals as f64).round() as usize).max(1))
            .collect();
        // Adjust to the exact total on the longest pieces.
        while counts.iter().sum::<usize>() != n_intervals {
            let sum: usize = counts.iter().sum();
            let imax = (0..pieces)
                .max_by(|&a, &b| {
                    let la = weight(a) / counts[a] as f64;
                    let lb = weight(b) / counts[b] as f64;
                    if sum < n_intervals { la.total_cmp(&lb) } else { lb.total_cmp(&la) }
                })
                .unwrap_or(0);
            if sum < n_intervals {
                counts[imax] += 1;
            } else if counts[imax] > 1 {
                counts[imax] -= 1;
            } else {
                break;
            }
        }
        let sc = model.scales();
        let mut t = vec![sc.nd_time(t0_s)];
        for i in 0..pieces {
            let (a, b) = (breaks[i], breaks[i + 1]);
            let w = weight(i);
            for j in 1..=counts[i] {
                // The uniform formula exactly as before grading existed (bit-identical meshes).
                let tj = if g.density_ratio == 1.0 {
                    a + (b - a) * j as f64 / counts[i] as f64
                } else if j == counts[i] {
                    b
                } else {
                    g.time_at_weight(a, b, w * j as f64 / counts[i] as f64)
                };
                t.push(sc.nd_time(tj));
            }
        }
        Ok(Self { t_nd: t })
    }

    /// A mesh with the given increasing node times (nd; the free-t_f system stretches the
    /// last piece of a [`Mesh::new`] mesh, [`crate::bordered`]).
    pub(crate) fn from_times_nd(t_nd: Vec<f64>) -> Self {
        Self { t_nd }
    }

    /// Node times, nd.
    pub fn times_nd(&self) -> &[f64] {
        &self.t_nd
    }

    /// Number of intervals M.
    pub fn n_intervals(&self) -> usize {
        self.t_nd.len() - 1
    }
}

/// The Newton Jacobian ∂E/∂Y in block form (E₀'s block is [I 0] and is implicit).
#[derive(Debug, Clone)]
pub struct BlockJacobian {
    /// ∂E_k/∂y_{k−1}, k = 1..M (index k−1).
    pub lower: Vec<Block>,
    /// ∂E_k/∂y_k, k = 1..M (index k−1).
    pub upper: Vec<Block>,
    /// ∂B_f/∂y_M.
    pub terminal: SMatrix<f64, 6, NY>,
}

impl BlockJacobian {
    /// Number of intervals M.
    pub fn n_intervals(&self) -> usize {
        self.lower.len()
    }

    /// y = J·x (for tests and residual checks).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let m = self.n_intervals();
        let mut out = vec![0.0; NY * (m + 1)];
        out[..6].copy_from_slice(&x[..6]);
        for k in 1..=m {
            let a = SVector::<f64, NY>::from_column_slice(&x[NY * (k - 1)..NY * k]);
            let c = SVector::<f64, NY>::from_column_slice(&x[NY * k..NY * (k + 1)]);
            let e = self.lower[k - 1] * a + self.upper[k - 1] * c;
            out[6 + NY * (k - 1)..6 + NY * k].copy_from_slice(e.as_slice());
        }
        let ym = SVector::<f64, NY>::from_column_slice(&x[NY * m..]);
        let t = self.terminal * ym;
        out[6 + NY * m..].copy_from_slice(t.as_slice());
        out
    }
}

/// The α roots of the last residual evaluation at each interval midpoint: where the next
/// evaluation looks for its root ([`crate::control`], "Starting from the previous root").
/// Written by [`FdSystem::residual`], read by the Jacobians; one per interval.
#[derive(Debug, Default)]
pub struct AlphaHints(Vec<Cell<Option<AlphaHint>>>);

impl AlphaHints {
    /// No hints yet for `n_intervals` intervals.
    pub fn new(n_intervals: usize) -> Self {
        Self(vec![Cell::new(None); n_intervals])
    }

    /// Hints given per interval (e.g. a previous solution's, re-meshed).
    pub fn from_vec(hints: Vec<Option<AlphaHint>>) -> Self {
        Self(hints.into_iter().map(Cell::new).collect())
    }

    /// The current hints, one per interval.
    pub fn to_vec(&self) -> Vec<Option<AlphaHint>> {
        self.0.iter().map(Cell::get).collect()
    }

    pub(crate) fn get(&self, i: usize) -> Option<AlphaHint> {
        self.0.get(i).and_then(Cell::get)
    }

    fn set(&self, i: usize, h: Option<AlphaHint>) {
        if let Some(c) = self.0.get(i) {
            c.set(h);
        }
    }
}

/// The finite-difference system E(Y) = 0 of one fixed-final-time problem.
pub struct FdSystem<'a, TC: TerminalConditions + ?Sized> {
    /// Dynamics.
    pub model: &'a EndoModel,
    /// Mesh.
    pub mesh: &'a Mesh,
    /// Initial nd state (r, V).
    pub x0: [f64; 6],
    /// Terminal conditions B_f.
    pub terminal: &'a TC,
    /// α-root hints per interval (`None`: every root from the full bracket [0, Φ]).
    pub alpha_hints: Option<&'a AlphaHints>,
}

impl<TC: TerminalConditions + ?Sized> FdSystem<'_, TC> {
    /// Number of unknowns 12(M+1).
    pub fn n_unknowns(&self) -> usize {
        NY * (self.mesh.n_intervals() + 1)
    }

    fn node(y: &[f64], k: usize) -> [f64; NY] {
        std::array::from_fn(|i| y[NY * k + i])
    }

    fn midpoint(y: &[f64], k: usize) -> [f64; NY] {
        std::array::from_fn(|i| 0.5 * (y[NY * (k - 1) + i] + y[NY * k + i]))
    }

    fn hint(&self, k: usize) -> Option<AlphaHint> {
        self.alpha_hints.and_then(|h| h.get(k - 1))
    }

    fn t_mid(&self, k: usize) -> (f64, f64) {
        let t = self.mesh.times_nd();
        (0.5 * (t[k - 1] + t[k]), t[k] - t[k - 1])
    }

    /// E(Y) into `out` (length 12(M+1)). With a wrong length of `y` or `out`, `out` is filled
    /// with NaN (never a panic); Newton then stops with [`crate::Termination::NonFinite`].
    pub fn residual(&self, y: &[f64], out: &mut [f64]) {
        let m = self.mesh.n_intervals();
        if y.len() != self.n_unknowns() || out.len() != self.n_unknowns() {
            out.fill(f64::NAN);
            return;
        }
        for i in 0..6 {
            out[i] = y[i] - self.x0[i];
        }
        for k in 1..=m {
            let (tm, h) = self.t_mid(k);
            let ev = rhs_hinted(self.model, tm, &Self::midpoint(y, k), self.hint(k).as_ref());
            if let Some(h) = self.alpha_hints {
                h.set(k - 1, ev.control.root);
            }
            let f = ev.dy;
            for i in 0..NY {
                out[6 + NY * (k - 1) + i] = y[NY * k + i] - y[NY * (k - 1) + i] - h * f[i];
            }
        }
        let b = self.terminal.residual(&terminal_of(&Self::node(y, m)));
        out[6 + NY * m..].copy_from_slice(b.as_slice());
    }

    /// ∂f/∂y at one point.
    pub fn rhs_jacobian(&self, t_nd: f64, y: &[f64; NY], method: JacobianMethod) -> Block {
        self.rhs_jacobian_hinted(t_nd, y, method, None)
    }

    fn rhs_jacobian_hinted(
        &self,
        t_nd: f64,
        y: &[f64; NY],
        method: JacobianMethod,
        hint: Option<AlphaHint>,
    ) -> Block {
        block_rate_jacobian(self.model, t_nd, y, method, hint.as_ref()).0
    }

    /// The same ∂f/∂y as [`JacobianMethod::ForwardAd`] (one hyper-dual pass) by nested duals:
    /// `DualSVec64<9>` through f, whose AD costate then runs in `DualVec<DualSVec64<9>, 6>`
    /// (the previous production path; reference of test
    /// `hyperdual_jacobian_equals_nested_dual_jacobian`).
    #[cfg(test)]
    pub(crate) fn rhs_jacobian_nested9(
        &self,
        t_nd: f64,
        y: &[f64; NY],
        hint: Option<AlphaHint>,
    ) -> Block {
        use crate::costate::SEEDED;
        let yv = SVector::<f64, 9>::from_fn(|i, _| y[SEEDED[i]]);
        let (_, j9) = jacobian(
            |yd: SVector<DualSVec64<9>, 9>| {
                let mut ya: [DualSVec64<9>; NY] =
                    std::array::from_fn(|i| DualSVec64::from_re(y[i]));
                for (i, &c) in SEEDED.iter().enumerate() {
                    ya[c] = yd[i];
                }
                SVector::from(rhs_hinted(self.model, t_nd, &ya, hint.as_ref()).dy)
            },
            &yv,
        );
        let mut j = Block::zeros();
        for (i, &c) in SEEDED.iter().enumerate() {
            j.set_column(c, &j9.column(i));
        }
        // ∂p_V'/∂p_r = −I (eq. 23: p_V' = −p_r − ∂(p_Vᵀ V')/∂V).
        for i in 0..3 {
            j[(9 + i, 6 + i)] = -1.0;
        }
        j
    }

    /// Forward-AD ∂f/∂y seeding all 12 components (reference for the reduced seed).
    #[cfg(test)]
    pub(crate) fn rhs_jacobian_ad12(&self, t_nd: f64, y: &[f64; NY]) -> Block {
        {
            {
                let yv = SVector::<f64, NY>::from_column_slice(y);
                let (_, j) = jacobian(
                    |yd: SVector<DualSVec64<NY>, NY>| {
                        let ya: [DualSVec64<NY>; NY] = std::array::from_fn(|i| yd[i]);
                        SVector::from(rhs_hinted(self.model, t_nd, &ya, None).dy)
                    },
                    &yv,
                );
                j
            }
        }
    }

    /// The block Jacobian ∂E/∂Y at Y (NaN blocks if `y` has the wrong length).
    pub fn jacobian(&self, y: &[f64], method: JacobianMethod) -> BlockJacobian {
        self.jacobian_and_midpoint_rates(y, method).0
    }

    /// [`Self::jacobian`] and f at the interval midpoints (the values the AD pass computes
    /// anyway; empty for a wrong length of `y`). The blocks are computed one after the other:
    /// spreading the 30 blocks over two rayon threads was measured slower on the bench machine
    /// (0.89–0.99 ms against 0.82–0.88 ms per graded t = 5 s cycle, alternating runs), the
    /// thread wake-ups costing more than the ≈ 0.2 ms of block arithmetic they share.
    pub fn jacobian_and_midpoint_rates(
        &self,
        y: &[f64],
        method: JacobianMethod,
    ) -> (BlockJacobian, Vec<[f64; NY]>) {
        let m = self.mesh.n_intervals();
        if y.len() != self.n_unknowns() {
            let nan = Block::from_element(f64::NAN);
            let jac = BlockJacobian {
                lower: vec![nan; m],
                upper: vec![nan; m],
                terminal: SMatrix::<f64, 6, NY>::from_element(f64::NAN),
            };
            return (jac, Vec::new());
        }
        let mut lower = Vec::with_capacity(m);
        let mut upper = Vec::with_capacity(m);
        let mut rates = Vec::with_capacity(m);
        for k in 1..=m {
            let (tm, h) = self.t_mid(k);
            let hint = self.hint(k);
            let (j, f) =
                block_rate_jacobian(self.model, tm, &Self::midpoint(y, k), method, hint.as_ref());
            let j = j * (0.5 * h);
            lower.push(-Block::identity() - j);
            upper.push(Block::identity() - j);
            rates.push(f);
        }
        let terminal = self.terminal.jacobian(&terminal_of(&Self::node(y, m)));
        (BlockJacobian { lower, upper, terminal }, rates)
    }
}

/// ∂f/∂y and f at one point: forward-mode AD in one hyper-dual pass (seeding (r, V, p_V),
/// ∂f/∂p_r analytic, module doc and [`crate::costate::rhs_jacobian_hyperdual`]), or central
/// differences of f (report §5.2) with relative step [`FD_REL_STEP`].
fn block_rate_jacobian(
    model: &EndoModel,
    t_nd: f64,
    y: &[f64; NY],
    method: JacobianMethod,
    hint: Option<&AlphaHint>,
) -> (Block, [f64; NY]) {
    match method {
        JacobianMethod::ForwardAd => crate::costate::rhs_jacobian_hyperdual(model, t_nd, y, hint),
        JacobianMethod::FiniteDifference => {
            let mut j = Block::zeros();
            for c in 0..NY {
                let d = FD_REL_STEP * (1.0 + y[c].abs());
                let mut yp = *y;
                let mut ym = *y;
                yp[c] += d;
                ym[c] -= d;
                let fp = rhs_hinted(model, t_nd, &yp, hint).dy;
                let fm = rhs_hinted(model, t_nd, &ym, hint).dy;
                for r in 0..NY {
                    j[(r, c)] = (fp[r] - fm[r]) / (2.0 * d);
                }
            }
            (j, rhs_hinted(model, t_nd, y, hint).dy)
        }
    }
}

/// The [`Terminal`] of a node vector.
pub fn terminal_of(y: &[f64; NY]) -> Terminal {
    Terminal::from_vector(&SVector::<f64, NY>::from_column_slice(y))
}
