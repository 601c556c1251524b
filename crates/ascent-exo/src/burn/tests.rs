//! Burn-arc tests: closed form + Milne quadrature against RK4 on the same linear-gravity,
//! primer-steered dynamics; analytic partials against central differences.

use super::*;
use crate::node::pack;
use crate::units::Units;
use proptest::prelude::*;

/// X-37 burn of exo-test-state.md (Table 5: 29,269 N, ṁ = 9.044265 kg/s, 5,443 kg).
fn x37(n_sub: usize) -> BurnModel {
    let u = Units::earth();
    BurnModel {
        omega: 0.95,
        thrust_kg: 29_269.0 / u.accel_m_s2,
        m0_kg: 5_443.0,
        q_kg: 9.044265 * u.time_s,
        n_sub,
    }
}

fn y0() -> Y {
    pack(
        &Vector3::new(1.0141, 0.02, 0.01),
        &Vector3::new(0.05, 0.32, 0.2),
        &Vector3::new(0.6, 0.1, -0.2),
        &Vector3::new(0.3, 0.8, 0.4),
    )
}

/// RK4 of r' = V, V' = −ω²r + A_T 1_pV with the closed-form primer (the oracle).
fn rk4(b: &BurnModel, y0: &Y, t: f64, n: usize) -> (Vector3<f64>, Vector3<f64>) {
    let (pr0, pv0) = (block(y0, 2), block(y0, 3));
    let f = |z: f64, r: &Vector3<f64>, v: &Vector3<f64>| {
        let (_, pv) = costate_at(b.omega, &pr0, &pv0, z);
        let a = b.thrust_kg / (b.m0_kg - b.q_kg * z);
        (*v, -b.omega * b.omega * r + a * pv.normalize())
    };
    let h = t / n as f64;
    let (mut r, mut v) = (block(y0, 0), block(y0, 1));
    for i in 0..n {
        let z = i as f64 * h;
        let (k1r, k1v) = f(z, &r, &v);
        let (k2r, k2v) = f(z + 0.5 * h, &(r + 0.5 * h * k1r), &(v + 0.5 * h * k1v));
        let (k3r, k3v) = f(z + 0.5 * h, &(r + 0.5 * h * k2r), &(v + 0.5 * h * k2v));
        let (k4r, k4v) = f(z + h, &(r + h * k3r), &(v + h * k3v));
        r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    (r, v)
}

#[test]
fn milne_error_vs_subintervals() {
    let units = Units::earth();
    let t = 335.0 / units.time_s;
    let (rr, vr) = rk4(&x37(1), &y0(), t, 20_000);
    let mut errors = Vec::new();
    for n in [1usize, 2, 3, 4, 6, 8, 12] {
        let m = x37(n).propagate(&y0(), t, false).unwrap();
        let e = (block(&m.y1, 0) - rr).norm().max((block(&m.y1, 1) - vr).norm());
        println!("n_sub = {n}: end-state error {e:.3e} (non-dimensional)");
        errors.push((n, e));
    }
    // Convergence: the error must fall by at least 2^4 from n = 1 to n = 2, and the crate's
    // default n (⌈335/30⌉ = 12) must be below 2e-10 R₀ (1.3 mm).
    assert!(errors[1].1 < errors[0].1 / 16.0, "{errors:?}");
    assert_eq!(n_sub_for(335.0), 12);
    assert!(errors[6].1 < 2e-10, "{errors:?}");
}

#[test]
fn scan_sweep_matches_propagate_at_every_step() {
    // The cold-start scan's one-pass sweep (one Milne panel per step, sin/cos by recurrence)
    // against a full propagation with the same panel count at each step end.
    let units = Units::earth();
    let b = x37(1);
    let t_step = 30.0 / units.time_s;
    let mut ends = Vec::new();
    b.sweep(&y0(), t_step, 19, &mut ends).unwrap();
    assert_eq!(ends.len(), 19);
    let mut worst: f64 = 0.0;
    for (i, y) in ends.iter().enumerate() {
        let n = i + 1;
        let exact = x37(n).propagate(&y0(), n as f64 * t_step, false).unwrap().y1;
        worst = worst.max((y - exact).amax());
    }
    println!("sweep vs propagate (same panels): worst node difference {worst:.2e}");
    assert!(worst < 1e-12, "{worst}");
    // Past burn-out the sweep stops with the depletion error, keeping the earlier nodes.
    let mut ends = Vec::new();
    let t_empty = b.m0_kg / b.q_kg;
    let r = b.sweep(&y0(), 0.3 * t_empty, 4, &mut ends);
    assert!(matches!(r, Err(ExoError::MassDepleted { .. })) && ends.len() == 3, "{r:?}");
}

#[test]
fn zero_duration_is_identity() {
    let m = x37(2).propagate(&y0(), 0.0, true).unwrap();
    assert!((m.y1 - y0()).norm() < 1e-15);
    assert!((m.d_y0 - M12::identity()).norm() < 1e-15);
}

#[test]
fn mass_depletion_is_an_error() {
    let b = x37(1);
    let t_empty = b.m0_kg / b.q_kg;
    assert!(matches!(
        b.propagate(&y0(), 1.01 * t_empty, false),
        Err(ExoError::MassDepleted { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn partials_match_central_differences(
        d in prop::array::uniform12(-0.3..0.3f64),
        t in 0.05..0.5f64,
        n in 1usize..4,
        omega in 0.8..1.0f64,
    ) {
        let mut b = x37(n);
        b.omega = omega;
        let y = y0() + Y::from_column_slice(&d);
        let m = b.propagate(&y, t, true).unwrap();
        let h = 1e-6;
        for j in 0..13 {
            let (p, q) = if j < 12 {
                let mut e = Y::zeros();
                e[j] = h;
                (b.propagate(&(y + e), t, false).unwrap().y1, b.propagate(&(y - e), t, false).unwrap().y1)
            } else {
                (b.propagate(&y, t + h, false).unwrap().y1, b.propagate(&y, t - h, false).unwrap().y1)
            };
            let fd = (p - q) / (2.0 * h);
            let an = if j < 12 { m.d_y0.column(j).into_owned() } else { m.d_t };
            // central differences: error ~h²·|y'''| + 1e-16/h ≈ 1e-10; allow 1e-6 relative.
            prop_assert!((fd - an).norm() < 1e-6 * (1.0 + an.norm()), "column {j}: fd {fd:?} an {an:?}");
        }
    }
}
