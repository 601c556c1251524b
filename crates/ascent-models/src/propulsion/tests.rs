//! Tests of the thrust curve (RSRM trace, exact integrals, option-C scaling, validation) and of
//! the [`Propulsion`] enum.

use super::*;
use crate::earth::G0_STANDARD_M_S2;
use proptest::prelude::*;

/// Newtons per pound-force (exact by definition: 0.45359237 kg × 9.80665 m/s²).
const NEWTON_PER_LBF: f64 = 4.448_221_615_260_5;

/// RSRM nozzle exit area, m² (JSBSim `engine/SRB_nozzle.xml`, 122.1 ft²; note §2.3).
const RSRM_EXIT_AREA_M2: f64 = 11.343;

/// RSRM compact vacuum trace (note `environment-and-vehicles.md` §2.3, from JSBSim
/// `engine/SRB.xml`): (time s, F_vac lbf).
const RSRM_COMPACT: [(f64, f64); 39] = [
    (0.0, 0.0),
    (0.2, 3_060_000.0),
    (1.0, 3_166_999.0),
    (5.0, 3_222_999.0),
    (10.0, 3_308_999.0),
    (15.0, 3_315_999.0),
    (20.0, 3_331_999.0),
    (22.0, 3_318_999.0),
    (25.0, 3_142_999.0),
    (30.0, 2_936_999.0),
    (35.0, 2_771_999.0),
    (40.0, 2_624_999.0),
    (45.0, 2_511_999.0),
    (50.0, 2_389_000.0),
    (52.0, 2_372_000.0),
    (55.0, 2_390_000.0),
    (60.0, 2_454_000.0),
    (65.0, 2_506_999.0),
    (70.0, 2_553_999.0),
    (75.0, 2_578_999.0),
    (77.0, 2_582_999.0),
    (80.0, 2_519_999.0),
    (85.0, 2_390_000.0),
    (90.0, 2_213_000.0),
    (95.0, 2_126_000.0),
    (100.0, 1_988_000.0),
    (105.0, 1_824_000.0),
    (110.0, 1_682_000.0),
    (111.0, 1_605_000.0),
    (112.0, 1_490_000.0),
    (113.0, 1_315_000.0),
    (114.0, 1_082_000.0),
    (115.0, 842_000.0),
    (116.0, 671_000.0),
    (118.0, 430_000.0),
    (120.0, 264_000.0),
    (122.0, 137_000.0),
    (124.0, 68_000.0),
    (125.0, 0.0),
];

/// RSRM vacuum I_sp implied by the full JSBSim table, s (note §2.3: 1.32299e9 N·s from
/// 505,344 kg).
const RSRM_ISP_S: f64 = 266.96;

/// Relative tolerance for identities that hold exactly up to rounding.
const EXACT_REL_TOL: f64 = 1e-12;

fn rsrm(interpolation: CurveInterpolation) -> ThrustCurve {
    ThrustCurve::new(ThrustCurveParams {
        times_s: RSRM_COMPACT.iter().map(|p| p.0).collect(),
        vacuum_thrust_newton: RSRM_COMPACT.iter().map(|p| p.1 * NEWTON_PER_LBF).collect(),
        mass_flow: CurveMassFlow::ConstantIsp { vacuum_isp_s: RSRM_ISP_S },
        nozzle_exit_area_m2: RSRM_EXIT_AREA_M2,
        g0_m_s2: G0_STANDARD_M_S2,
        interpolation,
    })
    .expect("valid RSRM trace")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Composite Simpson rule of `f` on [a, b] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + h * i as f64);
    }
    s * h / 3.0
}

#[test]
fn val_note_rsrm_compact_impulse_is_the_trapezoid_of_the_table() {
    let c = rsrm(CurveInterpolation::Linear);
    let trapezoid: f64 = RSRM_COMPACT
        .windows(2)
        .map(|w| (w[1].0 - w[0].0) * 0.5 * (w[0].1 + w[1].1) * NEWTON_PER_LBF)
        .sum();
    let got = c.total_impulse_newton_s();
    assert!(rel(got, trapezoid) < EXACT_REL_TOL, "I = {got}, trapezoid = {trapezoid}");
    // Note §2.3: the full per-second JSBSim table integrates to 1.32299e9 N·s; the compact
    // table drops intermediate seconds, so it differs slightly (measured: 0.02 %).
    const COMPACT_VS_FULL_REL_TOL: f64 = 1e-3;
    assert!(rel(got, 1.32299e9) < COMPACT_VS_FULL_REL_TOL, "I = {got}");
    let m = c.total_propellant_kg();
    assert!(rel(m, got / (G0_STANDARD_M_S2 * RSRM_ISP_S)) < EXACT_REL_TOL, "m_p = {m}");
    assert!(rel(c.effective_vacuum_isp_s(), RSRM_ISP_S) < EXACT_REL_TOL);
    assert_eq!(c.burn_time_s(), 125.0);
    assert_eq!(c.ignition_time_s(), 0.2);
}

#[test]
fn val_note_rsrm_sea_level_liftoff_thrust() {
    // Note §2.3: at 1 s T_vac = 14.088 MN; minus p0 A_e = 1.149 MN gives 12.94 MN.
    const THRUST_TOL_NEWTON: f64 = 5.0e3; // printed to 4 significant figures
    let c = rsrm(CurveInterpolation::Linear);
    let sl = c.thrust_newton(1.0, 101_325.0);
    assert!((sl - 12.94e6).abs() < THRUST_TOL_NEWTON, "T_SL(1 s) = {sl}");
    assert_eq!(c.thrust_newton(130.0, 0.0), 0.0);
    assert_eq!(c.mass_flow_kg_s(-1.0), 0.0);
}

#[test]
fn monotone_cubic_integral_matches_quadrature_and_does_not_overshoot() {
    let c = rsrm(CurveInterpolation::MonotoneCubic);
    let t = c.times_s().to_vec();
    let f = c.vacuum_thrust_table_newton().to_vec();
    // Simpson on each interval separately (the interpolant is a cubic there: Simpson is exact).
    let quad: f64 =
        t.windows(2).map(|w| simpson(|x| c.vacuum_thrust_newton(x), w[0], w[1], 2)).sum();
    let got = c.total_impulse_newton_s();
    assert!(rel(got, quad) < 1e-10, "I = {got}, Simpson = {quad}");
    for k in 0..t.len() - 1 {
        let (lo, hi) = (f[k].min(f[k + 1]), f[k].max(f[k + 1]));
        for j in 1..10 {
            let x = t[k] + (t[k + 1] - t[k]) * j as f64 / 10.0;
            let v = c.vacuum_thrust_newton(x);
            assert!(v >= lo - 1e-6 && v <= hi + 1e-6, "overshoot at {x}: {v} not in [{lo}, {hi}]");
        }
    }
    // Partial integrals agree with quadrature too.
    let partial = c.impulse_until_newton_s(52.5);
    let quad_partial: f64 = t
        .windows(2)
        .filter(|w| w[0] < 52.5)
        .map(|w| simpson(|x| c.vacuum_thrust_newton(x), w[0], w[1].min(52.5), 2))
        .sum();
    assert!(rel(partial, quad_partial) < 1e-10, "I(52.5) = {partial} vs {quad_partial}");
}

#[test]
fn time_to_burn_inverts_the_running_propellant() {
    const TIME_TOL_S: f64 = 1e-9;
    for interp in [CurveInterpolation::Linear, CurveInterpolation::MonotoneCubic] {
        let c = rsrm(interp);
        for &t in &[0.1, 0.7, 21.0, 52.0, 99.3, 124.5] {
            let m = c.propellant_burned_until_kg(t);
            let back = c.time_to_burn_s(m).expect("within the curve");
            assert!((back - t).abs() < TIME_TOL_S, "{interp:?}: t = {t}, back = {back}");
        }
        assert_eq!(c.time_to_burn_s(2.0 * c.total_propellant_kg()), None);
    }
}

#[test]
fn scaling_laws_thrust_factor_and_time_stretch() {
    for interp in [CurveInterpolation::Linear, CurveInterpolation::MonotoneCubic] {
        let c = rsrm(interp);
        let (i0, m0) = (c.total_impulse_newton_s(), c.total_propellant_kg());
        let k = c.scaled(1.25, 1.0, None).unwrap();
        assert!(rel(k.total_impulse_newton_s(), 1.25 * i0) < EXACT_REL_TOL, "{interp:?}");
        assert!(rel(k.total_propellant_kg(), 1.25 * m0) < EXACT_REL_TOL, "{interp:?}");
        let s = c.scaled(1.0, 1.0155, None).unwrap();
        assert!(rel(s.total_impulse_newton_s(), 1.0155 * i0) < EXACT_REL_TOL, "{interp:?}");
        assert!(rel(s.burn_time_s(), 1.0155 * 125.0) < EXACT_REL_TOL);
        assert!(rel(s.vacuum_thrust_newton(1.0155 * 33.3), c.vacuum_thrust_newton(33.3)) < 1e-12);
    }
}

#[test]
fn val_note_option_c_capped_five_segment_curve() {
    // Note §2.4 option C: F5(t) = min(1.25 F4(t/1.0155), 17.19 MN); total I_vac ≈ 1.654e9 N·s
    // (printed to 4 figures, computed on the full per-second table) and burn end ≈ 127 s.
    const IMPULSE_REL_TOL: f64 = 2e-3; // compact vs full table (0.02 %) + 4-figure rounding
    let (k, s, cap) = (1.25, 1.0155, 17.19e6);
    let c = rsrm(CurveInterpolation::Linear);
    let c5 = c.scaled(k, s, Some(cap)).unwrap();
    assert!(
        rel(c5.total_impulse_newton_s(), 1.654e9) < IMPULSE_REL_TOL,
        "I5 = {}",
        c5.total_impulse_newton_s()
    );
    assert_eq!(c5.peak_vacuum_thrust_newton(), cap);
    assert!((c5.burn_time_s() - 126.94).abs() < 0.01, "t_b = {}", c5.burn_time_s());
    // A linear curve with the inserted crossings is exactly min(k F(t/s), cap) everywhere.
    for j in 0..=2000 {
        let t = c5.burn_time_s() * j as f64 / 2000.0;
        let expected = (k * c.vacuum_thrust_newton(t / s)).min(cap);
        let got = c5.vacuum_thrust_newton(t);
        assert!((got - expected).abs() < 1e-6 * cap, "t = {t}: {got} vs {expected}");
    }
    // The instantaneous I_sp is kept at the tabulated points.
    assert!(
        rel(c5.effective_vacuum_isp_s(), RSRM_ISP_S) < 1e-9,
        "I_sp = {}",
        c5.effective_vacuum_isp_s()
    );
}

#[test]
fn val_report_notes_ares_first_stage_rescaled_to_table_17() {
    // report-notes.md (Table 17): RSRM trace rescaled to 504,516 kg × 268.8 s × g0 from
    // 504,516 kg; the report's "13,964 kN at 0.7 s" is a check point.
    const CHECKPOINT_REL_TOL: f64 = 5e-3; // the trace is a surrogate (measured 0.15 %)
    let target_i = 504_516.0 * 268.8 * G0_STANDARD_M_S2;
    let c = rsrm(CurveInterpolation::Linear).rescaled_to_totals(target_i, 504_516.0).unwrap();
    assert!(rel(c.total_impulse_newton_s(), target_i) < EXACT_REL_TOL);
    assert!(rel(c.total_propellant_kg(), 504_516.0) < EXACT_REL_TOL);
    assert!(rel(c.effective_vacuum_isp_s(), 268.8) < EXACT_REL_TOL);
    let f07 = c.vacuum_thrust_newton(0.7);
    assert!(rel(f07, 13_964e3) < CHECKPOINT_REL_TOL, "F(0.7 s) = {f07}");
    let by_impulse = rsrm(CurveInterpolation::Linear).rescaled_to_impulse(target_i).unwrap();
    assert!(rel(by_impulse.total_impulse_newton_s(), target_i) < EXACT_REL_TOL);
    assert!(rel(by_impulse.effective_vacuum_isp_s(), RSRM_ISP_S) < EXACT_REL_TOL);
}

#[test]
fn srb_dispersion_factors_scale_thrust_and_mass_flow() {
    // Table 19: SRB vacuum thrust and mass-flow scale factors (independent).
    let c = rsrm(CurveInterpolation::Linear);
    let d = c
        .dispersed(&PropulsionDispersion {
            thrust_factor: 1.003333,
            mass_flow: MassFlowDispersion::Factor(0.996667),
        })
        .unwrap();
    assert!(rel(d.total_impulse_newton_s(), 1.003333 * c.total_impulse_newton_s()) < EXACT_REL_TOL);
    assert!(rel(d.total_propellant_kg(), 0.996667 * c.total_propellant_kg()) < EXACT_REL_TOL);
    assert!(rel(d.mass_flow_kg_s(40.0), 0.996667 * c.mass_flow_kg_s(40.0)) < EXACT_REL_TOL);
    // I_sp delta: ṁ follows T and I_sp.
    let d = c
        .dispersed(&PropulsionDispersion {
            thrust_factor: 1.0,
            mass_flow: MassFlowDispersion::IspDelta { isp_delta_s: 2.0 },
        })
        .unwrap();
    assert!(rel(d.effective_vacuum_isp_s(), RSRM_ISP_S + 2.0) < 1e-9);
}

#[test]
fn thrust_curve_validation_names_the_quantity() {
    let base = ThrustCurveParams {
        times_s: vec![0.0, 1.0, 2.0],
        vacuum_thrust_newton: vec![0.0, 10.0, 0.0],
        mass_flow: CurveMassFlow::Tabulated(vec![0.0, 1.0, 0.0]),
        nozzle_exit_area_m2: 0.1,
        g0_m_s2: G0_STANDARD_M_S2,
        interpolation: CurveInterpolation::Linear,
    };
    assert!(ThrustCurve::new(base.clone()).is_ok());
    let non_monotone =
        ThrustCurve::new(ThrustCurveParams { times_s: vec![0.0, 2.0, 1.0], ..base.clone() });
    assert!(
        matches!(
            non_monotone,
            Err(ModelError::NonMonotoneAxis {
                quantity: "thrust-curve time since ignition (s)",
                index: 2,
                ..
            })
        ),
        "{non_monotone:?}"
    );
    let negative = ThrustCurve::new(ThrustCurveParams {
        vacuum_thrust_newton: vec![0.0, -10.0, 0.0],
        ..base.clone()
    });
    assert!(
        matches!(
            negative,
            Err(ModelError::OutOfRange { quantity: "thrust-curve vacuum thrust (N)", .. })
        ),
        "{negative:?}"
    );
    let late_start =
        ThrustCurve::new(ThrustCurveParams { times_s: vec![0.5, 1.0, 2.0], ..base.clone() });
    assert!(matches!(
        late_start,
        Err(ModelError::OutOfRange { quantity: "thrust-curve first time since ignition (s)", .. })
    ));
    let short_mdot = ThrustCurve::new(ThrustCurveParams {
        mass_flow: CurveMassFlow::Tabulated(vec![0.0, 1.0]),
        ..base.clone()
    });
    assert!(matches!(
        short_mdot,
        Err(ModelError::ShapeMismatch {
            quantity: "thrust-curve mass-flow table",
            expected: 3,
            got: 2
        })
    ));
    let bad_cap = ThrustCurve::new(base).unwrap().scaled(1.0, 1.0, Some(0.0));
    assert!(matches!(
        bad_cap,
        Err(ModelError::OutOfRange { quantity: "thrust-curve thrust cap (N)", .. })
    ));
}

#[test]
fn propulsion_enum_dispatches() {
    let e = Engine::new(EngineParams {
        vacuum_thrust_newton: 1.0e6,
        vacuum_isp_s: 300.0,
        nozzle_exit_area_m2: 1.0,
        throttle_min: 0.5,
        throttle_max: 1.0,
        g0_m_s2: G0_STANDARD_M_S2,
    })
    .unwrap();
    let liquid = Propulsion::Liquid(e.clone());
    assert_eq!(liquid.thrust_newton(123.0, 0.8, 1.0e4), e.thrust_newton(0.8, 1.0e4));
    assert_eq!(liquid.thrust_end_s(), None);
    let solid = Propulsion::Solid(rsrm(CurveInterpolation::Linear));
    assert_eq!(solid.thrust_end_s(), Some(125.0));
    let expected = 3_166_999.0 * NEWTON_PER_LBF - 101_325.0 * RSRM_EXIT_AREA_M2;
    assert!(rel(solid.thrust_newton(1.0, 0.3, 101_325.0), expected) < EXACT_REL_TOL);
}

proptest! {
    #[test]
    fn prop_scaling_multiplies_impulse_by_k_times_s(k in 0.2f64..5.0, s in 0.2f64..5.0, cubic in any::<bool>()) {
        let interp = if cubic { CurveInterpolation::MonotoneCubic } else { CurveInterpolation::Linear };
        let c = rsrm(interp);
        let scaled = c.scaled(k, s, None).unwrap();
        prop_assert!(rel(scaled.total_impulse_newton_s(), k * s * c.total_impulse_newton_s()) < 1e-11);
        prop_assert!(rel(scaled.total_propellant_kg(), k * s * c.total_propellant_kg()) < 1e-11);
    }
}
