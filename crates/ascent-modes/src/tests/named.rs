//! Named modes: constraints vanish on target orbits, transversality oracle, Jacobians vs
//! central differences, full row rank, and equivalence with the general mode.

use std::f64::consts::PI;

use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

use super::support::{
    ORACLE_TOL, axes_from, check_jacobian, gamma, jacobian_rank_ratio, normal, oracle, psi, state,
};
use crate::{
    Apsis, EciAxes, ElementTarget as T, FiveConstraint, FourConstraint, General, Mode31, Mode41,
    Mode43, Mode44, Mode46, Mode51, Objective, Terminal, TerminalConditions,
};

/// Tolerance on Ψ at states built from the target elements (round-off of O(1) quantities).
const PSI_TOL: f64 = 1e-12;
/// A random costate must leave a transversality residual at least this large (relative).
const NONTRIVIAL_MIN: f64 = 1e-8;
/// Smallest acceptable σ_min/σ_max of the 6×12 Jacobian at generic admissible points.
const RANK_RATIO_MIN: f64 = 1e-9;

pub(super) struct Case {
    pub name: &'static str,
    pub mode: Box<dyn TerminalConditions>,
    pub objective: Objective,
    pub r: Vector3<f64>,
    pub v: Vector3<f64>,
    pub general: General,
}

fn flight_path(r: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    (r.dot(v) / (r.norm() * v.norm())).asin()
}

/// Every named mode, with a state on its manifold built from `el` and its general twin.
pub(super) fn cases(el: [f64; 6], axes: &EciAxes, apogee: bool) -> Vec<Case> {
    let [a, e, i, raan, _, _] = el;
    let n = axes.north();
    let hn = normal(i, raan, axes);
    let mp = Objective::MinimumPropellant;
    let twin = |t: &[T], o: Objective| General::new(t, *axes, o).expect("general twin is valid");
    let mut out = Vec::new();

    let (r, v) = state(el, axes);
    out.push(Case {
        name: "31",
        mode: Box::new(Mode31::new(a, e, i, n).unwrap()),
        objective: mp,
        r,
        v,
        general: twin(&[T::SemiMajorAxis(a), T::Eccentricity(e), T::Inclination(i)], mp),
    });
    out.push(Case {
        name: "41",
        mode: Box::new(Mode41::new(a, e, hn).unwrap()),
        objective: mp,
        r,
        v,
        general: twin(
            &[T::SemiMajorAxis(a), T::Eccentricity(e), T::Inclination(i), T::Raan(raan)],
            mp,
        ),
    });
    let (rs, vs, g) = (r.norm(), v.norm(), flight_path(&r, &v));
    out.push(Case {
        name: "46",
        mode: Box::new(Mode46::new(rs, vs, i, g, n).unwrap()),
        objective: mp,
        r,
        v,
        general: twin(&[T::Radius(rs), T::Speed(vs), T::Inclination(i), T::FlightPathAngle(g)], mp),
    });
    let four = FourConstraint::new(rs, i, g, n).unwrap();
    out.push(Case {
        name: "four",
        objective: four.objective(),
        mode: Box::new(four),
        r,
        v,
        general: twin(&[T::Radius(rs), T::Inclination(i), T::FlightPathAngle(g)], four.objective()),
    });

    // Apse insertions.
    let nu = if apogee { PI } else { 0.0 };
    let (r, v) = state([el[0], el[1], el[2], el[3], el[4], nu], axes);
    let (rs, vs) = (r.norm(), v.norm());
    let apse_twin = |o: Objective| {
        twin(&[T::Radius(rs), T::Speed(vs), T::Inclination(i), T::FlightPathAngle(0.0)], o)
    };
    if apogee {
        out.push(Case {
            name: "44",
            mode: Box::new(Mode44::new(a, e, i, n).unwrap()),
            objective: mp,
            r,
            v,
            general: apse_twin(mp),
        });
    } else {
        out.push(Case {
            name: "43",
            mode: Box::new(Mode43::new(a, e, i, n).unwrap()),
            objective: mp,
            r,
            v,
            general: apse_twin(mp),
        });
    }
    let apsis = if apogee { Apsis::Apogee } else { Apsis::Perigee };
    out.push(Case {
        name: "51",
        mode: Box::new(Mode51::new(a, e, apsis, hn).unwrap()),
        objective: mp,
        r,
        v,
        general: twin(
            &[
                T::Radius(rs),
                T::Speed(vs),
                T::FlightPathAngle(0.0),
                T::Inclination(i),
                T::Raan(raan),
            ],
            mp,
        ),
    });
    let five = FiveConstraint::new(rs, hn).unwrap();
    out.push(Case {
        name: "five",
        objective: five.objective(),
        mode: Box::new(five),
        r,
        v,
        // The twin uses the unfrozen φ = 1/r − V²/2: same Γ on the manifold (ξ_r ⊥ r).
        general: twin(
            &[T::Radius(rs), T::FlightPathAngle(0.0), T::Inclination(i), T::Raan(raan)],
            Objective::MaximumEnergy,
        ),
    });
    out
}

/// Scale-free transversality measure: max_i |Γ_i| / (|∂Γ_i/∂p| · |p + ∂φ/∂x|).
pub(super) fn gamma_rel<M: TerminalConditions + ?Sized>(
    mode: &M,
    obj: Objective,
    t: &Terminal,
) -> f64 {
    let g = gamma(mode, t);
    let j = mode.jacobian(t);
    let mut pt = Vector6::zeros();
    pt.fixed_rows_mut::<3>(0).copy_from(&t.p_r);
    pt.fixed_rows_mut::<3>(3).copy_from(&t.p_v);
    let pt = pt + obj.gradient(&t.r, &t.v);
    (mode.n_constraints()..6)
        .map(|i| {
            let dp = j.row(i).columns(6, 6).norm();
            g[i].abs() / (dp * pt.norm()).max(1e-300)
        })
        .fold(0.0, f64::max)
}

pub(super) fn elements() -> impl Strategy<Value = ([f64; 6], [f64; 3], f64, bool)> {
    (
        (
            1.02f64..3.0,
            0.02f64..0.6,
            0.15f64..(PI - 0.15),
            0.0f64..(2.0 * PI),
            0.0f64..(2.0 * PI),
            0.0f64..(2.0 * PI),
        ),
        prop::array::uniform3(-1.0f64..1.0),
        0.0f64..PI,
        any::<bool>(),
    )
        .prop_map(|((a, e, i, o, w, nu), ax, ang, apo)| ([a, e, i, o, w, nu], ax, ang, apo))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn constraints_vanish_on_target_orbits((el, ax, ang, apo) in elements()) {
        let axes = axes_from(ax, ang);
        for c in cases(el, &axes, apo) {
            let t = Terminal { r: c.r, v: c.v, p_r: Vector3::zeros(), p_v: Vector3::zeros() };
            let named = psi(c.mode.as_ref(), &t).amax();
            let general = psi(&c.general, &t).amax();
            prop_assert!(named < PSI_TOL, "mode {}: |Ψ| = {named:e}", c.name);
            prop_assert!(general < PSI_TOL, "general twin of {}: |Ψ| = {general:e}", c.name);
        }
    }

    #[test]
    fn transversality_oracle_named_and_general((el, ax, ang, apo) in elements(), nu in prop::array::uniform6(-1.0f64..1.0)) {
        let axes = axes_from(ax, ang);
        for c in cases(el, &axes, apo) {
            // p from the named mode's own ∂Ψ/∂x.
            let t = oracle(c.mode.as_ref(), c.objective, c.r, c.v, &nu);
            let named = gamma_rel(c.mode.as_ref(), c.objective, &t);
            let general = gamma_rel(&c.general, c.objective, &t);
            prop_assert!(named < ORACLE_TOL, "mode {}: rel |Γ| = {named:e}", c.name);
            prop_assert!(general < ORACLE_TOL, "general twin of {} at named oracle: rel |Γ| = {general:e}", c.name);
            // p from the general twin's ∂Ψ/∂x: the named mode must accept it too.
            let tg = oracle(&c.general, c.objective, c.r, c.v, &nu);
            let named_g = gamma_rel(c.mode.as_ref(), c.objective, &tg);
            prop_assert!(named_g < ORACLE_TOL, "mode {} at general oracle: rel |Γ| = {named_g:e}", c.name);
            // Full row rank at the admissible point.
            let ratio = jacobian_rank_ratio(c.mode.as_ref(), &t);
            prop_assert!(ratio > RANK_RATIO_MIN, "mode {}: σ_min/σ_max = {ratio:e}", c.name);
            let ratio_g = jacobian_rank_ratio(&c.general, &t);
            prop_assert!(ratio_g > RANK_RATIO_MIN, "general twin of {}: σ_min/σ_max = {ratio_g:e}", c.name);
        }
    }

    #[test]
    fn random_costate_is_not_transversal((el, ax, ang, apo) in elements(), p in prop::array::uniform6(-1.0f64..1.0)) {
        // p ≈ 0 is transversal for φ = 0 (eq. 28 is homogeneous in p).
        prop_assume!(p.iter().map(|x| x * x).sum::<f64>() > 0.01);
        let axes = axes_from(ax, ang);
        for c in cases(el, &axes, apo) {
            let t = Terminal { r: c.r, v: c.v, p_r: Vector3::new(p[0], p[1], p[2]), p_v: Vector3::new(p[3], p[4], p[5]) };
            let named = gamma_rel(c.mode.as_ref(), c.objective, &t);
            let general = gamma_rel(&c.general, c.objective, &t);
            prop_assert!(named > NONTRIVIAL_MIN, "mode {}: random p gives rel |Γ| = {named:e}", c.name);
            prop_assert!(general > NONTRIVIAL_MIN, "general twin of {}: rel |Γ| = {general:e}", c.name);
        }
    }

    #[test]
    fn analytic_jacobians_match_central_differences(
        (el, ax, ang, apo) in elements(),
        nu in prop::array::uniform6(-1.0f64..1.0),
        dx in prop::array::uniform12(-0.05f64..0.05),
    ) {
        let axes = axes_from(ax, ang);
        for c in cases(el, &axes, apo) {
            let t = oracle(c.mode.as_ref(), c.objective, c.r, c.v, &nu);
            // Off the manifold and off the oracle costate too.
            let t = Terminal::from_vector(&(t.to_vector() + nalgebra::SVector::<f64, 12>::from(dx)));
            check_jacobian(c.mode.as_ref(), &t);
        }
    }

    #[test]
    fn named_and_general_share_the_constraint_manifold(
        (el, ax, ang, apo) in elements(),
        w in prop::array::uniform6(-1.0f64..1.0),
    ) {
        let axes = axes_from(ax, ang);
        let eps = 1e-4;
        for c in cases(el, &axes, apo) {
            let k = c.mode.n_constraints();
            // Tangent directions of the general manifold keep the named Ψ at O(ε²) ...
            for xi in c.general.null_basis(&c.r, &c.v) {
                let t = Terminal {
                    r: c.r + xi.fixed_rows::<3>(0) * eps,
                    v: c.v + xi.fixed_rows::<3>(3) * eps,
                    p_r: Vector3::zeros(),
                    p_v: Vector3::zeros(),
                };
                let named = psi(c.mode.as_ref(), &t).amax();
                prop_assert!(named < 50.0 * eps * eps, "mode {}: Ψ along general tangent = {named:e}", c.name);
            }
            // ... and a generic normal step makes both nonzero at O(ε).
            let t0 = Terminal { r: c.r, v: c.v, p_r: Vector3::zeros(), p_v: Vector3::zeros() };
            let j = c.mode.jacobian(&t0);
            let mut step = Vector6::zeros();
            for i in 0..k {
                step += j.row(i).columns(0, 6).transpose() * w[i];
            }
            let step = step / step.norm();
            let t = Terminal { r: c.r + step.fixed_rows::<3>(0) * eps, v: c.v + step.fixed_rows::<3>(3) * eps, ..t0 };
            let named = psi(c.mode.as_ref(), &t).amax();
            let general = psi(&c.general, &t).amax();
            prop_assert!(named > 1e-3 * eps && general > 1e-3 * eps,
                "mode {}: off-manifold Ψ named {named:e}, general {general:e}", c.name);
        }
    }
}

#[test]
fn terminal_vector_round_trip() {
    let t = Terminal {
        r: Vector3::new(1.0, 2.0, 3.0),
        v: Vector3::new(4.0, 5.0, 6.0),
        p_r: Vector3::new(7.0, 8.0, 9.0),
        p_v: Vector3::new(10.0, 11.0, 12.0),
    };
    assert_eq!(Terminal::from_vector(&t.to_vector()), t);
}

#[test]
fn orbit_normal_matches_report_eq14() {
    let axes = axes_from([0.3, -0.2, 0.9], 1.1);
    for (i, o) in [(0.9, 0.4), (2.2, 4.0), (0.0, 1.0)] {
        let err = (axes.orbit_normal(i, o) - normal(i, o, &axes)).amax();
        assert!(err < 1e-15, "orbit_normal({i}, {o}) differs by {err:e}");
        let (r, v) = state([1.3, 0.1, i, o, 0.5, 0.7], &axes);
        assert!((r.cross(&v).normalize() - normal(i, o, &axes)).amax() < 1e-14);
    }
}

#[test]
fn perigee_altitude_constructors() {
    // Table 6 style: 185.2 km perigee, e = 0.1, R₀ = 6,378,137 m (exo-test-state.md).
    let r0 = 6_378_137.0;
    let m = Mode43::from_perigee_altitude(185_200.0, 0.1, 0.9, r0, Vector3::z()).unwrap();
    assert!(
        (m.r_star() * r0 - (r0 + 185_200.0)).abs() < 1e-6,
        "perigee radius {}",
        m.r_star() * r0
    );
    let m31 = Mode31::from_perigee_altitude(185_200.0, 0.1, 0.9, r0, Vector3::z()).unwrap();
    assert!((m31.a() * (1.0 - 0.1) * r0 - (r0 + 185_200.0)).abs() < 1e-6);
    assert!(Mode41::from_perigee_altitude(-7e6, 0.1, r0, Vector3::z()).is_err());
    assert!(
        Mode51::from_perigee_altitude(185_200.0, 0.0, Apsis::Perigee, r0, Vector3::z()).is_ok()
    );
}

#[test]
fn constructors_reject_bad_inputs() {
    use crate::ModeError as E;
    let z = Vector3::z();
    assert!(matches!(Mode31::new(1.1, 0.0, 0.9, z), Err(E::CircularDegenerate { .. })));
    assert!(matches!(Mode41::new(1.1, 0.0, z), Err(E::CircularDegenerate { .. })));
    assert!(matches!(Mode31::new(-1.0, 0.1, 0.9, z), Err(E::OutOfRange { .. })));
    assert!(matches!(Mode43::new(1.1, 1.0, 0.9, z), Err(E::OutOfRange { .. })));
    assert!(matches!(Mode43::new(1.1, 0.1, 0.0, z), Err(E::EquatorialDegenerate { .. })));
    assert!(matches!(Mode44::new(1.1, 0.1, 3.5, z), Err(E::OutOfRange { .. })));
    assert!(matches!(Mode46::new(1.1, 0.9, 0.9, 1.6, z), Err(E::OutOfRange { .. })));
    assert!(matches!(Mode46::new(1.1, 0.9, 0.9, 0.1, 2.0 * z), Err(E::NotUnitVector { .. })));
    assert!(matches!(
        Mode51::new(1.1, 0.1, Apsis::Apogee, Vector3::new(f64::NAN, 0.0, 0.0)),
        Err(E::NotUnitVector { .. })
    ));
    assert!(matches!(FourConstraint::new(0.0, 0.9, 0.0, z), Err(E::OutOfRange { .. })));
    assert!(matches!(FiveConstraint::new(1.02, Vector3::x() * 0.5), Err(E::NotUnitVector { .. })));
    // Circular targets are fine where the report uses them (Tables 6/9 cases 17–19, Table 15).
    assert!(Mode43::new(1.05, 0.0, 0.9, z).is_ok());
    assert!(Mode51::new(1.03, 0.0, Apsis::Perigee, z).is_ok());
    assert!(Mode41::new(1.1, 0.05, z).is_ok(), "Mode 41 accepts an equatorial plane normal");
}

#[test]
fn assumption2_holds_for_element_modes_only() {
    use crate::assumption2_defect;
    let axes = axes_from([0.4, -0.3, 0.8], 0.9);
    let n = axes.north();
    let (a, e, i, raan) = (1.4, 0.2, 0.9, 0.6);
    let zero_p = |r, v| Terminal { r, v, p_r: Vector3::zeros(), p_v: Vector3::zeros() };
    // Free attachment: element constraints are constant on a coast (§8 eq. 7).
    let (r, v) = state([a, e, i, raan, 0.3, 1.1], &axes);
    assert!(assumption2_defect(&Mode31::new(a, e, i, n).unwrap(), &zero_p(r, v)) < 1e-14);
    assert!(
        assumption2_defect(&Mode41::new(a, e, normal(i, raan, &axes)).unwrap(), &zero_p(r, v))
            < 1e-14
    );
    // Perigee insertion with e* > 0: d(rᵀV)/dτ = V² − 1/r = e/r_p ≠ 0.
    let (r, v) = state([a, e, i, raan, 0.3, 0.0], &axes);
    let d43 = assumption2_defect(&Mode43::new(a, e, i, n).unwrap(), &zero_p(r, v));
    let rp = a * (1.0 - e);
    assert!((d43 - e / rp).abs() < 1e-12, "Mode 43 coast rate {d43} vs e/r_p = {}", e / rp);
    // Circular target: all rows coast-invariant.
    let (r, v) = state([a, 0.0, i, raan, 0.3, 0.0], &axes);
    assert!(assumption2_defect(&Mode43::new(a, 0.0, i, n).unwrap(), &zero_p(r, v)) < 1e-14);
}
