//! Tests of the universal-variable Kepler solution against RK4 integration, invariants and
//! finite differences.

use super::*;
use proptest::prelude::*;

/// RK4 two-body integration (μ = 1) with `n` fixed steps: the independent oracle.
fn rk4(r0: &Vector3<f64>, v0: &Vector3<f64>, dt: f64, n: usize) -> (Vector3<f64>, Vector3<f64>) {
    let acc = |r: &Vector3<f64>| -r / r.norm().powi(3);
    let h = dt / n as f64;
    let (mut r, mut v) = (*r0, *v0);
    for _ in 0..n {
        let (k1r, k1v) = (v, acc(&r));
        let (k2r, k2v) = (v + 0.5 * h * k1v, acc(&(r + 0.5 * h * k1r)));
        let (k3r, k3v) = (v + 0.5 * h * k2v, acc(&(r + 0.5 * h * k2r)));
        let (k4r, k4v) = (v + h * k3v, acc(&(r + h * k3r)));
        r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    (r, v)
}

/// RK4 with h ≈ 2e-4 over a few time units: global error ~1e-13 (checked by halving h).
const RK_TOL: f64 = 1e-10;

#[test]
fn matches_rk4_elliptic_parabolic_hyperbolic() {
    let r0 = Vector3::<f64>::new(1.05, 0.1, -0.02);
    let rn = r0.norm();
    let dir = Vector3::<f64>::new(-0.1, 1.0, 0.3).normalize();
    // speeds: circular-ish, eccentric, exactly parabolic, hyperbolic
    let speeds: [f64; 4] = [1.0 / rn.sqrt(), 1.2 / rn.sqrt(), (2.0 / rn).sqrt(), 1.7 / rn.sqrt()];
    for (k, speed) in speeds.into_iter().enumerate() {
        let v0 = dir * speed;
        for dt in [0.01, 0.7, 3.0, -1.5] {
            let (r, v) = propagate(&r0, &v0, dt).expect("propagates");
            let n = ((dt.abs() / 2e-4).ceil() as usize).max(10);
            let (rr, vr) = rk4(&r0, &v0, dt, n);
            let e = (r - rr).norm().max((v - vr).norm());
            assert!(e < RK_TOL, "case {k} dt {dt}: error {e:e}");
        }
    }
}

#[test]
fn zero_time_is_identity_and_time_derivative_is_the_dynamics() {
    let r0 = Vector3::new(1.1, 0.0, 0.0);
    let v0 = Vector3::new(0.1, 0.9, 0.2);
    let s = propagate_with_stm(&r0, &v0, 0.0).unwrap();
    assert!((s.r - r0).norm() < 1e-15 && (s.v - v0).norm() < 1e-15);
    assert!((s.stm - Matrix6::identity()).norm() < 1e-13);
    let s = propagate_with_stm(&r0, &v0, 0.8).unwrap();
    let f = Vector6::new(s.v.x, s.v.y, s.v.z, 0.0, 0.0, 0.0);
    let a = -s.r / s.r.norm().powi(3);
    let expected = Vector6::new(f[0], f[1], f[2], a.x, a.y, a.z);
    assert!((s.d_dt - expected).norm() < 1e-12, "{:?}", s.d_dt - expected);
}

#[test]
fn rejects_non_finite_input() {
    let r0 = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(propagate(&r0, &Vector3::zeros(), 1.0).is_err());
    assert!(propagate(&Vector3::zeros(), &Vector3::zeros(), 1.0).is_err());
}

fn state_strategy() -> impl Strategy<Value = (Vector3<f64>, Vector3<f64>, f64)> {
    (
        prop::array::uniform3(-1.0..1.0f64),
        prop::array::uniform3(-1.0..1.0f64),
        1.0..1.5f64,
        0.5..1.35f64,
        -2.0..2.0f64,
    )
        .prop_filter_map("non-degenerate", |(a, b, rn, vfac, dt)| {
            let ra = Vector3::from(a);
            let vb = Vector3::from(b);
            if ra.norm() < 0.1
                || vb.norm() < 0.1
                || ra.cross(&vb).norm() < 0.05 * ra.norm() * vb.norm()
            {
                return None;
            }
            let r = ra.normalize() * rn;
            let v = vb.normalize() * vfac / rn.sqrt();
            Some((r, v, dt))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn energy_and_angular_momentum_are_invariant((r0, v0, dt) in state_strategy()) {
        let (r, v) = propagate(&r0, &v0, dt).unwrap();
        let e0 = 0.5 * v0.norm_squared() - 1.0 / r0.norm();
        let e1 = 0.5 * v.norm_squared() - 1.0 / r.norm();
        prop_assert!((e0 - e1).abs() < 1e-12, "energy {e0} vs {e1}");
        prop_assert!((r0.cross(&v0) - r.cross(&v)).norm() < 1e-12);
    }

    #[test]
    fn forward_then_backward_round_trips((r0, v0, dt) in state_strategy()) {
        let (r, v) = propagate(&r0, &v0, dt).unwrap();
        let (rb, vb) = propagate(&r, &v, -dt).unwrap();
        prop_assert!((rb - r0).norm() < 1e-11 && (vb - v0).norm() < 1e-11, "{} {}", (rb - r0).norm(), (vb - v0).norm());
    }

    #[test]
    fn stm_matches_central_differences((r0, v0, dt) in state_strategy()) {
        let s = propagate_with_stm(&r0, &v0, dt).unwrap();
        let h = 1e-6;
        for j in 0..7 {
            let mut xp = [r0.x, r0.y, r0.z, v0.x, v0.y, v0.z, dt];
            let mut xm = xp;
            xp[j] += h;
            xm[j] -= h;
            let (rp, vp) = propagate(&Vector3::new(xp[0], xp[1], xp[2]), &Vector3::new(xp[3], xp[4], xp[5]), xp[6]).unwrap();
            let (rm, vm) = propagate(&Vector3::new(xm[0], xm[1], xm[2]), &Vector3::new(xm[3], xm[4], xm[5]), xm[6]).unwrap();
            for i in 0..6 {
                let fd = if i < 3 { (rp[i] - rm[i]) / (2.0 * h) } else { (vp[i - 3] - vm[i - 3]) / (2.0 * h) };
                let an = if j < 6 { s.stm[(i, j)] } else { s.d_dt[i] };
                // central differences: truncation ~h²·|x'''| ≈ 1e-11, rounding ~1e-16/h·10 ≈ 1e-9
                prop_assert!((fd - an).abs() < 1e-6 * (1.0 + an.abs()), "({i},{j}): fd {fd} an {an}");
            }
        }
    }
}
