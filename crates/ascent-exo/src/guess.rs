//! Initial guesses: a deterministic cold start that needs no per-case tuning, and a warm start
//! from a previous solution shifted to the current time (closed-loop cycles).
//!
//! # Cold start
//! 1. **Primer seeds.** With r̂ the radial unit vector and ĥ the unit local horizontal along the
//!    velocity, the initial primer is p_V₀ ∝ cos β ĥ + sin β r̂ and p_r₀ = σ ω r̂ ‖p_V₀‖, so that
//!    by eq. (15) the primer starts at pitch β above the horizontal and pitches down at about
//!    σ rad per time unit (the shape of optimal ascent primers). The costate is normalised by
//!    §8 eq. (13). Seeds: β ∈ {0°, 15°, 30°, −10°} × σ ∈ {0, 0.5, 1} (12 seeds, fixed order).
//! 2. **Durations.** For each seed the coast fractions {0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75}
//!    of each coast's upper bound and final-burn durations of {5, 10, …, 95} % of the burn to
//!    mass depletion (rocket-equation bound) are scanned; the nodes are filled by forward
//!    propagation, so every continuity residual is zero and the score ‖s(z)‖ measures only the
//!    terminal, switching and normalisation conditions. The best pair is kept per seed.
//! 3. **Ranking.** The 12 candidates are sorted by score and the solver tries them in that order
//!    (at most `SolverOptions::max_attempts`), keeping the first that converges; a candidate's
//!    z is forward-filled (exact arcs) only when it is tried.
//!
//! **Cost.** The 12 × 7 × 19 = 1,596 scan points share their propagations: the arcs before the
//! first coast depend only on the seed (12 propagations), the arcs from the first coast to the
//! final burn on the seed and the coast fraction (84), and the final burn is swept once per
//! (seed, fraction) over all 19 durations with one Milne panel per 5 % step
//! ([`crate::burn::BurnModel::sweep`], ≈ 1e-10 from the exact arc at 30 s steps: it only ranks).
//! The terminal residual is the mode's value-only evaluation. Measured by instruction count
//! (`docs/benchmarks.md`): ≈ 1.2 M instructions for the scan of case 33, against ≈ 75 M when
//! every point was propagated twice and scored with the Jacobian-carrying mode residual.
//! The points, their scores (to the sweep's ≈ 1e-10) and so the ranking are those of the
//! point-by-point scan.
//!
//! The grid never puts a coast at exactly zero: with t_c = (t_max/2)(1 + sin z), z = −π/2 is a
//! stationary point of t_c and a coast started there could never open.
//!
//! # Warm start
//! The previous solution's costate is propagated (closed form, eq. 15) to the elapsed time, its
//! later nodes, coast and final-burn durations are reused (the arc in flight loses the elapsed
//! time), and so are its ω per arc, except the arc in flight's, which is re-predicted from the
//! new start radius (see [`warm_guess`]).

use crate::error::ExoError;
use crate::node::{Y, block};
use crate::shooting::{NdArc, Shooting};
use crate::solution::ExoSolution;
use crate::solver::{Setup, omegas_at};
use ascent_modes::TerminalConditions;
use nalgebra::{DVector, Vector3};

/// Seeds' initial primer pitch above the local horizontal, degrees.
const BETA_DEG: [f64; 4] = [0.0, 15.0, 30.0, -10.0];
/// Seeds' primer pitch-down rate factor.
const SIGMA: [f64; 3] = [0.0, 0.5, 1.0];
/// Coast fractions of t_max scanned.
const COAST_FRACTIONS: [f64; 7] = [0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75];
/// Tolerance on the elapsed time at an arc boundary in a warm start, s.
const BOUNDARY_TOL_S: f64 = 1e-6;
/// Smallest coast parameter offset above −π/2 used by the warm start.
const MIN_COAST_PARAM_OFFSET: f64 = 1e-3;

/// A ranked cold-start candidate: the seed's initial costate and the durations of its best
/// scan point. The unknown vector is built only for the candidates the solver tries
/// ([`Candidate::guess`]).
pub(crate) struct Candidate {
    pr: Vector3<f64>,
    pv: Vector3<f64>,
    coast_fraction: f64,
    t_final: f64,
    pub score: f64,
}

impl Candidate {
    /// The forward-filled unknown vector z and the ω per arc measured on it.
    pub(crate) fn guess(
        &self,
        setup: &Setup<'_>,
        mode: &dyn TerminalConditions,
    ) -> Result<(DVector<f64>, Vec<f64>), ExoError> {
        let omegas0 = vec![setup.r0.norm().powf(-1.5); setup.problem.arcs().len()];
        let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(&omegas0, self.t_final), mode);
        let n = sys.layout.n;
        let mut z = DVector::zeros(n);
        z.rows_mut(0, 3).copy_from(&self.pr);
        z.rows_mut(3, 3).copy_from(&self.pv);
        for (k, arc) in sys.arcs.iter().enumerate() {
            if let (Some(col), NdArc::Coast(c)) = (sys.layout.coast_param[k], arc) {
                z[col] = c.parameter(self.coast_fraction * c.t_max);
            }
        }
        z[n - 1] = self.t_final;
        forward_fill(&sys, &mut z)?;
        let omegas = omegas_at(&sys, &z).unwrap_or(omegas0);
        Ok((z, omegas))
    }
}

/// Fills every node of z by forward propagation from the initial costate and the durations.
pub(crate) fn forward_fill(sys: &Shooting<'_>, z: &mut DVector<f64>) -> Result<(), ExoError> {
    for k in 0..sys.layout.n_arcs - 1 {
        let y0 = sys.start_node(z, k);
        let (t, _) = sys.duration(z, k);
        let y1 = sys.arcs[k].propagate(&y0, t, false)?.y1;
        z.rows_mut(sys.layout.node(k + 1), 12).copy_from(&y1);
    }
    Ok(())
}

/// Number of final-burn durations scanned: {5, 10, …, 95} % of the burn to depletion.
const N_DURATIONS: usize = 19;

/// The ranked cold-start candidates (see the module doc).
///
/// The scan shares work between its 1,596 points: the arcs before the first coast are
/// propagated once per seed, the arcs from the first coast to the final burn once per (seed,
/// coast fraction), and the final burn is swept over all 19 durations in one pass
/// ([`crate::burn::BurnModel::sweep`]). Each point's score is the norm of the residual of the
/// forward-filled z (continuity rows are zero by construction; switching, terminal and
/// normalisation rows as in `shooting.rs`).
pub(crate) fn cold_candidates(
    setup: &Setup<'_>,
    mode: &dyn TerminalConditions,
) -> Result<Vec<Candidate>, ExoError> {
    let m = setup.problem.arcs().len();
    let w_init = setup.r0.norm().powf(-1.5);
    let omegas0 = vec![w_init; m];
    let r_hat = setup.r0.normalize();
    let h = setup.v0 - setup.v0.dot(&r_hat) * r_hat;
    let h_hat =
        if h.norm() > 1e-12 { h.normalize() } else { r_hat.cross(&Vector3::z()).normalize() };
    let t_dep = setup.final_depletion_nd();
    let t_step = 0.05 * t_dep;
    // The final burn's n_sub does not enter the scan (the sweep has its own panels).
    let arcs = setup.arcs(&omegas0, 0.5 * t_dep);
    let first_coast = arcs.iter().position(|a| matches!(a, NdArc::Coast(_))).unwrap_or(m - 1);
    let n_fractions = if first_coast < m - 1 { COAST_FRACTIONS.len() } else { 1 };
    let NdArc::Burn { model: final_burn, .. } = arcs[m - 1] else {
        return Err(ExoError::NonFinite { context: "cold start without a final burn" });
    };
    let mut ends = Vec::with_capacity(N_DURATIONS);
    let mut out = Vec::new();
    for &beta_deg in &BETA_DEG {
        for &sigma in &SIGMA {
            let beta = beta_deg.to_radians();
            let pv = beta.cos() * h_hat + beta.sin() * r_hat;
            let pr = sigma * w_init * r_hat;
            let scale = (pr.norm_squared() + w_init * w_init * pv.norm_squared()).sqrt();
            let (pr, pv) = (pr / scale, pv / scale);
            let norm_row = pr.norm_squared() + w_init * w_init * pv.norm_squared() - 1.0;
            // Arcs before the first coast: independent of the coast and burn durations.
            let mut y = crate::node::pack(&setup.r0, &setup.v0, &pr, &pv);
            let mut ok = true;
            for arc in &arcs[..first_coast] {
                let NdArc::Burn { fixed: Some(t), .. } = arc else { break };
                match arc.propagate(&y, *t, false) {
                    Ok(map) => y = map.y1,
                    Err(_) => {
                        ok = false;
                        break;
                    }
                }
            }
            if !ok {
                continue;
            }
            let mut best: Option<Candidate> = None;
            'fractions: for &fraction in &COAST_FRACTIONS[..n_fractions] {
                let mut y_k = y;
                let mut fixed_sq = norm_row * norm_row;
                for (k, arc) in arcs.iter().enumerate().take(m - 1).skip(first_coast) {
                    let t = match arc {
                        NdArc::Burn { fixed, .. } => fixed.unwrap_or(0.0),
                        NdArc::Coast(c) => c.duration(c.parameter(fraction * c.t_max)).0,
                    };
                    let Ok(map) = arc.propagate(&y_k, t, false) else { continue 'fractions };
                    y_k = map.y1;
                    if let NdArc::Coast(c) = arc {
                        let zc = c.parameter(fraction * c.t_max);
                        let sw = (1.0 + zc.sin()) * Shooting::h0(&y_k, arcs[k + 1].omega()).0;
                        fixed_sq += sw * sw;
                    }
                }
                ends.clear();
                // A failing node (depletion, zero primer) keeps the durations before it.
                let _ = final_burn.sweep(&y_k, t_step, N_DURATIONS, &mut ends);
                for (i, y_f) in ends.iter().enumerate() {
                    let t = mode.residual(&Shooting::terminal(y_f));
                    let score = (fixed_sq + t.norm_squared()).sqrt();
                    if score.is_finite() && best.as_ref().is_none_or(|b| score < b.score) {
                        let t_final = t_dep * 0.05 * (i + 1) as f64;
                        best = Some(Candidate { pr, pv, coast_fraction: fraction, t_final, score });
                    }
                }
            }
            if let Some(b) = best {
                out.push(b);
            }
        }
    }
    if out.is_empty() {
        return Err(ExoError::NonFinite { context: "every cold-start candidate" });
    }
    out.sort_by(|a, b| a.score.total_cmp(&b.score));
    Ok(out)
}

/// Warm start from `previous`, `elapsed_s` after its initial time.
pub(crate) fn warm_guess(
    setup: &Setup<'_>,
    previous: &ExoSolution,
    elapsed_s: f64,
) -> Result<(DVector<f64>, Vec<f64>), ExoError> {
    if !(elapsed_s.is_finite() && elapsed_s >= 0.0) {
        return Err(ExoError::InvalidInput { quantity: "elapsed_s", value: elapsed_s });
    }
    let u = setup.units;
    let arcs_prev = previous.arcs();
    // The new problem's arcs are the last m_new arcs of the previous solution; the elapsed time
    // must fall in the first of them (to within a microsecond at the boundaries, where the
    // caller has just staged or ignited).
    let m_new = setup.problem.arcs().len();
    if m_new > arcs_prev.len() {
        return Err(ExoError::WarmStartMismatch {
            warm_arcs: arcs_prev.len(),
            problem_arcs: m_new,
        });
    }
    let k0 = arcs_prev.len() - m_new;
    let a0 = &arcs_prev[k0];
    if elapsed_s < a0.start_time_s - BOUNDARY_TOL_S
        || elapsed_s > a0.start_time_s + a0.duration_s + BOUNDARY_TOL_S
    {
        let in_flight = arcs_prev
            .iter()
            .position(|a| a.start_time_s + a.duration_s > elapsed_s)
            .unwrap_or(arcs_prev.len() - 1);
        return Err(ExoError::WarmStartMismatch {
            warm_arcs: arcs_prev.len() - in_flight,
            problem_arcs: m_new,
        });
    }
    let into_nd = ((elapsed_s - a0.start_time_s) / u.time_s).max(0.0);
    let y0: Y = previous.starts[k0];
    let w0 = previous.arcs_nd[k0].omega();
    let (pr, pv) = crate::node::costate_at(w0, &block(&y0, 2), &block(&y0, 3), into_nd);
    let mut omegas: Vec<f64> = previous.arcs_nd[k0..].iter().map(|a| a.omega()).collect();
    // The arc in flight starts at the new state: its ω (eq. 4, mean of the end radii) is
    // re-predicted from the new start radius and the previous end radius, so that when the
    // end radius stays put (insertion at a fixed radius) the first ω pass is already
    // consistent and the solver needs no second pass.
    let r_end = if k0 + 1 < previous.starts.len() {
        block(&previous.starts[k0 + 1], 0).norm()
    } else {
        block(&previous.final_node, 0).norm()
    };
    let predicted = (0.5 * (setup.r0.norm() + r_end)).powf(-1.5);
    if predicted.is_finite() && predicted > 0.0 {
        omegas[0] = predicted;
    }
    let durations: Vec<f64> = previous.durations_nd[k0..]
        .iter()
        .enumerate()
        .map(|(i, d)| if i == 0 { (d - into_nd).max(0.0) } else { *d })
        .collect();
    let t_f = durations[m_new - 1].max(1e-6);
    // A dummy mode is not needed: only the layout and arcs are used here.
    let arcs = setup.arcs(&omegas, t_f);
    let layout = crate::shooting::Layout::new(&arcs);
    let mut z = DVector::zeros(layout.n);
    z.rows_mut(0, 3).copy_from(&pr);
    z.rows_mut(3, 3).copy_from(&pv);
    for k in 1..m_new {
        z.rows_mut(layout.node(k), 12).copy_from(&previous.starts[k0 + k]);
    }
    for (k, arc) in arcs.iter().enumerate() {
        if let (Some(col), crate::shooting::NdArc::Coast(c)) = (layout.coast_param[k], arc) {
            let lo = -std::f64::consts::FRAC_PI_2 + MIN_COAST_PARAM_OFFSET;
            z[col] = c.parameter(durations[k]).max(lo);
        }
    }
    z[layout.n - 1] = t_f;
    Ok((z, omegas))
}
