//! Powell's hybrid dog-leg trust-region method for square nonlinear systems s(z) = 0 (§7.8
//! eq. 34–35), with a user-supplied (analytic) Jacobian, in the design of MINPACK's `hybrj`.
//!
//! Each iteration minimises the linear model ‖s + J p‖ over the scaled trust region
//! ‖D p‖ ≤ Δ (D = column norms of J, never decreasing, as `hybrj` mode 1):
//! - the Gauss–Newton step p_GN = −J⁺ s (by LU when J is well conditioned; otherwise J⁺ from
//!   an SVD with singular values below 1e-13·σ_max dropped, so a singular Jacobian still gives
//!   the minimum-norm least-squares step — the report's α₁ = 0 case) is taken when it lies
//!   inside the region;
//! - otherwise the Cauchy point (minimiser of the model along the scaled steepest-descent
//!   direction −D⁻²Jᵀs) is taken, truncated to the boundary when it lies outside;
//! - otherwise the dog-leg point on the segment Cauchy → Gauss–Newton at ‖D p‖ = Δ.
//!
//! The radius follows `hybrj`: ratio ρ = actual/predicted reduction of ‖s‖²; ρ < 0.1 halves
//! Δ; ρ ≥ 0.5 (or two successes in a row) sets Δ ≥ 2‖D p‖; |ρ − 1| ≤ 0.1 sets Δ = 2‖D p‖; a
//! step is accepted when ρ ≥ 1e-4. A failed evaluation (outside the domain, e.g. mass
//! depleted) counts as ρ = −1. Unlike `hybrj` the exact Jacobian is re-evaluated after every
//! accepted step instead of Broyden rank-one updates (it is analytic and cheap here).
//!
//! # References
//! - M. J. D. Powell, "A hybrid method for nonlinear equations", in *Numerical Methods for
//!   Nonlinear Algebraic Equations*, P. Rabinowitz (ed.), Gordon and Breach, 1970, pp. 87–114.
//! - J. J. Moré, B. S. Garbow, K. E. Hillstrom, *User Guide for MINPACK-1*, ANL-80-74, 1980
//!   (`hybrj`, `dogleg`).
//! - J. Nocedal, S. J. Wright, *Numerical Optimization*, 2nd ed., Springer 2006, §4.1.

use crate::error::ExoError;
use nalgebra::{DMatrix, DVector};

/// A square system of nonlinear equations with its Jacobian.
pub trait NonlinearSystem {
    /// Number of unknowns (= number of equations).
    fn dim(&self) -> usize;
    /// s(z); `None` when z is outside the domain (the step is then rejected).
    fn residual(&self, z: &DVector<f64>) -> Option<DVector<f64>>;
    /// ∂s/∂z at z; `None` when z is outside the domain.
    fn jacobian(&self, z: &DVector<f64>) -> Option<DMatrix<f64>>;
}

/// Why the dog-leg iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Termination {
    /// ‖s‖_∞ ≤ `residual_tol`.
    Converged,
    /// Ten consecutive accepted steps reduced ‖s‖² by less than 0.1 % (`hybrj` info = 5).
    Stalled,
    /// `max_iterations` reached.
    MaxIterations,
    /// The trust region shrank below `step_tol`·‖D z‖ without convergence (`hybrj` info = 4
    /// territory: a local minimum of ‖s‖² that is not a root, or an inconsistent system).
    TrustRegionCollapsed,
    /// The Jacobian at the current point could not be evaluated or is non-finite.
    NonFinite,
}

/// Dog-leg options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoglegOptions {
    /// Maximum number of trial steps. `≥ 1`.
    pub max_iterations: usize,
    /// Convergence threshold on ‖s‖_∞. `> 0`.
    pub residual_tol: f64,
    /// Relative trust-region size below which the iteration stops. `> 0`.
    pub step_tol: f64,
    /// Initial radius Δ₀ = factor·‖D z₀‖ (`hybrj` `factor`, default 100). `> 0`.
    pub initial_radius_factor: f64,
}

impl DoglegOptions {
    /// Defaults: 200 iterations, ‖s‖_∞ ≤ 1e-11, step_tol 1e-14, factor 100 (MINPACK's
    /// recommended value).
    pub fn standard() -> Self {
        Self {
            max_iterations: 200,
            residual_tol: 1e-11,
            step_tol: 1e-14,
            initial_radius_factor: 100.0,
        }
    }

    fn validate(&self) -> Result<(), ExoError> {
        let checks = [
            ("max_iterations", self.max_iterations as f64, self.max_iterations >= 1),
            ("residual_tol", self.residual_tol, self.residual_tol > 0.0),
            ("step_tol", self.step_tol, self.step_tol > 0.0),
            ("initial_radius_factor", self.initial_radius_factor, self.initial_radius_factor > 0.0),
        ];
        for (quantity, value, ok) in checks {
            if !ok || !value.is_finite() {
                return Err(ExoError::InvalidInput { quantity, value });
            }
        }
        Ok(())
    }
}

/// Outcome of a dog-leg solve (whatever the termination).
#[derive(Debug, Clone, PartialEq)]
pub struct DoglegReport {
    /// Final iterate.
    pub z: DVector<f64>,
    /// s(z) at the final iterate.
    pub residual: DVector<f64>,
    /// ‖s(z)‖₂.
    pub residual_norm: f64,
    /// Why it stopped.
    pub termination: Termination,
    /// Trial steps taken.
    pub n_iterations: usize,
    /// Residual evaluations.
    pub n_residual_evals: usize,
    /// Jacobian evaluations.
    pub n_jacobian_evals: usize,
}

fn finite(v: &DVector<f64>) -> bool {
    all_finite(v.as_slice())
}

/// Whether every element is finite: 0·x is ±0 for finite x and NaN otherwise, so the sum is 0
/// exactly when all are finite (a branch-free loop the compiler vectorises; this check runs on
/// every Jacobian).
pub(crate) fn all_finite(x: &[f64]) -> bool {
    x.iter().fold(0.0, |acc, &v| acc + 0.0 * v) == 0.0
}

/// Smallest ratio |u_ii| / max |u_jj| of the LU pivots for which the LU solution is used as the
/// Gauss–Newton step; below it the Jacobian is treated as (nearly) singular and the truncated
/// SVD decides. Three orders above the SVD truncation (1e-13 σ_max) because a pivot ratio can
/// overestimate σ_min/σ_max.
const LU_MIN_PIVOT_RATIO: f64 = 1e-10;

/// Gauss–Newton step p = −J⁺ s. A well-conditioned J (every LU pivot above
/// [`LU_MIN_PIVOT_RATIO`] of the largest) is solved by LU with partial pivoting (≈ 2n³/3 flops,
/// some 30× cheaper than the SVD at n = 32, the same step to rounding); otherwise the SVD with
/// singular values below 1e-13·σ_max dropped gives the minimum-norm least-squares step.
fn gauss_newton_step(jac: &DMatrix<f64>, f: &DVector<f64>) -> DVector<f64> {
    let lu = lu::Lu::new(jac);
    if lu.pivot_ratio() >= LU_MIN_PIVOT_RATIO {
        let p = lu.solve(f);
        if finite(&p) {
            return -p;
        }
    }
    let svd = jac.clone().svd(true, true);
    let smax = svd.singular_values.max();
    match svd.solve(f, 1e-13 * smax.max(f64::MIN_POSITIVE)) {
        Ok(p) if finite(&p) => -p,
        _ => DVector::zeros(f.len()),
    }
}

/// Solves s(z) = 0 from `z0`. Errors only on invalid options, a wrong-sized `z0` or a
/// non-finite s(z₀); otherwise the report carries the [`Termination`].
pub fn solve(
    system: &dyn NonlinearSystem,
    z0: &DVector<f64>,
    options: &DoglegOptions,
) -> Result<DoglegReport, ExoError> {
    options.validate()?;
    let n = system.dim();
    if z0.len() != n {
        return Err(ExoError::InvalidInput { quantity: "z0.len()", value: z0.len() as f64 });
    }
    let mut z = z0.clone();
    let mut f = match system.residual(&z) {
        Some(f) if f.len() == n && finite(&f) => f,
        _ => return Err(ExoError::NonFinite { context: "residual at the initial guess" }),
    };
    let mut n_f = 1;
    let mut n_j = 0;
    let report = |z: DVector<f64>, f: DVector<f64>, termination, it, n_f, n_j| DoglegReport {
        residual_norm: f.norm(),
        z,
        residual: f,
        termination,
        n_iterations: it,
        n_residual_evals: n_f,
        n_jacobian_evals: n_j,
    };
    if f.amax() <= options.residual_tol {
        return Ok(report(z, f, Termination::Converged, 0, n_f, n_j));
    }
    let mut jac = match system.jacobian(&z) {
        Some(j) if all_finite(j.as_slice()) => j,
        _ => return Ok(report(z, f, Termination::NonFinite, 0, n_f, 1)),
    };
    n_j += 1;
    let mut diag = DVector::from_fn(n, |j, _| {
        let c = jac.column(j).norm();
        if c > 0.0 { c } else { 1.0 }
    });
    let dz_norm = diag.component_mul(&z).norm();
    let mut delta = if dz_norm > 0.0 {
        options.initial_radius_factor * dz_norm
    } else {
        options.initial_radius_factor
    };
    let (mut ncsuc, mut nslow) = (0usize, 0usize);
    for it in 1..=options.max_iterations {
        let p_gn = gauss_newton_step(&jac, &f);
        let gn_norm = diag.component_mul(&p_gn).norm();
        let p = if gn_norm <= delta {
            p_gn
        } else {
            let g = jac.transpose() * &f;
            let gs = g.component_div(&diag);
            let d = -gs.component_div(&diag);
            let jd = &jac * &d;
            let jd2 = jd.norm_squared();
            let gs2 = gs.norm_squared();
            if jd2 == 0.0 || gs2 == 0.0 {
                p_gn * (delta / gn_norm)
            } else {
                let p_sd = d * (gs2 / jd2);
                let sd_norm = diag.component_mul(&p_sd).norm();
                if sd_norm >= delta {
                    p_sd * (delta / sd_norm)
                } else {
                    // |D(p_sd + β(p_gn − p_sd))| = Δ, β ∈ (0, 1].
                    let a = diag.component_mul(&(&p_gn - &p_sd));
                    let b = diag.component_mul(&p_sd);
                    let (aa, ab, bb) = (a.norm_squared(), a.dot(&b), b.norm_squared());
                    let beta = (-ab + (ab * ab + aa * (delta * delta - bb)).max(0.0).sqrt()) / aa;
                    &p_sd + (&p_gn - &p_sd) * beta.clamp(0.0, 1.0)
                }
            }
        };
        let pnorm = diag.component_mul(&p).norm();
        if it == 1 {
            delta = delta.min(pnorm);
        }
        let z_new = &z + &p;
        let f_new = system.residual(&z_new).filter(|f| f.len() == n && finite(f));
        n_f += 1;
        let fnorm = f.norm();
        let lin = (&f + &jac * &p).norm();
        let prered = if lin < fnorm { 1.0 - (lin / fnorm).powi(2) } else { 0.0 };
        let actred = match &f_new {
            Some(fnew) if fnew.norm() < fnorm => 1.0 - (fnew.norm() / fnorm).powi(2),
            _ => -1.0,
        };
        let ratio = if prered > 0.0 { actred / prered } else { 0.0 };
        if ratio < 0.1 {
            ncsuc = 0;
            delta *= 0.5;
        } else {
            ncsuc += 1;
            if ratio >= 0.5 || ncsuc > 1 {
                delta = delta.max(2.0 * pnorm);
            }
            if (ratio - 1.0).abs() <= 0.1 {
                delta = 2.0 * pnorm;
            }
        }
        if ratio >= 1e-4
            && let Some(fnew) = f_new
        {
            z = z_new;
            f = fnew;
            if f.amax() <= options.residual_tol {
                return Ok(report(z, f, Termination::Converged, it, n_f, n_j));
            }
            n_j += 1;
            jac = match system.jacobian(&z) {
                Some(j) if all_finite(j.as_slice()) => j,
                _ => return Ok(report(z, f, Termination::NonFinite, it, n_f, n_j)),
            };
            for j in 0..n {
                diag[j] = diag[j].max(jac.column(j).norm());
            }
        }
        // Slow progress counts accepted steps only: rejected steps already shrink Δ and end in
        // TrustRegionCollapsed if nothing works (hybrj counts both; with an exact Jacobian and
        // a large Δ₀ that stops too early on strongly nonlinear starts).
        if ratio >= 1e-4 {
            nslow = if actred >= 0.001 { 0 } else { nslow + 1 };
        }
        if nslow >= 10 {
            return Ok(report(z, f, Termination::Stalled, it, n_f, n_j));
        }
        if delta <= options.step_tol * diag.component_mul(&z).norm().max(1.0) {
            return Ok(report(z, f, Termination::TrustRegionCollapsed, it, n_f, n_j));
        }
    }
    let it = options.max_iterations;
    Ok(report(z, f, Termination::MaxIterations, it, n_f, n_j))
}

mod lu;

#[cfg(test)]
mod tests;
