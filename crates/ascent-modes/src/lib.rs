//! # ascent-modes — orbital insertion conditions and transversality
//!
//! Terminal-constraint sets Ψ(r_f, V_f) = 0 (report §4.5 eq. 15) together with the 6 − k
//! multiplier-free transversality conditions (§4.6 eq. 28) that complete the six terminal
//! boundary conditions of the optimal ascent problem.
//!
//! Everything here is **non-dimensional** (§4.4: lengths in R₀, speeds in √(R₀g₀), with
//! g₀ = μ/R₀² so that μ = 1) and expressed in whatever inertial frame the caller solves in
//! (usually the launch plumbline frame); the caller supplies the north pole 1_NG and/or the
//! target plane normal 1_HG in that frame ([`EciAxes`] validates and builds them from T_EP).
//!
//! ## Executive summary
//! Every mode implements [`TerminalConditions`]: six residuals (k constraints Ψ, then 6 − k
//! transversality conditions Γ) and their 6×12 Jacobian in the packing (r, v, p_r, p_v) of
//! [`Terminal::to_vector`]. The named modes have exact analytic Jacobians (hand-written product
//! rules, `jet.rs`); [`General`] uses forward-mode AD.
//!
//! | mode | k | constraints Ψ | transversality Γ | use |
//! |---|---|---|---|---|
//! | [`Mode31`] | 3 | ½\|h\|² = ½h*², energy(a*), 1_Nᵀh = h* cos i* (§9.1 (6)–(8)) | (11), (12), rotation about h (replaces (13)) | free attachment, plane free (cheapest orbit) |
//! | [`Mode41`] | 4 | r×V = h*1_HG (3), energy(a*) (§9.2 (17)–(18)) | (21), (22) | free attachment into a given plane (Ω fixed) |
//! | [`Mode43`] / [`Mode44`] | 4 | r = r*, V = V*, 1_Nᵀh = r*V* cos i*, rᵀV = 0 (§9.3 (29)–(32)) | (35), (36) | insertion at perigee / apogee, incl. circular |
//! | [`Mode46`] | 4 | r*, V*, i*, γ* (§9.4 (39)–(42)) | (45) corrected, (46) | abort / energy targets, insertion anywhere on the orbit |
//! | [`Mode51`] | 5 | r*, V*, rᵀV = 0, rᵀ1_H = 0, Vᵀ1_H = 0 (§9.5 (54)–(58)) | (61) | rendezvous: plane + apse (Table 15 RLV target) |
//! | [`FourConstraint`] | 3 | r*, i*, γ* (§6.1 (2)–(4)), fixed t_f | (5)–(7), φ = 1/r* − V²/2 | endo, V* via secant on t_f (Ares I target) |
//! | [`FiveConstraint`] | 4 | r*, rᵀV = 0, plane 1_h (§6.1 (10)–(13)), fixed t_f | (14)–(15), φ = 1/r* − V²/2 | endo with Ω* (X-33 Ω = −104° case) |
//! | [`General`] | 1–6 | any non-degenerate subset of {a, e, i, Ω, ω, ν, u, r, V, γ} | eq. (28) with a smooth orthonormal ξ_i | argument of perigee, phasing, anything else |
//!
//! ## Sign conventions
//! Maximum principle with φ minimised: p_f = −∂φ/∂x_f + (∂Ψ/∂x_f)ᵀν (eqs. 25–26), hence
//! Γ_i = (p_f + ∂φ/∂x_f)ᵀξ_i (eq. 28) for any basis ξ_i of null(∂Ψ/∂x_f). The exo modes
//! minimise propellant: φ does not depend on x_f and Γ is homogeneous in p (so the costate
//! scale is free, §8). REPORT TYPO: §9 eq. (2) packs p_f = (p_V, p_r) while x_f = (r, V);
//! eq. (28) pairs them component-wise, so p_f = (p_r, p_V), the packing used here. The endo modes use [`Objective::MaximumEnergyAtTargetRadius`]
//! (φ = 1/r* − V²/2, §6.1 eq. 1 with r_f → r_f*), so ∂φ/∂V = −V appears in (6) and (15).
//! H(τ_f) = 0 is not part of these six conditions: by §8 Property 2–3 it need not be enforced
//! for minimum-propellant exo problems whose constraints satisfy Assumption 2 (§8 eq. 7:
//! dΨ/dτ = 0 on a coast at τ_f, i.e. (V, −r/r³) ∈ null(∂Ψ/∂x)). That holds for element
//! constraints (Modes 31, 41; General sets of {a, e, i, Ω, ω}) and for r*, V* at an apse, but
//! **not** for the rᵀV = 0 row of Modes 43/44/51 with e* > 0 (d(rᵀV)/dτ = V² − 1/r = e/r_p at
//! perigee), nor for γ*, ν*, u*, r*, V* at a general point (Mode 46, General). There Property
//! 2 holds only if the corresponding multiplier vanishes; check with [`assumption2_defect`]
//! and keep H(τ_f) = 0 in the exo system when it is not zero.
//!
//! ## Assumptions and limitations (degeneracies)
//! - e* = 0 is rejected for Mode 31/41 and for an `Eccentricity` target: |h|² (or r×V) and
//!   energy have parallel gradients on circular orbits, and the coasting and rotation-about-h
//!   null directions coincide. Conditioning degrades like e* near it. Use Mode 43/51 or
//!   {r, V, γ = 0}.
//! - sin i* = 0 is rejected wherever inclination enters through 1_N (31, 43/44, 46, endo
//!   four-constraint, General `Inclination`): the node is undefined and the out-of-plane
//!   condition (11)/(36)/(46)/(7) vanishes. Equatorial targets: use a plane normal (41, 51,
//!   five-constraint).
//! - The printed §9.1 eq. (13) is correct but vanishes identically at apses and loses rank
//!   at argument of latitude ±90°; [`Mode31`] uses the rotation about h instead.
//! - Mode 51 and the five-constraint problem constrain the plane, not the sense of motion.
//! - ω and ν are undefined for e = 0, Ω and u for equatorial orbits; General rejects e* = 0
//!   and equatorial i* but cannot stop an iterate from wandering there.
//!
//! ## Interfaces
//! Inputs: validated targets (constructors return [`ModeError`]) and frame vectors. Outputs:
//! residuals and Jacobians. The exo solver's `s₆` (§7.7 eq. 32) and the endo `B_f` (§5.1
//! eq. 3) are these six rows.
//!
//! ## What it never touches
//! Dynamics, vehicles, atmosphere, files and solvers: a mode only evaluates residuals and their
//! Jacobians at a given final state and costate.

mod axes;
mod error;
mod general;
mod jet;
mod named;
mod objective;
mod validate;

#[cfg(test)]
mod tests;

pub use axes::EciAxes;
pub use error::{FrameVector, InconsistentDetail, ModeError, ModeName, Quantity};
pub use general::{ElementKind, ElementTarget, General};
pub use named::{
    Apsis, FiveConstraint, FourConstraint, Mode31, Mode41, Mode43, Mode44, Mode46, Mode51,
};
pub use objective::Objective;

use nalgebra::{SMatrix, Vector3, Vector6};

/// Final state and costate of a trajectory, non-dimensional, in the solver's inertial frame.
///
/// `p_r` and `p_v` are the costates of position and velocity (§4.6 eq. 21); `p_v` is the
/// primer vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terminal {
    /// Final position r_f (units of R₀).
    pub r: Vector3<f64>,
    /// Final inertial velocity V_f (units of √(R₀g₀)).
    pub v: Vector3<f64>,
    /// Final position costate p_r(t_f).
    pub p_r: Vector3<f64>,
    /// Final velocity costate (primer vector) p_V(t_f).
    pub p_v: Vector3<f64>,
}

impl Terminal {
    /// Packing used by [`TerminalConditions::jacobian`]: (r, v, p_r, p_v).
    pub fn to_vector(&self) -> SMatrix<f64, 12, 1> {
        let mut x = SMatrix::<f64, 12, 1>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.r);
        x.fixed_rows_mut::<3>(3).copy_from(&self.v);
        x.fixed_rows_mut::<3>(6).copy_from(&self.p_r);
        x.fixed_rows_mut::<3>(9).copy_from(&self.p_v);
        x
    }

    /// Inverse of [`Terminal::to_vector`].
    pub fn from_vector(x: &SMatrix<f64, 12, 1>) -> Self {
        Self {
            r: x.fixed_rows::<3>(0).into_owned(),
            v: x.fixed_rows::<3>(3).into_owned(),
            p_r: x.fixed_rows::<3>(6).into_owned(),
            p_v: x.fixed_rows::<3>(9).into_owned(),
        }
    }
}

/// Six terminal boundary conditions: the k insertion constraints Ψ followed by the 6 − k
/// transversality conditions free of Lagrange multipliers.
///
/// This is the `s₆` block of the exo multiple-shooting system (§7.7 eq. 32) and the `B_f` block
/// of the endo finite-difference system (§5.1 eq. 3).
pub trait TerminalConditions {
    /// k, the number of insertion constraints (the first `k` entries of [`Self::residual`]).
    fn n_constraints(&self) -> usize;

    /// The six residuals at the final state and costate.
    fn residual(&self, t: &Terminal) -> Vector6<f64>;

    /// ∂residual/∂(r, v, p_r, p_v), a 6×12 matrix in the packing of [`Terminal::to_vector`].
    fn jacobian(&self, t: &Terminal) -> SMatrix<f64, 6, 12>;
}

/// Largest |dΨ_j/dτ| along an unpowered Keplerian coast through the final state, j = 1..k:
/// |(∂Ψ_j/∂x)(V, −r/r³)| from the mode's own Jacobian (μ = 1).
///
/// Zero means Assumption 2 of §8 (eq. 7) holds at this state, so by Properties 2–3 the
/// transversality condition H(τ_f) = 0 need not be enforced (minimum-propellant exo problems).
pub fn assumption2_defect<M: TerminalConditions + ?Sized>(mode: &M, t: &Terminal) -> f64 {
    let j = mode.jacobian(t);
    let mut flow = SMatrix::<f64, 12, 1>::zeros();
    flow.fixed_rows_mut::<3>(0).copy_from(&t.v);
    flow.fixed_rows_mut::<3>(3).copy_from(&(-t.r / t.r.norm().powi(3)));
    let rate = j * flow;
    (0..mode.n_constraints()).map(|i| rate[i].abs()).fold(0.0, f64::max)
}
