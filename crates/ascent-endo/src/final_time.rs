//! The final-time search of §6.1: the optimal ascent is solved as a series of fixed-t_f
//! problems maximising the orbital energy (J = 1/r_f − V_f²/2, eq. 1, with the four- or
//! five-constraint terminal sets), and t_f is iterated by the secant method (eq. 8) until
//! J = J*; the second starting value comes from the variational relation (eq. 9),
//! t_f⁽¹⁾ = t_f⁽⁰⁾ + (J⁽⁰⁾ − J*)/H(t_f⁽⁰⁾).
//!
//! REPORT TYPO (sign): the text says δJ = H(t_f) δt_f, but with the maximum-principle sign of
//! the transversality conditions (p_f = −∂φ/∂x_f + …, eqs. 25–26) the relation is
//! δJ = −H(t_f) δt_f, which is what eq. (9) as printed uses (J decreases as the burn lengthens,
//! H > 0). We implement eq. (9) as printed.
//!
//! Multi-stage vehicles: all phases but the last have known burn times (they are on mesh
//! nodes); only the last burn changes with t_f. Every t_f after the first is warm-started from
//! the previous solution re-meshed onto the new interval (ε = 1), with the LU factors of the
//! previous solve kept for chord steps ([`crate::newton`]); the discarded t_f skip the node
//! table of their solution.

use crate::continuation::{
    ContinuationOptions, InitialState, VacuumGuess, linear_guess, solve_warm_partial,
    solve_with_continuation,
};
use crate::dynamics::EndoModel;
use crate::error::EndoError;
use crate::newton::NewtonState;
use crate::solution::{KeptFactors, Solution};
use crate::transcription::Mesh;
use ascent_modes::TerminalConditions;

/// J* = 1/r* − V*²/2 (nd) of a target radius r* (R₀) and speed V* (√(R₀g₀)).
pub fn target_energy_nd(r_star: f64, v_star: f64) -> f64 {
    1.0 / r_star - 0.5 * v_star * v_star
}

/// Options of the final-time search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinalTimeOptions {
    /// Tolerance on |J − J*| (nd; 1e-9 ≈ 8 µm/s in V_f: δV = δJ/V_f·√(R₀g₀)). `> 0`.
    pub energy_tolerance_nd: f64,
    /// Secant iteration limit.
    pub max_iterations: usize,
    /// Number of mesh intervals M.
    pub n_intervals: usize,
    /// Largest change of t_f per iteration, as a fraction of the time to go. `> 0`.
    pub max_step_fraction: f64,
    /// Continuation (cold start) and Newton options.
    pub continuation: ContinuationOptions,
}

impl FinalTimeOptions {
    /// Tolerance 1e-9, 20 iterations, `n_intervals` intervals, steps ≤ 20 % of the time to go.
    pub fn auto(n_intervals: usize) -> Self {
        Self {
            energy_tolerance_nd: 1e-9,
            max_iterations: 20,
            n_intervals,
            max_step_fraction: 0.2,
            continuation: ContinuationOptions::auto(),
        }
    }
}

/// How the first fixed-t_f problem is started.
#[derive(Debug, Clone, Copy)]
pub enum Start<'a> {
    /// Cold: the §5.4 linear guess and density continuation.
    Cold(&'a VacuumGuess),
    /// Warm: a previous solution re-meshed (ε = 1 directly).
    Warm(&'a Solution),
}

/// Solves the free-final-time problem: finds t_f with J(t_f) = J* (module doc).
pub fn solve_free_final_time<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    target_energy_nd: f64,
    t_f_guess_s: f64,
    start: Start<'_>,
    opts: &FinalTimeOptions,
) -> Result<Solution, EndoError> {
    let sc = *model.scales();
    let t0 = initial.time_s;
    // The ε = 1 model every solve ends with (cloned only if the caller's ε differs).
    let owned;
    let model = if model.epsilon() == 1.0 {
        model
    } else {
        let mut c = model.clone();
        c.set_epsilon(1.0)?;
        owned = c;
        &owned
    };
    // Warm solves skip the node table (`Solution::from_y_partial`); the returned one gets it,
    // and the last LU factors for the next cycle.
    let finish = |mut s: Solution, state: &NewtonState| {
        if s.nodes.is_empty() {
            s.complete_nodes(model);
        }
        s.factors = state.banded_factors().map(|b| KeptFactors(std::sync::Arc::new(b)));
        s
    };
    let nopts = &opts.continuation.newton;
    // LU factors kept across the fixed-t_f solves (chord steps, `crate::newton`), starting
    // from those of the previous guidance cycle on a warm start.
    let mut state = match start {
        Start::Warm(Solution { factors: Some(f), .. })
            if nopts.linear == crate::linear::LinearSolverKind::Banded =>
        {
            NewtonState::from_banded((*f.0).clone())
        }
        _ => NewtonState::new(nopts.linear),
    };
    let mut solve_at = |tf: f64, prev: Option<&Solution>| -> Result<Solution, EndoError> {
        match prev {
            Some(p) => {
                let (mesh, y) = p.remesh(model, t0, tf, opts.n_intervals)?;
                solve_warm_partial(model, initial, terminal, mesh, y, nopts, &mut state)
            }
            None => match start {
                Start::Cold(g) => {
                    let mesh = Mesh::new(model, t0, tf, opts.n_intervals)?;
                    let y = linear_guess(model, &mesh, initial, g);
                    solve_with_continuation(model, initial, terminal, mesh, y, &opts.continuation)
                }
                Start::Warm(p) => {
                    let (mesh, y) = p.remesh(model, t0, tf, opts.n_intervals)?;
                    solve_warm_partial(model, initial, terminal, mesh, y, nopts, &mut state)
                }
            },
        }
    };
    let limit = |tf_old: f64, tf_new: f64| {
        let max = opts.max_step_fraction * (tf_old - t0);
        tf_old + (tf_new - tf_old).clamp(-max, max)
    };
    let mut counters_total = crate::solution::SolveCounters::default();
    let mut add = |s: &Solution| {
        let c = &s.counters;
        counters_total.epsilon_steps += c.epsilon_steps;
        counters_total.epsilon_halvings += c.epsilon_halvings;
        counters_total.newton_iterations += c.newton_iterations;
        counters_total.residual_evals += c.residual_evals;
        counters_total.jacobian_evals += c.jacobian_evals;
        counters_total.halvings += c.halvings;
    };
    let mut tf_a = t_f_guess_s;
    let mut sol_a = solve_at(tf_a, None)?;
    add(&sol_a);
    let mut j_a = sol_a.final_energy_nd - target_energy_nd;
    if j_a.abs() <= opts.energy_tolerance_nd {
        sol_a.counters = counters_total;
        return Ok(finish(sol_a, &state));
    }
    // Eq. (9): δt_f = (J − J*)/H (nd time).
    let h = sol_a.final_hamiltonian_nd;
    let step_nd = if h.abs() > 1e-12 { j_a / h } else { 0.01 * sc.nd_time(tf_a - t0) };
    let mut tf_b = limit(tf_a, tf_a + sc.dim_time(step_nd));
    for it in 1..=opts.max_iterations {
        let mut sol_b = match solve_at(tf_b, Some(&sol_a)) {
            Ok(s) => s,
            Err(_) if (tf_b - tf_a).abs() > 1e-6 => {
                // Back off halfway towards the last converged t_f.
                tf_b = 0.5 * (tf_a + tf_b);
                continue;
            }
            Err(e) => return Err(e),
        };
        add(&sol_b);
        let j_b = sol_b.final_energy_nd - target_energy_nd;
        if j_b.abs() <= opts.energy_tolerance_nd {
            counters_total.final_time_iterations = it;
            sol_b.counters = counters_total;
            return Ok(finish(sol_b, &state));
        }
        // Secant, eq. (8).
        let denom = j_b - j_a;
        let next = if denom != 0.0 { tf_b - (tf_b - tf_a) / denom * j_b } else { tf_b };
        let next = limit(tf_b, next);
        tf_a = tf_b;
        j_a = j_b;
        sol_a = sol_b;
        tf_b = next;
    }
    Err(EndoError::FinalTimeNotConverged {
        iterations: opts.max_iterations,
        t_f_s: tf_a,
        energy_error: j_a,
    })
}
