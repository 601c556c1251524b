//! Mode 51 (§9.5): semi-major axis, eccentricity, target plane and apse insertion (rendezvous).

use nalgebra::Vector3;

use super::{Apsis, apse_radius_speed, impl_terminal_conditions};
use crate::Terminal;
use crate::error::{FrameVector, ModeError, ModeName};
use crate::jet::{Jet, Jet3};
use crate::validate;

/// Mode 51: k = 5, §9.5 eqs. (54)–(58), transversality (61).
///
/// ```text
/// Ψ₁ = ½rᵀr − ½r*²,  Ψ₂ = ½VᵀV − ½V*²,  Ψ₃ = rᵀV,  Ψ₄ = rᵀ1_HG,  Ψ₅ = Vᵀ1_HG   (54)–(58)
/// Γ₁ = r*²(Vᵀp_r) − V*²(rᵀp_V)                                              (61)
/// ```
/// Valid for circular targets (Table 15's RLV target). Note rᵀ1_H = Vᵀ1_H = 0 fixes the plane
/// but not the sense of motion: the retrograde orbit (h ∥ −1_HG) also satisfies Ψ = 0; start
/// the solver on the prograde side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode51 {
    a: f64,
    e: f64,
    apsis: Apsis,
    plane_normal: Vector3<f64>,
    r_star: f64,
    v_star: f64,
}

impl Mode51 {
    /// Targets a* (R₀, > 0), e* (0 ≤ e* < 1), the apse, and the unit plane normal 1_HG.
    pub fn new(
        a: f64,
        e: f64,
        apsis: Apsis,
        plane_normal: Vector3<f64>,
    ) -> Result<Self, ModeError> {
        let m = ModeName::Mode51;
        let a = validate::semi_major_axis(m, a)?;
        let e = validate::eccentricity(m, e)?;
        let plane_normal = validate::unit(m, FrameVector::PlaneNormal, plane_normal)?;
        let (r_star, v_star) = apse_radius_speed(a, e, apsis);
        Ok(Self { a, e, apsis, plane_normal, r_star, v_star })
    }

    /// As [`Mode51::new`] with a* from the perigee altitude (same unit as `r0_m`).
    pub fn from_perigee_altitude(
        perigee_alt_m: f64,
        e: f64,
        apsis: Apsis,
        r0_m: f64,
        plane_normal: Vector3<f64>,
    ) -> Result<Self, ModeError> {
        let a = validate::a_from_perigee_altitude(ModeName::Mode51, perigee_alt_m, e, r0_m)?;
        Self::new(a, e, apsis, plane_normal)
    }

    /// a* (R₀).
    pub fn a(&self) -> f64 {
        self.a
    }
    /// e*.
    pub fn e(&self) -> f64 {
        self.e
    }
    /// Insertion apse.
    pub fn apsis(&self) -> Apsis {
        self.apsis
    }
    /// 1_HG.
    pub fn plane_normal(&self) -> Vector3<f64> {
        self.plane_normal
    }
    /// Insertion radius r* (R₀), eqs. (47)/(49).
    pub fn r_star(&self) -> f64 {
        self.r_star
    }
    /// Insertion speed V* (√(R₀g₀)), eqs. (48)/(50).
    pub fn v_star(&self) -> f64 {
        self.v_star
    }

    fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
        let [r, v, p_r, p_v] = Jet3::terminal(t);
        let (rs, vs) = (self.r_star, self.v_star);
        let n = Jet3::constant(self.plane_normal);
        [
            r.half_norm_sq().add_const(-0.5 * rs * rs),
            v.half_norm_sq().add_const(-0.5 * vs * vs),
            r.dot(v),
            r.dot(n),
            v.dot(n),
            v.dot(p_r).scale(rs * rs).sub(r.dot(p_v).scale(vs * vs)),
        ]
    }
}

impl_terminal_conditions!(Mode51, 5);
