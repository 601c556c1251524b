//! General mode: arbitrary element subsets (argument of perigee, phasing, …) against the same
//! oracles, and the rejection of degenerate subsets.

use std::f64::consts::PI;

use nalgebra::Vector3;
use proptest::prelude::*;

use super::named::{elements, gamma_rel};
use super::support::{
    ORACLE_TOL, axes_from, check_jacobian, jacobian_rank_ratio, oracle, psi, state,
};
use crate::{
    ElementKind, ElementTarget as T, General, ModeError, Objective, Terminal, TerminalConditions,
};

/// Element values of the state built from `el`, as targets of the given kinds.
fn targets(kinds: &[ElementKind], el: [f64; 6], r: &Vector3<f64>, v: &Vector3<f64>) -> Vec<T> {
    let [a, e, i, o, w, nu] = el;
    kinds
        .iter()
        .map(|k| match k {
            ElementKind::SemiMajorAxis => T::SemiMajorAxis(a),
            ElementKind::Eccentricity => T::Eccentricity(e),
            ElementKind::Inclination => T::Inclination(i),
            ElementKind::Raan => T::Raan(o),
            ElementKind::ArgPerigee => T::ArgPerigee(w),
            ElementKind::TrueAnomaly => T::TrueAnomaly(nu),
            ElementKind::ArgLatitude => T::ArgLatitude(w + nu - 2.0 * PI), // any 2π shift works
            ElementKind::Radius => T::Radius(r.norm()),
            ElementKind::Speed => T::Speed(v.norm()),
            ElementKind::FlightPathAngle => {
                T::FlightPathAngle((r.dot(v) / (r.norm() * v.norm())).asin())
            }
        })
        .collect()
}

use ElementKind::{
    ArgLatitude as U, ArgPerigee as W, Eccentricity as E, FlightPathAngle as G, Inclination as I,
    Raan as O, Radius as R, SemiMajorAxis as A, Speed as V, TrueAnomaly as N,
};

/// Subsets exercised (k = 1..6), including the argument-of-perigee and phasing targets.
const SUBSETS: &[&[ElementKind]] = &[
    &[E],
    &[A, I],
    &[A, E, W],
    &[A, E, I, W],
    &[A, E, I, O, W],
    &[A, E, I, O, U],
    &[R, G, N, I],
    &[R, V, G, I, O, U],
    &[A, E, I, O, W, N],
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn general_subsets_pass_the_oracles(
        (el, ax, ang, _apo) in elements(),
        nu in prop::array::uniform6(-1.0f64..1.0),
        p in prop::array::uniform6(-1.0f64..1.0),
        dx in prop::array::uniform12(-0.01f64..0.01),
        energy in any::<bool>(),
    ) {
        // Stay clear of the documented near-degenerate regimes of ω, ν (e → 0) and Ω, u
        // (i → 0, π), where Γ's round-off (~1e-10 / (e sin i)) swamps the FD check.
        prop_assume!(el[1] > 0.05 && el[2].sin() > 0.3);
        // p ≈ 0 is transversal for φ = 0 (eq. 28 is homogeneous in p): not a random costate.
        prop_assume!(p.iter().map(|x| x * x).sum::<f64>() > 0.01);
        let axes = axes_from(ax, ang);
        let (r, v) = state(el, &axes);
        let obj = if energy { Objective::MaximumEnergy } else { Objective::MinimumPropellant };
        for kinds in SUBSETS {
            // γ and ν together are locally dependent at the apses (∂γ/∂e = 0 there), a genuine
            // degeneracy of that target set (documented on `General`), not a basis failure;
            // its conditioning degrades like sin ν (round-off in Γ reaches ~1e-10 at sin ν ≈ 0.25).
            if kinds.contains(&G) && kinds.contains(&N) && el[5].sin().abs() < 0.5 {
                continue;
            }
            // Anchored near (not at) the state, as a guidance cycle would.
            let (ra, va) = (r + Vector3::new(dx[0], dx[1], dx[2]), v + Vector3::new(dx[3], dx[4], dx[5]));
            let g = General::new(&targets(kinds, el, &r, &v), axes, obj)
                .expect("subset is valid")
                .anchored_at(&ra, &va);
            let k = g.n_constraints();
            let t0 = Terminal { r, v, p_r: Vector3::zeros(), p_v: Vector3::zeros() };
            let res = psi(&g, &t0).amax();
            prop_assert!(res < 1e-12, "{kinds:?}: |Ψ| = {res:e}");
            // Orthonormal basis of the null space.
            let basis = g.null_basis(&r, &v);
            let jpsi = g.constraint_jacobian(&r, &v);
            for (a, xa) in basis.iter().enumerate() {
                prop_assert!((jpsi * xa).amax() < 1e-12, "{kinds:?}: Jξ ≠ 0");
                for (b, xb) in basis.iter().enumerate() {
                    let want = if a == b { 1.0 } else { 0.0 };
                    prop_assert!((xa.dot(xb) - want).abs() < 1e-12, "{kinds:?}: ξ not orthonormal");
                }
            }
            let t = oracle(&g, obj, r, v, &nu);
            if k < 6 {
                let rel = gamma_rel(&g, obj, &t);
                prop_assert!(rel < ORACLE_TOL, "{kinds:?}: rel |Γ| at oracle = {rel:e}");
                let tp = Terminal { p_r: Vector3::new(p[0], p[1], p[2]), p_v: Vector3::new(p[3], p[4], p[5]), ..t0 };
                let rel_p = gamma_rel(&g, obj, &tp);
                prop_assert!(rel_p > 1e-8, "{kinds:?}: random p gives rel |Γ| = {rel_p:e}");
            }
            let ratio = jacobian_rank_ratio(&g, &t);
            prop_assert!(ratio > 1e-9, "{kinds:?}: σ_min/σ_max = {ratio:e}");
            let tj = Terminal::from_vector(&(t.to_vector() + nalgebra::SVector::<f64, 12>::from(dx)));
            check_jacobian(&g, &tj);
        }
    }
}

#[test]
fn degenerate_subsets_are_rejected() {
    let axes = axes_from([0.1, 0.2, 0.3], 0.4);
    let mp = Objective::MinimumPropellant;
    let redundant: &[&[T]] = &[
        &[T::Radius(1.1), T::Speed(0.9), T::SemiMajorAxis(1.2)],
        &[T::Eccentricity(0.1), T::TrueAnomaly(0.5), T::FlightPathAngle(0.05)],
        &[T::SemiMajorAxis(1.3), T::Eccentricity(0.1), T::TrueAnomaly(0.5), T::Radius(1.25)],
    ];
    for set in redundant {
        let err = General::new(set, axes, mp).unwrap_err();
        assert!(matches!(err, ModeError::RedundantTargets { .. }), "{set:?} gave {err:?}");
    }
    type Expect = fn(&ModeError) -> bool;
    let cases: &[(&[T], Expect)] = &[
        (&[], |e| matches!(e, ModeError::TargetCount { k: 0 })),
        (&[T::SemiMajorAxis(1.2), T::SemiMajorAxis(1.3)], |e| {
            matches!(e, ModeError::DuplicateElement { .. })
        }),
        (&[T::Eccentricity(0.0), T::ArgPerigee(0.3)], |e| {
            matches!(e, ModeError::CircularDegenerate { .. })
        }),
        (&[T::Inclination(0.0), T::Raan(0.3)], |e| {
            matches!(e, ModeError::EquatorialDegenerate { .. })
        }),
        (&[T::SemiMajorAxis(1.2), T::Radius(2.5)], |e| {
            matches!(e, ModeError::InconsistentTargets { .. })
        }),
        (&[T::SemiMajorAxis(1.2), T::Eccentricity(0.1), T::Radius(1.08)], |e| {
            matches!(e, ModeError::InconsistentTargets { .. })
        }),
        (&[T::FlightPathAngle(2.0)], |e| matches!(e, ModeError::OutOfRange { .. })),
        (&[T::Raan(f64::NAN)], |e| matches!(e, ModeError::OutOfRange { .. })),
    ];
    for (set, ok) in cases {
        let err = General::new(set, axes, mp).unwrap_err();
        assert!(ok(&err), "{set:?} gave {err:?}");
    }
    let seven = [
        T::SemiMajorAxis(1.2),
        T::Eccentricity(0.1),
        T::Inclination(0.9),
        T::Raan(0.1),
        T::ArgPerigee(0.2),
        T::TrueAnomaly(0.3),
        T::Radius(1.1),
    ];
    assert!(matches!(General::new(&seven, axes, mp), Err(ModeError::TargetCount { k: 7 })));
}
