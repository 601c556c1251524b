//! The xtask's reference closed loop of a V&V case (`vv exo --local-loop`), independent of
//! `ascent-sim`'s simulator and guidance: 1 Hz guidance cycles, each a `solve_warm` from the true
//! state shifted from the previous cycle's solution, flying the commanded primer direction
//! under true inverse-square gravity (RK4, 0.05 s), staging at the solution's arc ends, with the
//! last [`HOLD_S`] seconds of the final burn flown on the last solution (as the report's AMS
//! closed loop; the exo closed-loop test of `ascent-exo` uses the same loop). A failed cycle
//! keeps flying the previous solution and is counted; the next cycle re-solves warm from it
//! (cold if the arc structure changed).

use super::cases::{BURN1, BURN2, Case, JETTISON_KG, MAX_COAST_S, MU_M3_S2};
use super::insertion::{errors, true_anomaly_deg};
use super::record::ClosedLoopRecord;
use ascent_exo::{
    ArcKind, ArcSpec, BurnDuration, ExoProblem, ExoSolution, SolverOptions, solve, solve_warm,
};
use ascent_modes::TerminalConditions;
use nalgebra::Vector3;

/// Where the closed loop of this table comes from (recorded in the JSON).
pub const SOURCE: &str = "a 1 Hz loop of warm-started `ascent_exo::solve_warm` cycles flown under \
    inverse-square gravity (RK4, 0.05 s), final 10 s on the last solution (`xtask/src/vv/closed_loop.rs`)";

/// Guidance cycle, s (mission files: `guidance_rate_hz: 1.0`, §11).
pub const CYCLE_S: f64 = 1.0;
/// Integration step, s.
pub const STEP_S: f64 = 0.05;
/// The last seconds of the final burn are flown on the last solution, s.
pub const HOLD_S: f64 = 10.0;
/// Arc ends closer than this are taken as reached, s.
const ARC_END_TOL_S: f64 = 1e-9;
/// Coasts shorter than this are skipped (ignite at once), s.
const ZERO_COAST_S: f64 = 1e-3;

struct Vehicle {
    r: Vector3<f64>,
    v: Vector3<f64>,
    mass_kg: f64,
    /// 0 = X-33 burn, 1 = coast, 2 = X-37 burn.
    arc: usize,
    in_arc_s: f64,
}

fn remaining_problem(veh: &Vehicle) -> anyhow::Result<ExoProblem> {
    let burn2 = |jettison| ArcSpec::Burn {
        thrust_newton: BURN2.0,
        mass_flow_kg_s: BURN2.1,
        duration: BurnDuration::Free,
        jettison_before_kg: jettison,
    };
    let arcs = match veh.arc {
        0 => vec![
            ArcSpec::Burn {
                thrust_newton: BURN1.0,
                mass_flow_kg_s: BURN1.1,
                duration: BurnDuration::Fixed { duration_s: (BURN1.2 - veh.in_arc_s).max(1e-6) },
                jettison_before_kg: 0.0,
            },
            ArcSpec::Coast { max_duration_s: MAX_COAST_S },
            burn2(JETTISON_KG),
        ],
        1 => vec![
            ArcSpec::Coast { max_duration_s: (MAX_COAST_S - veh.in_arc_s).max(1e-3) },
            burn2(JETTISON_KG),
        ],
        _ => vec![burn2(0.0)],
    };
    Ok(ExoProblem::new(veh.r, veh.v, veh.mass_kg, arcs)?)
}

fn propagate(veh: &mut Vehicle, u: Option<Vector3<f64>>, dt: f64) {
    if dt <= 0.0 {
        return;
    }
    let n = (dt / STEP_S).ceil().max(1.0) as usize;
    let h = dt / n as f64;
    let (thrust, mdot) = match (u, veh.arc) {
        (Some(_), 0) => (BURN1.0, BURN1.1),
        (Some(_), 2) => (BURN2.0, BURN2.1),
        _ => (0.0, 0.0),
    };
    let dir = u.unwrap_or_else(Vector3::zeros);
    let acc = |r: &Vector3<f64>, m: f64| -MU_M3_S2 * r / r.norm().powi(3) + dir * (thrust / m);
    for _ in 0..n {
        let (r, v, m0) = (veh.r, veh.v, veh.mass_kg);
        let (k1r, k1v) = (v, acc(&r, m0));
        let (k2r, k2v) = (v + 0.5 * h * k1v, acc(&(r + 0.5 * h * k1r), m0 - 0.5 * h * mdot));
        let (k3r, k3v) = (v + 0.5 * h * k2v, acc(&(r + 0.5 * h * k2r), m0 - 0.5 * h * mdot));
        let (k4r, k4v) = (v + h * k3v, acc(&(r + h * k3r), m0 - h * mdot));
        veh.r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        veh.v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        veh.mass_kg -= h * mdot;
    }
    veh.in_arc_s += dt;
}

/// Outcome counters of a flight.
struct Flight {
    cycles: usize,
    failures: usize,
    coast_s: f64,
    burn_s: f64,
}

fn fly_loop(veh: &mut Vehicle, mode: &dyn TerminalConditions) -> anyhow::Result<Flight> {
    let options = SolverOptions::standard();
    let mut sol: ExoSolution = solve(&remaining_problem(veh)?, mode, &options)?;
    // Time since `sol`'s initial state (grows past one cycle only after failed cycles).
    let mut since = 0.0;
    let mut f = Flight { cycles: 0, failures: 0, coast_s: 0.0, burn_s: 0.0 };
    // Safety bound on the flight: burn 1 + coast bound + burn 2 to depletion, s.
    let max_time_s = BURN1.2 + MAX_COAST_S + (INITIAL_STACK_KG / BURN2.1);
    let mut t = 0.0;
    loop {
        anyhow::ensure!(t < max_time_s, "flight exceeded {max_time_s:.0} s without cut-off");
        // End of the current arc according to the solution, relative to `since`.
        let k = veh.arc + sol.arcs().len() - 3;
        let arc = &sol.arcs()[k.min(sol.arcs().len() - 1)];
        let left = arc.start_time_s + arc.duration_s - since;
        let dt = CYCLE_S.min(left.max(0.0));
        let u = if arc.kind == ArcKind::Burn { sol.thrust_direction(since) } else { None };
        // In the final burn with less than HOLD_S left: fly the last solution to its end.
        if veh.arc == 2 && left < HOLD_S {
            let mut rem = left;
            while rem > 0.0 {
                let step = CYCLE_S.min(rem);
                let u = sol.thrust_direction(since);
                propagate(veh, u, step);
                since += step;
                rem -= step;
            }
            f.burn_s = veh.in_arc_s;
            return Ok(f);
        }
        propagate(veh, u, dt);
        t += dt;
        since += dt;
        if dt >= left - ARC_END_TOL_S {
            match veh.arc {
                0 => {
                    veh.arc = 1;
                    veh.in_arc_s = 0.0;
                    let coast = sol.arcs()[k + 1].duration_s;
                    if coast < ZERO_COAST_S {
                        // Ignite at once; the solution's clock moves past its sub-ms coast.
                        since += coast;
                        veh.arc = 2;
                        veh.mass_kg -= JETTISON_KG;
                    }
                }
                1 => {
                    f.coast_s = veh.in_arc_s;
                    veh.arc = 2;
                    veh.in_arc_s = 0.0;
                    veh.mass_kg -= JETTISON_KG;
                }
                _ => {
                    f.burn_s = veh.in_arc_s;
                    return Ok(f);
                }
            }
        }
        let p = remaining_problem(veh)?;
        f.cycles += 1;
        let next =
            solve_warm(&p, mode, &sol, since, &options).or_else(|_| solve(&p, mode, &options));
        match next {
            Ok(s) => {
                sol = s;
                since = 0.0;
            }
            Err(_) => f.failures += 1,
        }
    }
}

/// The X-37 stack after jettison, kg (bounds the final burn's length for the safety stop).
const INITIAL_STACK_KG: f64 = 70_000.0 - JETTISON_KG - 27_000.0;

/// Flies case `c` closed-loop from its initial state; never panics (a failure is recorded).
pub fn fly(c: &Case) -> ClosedLoopRecord {
    let (r, v) = c.family.state();
    let mut veh = Vehicle { r, v, mass_kg: super::cases::INITIAL_MASS_KG, arc: 0, in_arc_s: 0.0 };
    let result = c.target.mode().and_then(|m| fly_loop(&mut veh, m.as_ref()));
    match result {
        Ok(f) => ClosedLoopRecord {
            completed: true,
            error: None,
            coast_s: f.coast_s,
            burn_s: f.burn_s,
            final_mass_kg: veh.mass_kg,
            true_anomaly_deg: true_anomaly_deg(&c.target, &veh.r, &veh.v),
            cycles: f.cycles,
            failures: f.failures,
            errors: errors(&c.target, &veh.r, &veh.v),
        },
        Err(e) => ClosedLoopRecord {
            completed: false,
            error: Some(format!("{e:#}")),
            coast_s: f64::NAN,
            burn_s: f64::NAN,
            final_mass_kg: veh.mass_kg,
            true_anomaly_deg: None,
            cycles: 0,
            failures: 0,
            errors: Default::default(),
        },
    }
}
