//! Burn arcs under linear gravity (§7.3 eq. 4–7, §7.4 eqs. 15–21) with analytic partials
//! (App. B eqs. 7–12, corrected and generalised to a composite rule).
//!
//! Everything is **non-dimensional** (§7.3). Over an arc of duration t with Schuler rate ω, the
//! primer-steered motion r' = V, V' = −ω²r + A_T(ζ) 1_pV(ζ) is solved in closed form with times
//! **relative to the arc start** ζ ∈ [0, t]:
//!
//! ```text
//! r(t) = cos(ωt) r₀ + sin(ωt)/ω V₀ + [sin(ωt) I_c − cos(ωt) I_s]/ω
//! V(t) = −ω sin(ωt) r₀ + cos(ωt) V₀ + cos(ωt) I_c + sin(ωt) I_s
//! I_c = ∫₀ᵗ cos(ωζ) A_T(ζ) 1_pV(ζ) dζ,   I_s = ∫₀ᵗ sin(ωζ) A_T(ζ) 1_pV(ζ) dζ
//! ```
//!
//! This is eq. (19)–(20) with τ₀ = 0 in each arc: mathematically identical to the report's
//! absolute-time form (which multiplies Γ(τ) and I(τ, τ₀), both built from cos(ωτ), sin(ωτ) at
//! large τ) but better conditioned, and it makes the arc independent of the absolute clock.
//! The costate is eq. (15) ([`crate::node::costate_at`]); the thrust acceleration
//! A_T(ζ) = T/(m(ζ)g₀) with m(ζ) = m₀ − ṁζ falls with the mass (eq. 6–7).
//!
//! # Quadrature
//! I_c, I_s use the composite Milne (Boole) rule: the arc is split into `n_sub` equal
//! sub-intervals, each integrated by eq. (21) (weights 7, 32, 12, 32, 7 over 90); sin/cos(ωζ)
//! at the three inner nodes of a panel come from the angle-addition formulas. The crate uses
//! [`n_sub_for`] = ⌈t/30 s⌉ sub-intervals (at least 1). The `milne_error_vs_subintervals` test
//! (335 s X-37 burn, mass falling 5,443 → 2,413 kg, a fast-turning primer) measures the
//! end-state error against RK4 in non-dimensional units: 3.2e-5 (n = 1, ≈ 200 m), 9.8e-7 (2),
//! 2.0e-8 (4), 1.9e-9 (6), 3.5e-10 (8), ≈ 3e-11 (12, the default): the rule converges as
//! ≈ n⁻⁵, and one panel per 30 s keeps the quadrature error at the millimetre level, far below
//! the linear-gravity approximation. The report's single panel (eq. 21, "sufficiently accurate
//! for powered flight up to several hundred seconds") is 200 m off in this test.
//!
//! # Partials
//! With K_j = (I − 1_j 1_jᵀ)/‖p_V(ζ_j)‖ and M_j = ∂p_V(ζ_j)/∂(p_r₀, p_V₀) = [−sin(ωζ_j)/ω I, cos(ωζ_j) I]
//! (App. B eq. 9–10 for the physical costate),
//!
//! ```text
//! ∂I_c/∂(p_r₀,p_V₀) = t Σ_j ŵ_j cos(ωζ_j) A_T(ζ_j) K_j M_j        (App. B eq. 11, corrected)
//! ∂I_s/∂(p_r₀,p_V₀) = t Σ_j ŵ_j sin(ωζ_j) A_T(ζ_j) K_j M_j        (App. B eq. 12, corrected)
//! dI_c/dt = Σ_j ŵ_j [f_c(ζ_j) + ζ_j f_c'(ζ_j)],  f_c = cos(ωζ)A_T 1_pV  (exact derivative of the rule)
//! ```
//!
//! where ζ_j = j t/(4 n_sub) and ŵ_j the composite weights per unit length. REPORT TYPO (already
//! in report-notes.md): App. B eqs. (11)–(12) print cos(τ₁ + iωh); it is cos(ω(τ₁ + ih)).

use crate::error::ExoError;
use crate::node::{M12, Y, block, costate_at, costate_transition};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Milne's rule weights (§7.4 eq. 21) over 90.
const MILNE: [f64; 5] = [7.0, 32.0, 12.0, 32.0, 7.0];
/// Burn time covered by one Milne panel by default, s (see the module doc for the error study).
pub(crate) const PANEL_S: f64 = 30.0;

/// Number of Milne sub-intervals for a burn of `duration_s` seconds: ⌈duration/30 s⌉, 1 … 64.
pub(crate) fn n_sub_for(duration_s: f64) -> usize {
    if duration_s.is_finite() {
        ((duration_s.abs() / PANEL_S).ceil() as usize).clamp(1, 64)
    } else {
        1
    }
}

/// A burn arc's fixed parameters (non-dimensional, mass in kg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BurnModel {
    /// Schuler rate ω of the arc's linear gravity (§7.3 eq. 4), non-dimensional.
    pub omega: f64,
    /// T/g₀ (kg): A_T = thrust_kg / m.
    pub thrust_kg: f64,
    /// Mass at the arc start, kg.
    pub m0_kg: f64,
    /// Mass flow per non-dimensional time unit, kg.
    pub q_kg: f64,
    /// Number of Milne sub-intervals.
    pub n_sub: usize,
}

/// End node of an arc and its partials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ArcMap {
    /// End node (r, V, p_r, p_V).
    pub y1: Y,
    /// ∂y₁/∂y₀.
    pub d_y0: M12,
    /// ∂y₁/∂t.
    pub d_t: Y,
}

impl BurnModel {
    /// Thrust acceleration A_T(ζ) = T/(m(ζ)g₀) and its rate dA_T/dζ.
    fn accel(&self, zeta: f64) -> Result<(f64, f64), ExoError> {
        let m = self.m0_kg - self.q_kg * zeta;
        if m.is_nan() || m <= 0.0 {
            return Err(ExoError::MassDepleted { arc: usize::MAX, mass_kg: m });
        }
        let a = self.thrust_kg / m;
        Ok((a, a * self.q_kg / m))
    }

    /// Mass at ζ, kg.
    pub(crate) fn mass_at(&self, zeta: f64) -> f64 {
        self.m0_kg - self.q_kg * zeta
    }

    /// Propagates the node `y0` over a burn of duration `t`; partials when `partials`.
    pub(crate) fn propagate(&self, y0: &Y, t: f64, partials: bool) -> Result<ArcMap, ExoError> {
        let w = self.omega;
        let (r0, v0, pr0, pv0) = (block(y0, 0), block(y0, 1), block(y0, 2), block(y0, 3));
        let n = 4 * self.n_sub;
        let h = t / n as f64;
        let mut ic = Vector3::zeros();
        let mut is = Vector3::zeros();
        let mut dic_dp = SMatrix::<f64, 3, 6>::zeros();
        let mut dis_dp = SMatrix::<f64, 3, 6>::zeros();
        let mut dic_dt = Vector3::zeros();
        let mut dis_dt = Vector3::zeros();
        // sin/cos(ωζ_j): exact at each panel start, advanced by angle addition inside a panel
        // (three steps, a few ulp), a quarter of the libm calls.
        let (sh, ch) = (w * h).sin_cos();
        let (mut sj, mut cj) = (0.0, 1.0);
        for j in 0..=n {
            let k = j % 4;
            let wj = if j != 0 && j != n && k == 0 { 14.0 } else { MILNE[k] }
                / (90.0 * self.n_sub as f64);
            let zeta = j as f64 * h;
            (sj, cj) =
                if k == 0 { (w * zeta).sin_cos() } else { (sj * ch + cj * sh, cj * ch - sj * sh) };
            // eq. (15) as `costate_at`, sharing its sin/cos with the quadrature weights.
            let pv = cj * pv0 - (sj / w) * pr0;
            let rho = pv.norm();
            if !rho.is_finite() || rho <= 0.0 {
                return Err(ExoError::NonFinite { context: "primer vector norm in a burn" });
            }
            let u = pv / rho;
            let (a, da) = self.accel(zeta)?;
            ic += (wj * t * cj * a) * u;
            is += (wj * t * sj * a) * u;
            if partials {
                let pr = cj * pr0 + w * sj * pv0;
                let kmat = (Matrix3::identity() - u * u.transpose()) / rho;
                // K M_j with M_j = [−sin(ωζ)/ω I, cos(ωζ) I], written blockwise.
                let mut km = SMatrix::<f64, 3, 6>::zeros();
                km.fixed_view_mut::<3, 3>(0, 0).copy_from(&(kmat * (-sj / w)));
                km.fixed_view_mut::<3, 3>(0, 3).copy_from(&(kmat * cj));
                dic_dp += (wj * t * cj * a) * km;
                dis_dp += (wj * t * sj * a) * km;
                // u' = K p_V' = −K p_r
                let du = -(kmat * pr);
                let fc = cj * a * u;
                let fs = sj * a * u;
                let dfc = (-w * sj * a + cj * da) * u + cj * a * du;
                let dfs = (w * cj * a + sj * da) * u + sj * a * du;
                dic_dt += wj * (fc + zeta * dfc);
                dis_dt += wj * (fs + zeta * dfs);
            }
        }
        let (s, c) = (w * t).sin_cos();
        let r1 = c * r0 + (s / w) * v0 + (s * ic - c * is) / w;
        let v1 = -w * s * r0 + c * v0 + c * ic + s * is;
        let (pr1, pv1) = costate_at(w, &pr0, &pv0, t);
        let mut y1 = Y::zeros();
        y1.fixed_rows_mut::<3>(0).copy_from(&r1);
        y1.fixed_rows_mut::<3>(3).copy_from(&v1);
        y1.fixed_rows_mut::<3>(6).copy_from(&pr1);
        y1.fixed_rows_mut::<3>(9).copy_from(&pv1);
        let mut d_y0 = M12::zeros();
        let mut d_t = Y::zeros();
        if partials {
            for i in 0..3 {
                d_y0[(i, i)] = c;
                d_y0[(i, 3 + i)] = s / w;
                d_y0[(3 + i, i)] = -w * s;
                d_y0[(3 + i, 3 + i)] = c;
            }
            let dr_dp = (s * dic_dp - c * dis_dp) / w;
            let dv_dp = c * dic_dp + s * dis_dp;
            d_y0.fixed_view_mut::<3, 6>(0, 6).copy_from(&dr_dp);
            d_y0.fixed_view_mut::<3, 6>(3, 6).copy_from(&dv_dp);
            d_y0.fixed_view_mut::<6, 6>(6, 6).copy_from(&costate_transition(w, t));
            let dr_dt = v1 + (s * dic_dt - c * dis_dt) / w;
            let dv_dt = -w * w * r1 + c * dic_dt + s * dis_dt;
            d_t.fixed_rows_mut::<3>(0).copy_from(&dr_dt);
            d_t.fixed_rows_mut::<3>(3).copy_from(&dv_dt);
            d_t.fixed_rows_mut::<3>(6).copy_from(&(w * w * pv1));
            d_t.fixed_rows_mut::<3>(9).copy_from(&(-pr1));
        }
        let finite = crate::dogleg::all_finite;
        if finite(y1.as_slice()) && finite(d_y0.as_slice()) && finite(d_t.as_slice()) {
            Ok(ArcMap { y1, d_y0, d_t })
        } else {
            Err(ExoError::NonFinite { context: "burn arc propagation" })
        }
    }
    /// End nodes of the burn from `y0` after i·`t_step`, i = 1 … `n_steps`, in one pass (the
    /// cold-start scan of `guess.rs`, which ranks final-burn durations): I_c, I_s are summed
    /// panel by panel with **one** Milne panel per step and sin/cos(ωζ) advanced by the
    /// angle-addition recurrence, so every duration of the scan costs 4 integrand evaluations
    /// instead of a full [`Self::propagate`]. The nodes agree with `propagate` to the quadrature
    /// error of a `t_step` panel (≈ 1e-10 for 30 s panels, see the module doc) plus ≈ n ε from
    /// the recurrence; enough to rank guesses, never used as a solution. Stops with the error
    /// of the first failing node (mass depleted, zero primer), keeping the nodes before it.
    pub(crate) fn sweep(
        &self,
        y0: &Y,
        t_step: f64,
        n_steps: usize,
        out: &mut Vec<Y>,
    ) -> Result<(), ExoError> {
        let w = self.omega;
        let (r0, v0, pr0, pv0) = (block(y0, 0), block(y0, 1), block(y0, 2), block(y0, 3));
        let h = 0.25 * t_step;
        let (sh, ch) = (w * h).sin_cos();
        let integrand =
            |j: usize, s: f64, c: f64| -> Result<(Vector3<f64>, Vector3<f64>), ExoError> {
                let pv = c * pv0 - (s / w) * pr0;
                let rho = pv.norm();
                if !rho.is_finite() || rho <= 0.0 {
                    return Err(ExoError::NonFinite { context: "primer vector norm in a burn" });
                }
                let (a, _) = self.accel(j as f64 * h)?;
                let au = (a / rho) * pv;
                Ok((c * au, s * au))
            };
        let (mut s, mut c) = (0.0, 1.0);
        let mut f = integrand(0, s, c)?;
        let mut ic = Vector3::zeros();
        let mut is = Vector3::zeros();
        let weight = t_step / 90.0;
        for step in 0..n_steps {
            let mut sum_c = MILNE[0] * f.0;
            let mut sum_s = MILNE[0] * f.1;
            for k in 1..5 {
                (s, c) = (s * ch + c * sh, c * ch - s * sh);
                f = integrand(4 * step + k, s, c)?;
                sum_c += MILNE[k] * f.0;
                sum_s += MILNE[k] * f.1;
            }
            ic += weight * sum_c;
            is += weight * sum_s;
            let r1 = c * r0 + (s / w) * v0 + (s * ic - c * is) / w;
            let v1 = -w * s * r0 + c * v0 + c * ic + s * is;
            let pr1 = c * pr0 + w * s * pv0;
            let pv1 = c * pv0 - (s / w) * pr0;
            out.push(crate::node::pack(&r1, &v1, &pr1, &pv1));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
