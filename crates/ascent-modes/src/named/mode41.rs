//! Mode 41 (§9.2): semi-major axis, eccentricity and target plane (i, Ω); free attachment.

use nalgebra::Vector3;

use super::{energy, impl_terminal_conditions};
use crate::Terminal;
use crate::error::{FrameVector, ModeError, ModeName};
use crate::jet::{Jet, Jet3};
use crate::validate;

/// Mode 41: k = 4 constraints, §9.2 eqs. (17)–(18), and 2 transversality conditions (21)–(22).
///
/// ```text
/// Ψ₁..₃ = r×V − h* 1_HG,   h* = √(a*(1−e*²))          (16)–(17)  (3 equations)
/// Ψ₄    = ½VᵀV − 1/r + 1/(2a*)                         (18)
/// Γ₁ = p_rᵀV − p_Vᵀr/r³                               (21)  ξ = (V, −r/r³): coasting
/// Γ₂ = p_rᵀ(r×h*) + p_Vᵀ(V×h*)                        (22)  ξ = rotation about h* (∂/∂ω)
/// ```
/// k = 3 + 1 = 4 as the report says. (The printed (19)–(20) carry ν₁..₃ with the opposite sign
/// of (∂Ψ/∂x)ᵀν; ν is arbitrary, so this is immaterial.) h = h*1_HG fixes the plane *and*
/// the direction of motion (no retrograde branch).
///
/// Degenerate (rejected): e* = 0, where energy's gradient lies in the span of the three
/// ∂(r×V) rows and (21), (22) coincide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode41 {
    a: f64,
    e: f64,
    plane_normal: Vector3<f64>,
    h_star: f64,
}

impl Mode41 {
    /// Targets a* (R₀, > 0), e* (0 < e* < 1) and the unit target-plane normal 1_HG
    /// (`EciAxes::orbit_normal(i, Ω)` or `ascent-frames`' `orbit_normal_eci` mapped by T_EP).
    pub fn new(a: f64, e: f64, plane_normal: Vector3<f64>) -> Result<Self, ModeError> {
        let m = ModeName::Mode41;
        let a = validate::semi_major_axis(m, a)?;
        let e = validate::eccentricity_noncircular(m, e)?;
        let plane_normal = validate::unit(m, FrameVector::PlaneNormal, plane_normal)?;
        Ok(Self { a, e, plane_normal, h_star: (a * (1.0 - e * e)).sqrt() })
    }

    /// As [`Mode41::new`] with a* from the perigee altitude (same unit as `r0_m`).
    pub fn from_perigee_altitude(
        perigee_alt_m: f64,
        e: f64,
        r0_m: f64,
        plane_normal: Vector3<f64>,
    ) -> Result<Self, ModeError> {
        let a = validate::a_from_perigee_altitude(ModeName::Mode41, perigee_alt_m, e, r0_m)?;
        Self::new(a, e, plane_normal)
    }

    /// a* (R₀).
    pub fn a(&self) -> f64 {
        self.a
    }
    /// e*.
    pub fn e(&self) -> f64 {
        self.e
    }
    /// 1_HG.
    pub fn plane_normal(&self) -> Vector3<f64> {
        self.plane_normal
    }
    /// Target angular momentum h* 1_HG (eq. 17).
    pub fn h_target(&self) -> Vector3<f64> {
        self.plane_normal * self.h_star
    }

    fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
        let [r, v, p_r, p_v] = Jet3::<N>::terminal(t);
        let hs = self.h_target();
        let h = r.cross(v);
        let hstar = Jet3::constant(hs);
        let comp = |k: usize| Jet::<N> { v: h.v[k] - hs[k], d: h.d.row(k).into_owned() };
        [
            comp(0),
            comp(1),
            comp(2),
            energy(r, v, self.a),
            p_r.dot(v).sub(p_v.dot(r).mul(r.norm().powi(-3))),
            p_r.dot(r.cross(hstar)).add(p_v.dot(v.cross(hstar))),
        ]
    }
}

impl_terminal_conditions!(Mode41, 4);
