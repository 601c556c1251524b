//! Classical (Keplerian) orbital elements ↔ Cartesian state for a given μ, with robust
//! conventions for circular and equatorial orbits, and state-derived helpers (flight-path angle,
//! specific energy, angular momentum).
//!
//! Works in any inertial frame whose Z axis is the pole of reference (ECI of §3.1). For the
//! plumbline frame, rotate the state to ECI with T_EPᵀ first. Units: any consistent set; the
//! names say SI, but non-dimensional r, v with μ = 1 (§4.4) work unchanged.
//!
//! # Conventions
//! ```text
//! i   = atan2(|h_xy|, h_z) in [0, pi]
//! Ω   = atan2(h_x, −h_y) in [0, 2pi) (node line n = Z × h)
//! ω   from the node line to the eccentricity vector, in the direction of motion, [0, 2pi)
//! ν   from the eccentricity vector to r, in the direction of motion, [0, 2pi)
//! equatorial (|n| ≤ EQUATORIAL_TOL·|h|):  Ω = 0, the node line is taken as +X, so ω is the
//!            longitude of periapsis measured from X in the direction of motion
//!            (for i ≈ π the in-plane reference axes are X and −Y)
//! circular   (e ≤ CIRCULAR_ECCENTRICITY_TOL):  ω = 0, ν = argument of latitude u
//! circular-equatorial: Ω = 0, ω = 0, ν = true longitude (from X in the direction of motion)
//! ```
//! These are exactly the conventions [`OrbitalElements::to_state`] inverts: the state is
//! `R_z(Ω) R_x(i) R_z(ω)` applied to the perifocal state.
//!
//! Hyperbolic states (e > 1) are supported with a **negative** semi-major axis (a = −μ/(2E));
//! the (numerically) parabolic case |e − 1| ≤ [`PARABOLIC_ECCENTRICITY_TOL`] is an error, as is
//! a rectilinear state (h = 0).
//!
//! # References
//! - D. A. Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., Algorithms 9–10
//!   (RV2COE, COE2RV), with the special-case conventions above.

use crate::dcm::{rot_x, rot_z};
use crate::error::{FrameError, finite, finite_vec};
use core::f64::consts::{PI, TAU};
use nalgebra::Vector3;

/// Below this eccentricity the orbit is treated as circular (ω = 0, ν = argument of latitude).
/// The eccentricity vector of an f64 state carries an absolute error ≈ 1e-15, so ω is
/// meaningful only well above it.
pub const CIRCULAR_ECCENTRICITY_TOL: f64 = 1e-11;

/// Below this ratio |Z × h|/|h| = sin i the orbit is treated as equatorial (Ω = 0).
pub const EQUATORIAL_TOL: f64 = 1e-11;

/// States with |e − 1| at or below this are rejected as parabolic.
pub const PARABOLIC_ECCENTRICITY_TOL: f64 = 1e-10;

/// Relative size of |r × v| below which a state is rectilinear (no orbit plane).
pub const RECTILINEAR_TOL: f64 = 1e-12;

/// Position and velocity in one inertial frame (named by the function that returns it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianState {
    /// Position, m.
    pub r_m: Vector3<f64>,
    /// Velocity, m/s.
    pub v_m_s: Vector3<f64>,
}

impl CartesianState {
    /// The same state with both vectors rotated by `dcm` (e.g. T_EPᵀ to go from the plumbline
    /// frame to ECI before [`OrbitalElements::from_state`]). The caller vouches that the state
    /// is in frame `From`.
    pub fn rotated<To, From>(&self, dcm: &crate::dcm::Dcm<To, From>) -> Self {
        Self { r_m: dcm.apply(&self.r_m), v_m_s: dcm.apply(&self.v_m_s) }
    }
}

/// Classical orbital elements (conventions in the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitalElements {
    /// Semi-major axis a, m; negative for hyperbolic orbits.
    pub semi_major_axis_m: f64,
    /// Eccentricity e ≥ 0 (e ≠ 1).
    pub eccentricity: f64,
    /// Inclination i ∈ [0, π], rad.
    pub inclination_rad: f64,
    /// Right ascension of the ascending node Ω, rad (0 for equatorial orbits).
    pub raan_rad: f64,
    /// Argument of periapsis ω, rad (0 for circular orbits).
    pub arg_periapsis_rad: f64,
    /// True anomaly ν, rad (argument of latitude for circular, true longitude for
    /// circular-equatorial orbits).
    pub true_anomaly_rad: f64,
}

impl OrbitalElements {
    /// Osculating elements of the state (r, v) about a body with parameter `mu_m3_s2`.
    ///
    /// Errors: non-finite input, μ ≤ 0, r = 0, rectilinear (|r × v| ≤ 1e-12 |r||v|) or
    /// parabolic state.
    pub fn from_state(
        r_m: &Vector3<f64>,
        v_m_s: &Vector3<f64>,
        mu_m3_s2: f64,
    ) -> Result<Self, FrameError> {
        check_mu(mu_m3_s2)?;
        finite_vec("r_m", r_m)?;
        finite_vec("v_m_s", v_m_s)?;
        let r = r_m.norm();
        if r == 0.0 {
            return Err(FrameError::DegenerateVector { what: "position is zero" });
        }
        let h = r_m.cross(v_m_s);
        let h_norm = h.norm();
        if h_norm <= RECTILINEAR_TOL * r * v_m_s.norm() || h_norm == 0.0 {
            return Err(FrameError::DegenerateVector {
                what: "rectilinear state (r parallel to v): no orbit plane",
            });
        }
        let h_hat = h / h_norm;
        let v2 = v_m_s.norm_squared();
        let e_vec = ((v2 - mu_m3_s2 / r) * r_m - r_m.dot(v_m_s) * v_m_s) / mu_m3_s2;
        let e = e_vec.norm();
        if (e - 1.0).abs() <= PARABOLIC_ECCENTRICITY_TOL {
            return Err(FrameError::Parabolic { eccentricity: e });
        }
        let energy = 0.5 * v2 - mu_m3_s2 / r;
        let a = -mu_m3_s2 / (2.0 * energy);

        let inclination_rad = h_hat.x.hypot(h_hat.y).atan2(h_hat.z);
        let node = Vector3::new(-h_hat.y, h_hat.x, 0.0); // Z × ĥ, |node| = sin i
        let raan_rad =
            if node.norm() > EQUATORIAL_TOL { wrap(h_hat.x.atan2(-h_hat.y)) } else { 0.0 };
        // In-plane reference axes: n̂ (ascending node, or +X if equatorial) and m̂ = ĥ × n̂.
        let n_hat = Vector3::new(raan_rad.cos(), raan_rad.sin(), 0.0);
        let m_hat = h_hat.cross(&n_hat);
        let (arg_periapsis_rad, true_anomaly_rad) = if e > CIRCULAR_ECCENTRICITY_TOL {
            let omega = e_vec.dot(&m_hat).atan2(e_vec.dot(&n_hat));
            let p_hat = e_vec / e;
            let q_hat = h_hat.cross(&p_hat);
            let nu = r_m.dot(&q_hat).atan2(r_m.dot(&p_hat));
            (wrap(omega), wrap(nu))
        } else {
            (0.0, wrap(r_m.dot(&m_hat).atan2(r_m.dot(&n_hat))))
        };
        Ok(Self {
            semi_major_axis_m: a,
            eccentricity: e,
            inclination_rad,
            raan_rad,
            arg_periapsis_rad,
            true_anomaly_rad,
        })
    }

    /// Checks the elements: finite; e ≥ 0, |e − 1| > [`PARABOLIC_ECCENTRICITY_TOL`]; a > 0 for
    /// e < 1 and a < 0 for e > 1; i ∈ [0, π]; for hyperbolas 1 + e cos ν > 0 (ν inside the
    /// asymptotes).
    pub fn validate(&self) -> Result<(), FrameError> {
        finite("semi_major_axis_m", self.semi_major_axis_m)?;
        finite("eccentricity", self.eccentricity)?;
        finite("inclination_rad", self.inclination_rad)?;
        finite("raan_rad", self.raan_rad)?;
        finite("arg_periapsis_rad", self.arg_periapsis_rad)?;
        finite("true_anomaly_rad", self.true_anomaly_rad)?;
        let e = self.eccentricity;
        if e < 0.0 || (e - 1.0).abs() <= PARABOLIC_ECCENTRICITY_TOL {
            return Err(FrameError::OutOfRange {
                quantity: "eccentricity",
                value: e,
                allowed: "e >= 0 and |e - 1| > 1e-10",
            });
        }
        let a = self.semi_major_axis_m;
        if (e < 1.0 && a <= 0.0) || (e > 1.0 && a >= 0.0) {
            return Err(FrameError::OutOfRange {
                quantity: "semi_major_axis_m",
                value: a,
                allowed: "a > 0 for e < 1, a < 0 for e > 1",
            });
        }
        if !(0.0..=PI).contains(&self.inclination_rad) {
            return Err(FrameError::OutOfRange {
                quantity: "inclination_rad",
                value: self.inclination_rad,
                allowed: "[0, pi]",
            });
        }
        if 1.0 + e * self.true_anomaly_rad.cos() <= 0.0 {
            return Err(FrameError::OutOfRange {
                quantity: "true_anomaly_rad",
                value: self.true_anomaly_rad,
                allowed: "1 + e cos(nu) > 0 (inside the hyperbola's asymptotes)",
            });
        }
        Ok(())
    }

    /// Cartesian state (r, v) of these elements about a body with parameter `mu_m3_s2`, in the
    /// frame the elements refer to: `R_z(Ω) R_x(i) R_z(ω)` applied to the perifocal state
    /// r = p/(1 + e cos ν)·(cos ν, sin ν, 0), v = √(μ/p)·(−sin ν, e + cos ν, 0).
    pub fn to_state(&self, mu_m3_s2: f64) -> Result<CartesianState, FrameError> {
        check_mu(mu_m3_s2)?;
        self.validate()?;
        let p = self.semi_latus_rectum_m();
        let (s, c) = self.true_anomaly_rad.sin_cos();
        let r = p / (1.0 + self.eccentricity * c);
        let k = (mu_m3_s2 / p).sqrt();
        let r_pf = Vector3::new(r * c, r * s, 0.0);
        let v_pf = Vector3::new(-k * s, k * (self.eccentricity + c), 0.0);
        let rot =
            rot_z(self.raan_rad) * rot_x(self.inclination_rad) * rot_z(self.arg_periapsis_rad);
        Ok(CartesianState { r_m: rot * r_pf, v_m_s: rot * v_pf })
    }

    /// Semi-latus rectum p = a(1 − e²), m (positive for valid ellipses and hyperbolas).
    pub fn semi_latus_rectum_m(&self) -> f64 {
        self.semi_major_axis_m * (1.0 - self.eccentricity * self.eccentricity)
    }
    /// Periapsis radius a(1 − e), m (valid for ellipses and hyperbolas).
    pub fn periapsis_radius_m(&self) -> f64 {
        self.semi_major_axis_m * (1.0 - self.eccentricity)
    }
    /// Apoapsis radius a(1 + e), m; `None` for hyperbolic orbits (unbounded).
    pub fn apoapsis_radius_m(&self) -> Option<f64> {
        (self.eccentricity < 1.0).then_some(self.semi_major_axis_m * (1.0 + self.eccentricity))
    }
    /// Specific orbital energy −μ/(2a), m²/s².
    pub fn specific_energy_m2_s2(&self, mu_m3_s2: f64) -> f64 {
        -mu_m3_s2 / (2.0 * self.semi_major_axis_m)
    }
    /// Specific angular momentum magnitude √(μp), m²/s (§9 eq. (5): h* = √(a*(1 − e*²)) with μ = 1).
    pub fn angular_momentum_m2_s(&self, mu_m3_s2: f64) -> f64 {
        (mu_m3_s2 * self.semi_latus_rectum_m()).sqrt()
    }
    /// Orbital period 2π√(a³/μ), s; `None` for hyperbolic orbits.
    pub fn period_s(&self, mu_m3_s2: f64) -> Option<f64> {
        (self.eccentricity < 1.0).then(|| TAU * (self.semi_major_axis_m.powi(3) / mu_m3_s2).sqrt())
    }
    /// Argument of latitude u = ω + ν, rad in [0, 2π) (well defined for circular orbits).
    pub fn argument_of_latitude_rad(&self) -> f64 {
        wrap(self.arg_periapsis_rad + self.true_anomaly_rad)
    }
    /// Flight-path angle γ at the current true anomaly, rad: tan γ = e sin ν/(1 + e cos ν).
    pub fn flight_path_angle_rad(&self) -> f64 {
        let (s, c) = self.true_anomaly_rad.sin_cos();
        (self.eccentricity * s).atan2(1.0 + self.eccentricity * c)
    }
}

/// Flight-path angle γ = asin(r·v/(|r||v|)) (§6.1 eq. (4)), rad in [−π/2, π/2], evaluated as
/// atan2(r·v, |r × v|) for accuracy near ±π/2. Returns 0 when r or v is zero.
pub fn flight_path_angle_rad(r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> f64 {
    r_m.dot(v_m_s).atan2(r_m.cross(v_m_s).norm())
}

/// Specific orbital energy v²/2 − μ/r, m²/s² (§6.1 eq. (1) is its negative with μ = 1).
pub fn specific_energy_m2_s2(r_m: &Vector3<f64>, v_m_s: &Vector3<f64>, mu_m3_s2: f64) -> f64 {
    0.5 * v_m_s.norm_squared() - mu_m3_s2 / r_m.norm()
}

/// Specific angular momentum vector h = r × v, m²/s.
pub fn angular_momentum_m2_s(r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> Vector3<f64> {
    r_m.cross(v_m_s)
}

fn check_mu(mu_m3_s2: f64) -> Result<(), FrameError> {
    finite("mu_m3_s2", mu_m3_s2)?;
    if mu_m3_s2 <= 0.0 {
        return Err(FrameError::OutOfRange {
            quantity: "mu_m3_s2",
            value: mu_m3_s2,
            allowed: "> 0",
        });
    }
    Ok(())
}

/// Wraps an angle to [0, 2π).
fn wrap(angle_rad: f64) -> f64 {
    let w = angle_rad.rem_euclid(TAU);
    if w >= TAU { 0.0 } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wgs84::MU_M3_S2;
    use proptest::prelude::*;

    /// Angular difference wrapped to [−π, π].
    fn dang(a: f64, b: f64) -> f64 {
        (a - b + PI).rem_euclid(TAU) - PI
    }

    /// Elements tolerance, rad: the elements are recovered to ~1e-12 rad from f64 states.
    const ANGLE_TOL_RAD: f64 = 1e-9;
    /// Relative state tolerance (f64 rotations and trigonometry).
    const STATE_REL_TOL: f64 = 1e-12;

    #[track_caller]
    fn check_angle(got: f64, expected: f64, tol: f64, what: &str) {
        let d = dang(got, expected).abs();
        assert!(d < tol, "{what}: got {got}, expected {expected}, error {d}");
    }

    #[test]
    fn val_exo_test_state_osculating_elements() {
        // exo-test-state.md table: ECI states at 90 km, 2556.789 m/s, γ = 28.1588°, and their
        // osculating (i, RAAN) in degrees, printed to 0.001°.
        const DEG_TOL: f64 = 1e-3;
        let cases = [
            (
                [1120667.7645, -5525518.7160, 3170101.4071],
                [1629.2691, 48.1590, 1969.8560],
                51.6,
                255.000,
            ),
            (
                [1180442.4562, -5577637.5239, 3055046.8917],
                [2435.9521, -655.2048, 417.1502],
                28.5,
                182.678,
            ),
            (
                [1151164.0051, -5537590.6641, 3137946.3541],
                [2040.8279, -114.7567, 1535.9110],
                40.0,
                240.353,
            ),
        ];
        for (r, v, i_deg, raan_deg) in cases {
            let r = Vector3::from(r);
            let v = Vector3::from(v);
            let el = OrbitalElements::from_state(&r, &v, MU_M3_S2).unwrap();
            check_angle(el.inclination_rad, f64::to_radians(i_deg), DEG_TOL.to_radians(), "i");
            check_angle(el.raan_rad, f64::to_radians(raan_deg), DEG_TOL.to_radians(), "raan");
            // 90 km altitude on the R₀ sphere, speed and flight-path angle (exo-test-state.md).
            assert!((r.norm() - 6_468_137.0).abs() < 0.01, "radius {}", r.norm());
            assert!((v.norm() - 2556.789).abs() < 1e-3, "speed {}", v.norm());
            let gamma = flight_path_angle_rad(&r, &v).to_degrees();
            assert!((gamma - 28.1588).abs() < 1e-4, "gamma {gamma}");
            check_angle(el.flight_path_angle_rad(), gamma.to_radians(), 1e-10, "gamma(el)");
        }
    }

    #[test]
    fn circular_and_equatorial_conventions() {
        let a = 7.0e6;
        // Circular inclined: ω = 0, ν = u.
        let el = OrbitalElements {
            semi_major_axis_m: a,
            eccentricity: 0.0,
            inclination_rad: 0.9,
            raan_rad: 1.0,
            arg_periapsis_rad: 0.0,
            true_anomaly_rad: 2.5,
        };
        let s = el.to_state(MU_M3_S2).unwrap();
        let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
        assert_eq!(back.arg_periapsis_rad, 0.0);
        check_angle(back.true_anomaly_rad, 2.5, ANGLE_TOL_RAD, "u");
        assert!(back.eccentricity < 1e-14);
        // Equatorial elliptic prograde: Ω = 0, ω = longitude of periapsis from X.
        let el = OrbitalElements {
            semi_major_axis_m: a,
            eccentricity: 0.1,
            inclination_rad: 0.0,
            raan_rad: 0.0,
            arg_periapsis_rad: 0.7,
            true_anomaly_rad: 0.3,
        };
        let s = el.to_state(MU_M3_S2).unwrap();
        let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
        assert_eq!(back.raan_rad, 0.0);
        check_angle(back.arg_periapsis_rad, 0.7, ANGLE_TOL_RAD, "omega");
        check_angle(back.true_anomaly_rad, 0.3, ANGLE_TOL_RAD, "nu");
        // Retrograde equatorial.
        let el = OrbitalElements { inclination_rad: PI, ..el };
        let s = el.to_state(MU_M3_S2).unwrap();
        let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
        assert!((back.inclination_rad - PI).abs() < 1e-15);
        check_angle(back.arg_periapsis_rad, 0.7, ANGLE_TOL_RAD, "omega retro");
        // Circular equatorial: ν = true longitude.
        let r = Vector3::new(0.0, a, 0.0);
        let v = Vector3::new(-(MU_M3_S2 / a).sqrt(), 0.0, 0.0);
        let back = OrbitalElements::from_state(&r, &v, MU_M3_S2).unwrap();
        assert_eq!((back.raan_rad, back.arg_periapsis_rad), (0.0, 0.0));
        check_angle(back.true_anomaly_rad, PI / 2.0, 1e-15, "true longitude");
        assert!(
            (back.period_s(MU_M3_S2).unwrap() - TAU * (a.powi(3) / MU_M3_S2).sqrt()).abs() < 1e-9
        );
    }

    #[test]
    fn hyperbolic_and_degenerate() {
        let el = OrbitalElements {
            semi_major_axis_m: -2.0e7,
            eccentricity: 1.5,
            inclination_rad: 0.4,
            raan_rad: 0.2,
            arg_periapsis_rad: 0.1,
            true_anomaly_rad: 0.5,
        };
        let s = el.to_state(MU_M3_S2).unwrap();
        let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
        assert!((back.semi_major_axis_m / el.semi_major_axis_m - 1.0).abs() < 1e-12);
        assert!((back.eccentricity - 1.5).abs() < 1e-12);
        assert_eq!(back.apoapsis_radius_m(), None);
        assert!(OrbitalElements { true_anomaly_rad: 2.5, ..el }.to_state(MU_M3_S2).is_err());
        assert!(OrbitalElements { semi_major_axis_m: 2.0e7, ..el }.validate().is_err());
        assert!(OrbitalElements { eccentricity: 1.0, ..el }.validate().is_err());
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        assert!(matches!(
            OrbitalElements::from_state(&r, &(r * 1e-3), MU_M3_S2),
            Err(FrameError::DegenerateVector { .. })
        ));
        let v_esc = (2.0 * MU_M3_S2 / 7.0e6).sqrt();
        assert!(matches!(
            OrbitalElements::from_state(&r, &Vector3::new(0.0, v_esc, 0.0), MU_M3_S2),
            Err(FrameError::Parabolic { .. })
        ));
        assert!(OrbitalElements::from_state(&r, &Vector3::y(), -1.0).is_err());
        assert!(OrbitalElements::from_state(&Vector3::zeros(), &Vector3::y(), 1.0).is_err());
    }

    #[test]
    fn derived_quantities() {
        let el = OrbitalElements {
            semi_major_axis_m: 8.0e6,
            eccentricity: 0.2,
            inclination_rad: 0.5,
            raan_rad: 4.0,
            arg_periapsis_rad: 1.0,
            true_anomaly_rad: 2.0,
        };
        let s = el.to_state(MU_M3_S2).unwrap();
        let energy = specific_energy_m2_s2(&s.r_m, &s.v_m_s, MU_M3_S2);
        assert!((energy / el.specific_energy_m2_s2(MU_M3_S2) - 1.0).abs() < 1e-12);
        let h = angular_momentum_m2_s(&s.r_m, &s.v_m_s).norm();
        assert!((h / el.angular_momentum_m2_s(MU_M3_S2) - 1.0).abs() < 1e-12);
        let g = flight_path_angle_rad(&s.r_m, &s.v_m_s);
        assert!((g - el.flight_path_angle_rad()).abs() < 1e-12);
        assert!((el.periapsis_radius_m() - 6.4e6).abs() < 1e-6);
        assert!((el.apoapsis_radius_m().unwrap() - 9.6e6).abs() < 1e-6);
        // Non-dimensional use (§4.4): μ = 1, r in R₀ units.
        let nd = OrbitalElements::from_state(
            &(s.r_m / 6.378137e6),
            &(s.v_m_s / (MU_M3_S2 / 6.378137e6).sqrt()),
            1.0,
        )
        .unwrap();
        assert!((nd.semi_major_axis_m * 6.378137e6 / 8.0e6 - 1.0).abs() < 1e-12);
    }

    fn arb_elliptic() -> impl Strategy<Value = OrbitalElements> {
        (6.4e6..4.0e7f64, 1e-6..0.9f64, 1e-6..(PI - 1e-6), 0.0..TAU, 0.0..TAU, 0.0..TAU).prop_map(
            |(a, e, i, raan, w, nu)| OrbitalElements {
                semi_major_axis_m: a,
                eccentricity: e,
                inclination_rad: i,
                raan_rad: raan,
                arg_periapsis_rad: w,
                true_anomaly_rad: nu,
            },
        )
    }

    proptest! {
        #[test]
        fn prop_elements_state_round_trip(el in arb_elliptic()) {
            let s = el.to_state(MU_M3_S2).unwrap();
            let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
            prop_assert!((back.semi_major_axis_m / el.semi_major_axis_m - 1.0).abs() < 1e-10);
            prop_assert!((back.eccentricity - el.eccentricity).abs() < 1e-12);
            prop_assert!((back.inclination_rad - el.inclination_rad).abs() < 1e-12);
            // Ω is conditioned by 1/sin i, ω and ν by 1/e: compare the well-conditioned
            // combinations always, the individual angles where the conditioning allows.
            let tol_node = ANGLE_TOL_RAD + 1e-15 / el.inclination_rad.sin();
            let tol_peri = ANGLE_TOL_RAD + 1e-14 / el.eccentricity + tol_node;
            prop_assert!(dang(back.raan_rad, el.raan_rad).abs() < tol_node);
            prop_assert!(dang(back.argument_of_latitude_rad(), el.argument_of_latitude_rad()).abs() < tol_node);
            prop_assert!(dang(back.arg_periapsis_rad, el.arg_periapsis_rad).abs() < tol_peri);
            prop_assert!(dang(back.true_anomaly_rad, el.true_anomaly_rad).abs() < tol_peri);
            let s2 = back.to_state(MU_M3_S2).unwrap();
            prop_assert!((s2.r_m - s.r_m).norm() < STATE_REL_TOL * s.r_m.norm() * 10.0);
            prop_assert!((s2.v_m_s - s.v_m_s).norm() < STATE_REL_TOL * s.v_m_s.norm() * 10.0);
        }

        #[test]
        fn prop_near_circular_inclined(
            a in 6.5e6..1.0e7f64, e in 0.0..1e-6f64, i in 0.05..3.09f64,
            raan in 0.0..TAU, w in 0.0..TAU, nu in 0.0..TAU,
        ) {
            // Convention: for e <= CIRCULAR_ECCENTRICITY_TOL, ω = 0 and ν = u; above it ω, ν
            // are individually ill-conditioned (~1e-15/e) but u = ω + ν is not.
            let el = OrbitalElements { semi_major_axis_m: a, eccentricity: e, inclination_rad: i,
                raan_rad: raan, arg_periapsis_rad: w, true_anomaly_rad: nu };
            let s = el.to_state(MU_M3_S2).unwrap();
            let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
            prop_assert!((back.eccentricity - e).abs() < 1e-12);
            prop_assert!((back.inclination_rad - i).abs() < 1e-12);
            prop_assert!(dang(back.raan_rad, raan).abs() < 1e-12);
            prop_assert!(dang(back.argument_of_latitude_rad(), el.argument_of_latitude_rad()).abs() < 1e-10);
            if back.eccentricity <= CIRCULAR_ECCENTRICITY_TOL {
                prop_assert_eq!(back.arg_periapsis_rad, 0.0);
            }
        }

        #[test]
        fn prop_near_equatorial_eccentric(
            a in 7.0e6..3.0e7f64, e in 0.01..0.8f64, i in 0.0..1e-6f64,
            raan in 0.0..TAU, w in 0.0..TAU, nu in 0.0..TAU,
        ) {
            // Convention: for sin i <= EQUATORIAL_TOL, Ω = 0 and ω = longitude of periapsis;
            // above it Ω and ω are ill-conditioned but Ω + ω is not.
            let el = OrbitalElements { semi_major_axis_m: a, eccentricity: e, inclination_rad: i,
                raan_rad: raan, arg_periapsis_rad: w, true_anomaly_rad: nu };
            let s = el.to_state(MU_M3_S2).unwrap();
            let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
            prop_assert!((back.eccentricity - e).abs() < 1e-12);
            prop_assert!((back.inclination_rad - i).abs() < 1e-12);
            prop_assert!(dang(back.true_anomaly_rad, nu).abs() < 1e-10);
            prop_assert!(dang(back.raan_rad + back.arg_periapsis_rad, raan + w).abs() < 1e-9);
            if i.sin() <= EQUATORIAL_TOL {
                prop_assert_eq!(back.raan_rad, 0.0);
            }
        }

        #[test]
        fn prop_near_circular_near_equatorial(
            a in 6.5e6..1.0e7f64, e in 0.0..1e-6f64, i in 0.0..1e-6f64,
            raan in 0.0..TAU, w in 0.0..TAU, nu in 0.0..TAU,
        ) {
            let el = OrbitalElements { semi_major_axis_m: a, eccentricity: e, inclination_rad: i,
                raan_rad: raan, arg_periapsis_rad: w, true_anomaly_rad: nu };
            let s = el.to_state(MU_M3_S2).unwrap();
            let back = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).unwrap();
            // The well-conditioned quantity is the true longitude Ω + ω + ν (prograde).
            let lon = back.raan_rad + back.arg_periapsis_rad + back.true_anomaly_rad;
            prop_assert!(dang(lon, raan + w + nu).abs() < 1e-8);
            prop_assert!((back.eccentricity - e).abs() < 1e-12);
            prop_assert!((back.inclination_rad - i).abs() < 1e-12);
            let s2 = back.to_state(MU_M3_S2).unwrap();
            prop_assert!((s2.r_m - s.r_m).norm() < 1e-6);
            prop_assert!((s2.v_m_s - s.v_m_s).norm() < 1e-9);
        }
    }
}
