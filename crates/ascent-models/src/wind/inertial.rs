//! The wind of a [`WindProfile`] as a 3-vector in an inertial frame, and its position derivative
//! `∂V_w/∂r` for the costate equations (report §4.4 eq. (14)).

use nalgebra::{Matrix3, Vector3};

use super::WindProfile;
use crate::ModelError;

/// Distance from the polar axis, relative to |r|, below which the local east is undefined
/// (≈ 6 mm at the Earth's radius).
const MIN_SIN_COLATITUDE: f64 = 1e-9;

/// The wind velocity relative to the rotating Earth, expressed in an inertial frame, with its
/// derivatives (report §4.4 eq. (14): `V_r = V − ω_E × r − V_w`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertialWind {
    /// `V_w`: wind velocity in the inertial frame's components (m/s).
    pub v_w_m_s: Vector3<f64>,
    /// `dV_w/dh`: derivative of `V_w` with respect to altitude at fixed local frame (1/s).
    pub d_v_w_d_alt_1_s: Vector3<f64>,
    /// `∂V_w/∂r` (1/s), row i = component i of `V_w`, column j = position component j:
    /// `dV_w/dh ⊗ ∇h` plus the rotation of the local east/north axes with position.
    pub d_v_w_d_r_1_s: Matrix3<f64>,
}

impl WindProfile {
    /// Wind at inertial position `r_m` (m) and altitude `alt_m` (m), as a horizontal inertial
    /// 3-vector, with `pole_unit` the Earth's north-pole direction in the same inertial frame
    /// (normalised here; only its direction matters).
    ///
    /// Local axes: `up = r/|r|`, `east = (1_N × up)/|1_N × up|`, `north = up × east`;
    /// `V_w = w_E(h)·east + w_N(h)·north`.
    ///
    /// The derivative is
    /// ```text
    /// ∂V_w/∂r = (w_E'(h)·east + w_N'(h)·north) ⊗ ∇h  +  w_E·∂east/∂r + w_N·∂north/∂r
    /// ```
    /// with `∇h` taken as `up` (exact for the spherical altitude `h = |r| − R`; for geodetic
    /// altitude the true gradient is the ellipsoid normal, ≤ 0.19° from `up`, a relative error
    /// below 3.4e-3 in the altitude term). The axis-rotation terms are of order `|w|/|r|`
    /// (≈ 1e-5 1/s), three orders below the altitude term at jet level; they are included.
    ///
    /// Errors: non-finite inputs, `r_m = 0`, a zero pole vector, or a position on the polar
    /// axis (where east is undefined).
    pub fn inertial(
        &self,
        r_m: &Vector3<f64>,
        alt_m: f64,
        pole_unit: &Vector3<f64>,
    ) -> Result<InertialWind, ModelError> {
        if let Some(&x) = r_m.iter().chain(pole_unit.iter()).find(|x| !x.is_finite()) {
            return Err(ModelError::NotFinite {
                quantity: "inertial position or pole vector component",
                value: x,
            });
        }
        if !alt_m.is_finite() {
            return Err(ModelError::NotFinite {
                quantity: "altitude for the wind (m)",
                value: alt_m,
            });
        }
        let r_norm = r_m.norm();
        if r_norm == 0.0 {
            return Err(ModelError::OutOfRange {
                quantity: "|r| for the wind local frame (m)",
                value: r_norm,
                allowed: "> 0",
            });
        }
        let p_norm = pole_unit.norm();
        if p_norm == 0.0 {
            return Err(ModelError::OutOfRange {
                quantity: "|pole vector|",
                value: p_norm,
                allowed: "> 0",
            });
        }
        let p = pole_unit / p_norm;
        let up = r_m / r_norm;
        let a = p.cross(&up);
        let a_norm = a.norm();
        if a_norm < MIN_SIN_COLATITUDE {
            return Err(ModelError::OutOfRange {
                quantity: "sin(colatitude) for the wind local frame",
                value: a_norm,
                allowed: ">= 1e-9 (east is undefined on the polar axis)",
            });
        }
        let east = a / a_norm;
        let north = up.cross(&east);

        let w = self.at_alt(alt_m);
        let v_w_m_s = east * w.east_m_s + north * w.north_m_s;
        let d_v_w_d_alt_1_s = east * w.d_east_d_alt_1_s + north * w.d_north_d_alt_1_s;

        // ∂up/∂r = (I − up upᵀ)/|r|;  ∂east/∂r = (I − e eᵀ)/|a| · [p]× · ∂up/∂r;
        // ∂north/∂r = [up]× ∂east/∂r − [east]× ∂up/∂r   (north = up × east).
        let eye = Matrix3::identity();
        let d_up = (eye - up * up.transpose()) / r_norm;
        let d_east = (eye - east * east.transpose()) / a_norm * p.cross_matrix() * d_up;
        let d_north = up.cross_matrix() * d_east - east.cross_matrix() * d_up;
        let d_v_w_d_r_1_s =
            d_v_w_d_alt_1_s * up.transpose() + d_east * w.east_m_s + d_north * w.north_m_s;
        Ok(InertialWind { v_w_m_s, d_v_w_d_alt_1_s, d_v_w_d_r_1_s })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const R_EARTH_M: f64 = 6_378_137.0;
    /// Central-difference step in position (m).
    const FD_STEP_M: f64 = 0.05;
    /// Agreement of analytic and central-difference ∂V_w/∂r entries (1/s); the entries are up to
    /// ~0.1 1/s, the FD truncation error is ~1e-8 1/s.
    const FD_TOL_1_S: f64 = 1e-6;

    fn profile() -> WindProfile {
        let alt: Vec<f64> = (0..=300).map(|i| 100.0 * f64::from(i)).collect();
        let east =
            alt.iter().map(|z| 30.0 * (-((z - 12_000.0) / 4000.0).powi(2)).exp() + 3.0).collect();
        let north = alt.iter().map(|z| 8.0 * (z / 2500.0).sin()).collect();
        WindProfile::from_east_north(alt, east, north).unwrap()
    }

    fn spherical(p: &WindProfile, r: &Vector3<f64>, pole: &Vector3<f64>) -> InertialWind {
        p.inertial(r, r.norm() - R_EARTH_M, pole).unwrap()
    }

    #[test]
    fn horizontal_and_oriented_east_north() {
        let p = profile();
        let pole = Vector3::z();
        // On the x axis (equator, longitude 0): east = +y, north = +z.
        let r = Vector3::new(R_EARTH_M + 12_000.0, 0.0, 0.0);
        let w = spherical(&p, &r, &pole);
        let local = p.at_alt(12_000.0);
        approx::assert_abs_diff_eq!(w.v_w_m_s.x, 0.0, epsilon = 1e-12);
        approx::assert_abs_diff_eq!(w.v_w_m_s.y, local.east_m_s, epsilon = 1e-12);
        approx::assert_abs_diff_eq!(w.v_w_m_s.z, local.north_m_s, epsilon = 1e-12);
    }

    #[test]
    fn rejects_polar_axis_and_zero_radius() {
        let p = profile();
        assert!(p.inertial(&Vector3::new(0.0, 0.0, 7.0e6), 1.0e4, &Vector3::z()).is_err());
        assert!(p.inertial(&Vector3::zeros(), 0.0, &Vector3::z()).is_err());
        assert!(p.inertial(&Vector3::x(), f64::NAN, &Vector3::z()).is_err());
    }

    proptest! {
        #[test]
        fn jacobian_matches_central_difference(
            alt in 500.0f64..29_500.0,
            lat in -1.4f64..1.4,
            lon in -3.1f64..3.1,
            tilt in 0.0f64..0.5,
        ) {
            let p = profile();
            let pole = Vector3::new(tilt.sin(), 0.0, tilt.cos());
            let rho = R_EARTH_M + alt;
            let r = Vector3::new(rho * lat.cos() * lon.cos(), rho * lat.cos() * lon.sin(), rho * lat.sin());
            let w = spherical(&p, &r, &pole);
            prop_assert!(w.v_w_m_s.dot(&r).abs() < 1e-6 * rho, "wind not horizontal");
            for j in 0..3 {
                let mut dr = Vector3::zeros();
                dr[j] = FD_STEP_M;
                let fd = (spherical(&p, &(r + dr), &pole).v_w_m_s
                    - spherical(&p, &(r - dr), &pole).v_w_m_s) / (2.0 * FD_STEP_M);
                for i in 0..3 {
                    prop_assert!((w.d_v_w_d_r_1_s[(i, j)] - fd[i]).abs() < FD_TOL_1_S,
                        "entry ({i},{j}): analytic {} fd {}", w.d_v_w_d_r_1_s[(i, j)], fd[i]);
                }
            }
        }
    }
}
