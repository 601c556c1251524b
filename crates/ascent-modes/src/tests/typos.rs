//! The report formulas found wrong or degenerate, evaluated as printed.

use nalgebra::Vector3;

use super::named::gamma_rel;
use super::support::{axes_from, oracle, state};
use crate::{Mode31, Mode46, Objective, Terminal, TerminalConditions};

/// §9.4 eq. (45) exactly as printed (r*, V* to the first power).
fn eq45_printed(t: &Terminal, rs: f64, vs: f64, gamma: f64) -> f64 {
    t.v.dot(&t.p_r) * rs - t.r.dot(&t.p_v) * vs
        + rs * vs * gamma.sin() * (t.v.dot(&t.p_v) - t.r.dot(&t.p_r))
}

/// The ξ of §9.1 eq. (13) as printed: (α r×V_N, β V×r_N).
fn eq13_xi(
    r: &Vector3<f64>,
    v: &Vector3<f64>,
    north: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let h = r.cross(v);
    let rn = r.cross(north);
    let vn = v.cross(north);
    let alpha = r.cross(&h).dot(&v.cross(&rn));
    let beta = v.cross(&h).dot(&r.cross(&vn));
    (r.cross(&vn) * alpha, v.cross(&rn) * beta)
}

#[test]
fn eq45_as_printed_fails_the_oracle_and_the_correction_passes() {
    let axes = axes_from([0.2, 0.7, -0.1], 0.8);
    let (r, v) = state([1.4, 0.3, 0.9, 1.0, 0.6, 1.2], &axes);
    let gamma = (r.dot(&v) / (r.norm() * v.norm())).asin();
    let mode = Mode46::new(r.norm(), v.norm(), 0.9, gamma, axes.north()).unwrap();
    let t = oracle(&mode, Objective::MinimumPropellant, r, v, &[0.3, -0.5, 0.8, 0.4]);
    let printed = eq45_printed(&t, r.norm(), v.norm(), gamma);
    let corrected = mode.residual(&t)[4];
    assert!(printed.abs() > 1e-3, "printed eq. (45) = {printed:e} should not vanish");
    assert!(corrected.abs() < 1e-12, "corrected eq. (45) = {corrected:e}");
}

/// σ_min/σ_max of [ξ₁₁ ξ₁₂ ξ₁₃] (6×3) with the printed ξ₁₃.
fn eq13_independence(r: &Vector3<f64>, v: &Vector3<f64>, north: &Vector3<f64>) -> f64 {
    let h = r.cross(v);
    let c1 = h.dot(&r.cross(north));
    let c2 = h.dot(&v.cross(north));
    let (xr, xv) = eq13_xi(r, v, north);
    let cols = [[h * c1, h * c2], [v * r.norm().powi(3), -r], [xr, xv]];
    let m = nalgebra::DMatrix::from_fn(6, 3, |i, c| {
        let n = (cols[c][0].norm_squared() + cols[c][1].norm_squared()).sqrt();
        cols[c][i / 3][i % 3] / n.max(1e-300)
    });
    let sv = m.singular_values();
    sv.min() / sv.max()
}

#[test]
fn eq13_as_printed_degenerates_at_apses_and_at_90_deg_latitude_argument() {
    let axes = axes_from([0.0, 0.0, 0.0], 0.0);
    let north = axes.north();
    let mode = Mode31::new(1.3, 0.1, 0.9, north).unwrap();
    let p = (Vector3::new(0.3, -0.2, 0.5), Vector3::new(-0.1, 0.4, 0.2));
    // ξ₁₃ vanishes identically at perigee and apogee (any ω): the printed (13) is 0 = 0 there.
    for (w, nu) in [(0.7, 0.0), (0.7, std::f64::consts::PI), (2.1, 0.0)] {
        let (r, v) = state([1.3, 0.1, 0.9, 0.4, w, nu], &axes);
        let (xr, xv) = eq13_xi(&r, &v, &north);
        let scale = r.norm().powi(5) * v.norm().powi(5);
        assert!(xr.norm() + xv.norm() < 1e-14 * scale, "printed ξ₁₃ = {xr} {xv} at ω={w}, ν={nu}");
    }
    // At argument of latitude u = ±90° it falls into span(ξ₁₁, ξ₁₂).
    for (w, nu) in
        [(0.2, 0.5 * std::f64::consts::PI - 0.2), (1.0, -0.5 * std::f64::consts::PI - 1.0)]
    {
        let (r, v) = state([1.3, 0.1, 0.9, 0.4, w, nu], &axes);
        let ratio = eq13_independence(&r, &v, &north);
        assert!(ratio < 1e-7, "printed ξ₁₃ independent at u = 90° (ratio {ratio:e})");
    }
    // Generic point: independent (so the printed formula is a valid condition there).
    let (r, v) = state([1.3, 0.1, 0.9, 0.4, 0.5, 1.0], &axes);
    assert!(eq13_independence(&r, &v, &north) > 1e-3);
    // The replacement keeps the Mode 31 Jacobian at full rank at all of these points.
    for (w, nu) in
        [(0.7, 0.0), (0.7, std::f64::consts::PI), (0.2, 0.5 * std::f64::consts::PI - 0.2)]
    {
        let (r, v) = state([1.3, 0.1, 0.9, 0.4, w, nu], &axes);
        let t = Terminal { r, v, p_r: p.0, p_v: p.1 };
        assert!(gamma_rel(&mode, Objective::MinimumPropellant, &t) > 1e-3);
        let j = mode.jacobian(&t);
        let sv = nalgebra::DMatrix::from_fn(6, 12, |i, c| j[(i, c)]).singular_values();
        assert!(sv.min() / sv.max() > 1e-6, "Mode 31 Jacobian rank at ω={w}, ν={nu}");
    }
}
