//! The guidance solution: node times, states, costates and controls (1_b, α, throttle, q, qα),
//! the guidance command (first node), termination and counters; and the warm-start re-mesh of
//! a previous solution onto a new [t₀, t_f] (closed-loop cycles).

use crate::control::{AlphaHint, AlphaStatus, optimal_control};
use crate::costate::rhs;
use crate::dynamics::EndoModel;
use crate::error::EndoError;
use crate::linear::BandedSolver;
use crate::newton::NewtonReport;
use crate::transcription::{Mesh, MeshGrading, NY};
use nalgebra::Vector3;

/// One node of the solution, SI except the costates (nd, §4.4 scaling).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeSolution {
    /// Mission time, s.
    pub time_s: f64,
    /// Position (plumbline frame, from the Earth's centre), m.
    pub position_m: Vector3<f64>,
    /// Inertial velocity, m/s.
    pub velocity_m_s: Vector3<f64>,
    /// Position costate p_r (nd).
    pub p_r: Vector3<f64>,
    /// Velocity costate (primer vector) p_V (nd).
    pub p_v: Vector3<f64>,
    /// Optimal body axis 1_b (unit).
    pub one_b: Vector3<f64>,
    /// Total angle of attack α, rad.
    pub alpha_rad: f64,
    /// How α was obtained.
    pub alpha_status: AlphaStatus,
    /// Prescribed throttle η.
    pub throttle: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Dynamic pressure q (with the model's ε), Pa.
    pub q_pa: f64,
    /// q·α, Pa·rad.
    pub q_alpha_pa_rad: f64,
    /// Thrust acceleration, m/s².
    pub thrust_accel_m_s2: f64,
}

/// The attitude and throttle command: the first node of the solution (§4.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceCommand {
    /// Commanded body axis 1_b (plumbline frame).
    pub one_b: Vector3<f64>,
    /// Commanded throttle η.
    pub throttle: f64,
}

/// Counters of a complete solve (continuation and/or final-time search).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveCounters {
    /// Continuation steps (ε values solved, including retries after halving).
    pub epsilon_steps: usize,
    /// Halvings of the ε step.
    pub epsilon_halvings: usize,
    /// Total Newton iterations.
    pub newton_iterations: usize,
    /// Total residual evaluations.
    pub residual_evals: usize,
    /// Final-time secant iterations (0 for a fixed-t_f solve, and when the bordered Newton
    /// run found t_f, [`crate::FinalTimeMethod::Bordered`]).
    pub final_time_iterations: usize,
    /// Bordered free-t_f runs that failed and were followed by the secant
    /// ([`crate::FinalTimeMethod`]).
    pub final_time_fallbacks: usize,
    /// Total Jacobian evaluations (= factorisations; fewer than the iterations with chord
    /// Newton, [`crate::NewtonOptions::chord_contraction`]).
    pub jacobian_evals: usize,
    /// Total line-search halvings of σ (§5.2 eq. 11).
    pub halvings: usize,
}

/// A converged endo solution.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Nodes t₀ … t_M.
    pub nodes: Vec<NodeSolution>,
    /// The Newton report of the last solve.
    pub newton: NewtonReport,
    /// Counters over the whole solve.
    pub counters: SolveCounters,
    /// H(t_f) (nd), used by eq. (9) of §6.1.
    pub final_hamiltonian_nd: f64,
    /// J = 1/r_f − V_f²/2 (nd, §6.1 eq. 1).
    pub final_energy_nd: f64,
    /// The unknown vector Y (nd) and the mesh, for warm starts.
    pub(crate) y: Vec<f64>,
    pub(crate) mesh: Mesh,
    /// The banded LU factors of the last Jacobian of the solve, for chord steps in the next
    /// guidance cycle ([`crate::newton`], [`crate::final_time`]).
    pub(crate) factors: Option<KeptFactors>,
    /// The α roots of the last residual at each interval midpoint (empty if not kept): hints
    /// for the node table and the next cycle's first residual ([`crate::control`]).
    pub(crate) alpha_hints: Vec<Option<AlphaHint>>,
}

/// LU factors carried by a [`Solution`], with the border of the free-t_f system if the last
/// solve was bordered ([`crate::bordered`]) (Debug prints the kind only).
#[derive(Clone)]
pub(crate) struct KeptFactors {
    pub(crate) lu: std::sync::Arc<BandedSolver>,
    pub(crate) border: Option<crate::newton::Border>,
}

impl std::fmt::Debug for KeptFactors {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("KeptFactors(banded LU)")
    }
}

impl Solution {
    /// Builds the solution from a converged Y.
    pub(crate) fn from_y(
        model: &EndoModel,
        mesh: Mesh,
        y: Vec<f64>,
        newton: NewtonReport,
        counters: SolveCounters,
    ) -> Self {
        let mut s = Self::from_y_partial(model, mesh, y, newton, counters);
        s.complete_nodes(model);
        s
    }

    /// The solution without its node table (`nodes` empty): only J and H(t_f), which is all
    /// an intermediate t_f of the secant search needs (§6.1); [`Self::complete_nodes`] adds
    /// the nodes. Saves M + 1 evaluations of f per discarded t_f.
    pub(crate) fn from_y_partial(
        model: &EndoModel,
        mesh: Mesh,
        y: Vec<f64>,
        newton: NewtonReport,
        counters: SolveCounters,
    ) -> Self {
        let t_nd = mesh.times_nd();
        let m = t_nd.len() - 1;
        let yf: [f64; NY] = std::array::from_fn(|i| y[NY * m + i]);
        // The phase of the last interval (as in `complete_nodes`).
        let h_final = rhs(model, t_nd[m] - 1e-12, &yf).hamiltonian;
        let rf = Vector3::new(yf[0], yf[1], yf[2]).norm();
        let vf2 = Vector3::new(yf[3], yf[4], yf[5]).norm_squared();
        Self {
            nodes: Vec::new(),
            newton,
            counters,
            final_hamiltonian_nd: h_final,
            final_energy_nd: 1.0 / rf - 0.5 * vf2,
            y,
            mesh,
            factors: None,
            alpha_hints: Vec::new(),
        }
    }

    /// Fills the node table (states, costates, controls, mass, q) from Y.
    pub(crate) fn complete_nodes(&mut self, model: &EndoModel) {
        let (mesh, y) = (&self.mesh, &self.y);
        let sc = model.scales();
        let mut nodes = Vec::with_capacity(mesh.times_nd().len());
        let t_nd = mesh.times_nd();
        let m = t_nd.len() - 1;
        for (k, &t) in t_nd.iter().enumerate() {
            let yk: [f64; NY] = std::array::from_fn(|i| y[NY * k + i]);
            // Evaluate the phase of the interval the node starts (the last node: the one it ends).
            let t_eval = if k == m { t - 1e-12 } else { t + 1e-12 };
            // Only the control is needed (not the costate rates of `rhs`); its α root starts
            // from the last residual's root at the adjacent midpoint, if kept.
            let v3 = |i: usize| crate::dual::V3([yk[i], yk[i + 1], yk[i + 2]]);
            let hint = self.alpha_hints.get(k.min(m - 1)).copied().flatten();
            let ctrl = optimal_control(model, t_eval, &v3(0), &v3(3), &v3(9), hint.as_ref());
            let env = model.environment(
                t_eval,
                &crate::dual::V3([yk[0], yk[1], yk[2]]),
                &crate::dual::V3([yk[3], yk[4], yk[5]]),
            );
            let t_s = sc.dim_time(t);
            let (mass, eta, _) = model.mass_throttle(sc.dim_time(t_eval));
            nodes.push(NodeSolution {
                time_s: t_s,
                position_m: Vector3::new(yk[0], yk[1], yk[2]) * sc.length_m(),
                velocity_m_s: Vector3::new(yk[3], yk[4], yk[5]) * sc.speed_m_s(),
                p_r: Vector3::new(yk[6], yk[7], yk[8]),
                p_v: Vector3::new(yk[9], yk[10], yk[11]),
                one_b: ctrl.one_b.re(),
                alpha_rad: ctrl.alpha,
                alpha_status: ctrl.status,
                throttle: eta,
                mass_kg: mass,
                q_pa: env.q_pa,
                q_alpha_pa_rad: env.q_pa * ctrl.alpha,
                thrust_accel_m_s2: env.thrust * sc.accel_m_s2(),
            });
        }
        self.nodes = nodes;
    }

    /// The guidance command (first node's 1_b and throttle).
    pub fn command(&self) -> GuidanceCommand {
        let n = &self.nodes[0];
        GuidanceCommand { one_b: n.one_b, throttle: n.throttle }
    }

    /// The planned state at mission time `t_s`, linearly interpolated between the nodes
    /// (clamped to the first and last interval), as an [`InitialState`](crate::InitialState)
    /// for the next solve (benches, examples and the link's start that stand in for a
    /// simulator).
    pub fn interpolated_state(&self, t_s: f64) -> crate::continuation::InitialState {
        let n = &self.nodes;
        let j = n.partition_point(|x| x.time_s <= t_s).clamp(1, n.len().max(2) - 1);
        let (a, b) = (&n[j - 1], &n[j]);
        let w = (t_s - a.time_s) / (b.time_s - a.time_s);
        crate::continuation::InitialState {
            time_s: t_s,
            position_m: a.position_m * (1.0 - w) + b.position_m * w,
            velocity_m_s: a.velocity_m_s * (1.0 - w) + b.velocity_m_s * w,
        }
    }

    /// The state at mission time `t_s` (≥ the first node's time) reached by flying this
    /// solution from its first node with `model`'s dynamics (eq. 10, [`crate::costate::state_acceleration_m_s2`])
    /// and the nodes' 1_b linearly interpolated (normalised), classical RK4 with 10 ms steps:
    /// the state a simulator flying the plan without disturbances reaches, for benches and
    /// examples of the next guidance cycle ([`Self::interpolated_state`] interpolates the nodes
    /// instead and is off by metres and m/s inside long intervals).
    pub fn flown_state(&self, model: &EndoModel, t_s: f64) -> crate::continuation::InitialState {
        let n = &self.nodes;
        let t0 = n[0].time_s;
        let one_b = |t: f64| {
            let j = n.partition_point(|x| x.time_s <= t).clamp(1, n.len().max(2) - 1);
            let (a, b) = (&n[j - 1], &n[j]);
            let w = ((t - a.time_s) / (b.time_s - a.time_s)).clamp(0.0, 1.0);
            (a.one_b * (1.0 - w) + b.one_b * w).normalize()
        };
        let acc = |t: f64, r: &Vector3<f64>, v: &Vector3<f64>| {
            crate::costate::state_acceleration_m_s2(model, t, r, v, &one_b(t))
        };
        let steps = ((t_s - t0) / 0.01).ceil().max(0.0) as usize;
        let h = if steps > 0 { (t_s - t0) / steps as f64 } else { 0.0 };
        let (mut r, mut v) = (n[0].position_m, n[0].velocity_m_s);
        for k in 0..steps {
            let t = t0 + h * k as f64;
            let a1 = acc(t, &r, &v);
            let (r2, v2) = (r + v * (0.5 * h), v + a1 * (0.5 * h));
            let a2 = acc(t + 0.5 * h, &r2, &v2);
            let (r3, v3) = (r + v2 * (0.5 * h), v + a2 * (0.5 * h));
            let a3 = acc(t + 0.5 * h, &r3, &v3);
            let (r4, v4) = (r + v3 * h, v + a3 * h);
            let a4 = acc(t + h, &r4, &v4);
            r += (v + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
            v += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
        }
        crate::continuation::InitialState { time_s: t_s, position_m: r, velocity_m_s: v }
    }

    /// Final time t_f, s.
    pub fn final_time_s(&self) -> f64 {
        self.nodes.last().map_or(f64::NAN, |n| n.time_s)
    }

    /// Final mass, kg.
    pub fn final_mass_kg(&self) -> f64 {
        self.nodes.last().map_or(f64::NAN, |n| n.mass_kg)
    }

    /// The nd unknown vector Y = (y₀ … y_M).
    pub fn unknowns_nd(&self) -> &[f64] {
        &self.y
    }

    /// Re-meshes this solution onto [t0_s, tf_s] with `n_intervals` intervals (warm start of
    /// the next guidance cycle or of the next t_f of the secant search). Times in the last
    /// phase are stretched linearly so that the old final node maps onto the new one; earlier
    /// times keep their absolute value; y is interpolated linearly in time (clamped at the
    /// ends).
    pub fn remesh(
        &self,
        model: &EndoModel,
        t0_s: f64,
        tf_s: f64,
        n_intervals: usize,
    ) -> Result<(Mesh, Vec<f64>), EndoError> {
        self.remesh_graded(model, t0_s, tf_s, n_intervals, None)
    }

    /// As [`Self::remesh`] onto a mesh with the node density of `grading` ([`Mesh::graded`]).
    pub fn remesh_graded(
        &self,
        model: &EndoModel,
        t0_s: f64,
        tf_s: f64,
        n_intervals: usize,
        grading: Option<&MeshGrading>,
    ) -> Result<(Mesh, Vec<f64>), EndoError> {
        let mesh = Mesh::graded(model, t0_s, tf_s, n_intervals, grading)?;
        let old_t = self.mesh.times_nd();
        let mut y = Vec::with_capacity(NY * (mesh.n_intervals() + 1));
        for &t in mesh.times_nd() {
            let to = self.old_time(model, t0_s, tf_s, t);
            let j = old_t.partition_point(|&s| s <= to).clamp(1, old_t.len() - 1);
            let (ta, tb) = (old_t[j - 1], old_t[j]);
            let w = if tb > ta { (to - ta) / (tb - ta) } else { 0.0 };
            for i in 0..NY {
                y.push((1.0 - w) * self.y[NY * (j - 1) + i] + w * self.y[NY * j + i]);
            }
        }
        Ok((mesh, y))
    }

    /// The time of this solution that nd time `t` of a re-mesh onto [t0_s, tf_s] maps to
    /// ([`Self::remesh`]: the last phase stretched, clamped to this solution's interval).
    fn old_time(&self, model: &EndoModel, t0_s: f64, tf_s: f64, t: f64) -> f64 {
        let sc = model.scales();
        let old_t = self.mesh.times_nd();
        let old_tf = *old_t.last().unwrap_or(&0.0);
        let new_tf = sc.nd_time(tf_s);
        let last_start = model
            .staging_times_s()
            .last()
            .map_or(sc.nd_time(t0_s), |&s| sc.nd_time(s).max(sc.nd_time(t0_s)));
        let to = if t > last_start && new_tf > last_start {
            last_start + (t - last_start) * (old_tf - last_start) / (new_tf - last_start)
        } else {
            t
        };
        to.clamp(old_t[0], old_tf)
    }

    /// The kept α hints mapped onto the intervals of `mesh`, a re-mesh of this solution onto
    /// [t0_s, tf_s]: each new midpoint takes the hint of the old interval it maps into (all
    /// `None` if none were kept).
    pub(crate) fn remesh_hints(
        &self,
        model: &EndoModel,
        t0_s: f64,
        tf_s: f64,
        mesh: &Mesh,
    ) -> Vec<Option<AlphaHint>> {
        let old_t = self.mesh.times_nd();
        let t = mesh.times_nd();
        (1..t.len())
            .map(|k| {
                if self.alpha_hints.len() + 1 != old_t.len() {
                    return None;
                }
                let to = self.old_time(model, t0_s, tf_s, 0.5 * (t[k - 1] + t[k]));
                let j = old_t.partition_point(|&s| s <= to).clamp(1, old_t.len() - 1);
                self.alpha_hints[j - 1]
            })
            .collect()
    }
}
