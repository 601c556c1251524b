//! The zero-sideslip body frame of §4.3: given the body axis 1_b and the Earth-relative velocity
//! V_r, the plane of symmetry contains both, and the frame follows from the signed angle of
//! attack α (eqs. (5)–(9)); plus the "heads-up" lateral axis of eq. (4), the heads-up /
//! heads-down roll convention of the body frame ([`RollConvention`]) and the total angle of
//! attack.
//!
//! # Heads-up and heads-down (§4.3 eq. (4))
//! §4.3 builds 1_z (and with it the plane of symmetry) so that the vehicle flies a 0°
//! ("heads-up") or 180° ("heads-down", the Shuttle) bank angle: heads-up takes
//! 1_y = 1_b × r/‖1_b × r‖ (eq. (4)), so that for a vehicle pitched over downrange 1_z points
//! towards the Earth and 1_n = −1_z away from it; heads-down takes the opposite lateral axis,
//! 1_y = −1_b × r/‖1_b × r‖, the same frame rolled by 180° about 1_b (1_z away from the Earth).
//! [`RollConvention::reference_y_axis`] is that axis; passed as the reference y_ref of
//! [`ZeroSideslipFrame::new`] it gives the zero-sideslip frame of the chosen convention, and
//! [`RollConvention::orient`] turns a heads-up zero-sideslip frame into it (1_y, 1_z and the
//! sign of α flip; 1_b, |α| and the direction of the normal force N·sgn(α)·1_n do not).
//!
//! # Sign of α and continuity (eq. (9))
//! With c = 1_Vr × 1_b, |c| = |sin α| (eq. (7)). The lateral axis is 1_y = c/sin α (eq. (9)),
//! which stays continuous when 1_b sweeps through 1_Vr only if the sign of α changes there. The
//! sign is therefore chosen from a caller-supplied **reference lateral axis** y_ref:
//! ```text
//! s  = +1 if c · y_ref >= 0, else −1
//! α  = s · atan2(|c|, 1_b · 1_Vr)           ∈ (−π, π]
//! 1_y = s · c/|c|  (= c/sin α),  1_z = 1_b × 1_y,  1_n = −1_z   (eqs. (6)/(8))
//! ```
//! Pass as y_ref the previous guidance cycle's 1_y (continuity in time), or, at start-up, the
//! heads-up axis of eq. (4), [`heads_up_y_axis`] = 1_b × r/‖1_b × r‖ — then α > 0 means the nose
//! is above the relative wind in the heads-up sense (N along +1_n pushes the vehicle "up").
//! Standard convention check: in body axes V_r = V(cos α, 0, sin α) gives
//! 1_Vr × 1_b = sin α·1_y.
//!
//! # Degenerate cases
//! - α → 0 (or π): when |c| ≤ [`ALPHA_ZERO_SIN_TOL`], 1_y is the component of y_ref normal to
//!   1_b (normalised) and α = 0 (or π if 1_b is opposite to V_r). The frame is then continuous
//!   with its neighbours as long as y_ref is.
//! - V_r = 0 (on the pad, or in a dead-calm co-rotating state): α is undefined; α = 0 and 1_y
//!   comes from y_ref as above. Callers that want a speed threshold (e.g. below 1 m/s) pass
//!   V_r = 0 below it.
//! - 1_b = 0, non-finite input, or y_ref parallel to 1_b when it is needed:
//!   [`FrameError::DegenerateVector`] / [`FrameError::NotFinite`].

use crate::error::{FrameError, finite_vec};
use crate::euler::BodyAxes;
use nalgebra::Vector3;

/// |sin α| at or below which α is treated as 0 (or π) and 1_y is taken from the reference axis
/// (α below ≈ 2e-7 arcsec: far below any aerodynamic significance).
pub const ALPHA_ZERO_SIN_TOL: f64 = 1e-12;

/// Minimum norm of the component of the reference lateral axis normal to 1_b (relative to
/// ‖y_ref‖) for it to define 1_y.
pub const REFERENCE_AXIS_TOL: f64 = 1e-9;

/// The zero-sideslip body frame of §4.3, in the frame of the input vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroSideslipFrame {
    /// Signed angle of attack α ∈ (−π, π], rad (sign convention in the module doc).
    pub alpha_rad: f64,
    /// Body axes: 1_b, 1_y (eq. (9)), 1_z = 1_b × 1_y.
    pub axes: BodyAxes,
}

impl ZeroSideslipFrame {
    /// Builds the frame from the body axis `x_b` (any length > 0; normalised), the Earth-relative
    /// velocity `v_rel` (any units; V_r = V − ω̄_E × r − V_w, §4.4 eq. (14)) and the reference
    /// lateral axis `y_ref` that fixes the sign of α.
    pub fn new(
        x_b: &Vector3<f64>,
        v_rel: &Vector3<f64>,
        y_ref: &Vector3<f64>,
    ) -> Result<Self, FrameError> {
        finite_vec("x_b", x_b)?;
        finite_vec("v_rel", v_rel)?;
        finite_vec("y_ref", y_ref)?;
        let b = unit(x_b, "body axis 1_b is zero")?;
        let v_norm = v_rel.norm();
        if v_norm > 0.0 {
            let v_hat = v_rel / v_norm;
            let c = v_hat.cross(&b);
            let sin_abs = c.norm();
            let cos_a = b.dot(&v_hat);
            if sin_abs > ALPHA_ZERO_SIN_TOL {
                let s = if c.dot(y_ref) >= 0.0 { 1.0 } else { -1.0 };
                let y = c * (s / sin_abs);
                return Ok(Self::from_b_y(s * sin_abs.atan2(cos_a), b, y));
            }
            let alpha_rad = if cos_a < 0.0 { core::f64::consts::PI } else { 0.0 };
            return Ok(Self::from_b_y(alpha_rad, b, reference_lateral(&b, y_ref)?));
        }
        Ok(Self::from_b_y(0.0, b, reference_lateral(&b, y_ref)?))
    }

    fn from_b_y(alpha_rad: f64, b: Vector3<f64>, y: Vector3<f64>) -> Self {
        Self { alpha_rad, axes: BodyAxes { x_b: b, y_b: y, z_b: b.cross(&y) } }
    }

    /// Body-normal unit vector 1_n = −1_z (§4.3 eqs. (6)/(8)), the direction of the normal
    /// aerodynamic force N.
    pub fn n_b(&self) -> Vector3<f64> {
        -self.axes.z_b
    }
}

/// The "heads-up" lateral axis 1_y = 1_b × r/‖1_b × r‖ of §4.3 eq. (4) (use −1_y for
/// heads-down). Error if 1_b is parallel to r (vertical flight) or either is zero.
pub fn heads_up_y_axis(x_b: &Vector3<f64>, r: &Vector3<f64>) -> Result<Vector3<f64>, FrameError> {
    finite_vec("x_b", x_b)?;
    finite_vec("r", r)?;
    let c = x_b.cross(r);
    let scale = x_b.norm() * r.norm();
    if c.norm() <= REFERENCE_AXIS_TOL * scale || scale == 0.0 {
        return Err(FrameError::DegenerateVector {
            what: "heads-up axis: 1_b parallel to r (vertical) or zero",
        });
    }
    Ok(c.normalize())
}

/// The roll convention of the body frame, §4.3 eq. (4): which side of the plane of symmetry is
/// "up" (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RollConvention {
    /// 0° bank: 1_y = 1_b × r/‖1_b × r‖ (eq. (4)); 1_z towards the Earth once pitched over.
    #[default]
    HeadsUp,
    /// 180° bank: 1_y = −1_b × r/‖1_b × r‖; 1_z away from the Earth (the Shuttle, §4.3).
    HeadsDown,
}

impl RollConvention {
    /// +1 for heads-up, −1 for heads-down: the factor on the eq. (4) lateral axis.
    pub fn sign(self) -> f64 {
        match self {
            Self::HeadsUp => 1.0,
            Self::HeadsDown => -1.0,
        }
    }

    /// The bank angle of the convention about 1_b relative to heads-up, rad (0 or π).
    pub fn bank_rad(self) -> f64 {
        match self {
            Self::HeadsUp => 0.0,
            Self::HeadsDown => core::f64::consts::PI,
        }
    }

    /// The reference lateral axis of the convention, ±[`heads_up_y_axis`] (eq. (4)), in the
    /// frame of `x_b` and `r`. Errors as [`heads_up_y_axis`] (1_b parallel to r, zero input).
    pub fn reference_y_axis(
        self,
        x_b: &Vector3<f64>,
        r: &Vector3<f64>,
    ) -> Result<Vector3<f64>, FrameError> {
        Ok(heads_up_y_axis(x_b, r)? * self.sign())
    }

    /// A zero-sideslip frame built with a heads-up reference, in this convention: unchanged for
    /// heads-up; for heads-down rolled by 180° about 1_b (1_y → −1_y, 1_z → −1_z, α → −α).
    /// The geometry the forces depend on (1_b, |α|, sgn(α)·1_n) is the same either way.
    pub fn orient(self, frame: ZeroSideslipFrame) -> ZeroSideslipFrame {
        match self {
            Self::HeadsUp => frame,
            Self::HeadsDown => ZeroSideslipFrame {
                alpha_rad: -frame.alpha_rad,
                axes: BodyAxes { x_b: frame.axes.x_b, y_b: -frame.axes.y_b, z_b: -frame.axes.z_b },
            },
        }
    }
}

/// Total angle of attack α_t = acos(1_b·1_Vr) ∈ [0, π], rad (§4.3 eq. (7)), with the cosine
/// clamped to [−1, 1]. Error if either vector is zero.
pub fn total_angle_of_attack_rad(
    x_b: &Vector3<f64>,
    v_rel: &Vector3<f64>,
) -> Result<f64, FrameError> {
    finite_vec("x_b", x_b)?;
    finite_vec("v_rel", v_rel)?;
    let b = unit(x_b, "body axis 1_b is zero")?;
    let v = unit(v_rel, "relative velocity V_r is zero")?;
    // atan2 of |b × v| and b·v keeps full precision near α = 0, where acos(b·v) loses it
    // (angles below ~1e-8 rad would read as 0).
    Ok(b.cross(&v).norm().atan2(b.dot(&v)))
}

fn unit(v: &Vector3<f64>, what: &'static str) -> Result<Vector3<f64>, FrameError> {
    let n = v.norm();
    if n > 0.0 && n.is_finite() { Ok(v / n) } else { Err(FrameError::DegenerateVector { what }) }
}

fn reference_lateral(b: &Vector3<f64>, y_ref: &Vector3<f64>) -> Result<Vector3<f64>, FrameError> {
    let y = y_ref - b * b.dot(y_ref);
    let n = y.norm();
    if n > REFERENCE_AXIS_TOL * y_ref.norm() && n > 0.0 {
        Ok(y / n)
    } else {
        Err(FrameError::DegenerateVector {
            what: "reference lateral axis y_ref is zero or parallel to 1_b",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const ORTHO_TOL: f64 = 1e-12;

    #[track_caller]
    fn check_orthonormal(f: &ZeroSideslipFrame) {
        let a = &f.axes;
        for (v, w) in [(a.x_b, a.y_b), (a.y_b, a.z_b), (a.x_b, a.z_b)] {
            assert!(v.dot(&w).abs() < ORTHO_TOL);
        }
        for v in [a.x_b, a.y_b, a.z_b] {
            assert!((v.norm() - 1.0).abs() < ORTHO_TOL);
        }
        assert!((a.x_b.cross(&a.y_b) - a.z_b).norm() < ORTHO_TOL);
    }

    #[test]
    fn standard_alpha_convention() {
        // Body axes = identity; V_r = (cos α, 0, sin α): positive α with y_ref = +Y.
        let alpha = 0.2_f64;
        let v = Vector3::new(alpha.cos(), 0.0, alpha.sin()) * 300.0;
        let f = ZeroSideslipFrame::new(&Vector3::x(), &v, &Vector3::y()).unwrap();
        assert!((f.alpha_rad - alpha).abs() < 1e-15);
        assert!((f.axes.y_b - Vector3::y()).norm() < 1e-15);
        assert!((f.axes.z_b - Vector3::z()).norm() < 1e-15);
        assert!((f.n_b() + Vector3::z()).norm() < 1e-15);
        // eq. (6): for α > 0, 1_n = 1_b × (1_b × V_r)/‖1_b × V_r‖.
        let b = Vector3::x();
        let n6 = b.cross(&b.cross(&v)) / b.cross(&v).norm();
        assert!((f.n_b() - n6).norm() < 1e-15);
        // Flipping the reference flips α and 1_y but not the geometry of 1_b.
        let g = ZeroSideslipFrame::new(&Vector3::x(), &v, &-Vector3::y()).unwrap();
        assert!((g.alpha_rad + alpha).abs() < 1e-15);
        assert!((g.axes.y_b + Vector3::y()).norm() < 1e-15);
        // eq. (8) for α < 0: 1_n = 1_b × (V_r × 1_b)/‖1_b × V_r‖.
        let n8 = b.cross(&v.cross(&b)) / b.cross(&v).norm();
        assert!((g.n_b() - n8).norm() < 1e-15);
        assert!((total_angle_of_attack_rad(&Vector3::x(), &v).unwrap() - alpha).abs() < 1e-15);
    }

    #[test]
    fn alpha_sign_is_continuous_through_zero() {
        // Sweep 1_b through V_r in the X–Z plane; carry y_ref from the previous cycle.
        let v = Vector3::new(1.0, 0.0, 0.0) * 1000.0;
        let mut y_ref = Vector3::y();
        let mut prev: Option<ZeroSideslipFrame> = None;
        let n = 201;
        for k in 0..n {
            let a = -0.1 + 0.2 * k as f64 / (n - 1) as f64; // includes a = 0 exactly (k = 100)
            let b = Vector3::new(a.cos(), 0.0, -a.sin());
            let f = ZeroSideslipFrame::new(&b, &v, &y_ref).unwrap();
            check_orthonormal(&f);
            // 1_b = R_y(a)·1_Vr: nose "up" by a relative to the wind (heads-up y_ref = +Y).
            assert!((f.alpha_rad - a).abs() < 1e-12, "k {k}: alpha {} vs {a}", f.alpha_rad);
            if let Some(p) = prev {
                assert!((f.axes.y_b - p.axes.y_b).norm() < 1e-12, "1_y jumped at k {k}");
                assert!((f.n_b() - p.n_b()).norm() < 0.01, "1_n jumped at k {k}");
            }
            y_ref = f.axes.y_b;
            prev = Some(f);
        }
    }

    #[test]
    fn degenerate_inputs() {
        let y = Vector3::y();
        assert!(ZeroSideslipFrame::new(&Vector3::zeros(), &Vector3::x(), &y).is_err());
        // α = 0 with y_ref parallel to 1_b: no lateral axis.
        assert!(ZeroSideslipFrame::new(&Vector3::x(), &Vector3::x(), &Vector3::x()).is_err());
        // V_r = 0: α = 0, 1_y from y_ref projected normal to 1_b.
        let f =
            ZeroSideslipFrame::new(&Vector3::x(), &Vector3::zeros(), &Vector3::new(0.3, 1.0, 0.0))
                .unwrap();
        assert_eq!(f.alpha_rad, 0.0);
        assert!((f.axes.y_b - Vector3::y()).norm() < 1e-15);
        // Tail-first: α = π.
        let f = ZeroSideslipFrame::new(&Vector3::x(), &-Vector3::x(), &y).unwrap();
        assert_eq!(f.alpha_rad, core::f64::consts::PI);
        assert!(
            ZeroSideslipFrame::new(&Vector3::x(), &Vector3::new(f64::NAN, 0.0, 0.0), &y).is_err()
        );
        assert!(total_angle_of_attack_rad(&Vector3::x(), &Vector3::zeros()).is_err());
        assert!(heads_up_y_axis(&Vector3::x(), &(Vector3::x() * 7e6)).is_err());
        let hu = heads_up_y_axis(&Vector3::z(), &(Vector3::x() * 7e6)).unwrap();
        assert!((hu - Vector3::y()).norm() < 1e-15);
    }

    #[test]
    fn heads_down_is_heads_up_rolled_by_180_deg() {
        // Pitched over due east at the equator (x = up, y = east, z = north): heads-up 1_z
        // points down (towards the Earth), heads-down up.
        let r = Vector3::x() * 6.4e6;
        let b = Vector3::new(0.5, 0.75_f64.sqrt(), 0.0); // 60° below the vertical, eastwards
        let up = RollConvention::HeadsUp.reference_y_axis(&b, &r).unwrap();
        let down = RollConvention::HeadsDown.reference_y_axis(&b, &r).unwrap();
        assert!((up - heads_up_y_axis(&b, &r).unwrap()).norm() < 1e-15);
        assert!((up + down).norm() < 1e-15);
        // Heads-up: 1_y to the right looking east = south (−z), 1_z = 1_b × 1_y below 1_b.
        assert!((up + Vector3::z()).norm() < 1e-15);
        let z_up = b.cross(&up);
        let z_down = b.cross(&down);
        assert!(z_up.dot(&r) < 0.0 && z_down.dot(&r) > 0.0);
        assert_eq!(RollConvention::default(), RollConvention::HeadsUp);
        assert_eq!(RollConvention::HeadsDown.bank_rad(), core::f64::consts::PI);
        // orient() of the heads-up frame = the frame built with the heads-down reference.
        let v = Vector3::new(0.45, 0.8, 0.1) * 900.0;
        let hu = ZeroSideslipFrame::new(&b, &v, &up).unwrap();
        let hd = ZeroSideslipFrame::new(&b, &v, &down).unwrap();
        let oriented = RollConvention::HeadsDown.orient(hu);
        assert!(hu.alpha_rad.abs() > 0.01);
        assert!((oriented.alpha_rad - hd.alpha_rad).abs() < 1e-15);
        assert!((oriented.axes.y_b - hd.axes.y_b).norm() < 1e-15);
        assert!((oriented.axes.z_b - hd.axes.z_b).norm() < 1e-15);
        // The normal-force direction sgn(α)·1_n is the same in both conventions.
        let n_hu = hu.n_b() * hu.alpha_rad.signum();
        let n_hd = oriented.n_b() * oriented.alpha_rad.signum();
        assert!((n_hu - n_hd).norm() < 1e-15);
        assert_eq!(RollConvention::HeadsUp.orient(hu), hu);
        assert!(RollConvention::HeadsDown.reference_y_axis(&r, &r).is_err());
    }

    proptest! {
        #[test]
        fn prop_frame_is_orthonormal_and_consistent(
            bx in -1.0..1.0f64, by in -1.0..1.0f64, bz in -1.0..1.0f64,
            vx in -1.0..1.0f64, vy in -1.0..1.0f64, vz in -1.0..1.0f64,
            rx in -1.0..1.0f64, ry in -1.0..1.0f64, rz in -1.0..1.0f64,
        ) {
            let b = Vector3::new(bx, by, bz);
            let v = Vector3::new(vx, vy, vz) * 2000.0;
            let y_ref = Vector3::new(rx, ry, rz);
            prop_assume!(b.norm() > 1e-3 && v.norm() > 1e-3 && b.normalize().cross(&v.normalize()).norm() > 1e-6);
            let f = ZeroSideslipFrame::new(&b, &v, &y_ref).unwrap();
            check_orthonormal(&f);
            // V_r lies in the plane of symmetry (zero sideslip) and makes angle α with 1_b.
            let vh = v.normalize();
            prop_assert!(vh.dot(&f.axes.y_b).abs() < 1e-12);
            prop_assert!((vh.dot(&f.axes.x_b) - f.alpha_rad.cos()).abs() < 1e-12);
            // eq. (9): 1_y sin α = 1_Vr × 1_b.
            prop_assert!((f.axes.y_b * f.alpha_rad.sin() - vh.cross(&f.axes.x_b)).norm() < 1e-12);
            prop_assert!(f.axes.y_b.dot(&y_ref) >= -1e-12);
            let at = total_angle_of_attack_rad(&b, &v).unwrap();
            prop_assert!((at - f.alpha_rad.abs()).abs() < 1e-9);
        }
    }
}
