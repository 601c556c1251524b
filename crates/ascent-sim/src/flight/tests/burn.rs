//! Vacuum burns in (negligible) gravity with a fixed direction: the rocket equation is the
//! oracle; commanded cut-off lands on its tick, depletion is located inside the step.

use super::support::{
    G0, Scripted, burn_x, deep_space_start, fly, liquid, options, stage_params, vehicle,
    zero_gravity,
};
use crate::flight::{CutoffCause, EventKind, FlightOutcome, SimTime};

/// Relative Δv error allowed against g₀ I_sp ln(m0/m1): the mass is exact, RK4 of
/// a = T/(m0 − ṁt) at 10 ms has relative error ~(h ṁ/m)⁴ ≈ 1e-12; gravity (μ = 1) adds < 1e-15.
const ROCKET_EQUATION_REL_TOL: f64 = 1e-9;
/// Depletion instant accuracy required by the brief, s.
const DEPLETION_TIME_TOL_S: f64 = 1e-6;
/// What the located depletion actually achieves: the first tick at or past the root (1 ns) plus
/// the f64 rounding of the root, s.
const TICK_TOL_S: f64 = 2e-9;

const THRUST_N: f64 = 1.0e5;
const ISP_S: f64 = 300.0;
const DRY_KG: f64 = 1000.0;
const PROP_KG: f64 = 3000.0;

#[test]
fn commanded_cutoff_is_exact_and_matches_the_rocket_equation() {
    let v = vehicle(vec![stage_params("s1", DRY_KG, PROP_KG, liquid(THRUST_N, ISP_S, 0.0))], 0.0);
    let t_cut_s = 7.123_456_789; // off the 10 ms grid and off the 1 s guidance grid
    let mut g = Scripted(|_t: f64, _n: &_, _s: &_| Ok(burn_x().with_cutoff_at(t_cut_s)));
    let res = fly(&v, &zero_gravity(), deep_space_start(), options(100), &mut g);
    assert_eq!(res.outcome, FlightOutcome::Inserted);
    assert_eq!(
        res.final_state.time,
        SimTime::from_seconds(t_cut_s).unwrap(),
        "cut-off not on its tick"
    );
    let mdot = THRUST_N / (G0 * ISP_S);
    let m0 = DRY_KG + PROP_KG;
    let m1 = m0 - mdot * t_cut_s;
    assert!(
        (res.final_state.mass_kg - m1).abs() < 1e-9 * m0,
        "mass {} vs {m1}",
        res.final_state.mass_kg
    );
    let dv = res.final_state.v_eci_m_s.x;
    let expected = G0 * ISP_S * (m0 / m1).ln();
    let rel = (dv - expected).abs() / expected;
    assert!(rel < ROCKET_EQUATION_REL_TOL, "Δv {dv} vs rocket equation {expected} (rel {rel:e})");
    // Steps were split at the cut-off only (guidance cycles and samples are on the grid).
    assert_eq!(res.counters.n_split_steps, 1);
    assert_eq!(res.counters.n_guidance_cycles, 8);
}

#[test]
fn depletion_is_located_inside_the_step() {
    let v = vehicle(vec![stage_params("s1", DRY_KG, PROP_KG, liquid(THRUST_N, ISP_S, 0.0))], 0.0);
    let mut g = Scripted(|_t: f64, _n: &_, _s: &_| Ok(burn_x()));
    let res = fly(&v, &zero_gravity(), deep_space_start(), options(100), &mut g);
    assert_eq!(
        res.outcome,
        FlightOutcome::LastStageBurnout { cause: CutoffCause::PropellantDepleted }
    );
    let mdot = THRUST_N / (G0 * ISP_S);
    let t_bo = PROP_KG / mdot; // 88.2598… s: not on the grid
    let err = (res.final_state.t_s - t_bo).abs();
    assert!(
        err < DEPLETION_TIME_TOL_S,
        "depletion at {} s, expected {t_bo} s",
        res.final_state.t_s
    );
    assert!(err <= TICK_TOL_S, "depletion should be located to the tick: error {err:e} s");
    assert!(
        (res.final_state.mass_kg - DRY_KG).abs() < 1e-6,
        "final mass {}",
        res.final_state.mass_kg
    );
    let expected = G0 * ISP_S * ((DRY_KG + PROP_KG) / DRY_KG).ln();
    let rel = (res.final_state.v_eci_m_s.x - expected).abs() / expected;
    assert!(rel < ROCKET_EQUATION_REL_TOL, "Δv rel error {rel:e}");
    let cut = res.events.iter().find(|e| matches!(e.kind, EventKind::Cutoff { .. })).unwrap();
    assert_eq!(cut.time, res.final_state.time);
}

#[test]
fn throttle_scales_mass_flow_and_thrust() {
    // Half throttle: twice the burn time, same Δv (constant I_sp).
    let v = vehicle(vec![stage_params("s1", DRY_KG, PROP_KG, liquid(THRUST_N, ISP_S, 0.0))], 0.0);
    let mut g = Scripted(|_t: f64, _n: &_, _s: &_| {
        let mut c = burn_x();
        c.throttle = 0.5;
        Ok(c)
    });
    let res = fly(&v, &zero_gravity(), deep_space_start(), options(300), &mut g);
    let t_bo = PROP_KG / (0.5 * THRUST_N / (G0 * ISP_S));
    assert!((res.final_state.t_s - t_bo).abs() < DEPLETION_TIME_TOL_S);
    let expected = G0 * ISP_S * ((DRY_KG + PROP_KG) / DRY_KG).ln();
    assert!((res.final_state.v_eci_m_s.x - expected).abs() / expected < ROCKET_EQUATION_REL_TOL);
}

#[test]
fn csv_rows_follow_the_columns() {
    let v = vehicle(vec![stage_params("s1", DRY_KG, PROP_KG, liquid(THRUST_N, ISP_S, 0.0))], 0.0);
    let mut g = Scripted(|_t: f64, _n: &_, _s: &_| Ok(burn_x().with_cutoff_at(3.5)));
    let res = fly(&v, &zero_gravity(), deep_space_start(), options(100), &mut g);
    let rows = res.trajectory.to_csv_rows();
    assert_eq!(rows.len(), res.trajectory.samples.len());
    let col = |name: &str| crate::flight::CSV_COLUMNS.iter().position(|c| *c == name).unwrap();
    for (row, s) in rows.iter().zip(&res.trajectory.samples) {
        assert_eq!(row[col("t_s")], s.t_s);
        assert_eq!(row[col("mass_kg")], s.mass_kg);
        assert_eq!(row[col("vx_eci_m_s")], s.v_eci_m_s.x);
        assert!(row[col("pitch_p_rad")].is_nan(), "no launch frames given");
    }
    // Samples at 0, 1, 2, 3 s and at the cut-off (3.5 s, an event).
    let times: Vec<f64> = res.trajectory.samples.iter().map(|s| s.t_s).collect();
    assert_eq!(times, vec![0.0, 1.0, 2.0, 3.0, 3.5]);
    assert!(res.trajectory.samples.last().unwrap().at_event);
}
