//! Universal-variable solution of the Kepler initial-value problem (§7.5), with its 6×6
//! state-transition matrix and time derivative.
//!
//! Everything is **non-dimensional** with μ = 1 (§7.3 units: R₀, √(R₀/g₀), √(R₀g₀)).
//!
//! # Method
//! With α = 2/r₀ − v₀² (reciprocal semi-major axis), σ₀ = r₀·v₀ and ψ = αχ², the universal
//! Kepler equation (Battin 1999 §4.5; Vallado 2013 Alg. 8; Curtis 2014 eq. 3.46 with μ = 1) is
//!
//! ```text
//! F(χ) = σ₀ χ² C(ψ) + (1 − α r₀) χ³ S(ψ) + r₀ χ − Δt = 0,     F'(χ) = r(χ) > 0
//! ```
//!
//! with the Stumpff functions C, S (closed forms for |ψ| > 0.1, ten-term series otherwise, so
//! elliptic, parabolic and hyperbolic orbits share one code path). Because F' = r > 0, F is
//! strictly increasing: χ is bracketed by doubling from 0 and found by Newton's method
//! safeguarded by bisection. The state follows from the Lagrange coefficients
//! f = 1 − χ²C/r₀, g = Δt − χ³S, ḟ = χ(ψS − 1)/(r r₀), ġ = 1 − χ²C/r.
//!
//! # Partials (Goodyear-equivalent)
//! The state-transition matrix ∂(r, v)/∂(r₀, v₀) and ∂(r, v)/∂Δt are obtained by forward-mode
//! automatic differentiation (`num-dual`) of the closed-form solution at the converged χ, with
//! χ itself differentiated by one Newton step taken in dual numbers from the converged value —
//! this is exactly the implicit-function derivative dχ/dp = −F_p/F_χ, so the partials are as
//! accurate as the solution itself (the role of Goodyear's 1965 analytic partials in the report).
//!
//! # References
//! - R. H. Battin, *An Introduction to the Mathematics and Methods of Astrodynamics*, AIAA 1999, §4.5.
//! - W. H. Goodyear, "Completely general closed-form solution for coordinates and partial
//!   derivatives of the two-body problem", *Astron. J.* 70 (1965) 189–192, doi:10.1086/109713.
//! - D. A. Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., 2013, Alg. 8.

use crate::error::ExoError;
use nalgebra::{Matrix6, SVector, Vector3, Vector6};
use num_dual::{DualNum, DualSVec64, jacobian};

/// Relative tolerance on χ for the Newton/bisection iteration.
const CHI_TOL: f64 = 1e-15;
/// Maximum Newton/bisection iterations (the bracket halves at least every other step).
const MAX_ITER: usize = 200;
/// |ψ| below which the Stumpff functions use their series.
const PSI_SERIES: f64 = 0.1;

/// Result of a Kepler propagation with partials (non-dimensional, μ = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerSolution {
    /// Position at t₀ + Δt.
    pub r: Vector3<f64>,
    /// Velocity at t₀ + Δt.
    pub v: Vector3<f64>,
    /// State-transition matrix ∂(r, v)(t₀ + Δt)/∂(r₀, v₀).
    pub stm: Matrix6<f64>,
    /// Time derivative ∂(r, v)/∂Δt = (v, −r/|r|³).
    pub d_dt: Vector6<f64>,
}

/// Stumpff functions C(ψ), S(ψ) (Battin §4.5), generic over dual numbers.
fn stumpff<D: DualNum<Primitive = f64> + Copy>(psi: D) -> (D, D) {
    let p = psi.re();
    if p > PSI_SERIES {
        let sq = psi.sqrt();
        ((D::one() - sq.cos()) / psi, (sq - sq.sin()) / (sq * psi))
    } else if p < -PSI_SERIES {
        let m = -psi;
        let sq = m.sqrt();
        ((sq.cosh() - D::one()) / m, (sq.sinh() - sq) / (sq * m))
    } else {
        // C = Σ (−ψ)^k/(2k+2)!, S = Σ (−ψ)^k/(2k+3)!  (10 terms: error < 0.1¹⁰/21! ≈ 2e-30).
        let mut c = D::zero();
        let mut s = D::zero();
        let mut term = D::one();
        let mut fc = 2.0_f64; // (2k+2)!
        let mut fs = 6.0_f64; // (2k+3)!
        for k in 0..10 {
            c += term / fc;
            s += term / fs;
            term *= -psi;
            let kk = k as f64;
            fc *= (2.0 * kk + 3.0) * (2.0 * kk + 4.0);
            fs *= (2.0 * kk + 4.0) * (2.0 * kk + 5.0);
        }
        (c, s)
    }
}

/// Kepler residual F(χ) and F'(χ) = r(χ) for given (r₀, σ₀, α, Δt).
fn kepler_fn<D: DualNum<Primitive = f64> + Copy>(
    r0n: D,
    sigma0: D,
    alpha: D,
    dt: D,
    chi: D,
) -> (D, D) {
    let psi = alpha * chi * chi;
    let (c, s) = stumpff(psi);
    let a1 = D::one() - alpha * r0n;
    let f = sigma0 * chi * chi * c + a1 * chi * chi * chi * s + r0n * chi - dt;
    let fp = sigma0 * chi * (D::one() - psi * s) + a1 * chi * chi * c + r0n;
    (f, fp)
}

fn dot<D: DualNum<Primitive = f64> + Copy>(a: &[D; 3], b: &[D; 3]) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Solves the universal Kepler equation for χ in plain f64.
fn solve_chi(r0: &Vector3<f64>, v0: &Vector3<f64>, dt: f64) -> Result<f64, ExoError> {
    let r0n = r0.norm();
    let sigma0 = r0.dot(v0);
    let alpha = 2.0 / r0n - v0.norm_squared();
    if dt == 0.0 {
        return Ok(0.0);
    }
    let f = |chi: f64| kepler_fn(r0n, sigma0, alpha, dt, chi);
    // Bracket: F(0) = −Δt; F increasing.
    let sign = dt.signum();
    let mut step = if alpha > 1e-8 { alpha * dt.abs() } else { dt.abs() / r0n };
    step = step.max(1e-12);
    let (mut lo, mut hi) = (0.0_f64, 0.0_f64);
    let mut found = false;
    for _ in 0..200 {
        let x = sign * step;
        let (fx, _) = f(x);
        if !fx.is_finite() {
            break;
        }
        if fx * sign > 0.0 {
            if sign > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            found = true;
            break;
        }
        if sign > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        step *= 2.0;
    }
    if !found {
        return Err(ExoError::KeplerNoConvergence { dt_nd: dt, alpha });
    }
    // Safeguarded Newton (rtsafe).
    let mut chi = 0.5 * (lo + hi);
    for _ in 0..MAX_ITER {
        let (fx, fp) = f(chi);
        if fx == 0.0 {
            return Ok(chi);
        }
        if fx < 0.0 {
            lo = chi;
        } else {
            hi = chi;
        }
        let mut next = chi - fx / fp;
        if next <= lo || next >= hi || !next.is_finite() {
            next = 0.5 * (lo + hi);
        }
        let done = (next - chi).abs() <= CHI_TOL * (1.0 + chi.abs())
            || (hi - lo) <= CHI_TOL * (1.0 + chi.abs());
        chi = next;
        if done {
            return Ok(chi);
        }
    }
    Err(ExoError::KeplerNoConvergence { dt_nd: dt, alpha })
}

/// Closed-form state at the (dual-number) χ: f, g and their rates (Battin §4.5).
fn state_from_chi<D: DualNum<Primitive = f64> + Copy>(
    r0: [D; 3],
    v0: [D; 3],
    dt: D,
    chi0: f64,
) -> [D; 6] {
    let r0n = dot(&r0, &r0).sqrt();
    let sigma0 = dot(&r0, &v0);
    let alpha = D::from(2.0) / r0n - dot(&v0, &v0);
    // One Newton step in dual numbers from the converged χ: implicit derivative of χ.
    let (fx, fp) = kepler_fn(r0n, sigma0, alpha, dt, D::from(chi0));
    let chi = D::from(chi0) - fx / D::from(fp.re());
    let psi = alpha * chi * chi;
    let (c, s) = stumpff(psi);
    let f = D::one() - chi * chi * c / r0n;
    let g = dt - chi * chi * chi * s;
    let r = [f * r0[0] + g * v0[0], f * r0[1] + g * v0[1], f * r0[2] + g * v0[2]];
    let rn = dot(&r, &r).sqrt();
    let fdot = chi * (psi * s - D::one()) / (rn * r0n);
    let gdot = D::one() - chi * chi * c / rn;
    [
        r[0],
        r[1],
        r[2],
        fdot * r0[0] + gdot * v0[0],
        fdot * r0[1] + gdot * v0[1],
        fdot * r0[2] + gdot * v0[2],
    ]
}

fn check_input(r0: &Vector3<f64>, v0: &Vector3<f64>, dt: f64) -> Result<(), ExoError> {
    let ok = r0.iter().chain(v0.iter()).all(|x| x.is_finite()) && dt.is_finite();
    if !ok || r0.norm() <= 0.0 {
        return Err(ExoError::NonFinite { context: "Kepler propagation input" });
    }
    Ok(())
}

/// Propagates (r₀, v₀) by Δt under inverse-square gravity (μ = 1). Δt may be negative.
pub fn propagate(
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt: f64,
) -> Result<(Vector3<f64>, Vector3<f64>), ExoError> {
    check_input(r0, v0, dt)?;
    let chi = solve_chi(r0, v0, dt)?;
    let y = state_from_chi([r0.x, r0.y, r0.z], [v0.x, v0.y, v0.z], dt, chi);
    let out = (Vector3::new(y[0], y[1], y[2]), Vector3::new(y[3], y[4], y[5]));
    if out.0.iter().chain(out.1.iter()).all(|x| x.is_finite()) {
        Ok(out)
    } else {
        Err(ExoError::NonFinite { context: "Kepler propagation output" })
    }
}

/// Propagates (r₀, v₀) by Δt and returns the state-transition matrix and time derivative.
pub fn propagate_with_stm(
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    dt: f64,
) -> Result<KeplerSolution, ExoError> {
    check_input(r0, v0, dt)?;
    let chi = solve_chi(r0, v0, dt)?;
    let x = SVector::<f64, 7>::from_column_slice(&[r0.x, r0.y, r0.z, v0.x, v0.y, v0.z, dt]);
    let (y, j) = jacobian(
        |z: SVector<DualSVec64<7>, 7>| {
            SVector::<DualSVec64<7>, 6>::from(state_from_chi(
                [z[0], z[1], z[2]],
                [z[3], z[4], z[5]],
                z[6],
                chi,
            ))
        },
        &x,
    );
    let stm = j.fixed_view::<6, 6>(0, 0).into_owned();
    let d_dt = j.fixed_view::<6, 1>(0, 6).into_owned();
    let sol = KeplerSolution {
        r: y.fixed_rows::<3>(0).into_owned(),
        v: y.fixed_rows::<3>(3).into_owned(),
        stm,
        d_dt,
    };
    if y.iter().chain(j.iter()).all(|x| x.is_finite()) {
        Ok(sol)
    } else {
        Err(ExoError::NonFinite { context: "Kepler state-transition matrix" })
    }
}

#[cfg(test)]
mod tests;
