//! The endo-atmospheric terminal conditions of §6.1 (fixed t_f, maximum-energy objective).

use nalgebra::Vector3;

use super::{impl_terminal_conditions, out_of_plane};
use crate::Terminal;
use crate::error::{FrameVector, ModeError, ModeName};
use crate::jet::{Jet, Jet3};
use crate::objective::Objective;
use crate::validate;

/// §6.1 four-constraint problem at fixed t_f: 3 constraints (2)–(4) and 3 transversality
/// conditions (5)–(7) for J = φ = 1/r_f* − V_f²/2 (eq. 1 with r_f → r_f*). V_f* is reached by
/// the secant on t_f (eq. 8), outside this type.
///
/// ```text
/// Ψ₁ = ½rᵀr − ½r*²                                          (2)
/// Ψ₂ = 1_Nᵀh − ‖h‖ cos i*,  h = r×V                        (3)
/// Ψ₃ = rᵀV − r V sin γ*                                      (4)
/// Γ₁ = (Vᵀp_r) r² − (rᵀp_V) V² + (rᵀV)(V² − rᵀp_r)           (5)
/// Γ₂ = Vᵀp_V − V²                                            (6)  ξ = (0, V); p_V + ∂φ/∂V = p_V − V
/// Γ₃ = (hᵀp_r)[hᵀ(r×1_N)] + (hᵀp_V)[hᵀ(V×1_N)]               (7)
/// ```
/// Checked by derivation: (5) is (p + ∂φ/∂x)ᵀξ with ξ = (r²V − (rᵀV)r, −V²r), simplified with
/// (6). Degenerate (rejected): sin i* = 0; |γ*| = π/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourConstraint {
    r_star: f64,
    i_rad: f64,
    gamma_rad: f64,
    north: Vector3<f64>,
}

impl FourConstraint {
    /// Targets r* (R₀, > 0), i* (rad, 0 < i* < π), γ* (rad, |γ*| < π/2); `north` = 1_N.
    pub fn new(
        r_star: f64,
        i_rad: f64,
        gamma_rad: f64,
        north: Vector3<f64>,
    ) -> Result<Self, ModeError> {
        let m = ModeName::FourConstraint;
        Ok(Self {
            r_star: validate::radius(m, r_star)?,
            i_rad: validate::inclination_nonequatorial(m, i_rad)?,
            gamma_rad: validate::flight_path_angle(m, gamma_rad)?,
            north: validate::unit(m, FrameVector::North, north)?,
        })
    }

    /// The objective these transversality conditions assume (§6.1 eq. 1 with r_f → r_f*).
    pub fn objective(&self) -> Objective {
        Objective::MaximumEnergyAtTargetRadius { r_target: self.r_star }
    }
    /// r* (R₀).
    pub fn r_star(&self) -> f64 {
        self.r_star
    }
    /// i* (rad).
    pub fn i_rad(&self) -> f64 {
        self.i_rad
    }
    /// γ* (rad).
    pub fn gamma_rad(&self) -> f64 {
        self.gamma_rad
    }
    /// 1_N.
    pub fn north(&self) -> Vector3<f64> {
        self.north
    }

    fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
        let [r, v, p_r, p_v] = Jet3::terminal(t);
        let n = Jet3::constant(self.north);
        let h = r.cross(v);
        let r2 = r.dot(r);
        let v2 = v.dot(v);
        let rv = r.dot(v);
        [
            r.half_norm_sq().add_const(-0.5 * self.r_star * self.r_star),
            n.dot(h).sub(h.norm().scale(self.i_rad.cos())),
            rv.sub(r.norm().mul(v.norm()).scale(self.gamma_rad.sin())),
            v.dot(p_r).mul(r2).sub(r.dot(p_v).mul(v2)).add(rv.mul(v2.sub(r.dot(p_r)))),
            v.dot(p_v).sub(v2),
            out_of_plane(r, v, p_r, p_v, self.north),
        ]
    }
}

impl_terminal_conditions!(FourConstraint, 3);

/// §6.1 five-constraint problem at fixed t_f: 4 constraints (10)–(13) (r*, γ* = 0, plane 1_h)
/// and 2 transversality conditions (14)–(15) for J = 1/r_f* − V_f²/2. V_f* comes from the
/// secant on t_f.
///
/// ```text
/// Ψ₁ = ½rᵀr − ½r*²   (10)    Ψ₂ = rᵀV    (11)    Ψ₃ = rᵀ1_h   (12)    Ψ₄ = Vᵀ1_h   (13)
/// Γ₁ = (Vᵀp_r) r² − (rᵀp_V) V²      (14)  ξ = (r²V, −V²r)
/// Γ₂ = Vᵀp_V − V²                    (15)  ξ = (0, V)
/// ```
/// As for Mode 51, the retrograde plane also satisfies (12)–(13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiveConstraint {
    r_star: f64,
    plane_normal: Vector3<f64>,
}

impl FiveConstraint {
    /// Targets r* (R₀, > 0) and the unit plane normal 1_h (§6.1: 1_h^ECI = (sin Ω sin i,
    /// −cos Ω sin i, cos i) in the plumbline frame).
    pub fn new(r_star: f64, plane_normal: Vector3<f64>) -> Result<Self, ModeError> {
        let m = ModeName::FiveConstraint;
        Ok(Self {
            r_star: validate::radius(m, r_star)?,
            plane_normal: validate::unit(m, FrameVector::PlaneNormal, plane_normal)?,
        })
    }

    /// The objective these transversality conditions assume (§6.1 eq. 1 with r_f → r_f*).
    pub fn objective(&self) -> Objective {
        Objective::MaximumEnergyAtTargetRadius { r_target: self.r_star }
    }
    /// r* (R₀).
    pub fn r_star(&self) -> f64 {
        self.r_star
    }
    /// 1_h.
    pub fn plane_normal(&self) -> Vector3<f64> {
        self.plane_normal
    }

    fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
        let [r, v, p_r, p_v] = Jet3::terminal(t);
        let n = Jet3::constant(self.plane_normal);
        let v2 = v.dot(v);
        [
            r.half_norm_sq().add_const(-0.5 * self.r_star * self.r_star),
            r.dot(v),
            r.dot(n),
            v.dot(n),
            v.dot(p_r).mul(r.dot(r)).sub(r.dot(p_v).mul(v2)),
            v.dot(p_v).sub(v2),
        ]
    }
}

impl_terminal_conditions!(FiveConstraint, 4);
