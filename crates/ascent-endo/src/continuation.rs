//! Cold and warm starts (§5.4): the vacuum initial guess (the report's linear interpolation of
//! the state between the initial and a target state with constant costates, §5.4 paragraph 2),
//! and the continuation on density ρ̂ = ερ (eq. 19) from ε = 0 to 1 in steps (0.1 in the
//! report) with adaptive halving of the step on failure. A warm start (previous guidance
//! cycle) solves at ε = 1 directly.

use crate::dynamics::EndoModel;
use crate::error::EndoError;
use crate::newton::{NewtonOptions, NewtonReport, NewtonState, Termination, solve_with_state};
use crate::solution::{Solution, SolveCounters};
use crate::transcription::{FdSystem, Mesh, NY};
use ascent_modes::TerminalConditions;
use nalgebra::Vector3;

/// The current state (start of the guidance problem), plumbline frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// Mission time, s.
    pub time_s: f64,
    /// Position from the Earth's centre, m.
    pub position_m: Vector3<f64>,
    /// Inertial velocity, m/s.
    pub velocity_m_s: Vector3<f64>,
}

impl InitialState {
    /// The nd state (r, V).
    pub fn nd(&self, model: &EndoModel) -> [f64; 6] {
        let sc = model.scales();
        let r = self.position_m / sc.length_m();
        let v = self.velocity_m_s / sc.speed_m_s();
        [r[0], r[1], r[2], v[0], v[1], v[2]]
    }
}

/// The report's cold-start guess (§5.4): a target state to interpolate to and constant costates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VacuumGuess {
    /// Guessed final position, m.
    pub final_position_m: Vector3<f64>,
    /// Guessed final velocity, m/s.
    pub final_velocity_m_s: Vector3<f64>,
    /// Constant p_r guess (nd).
    pub p_r: Vector3<f64>,
    /// p_V guess at t_f (nd); p_V(t) = p_v + p_r (t_f − t), module doc of [`linear_guess`].
    pub p_v: Vector3<f64>,
}

/// Y₀ by linear interpolation in time of the state from `initial` to the guessed final state
/// (§5.4 paragraph 2), with a constant p_r and p_V(t) = p_V(t_f) + p_r (t_f − t): the vacuum
/// flat-Earth solution of the costate equations (p_V' = −p_r, p_r' ≈ 0), i.e. a linear-tangent
/// primer. With p_r = 0 this is the report's constant-costate guess.
pub fn linear_guess(
    model: &EndoModel,
    mesh: &Mesh,
    initial: &InitialState,
    guess: &VacuumGuess,
) -> Vec<f64> {
    let sc = model.scales();
    let x0 = initial.nd(model);
    let rf = guess.final_position_m / sc.length_m();
    let vf = guess.final_velocity_m_s / sc.speed_m_s();
    let xf = [rf[0], rf[1], rf[2], vf[0], vf[1], vf[2]];
    let t = mesh.times_nd();
    let (t0, tf) = (t[0], t[t.len() - 1]);
    let mut y = Vec::with_capacity(NY * t.len());
    for &tk in t {
        let w = (tk - t0) / (tf - t0);
        for i in 0..6 {
            y.push((1.0 - w) * x0[i] + w * xf[i]);
        }
        y.extend_from_slice(guess.p_r.as_slice());
        let pv = guess.p_v + guess.p_r * (tf - tk);
        y.extend_from_slice(pv.as_slice());
    }
    y
}

/// Continuation options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// Newton options of each solve.
    pub newton: NewtonOptions,
    /// Initial ε increment (report: 0.1). `0 < step <= 1`.
    pub epsilon_step: f64,
    /// Smallest ε increment before giving up (after halvings). `> 0`.
    pub min_epsilon_step: f64,
}

impl ContinuationOptions {
    /// The report's increment 0.1, halving down to 1/640.
    pub fn auto() -> Self {
        Self { newton: NewtonOptions::auto(), epsilon_step: 0.1, min_epsilon_step: 0.1 / 64.0 }
    }
}

fn accumulate(c: &mut SolveCounters, r: &NewtonReport) {
    c.newton_iterations += r.iterations;
    c.residual_evals += r.residual_evals;
    c.jacobian_evals += r.jacobian_evals;
    c.halvings += r.halvings;
}

/// Solves at the model's current ε from `y` (in place); error unless converged.
pub(crate) fn newton_at<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    mesh: &Mesh,
    x0: [f64; 6],
    terminal: &TC,
    y: &mut [f64],
    opts: &NewtonOptions,
    state: &mut NewtonState,
) -> Result<NewtonReport, (NewtonReport, EndoError)> {
    let hints = crate::transcription::AlphaHints::new(mesh.n_intervals());
    let sys = FdSystem { model, mesh, x0, terminal, alpha_hints: Some(&hints) };
    let rep = solve_with_state(&sys, y, opts, state);
    if rep.termination == Termination::Converged {
        Ok(rep)
    } else {
        let err = EndoError::NotConverged {
            termination: rep.termination,
            iterations: rep.iterations,
            residual_norm: rep.residual_norm,
            epsilon: model.epsilon(),
        };
        Err((rep, err))
    }
}

/// Cold start: solve the vacuum problem (ε = 0) from `y` and continue on ε to 1 (module doc).
/// `model`'s own ε is ignored and left untouched.
pub fn solve_with_continuation<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    mesh: Mesh,
    mut y: Vec<f64>,
    opts: &ContinuationOptions,
) -> Result<Solution, EndoError> {
    if !(opts.epsilon_step > 0.0 && opts.epsilon_step <= 1.0 && opts.min_epsilon_step > 0.0) {
        return Err(EndoError::InvalidParameter {
            name: "continuation epsilon step",
            value: opts.epsilon_step,
            allowed: "0 < step <= 1, min step > 0",
        });
    }
    check_len(&mesh, &y)?;
    let x0 = initial.nd(model);
    let mut m = model.clone();
    let mut counters = SolveCounters::default();
    m.set_epsilon(0.0)?;
    let mut state = NewtonState::new(opts.newton.linear);
    let mut last = match newton_at(&m, &mesh, x0, terminal, &mut y, &opts.newton, &mut state) {
        Ok(r) => r,
        Err((_, e)) => return Err(e),
    };
    counters.epsilon_steps += 1;
    accumulate(&mut counters, &last);
    let mut eps = 0.0;
    let mut step = opts.epsilon_step;
    while eps < 1.0 {
        let target = if eps + step > 1.0 - 1e-9 { 1.0 } else { eps + step };
        m.set_epsilon(target)?;
        let mut trial = y.clone();
        counters.epsilon_steps += 1;
        match newton_at(&m, &mesh, x0, terminal, &mut trial, &opts.newton, &mut state) {
            Ok(r) => {
                accumulate(&mut counters, &r);
                last = r;
                y = trial;
                eps = target;
            }
            Err((r, _)) => {
                accumulate(&mut counters, &r);
                step *= 0.5;
                counters.epsilon_halvings += 1;
                if step < opts.min_epsilon_step {
                    return Err(EndoError::ContinuationStalled {
                        epsilon_reached: eps,
                        last_step: step,
                    });
                }
            }
        }
    }
    Ok(Solution::from_y(&m, mesh, y, last, counters))
}

/// Warm start: solve at ε = 1 directly from `y` (no continuation, §5.4 last sentence).
pub fn solve_warm<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    mesh: Mesh,
    y: Vec<f64>,
    opts: &NewtonOptions,
) -> Result<Solution, EndoError> {
    let mut state = NewtonState::new(opts.linear);
    solve_warm_with_state(model, initial, terminal, mesh, y, opts, &mut state)
}

/// [`solve_warm`] starting from the LU factors kept in `state` (chord steps, [`crate::newton`]);
/// `state` keeps the last factors for the next solve.
pub fn solve_warm_with_state<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    mesh: Mesh,
    y: Vec<f64>,
    opts: &NewtonOptions,
    state: &mut NewtonState,
) -> Result<Solution, EndoError> {
    solve_warm_without_nodes(model, initial, terminal, mesh, y, opts, state)?.complete(model)
}

/// A converged warm solve without its node table ([`solve_warm_without_nodes`]): the unknowns
/// Y and the counters. For a caller that solves many times and keeps only the last solution:
/// the §10 fixed point of `ascent-link` needs only the final node's state of its intermediate
/// endo solves, and the node table (M + 1 evaluations of the optimal control, each α root from
/// its full bracket) costs about as much as one residual. [`Self::complete`] adds the table:
/// the [`Solution`] that [`solve_warm_with_state`] returns, bit for bit.
#[derive(Debug, Clone)]
pub struct SolutionWithoutNodes(Solution);

impl SolutionWithoutNodes {
    /// The unknown vector Y (nd).
    pub fn unknowns_nd(&self) -> &[f64] {
        self.0.unknowns_nd()
    }

    /// Counters of the solve.
    pub fn counters(&self) -> &SolveCounters {
        &self.0.counters
    }

    /// Position (m) and inertial velocity (m/s) at the last node, as the node table gives
    /// them (`model`: the model of the solve).
    pub fn final_position_velocity(&self, model: &EndoModel) -> (Vector3<f64>, Vector3<f64>) {
        let sc = model.scales();
        let y = &self.0.y;
        let k = y.len() - NY;
        (
            Vector3::new(y[k], y[k + 1], y[k + 2]) * sc.length_m(),
            Vector3::new(y[k + 3], y[k + 4], y[k + 5]) * sc.speed_m_s(),
        )
    }

    /// The solution with its node table, filled at ε = 1 whatever `model`'s ε (`model`: the
    /// model of the solve).
    ///
    /// # Errors
    /// As [`EndoModel::set_epsilon`] (never for a model whose ε is 1).
    pub fn complete(self, model: &EndoModel) -> Result<Solution, EndoError> {
        let mut sol = self.0;
        if model.epsilon() == 1.0 {
            sol.complete_nodes(model);
        } else {
            let mut m = model.clone();
            m.set_epsilon(1.0)?;
            sol.complete_nodes(&m);
        }
        Ok(sol)
    }
}

/// [`solve_warm_with_state`] without the node table ([`SolutionWithoutNodes`]).
///
/// # Errors
/// As [`solve_warm_with_state`].
pub fn solve_warm_without_nodes<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    mesh: Mesh,
    y: Vec<f64>,
    opts: &NewtonOptions,
    state: &mut NewtonState,
) -> Result<SolutionWithoutNodes, EndoError> {
    solve_warm_partial(model, initial, terminal, mesh, y, opts, state).map(SolutionWithoutNodes)
}

/// [`solve_warm_with_state`] without the node table ([`Solution::from_y_partial`]): for the
/// intermediate t_f of the secant search.
pub(crate) fn solve_warm_partial<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    mesh: Mesh,
    mut y: Vec<f64>,
    opts: &NewtonOptions,
    state: &mut NewtonState,
) -> Result<Solution, EndoError> {
    check_len(&mesh, &y)?;
    // Clone the model (aero tables included) only when its ε must change.
    let owned;
    let m = if model.epsilon() == 1.0 {
        model
    } else {
        let mut c = model.clone();
        c.set_epsilon(1.0)?;
        owned = c;
        &owned
    };
    let x0 = initial.nd(model);
    let rep = newton_at(m, &mesh, x0, terminal, &mut y, opts, state).map_err(|(_, e)| e)?;
    let mut counters = SolveCounters::default();
    accumulate(&mut counters, &rep);
    Ok(Solution::from_y_partial(m, mesh, y, rep, counters))
}

fn check_len(mesh: &Mesh, y: &[f64]) -> Result<(), EndoError> {
    let n = NY * (mesh.n_intervals() + 1);
    if y.len() != n {
        return Err(EndoError::DimensionMismatch {
            what: "initial guess Y",
            expected: n,
            got: y.len(),
        });
    }
    Ok(())
}
