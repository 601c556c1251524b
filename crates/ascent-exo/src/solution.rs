//! The public result of an exo-atmospheric solve: arcs and durations, the commanded thrust
//! direction (primer-vector direction) as a function of time, the open-loop trajectory at any
//! time, insertion state and mass, and the solver's termination data. SI at the boundary.

use crate::dogleg::Termination;
use crate::node::{Y, block, costate_at};
use crate::shooting::NdArc;
use crate::units::Units;
use nalgebra::{DVector, Vector3};

/// Kind of a solved arc.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArcKind {
    /// Powered arc (thrust along the primer vector).
    Burn,
    /// Unpowered arc.
    Coast,
}

/// One arc of the solved trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcSolution {
    /// Burn or coast.
    pub kind: ArcKind,
    /// Start time, s past the problem's initial time.
    pub start_time_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Mass at the arc start (after any jettison), kg.
    pub start_mass_kg: f64,
    /// Mass at the arc end, kg.
    pub end_mass_kg: f64,
    /// Reference radius r̄ of the arc's linear gravity (§7.3 eq. 4), m: ω = √(μ/r̄³).
    pub reference_radius_m: f64,
}

/// A point of the open-loop trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryPoint {
    /// Time, s past the problem's initial time.
    pub time_s: f64,
    /// Index of the arc containing the point.
    pub arc: usize,
    /// Inertial position, m.
    pub r_m: Vector3<f64>,
    /// Inertial velocity, m/s.
    pub v_m_s: Vector3<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Commanded thrust direction 1_T = p_V/‖p_V‖ (§7.3), `None` in coasts.
    pub thrust_direction: Option<Vector3<f64>>,
    /// Primer vector p_V (non-dimensional, §7.3 units; positive scale fixed by §8 eq. 13 at the
    /// initial time, see [`ExoSolution::initial_costate_nd`]).
    pub primer_nd: Vector3<f64>,
    /// Position costate p_r, same units and scale as `primer_nd`.
    pub p_r_nd: Vector3<f64>,
}

/// Solver counters and termination.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveStats {
    /// Termination of the last dog-leg pass.
    pub termination: Termination,
    /// Dog-leg iterations summed over all passes and guesses tried.
    pub n_iterations: usize,
    /// Residual evaluations, all passes and guesses tried (the cold-start scan of
    /// `guess.rs`, 133 points per seed, is not counted).
    pub n_residual_evals: usize,
    /// Jacobian evaluations, all passes and guesses.
    pub n_jacobian_evals: usize,
    /// Dog-leg passes (one per update of the per-arc ω).
    pub n_passes: usize,
    /// Index of the cold-start seed that converged (0 = first; 0 for warm starts).
    pub seed: usize,
    /// Final ‖s(z)‖₂ (non-dimensional).
    pub residual_norm: f64,
}

/// Solved exo-atmospheric trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct ExoSolution {
    pub(crate) units: Units,
    pub(crate) arcs_nd: Vec<NdArc>,
    pub(crate) starts: Vec<Y>,
    pub(crate) durations_nd: Vec<f64>,
    pub(crate) final_node: Y,
    pub(crate) z: DVector<f64>,
    pub(crate) arcs: Vec<ArcSolution>,
    pub(crate) stats: SolveStats,
    pub(crate) kappa0: f64,
}

impl ExoSolution {
    /// The arcs in flight order.
    pub fn arcs(&self) -> &[ArcSolution] {
        &self.arcs
    }
    /// Counters and termination.
    pub fn stats(&self) -> &SolveStats {
        &self.stats
    }
    /// Total time to insertion, s.
    pub fn final_time_s(&self) -> f64 {
        self.arcs.last().map(|a| a.start_time_s + a.duration_s).unwrap_or(0.0)
    }
    /// Duration of the final (free) burn, s.
    pub fn final_burn_duration_s(&self) -> f64 {
        self.arcs.last().map(|a| a.duration_s).unwrap_or(0.0)
    }
    /// Durations of the coasts, s, in flight order.
    pub fn coast_durations_s(&self) -> Vec<f64> {
        self.arcs.iter().filter(|a| a.kind == ArcKind::Coast).map(|a| a.duration_s).collect()
    }
    /// Insertion (final) position, m.
    pub fn final_r_m(&self) -> Vector3<f64> {
        block(&self.final_node, 0) * self.units.length_m
    }
    /// Insertion (final) inertial velocity, m/s.
    pub fn final_v_m_s(&self) -> Vector3<f64> {
        block(&self.final_node, 1) * self.units.speed_m_s
    }
    /// Mass at insertion, kg.
    pub fn final_mass_kg(&self) -> f64 {
        self.arcs.last().map(|a| a.end_mass_kg).unwrap_or(0.0)
    }
    /// κ₀ = H₀(τ_f) + A_T(τ_f)‖p_V(τ_f)‖ (§8 eq. 6), non-dimensional with the solver's costate
    /// scale. Property 1 requires κ₀ > 0 for the solution to be an extremal with H(τ_f) = 0.
    pub fn kappa0(&self) -> f64 {
        self.kappa0
    }

    /// Costate (p_r, p_V) at the problem's initial time, non-dimensional (§7.3 = §4.4 units:
    /// lengths R₀, speeds √(R₀g₀), time √(R₀/g₀)), normalised by ‖p_r‖² + ω₀²‖p_V‖² = 1 (§8
    /// eq. 13, ω₀ of the first arc). Any positive multiple is equally optimal (§8); this is what
    /// the endo solver needs at the exo interface (App. C eq. 16, p(τ₁) = p̂).
    pub fn initial_costate_nd(&self) -> (Vector3<f64>, Vector3<f64>) {
        (block(&self.starts[0], 2), block(&self.starts[0], 3))
    }

    /// The open-loop trajectory at `time_s` (clamped to [0, final time]).
    pub fn state_at(&self, time_s: f64) -> TrajectoryPoint {
        let t_end = self.final_time_s();
        let time_s = if time_s.is_finite() { time_s.clamp(0.0, t_end) } else { 0.0 };
        let k = self.arcs.iter().rposition(|a| a.start_time_s <= time_s).unwrap_or(0);
        let dt_nd = ((time_s - self.arcs[k].start_time_s) / self.units.time_s)
            .clamp(0.0, self.durations_nd[k]);
        let y0 = &self.starts[k];
        // The arc maps are the solver's own closed forms: they cannot fail on a solved arc, but
        // fall back to the start node rather than panic.
        let y = self.arcs_nd[k].propagate(y0, dt_nd, false).map(|m| m.y1).unwrap_or(*y0);
        let (pr, pv) = costate_at(self.arcs_nd[k].omega(), &block(y0, 2), &block(y0, 3), dt_nd);
        let (thrust_direction, mass_kg) = match &self.arcs_nd[k] {
            NdArc::Burn { model, .. } => (Some(pv.normalize()), model.mass_at(dt_nd)),
            NdArc::Coast(_) => (None, self.arcs[k].start_mass_kg),
        };
        TrajectoryPoint {
            time_s,
            arc: k,
            r_m: block(&y, 0) * self.units.length_m,
            v_m_s: block(&y, 1) * self.units.speed_m_s,
            mass_kg,
            thrust_direction,
            primer_nd: pv,
            p_r_nd: pr,
        }
    }

    /// Commanded thrust direction at `time_s` (None in a coast): what the guidance flies.
    pub fn thrust_direction(&self, time_s: f64) -> Option<Vector3<f64>> {
        self.state_at(time_s).thrust_direction
    }
}
