//! The solution-quality check grounded in the maximum principle: [`ExoSolution::optimality`]
//! evaluates, on a converged solution, the necessary conditions that the shooting equations
//! do *not* impose, so that a root of s(z) = 0 that is not a minimum-propellant extremal of
//! the intended kind is recognised.
//!
//! # What the shooting system already imposes
//! Thrust along the primer (1_T = p_V/‖p_V‖, §7.3), the costate equations (eq. 11, closed form
//! eq. 15), the transversality conditions of the mode (eq. 32), the switching condition
//! H₀(τ_OMS⁺) = 0 at every coast end (eq. 14 via eq. 37). The remaining conditions are
//! inequalities, which Newton-type solvers cannot impose and which other roots may violate.
//!
//! # What is checked (required: a root failing these is not a minimum-propellant extremal)
//! 1. **κ₀ > 0** (§8 Property 1): κ₀ = H₀(τ_f) + A_T(τ_f)‖p_V(τ_f)‖. Only then does the positive
//!    scale k = ṁ_f/κ₀ (ṁ_f the final burn's mass flow per time unit; κ₁ of §8) turn the
//!    solver's costate into one with H(τ_f) = 0 and a positive cost multiplier. With κ₀ ≤ 0 the
//!    "primer" points opposite to the thrust of a minimum-propellant extremal.
//! 2. **The sign of the switching function at a coast on its bound** (the coast's KKT
//!    condition). With the costate scaled by k and the mass costate integrated backward from
//!    p_m(τ_f) = 0 (free final mass) by p_m' = k (T/g₀)‖p_V‖/m² (§8 eq. 3; continuous at
//!    jettisons, constant in coasts), the thrust-dependent part of H per unit throttle of an
//!    engine with thrust T and mass flow ṁ is σ = k (T/(m g₀))‖p_V‖ − ṁ(1 + p_m) (§7.3 eq.
//!    10–13); the check uses the normalised S̃ = σ/ṁ. At the ignition that ends a coast
//!    before the free final burn, S̃ = −kH₀(τ_OMS⁺)/ṁ, and the derivative of the propellant
//!    cost with respect to the coast length has the sign of S̃: S̃ < 0 means a longer coast
//!    saves propellant. The shooting system enforces S̃ = 0 only through (1 + sin z_c)H₀ = 0
//!    (eq. 37), which is also satisfied by a coast collapsed to its lower bound (z_c = −π/2)
//!    whatever H₀: such a root is a KKT point only if S̃(ignition) ≥ 0 (igniting at once is
//!    preferred). Likewise a coast at its upper bound needs S̃ ≤ 0. Interior coasts have
//!    S̃ = 0 by construction (reported).
//!
//! # What is reported but not required: Lawden's interior conditions
//! The maximum principle also asks for S̃ ≥ 0 throughout the final burn and S̃ ≤ 0 throughout
//! a coast before it (Lawden's primer condition: ‖p_V‖ ≤ ‖p_V(τ_ignition)‖ in the coast, since
//! m and p_m are constant there). Under the report's formulation these do **not** hold even at
//! the cold-start optima: with the linear-gravity costate of eq. (15) in the coast (§7.5, an
//! isotropic gravity gradient −ω²I instead of the inverse-square (μ/r³)(3r̂r̂ᵀ − I)), the
//! primer magnitude decreases through the ignition of all 38 V&V cases with an interior
//! coast (it should increase), exceeding its ignition value by up to 38 % over a 330 s coast
//! (table in `docs/vv/exo-robustness.md`).
//!
//! The coast costate of eq. (15) is not the cause. With the costate *adjoint to the Kepler
//! coast* (λ(t) = Φ(t₁, t)ᵀλ(t₁), the exact primer equation p̈_V = G(r)p_V with the
//! inverse-square gradient; `optimality/kepler_coast.rs`, [`ExoSolution::coast_primer_ratio_kepler`])
//! the excursion of the optima grows to 46 %: the primer's rate at ignition,
//! d‖p_V‖/dt = −p̂_V·p_r, is the same in both (the costate is continuous there) and negative,
//! so the violation is set by the final burn's linear-gravity costate and its transversality
//! conditions, not by the coast model. Nor do these conditions separate the other extremals
//! that the solve from a far guess finds (`docs/vv/exo-robustness.md`, "Every other root"): of
//! the 17 in the 1000-trial study that pass the required checks, 6 violate the final burn's
//! S̃ ≥ 0 grossly (min S̃ ≈ −0.36, against ≥ −0.049 at the 41 optima), the 11 others no more
//! than the optima do (min S̃ ≥ −0.047, coast ratios 1.07–1.49, or no coast at all). A threshold
//! between −0.049 and −0.36 would be a fudge on a 6-of-17 effect, so the excursions stay
//! reported ([`ArcOptimality`]), for a model whose extremals satisfy them to require; the
//! safeguard uses the guess's stated accuracy instead (`safeguard.rs`).
//!
//! # Along the coast (reported, `optimality/coast_curvature.rs`)
//! [`ExoSolution::coast_curvature`] re-solves with the coast frozen at t_c ± δ (δ = 10 s in the
//! V&V page): the second difference of the final burn is positive at all 38 optima with an
//! interior coast (minima along the coast), and at the other extremals where it can be
//! measured in the committed page and in that of `--seed 1` but one (case 2 with a 426 s
//! coast, seed 1), so a second-order test in that direction does not reject them. Its slope
//! shows that eq. (37) is only approximately stationarity of the hybrid coast (Kepler state,
//! eq. 15 costate): at the optima d t_f/d t_c reaches ±1e-2 s/s, the reduced-cost minimum lying
//! up to ≈ 19 s of coast away and < 0.1 s of final burn (≈ 0.8 kg) cheaper. The full
//! second-order (Jacobi, conjugate point) conditions are not checked: a root that passes is an
//! extremal satisfying the first-order conditions above, not necessarily the global minimum.
//!
//! # Tolerance
//! At an interior switch S̃ = 0 to ≈ 1e-9; the sign tests use [`SWITCHING_ABS_TOL`] = 1e-6.
//! A coast is on its lower (upper) bound when its duration is within 1e-6 of the bound
//! relative to the bound (0.6 ms for 600 s).

use crate::node::{block, costate_at};
use crate::shooting::NdArc;
use crate::solution::ExoSolution;

/// Tolerance of the sign tests on the normalised switching function S̃.
pub const SWITCHING_ABS_TOL: f64 = 1e-6;
/// A coast is on a bound when within this fraction of its upper bound of it.
const BOUND_REL_TOL: f64 = 1e-6;
/// Simpson intervals per arc for the mass costate and the samples of S̃ (even).
const INTERVALS: usize = 256;

/// The sign Lawden's interior condition asks of an arc's switching function (reported only,
/// see the module doc of `optimality.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawdenSign {
    /// The free final burn: S̃ ≥ 0.
    NonNegative,
    /// A coast before the final burn: S̃ ≤ 0 (primer magnitude below its ignition value).
    NonPositive,
    /// Fixed burn, or coast before one: the problem fixes those burns.
    None,
}

/// The switching function and primer magnitude on one arc (diagnostics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcOptimality {
    /// The sign Lawden's condition asks on this arc.
    pub lawden: LawdenSign,
    /// Minimum of S̃ over the arc (samples including both ends).
    pub switching_min: f64,
    /// Maximum of S̃ over the arc.
    pub switching_max: f64,
    /// S̃ at the arc start.
    pub switching_start: f64,
    /// S̃ at the arc end.
    pub switching_end: f64,
    /// max ‖p_V‖ over the arc / ‖p_V‖ at the arc end (for a coast: at ignition; Lawden's
    /// condition is ≤ 1).
    pub primer_ratio_max: f64,
}

/// Where a coast's duration lies in [0, t_max].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoastBound {
    /// Collapsed to zero length (z_c = −π/2).
    Lower,
    /// Strictly inside: S̃ = 0 at ignition is enforced by eq. (37).
    Interior,
    /// At the upper bound `max_duration_s`.
    Upper,
}

/// The switch at the end of a coast followed by the free final burn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoastSwitch {
    /// Arc index of the coast.
    pub arc: usize,
    /// Its duration, s.
    pub duration_s: f64,
    /// On a bound or interior.
    pub bound: CoastBound,
    /// S̃ at ignition (start of the final burn): the sign of ∂(propellant)/∂(coast length).
    pub switching_at_ignition: f64,
}

/// One violated condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// `"kappa0 > 0"`, `"switching >= 0 at ignition after a collapsed coast"` or
    /// `"switching <= 0 at ignition after a coast at its upper bound"`.
    pub condition: &'static str,
    /// Arc index (the final arc for κ₀, the coast otherwise).
    pub arc: usize,
    /// Amount by which it fails beyond the tolerance (positive).
    pub amount: f64,
}

/// First-order necessary conditions of the maximum principle on a solution (module doc of
/// `optimality.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct Optimality {
    /// κ₀ of §8 Property 1 (required > 0).
    pub kappa0: f64,
    /// S̃(τ_f) = −H₀(τ_f)/κ₀: the Property-2 defect of the linear-gravity model (reported).
    pub final_switching: f64,
    /// Every coast followed by the free final burn (the required bound conditions).
    pub coasts: Vec<CoastSwitch>,
    /// Per arc, flight order (Lawden diagnostics, reported).
    pub arcs: Vec<ArcOptimality>,
}

impl Optimality {
    /// Every violated required condition (empty: the solution is an extremal satisfying the
    /// first-order conditions checked).
    pub fn violations(&self) -> Vec<Violation> {
        let mut out = Vec::new();
        let last = self.arcs.len().saturating_sub(1);
        if self.kappa0.is_nan() || self.kappa0 <= 0.0 {
            let amount = if self.kappa0.is_nan() { f64::INFINITY } else { -self.kappa0 };
            out.push(Violation { condition: "kappa0 > 0", arc: last, amount: amount.max(0.0) });
        }
        for c in &self.coasts {
            let s = c.switching_at_ignition;
            match c.bound {
                CoastBound::Lower if s.is_nan() || s < -SWITCHING_ABS_TOL => out.push(Violation {
                    condition: "switching >= 0 at ignition after a collapsed coast",
                    arc: c.arc,
                    amount: -s - SWITCHING_ABS_TOL,
                }),
                CoastBound::Upper if s.is_nan() || s > SWITCHING_ABS_TOL => out.push(Violation {
                    condition: "switching <= 0 at ignition after a coast at its upper bound",
                    arc: c.arc,
                    amount: s - SWITCHING_ABS_TOL,
                }),
                _ => {}
            }
        }
        out
    }

    /// No required condition violated.
    pub fn is_satisfied(&self) -> bool {
        self.violations().is_empty()
    }

    /// Largest wrong-sign excursion of S̃ where Lawden's interior condition fixes its sign
    /// (−min on the final burn, max on a coast before it); ≤ 0 when Lawden's conditions hold.
    /// Reported only (module doc).
    pub fn lawden_excursion(&self) -> f64 {
        self.arcs
            .iter()
            .map(|a| match a.lawden {
                LawdenSign::NonNegative => -a.switching_min,
                LawdenSign::NonPositive => a.switching_max,
                LawdenSign::None => f64::NEG_INFINITY,
            })
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

impl ExoSolution {
    /// The maximum-principle check of this solution (module doc of `optimality.rs`).
    pub fn optimality(&self) -> Optimality {
        let m = self.arcs_nd.len();
        let q_f = match self.arcs_nd.last() {
            Some(NdArc::Burn { model, .. }) => model.q_kg,
            _ => f64::NAN,
        };
        let kappa0 = self.kappa0;
        // Costate scale giving H(τ_f) = 0 (§8 κ₁).
        let k_scale = q_f / kappa0;
        let mut arcs = vec![
            ArcOptimality {
                lawden: LawdenSign::None,
                switching_min: f64::NAN,
                switching_max: f64::NAN,
                switching_start: f64::NAN,
                switching_end: f64::NAN,
                primer_ratio_max: f64::NAN,
            };
            m
        ];
        let mut p_m_end = 0.0;
        let mut final_switching = f64::NAN;
        for k in (0..m).rev() {
            let y0 = &self.starts[k];
            let w = self.arcs_nd[k].omega();
            let (pr0, pv0) = (block(y0, 2), block(y0, 3));
            let t = self.durations_nd[k];
            let h = t / INTERVALS as f64;
            let primer: Vec<f64> =
                (0..=INTERVALS).map(|i| costate_at(w, &pr0, &pv0, i as f64 * h).1.norm()).collect();
            let (s, lawden) = match &self.arcs_nd[k] {
                NdArc::Burn { model, fixed } => {
                    // p_m backward from the arc end by Simpson pairs; S̃ at the even samples.
                    let g = |i: usize| {
                        let mass = model.mass_at(i as f64 * h);
                        k_scale * model.thrust_kg * primer[i] / (mass * mass)
                    };
                    let mut p_m = vec![0.0; INTERVALS + 1];
                    p_m[INTERVALS] = p_m_end;
                    let mut i = INTERVALS;
                    while i >= 2 {
                        let integral = h / 3.0 * (g(i - 2) + 4.0 * g(i - 1) + g(i));
                        p_m[i - 2] = p_m[i] - integral;
                        i -= 2;
                    }
                    p_m_end = p_m[0];
                    let s: Vec<f64> = (0..=INTERVALS)
                        .step_by(2)
                        .map(|i| {
                            let mass = model.mass_at(i as f64 * h);
                            k_scale * model.thrust_kg / mass * primer[i] / model.q_kg - 1.0 - p_m[i]
                        })
                        .collect();
                    let req =
                        if fixed.is_none() { LawdenSign::NonNegative } else { LawdenSign::None };
                    (s, req)
                }
                NdArc::Coast(_) => {
                    let next = match self.arcs_nd.get(k + 1) {
                        Some(NdArc::Burn { model, fixed }) => Some((model, fixed.is_none())),
                        _ => None,
                    };
                    match next {
                        Some((model, free_next)) => {
                            let s: Vec<f64> = primer
                                .iter()
                                .step_by(2)
                                .map(|p| {
                                    k_scale * model.thrust_kg / model.m0_kg * p / model.q_kg
                                        - 1.0
                                        - p_m_end
                                })
                                .collect();
                            let req =
                                if free_next { LawdenSign::NonPositive } else { LawdenSign::None };
                            (s, req)
                        }
                        None => (vec![f64::NAN], LawdenSign::None),
                    }
                }
            };
            if k == m - 1 {
                final_switching = s.last().copied().unwrap_or(f64::NAN);
            }
            let p_end = primer[INTERVALS];
            arcs[k] = ArcOptimality {
                lawden,
                switching_min: s.iter().copied().fold(f64::INFINITY, f64::min),
                switching_max: s.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                switching_start: s[0],
                switching_end: s[s.len() - 1],
                primer_ratio_max: primer.iter().copied().fold(0.0, f64::max) / p_end,
            };
        }
        let coasts = (0..m.saturating_sub(1))
            .filter_map(|k| match (&self.arcs_nd[k], &self.arcs_nd[k + 1]) {
                (NdArc::Coast(c), NdArc::Burn { fixed: None, .. }) => {
                    let t = self.durations_nd[k];
                    let bound = if t <= BOUND_REL_TOL * c.t_max {
                        CoastBound::Lower
                    } else if t >= (1.0 - BOUND_REL_TOL) * c.t_max {
                        CoastBound::Upper
                    } else {
                        CoastBound::Interior
                    };
                    Some(CoastSwitch {
                        arc: k,
                        duration_s: t * self.units.time_s,
                        bound,
                        switching_at_ignition: arcs[k + 1].switching_start,
                    })
                }
                _ => None,
            })
            .collect();
        Optimality { kappa0, final_switching, coasts, arcs }
    }
}

mod coast_curvature;
mod kepler_coast;
pub use coast_curvature::CoastCurvature;

#[cfg(test)]
mod tests;
