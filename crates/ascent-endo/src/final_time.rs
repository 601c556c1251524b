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
//! # Methods ([`FinalTimeMethod`])
//! - [`FinalTimeMethod::Bordered`]: J(t_f) = J* is appended to the
//!   Newton system and t_f solved for with Y in **one** Newton run ([`crate::bordered`]); a
//!   warm X-33 cycle (30 nodes) takes 4–9 chord steps instead of the secant's 3 solves (10–23
//!   steps, `docs/benchmarks.md`). Default for warm starts ([`FinalTimeOptions::auto`]). A cold
//!   start with this method first solves the continuation at the guessed t_f (fixed), then the
//!   bordered system from there (not the default: from a t_f guess 12 s off it stalled on the
//!   X-33 case). If the bordered run fails, the secant below runs from the same start (the
//!   continuation is not repeated), so the bordered method is never less robust than the
//!   secant; the fallback is counted in [`crate::SolveCounters::final_time_fallbacks`].
//! - [`FinalTimeMethod::Secant`]: the report's method above, a fixed-t_f solve per t_f; the
//!   default after a cold start's continuation. Its solution carries the t_f border of its last
//!   factors and the α hints, so the next (bordered) warm cycle starts with chord steps.
//!
//! Both stop on the same conditions (‖E‖₂ ≤ Newton tolerance, |J − J*| ≤ energy tolerance) on
//! the same equations, so they return the same extremal to those tolerances.
//!
//! # Mesh sequencing
//! A cold start on a fine mesh (more than [`COLD_COARSE_INTERVALS`] intervals by default,
//! [`FinalTimeOptions::cold_coarse_intervals`]) runs its continuation and secant on the coarse
//! mesh, then carries the coarse extremal onto the fine mesh: re-meshed at its t_f
//! (interpolation of the nodes, [`Solution::remesh`]) and refined by one bordered warm Newton
//! run on (Y, t_f) ([`refine_mesh`]). The coarse extremal differs from the fine one by the
//! §5.1 scheme's O(h²) error only (≈ 3 kg in m_f and 0.02 s in t_f from 100 to 800 intervals),
//! well inside the bordered run's region of convergence, so the fine mesh sees 4–7 Newton
//! steps with one Jacobian instead of the whole continuation and secant (≈ 150–220 iterations
//! and 11–15 Jacobians, plus ε and line-search halvings on fine meshes: `docs/benchmarks.md`,
//! "Cold solve at scale"). It converges to the same discrete extremal as the plain cold start, to the solver's
//! tolerances. Cold starts on up to [`COLD_COARSE_INTERVALS`] intervals (the closed loop's 30,
//! the missions' default 100) are not affected.
//!
//! Multi-stage vehicles: all phases but the last have known burn times (they are on mesh
//! nodes); only the last burn changes with t_f. Every t_f after the first is warm-started from
//! the previous solution re-meshed onto the new interval (ε = 1), with the LU factors of the
//! previous solve kept for chord steps ([`crate::newton`]); the discarded t_f skip the node
//! table of their solution.

use crate::bordered::FreeTimeSystem;
use crate::continuation::{
    ContinuationOptions, InitialState, VacuumGuess, linear_guess, solve_warm_partial,
    solve_with_continuation,
};
use crate::dynamics::EndoModel;
use crate::error::EndoError;
use crate::newton::{NewtonReport, NewtonState, Termination};
use crate::solution::{KeptFactors, Solution, SolveCounters};
use crate::transcription::{Mesh, MeshGrading, NY};
use ascent_modes::TerminalConditions;

/// J* = 1/r* − V*²/2 (nd) of a target radius r* (R₀) and speed V* (√(R₀g₀)).
pub fn target_energy_nd(r_star: f64, v_star: f64) -> f64 {
    1.0 / r_star - 0.5 * v_star * v_star
}

/// How t_f is found (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FinalTimeMethod {
    /// The report's secant on t_f (§6.1 eqs. 8–9): one fixed-t_f solve per t_f value.
    Secant,
    /// t_f as an unknown of the Newton system ([`crate::bordered`]); the secant from the same
    /// start if that run fails.
    Bordered,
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
    /// Largest change of t_f per iteration (secant step or bordered Newton step), as a
    /// fraction of the time to go. `> 0`.
    pub max_step_fraction: f64,
    /// Continuation (cold start) and Newton options.
    pub continuation: ContinuationOptions,
    /// The method of a warm start ([`Start::Warm`]): bordered Newton by default.
    pub warm_method: FinalTimeMethod,
    /// The method after the continuation of a cold start ([`Start::Cold`]): the report's
    /// secant by default (module doc: the bordered run from the continuation's t_f guess is
    /// less robust).
    pub cold_method: FinalTimeMethod,
    /// Node density of every mesh of the search (cold start and warm re-meshes; `None`:
    /// uniform per phase piece, [`Mesh::new`]).
    pub mesh_grading: Option<MeshGrading>,
    /// Mesh sequencing of a cold start ("Mesh sequencing" in the module doc): with
    /// `Some(m_c)` and m_c < [`Self::n_intervals`], the continuation and the secant run on
    /// m_c intervals and their extremal is carried onto the requested mesh by one bordered
    /// warm run ([`refine_mesh`]). `None`, or m_c ≥ M: the cold start runs on M intervals.
    pub cold_coarse_intervals: Option<usize>,
}

impl FinalTimeOptions {
    /// Tolerance 1e-9, 20 iterations, `n_intervals` intervals, steps ≤ 20 % of the time to go,
    /// [`FinalTimeMethod::Bordered`] for warm starts and [`FinalTimeMethod::Secant`] for cold
    /// starts (module doc), cold starts on more than [`COLD_COARSE_INTERVALS`] intervals
    /// sequenced through that mesh.
    pub fn auto(n_intervals: usize) -> Self {
        Self {
            energy_tolerance_nd: 1e-9,
            max_iterations: 20,
            n_intervals,
            max_step_fraction: 0.2,
            continuation: ContinuationOptions::auto(),
            warm_method: FinalTimeMethod::Bordered,
            cold_method: FinalTimeMethod::Secant,
            mesh_grading: None,
            cold_coarse_intervals: Some(COLD_COARSE_INTERVALS),
        }
    }
}

/// The coarse mesh of a sequenced cold start ([`FinalTimeOptions::cold_coarse_intervals`],
/// module doc "Mesh sequencing").
pub const COLD_COARSE_INTERVALS: usize = 100;

/// How the first fixed-t_f problem is started.
#[derive(Debug, Clone, Copy)]
pub enum Start<'a> {
    /// Cold: the §5.4 linear guess and density continuation.
    Cold(&'a VacuumGuess),
    /// Warm: a previous solution re-meshed (ε = 1 directly).
    Warm(&'a Solution),
}

fn add_counters(total: &mut SolveCounters, c: &SolveCounters) {
    total.epsilon_steps += c.epsilon_steps;
    total.epsilon_halvings += c.epsilon_halvings;
    total.newton_iterations += c.newton_iterations;
    total.residual_evals += c.residual_evals;
    total.jacobian_evals += c.jacobian_evals;
    total.halvings += c.halvings;
}

fn add_report(total: &mut SolveCounters, r: &NewtonReport) {
    total.newton_iterations += r.iterations;
    total.residual_evals += r.residual_evals;
    total.jacobian_evals += r.jacobian_evals;
    total.halvings += r.halvings;
}

/// What every solve of one search shares: the ε = 1 model, the initial state, the terminal
/// conditions and J*.
struct Problem<'a, TC: ?Sized> {
    model: &'a EndoModel,
    initial: &'a InitialState,
    terminal: &'a TC,
    target_energy_nd: f64,
}

impl<'a, TC: TerminalConditions + ?Sized> Problem<'a, TC> {
    /// The free-t_f system ([`crate::bordered`]) on `mesh`, its energy row scaled so that the
    /// energy tolerance weighs as the Newton tolerance.
    fn free_time_system(
        &self,
        mesh: &Mesh,
        opts: &FinalTimeOptions,
        hints: Vec<Option<crate::control::AlphaHint>>,
    ) -> FreeTimeSystem<'a, TC> {
        FreeTimeSystem::new(
            self.model,
            self.initial.nd(self.model),
            self.terminal,
            mesh,
            self.target_energy_nd,
            opts.continuation.newton.tolerance / opts.energy_tolerance_nd,
            opts.max_step_fraction,
            hints,
        )
    }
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
    if let (Start::Cold(_), Some(m_c)) = (start, opts.cold_coarse_intervals)
        && m_c >= 1
        && m_c < opts.n_intervals
    {
        let coarse_opts =
            FinalTimeOptions { n_intervals: m_c, cold_coarse_intervals: None, ..*opts };
        let coarse = solve_free_final_time(
            model,
            initial,
            terminal,
            target_energy_nd,
            t_f_guess_s,
            start,
            &coarse_opts,
        )?;
        return refine_mesh(model, initial, terminal, target_energy_nd, &coarse, opts);
    }
    let problem = Problem { model, initial, terminal, target_energy_nd };
    let nopts = &opts.continuation.newton;
    // LU factors kept across the solves (chord steps, `crate::newton`), starting from those of
    // the previous guidance cycle on a warm start.
    let mut state = match start {
        Start::Warm(Solution { factors: Some(f), .. })
            if nopts.linear == crate::linear::LinearSolverKind::Banded =>
        {
            NewtonState::from_banded((*f.lu).clone(), f.border.clone())
        }
        _ => NewtonState::new(nopts.linear),
    };
    let mut total = SolveCounters::default();
    // The first point: a warm re-mesh at the guessed t_f, or the cold continuation there.
    let first = match start {
        Start::Cold(g) => {
            let grading = opts.mesh_grading.as_ref();
            let mesh = Mesh::graded(model, t0, t_f_guess_s, opts.n_intervals, grading)?;
            let y = linear_guess(model, &mesh, initial, g);
            let s = solve_with_continuation(model, initial, terminal, mesh, y, &opts.continuation)?;
            add_counters(&mut total, &s.counters);
            if (s.final_energy_nd - target_energy_nd).abs() <= opts.energy_tolerance_nd {
                return Ok(finish(model, s, state, total));
            }
            Some(s)
        }
        Start::Warm(_) => None,
    };
    let method = match start {
        Start::Cold(_) => opts.cold_method,
        Start::Warm(_) => opts.warm_method,
    };
    if method == FinalTimeMethod::Bordered {
        let (mesh, y, hints) = match (&first, start) {
            (Some(s), _) => (s.mesh.clone(), s.y.clone(), Vec::new()),
            (None, Start::Warm(p)) => {
                let grading = opts.mesh_grading.as_ref();
                let (mesh, y) =
                    p.remesh_graded(model, t0, t_f_guess_s, opts.n_intervals, grading)?;
                let hints = p.remesh_hints(model, t0, t_f_guess_s, &mesh);
                (mesh, y, hints)
            }
            (None, Start::Cold(_)) => return Err(missing_continuation(t_f_guess_s)),
        };
        let (result, rep) = solve_bordered(&problem, (mesh, y, hints), opts, &mut state);
        add_report(&mut total, &rep);
        if let Some(s) = result {
            return Ok(finish(model, s, state, total));
        }
        total.final_time_fallbacks += 1;
        // The secant starts without the failed run's factors.
        state = NewtonState::new(nopts.linear);
    }
    secant(&problem, t_f_guess_s, start, first, opts, state, total)
}

/// The extremal of `from` (a converged solution on any mesh of the same problem) carried onto
/// the mesh of `opts` ([`FinalTimeOptions::n_intervals`], [`FinalTimeOptions::mesh_grading`]):
/// `from` re-meshed at its t_f and one warm run of [`FinalTimeOptions::warm_method`] (bordered
/// by default, the secant if it fails) without `from`'s LU factors, which belong to its own
/// mesh. The counters are `from`'s plus the warm run's (module doc "Mesh sequencing").
///
/// # Errors
/// The warm solve's error.
pub fn refine_mesh<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    target_energy_nd: f64,
    from: &Solution,
    opts: &FinalTimeOptions,
) -> Result<Solution, EndoError> {
    let mut start = from.clone();
    start.factors = None;
    let mut s = solve_free_final_time(
        model,
        initial,
        terminal,
        target_energy_nd,
        from.final_time_s(),
        Start::Warm(&start),
        opts,
    )?;
    let warm = s.counters;
    s.counters = from.counters;
    add_counters(&mut s.counters, &warm);
    s.counters.final_time_iterations += warm.final_time_iterations;
    s.counters.final_time_fallbacks += warm.final_time_fallbacks;
    Ok(s)
}

/// A cold start always has its continuation solution; this error keeps the matches on
/// (first solution, start) exhaustive without a panic path.
fn missing_continuation(t_f_s: f64) -> EndoError {
    EndoError::InvalidParameter {
        name: "cold start without its continuation solution (internal)",
        value: t_f_s,
        allowed: "a continuation solution",
    }
}

/// The returned solution: node table, the last LU factors (and border) for the next cycle.
fn finish(
    model: &EndoModel,
    mut s: Solution,
    state: NewtonState,
    counters: SolveCounters,
) -> Solution {
    if s.nodes.is_empty() {
        s.complete_nodes(model);
    }
    s.counters = counters;
    s.factors = state
        .into_banded_factors()
        .map(|(b, border)| KeptFactors { lu: std::sync::Arc::new(b), border });
    s
}

/// After a secant solve (fixed-t_f Newton runs): the t_f border of the kept factors and the α
/// hints at the solution, so that a bordered warm start from it begins with chord steps
/// without computing them (the work moves from the next cycle into this solve: one residual
/// and three f evaluations per stretched interval, [`crate::bordered`]).
fn prepare_next_cycle<TC: TerminalConditions + ?Sized>(
    problem: &Problem<'_, TC>,
    mut s: Solution,
    opts: &FinalTimeOptions,
    state: &mut NewtonState,
) -> Solution {
    if opts.warm_method != FinalTimeMethod::Bordered || !state.factored {
        return s;
    }
    let sys = problem.free_time_system(&s.mesh, opts, Vec::new());
    let mut yt = s.y.clone();
    yt.push(*s.mesh.times_nd().last().unwrap_or(&f64::NAN));
    let mut e = vec![0.0; yt.len()];
    crate::newton::NewtonSystem::residual(&sys, &yt, &mut e);
    state.border = sys.border(&yt, state);
    s.alpha_hints = sys.hints();
    s
}

/// One bordered Newton run from (Y on `mesh`, its final time); `None` unless it meets both the
/// Newton and the energy tolerance.
fn solve_bordered<TC: TerminalConditions + ?Sized>(
    problem: &Problem<'_, TC>,
    (mesh, y, hints): (Mesh, Vec<f64>, Vec<Option<crate::control::AlphaHint>>),
    opts: &FinalTimeOptions,
    state: &mut NewtonState,
) -> (Option<Solution>, NewtonReport) {
    let nopts = &opts.continuation.newton;
    let sys = problem.free_time_system(&mesh, opts, hints);
    let tau0 = *mesh.times_nd().last().unwrap_or(&f64::NAN);
    let mut yt = y;
    yt.push(tau0);
    let rep = crate::newton::run(&sys, &mut yt, nopts, state);
    let tau = yt.pop().unwrap_or(f64::NAN);
    if rep.termination != Termination::Converged || yt.len() != NY * (mesh.n_intervals() + 1) {
        return (None, rep);
    }
    let Some(mesh) = sys.mesh_at(tau) else { return (None, rep) };
    let mut s = Solution::from_y_partial(problem.model, mesh, yt, rep, SolveCounters::default());
    s.alpha_hints = sys.hints();
    if (s.final_energy_nd - problem.target_energy_nd).abs() > opts.energy_tolerance_nd {
        return (None, rep);
    }
    (Some(s), rep)
}

/// The §6.1 secant (eqs. 8–9) from the first solution (`first`, a cold start's continuation
/// result) or from a warm solve at `t_f_guess_s`.
fn secant<TC: TerminalConditions + ?Sized>(
    problem: &Problem<'_, TC>,
    t_f_guess_s: f64,
    start: Start<'_>,
    first: Option<Solution>,
    opts: &FinalTimeOptions,
    mut state: NewtonState,
    mut total: SolveCounters,
) -> Result<Solution, EndoError> {
    let Problem { model, initial, terminal, target_energy_nd } = *problem;
    let sc = *model.scales();
    let t0 = initial.time_s;
    let nopts = &opts.continuation.newton;
    let mut solve_at = |tf: f64, prev: &Solution| -> Result<Solution, EndoError> {
        let grading = opts.mesh_grading.as_ref();
        let (mesh, y) = prev.remesh_graded(model, t0, tf, opts.n_intervals, grading)?;
        solve_warm_partial(model, initial, terminal, mesh, y, nopts, &mut state)
    };
    let limit = |tf_old: f64, tf_new: f64| {
        let max = opts.max_step_fraction * (tf_old - t0);
        tf_old + (tf_new - tf_old).clamp(-max, max)
    };
    let mut tf_a = t_f_guess_s;
    let mut sol_a = match (first, start) {
        (Some(s), _) => s,
        (None, Start::Warm(p)) => {
            let s = solve_at(tf_a, p)?;
            add_counters(&mut total, &s.counters);
            s
        }
        (None, Start::Cold(_)) => return Err(missing_continuation(tf_a)),
    };
    let mut j_a = sol_a.final_energy_nd - target_energy_nd;
    if j_a.abs() <= opts.energy_tolerance_nd {
        let sol_a = prepare_next_cycle(problem, sol_a, opts, &mut state);
        return Ok(finish(model, sol_a, state, total));
    }
    // Eq. (9): δt_f = (J − J*)/H (nd time).
    let h = sol_a.final_hamiltonian_nd;
    let step_nd = if h.abs() > 1e-12 { j_a / h } else { 0.01 * sc.nd_time(tf_a - t0) };
    let mut tf_b = limit(tf_a, tf_a + sc.dim_time(step_nd));
    for it in 1..=opts.max_iterations {
        let sol_b = match solve_at(tf_b, &sol_a) {
            Ok(s) => s,
            Err(_) if (tf_b - tf_a).abs() > 1e-6 => {
                // Back off halfway towards the last converged t_f.
                tf_b = 0.5 * (tf_a + tf_b);
                continue;
            }
            Err(e) => return Err(e),
        };
        add_counters(&mut total, &sol_b.counters);
        let j_b = sol_b.final_energy_nd - target_energy_nd;
        if j_b.abs() <= opts.energy_tolerance_nd {
            total.final_time_iterations = it;
            let sol_b = prepare_next_cycle(problem, sol_b, opts, &mut state);
            return Ok(finish(model, sol_b, state, total));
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
