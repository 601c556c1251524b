//! The final time as an unknown of the Newton system: the fixed-t_f transcription E(Y; t_f) = 0
//! of [`crate::transcription`] bordered by the §6.1 final-time condition J(y_M) = J* (eq. 1:
//! J = 1/r_f − V_f²/2, the energy the fixed-t_f problem maximises), solved for (Y, t_f)
//! together by the Newton loop of [`crate::newton`] with **block elimination** (one extra
//! back-substitution) instead of the report's secant on t_f (§6.1 eqs. 8–9, [`crate::final_time`]),
//! which needs two or more complete fixed-t_f solves.
//!
//! # The system
//! ```text
//! E(Y, τ) = 0                        12(M+1) rows (eqs. 5–7 on the mesh of [t₀, τ])
//! g(Y)    = s (J(y_M) − J*) = 0      1 row,  s = Newton tolerance / energy tolerance
//! ```
//! τ = t_f (nd). Only the last phase piece [t_s, τ] (t_s: the last staging time before t_f, or
//! t₀) stretches with τ: t_k = t_s + (τ − t_s) w_k with fixed w_k ∈ [0, 1], the other nodes
//! are fixed (staging times stay on nodes, as in [`crate::transcription::Mesh`]). The scale s
//! makes ‖(E, g)‖₂ ≤ tolerance imply |J − J*| ≤ the energy tolerance of the secant search, so
//! both methods stop on the same conditions; the same equations are solved, so they find the
//! same extremal (test `bordered_and_secant_find_the_same_extremal`).
//!
//! # Jacobian and block elimination
//! ```text
//! [ A  b ] [dY]   [−E]     A = ∂E/∂Y (the banded block Jacobian),  b = ∂E/∂τ,
//! [ c  0 ] [dτ] = [−g]     c = ∂g/∂Y = s (−r_M/r_M³, −V_M) on the last node's (r, V)
//! ```
//! ∂E_k/∂τ = −(∂h_k/∂τ) f(t_k−½, ȳ_k) − h_k (∂t_k−½/∂τ) ∂f/∂t, with ∂h_k/∂τ = w_k − w_{k−1},
//! ∂t_k−½/∂τ = (w_k + w_{k−1})/2, and ∂f/∂t (through m(t), η(t): §4.6) by a central
//! difference in t ([`TIME_STEP_ND`]); E₀ and the terminal rows B_f do not depend on τ (the
//! target is fixed in the inertial plumbline frame). With z = A⁻¹b and w = −A⁻¹E:
//! dτ = (c·w + g)/(c·z), dY = w − z dτ. z is computed once per factorisation of A and kept with
//! the factors, so a chord step ([`crate::newton`]) still costs one residual and one
//! back-substitution. The step is shortened so that |dτ| ≤ `max_step_fraction` × the time to
//! go (the secant's limit) and τ stays beyond t_s.
//!
//! References: H. B. Keller, *Numerical Solution of Two Point Boundary Value Problems*, SIAM,
//! 1976 (unknown parameters appended to a BVP); W. Govaerts, *Numerical Methods for
//! Bifurcations of Dynamical Equilibria*, SIAM, 2000, ch. 3 (bordered systems, block
//! elimination).

use crate::costate::rhs_hinted;
use crate::dynamics::EndoModel;
use crate::newton::{Border, NewtonState, NewtonSystem};
use crate::transcription::{AlphaHints, FdSystem, JacobianMethod, Mesh, NY};
use ascent_modes::TerminalConditions;

/// Time step of the central difference ∂f/∂t (nd, ≈ 0.8 ms): m(t) is smooth inside a phase and
/// interval midpoints are far from staging times.
pub const TIME_STEP_ND: f64 = 1e-6;

/// The bordered free-final-time system (module doc). Unknowns (Y, τ), τ last.
pub(crate) struct FreeTimeSystem<'a, TC: TerminalConditions + ?Sized> {
    model: &'a EndoModel,
    x0: [f64; 6],
    terminal: &'a TC,
    /// Node times of the starting mesh (nd).
    base: Vec<f64>,
    /// Index of the node t_s where the stretched last piece starts.
    first_free: usize,
    /// ∂t_k/∂τ (0 for k ≤ `first_free`).
    weights: Vec<f64>,
    target_energy_nd: f64,
    energy_scale: f64,
    max_step_fraction: f64,
    /// α-root hints of the residual evaluations ([`crate::transcription::AlphaHints`]).
    hints: AlphaHints,
}

impl<'a, TC: TerminalConditions + ?Sized> FreeTimeSystem<'a, TC> {
    /// The system on `mesh` (its final node is the starting τ). `energy_scale` = s (module doc).
    pub(crate) fn new(
        model: &'a EndoModel,
        x0: [f64; 6],
        terminal: &'a TC,
        mesh: &Mesh,
        target_energy_nd: f64,
        energy_scale: f64,
        max_step_fraction: f64,
        hints: Vec<Option<crate::control::AlphaHint>>,
    ) -> Self {
        let base = mesh.times_nd().to_vec();
        let m = base.len() - 1;
        let (t0, tf) = (base[0], base[m]);
        let sc = model.scales();
        // The last staging time inside (t0, tf) is a node (Mesh::new); the piece after it stretches.
        let t_stage = model
            .staging_times_s()
            .into_iter()
            .map(|s| sc.nd_time(s))
            .filter(|&s| s > t0 && s < tf)
            .fold(t0, f64::max);
        let first_free = (0..m)
            .min_by(|&a, &b| (base[a] - t_stage).abs().total_cmp(&(base[b] - t_stage).abs()))
            .unwrap_or(0);
        let t_s = base[first_free];
        let weights = base
            .iter()
            .enumerate()
            .map(|(k, &t)| if k <= first_free { 0.0 } else { (t - t_s) / (tf - t_s) })
            .collect();
        Self {
            model,
            x0,
            terminal,
            base,
            first_free,
            weights,
            target_energy_nd,
            energy_scale,
            max_step_fraction,
            hints: if hints.len() == m { AlphaHints::from_vec(hints) } else { AlphaHints::new(m) },
        }
    }

    fn n_y(&self) -> usize {
        NY * self.base.len()
    }

    /// The fixed-t_f system on `mesh` (one of [`Self::mesh_at`]), with this system's α hints.
    fn fd_system<'s>(&'s self, mesh: &'s Mesh) -> FdSystem<'s, TC> {
        FdSystem {
            model: self.model,
            mesh,
            x0: self.x0,
            terminal: self.terminal,
            alpha_hints: Some(&self.hints),
        }
    }

    fn t_s(&self) -> f64 {
        self.base[self.first_free]
    }

    /// The α hints of the last residual evaluation, one per interval.
    pub(crate) fn hints(&self) -> Vec<Option<crate::control::AlphaHint>> {
        self.hints.to_vec()
    }

    /// The mesh for final time τ (nd), `None` unless τ is finite and beyond t_s.
    pub(crate) fn mesh_at(&self, tau: f64) -> Option<Mesh> {
        let t_s = self.t_s();
        if !(tau.is_finite() && tau > t_s) {
            return None;
        }
        let t = self
            .base
            .iter()
            .zip(&self.weights)
            .enumerate()
            .map(|(k, (&b, &w))| if k <= self.first_free { b } else { t_s + (tau - t_s) * w })
            .collect();
        Some(Mesh::from_times_nd(t))
    }

    /// ∂g/∂(r_M, V_M) at Y.
    fn energy_row(&self, y: &[f64]) -> [f64; 6] {
        let m = self.base.len() - 1;
        let yf = &y[NY * m..NY * m + 6];
        let r = (yf[0] * yf[0] + yf[1] * yf[1] + yf[2] * yf[2]).sqrt();
        let r3 = r * r * r;
        let s = self.energy_scale;
        [-s * yf[0] / r3, -s * yf[1] / r3, -s * yf[2] / r3, -s * yf[3], -s * yf[4], -s * yf[5]]
    }

    /// The column b = ∂E/∂τ at (Y, τ) (module doc), `None` for an invalid τ.
    #[cfg(test)]
    pub(crate) fn time_column(&self, y: &[f64]) -> Option<Vec<f64>> {
        self.time_column_with(y, None)
    }

    /// [`Self::time_column`] with f at the interval midpoints already known (`rates`, one per
    /// interval, from [`FdSystem::jacobian_and_midpoint_rates`] at the same Y and τ): two
    /// evaluations of f per interval instead of three.
    fn time_column_with(&self, y: &[f64], rates: Option<&[[f64; NY]]>) -> Option<Vec<f64>> {
        let n = self.n_y();
        let mesh = self.mesh_at(*y.get(n)?)?;
        let t = mesh.times_nd();
        let rates = rates.filter(|r| r.len() + 1 == t.len());
        let mut b = vec![0.0; n];
        for k in self.first_free + 1..t.len() {
            let tm = 0.5 * (t[k - 1] + t[k]);
            let h = t[k] - t[k - 1];
            let dh = self.weights[k] - self.weights[k - 1];
            let dtm = 0.5 * (self.weights[k] + self.weights[k - 1]);
            let ym: [f64; NY] =
                std::array::from_fn(|i| 0.5 * (y[NY * (k - 1) + i] + y[NY * k + i]));
            let hint = self.hints.get(k - 1);
            let f = match rates {
                Some(r) => r[k - 1],
                None => rhs_hinted(self.model, tm, &ym, hint.as_ref()).dy,
            };
            let fp = rhs_hinted(self.model, tm + TIME_STEP_ND, &ym, hint.as_ref()).dy;
            let fm = rhs_hinted(self.model, tm - TIME_STEP_ND, &ym, hint.as_ref()).dy;
            for i in 0..NY {
                let ft = (fp[i] - fm[i]) / (2.0 * TIME_STEP_ND);
                b[6 + NY * (k - 1) + i] = -dh * f[i] - h * dtm * ft;
            }
        }
        Some(b)
    }

    /// The border (z = A⁻¹b, c, c·z) at (Y, τ) with the factors of A in `state`.
    pub(crate) fn border(&self, y: &[f64], state: &NewtonState) -> Option<Border> {
        self.border_with(y, state, None)
    }

    /// [`Self::border`] with f at the midpoints known ([`Self::time_column_with`]).
    fn border_with(
        &self,
        y: &[f64],
        state: &NewtonState,
        rates: Option<&[[f64; NY]]>,
    ) -> Option<Border> {
        let mut z = self.time_column_with(y, rates)?;
        state.solver.solve_factored(&mut z).ok()?;
        let m = self.base.len() - 1;
        let c = self.energy_row(y);
        let cz: f64 = (0..6).map(|i| c[i] * z[NY * m + i]).sum();
        (cz.is_finite() && cz != 0.0 && z.iter().all(|v| v.is_finite())).then_some(Border {
            z,
            c,
            cz,
        })
    }
}

impl<TC: TerminalConditions + ?Sized> NewtonSystem for FreeTimeSystem<'_, TC> {
    fn n_unknowns(&self) -> usize {
        self.n_y() + 1
    }

    fn residual(&self, y: &[f64], out: &mut [f64]) {
        let n = self.n_y();
        let mesh = match (y.len() == n + 1 && out.len() == n + 1, y.get(n)) {
            (true, Some(&tau)) => self.mesh_at(tau),
            _ => None,
        };
        let Some(mesh) = mesh else {
            out.fill(f64::NAN);
            return;
        };
        let sys = self.fd_system(&mesh);
        sys.residual(&y[..n], &mut out[..n]);
        let m = self.base.len() - 1;
        let yf = &y[NY * m..NY * m + 6];
        let r = (yf[0] * yf[0] + yf[1] * yf[1] + yf[2] * yf[2]).sqrt();
        let v2 = yf[3] * yf[3] + yf[4] * yf[4] + yf[5] * yf[5];
        out[n] = self.energy_scale * (1.0 / r - 0.5 * v2 - self.target_energy_nd);
    }

    fn factorize(&self, y: &[f64], method: JacobianMethod, state: &mut NewtonState) -> bool {
        let n = self.n_y();
        let Some(mesh) = self.mesh_at(y[n]) else { return false };
        let sys = self.fd_system(&mesh);
        let (jac, rates) = sys.jacobian_and_midpoint_rates(&y[..n], method);
        if state.solver.factorize(&jac).is_err() {
            return false;
        }
        state.border = self.border_with(y, state, Some(&rates));
        state.border.is_some()
    }

    fn solve_factored(&self, y: &[f64], state: &mut NewtonState, d: &mut [f64]) -> bool {
        let n = self.n_y();
        if state.border.is_none() {
            // Factors of A without a border (a fixed-t_f solve, or an earlier cycle's secant).
            state.border = self.border(y, state);
        }
        let Some(b) = state.border.as_ref() else { return false };
        if state.solver.solve_factored(&mut d[..n]).is_err() {
            return false;
        }
        let m = self.base.len() - 1;
        let cw: f64 = (0..6).map(|i| b.c[i] * d[NY * m + i]).sum();
        let dtau = (cw - d[n]) / b.cz;
        for (di, zi) in d[..n].iter_mut().zip(&b.z) {
            *di -= zi * dtau;
        }
        d[n] = dtau;
        dtau.is_finite()
    }

    fn max_step(&self, y: &[f64], d: &[f64]) -> f64 {
        let n = self.n_y();
        let (tau, dtau) = (y[n], d[n]);
        let limit = (self.max_step_fraction * (tau - self.base[0])).min(0.5 * (tau - self.t_s()));
        if dtau.abs() > limit { limit.max(0.0) / dtau.abs() } else { 1.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::{
        COLD_GUESS, T_F_GUESS_S, X33Mission, target_energy_nd, vacuum_guess, x33_cold_solution,
        x33_problem,
    };
    use crate::final_time::{FinalTimeMethod, FinalTimeOptions, Start, solve_free_final_time};
    use crate::newton::NewtonSystem;

    /// The analytic t_f column ∂E/∂τ equals the central difference of the residual in τ, and
    /// only the stretched rows are non-zero.
    #[test]
    fn time_column_matches_difference_of_residual() {
        /// Relative agreement: the difference step 1e-6 nd and the f_t difference inside.
        const REL_TOL: f64 = 1e-5;
        let (model, tc, init) = x33_problem(X33Mission::I51_6).unwrap();
        let mut opts = FinalTimeOptions::auto(30);
        opts.cold_method = FinalTimeMethod::Secant;
        let sol = x33_cold_solution(&model, &init, tc.as_ref(), &opts).unwrap();
        let sys = FreeTimeSystem::new(
            &model,
            init.nd(&model),
            tc.as_ref(),
            &sol.mesh,
            target_energy_nd(),
            1.0,
            0.2,
            Vec::new(),
        );
        let mut y = sol.y.clone();
        let tau = *sol.mesh.times_nd().last().unwrap();
        y.push(tau);
        let b = sys.time_column(&y).unwrap();
        let n = y.len();
        let d = 1e-6;
        let (mut ep, mut em) = (vec![0.0; n], vec![0.0; n]);
        y[n - 1] = tau + d;
        sys.residual(&y, &mut ep);
        y[n - 1] = tau - d;
        sys.residual(&y, &mut em);
        let scale = b.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let err =
            (0..n - 1).map(|i| ((ep[i] - em[i]) / (2.0 * d) - b[i]).abs()).fold(0.0, f64::max);
        assert!(scale > 0.0 && err < REL_TOL * scale, "column error {err:e} of {scale:e}");
        assert!(b[..6].iter().all(|&v| v == 0.0), "E0 rows depend on t_f");
        assert!(b[n - 7..].iter().all(|&v| v == 0.0), "terminal rows depend on t_f");
    }

    /// One warm 30-node cycle (from the cold solution and from a warm solution at 100 s, state
    /// 1 s later): the bordered Newton run and the report's secant, both at tight tolerances,
    /// give the same t_f (< 1 ms), final state (< 1 mm, < 1 mm/s) and command (< 1 µrad); the
    /// bordered run needs fewer residual evaluations.
    #[test]
    fn bordered_and_secant_find_the_same_extremal() {
        /// Solver tolerances of the comparison (nd): 1e-11 ≈ 0.06 mm in length.
        const TIGHT_ND: f64 = 1e-11;
        let (model, tc, init) = x33_problem(X33Mission::I51_6).unwrap();
        let opts = |method| {
            let mut o = FinalTimeOptions::auto(30);
            o.warm_method = method;
            o.energy_tolerance_nd = TIGHT_ND;
            o.continuation.newton.tolerance = TIGHT_ND;
            o.continuation.newton.acceptable_tolerance = TIGHT_ND;
            o
        };
        let solve = |s: &crate::InitialState, tf: f64, start: Start<'_>, method| {
            solve_free_final_time(
                &model,
                s,
                tc.as_ref(),
                target_energy_nd(),
                tf,
                start,
                &opts(method),
            )
            .unwrap()
        };
        let guess = vacuum_guess(COLD_GUESS.0, COLD_GUESS.1);
        let cold = solve(&init, T_F_GUESS_S, Start::Cold(&guess), FinalTimeMethod::Secant);
        let at100 = solve(
            &cold.interpolated_state(100.0),
            cold.final_time_s(),
            Start::Warm(&cold),
            FinalTimeMethod::Secant,
        );
        for prev in [&cold, &at100] {
            let next = prev.interpolated_state(prev.nodes[0].time_s + 1.0);
            let tf = prev.final_time_s();
            let sec = solve(&next, tf, Start::Warm(prev), FinalTimeMethod::Secant);
            let bor = solve(&next, tf, Start::Warm(prev), FinalTimeMethod::Bordered);
            let (a, b) = (sec.nodes.last().unwrap(), bor.nodes.last().unwrap());
            let dt = (sec.final_time_s() - bor.final_time_s()).abs();
            let dr = (a.position_m - b.position_m).norm();
            let dv = (a.velocity_m_s - b.velocity_m_s).norm();
            let ang = sec.command().one_b.dot(&bor.command().one_b).clamp(-1.0, 1.0).acos();
            println!(
                "t = {:.0} s: |dt_f| {dt:e} s, |dr_f| {dr:e} m, |dV_f| {dv:e} m/s, command {ang:e} rad; \
                 residuals secant {} bordered {}",
                next.time_s, sec.counters.residual_evals, bor.counters.residual_evals
            );
            assert!(dt < 1e-3 && dr < 1e-3 && dv < 1e-3 && ang < 1e-6, "different extremals");
            assert_eq!(bor.counters.final_time_fallbacks, 0);
            assert!(bor.counters.residual_evals < sec.counters.residual_evals);
        }
    }

    /// A bordered run from the cold continuation at the guessed t_f (not the default there):
    /// whether it converges or falls back to the secant, the result is the secant's extremal.
    #[test]
    fn cold_bordered_start_falls_back_to_the_same_extremal() {
        let (model, tc, init) = x33_problem(X33Mission::I51_6).unwrap();
        let guess = vacuum_guess(COLD_GUESS.0, COLD_GUESS.1);
        let solve = |method| {
            let mut o = FinalTimeOptions::auto(30);
            o.cold_method = method;
            solve_free_final_time(
                &model,
                &init,
                tc.as_ref(),
                target_energy_nd(),
                T_F_GUESS_S,
                Start::Cold(&guess),
                &o,
            )
            .unwrap()
        };
        let sec = solve(FinalTimeMethod::Secant);
        let bor = solve(FinalTimeMethod::Bordered);
        println!("cold: secant {:?}; bordered {:?}", sec.counters, bor.counters);
        assert!((sec.final_time_s() - bor.final_time_s()).abs() < 1e-3);
        let (a, b) = (sec.nodes.last().unwrap(), bor.nodes.last().unwrap());
        // Both meet ‖E‖ ≤ 1e-9 nd (≈ 6 mm in length).
        assert!((a.position_m - b.position_m).norm() < 1e-2);
    }

    /// A two-stage vehicle (3 t dropped at 150 s): a warm cycle before staging (the stretched
    /// piece starts at the staging node, which stays a node) and one after it (the whole mesh
    /// stretches) give the secant's extremal.
    #[test]
    fn bordered_two_stage_warm_cycles_match_the_secant() {
        use crate::testkit::*;
        let (_, _, north) = ksc();
        let staging_s = 150.0;
        let model = x33_two_stage_model(staging_s, 3000.0);
        let tc = ascent_modes::FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
        let j_star = crate::final_time::target_energy_nd(r_star(), 1.0 / r_star().sqrt());
        let init = initial_state();
        let solve = |s: &crate::InitialState, tf: f64, start: Start<'_>, method| {
            let mut o = FinalTimeOptions::auto(40);
            o.warm_method = method;
            solve_free_final_time(&model, s, &tc, j_star, tf, start, &o).unwrap()
        };
        let cold = solve(&init, 340.0, Start::Cold(&cold_guess()), FinalTimeMethod::Secant);
        for t in [100.0, 200.0] {
            let next = cold.interpolated_state(t);
            let tf = cold.final_time_s();
            let sec = solve(&next, tf, Start::Warm(&cold), FinalTimeMethod::Secant);
            let bor = solve(&next, tf, Start::Warm(&cold), FinalTimeMethod::Bordered);
            assert_eq!(bor.counters.final_time_fallbacks, 0, "t = {t}: bordered run failed");
            let dt = (sec.final_time_s() - bor.final_time_s()).abs();
            let (a, b) = (sec.nodes.last().unwrap(), bor.nodes.last().unwrap());
            let dr = (a.position_m - b.position_m).norm();
            println!("two-stage, t = {t} s: |dt_f| {dt:e} s, |dr_f| {dr:e} m, {:?}", bor.counters);
            // Both meet ‖E‖ ≤ 1e-9 nd (≈ 6 mm) and |J − J*| ≤ 1e-9.
            assert!(dt < 1e-3 && dr < 1e-2, "t = {t}: different extremals");
            if t < staging_s {
                let on_node = bor.nodes.iter().any(|n| (n.time_s - staging_s).abs() < 1e-9);
                assert!(on_node, "staging time is not a node of the bordered solution");
            }
        }
    }

    /// Through a wind profile with the closed loop's settings (AD Jacobian, Newton tolerance
    /// 1e-10 with stalls accepted at 1e-7, energy tolerance 1e-7: `ascent-sim` `setup::endo`):
    /// 12 chained warm cycles (10 s apart, each from the bordered solution), solved by both
    /// methods from the same previous solution, agree in t_f and final state, without fallback.
    #[test]
    fn bordered_and_secant_agree_in_wind_with_closed_loop_settings() {
        use crate::testkit::*;
        let model = x33_model_full(LAUNCH_MASS_KG, Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT), true);
        let (_, _, north) = ksc();
        let tc = ascent_modes::FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
        let j_star = crate::final_time::target_energy_nd(r_star(), 1.0 / r_star().sqrt());
        let opts = |method| {
            let mut o = FinalTimeOptions::auto(30);
            o.warm_method = method;
            o.continuation.newton.jacobian = crate::JacobianMethod::ForwardAd;
            o.continuation.newton.tolerance = 1e-10;
            o.continuation.newton.acceptable_tolerance = 1e-7;
            o.energy_tolerance_nd = 1e-7;
            o
        };
        let solve = |s: &crate::InitialState, tf: f64, start: Start<'_>, method| {
            solve_free_final_time(&model, s, &tc, j_star, tf, start, &opts(method)).unwrap()
        };
        let init = initial_state();
        let mut prev =
            solve(&init, T_F_GUESS_S, Start::Cold(&cold_guess()), FinalTimeMethod::Secant);
        let (mut worst_dt, mut worst_dr) = (0.0_f64, 0.0_f64);
        for _ in 0..12 {
            let next = prev.interpolated_state(prev.nodes[0].time_s + 10.0);
            let tf = prev.final_time_s();
            let sec = solve(&next, tf, Start::Warm(&prev), FinalTimeMethod::Secant);
            let bor = solve(&next, tf, Start::Warm(&prev), FinalTimeMethod::Bordered);
            assert_eq!(bor.counters.final_time_fallbacks, 0, "t = {}: fallback", next.time_s);
            let (a, b) = (sec.nodes.last().unwrap(), bor.nodes.last().unwrap());
            worst_dt = worst_dt.max((sec.final_time_s() - bor.final_time_s()).abs());
            worst_dr = worst_dr.max((a.position_m - b.position_m).norm());
            prev = bor;
        }
        println!("wind, 12 cycles: max |dt_f| {worst_dt:e} s, max |dr_f| {worst_dr:e} m");
        // |J − J*| ≤ 1e-7 allows δt_f ≈ 1e-7/H ≈ 0.1 ms; ‖E‖ ≤ 1e-7 ≈ 0.6 m in length.
        assert!(worst_dt < 1e-3 && worst_dr < 1.0, "different extremals");
    }
}
