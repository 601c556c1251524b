//! WGS-84 defining and derived geometric constants, plus the Earth gravitational parameter μ and
//! rotation rate used throughout the report.
//!
//! Values from NIMA TR8350.2, *Department of Defense World Geodetic System 1984*, 3rd ed.
//! (2000), Tables 3.1 and 3.3. The eccentricity e = 0.0818191908426 is the value quoted in the
//! report (§3.2, printed there as 0.0818191).
//!
//! # References
//! - NIMA TR8350.2, 3rd edition, amendment 1 (2000).

/// Semi-major (equatorial) radius a, m (TR8350.2 Table 3.1). Also the report's R₀ (§4.4).
pub const EQUATORIAL_RADIUS_M: f64 = 6_378_137.0;

/// Inverse flattening 1/f (TR8350.2 Table 3.1).
pub const INVERSE_FLATTENING: f64 = 298.257223563;

/// Flattening f = (a − b)/a.
pub const FLATTENING: f64 = 1.0 / INVERSE_FLATTENING;

/// First eccentricity squared e² = f(2 − f) = 6.69437999014e-3 (TR8350.2 Table 3.3).
pub const ECCENTRICITY_SQUARED: f64 = FLATTENING * (2.0 - FLATTENING);

/// First eccentricity e = 0.0818191908426 (TR8350.2 Table 3.3; report §3.2 eq. (2)).
/// Equal to `ECCENTRICITY_SQUARED.sqrt()` to the last digit (checked by a test).
pub const ECCENTRICITY: f64 = 0.0818191908426;

/// Semi-minor (polar) radius b = a(1 − f) = 6,356,752.3142 m (TR8350.2 Table 3.3).
pub const POLAR_RADIUS_M: f64 = EQUATORIAL_RADIUS_M * (1.0 - FLATTENING);

/// Earth rotation rate ω_E, rad/s (TR8350.2 Table 3.1; §4.3, §4.4 eq. (14)).
pub const EARTH_ROTATION_RATE_RAD_S: f64 = 7.292115e-5;

/// Earth gravitational parameter μ = GM (atmosphere included), m³/s² (TR8350.2 Table 3.1).
/// The report's μ; `ascent-models` gravity reuses it.
pub const MU_M3_S2: f64 = 3.986004418e14;

/// Second zonal harmonic J2 of EGM96 (= −√5 · C̄₂₀, C̄₂₀ = −0.484165371736e-3), dimensionless
/// (Lemoine et al., NASA/TP-1998-206861; note `environment-and-vehicles.md` §6.1). The J2 of
/// [`crate::Earth::WGS84`].
pub const J2_EGM96: f64 = 1.08262668e-3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn val_tr8350_derived_constants() {
        // TR8350.2 Table 3.3: b = 6356752.3142 m, e² = 6.69437999014e-3, e = 8.1819190842622e-2.
        const LENGTH_TOL_M: f64 = 1e-4; // table printed to 0.1 mm
        assert!((POLAR_RADIUS_M - 6_356_752.314_2).abs() < LENGTH_TOL_M);
        assert!((ECCENTRICITY_SQUARED - 6.694_379_990_14e-3).abs() < 1e-14);
        assert!((ECCENTRICITY - ECCENTRICITY_SQUARED.sqrt()).abs() < 1e-13);
        assert!((ECCENTRICITY - 8.181_919_084_262_2e-2).abs() < 1e-13);
    }
}
