//! The analytical multiple-shooting system s(z) = 0 (§7.6–7.7 eqs. 22–33, §7.8 eqs. 36–37, §8
//! eq. 13), generalised to any sequence of fixed burns and free coasts ending in a free burn,
//! with its analytic Jacobian. Non-dimensional throughout.
//!
//! # Unknowns z (M arcs, C of them coasts)
//! ```text
//! z = ( p_r(τ₀), p_V(τ₀)            6      initial costate (λ₀ of eq. 24, physical form)
//!       y_k = (r, V, p_r, p_V)⁺     12(M−1) node at the start of arc k = 1 … M−1 (y_MECO⁺, y_OMS⁺)
//!       z_c                          C      coast parameters, t_c = (t_max/2)(1 + sin z_c) (eq. 36)
//!       t_f                          1      duration of the final (free) burn )
//! ```
//! # Residuals s(z)
//! ```text
//! s_cont,k = y_end(arc k) − y_{k+1}                     12(M−1)  continuity (eqs. 22–23, 25–28)
//! s_sw,c   = (1 + sin z_c) H₀(y_{c+1}),                  C        switching at each coast end
//!            H₀ = p_rᵀV − ω²p_Vᵀr = −ω²λᵀx              (eq. 14 ⇔ eq. 29, with eq. 37)
//! s₆       = TerminalConditions(y_end(arc M−1))         6        insertion + transversality (eq. 32)
//! s₇       = ‖p_r(τ₀)‖² + ω₀²‖p_V(τ₀)‖² − 1             1        normalisation replacing H(τ_f) = 0 (§8 eq. 13)
//! ```
//! For burn–coast–burn (M = 3, C = 1) this is the report's 32 × 32 system.
//!
//! # Why s₇ replaces H(τ_f) = 0 (§8)
//! H(τ_f) = 0 (eq. 33) mixes terms five orders of magnitude apart. By §8 Property 1 any
//! solution of the other 31 conditions with H₀(τ_f) + A_T(τ_f)‖p_V(τ_f)‖ > 0 becomes one with
//! H(τ_f) = 0 after scaling the costate (and the cost) by a positive constant, so only the scale
//! of the costate is left free; Property 2 shows that this positivity holds automatically under
//! Assumptions 1–2, and Property 3 concludes that H(τ_f) = 0 need not be enforced. We fix the
//! free scale with eq. (13), which the report recommends "when the linear gravity
//! approximation is used": ‖p_r‖² + ω²‖p_V‖² is constant on a linear-gravity arc, so the
//! normalisation is written at τ₀ (with the first arc's ω), where its Jacobian row touches only
//! the six initial-costate unknowns; eq. (12) ‖p_V(τ_f)‖² = c₇ would couple the row to the
//! whole chain. The solution reports κ₀ = H₀(τ_f) + A_T‖p_V(τ_f)‖ so the positivity required by
//! Property 1 is checked, not assumed.
//!
//! The switching condition is written on the unknown node y_{c+1} (as eq. 29 uses y_OMS⁺),
//! with the ω of the burn that follows the coast.

use crate::burn::{ArcMap, BurnModel};
use crate::coast::CoastModel;
use crate::dogleg::NonlinearSystem;
use crate::error::ExoError;
use crate::node::{M12, Y, block, pack};
use ascent_modes::{Terminal, TerminalConditions};
use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector3};
use std::cell::RefCell;

/// A non-dimensional arc of the shooting problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum NdArc {
    /// Burn, with its fixed duration (None = the free final burn).
    Burn { model: BurnModel, fixed: Option<f64> },
    /// Coast.
    Coast(CoastModel),
}

impl NdArc {
    /// The arc's Schuler rate ω.
    pub(crate) fn omega(&self) -> f64 {
        match self {
            NdArc::Burn { model, .. } => model.omega,
            NdArc::Coast(c) => c.omega,
        }
    }

    /// Propagates y0 over duration t.
    pub(crate) fn propagate(&self, y0: &Y, t: f64, partials: bool) -> Result<ArcMap, ExoError> {
        match self {
            NdArc::Burn { model, .. } => model.propagate(y0, t, partials),
            NdArc::Coast(c) => c.propagate(y0, t, partials),
        }
    }
}

/// Where each unknown and residual lives.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    /// Number of arcs M.
    pub n_arcs: usize,
    /// Index in z of each coast's parameter (None for burns).
    pub coast_param: Vec<Option<usize>>,
    /// Residual row of each coast's switching condition.
    pub switch_row: Vec<Option<usize>>,
    /// Total unknowns = residuals.
    pub n: usize,
}

impl Layout {
    pub(crate) fn new(arcs: &[NdArc]) -> Self {
        let m = arcs.len();
        let mut next = 6 + 12 * (m - 1);
        let mut row = 12 * (m - 1);
        let mut coast_param = Vec::with_capacity(m);
        let mut switch_row = Vec::with_capacity(m);
        for arc in arcs {
            if matches!(arc, NdArc::Coast(_)) {
                coast_param.push(Some(next));
                switch_row.push(Some(row));
                next += 1;
                row += 1;
            } else {
                coast_param.push(None);
                switch_row.push(None);
            }
        }
        Self { n_arcs: m, coast_param, switch_row, n: next + 1 }
    }
    /// Column of node k (k ≥ 1).
    pub(crate) fn node(&self, k: usize) -> usize {
        6 + 12 * (k - 1)
    }
    /// Column of the final burn duration.
    pub(crate) fn t_final(&self) -> usize {
        self.n - 1
    }
    /// First terminal-condition row.
    pub(crate) fn terminal_row(&self) -> usize {
        self.n - 7
    }
}

/// The multiple-shooting system for one set of ω and n_sub per arc.
pub(crate) struct Shooting<'a> {
    pub r0: Vector3<f64>,
    pub v0: Vector3<f64>,
    pub arcs: Vec<NdArc>,
    pub layout: Layout,
    pub mode: &'a dyn TerminalConditions,
    /// z of the last residual evaluation and the (start, end) radius of each arc there: the ω
    /// update after a converged pass ([`crate::solver::omegas_at`]) reads them instead of
    /// propagating every arc again.
    last_radii: RefCell<Option<RadiiAt>>,
}

/// A z and the (start, end) radius of each arc there.
type RadiiAt = (DVector<f64>, Vec<(f64, f64)>);

/// One arc as evaluated at a given z.
pub(crate) struct ArcEval {
    pub y0: Y,
    pub duration: f64,
    pub map: ArcMap,
}

impl<'a> Shooting<'a> {
    pub(crate) fn new(
        r0: Vector3<f64>,
        v0: Vector3<f64>,
        arcs: Vec<NdArc>,
        mode: &'a dyn TerminalConditions,
    ) -> Self {
        let layout = Layout::new(&arcs);
        Self { r0, v0, arcs, layout, mode, last_radii: RefCell::new(None) }
    }

    /// (start, end) radius of each arc at z, from the last residual evaluation when it was at
    /// this z, else by evaluating the arcs.
    pub(crate) fn arc_radii(&self, z: &DVector<f64>) -> Result<Vec<(f64, f64)>, ExoError> {
        if let Some((zc, radii)) = &*self.last_radii.borrow()
            && zc == z
        {
            return Ok(radii.clone());
        }
        Ok(Self::radii(&self.evaluate(z, false)?))
    }

    fn radii(ev: &[ArcEval]) -> Vec<(f64, f64)> {
        ev.iter().map(|e| (block(&e.y0, 0).norm(), block(&e.map.y1, 0).norm())).collect()
    }

    /// Start node of arc k.
    pub(crate) fn start_node(&self, z: &DVector<f64>, k: usize) -> Y {
        if k == 0 {
            let pr = Vector3::new(z[0], z[1], z[2]);
            let pv = Vector3::new(z[3], z[4], z[5]);
            pack(&self.r0, &self.v0, &pr, &pv)
        } else {
            Y::from_iterator(z.rows(self.layout.node(k), 12).iter().copied())
        }
    }

    /// Duration of arc k and its derivative w.r.t. its parameter (column) if any.
    pub(crate) fn duration(&self, z: &DVector<f64>, k: usize) -> (f64, Option<(usize, f64)>) {
        match &self.arcs[k] {
            NdArc::Burn { fixed: Some(t), .. } => (*t, None),
            NdArc::Burn { fixed: None, .. } => {
                (z[self.layout.t_final()], Some((self.layout.t_final(), 1.0)))
            }
            NdArc::Coast(c) => {
                let col = self.layout.coast_param[k].unwrap_or(0);
                let (t, dt) = c.duration(z[col]);
                (t, Some((col, dt)))
            }
        }
    }

    /// Evaluates every arc.
    pub(crate) fn evaluate(
        &self,
        z: &DVector<f64>,
        partials: bool,
    ) -> Result<Vec<ArcEval>, ExoError> {
        (0..self.layout.n_arcs)
            .map(|k| {
                let y0 = self.start_node(z, k);
                let (duration, _) = self.duration(z, k);
                let map = self.arcs[k].propagate(&y0, duration, partials).map_err(|e| match e {
                    ExoError::MassDepleted { mass_kg, .. } => {
                        ExoError::MassDepleted { arc: k, mass_kg }
                    }
                    other => other,
                })?;
                Ok(ArcEval { y0, duration, map })
            })
            .collect()
    }

    pub(crate) fn terminal(y: &Y) -> Terminal {
        Terminal { r: block(y, 0), v: block(y, 1), p_r: block(y, 2), p_v: block(y, 3) }
    }

    /// H₀ = p_rᵀV − ω²p_Vᵀr (§7.3 eq. 10 without thrust) and its gradient w.r.t. the node.
    pub(crate) fn h0(y: &Y, omega: f64) -> (f64, Y) {
        let (r, v, pr, pv) = (block(y, 0), block(y, 1), block(y, 2), block(y, 3));
        let w2 = omega * omega;
        (pr.dot(&v) - w2 * pv.dot(&r), pack(&(-w2 * pv), &pr, &v, &(-w2 * r)))
    }

    /// s(z).
    pub(crate) fn residual_checked(&self, z: &DVector<f64>) -> Result<DVector<f64>, ExoError> {
        let ev = self.evaluate(z, false)?;
        let l = &self.layout;
        let m = l.n_arcs;
        let mut s = DVector::zeros(l.n);
        for k in 0..m - 1 {
            let d = ev[k].map.y1 - self.start_node(z, k + 1);
            s.rows_mut(12 * k, 12).copy_from(&d);
            if let (Some(row), Some(col)) = (l.switch_row[k], l.coast_param[k]) {
                let (h0, _) = Self::h0(&self.start_node(z, k + 1), self.arcs[k + 1].omega());
                s[row] = (1.0 + z[col].sin()) * h0;
            }
        }
        let t = self.mode.residual(&Self::terminal(&ev[m - 1].map.y1));
        s.rows_mut(l.terminal_row(), 6).copy_from(&t);
        let w0 = self.arcs[0].omega();
        let (pr0, pv0) = (block(&ev[0].y0, 2), block(&ev[0].y0, 3));
        s[l.n - 1] = pr0.norm_squared() + w0 * w0 * pv0.norm_squared() - 1.0;
        if crate::dogleg::all_finite(s.as_slice()) {
            *self.last_radii.borrow_mut() = Some((z.clone(), Self::radii(&ev)));
            Ok(s)
        } else {
            Err(ExoError::NonFinite { context: "shooting residual" })
        }
    }

    /// ∂s/∂z, analytic.
    pub(crate) fn jacobian_checked(&self, z: &DVector<f64>) -> Result<DMatrix<f64>, ExoError> {
        let ev = self.evaluate(z, true)?;
        let l = &self.layout;
        let m = l.n_arcs;
        let mut j = DMatrix::zeros(l.n, l.n);
        // Adds `left · ∂(arc k end)/∂(its inputs)` into the rows starting at `row` (fixed-size
        // blocks: `left` is the 12×12 identity for continuity rows, the 6×12 terminal Jacobian
        // for the terminal rows).
        fn put<const R: usize>(
            sys: &Shooting<'_>,
            j: &mut DMatrix<f64>,
            z: &DVector<f64>,
            row: usize,
            k: usize,
            la: &SMatrix<f64, R, 12>,
            lb: &SVector<f64, R>,
        ) {
            if k == 0 {
                let mut target = j.fixed_view_mut::<R, 6>(row, 0);
                target += la.fixed_columns::<6>(6);
            } else {
                let mut target = j.fixed_view_mut::<R, 12>(row, sys.layout.node(k));
                target += la;
            }
            if let (_, Some((col, dt))) = sys.duration(z, k) {
                let mut target = j.fixed_view_mut::<R, 1>(row, col);
                target += lb * dt;
            }
        }
        for k in 0..m - 1 {
            put(self, &mut j, z, 12 * k, k, &ev[k].map.d_y0, &ev[k].map.d_t);
            let mut target = j.fixed_view_mut::<12, 12>(12 * k, l.node(k + 1));
            target -= M12::identity();
            if let (Some(row), Some(col)) = (l.switch_row[k], l.coast_param[k]) {
                let (h0, grad) = Self::h0(&self.start_node(z, k + 1), self.arcs[k + 1].omega());
                let f = 1.0 + z[col].sin();
                for i in 0..12 {
                    j[(row, l.node(k + 1) + i)] = f * grad[i];
                }
                j[(row, col)] += z[col].cos() * h0;
            }
        }
        let jt: SMatrix<f64, 6, 12> = self.mode.jacobian(&Self::terminal(&ev[m - 1].map.y1));
        let last = &ev[m - 1].map;
        put(self, &mut j, z, l.terminal_row(), m - 1, &(jt * last.d_y0), &(jt * last.d_t));
        let w0 = self.arcs[0].omega();
        for i in 0..3 {
            j[(l.n - 1, i)] = 2.0 * z[i];
            j[(l.n - 1, 3 + i)] = 2.0 * w0 * w0 * z[3 + i];
        }
        if crate::dogleg::all_finite(j.as_slice()) {
            Ok(j)
        } else {
            Err(ExoError::NonFinite { context: "shooting Jacobian" })
        }
    }
}

impl NonlinearSystem for Shooting<'_> {
    fn dim(&self) -> usize {
        self.layout.n
    }
    fn residual(&self, z: &DVector<f64>) -> Option<DVector<f64>> {
        self.residual_checked(z).ok()
    }
    fn jacobian(&self, z: &DVector<f64>) -> Option<DMatrix<f64>> {
        self.jacobian_checked(z).ok()
    }
}

#[cfg(test)]
pub(crate) mod tests;
