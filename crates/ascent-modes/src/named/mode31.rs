//! Mode 31 (§9.1): semi-major axis, eccentricity and inclination; free attachment.

use nalgebra::Vector3;

use super::{energy, impl_terminal_conditions, out_of_plane};
use crate::Terminal;
use crate::error::{FrameVector, ModeError, ModeName};
use crate::jet::{Jet, Jet3};
use crate::validate;

/// Mode 31: k = 3 constraints on (a*, e*, i*), §9.1 eqs. (6)–(8), and the 3 transversality
/// conditions eqs. (11), (12) and a corrected (13).
///
/// ```text
/// Ψ₁ = ½|r×V|² − ½h*²,   h* = √(a*(1−e*²))          (5)–(6)
/// Ψ₂ = ½VᵀV − 1/r + 1/(2a*)                           (7)
/// Ψ₃ = 1_NGᵀ(r×V) − h* cos i*                         (8)
/// Γ₁ = (hᵀp_r)[hᵀ(r×1_N)] + (hᵀp_V)[hᵀ(V×1_N)]        (11)  out-of-plane rotation
/// Γ₂ = r³ Vᵀp_r − rᵀp_V                               (12)  ξ = (V, −r/r³): coasting
/// Γ₃ = p_rᵀ(h×r) + p_Vᵀ(h×V)                          ξ = rotation about h (∂/∂ω)
/// ```
/// The printed eq. (13), p_rᵀ(r×V_N)(r×h)ᵀ(V×r_N) + p_Vᵀ(V×r_N)(V×h)ᵀ(r×V_N) = 0, is a valid
/// null-space combination but its ξ vanishes identically at every apse (rᵀV = 0, any ω) and
/// falls into span(ξ₁₁, ξ₁₂) at argument of latitude u = ±90°. Optimal Mode 31
/// insertions are often near perigee (Table 7), so we use the rotation about h instead, which
/// is independent of (11)–(12) everywhere except e = 0.
///
/// Degenerate (rejected): e* = 0 (|h|² and energy gradients parallel), sin i* = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode31 {
    a: f64,
    e: f64,
    i_rad: f64,
    north: Vector3<f64>,
    h_star: f64,
}

impl Mode31 {
    /// Targets a* (R₀, > 0), e* (0 < e* < 1), i* (rad, 0 < i* < π); `north` = 1_NG, unit.
    pub fn new(a: f64, e: f64, i_rad: f64, north: Vector3<f64>) -> Result<Self, ModeError> {
        let m = ModeName::Mode31;
        let a = validate::semi_major_axis(m, a)?;
        let e = validate::eccentricity_noncircular(m, e)?;
        let i_rad = validate::inclination_nonequatorial(m, i_rad)?;
        let north = validate::unit(m, FrameVector::North, north)?;
        Ok(Self { a, e, i_rad, north, h_star: (a * (1.0 - e * e)).sqrt() })
    }

    /// As [`Mode31::new`] with a* = (R₀ + h_p)/((1 − e*)R₀) from the perigee altitude h_p
    /// (Tables 6/9 list perigee altitudes); `perigee_alt_m` and `r0_m` in the same unit.
    pub fn from_perigee_altitude(
        perigee_alt_m: f64,
        e: f64,
        i_rad: f64,
        r0_m: f64,
        north: Vector3<f64>,
    ) -> Result<Self, ModeError> {
        let a = validate::a_from_perigee_altitude(ModeName::Mode31, perigee_alt_m, e, r0_m)?;
        Self::new(a, e, i_rad, north)
    }

    /// a* (R₀).
    pub fn a(&self) -> f64 {
        self.a
    }
    /// e*.
    pub fn e(&self) -> f64 {
        self.e
    }
    /// i* (rad).
    pub fn i_rad(&self) -> f64 {
        self.i_rad
    }
    /// 1_NG.
    pub fn north(&self) -> Vector3<f64> {
        self.north
    }
    /// h* = √(a*(1 − e*²)), eq. (5), non-dimensional (μ = 1).
    pub fn h_star(&self) -> f64 {
        self.h_star
    }

    fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
        let [r, v, p_r, p_v] = Jet3::terminal(t);
        let h = r.cross(v);
        let n = Jet3::constant(self.north);
        [
            h.half_norm_sq().add_const(-0.5 * self.h_star * self.h_star),
            energy(r, v, self.a),
            n.dot(h).add_const(-self.h_star * self.i_rad.cos()),
            out_of_plane(r, v, p_r, p_v, self.north),
            r.norm().powi(3).mul(v.dot(p_r)).sub(r.dot(p_v)),
            p_r.dot(h.cross(r)).add(p_v.dot(h.cross(v))),
        ]
    }
}

impl_terminal_conditions!(Mode31, 3);
