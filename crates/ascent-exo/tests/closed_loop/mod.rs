//! A minimal 1 Hz closed loop (inverse-square gravity, RK4) around warm-started solves: the
//! use the solver is built for. Each cycle re-solves from the true state with
//! [`solve_warm`], shifting the previous solution by one cycle, and flies the new thrust
//! direction; staging and ignition follow the solution's arc times.

use ascent_exo::{
    ArcKind, ArcSpec, BurnDuration, ExoProblem, ExoSolution, SolverOptions, solve, solve_warm,
};
use ascent_modes::Mode43;
use nalgebra::Vector3;

const R0_M: f64 = 6_378_137.0;
const MU_M3_S2: f64 = 3.986004418e14;
/// Guidance cycle, s.
const CYCLE_S: f64 = 1.0;
/// Integration step, s.
const STEP_S: f64 = 0.05;
/// Re-solving stops when less final burn than this remains (the last commands are held), s.
const HOLD_S: f64 = 10.0;

/// Arc of the true flight: 0 = X-33 burn, 1 = coast, 2 = X-37 burn.
struct Vehicle {
    r: Vector3<f64>,
    v: Vector3<f64>,
    mass_kg: f64,
    arc: usize,
    /// Time already spent in the current arc, s.
    in_arc_s: f64,
}

const THRUST_NEWTON: [f64; 3] = [2_303_000.0, 0.0, 29_269.0];
const MDOT_KG_S: [f64; 3] = [330.1129, 0.0, 9.044265];
const BURN1_S: f64 = 81.7902;
const MAX_COAST_S: f64 = 600.0;
const JETTISON_KG: f64 = 37_557.0;

fn remaining_problem(veh: &Vehicle) -> ExoProblem {
    let burn2 = |jettison| ArcSpec::Burn {
        thrust_newton: THRUST_NEWTON[2],
        mass_flow_kg_s: MDOT_KG_S[2],
        duration: BurnDuration::Free,
        jettison_before_kg: jettison,
    };
    let arcs = match veh.arc {
        0 => vec![
            ArcSpec::Burn {
                thrust_newton: THRUST_NEWTON[0],
                mass_flow_kg_s: MDOT_KG_S[0],
                duration: BurnDuration::Fixed { duration_s: BURN1_S - veh.in_arc_s },
                jettison_before_kg: 0.0,
            },
            ArcSpec::Coast { max_duration_s: MAX_COAST_S },
            burn2(JETTISON_KG),
        ],
        1 => {
            vec![ArcSpec::Coast { max_duration_s: MAX_COAST_S - veh.in_arc_s }, burn2(JETTISON_KG)]
        }
        _ => vec![burn2(0.0)],
    };
    ExoProblem::new(veh.r, veh.v, veh.mass_kg, arcs).expect("valid remaining problem")
}

/// Flies `dt` seconds with thrust direction `u` (None: coast) under inverse-square gravity.
fn fly(veh: &mut Vehicle, u: Option<Vector3<f64>>, dt: f64) {
    let n = (dt / STEP_S).ceil().max(1.0) as usize;
    let h = dt / n as f64;
    let (thrust, mdot) = match u {
        Some(_) => (THRUST_NEWTON[veh.arc], MDOT_KG_S[veh.arc]),
        None => (0.0, 0.0),
    };
    let dir = u.unwrap_or_else(Vector3::zeros);
    for _ in 0..n {
        let m0 = veh.mass_kg;
        let acc = |r: &Vector3<f64>, m: f64| -MU_M3_S2 * r / r.norm().powi(3) + dir * (thrust / m);
        let (r, v) = (veh.r, veh.v);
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

/// Time left in the current arc according to the solution (s).
fn arc_left(sol: &ExoSolution) -> f64 {
    let a = &sol.arcs()[0];
    a.duration_s
}

#[test]
fn closed_loop_case9_reaches_the_target_orbit() {
    let rp = (R0_M + 300e3) / R0_M;
    let mode = Mode43::new(rp / 0.9, 0.1, 51.6_f64.to_radians(), Vector3::z()).unwrap();
    let mut veh = Vehicle {
        r: Vector3::new(1120667.7645, -5525518.7160, 3170101.4071),
        v: Vector3::new(1629.2691, 48.1590, 1969.8560),
        mass_kg: 70_000.0,
        arc: 0,
        in_arc_s: 0.0,
    };
    let options = SolverOptions::standard();
    let mut sol = solve(&remaining_problem(&veh), &mode, &options).expect("cold solve");
    let (mut t, mut cycles, mut max_iter, mut total_iter) = (0.0, 0usize, 0usize, 0usize);
    let mut coast_s = 0.0;
    loop {
        // Fly one cycle, or up to the end of the current arc if that comes first.
        let left = arc_left(&sol);
        let dt = CYCLE_S.min(left);
        let u = if sol.arcs()[0].kind == ArcKind::Burn { sol.thrust_direction(0.0) } else { None };
        fly(&mut veh, u, dt);
        t += dt;
        if dt >= left - 1e-9 {
            // Arc ends: stage / ignite / cut off.
            if veh.arc == 1 {
                coast_s = veh.in_arc_s;
            }
            if veh.arc == 2 {
                break;
            }
            veh.arc += 1;
            veh.in_arc_s = 0.0;
            if veh.arc == 2 {
                veh.mass_kg -= JETTISON_KG;
            }
            if veh.arc == 1 && sol.arcs()[1].duration_s < 1e-3 {
                veh.arc = 2; // zero-length coast
                veh.mass_kg -= JETTISON_KG;
            }
        }
        // Re-solve from the true state, warm from the previous solution shifted by dt.
        let final_left = sol.final_time_s() - dt;
        if veh.arc == 2 && final_left < HOLD_S {
            // Hold the last solution for the last seconds: fly it open loop to its end.
            let shifted_end = final_left;
            let u_hold: Vec<_> = (0..=((shifted_end / CYCLE_S) as usize)).collect();
            let mut remaining = shifted_end;
            for k in u_hold {
                let step = CYCLE_S.min(remaining);
                if step <= 0.0 {
                    break;
                }
                let u = sol.thrust_direction(dt + k as f64 * CYCLE_S);
                fly(&mut veh, u, step);
                t += step;
                remaining -= step;
            }
            break;
        }
        let p = remaining_problem(&veh);
        sol = solve_warm(&p, &mode, &sol, dt, &options)
            .unwrap_or_else(|e| panic!("cycle {cycles} at t = {t:.1} s (arc {}): {e}", veh.arc));
        cycles += 1;
        max_iter = max_iter.max(sol.stats().n_iterations);
        total_iter += sol.stats().n_iterations;
    }
    let r = veh.r.norm();
    let vn = veh.v.norm();
    let gamma = (veh.r.dot(&veh.v) / (r * vn)).asin().to_degrees();
    let v_star = (MU_M3_S2 * 1.1 / (rp * R0_M)).sqrt();
    let burn2 = t - BURN1_S - coast_s;
    println!(
        "closed loop case 9: {cycles} cycles, {total_iter} iterations (max {max_iter}/cycle); coast {coast_s:.3} s, burn {burn2:.3} s, \
         mass {:.2} kg; insertion alt error {:+.1} m, speed error {:+.3} m/s, gamma {:+.4} deg",
        veh.mass_kg,
        r - rp * R0_M,
        vn - v_star,
        gamma
    );
    // Closed loop removes the open-loop linear-gravity error (1–3.5 km, 1.6–2.9 m/s); measured
    // here: +0.3 m, +0.001 m/s, +0.0004°. Bounds: 10 m, 0.05 m/s, 0.005° (the last HOLD_S
    // seconds are flown open loop, where the linear-gravity error is ~1e-3 of the open-loop one).
    assert!((r - rp * R0_M).abs() < 10.0);
    assert!((vn - v_star).abs() < 0.05);
    assert!(gamma.abs() < 0.005);
}
