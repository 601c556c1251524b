//! Inputs of the exo guidance-cycle benches, shared by `benches/guidance_cycle.rs` and the
//! instruction-count example `examples/guidance_profile.rs` (so both time exactly the same
//! calls): report case 9 (Mode 43) and case 33 (Mode 51) from the 51.6° initial state of
//! `fixtures/exo-test-state.md` (report Tables 4–6, 9), and the warm-cycle problem 1 s after a
//! mid-flight solution, flown under inverse-square gravity.

#![allow(dead_code)]

use ascent_exo::{
    ArcSpec, BurnDuration, ExoProblem, ExoSolution, SolverOptions, solve, solve_warm,
};
use ascent_modes::{Apsis, Mode43, Mode51, TerminalConditions};
use nalgebra::Vector3;

const R0_M: f64 = 6_378_137.0;
/// Super X-33 burn (Table 4) and X-37 burn (Table 5): thrust N, ṁ kg/s.
const BURN1: (f64, f64) = (2_303_000.0, 330.1129);
const BURN1_S: f64 = 81.7902;
const BURN2: (f64, f64) = (29_269.0, 9.044265);
const JETTISON_KG: f64 = 37_557.0;
const MAX_COAST_S: f64 = 600.0;
/// Time into the flight of the warm-cycle bench: mid-way through the X-37 burn of case 9, s.
const MID_FLIGHT_S: f64 = 250.0;

fn burn2(jettison_kg: f64) -> ArcSpec {
    ArcSpec::Burn {
        thrust_newton: BURN2.0,
        mass_flow_kg_s: BURN2.1,
        duration: BurnDuration::Free,
        jettison_before_kg: jettison_kg,
    }
}

/// Burn–coast–burn from the 51.6° initial state of exo-test-state.md.
pub fn case_problem() -> ExoProblem {
    ExoProblem::new(
        Vector3::new(1120667.7645, -5525518.7160, 3170101.4071),
        Vector3::new(1629.2691, 48.1590, 1969.8560),
        70_000.0,
        vec![
            ArcSpec::Burn {
                thrust_newton: BURN1.0,
                mass_flow_kg_s: BURN1.1,
                duration: BurnDuration::Fixed { duration_s: BURN1_S },
                jettison_before_kg: 0.0,
            },
            ArcSpec::Coast { max_duration_s: MAX_COAST_S },
            burn2(JETTISON_KG),
        ],
    )
    .expect("valid problem")
}

/// Case 9 (Table 6): Mode 43, perigee 300 km, e = 0.1, i = 51.6°.
pub fn case9_mode() -> Mode43 {
    let rp = (R0_M + 300e3) / R0_M;
    Mode43::new(rp / 0.9, 0.1, 51.6_f64.to_radians(), Vector3::z()).expect("valid mode")
}

/// Case 33 (Table 9): Mode 51, perigee 1000 km, e = 0.3, i = 51.6°, Ω = 250°.
pub fn case33_mode() -> Mode51 {
    let rp = (R0_M + 1000e3) / R0_M;
    let (i, o) = (51.6_f64.to_radians(), 250_f64.to_radians());
    let n = Vector3::new(o.sin() * i.sin(), -o.cos() * i.sin(), i.cos());
    Mode51::new(rp / 0.7, 0.3, Apsis::Perigee, n).expect("valid mode")
}

/// The final-burn problem at `t_s` along a solution: its predicted state and mass there.
fn final_burn_problem_at(sol: &ExoSolution, t_s: f64) -> ExoProblem {
    let pt = sol.state_at(t_s);
    ExoProblem::new(pt.r_m, pt.v_m_s, pt.mass_kg, vec![burn2(0.0)]).expect("valid problem")
}

/// The true state 1 s after the start of `sol` flying its commands under inverse-square gravity
/// (RK4, 0.05 s steps, the simulation the closed loop runs in): the next cycle's problem.
fn true_state_after_one_cycle(sol: &ExoSolution) -> ExoProblem {
    const MU_M3_S2: f64 = 3.986004418e14;
    const STEPS: usize = 20;
    let h = 1.0 / STEPS as f64;
    let p0 = sol.state_at(0.0);
    let (mut r, mut v, m0) = (p0.r_m, p0.v_m_s, p0.mass_kg);
    let acc = |t: f64, r: &Vector3<f64>| {
        let u = sol.thrust_direction(t).unwrap_or_else(Vector3::zeros);
        -MU_M3_S2 * r / r.norm().powi(3) + u * (BURN2.0 / (m0 - BURN2.1 * t))
    };
    for k in 0..STEPS {
        let t = k as f64 * h;
        let (k1r, k1v) = (v, acc(t, &r));
        let (k2r, k2v) = (v + 0.5 * h * k1v, acc(t + 0.5 * h, &(r + 0.5 * h * k1r)));
        let (k3r, k3v) = (v + 0.5 * h * k2v, acc(t + 0.5 * h, &(r + 0.5 * h * k2r)));
        let (k4r, k4v) = (v + h * k3v, acc(t + h, &(r + h * k3r)));
        r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    ExoProblem::new(r, v, m0 - BURN2.1, vec![burn2(0.0)]).expect("valid problem")
}

/// The previous cycle's solution at `MID_FLIGHT_S` and the next cycle's problem 1 s later
/// (true inverse-square state, so the warm start has the linear-gravity model error to remove,
/// as in flight).
pub fn warm_cycle_inputs(mode: &dyn TerminalConditions) -> (ExoSolution, ExoProblem) {
    let options = SolverOptions::standard();
    let open_loop = solve(&case_problem(), mode, &options).expect("case 9 cold solve");
    let previous = solve_warm(
        &final_burn_problem_at(&open_loop, MID_FLIGHT_S),
        mode,
        &open_loop,
        MID_FLIGHT_S,
        &options,
    )
    .expect("cycle at 250 s");
    let next = true_state_after_one_cycle(&previous);
    (previous, next)
}
