//! Modes 43/44 (§9.3): semi-major axis, eccentricity, inclination, insertion at perigee/apogee.

use nalgebra::Vector3;

use super::{apse_radius_speed, impl_terminal_conditions, out_of_plane};
use crate::Terminal;
use crate::error::{FrameVector, ModeError, ModeName};
use crate::jet::{Jet, Jet3};
use crate::validate;

/// Which apse the insertion point is at (γ_f = 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Apsis {
    /// r* = a(1 − e), V* = √((1 + e)/(a(1 − e))), §9.3 eqs. (23)–(24).
    Perigee,
    /// r* = a(1 + e), V* = √((1 − e)/(a(1 + e))), §9.3 eqs. (25)–(26).
    Apogee,
}

/// Shared body of Modes 43 and 44: k = 4, §9.3 eqs. (29)–(32), transversality (35)–(36).
#[derive(Debug, Clone, Copy, PartialEq)]
struct ApseAei {
    a: f64,
    e: f64,
    i_rad: f64,
    north: Vector3<f64>,
    r_star: f64,
    v_star: f64,
}

impl ApseAei {
    fn new(
        mode: ModeName,
        a: f64,
        e: f64,
        i_rad: f64,
        north: Vector3<f64>,
        apsis: Apsis,
    ) -> Result<Self, ModeError> {
        let a = validate::semi_major_axis(mode, a)?;
        let e = validate::eccentricity(mode, e)?;
        let i_rad = validate::inclination_nonequatorial(mode, i_rad)?;
        let north = validate::unit(mode, FrameVector::North, north)?;
        let (r_star, v_star) = apse_radius_speed(a, e, apsis);
        Ok(Self { a, e, i_rad, north, r_star, v_star })
    }

    fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
        let [r, v, p_r, p_v] = Jet3::terminal(t);
        let (rs, vs) = (self.r_star, self.v_star);
        let n = Jet3::constant(self.north);
        [
            r.half_norm_sq().add_const(-0.5 * rs * rs),
            v.half_norm_sq().add_const(-0.5 * vs * vs),
            n.dot(r.cross(v)).add_const(-rs * vs * self.i_rad.cos()),
            r.dot(v),
            v.dot(p_r).scale(rs * rs).sub(r.dot(p_v).scale(vs * vs)),
            out_of_plane(r, v, p_r, p_v, self.north),
        ]
    }
}

macro_rules! apse_mode {
    ($name:ident, $apsis:expr, $mode:expr, $doc:literal) => {
        #[doc = $doc]
        ///
        /// ```text
        /// Ψ₁ = ½rᵀr − ½r*²                 (29)
        /// Ψ₂ = ½VᵀV − ½V*²                 (30)
        /// Ψ₃ = 1_NGᵀ(r×V) − r*V* cos i*    (31)
        /// Ψ₄ = rᵀV                         (32)
        /// Γ₁ = r*² Vᵀp_r − V*² rᵀp_V       (35)  ξ = (r*²V, −V*²r): rotation about h at the apse
        /// Γ₂ = (hᵀp_r)[hᵀ(r×1_N)] + (hᵀp_V)[hᵀ(V×1_N)]   (36)
        /// ```
        /// Valid for circular targets (e* = 0). Degenerate (rejected): sin i* = 0.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name(ApseAei);

        impl $name {
            /// Targets a* (R₀, > 0), e* (0 ≤ e* < 1), i* (rad, 0 < i* < π); `north` = 1_NG.
            pub fn new(a: f64, e: f64, i_rad: f64, north: Vector3<f64>) -> Result<Self, ModeError> {
                ApseAei::new($mode, a, e, i_rad, north, $apsis).map(Self)
            }

            /// As `new` with a* from the perigee altitude (same unit as `r0_m`).
            pub fn from_perigee_altitude(
                perigee_alt_m: f64,
                e: f64,
                i_rad: f64,
                r0_m: f64,
                north: Vector3<f64>,
            ) -> Result<Self, ModeError> {
                let a = validate::a_from_perigee_altitude($mode, perigee_alt_m, e, r0_m)?;
                Self::new(a, e, i_rad, north)
            }

            /// a* (R₀).
            pub fn a(&self) -> f64 {
                self.0.a
            }
            /// e*.
            pub fn e(&self) -> f64 {
                self.0.e
            }
            /// i* (rad).
            pub fn i_rad(&self) -> f64 {
                self.0.i_rad
            }
            /// 1_NG.
            pub fn north(&self) -> Vector3<f64> {
                self.0.north
            }
            /// Insertion radius r* (R₀).
            pub fn r_star(&self) -> f64 {
                self.0.r_star
            }
            /// Insertion speed V* (√(R₀g₀)).
            pub fn v_star(&self) -> f64 {
                self.0.v_star
            }

            fn rows<const N: usize>(&self, t: &Terminal) -> [Jet<N>; 6] {
                self.0.rows(t)
            }
        }

        impl_terminal_conditions!($name, 4);
    };
}

apse_mode!(
    Mode43,
    Apsis::Perigee,
    ModeName::Mode43,
    "Mode 43 (§9.3): (a*, e*, i*) with insertion at perigee, k = 4."
);
apse_mode!(
    Mode44,
    Apsis::Apogee,
    ModeName::Mode44,
    "Mode 44 (§9.3): (a*, e*, i*) with insertion at apogee, k = 4."
);
