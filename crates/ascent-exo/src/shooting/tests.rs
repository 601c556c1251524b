//! Shooting-system tests: the analytic Jacobian against central differences of the residual,
//! over random unknowns near a forward-filled trajectory (burn–coast–burn, burn–burn, single
//! burn), with a Mode 43 target from `ascent-modes` and a full-state test mode.

use super::*;
use crate::guess::forward_fill;
use crate::problem::{ArcSpec, BurnDuration, ExoProblem};
use crate::solver::Setup;
use ascent_modes::Mode43;
use nalgebra::Vector6;
use proptest::prelude::*;

/// Full final-state targeting (6 constraints, no transversality): the test mode of the brief.
pub(crate) struct FullState(pub Vector3<f64>, pub Vector3<f64>);
impl TerminalConditions for FullState {
    fn n_constraints(&self) -> usize {
        6
    }
    fn residual(&self, t: &Terminal) -> Vector6<f64> {
        let d = t.r - self.0;
        let e = t.v - self.1;
        Vector6::new(d.x, d.y, d.z, e.x, e.y, e.z)
    }
    fn jacobian(&self, _: &Terminal) -> SMatrix<f64, 6, 12> {
        let mut j = SMatrix::<f64, 6, 12>::zeros();
        for i in 0..6 {
            j[(i, i)] = 1.0;
        }
        j
    }
}

/// Exo test state, 51.6° family (exo-test-state.md).
pub(crate) fn exo_problem(arcs: Vec<ArcSpec>) -> ExoProblem {
    ExoProblem::new(
        Vector3::new(1120667.7645, -5525518.7160, 3170101.4071),
        Vector3::new(1629.2691, 48.1590, 1969.8560),
        70_000.0,
        arcs,
    )
    .unwrap()
}

pub(crate) fn x33() -> ArcSpec {
    ArcSpec::Burn {
        thrust_newton: 2_303_000.0,
        mass_flow_kg_s: 330.1129,
        duration: BurnDuration::Fixed { duration_s: 81.7902 },
        jettison_before_kg: 0.0,
    }
}
pub(crate) fn x37() -> ArcSpec {
    ArcSpec::Burn {
        thrust_newton: 29_269.0,
        mass_flow_kg_s: 9.044265,
        duration: BurnDuration::Free,
        jettison_before_kg: 37_557.0,
    }
}

fn check_jacobian(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    d: &[f64],
) -> Result<(), TestCaseError> {
    let setup = Setup::new(problem);
    let m = problem.arcs().len();
    let omegas: Vec<f64> = (0..m).map(|k| 0.97 - 0.01 * k as f64).collect();
    let t_f = 0.4;
    let sys = Shooting::new(
        setup.r0,
        setup.v0,
        setup.arcs(&omegas, t_f * setup.units.time_s / setup.units.time_s),
        mode,
    );
    let n = sys.layout.n;
    let mut z = DVector::zeros(n);
    z[0] = 0.3;
    z[2] = 0.2;
    z[3] = 0.6;
    z[4] = 0.5;
    z[5] = 0.4;
    for k in 0..m {
        if let Some(c) = sys.layout.coast_param[k] {
            z[c] = -0.3;
        }
    }
    z[n - 1] = t_f;
    forward_fill(&sys, &mut z).unwrap();
    // perturb everything (continuity residuals become non-zero too)
    for i in 0..n {
        z[i] += d[i % d.len()] * if i == n - 1 { 0.1 } else { 0.02 };
    }
    let j = sys.jacobian_checked(&z).unwrap();
    let h = 1e-6;
    for c in 0..n {
        let mut zp = z.clone();
        zp[c] += h;
        let mut zm = z.clone();
        zm[c] -= h;
        let fd =
            (sys.residual_checked(&zp).unwrap() - sys.residual_checked(&zm).unwrap()) / (2.0 * h);
        let an = j.column(c);
        let err = (&fd - an).amax();
        // central differences on O(1) quantities: truncation ~1e-12·|s'''|, rounding ~1e-10
        prop_assert!(
            err < 1e-6 * (1.0 + an.amax()),
            "column {c}: error {err:e}\nfd {fd:?}\nan {an:?}"
        );
    }
    Ok(())
}

fn mode43() -> Mode43 {
    // Case 9 target: perigee 300 km, e = 0.1, i = 51.6° (Table 6), non-dimensional.
    let rp = (6_378_137.0 + 300_000.0) / 6_378_137.0;
    Mode43::new(rp / 0.9, 0.1, 51.6_f64.to_radians(), Vector3::z()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn burn_coast_burn_jacobian_matches_finite_differences(d in prop::array::uniform8(-1.0..1.0f64)) {
        let p = exo_problem(vec![x33(), ArcSpec::Coast { max_duration_s: 300.0 }, x37()]);
        check_jacobian(&p, &mode43(), &d)?;
        let layout = Layout::new(&Setup::new(&p).arcs(&[1.0; 3], 0.3));
        prop_assert_eq!(layout.n, 32);
    }

    #[test]
    fn burn_burn_and_single_burn_jacobians_match_finite_differences(d in prop::array::uniform8(-1.0..1.0f64)) {
        let target = FullState(Vector3::new(0.2, -0.9, 0.5), Vector3::new(0.6, 0.3, 0.7));
        check_jacobian(&exo_problem(vec![x33(), x37()]), &target, &d)?;
        check_jacobian(&exo_problem(vec![x37()]), &target, &d)?;
        check_jacobian(&exo_problem(vec![ArcSpec::Coast { max_duration_s: 100.0 }, x37()]), &mode43(), &d)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn jacobian_matches_finite_differences_near_the_case9_solution(d in prop::collection::vec(-1.0..1.0f64, 32)) {
        // Report case 9 (Mode 43, 300 km, e 0.1) solved, then every unknown perturbed by ≤ 1e-3
        // (the coast parameter by ≤ 1e-2 rad).
        let p = exo_problem(vec![x33(), ArcSpec::Coast { max_duration_s: 600.0 }, x37()]);
        let mode = mode43();
        let sol = crate::solver::solve(&p, &mode, &crate::solver::SolverOptions::standard()).unwrap();
        let sys = Shooting::new(Setup::new(&p).r0, Setup::new(&p).v0, sol.arcs_nd.clone(), &mode);
        let mut z = sol.z.clone();
        for i in 0..32 {
            z[i] += d[i] * if sys.layout.coast_param[1] == Some(i) { 1e-2 } else { 1e-3 };
        }
        let j = sys.jacobian_checked(&z).unwrap();
        let h = 1e-6;
        for c in 0..32 {
            let mut zp = z.clone();
            zp[c] += h;
            let mut zm = z.clone();
            zm[c] -= h;
            let fd = (sys.residual_checked(&zp).unwrap() - sys.residual_checked(&zm).unwrap()) / (2.0 * h);
            let err = (&fd - j.column(c)).amax();
            prop_assert!(err < 1e-6 * (1.0 + j.column(c).amax()), "column {c}: error {err:e}");
        }
    }
}
