//! Load-independent cost and counters of one warm closed-loop endo guidance cycle (30 nodes),
//! the call timed by `benches/endo_cycle.rs`, for `valgrind --tool=callgrind` instruction
//! counts (`docs/benchmarks.md`, "Endo").
//!
//! ```text
//! endo_cycle_cost T K [bordered|secant] [uniform|graded]
//! ```
//! Builds the bench's previous-cycle solution starting at mission time T (T = 5: the cold
//! 30-node solution; otherwise a warm re-solve from the flight state at T) and the state 1 s
//! later, prints the counters of one warm cycle from there (secant steps, Newton iterations,
//! Jacobian evaluations, line-search halvings, t_f, m_f), then runs the cycle K times. The setup
//! is identical for every K, so (I(K = 10) − I(K = 0)) / 10 is the instruction count of one
//! cycle. The optional third argument picks the final-time method of the warm solves (the
//! setup's warm solve and the cycle; default `bordered`, `ascent_endo::FinalTimeMethod`; the
//! cold solve uses the default secant); the fourth the mesh (default `uniform`; `graded`: the
//! closed loop's density, twice the nodes per second before 150 s, as the bench's
//! `warm_cycle_M30_graded`).

use ascent_endo::example::{
    COLD_GUESS, T_F_GUESS_S, X33Mission, target_energy_nd, vacuum_guess, x33_problem,
};
use ascent_endo::{
    EndoError, EndoModel, FinalTimeMethod, FinalTimeOptions, InitialState, MeshGrading, Solution,
    Start, solve_free_final_time,
};
use ascent_modes::TerminalConditions;
use std::hint::black_box;

fn solve(
    model: &EndoModel,
    tc: &(dyn TerminalConditions + Send + Sync),
    init: &InitialState,
    tf_guess: f64,
    start: Start<'_>,
    method: FinalTimeMethod,
    grading: Option<MeshGrading>,
) -> Result<Solution, EndoError> {
    let mut opts = FinalTimeOptions::auto(30);
    opts.warm_method = method;
    opts.mesh_grading = grading;
    solve_free_final_time(model, init, tc, target_energy_nd(), tf_guess, start, &opts)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let t_prev: f64 = args.first().ok_or("usage: endo_cycle_cost T K")?.parse()?;
    let k: usize = args.get(1).ok_or("usage: endo_cycle_cost T K")?.parse()?;
    let method = match args.get(2).map(String::as_str) {
        None | Some("bordered") => FinalTimeMethod::Bordered,
        Some("secant") => FinalTimeMethod::Secant,
        Some(_) => return Err("METHOD is bordered or secant".into()),
    };
    let grading = match args.get(3).map(String::as_str) {
        None | Some("uniform") => None,
        Some("graded") => Some(MeshGrading { dense_until_s: 150.0, density_ratio: 2.0 }),
        Some(_) => return Err("MESH is uniform or graded".into()),
    };
    let (model, tc, init) = x33_problem(X33Mission::I51_6)?;
    let guess = vacuum_guess(COLD_GUESS.0, COLD_GUESS.1);
    let cold =
        solve(&model, tc.as_ref(), &init, T_F_GUESS_S, Start::Cold(&guess), method, grading)?;
    let cold_counters = cold.counters;
    let prev = if t_prev <= init.time_s {
        cold
    } else {
        let s = cold.flown_state(&model, t_prev);
        solve(&model, tc.as_ref(), &s, cold.final_time_s(), Start::Warm(&cold), method, grading)?
    };
    println!(
        "setup: cold solve {:?}; previous cycle t_f = {:.6} s, {:?}",
        cold_counters,
        prev.final_time_s(),
        prev.counters
    );
    let next = prev.flown_state(&model, prev.nodes[0].time_s + 1.0);
    let sol = solve(
        &model,
        tc.as_ref(),
        &next,
        prev.final_time_s(),
        Start::Warm(&prev),
        method,
        grading,
    )?;
    let c = &sol.counters;
    println!(
        "warm cycle at t = {:.1} s: {} secant steps, {} Newton iterations, {} Jacobians, \
         {} residuals, {} halvings; t_f = {:.6} s, m_f = {:.3} kg, J - J* = {:.3e}",
        next.time_s,
        c.final_time_iterations,
        c.newton_iterations,
        c.jacobian_evals,
        c.residual_evals,
        c.halvings,
        sol.final_time_s(),
        sol.final_mass_kg(),
        sol.final_energy_nd - target_energy_nd(),
    );
    let last = sol.nodes.last().ok_or("no nodes")?;
    println!(
        "final r = [{:.4}, {:.4}, {:.4}] m, V = [{:.5}, {:.5}, {:.5}] m/s",
        last.position_m[0],
        last.position_m[1],
        last.position_m[2],
        last.velocity_m_s[0],
        last.velocity_m_s[1],
        last.velocity_m_s[2]
    );
    for _ in 0..k {
        let s = solve(
            &model,
            tc.as_ref(),
            black_box(&next),
            prev.final_time_s(),
            Start::Warm(&prev),
            method,
            grading,
        )?;
        black_box(&s);
    }
    Ok(())
}
