//! Tests of the maximum-principle check: on case 9's optimum every condition holds, the
//! switching function vanishes at ignition and equals −H₀(τ_f)/κ₀ at insertion (two
//! independent computations agree), (more in the integration tests).

use super::*;
use crate::from_guess::tests::case9;
use crate::solver::{SolverOptions, solve};

#[test]
fn case9_optimum_satisfies_every_condition_and_switches_at_ignition() {
    let (p, m) = case9();
    let s = solve(&p, &m, &SolverOptions::standard()).unwrap();
    let o = s.optimality();
    println!("{o:#?}");
    assert!(o.is_satisfied(), "{:?}", o.violations());
    assert!(o.kappa0 > 0.0);
    assert_eq!(o.arcs[1].lawden, LawdenSign::NonPositive);
    assert_eq!(o.arcs[2].lawden, LawdenSign::NonNegative);
    assert_eq!(o.coasts.len(), 1);
    assert_eq!(o.coasts[0].bound, CoastBound::Interior);
    assert!((o.coasts[0].duration_s - s.coast_durations_s()[0]).abs() < 1e-9);
    // Ignition: S̃ = −kH₀(τ_OMS⁺)/ṁ = 0 (switching condition), from both sides of the switch.
    assert!(o.arcs[2].switching_start.abs() < 1e-7, "{}", o.arcs[2].switching_start);
    assert!((o.arcs[1].switching_end - o.arcs[2].switching_start).abs() < 1e-7);
    // Lawden's interior condition fails slightly under the report's linear-gravity coast
    // costate (module doc): on case 9 the coast primer exceeds its ignition value by 0.05 %.
    assert!(o.arcs[1].primer_ratio_max > 1.0 && o.arcs[1].primer_ratio_max < 1.001);
    assert!(o.lawden_excursion() > 0.0 && o.lawden_excursion() < 1e-3);
    // With the Kepler-adjoint coast costate the primer still exceeds its ignition value, by
    // about as much (the primer's rate at ignition is the same in both: module doc).
    let kepler = s.coast_primer_ratio_kepler();
    assert_eq!(kepler.len(), 1);
    assert_eq!(kepler[0].0, 1);
    assert!(kepler[0].1 > 1.0 && kepler[0].1 < 1.001, "{}", kepler[0].1);
    assert!((kepler[0].1 - o.arcs[1].primer_ratio_max).abs() > 1e-7);
    // S̃(τ_f) from the mass-costate quadrature equals −H₀(τ_f)/κ₀ from the final node (H is
    // conserved on the final burn's linear-gravity arc): two independent computations.
    let y = s.final_node;
    let w = s.arcs_nd[2].omega();
    let h0 = block(&y, 2).dot(&block(&y, 1)) - w * w * block(&y, 3).dot(&block(&y, 0));
    assert!(
        (o.final_switching + h0 / o.kappa0).abs() < 1e-8,
        "{} vs {}",
        o.final_switching,
        -h0 / o.kappa0
    );
}
