//! Inverse-square gravity plus the J2 zonal harmonic, about a pole given in the caller's frame.
//!
//! Beyond the report (which uses the central field, §4.4); off by default. With k = (3/2) J2
//! (R/r)² and z = r·p̂ the component along the pole (note `environment-and-vehicles.md` §6.1):
//!
//! ```text
//! g = −μ/r³ [ (1 + k (1 − 5 z²/r²)) r + 2 k z p̂ ]
//! ```
//!
//! which for p̂ = e_z is the familiar a_x,y = −μ x,y/r³ [1 + k(1 − 5z²/r²)],
//! a_z = −μ z/r³ [1 + k(3 − 5z²/r²)].

use nalgebra::{Matrix3, Vector3};

use super::{Gravity, validate_mu, validate_radius};
use crate::ModelError;
use crate::earth::{EQUATORIAL_RADIUS_M, Earth, J2_EGM96, MU_M3_S2};

/// Allowed deviation of the pole vector's norm from 1.
pub const POLE_UNIT_NORM_TOL: f64 = 1e-6;

/// Oblate-Earth gravity: central term plus J2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct J2Gravity {
    mu_m3_s2: f64,
    j2: f64,
    radius_m: f64,
    pole_unit: Vector3<f64>,
}

impl J2Gravity {
    /// A J2 field.
    ///
    /// ```text
    /// mu_m3_s2   finite, > 0
    /// j2         finite, 0 ≤ J2 < 1 (J2 = 0 gives the central field)
    /// radius_m   reference (equatorial) radius of the harmonic, finite, > 0
    /// pole_unit  Earth's rotation axis in the caller's integration frame (e.g. the plumbline
    ///            launch frame), |p| = 1 within POLE_UNIT_NORM_TOL; stored re-normalised
    /// ```
    pub fn new(
        mu_m3_s2: f64,
        j2: f64,
        radius_m: f64,
        pole_unit: Vector3<f64>,
    ) -> Result<Self, ModelError> {
        let mu_m3_s2 = validate_mu(mu_m3_s2)?;
        if !j2.is_finite() {
            return Err(ModelError::NotFinite { quantity: "J2 (dimensionless)", value: j2 });
        }
        if !(0.0..1.0).contains(&j2) {
            return Err(ModelError::OutOfRange {
                quantity: "J2 (dimensionless)",
                value: j2,
                allowed: "0 <= J2 < 1",
            });
        }
        let radius_m = validate_radius("J2 reference radius (m)", radius_m)?;
        let norm = pole_unit.norm();
        if !norm.is_finite() {
            return Err(ModelError::NotFinite {
                quantity: "J2 pole unit vector norm",
                value: norm,
            });
        }
        if (norm - 1.0).abs() > POLE_UNIT_NORM_TOL {
            return Err(ModelError::OutOfRange {
                quantity: "J2 pole unit vector norm",
                value: norm,
                allowed: "1 +/- 1e-6",
            });
        }
        Ok(Self { mu_m3_s2, j2, radius_m, pole_unit: pole_unit / norm })
    }

    /// The Earth: WGS-84 μ and equatorial radius, EGM96 J2, pole `pole_unit` in the caller's
    /// frame (e.g. `Vector3::z()` in ECI).
    pub fn earth_egm96(pole_unit: Vector3<f64>) -> Result<Self, ModelError> {
        Self::new(MU_M3_S2, J2_EGM96, EQUATORIAL_RADIUS_M, pole_unit)
    }

    /// The field of `earth`: its μ, J2 and equatorial radius, pole `pole_unit` in the caller's
    /// frame.
    ///
    /// # Errors
    /// As [`J2Gravity::new`] (an invalid `pole_unit`, or an `earth` built without validation).
    pub fn of(earth: &Earth, pole_unit: Vector3<f64>) -> Result<Self, ModelError> {
        Self::new(earth.mu_m3_s2, earth.j2, earth.equatorial_radius_m, pole_unit)
    }

    /// Gravitational parameter μ, m³/s².
    pub fn mu_m3_s2(&self) -> f64 {
        self.mu_m3_s2
    }

    /// J2, dimensionless.
    pub fn j2(&self) -> f64 {
        self.j2
    }

    /// Reference radius of the harmonic, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// Unit pole vector in the caller's frame.
    pub fn pole_unit(&self) -> Vector3<f64> {
        self.pole_unit
    }

    /// c = (3/2) μ J2 R², m⁵/s².
    fn c_j2(&self) -> f64 {
        1.5 * self.mu_m3_s2 * self.j2 * self.radius_m * self.radius_m
    }
}

impl Gravity for J2Gravity {
    fn acceleration_m_s2(&self, r_m: &Vector3<f64>) -> Vector3<f64> {
        let p = &self.pole_unit;
        let r2 = r_m.norm_squared();
        let r = r2.sqrt();
        let r3 = r2 * r;
        let r5 = r3 * r2;
        let z = r_m.dot(p);
        let c = self.c_j2();
        // g = −μ r/r³ − c [ (1/r⁵ − 5 z²/r⁷) r + 2 z p̂ / r⁵ ]
        -self.mu_m3_s2 / r3 * r_m - c * ((1.0 - 5.0 * z * z / r2) / r5 * r_m + 2.0 * z / r5 * p)
    }

    /// Central term −(μ/r³)(I − 3 r̂r̂ᵀ) plus the J2 term
    /// −c [ (1 − 5z²/r²)/r⁵ I − 5(1 − 7z²/r²)/r⁷ r rᵀ − 10 z/r⁷ (r p̂ᵀ + p̂ rᵀ) + 2/r⁵ p̂ p̂ᵀ ].
    fn gradient(&self, r_m: &Vector3<f64>) -> Matrix3<f64> {
        let p = &self.pole_unit;
        let r2 = r_m.norm_squared();
        let r = r2.sqrt();
        let r3 = r2 * r;
        let r5 = r3 * r2;
        let r7 = r5 * r2;
        let z = r_m.dot(p);
        let c = self.c_j2();
        let rr = r_m * r_m.transpose();
        let rp = r_m * p.transpose();
        let central = -self.mu_m3_s2 / r3 * (Matrix3::identity() - 3.0 / r2 * rr);
        let zonal = (1.0 - 5.0 * z * z / r2) / r5 * Matrix3::identity()
            - 5.0 * (1.0 - 7.0 * z * z / r2) / r7 * rr
            - 10.0 * z / r7 * (rp + rp.transpose())
            + 2.0 / r5 * p * p.transpose();
        central - c * zonal
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gravity::InverseSquare;
    use crate::gravity::test_support::gradient_fd;
    use proptest::prelude::*;

    /// The note's test vectors are printed to 1e-6 m/s².
    const NOTE_ACC_TOL_M_S2: f64 = 1.5e-6;

    fn earth() -> J2Gravity {
        J2Gravity::earth_egm96(Vector3::z()).unwrap()
    }

    /// (r, geocentric latitude) → position in the x–z plane.
    fn xz(r_m: f64, lat_deg: f64) -> Vector3<f64> {
        let lat = lat_deg.to_radians();
        Vector3::new(r_m * lat.cos(), 0.0, r_m * lat.sin())
    }

    #[track_caller]
    fn check(r: Vector3<f64>, expected_x: f64, expected_z: f64) {
        let a = earth().acceleration_m_s2(&r);
        let err = ((a.x - expected_x).abs()).max((a.z - expected_z).abs());
        assert!(
            err < NOTE_ACC_TOL_M_S2 && a.y.abs() < 1e-15,
            "got ({:.7}, {:.7}, {:.7}), expected ({expected_x}, 0, {expected_z}), error {err:e}",
            a.x,
            a.y,
            a.z
        );
    }

    // Test vectors: note `environment-and-vehicles.md` §6.1 [C] (μ = 3.986004418e14,
    // R_e = 6378137, J2 = 1.08262668e-3), gravitational acceleration (x, z) in m/s².
    #[test]
    fn val_note_j2_equator() {
        check(xz(6_378_137.0, 0.0), -9.814197, 0.0);
    }

    #[test]
    fn val_note_j2_pole() {
        check(xz(6_356_752.314_2, 90.0), 0.0, -9.832067);
    }

    #[test]
    fn val_note_j2_lc39b() {
        // LC-39B on the ellipsoid: r = 6 373 259.9 m, geocentric latitude 28.46565°.
        check(xz(6_373_259.9, 28.46565), -8.624984, -4.691506);
    }

    #[test]
    fn val_note_j2_200_km() {
        check(xz(6_578_137.0, 28.5), -8.093543, -4.407856);
    }

    #[test]
    fn zero_j2_is_inverse_square() {
        const ACC_TOL_M_S2: f64 = 1e-14; // identical arithmetic up to rounding
        let j = J2Gravity::new(MU_M3_S2, 0.0, EQUATORIAL_RADIUS_M, Vector3::z()).unwrap();
        let c = InverseSquare::earth();
        for r in [xz(6.4e6, 10.0), Vector3::new(-3.0e6, 5.0e6, 2.0e6)] {
            let err = (j.acceleration_m_s2(&r) - c.acceleration_m_s2(&r)).norm();
            assert!(err < ACC_TOL_M_S2, "acceleration differs by {err:e}");
            let gerr = (j.gradient(&r) - c.gradient(&r)).abs().max();
            assert!(gerr < 1e-20, "gradient differs by {gerr:e}");
        }
    }

    #[test]
    fn rotating_the_pole_rotates_the_field() {
        // A pole along x must give the same field as a pole along z with x and z swapped.
        const ACC_TOL_M_S2: f64 = 1e-13;
        let gz = earth();
        let gx = J2Gravity::earth_egm96(Vector3::x()).unwrap();
        let r = Vector3::new(1.0e6, 2.0e6, 6.0e6);
        let r_swapped = Vector3::new(r.z, r.y, r.x);
        let a = gz.acceleration_m_s2(&r);
        let b = gx.acceleration_m_s2(&r_swapped);
        assert!((Vector3::new(b.z, b.y, b.x) - a).norm() < ACC_TOL_M_S2);
    }

    #[test]
    fn rejects_bad_pole_and_j2() {
        let r = EQUATORIAL_RADIUS_M;
        assert!(matches!(
            J2Gravity::new(MU_M3_S2, J2_EGM96, r, Vector3::new(0.0, 0.0, 2.0)),
            Err(ModelError::OutOfRange { quantity: "J2 pole unit vector norm", .. })
        ));
        assert!(matches!(
            J2Gravity::new(MU_M3_S2, -1e-3, r, Vector3::z()),
            Err(ModelError::OutOfRange { quantity: "J2 (dimensionless)", .. })
        ));
        assert!(matches!(
            J2Gravity::new(MU_M3_S2, J2_EGM96, f64::INFINITY, Vector3::z()),
            Err(ModelError::NotFinite { .. })
        ));
    }

    proptest! {
        #[test]
        fn gradient_matches_central_differences(
            x in -8.0e6..8.0e6_f64, y in -8.0e6..8.0e6_f64, z in -8.0e6..8.0e6_f64,
            px in -1.0..1.0_f64, py in -1.0..1.0_f64, pz in -1.0..1.0_f64,
        ) {
            let r = Vector3::new(x, y, z);
            let p = Vector3::new(px, py, pz);
            prop_assume!(r.norm() > 6.0e6 && p.norm() > 0.1);
            // FD step 1 m: the gradient is ~1.5e-6 /s²; round-off ~1e-15, truncation ~1e-18.
            const GRAD_TOL_1_S2: f64 = 1e-12;
            let g = J2Gravity::earth_egm96(p.normalize()).unwrap();
            let analytic = g.gradient(&r);
            let err = (analytic - gradient_fd(&g, &r, 1.0)).abs().max();
            prop_assert!(err < GRAD_TOL_1_S2, "gradient error {err:e} at r = {r:?}");
            prop_assert!((analytic - analytic.transpose()).abs().max() < 1e-20);
        }
    }
}
