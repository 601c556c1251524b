//! Mode 46 (§9.4): radius, speed, inclination and flight-path angle (e.g. abort energy targets).

use nalgebra::Vector3;

use super::{impl_terminal_conditions, out_of_plane};
use crate::Terminal;
use crate::error::{FrameVector, ModeError, ModeName};
use crate::jet::{Jet, Jet3};
use crate::validate;

/// Mode 46: k = 4, §9.4 eqs. (39)–(42), transversality (45) (corrected) and (46).
///
/// ```text
/// Ψ₁ = ½rᵀr − ½r*²                          (39)
/// Ψ₂ = ½VᵀV − ½V*²                          (40)
/// Ψ₃ = 1_NGᵀ(r×V) − r*V* cos γ* cos i*      (41)
/// Ψ₄ = rᵀV − r*V* sin γ*                    (42)
/// Γ₁ = r*²(Vᵀp_r) − V*²(rᵀp_V) + r*V* sin γ* (Vᵀp_V − rᵀp_r)   (45), corrected
/// Γ₂ = (hᵀp_r)(hᵀr_N) + (hᵀp_V)(hᵀV_N)      (46), r_N = r×1_N, V_N = V×1_N
/// ```
/// REPORT TYPO: eq. (45) prints r* and V* to the first power in the first two terms; the
/// null-space vector of (39)–(42) is ξ = (r²V − (rᵀV) r, (rᵀV)V − V²r), which gives the squares
/// (and reduces to eq. (35) at γ* = 0, as it must since Mode 43/44 is a special case).
///
/// Targets need not lie on a closed orbit (abort conditions). Degenerate (rejected):
/// sin i* = 0; |γ*| = π/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode46 {
    r_star: f64,
    v_star: f64,
    i_rad: f64,
    gamma_rad: f64,
    north: Vector3<f64>,
}

impl Mode46 {
    /// Targets r* (R₀, > 0), V* (√(R₀g₀), > 0), i* (rad, 0 < i* < π), γ* (rad, |γ*| < π/2);
    /// `north` = 1_NG.
    pub fn new(
        r_star: f64,
        v_star: f64,
        i_rad: f64,
        gamma_rad: f64,
        north: Vector3<f64>,
    ) -> Result<Self, ModeError> {
        let m = ModeName::Mode46;
        Ok(Self {
            r_star: validate::radius(m, r_star)?,
            v_star: validate::speed(m, v_star)?,
            i_rad: validate::inclination_nonequatorial(m, i_rad)?,
            gamma_rad: validate::flight_path_angle(m, gamma_rad)?,
            north: validate::unit(m, FrameVector::North, north)?,
        })
    }

    /// r* (R₀).
    pub fn r_star(&self) -> f64 {
        self.r_star
    }
    /// V* (√(R₀g₀)).
    pub fn v_star(&self) -> f64 {
        self.v_star
    }
    /// i* (rad).
    pub fn i_rad(&self) -> f64 {
        self.i_rad
    }
    /// γ* (rad).
    pub fn gamma_rad(&self) -> f64 {
        self.gamma_rad
    }
    /// 1_NG.
    pub fn north(&self) -> Vector3<f64> {
        self.north
    }

    fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
        let [r, v, p_r, p_v] = Jet3::terminal(t);
        let (rs, vs) = (self.r_star, self.v_star);
        let (sg, cg) = self.gamma_rad.sin_cos();
        let n = Jet3::constant(self.north);
        [
            r.half_norm_sq().add_const(-0.5 * rs * rs),
            v.half_norm_sq().add_const(-0.5 * vs * vs),
            n.dot(r.cross(v)).add_const(-rs * vs * cg * self.i_rad.cos()),
            r.dot(v).add_const(-rs * vs * sg),
            v.dot(p_r)
                .scale(rs * rs)
                .sub(r.dot(p_v).scale(vs * vs))
                .add(v.dot(p_v).sub(r.dot(p_r)).scale(rs * vs * sg)),
            out_of_plane(r, v, p_r, p_v, self.north),
        ]
    }
}

impl_terminal_conditions!(Mode46, 4);
