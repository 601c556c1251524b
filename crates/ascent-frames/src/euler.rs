//! Euler angles: the report's pitch–yaw–roll (2-3-1) attitude of the body frame in the plumbline
//! frame (§3.5 eqs. (4)–(8)), and the standard yaw–pitch–roll (3-2-1) attitude relative to the
//! launch-site NED frame used for the Ares I / RLV plots (§12.2.2).
//!
//! # Angle names
//! θ = pitch, ψ = yaw, φ = roll as in §3.5 and eqs. (4)–(8) (§3.4 calls them "yaw, pitch, roll";
//! see report-notes.md).
//!
//! # Pitch–yaw–roll (2-3-1), §3.5
//! T_BP = R_y(θ) R_z(ψ) R_x(φ) (active rotations; body → plumbline components), eq. (4). Its
//! columns are the body axes 1_b, 1_y, 1_z in the plumbline frame, eqs. (5)–(7). With the
//! plumbline frame of §3.2 (X up, Z downrange, Y to the right looking downrange), θ = ψ = 0
//! points the nose straight up (X_P) and positive pitch tilts it from X_P towards −Z_P
//! (uprange): 1_b = (cos θ cos ψ, sin ψ, −sin θ cos ψ). A vehicle lying horizontal downrange
//! has θ = −90°; the nose elevation above the site's horizontal plane is 90° + θ (for ψ = 0),
//! and a positive pitch rate is "nose up" as for aircraft.
//!
//! The inverse, eq. (8), is evaluated with atan2 so that every quadrant is recovered:
//! ```text
//! θ = atan2(−1_bz, 1_bx)                     ∈ (−π, π]
//! ψ = atan2(1_by, 1_bx cos θ − 1_bz sin θ)   ∈ [−π/2, π/2]   (the denominator is cos ψ ≥ 0)
//! φ = atan2(−1_zy, 1_yy)                     ∈ (−π, π]
//! ```
//! Gimbal lock at ψ = ±π/2 (nose along ±Y_P): θ and φ are then not separable. When
//! cos ψ < [`GIMBAL_LOCK_TOL`] we set θ = 0 and put the whole rotation into φ.
//!
//! # Yaw–pitch–roll (3-2-1) relative to NED
//! The report plots the Euler angles of the RLV and Ares I (Figs. 33–34, 42, 46–47) "with
//! respect to the North-East-Down (NED) coordinate system at the launch site, in the standard
//! yaw-pitch-roll rotation sequence" (§12.2.1), besides the plumbline 2-3-1 angles of §3.5
//! eq. (8). The NED frame is [`crate::Ned`], inertial and frozen at lift-off like the
//! plumbline frame; its "down" is the **geodetic** one (the ellipsoid normal at the pad,
//! [`crate::LaunchSite::dcm_ned_eci`]), so a body axis along the pad's plumb line reads
//! θ = 90° exactly (the plumbline X_P, the geocentric radial, reads 90° − (Φ_d − Φ_c), 89.84°
//! at KSC).
//!
//! C_NB = R_z(ψ) R_y(θ) R_x(φ) (body → NED), the aerospace standard: heading ψ from north
//! towards east, pitch θ up from the horizontal, bank φ. With 1_b = (n, e, d) in NED and
//! C_NB's third row (C₂₀, C₂₁, C₂₂):
//! ```text
//! ψ = atan2(e, n)                 ∈ (−π, π]     (0 = north, π/2 = east)
//! θ = atan2(−d, √(n² + e²))       ∈ [−π/2, π/2] (π/2 = nose straight up)
//! φ = atan2(C₂₁, C₂₂)             ∈ (−π, π]     (0 = wings level, 1_z down)
//! ```
//! At gimbal lock (cos θ < [`GIMBAL_LOCK_TOL`], a vertical body axis: the pad and the vertical
//! rise) ψ and φ are not separable; then φ = 0 and ψ is the heading of 1_z (for θ = +π/2) —
//! the whole rotation about the vertical goes into ψ. ψ and θ depend on 1_b only
//! ([`YawPitchRoll::yaw_pitch_of_axis_rad`]); φ needs the whole body frame (in 3-DOF, its
//! roll convention, [`crate::RollConvention`]).

use crate::dcm::{Body, Dcm, Eci, Ned, Plumbline, rot_x, rot_y, rot_z};
use crate::error::{FrameError, finite, finite_vec};
use nalgebra::Vector3;

/// Below this cos(middle angle) the sequence is treated as gimbal-locked (≈ 0.0057° from ±90°).
pub const GIMBAL_LOCK_TOL: f64 = 1e-7;

/// Tolerance on the orthonormality of body axes passed to [`PitchYawRoll::from_body_axes`].
pub const AXES_ORTHONORMALITY_TOL: f64 = 1e-6;

/// Pitch–yaw–roll (2-3-1) Euler angles of the body frame in the plumbline frame, §3.5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchYawRoll {
    /// Pitch θ (first rotation, about Y_P), rad.
    pub pitch_rad: f64,
    /// Yaw ψ (second rotation, about the intermediate Z), rad.
    pub yaw_rad: f64,
    /// Roll φ (third rotation, about the body X), rad.
    pub roll_rad: f64,
}

/// The body axes expressed in some frame (the columns of the body → frame DCM).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyAxes {
    /// Longitudinal axis 1_b (body X).
    pub x_b: Vector3<f64>,
    /// Lateral axis 1_y (body Y, right).
    pub y_b: Vector3<f64>,
    /// Body Z 1_z = 1_b × 1_y ("down" in the plane of symmetry).
    pub z_b: Vector3<f64>,
}

impl BodyAxes {
    /// Body-normal unit vector 1_n = −1_z (§3.5 eq. (7), §4.3).
    pub fn n_b(&self) -> Vector3<f64> {
        -self.z_b
    }
    /// The DCM body → `F` with these axes as columns (the caller names the frame `F` the axes
    /// are expressed in; not checked for orthonormality).
    pub fn to_dcm<F>(&self) -> Dcm<F, Body> {
        Dcm::from_columns_unchecked(&self.x_b, &self.y_b, &self.z_b)
    }
    /// The axes of a body → `F` DCM (its columns).
    pub fn from_dcm<F>(dcm_f_body: &Dcm<F, Body>) -> Self {
        let m = dcm_f_body.matrix();
        Self {
            x_b: m.column(0).into_owned(),
            y_b: m.column(1).into_owned(),
            z_b: m.column(2).into_owned(),
        }
    }
}

impl PitchYawRoll {
    /// T_BP, body → plumbline, §3.5 eq. (4).
    pub fn t_bp(&self) -> Dcm<Plumbline, Body> {
        let (st, ct) = self.pitch_rad.sin_cos();
        let (sp, cp) = self.yaw_rad.sin_cos();
        let (sf, cf) = self.roll_rad.sin_cos();
        Dcm::from_matrix_unchecked(nalgebra::Matrix3::new(
            ct * cp,
            st * sf - ct * sp * cf,
            st * cf + ct * sp * sf,
            sp,
            cp * cf,
            -cp * sf,
            -st * cp,
            ct * sf + st * sp * cf,
            ct * cf - st * sp * sf,
        ))
    }

    /// Body axes in the plumbline frame, §3.5 eqs. (5)–(7): the columns of T_BP.
    pub fn body_axes(&self) -> BodyAxes {
        BodyAxes::from_dcm(&self.t_bp())
    }

    /// Euler angles from T_BP, §3.5 eq. (8) with atan2 (see the module doc for ranges and the
    /// gimbal-lock convention).
    pub fn from_t_bp(t_bp: &Dcm<Plumbline, Body>) -> Self {
        let m = t_bp.matrix();
        let (bx, by, bz) = (m[(0, 0)], m[(1, 0)], m[(2, 0)]);
        let cos_yaw = bx.hypot(bz);
        let yaw_rad = by.atan2(cos_yaw);
        if cos_yaw < GIMBAL_LOCK_TOL {
            // θ = 0: T_BP = R_z(ψ) R_x(φ); 1_y = (−sinψ cosφ, cosψ cosφ, sinφ).
            let s_yaw = yaw_rad.sin();
            let roll_rad = m[(2, 1)].atan2(-s_yaw * m[(0, 1)]);
            return Self { pitch_rad: 0.0, yaw_rad, roll_rad };
        }
        let pitch_rad = (-bz).atan2(bx);
        // 1_zy = −cosψ sinφ, 1_yy = cosψ cosφ.
        let roll_rad = (-m[(1, 2)]).atan2(m[(1, 1)]);
        Self { pitch_rad, yaw_rad, roll_rad }
    }

    /// Euler angles from body axes 1_b and 1_y in plumbline components, §3.5 eq. (8);
    /// 1_z = 1_b × 1_y (eq. (7)). The axes must be unit and orthogonal to
    /// [`AXES_ORTHONORMALITY_TOL`].
    pub fn from_body_axes(x_b: &Vector3<f64>, y_b: &Vector3<f64>) -> Result<Self, FrameError> {
        finite_vec("x_b", x_b)?;
        finite_vec("y_b", y_b)?;
        let err = (x_b.norm() - 1.0).abs().max((y_b.norm() - 1.0).abs()).max(x_b.dot(y_b).abs());
        if err > AXES_ORTHONORMALITY_TOL {
            return Err(FrameError::OutOfRange {
                quantity: "body axes orthonormality error",
                value: err,
                allowed: "<= 1e-6 (unit, orthogonal 1_b and 1_y)",
            });
        }
        let z_b = x_b.cross(y_b);
        Ok(Self::from_t_bp(&Dcm::from_columns_unchecked(x_b, y_b, &z_b)))
    }

    /// Checks that the angles are finite.
    pub fn validate(&self) -> Result<(), FrameError> {
        finite("pitch_rad", self.pitch_rad)?;
        finite("yaw_rad", self.yaw_rad)?;
        finite("roll_rad", self.roll_rad)?;
        Ok(())
    }
}

/// Yaw–pitch–roll (3-2-1) Euler angles of the body frame relative to NED (§12.2.2 plots).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawPitchRoll {
    /// Yaw (heading) ψ about NED Z (down), from north towards east, rad.
    pub yaw_rad: f64,
    /// Pitch θ about the intermediate Y, nose up positive, rad.
    pub pitch_rad: f64,
    /// Roll (bank) φ about body X, rad.
    pub roll_rad: f64,
}

impl YawPitchRoll {
    /// C_NB = R_z(ψ) R_y(θ) R_x(φ), body → NED.
    pub fn dcm_ned_body(&self) -> Dcm<Ned, Body> {
        Dcm::from_matrix_unchecked(
            rot_z(self.yaw_rad) * rot_y(self.pitch_rad) * rot_x(self.roll_rad),
        )
    }

    /// Angles from a body → NED DCM (ranges and gimbal-lock convention in the module doc).
    pub fn from_dcm_ned_body(dcm_ned_body: &Dcm<Ned, Body>) -> Self {
        let m = dcm_ned_body.matrix();
        let cos_pitch = m[(0, 0)].hypot(m[(1, 0)]);
        let pitch_rad = (-m[(2, 0)]).atan2(cos_pitch);
        if cos_pitch < GIMBAL_LOCK_TOL {
            // φ = 0: C = R_z(ψ) R_y(θ), C_01 = −sinψ, C_11 = cosψ.
            return Self { yaw_rad: (-m[(0, 1)]).atan2(m[(1, 1)]), pitch_rad, roll_rad: 0.0 };
        }
        Self {
            yaw_rad: m[(1, 0)].atan2(m[(0, 0)]),
            pitch_rad,
            roll_rad: m[(2, 1)].atan2(m[(2, 2)]),
        }
    }

    /// The angles w.r.t. the NED frame `dcm_ned_eci` (e.g. [`crate::LaunchSite::dcm_ned_eci`])
    /// of body axes given in ECI components: C_NB = C_NE · [1_b 1_y 1_z]_ECI. The axes must be
    /// orthonormal and right-handed (e.g. a [`crate::ZeroSideslipFrame`]'s); not checked.
    pub fn from_body_axes_eci(dcm_ned_eci: &Dcm<Ned, Eci>, axes_eci: &BodyAxes) -> Self {
        Self::from_dcm_ned_body(&(*dcm_ned_eci * axes_eci.to_dcm::<Eci>()))
    }

    /// Yaw ψ and pitch θ, rad, of a body axis 1_b given in NED components (any length; the
    /// angles need no roll): ψ = atan2(e, n), θ = atan2(−d, √(n² + e²)) (module doc). A
    /// vertical axis gives ψ = 0 (the heading is undefined there); a zero axis gives (0, 0).
    pub fn yaw_pitch_of_axis_rad(x_b_ned: &Vector3<f64>) -> (f64, f64) {
        let horizontal = x_b_ned.x.hypot(x_b_ned.y);
        let yaw_rad = if horizontal > GIMBAL_LOCK_TOL * x_b_ned.norm() {
            x_b_ned.y.atan2(x_b_ned.x)
        } else {
            0.0
        };
        (yaw_rad, (-x_b_ned.z).atan2(horizontal))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, PI};
    use proptest::prelude::*;

    const ROT_TOL: f64 = 1e-13;
    /// Angle round-trip tolerance away from gimbal lock, rad.
    const ANGLE_TOL_RAD: f64 = 1e-10;

    #[test]
    fn t_bp_is_the_2_3_1_product() {
        let a = PitchYawRoll { pitch_rad: 0.3, yaw_rad: -0.2, roll_rad: 1.1 };
        let product = rot_y(a.pitch_rad) * rot_z(a.yaw_rad) * rot_x(a.roll_rad);
        assert!((a.t_bp().matrix() - product).amax() < ROT_TOL);
        let ax = a.body_axes();
        // eq. (5)
        let (t, p) = (a.pitch_rad, a.yaw_rad);
        let b = Vector3::new(t.cos() * p.cos(), p.sin(), -t.sin() * p.cos());
        assert!((ax.x_b - b).norm() < ROT_TOL);
        assert!((ax.z_b - ax.x_b.cross(&ax.y_b)).norm() < ROT_TOL);
        assert_eq!(ax.n_b(), -ax.z_b);
        assert_eq!(ax.to_dcm::<Plumbline>(), a.t_bp());
    }

    #[test]
    fn zero_angles_point_up_and_pitch_tilts_downrange() {
        let up = PitchYawRoll { pitch_rad: 0.0, yaw_rad: 0.0, roll_rad: 0.0 };
        assert!((up.body_axes().x_b - Vector3::x()).norm() < ROT_TOL);
        // Pitch −90°: nose along +Z_P (downrange, horizontal).
        let down = PitchYawRoll { pitch_rad: -FRAC_PI_2, ..up };
        assert!((down.body_axes().x_b - Vector3::z()).norm() < ROT_TOL);
    }

    #[test]
    fn gimbal_lock_convention() {
        for yaw in [FRAC_PI_2, -FRAC_PI_2] {
            let a = PitchYawRoll { pitch_rad: 0.4, yaw_rad: yaw, roll_rad: 0.3 };
            let back = PitchYawRoll::from_t_bp(&a.t_bp());
            assert_eq!(back.pitch_rad, 0.0);
            assert!((back.yaw_rad - yaw).abs() < 1e-7);
            // Same attitude even though the angles differ.
            assert!((back.t_bp().matrix() - a.t_bp().matrix()).amax() < 1e-7);
        }
        for pitch in [FRAC_PI_2, -FRAC_PI_2] {
            let a = YawPitchRoll { yaw_rad: 0.4, pitch_rad: pitch, roll_rad: -0.9 };
            let back = YawPitchRoll::from_dcm_ned_body(&a.dcm_ned_body());
            assert_eq!(back.roll_rad, 0.0);
            assert!((back.dcm_ned_body().matrix() - a.dcm_ned_body().matrix()).amax() < 1e-7);
        }
    }

    #[test]
    fn near_gimbal_lock_keeps_the_attitude() {
        // Just inside and just outside the lock tolerance the reconstructed attitude agrees.
        for d in [1e-9, 1e-7, 1e-5] {
            let a = PitchYawRoll { pitch_rad: 0.8, yaw_rad: FRAC_PI_2 - d, roll_rad: -0.4 };
            let back = PitchYawRoll::from_t_bp(&a.t_bp());
            assert!((back.t_bp().matrix() - a.t_bp().matrix()).amax() < 1e-6, "d {d}");
        }
    }

    #[test]
    fn from_body_axes_validates() {
        assert!(PitchYawRoll::from_body_axes(&Vector3::x(), &Vector3::x()).is_err());
        assert!(PitchYawRoll::from_body_axes(&(Vector3::x() * 2.0), &Vector3::y()).is_err());
        let a = PitchYawRoll::from_body_axes(&Vector3::x(), &Vector3::y()).unwrap();
        assert_eq!((a.pitch_rad, a.yaw_rad, a.roll_rad), (0.0, 0.0, 0.0));
    }

    #[test]
    fn ned_heading_convention() {
        // Yaw 90°, pitch 10°: nose east, 10° above the horizon (NED z negative).
        let a = YawPitchRoll { yaw_rad: FRAC_PI_2, pitch_rad: 10_f64.to_radians(), roll_rad: 0.0 };
        let nose = a.dcm_ned_body().apply(&Vector3::x());
        assert!(nose.y > 0.98 && nose.z < 0.0 && nose.x.abs() < 1e-12);
    }

    /// The pad of LC-39B (geodetic 28.627°, −80.621°), ECI X through Greenwich at lift-off.
    fn pad() -> crate::LaunchSite {
        crate::LaunchSite::from_geodetic(
            28.627_222_f64.to_radians(),
            -80.620_833_f64.to_radians(),
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn ned_known_attitudes_at_the_pad() {
        let site = pad();
        let c_ne = site.dcm_ned_eci();
        let c_en = c_ne.transpose();
        let (north, east, down) =
            (c_en.apply(&Vector3::x()), c_en.apply(&Vector3::y()), c_en.apply(&Vector3::z()));
        // A vertical body axis (along the geodetic up) reads pitch 90°, in either API.
        let (_, pitch) = YawPitchRoll::yaw_pitch_of_axis_rad(&c_ne.apply(&-down));
        assert!((pitch - FRAC_PI_2).abs() < 1e-12, "pitch {pitch}");
        let vertical = BodyAxes { x_b: -down, y_b: east, z_b: (-down).cross(&east) };
        let a = YawPitchRoll::from_body_axes_eci(&c_ne, &vertical);
        assert!((a.pitch_rad - FRAC_PI_2).abs() < 1e-7 && a.roll_rad == 0.0);
        // Gimbal lock: ψ is the heading of 1_z (here 1_z = up × east = north, so ψ = 0).
        assert!((vertical.z_b - north).norm() < 1e-12);
        assert!(a.yaw_rad.abs() < 1e-7, "yaw {}", a.yaw_rad);
        // The geocentric radial (the plumbline X_P) is 89.84° up at KSC: NED is geodetic.
        let radial = site.position_eci_m(0.0).normalize();
        let (yaw_r, pitch_r) = YawPitchRoll::yaw_pitch_of_axis_rad(&c_ne.apply(&radial));
        let tilt = site.geodetic_latitude_rad() - site.geocentric_latitude_rad();
        assert!((pitch_r - (FRAC_PI_2 - tilt)).abs() < 1e-9, "{pitch_r} {tilt}");
        assert!(tilt.to_degrees() > 0.15 && tilt.to_degrees() < 0.18);
        assert!((yaw_r.abs() - PI).abs() < 1e-9, "the radial leans south: yaw {yaw_r}");
        // A horizontal body axis due east, wings level (1_y south, 1_z down): ψ = 90°, θ = φ = 0.
        let east_level = BodyAxes { x_b: east, y_b: -north, z_b: east.cross(&-north) };
        assert!((east_level.z_b - down).norm() < 1e-12);
        let a = YawPitchRoll::from_body_axes_eci(&c_ne, &east_level);
        assert!((a.yaw_rad - FRAC_PI_2).abs() < 1e-12);
        assert!(a.pitch_rad.abs() < 1e-12 && a.roll_rad.abs() < 1e-12);
        let (yaw, pitch) = YawPitchRoll::yaw_pitch_of_axis_rad(&c_ne.apply(&east));
        assert!((yaw - FRAC_PI_2).abs() < 1e-12 && pitch.abs() < 1e-12);
        // Rolled heads-down (1_y north, 1_z up): the same ψ, θ and φ = 180°.
        let east_inverted = BodyAxes { x_b: east, y_b: north, z_b: east.cross(&north) };
        let a = YawPitchRoll::from_body_axes_eci(&c_ne, &east_inverted);
        assert!((a.yaw_rad - FRAC_PI_2).abs() < 1e-12 && a.pitch_rad.abs() < 1e-12);
        assert!((a.roll_rad.abs() - PI).abs() < 1e-12, "roll {}", a.roll_rad);
        // 30° up towards the north-east: ψ = 45°, θ = 30°.
        let ne = (north + east).normalize();
        let x = ne * 30_f64.to_radians().cos() - down * 30_f64.to_radians().sin();
        let (yaw, pitch) = YawPitchRoll::yaw_pitch_of_axis_rad(&c_ne.apply(&(x * 3.0)));
        assert!((yaw - 45_f64.to_radians()).abs() < 1e-12);
        assert!((pitch - 30_f64.to_radians()).abs() < 1e-12);
        assert_eq!(YawPitchRoll::yaw_pitch_of_axis_rad(&Vector3::zeros()), (0.0, 0.0));
    }

    proptest! {
        #[test]
        fn prop_ned_angles_round_trip_through_eci(
            yaw in -PI + 1e-3..PI, pitch in -1.5..1.5f64, roll in -PI + 1e-3..PI,
            lat in -1.4..1.4f64, lon in -PI..PI,
        ) {
            // angles → C_NB → body axes in ECI → angles, at any site.
            let site = crate::LaunchSite::from_geodetic(lat, lon, 0.0).unwrap();
            let c_ne = site.dcm_ned_eci();
            let a = YawPitchRoll { yaw_rad: yaw, pitch_rad: pitch, roll_rad: roll };
            let axes_eci = BodyAxes::from_dcm(&(c_ne.transpose() * a.dcm_ned_body()));
            let back = YawPitchRoll::from_body_axes_eci(&c_ne, &axes_eci);
            prop_assert!((back.yaw_rad - yaw).abs() < ANGLE_TOL_RAD);
            prop_assert!((back.pitch_rad - pitch).abs() < ANGLE_TOL_RAD);
            prop_assert!((back.roll_rad - roll).abs() < ANGLE_TOL_RAD);
            let (y2, p2) = YawPitchRoll::yaw_pitch_of_axis_rad(&c_ne.apply(&axes_eci.x_b));
            prop_assert!((y2 - yaw).abs() < ANGLE_TOL_RAD && (p2 - pitch).abs() < ANGLE_TOL_RAD);
        }

        #[test]
        fn prop_pitch_yaw_roll_round_trip(
            pitch in -PI + 1e-3..PI, yaw in -1.5..1.5f64, roll in -PI + 1e-3..PI,
        ) {
            let a = PitchYawRoll { pitch_rad: pitch, yaw_rad: yaw, roll_rad: roll };
            let t = a.t_bp();
            prop_assert!(t.orthonormality_error() < ROT_TOL);
            prop_assert!((t.matrix().determinant() - 1.0).abs() < ROT_TOL);
            let back = PitchYawRoll::from_t_bp(&t);
            prop_assert!((back.pitch_rad - pitch).abs() < ANGLE_TOL_RAD);
            prop_assert!((back.yaw_rad - yaw).abs() < ANGLE_TOL_RAD);
            prop_assert!((back.roll_rad - roll).abs() < ANGLE_TOL_RAD);
            let ax = a.body_axes();
            let back2 = PitchYawRoll::from_body_axes(&ax.x_b, &ax.y_b).unwrap();
            prop_assert!((back2.t_bp().matrix() - t.matrix()).amax() < 1e-12);
        }

        #[test]
        fn prop_yaw_pitch_roll_round_trip(
            yaw in -PI + 1e-3..PI, pitch in -1.5..1.5f64, roll in -PI + 1e-3..PI,
        ) {
            let a = YawPitchRoll { yaw_rad: yaw, pitch_rad: pitch, roll_rad: roll };
            let back = YawPitchRoll::from_dcm_ned_body(&a.dcm_ned_body());
            prop_assert!((back.yaw_rad - yaw).abs() < ANGLE_TOL_RAD);
            prop_assert!((back.pitch_rad - pitch).abs() < ANGLE_TOL_RAD);
            prop_assert!((back.roll_rad - roll).abs() < ANGLE_TOL_RAD);
        }

        #[test]
        fn prop_any_attitude_reconstructs(pitch in -7.0..7.0f64, yaw in -7.0..7.0f64, roll in -7.0..7.0f64) {
            // Angles outside the principal ranges (or any attitude) map back to an equivalent set.
            let t = PitchYawRoll { pitch_rad: pitch, yaw_rad: yaw, roll_rad: roll }.t_bp();
            let back = PitchYawRoll::from_t_bp(&t).t_bp();
            prop_assert!((back.matrix() - t.matrix()).amax() < 1e-6);
        }
    }
}
