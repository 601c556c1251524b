//! Test support: an independent element → state construction, random frames, the costate
//! oracle p = −∂φ/∂x + (∂Ψ/∂x)ᵀν, and a central-difference Jacobian.

use nalgebra::{DMatrix, Matrix3, Rotation3, SMatrix, Unit, Vector3, Vector6};

use crate::{EciAxes, Objective, Terminal, TerminalConditions};

/// Oracle tolerance on the transversality residuals (non-dimensional): the Γ are sums of
/// products of O(1–10) terms, so 1e-10 leaves ~1e4 ε of round-off headroom.
pub const ORACLE_TOL: f64 = 1e-10;
/// Relative tolerance analytic vs finite-difference Jacobian (Richardson-extrapolated central
/// differences, truncation O(h⁴) with h = 2e-5·scale, round-off ~ε/h ≈ 1e-11 of the row scale).
pub const JAC_REL_TOL: f64 = 1e-6;

/// Solver frame rotated from ECI by an axis-angle (so frame vectors are not the unit axes).
pub fn axes_from(axis: [f64; 3], angle: f64) -> EciAxes {
    let ax = Vector3::from(axis);
    let rot = if ax.norm() < 1e-6 {
        Rotation3::identity()
    } else {
        Rotation3::from_axis_angle(&Unit::new_normalize(ax), angle)
    };
    let m: Matrix3<f64> = rot.into_inner();
    EciAxes::from_dcm(&m).expect("rotation columns are orthonormal")
}

/// Orbit normal from (i, Ω), §9.2 eq. (14), written independently of `EciAxes::orbit_normal`.
pub fn normal(i: f64, raan: f64, axes: &EciAxes) -> Vector3<f64> {
    let nhat = axes.x() * raan.cos() + axes.y() * raan.sin();
    let m = axes.north().cross(&nhat);
    // ĥ = cos i · z − sin i · (z × n̂): node n̂, plane tilted about n̂ by i.
    axes.north() * i.cos() - m * i.sin()
}

/// (r, V) from (a, e, i, Ω, ω, ν), μ = 1, through the node frame
/// r = r (cos u n̂ + sin u m̂), V = √(1/p)[−(sin u + e sin ω) n̂ + (cos u + e cos ω) m̂].
pub fn state(el: [f64; 6], axes: &EciAxes) -> (Vector3<f64>, Vector3<f64>) {
    let [a, e, i, raan, w, nu] = el;
    let nhat = axes.x() * raan.cos() + axes.y() * raan.sin();
    let hhat = normal(i, raan, axes);
    let mhat = hhat.cross(&nhat);
    let p = a * (1.0 - e * e);
    let rr = p / (1.0 + e * nu.cos());
    let u = w + nu;
    let r = (nhat * u.cos() + mhat * u.sin()) * rr;
    let v = (nhat * -(u.sin() + e * w.sin()) + mhat * (u.cos() + e * w.cos())) * (1.0 / p).sqrt();
    (r, v)
}

/// Terminal with the costate of eqs. (25)–(26): p = −∂φ/∂x + (∂Ψ/∂x)ᵀν, ∂Ψ/∂x from `mode`.
pub fn oracle<M: TerminalConditions + ?Sized>(
    mode: &M,
    objective: Objective,
    r: Vector3<f64>,
    v: Vector3<f64>,
    nu: &[f64],
) -> Terminal {
    let t0 = Terminal { r, v, p_r: Vector3::zeros(), p_v: Vector3::zeros() };
    let j = mode.jacobian(&t0);
    let mut p = -objective.gradient(&r, &v);
    for i in 0..mode.n_constraints() {
        for c in 0..6 {
            p[c] += j[(i, c)] * nu[i];
        }
    }
    Terminal {
        r,
        v,
        p_r: p.fixed_rows::<3>(0).into_owned(),
        p_v: p.fixed_rows::<3>(3).into_owned(),
    }
}

/// Central-difference 6×12 Jacobian with one Richardson step, (4D(h/2) − D(h))/3, O(h⁴):
/// near-circular perturbed states have third derivatives ~1/e that spoil a plain O(h²) check.
pub fn fd_jacobian<M: TerminalConditions + ?Sized>(mode: &M, t: &Terminal) -> SMatrix<f64, 6, 12> {
    let x = t.to_vector();
    let mut j = SMatrix::<f64, 6, 12>::zeros();
    let central = |c: usize, h: f64| {
        let mut xp = x;
        let mut xm = x;
        xp[c] += h;
        xm[c] -= h;
        (mode.residual(&Terminal::from_vector(&xp)) - mode.residual(&Terminal::from_vector(&xm)))
            / (2.0 * h)
    };
    for c in 0..12 {
        let h = 2e-5 * x[c].abs().max(1.0);
        let d = (central(c, 0.5 * h) * 4.0 - central(c, h)) / 3.0;
        j.set_column(c, &d);
    }
    j
}

/// Asserts analytic and central-difference Jacobians agree, row-scaled.
#[track_caller]
pub fn check_jacobian<M: TerminalConditions + ?Sized>(mode: &M, t: &Terminal) {
    let ja = mode.jacobian(t);
    let jf = fd_jacobian(mode, t);
    for i in 0..6 {
        let scale = ja.row(i).amax().max(1e-3);
        let err = (ja.row(i) - jf.row(i)).amax();
        assert!(
            err <= JAC_REL_TOL * scale,
            "row {i}: analytic {} vs fd {} (err {err:e}, scale {scale:e})",
            ja.row(i),
            jf.row(i)
        );
    }
}

/// σ_min/σ_max of the 6×12 Jacobian.
pub fn jacobian_rank_ratio<M: TerminalConditions + ?Sized>(mode: &M, t: &Terminal) -> f64 {
    let j = mode.jacobian(t);
    let sv = DMatrix::from_fn(6, 12, |i, c| j[(i, c)]).singular_values();
    sv.min() / sv.max()
}

/// The transversality rows k..6 of the residual.
pub fn gamma<M: TerminalConditions + ?Sized>(mode: &M, t: &Terminal) -> Vector6<f64> {
    let mut f = mode.residual(t);
    for i in 0..mode.n_constraints() {
        f[i] = 0.0;
    }
    f
}

/// The constraint rows 0..k of the residual.
pub fn psi<M: TerminalConditions + ?Sized>(mode: &M, t: &Terminal) -> Vector6<f64> {
    let mut f = mode.residual(t);
    for i in mode.n_constraints()..6 {
        f[i] = 0.0;
    }
    f
}
