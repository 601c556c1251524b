//! Earth constants used by the gravity models and by the mass-flow equation: J2, the standard
//! gravity g₀, and (re-exported from `ascent_frames::wgs84`, TR8350.2 Table 3.1) the
//! gravitational parameter μ = 3.986004418e14 m³/s² (§7.3 eq. (4)), the equatorial radius
//! R₀ = 6 378 137 m (§4.4) and the rotation rate ω_E = 7.292115e-5 rad/s (§4.4 eq. (14)).
//!
//! A mission on another body (or with other constants) passes an [`ascent_frames::Earth`] to
//! the gravity constructors ([`crate::gravity::InverseSquare::of`],
//! [`crate::gravity::J2Gravity::of`]); these constants are WGS-84's.
//!
//! # References
//! - NIMA TR8350.2, *Department of Defense World Geodetic System 1984*, 3rd ed. (2000).
//! - EGM96: Lemoine et al., NASA/TP-1998-206861; J2 = −√5 · C̄₂₀ with C̄₂₀ = −0.484165371736e-3.
//! - BIPM, *The International System of Units*: standard acceleration of gravity
//!   g_n = 9.80665 m/s² (conventional, exact).

pub use ascent_frames::Earth;
/// Second zonal harmonic J2 of EGM96 (`ascent_frames::wgs84::J2_EGM96`). The most used value
/// (note `environment-and-vehicles.md` §6.1). The report's gravity is the central field (§4.4);
/// J2 is an option beyond the report, off by default.
pub use ascent_frames::wgs84::J2_EGM96;
pub use ascent_frames::wgs84::{EARTH_ROTATION_RATE_RAD_S, EQUATORIAL_RADIUS_M, MU_M3_S2};

/// Standard gravity g₀ = 9.80665 m/s² (conventional, exact).
///
/// The report's g₀ of the non-dimensionalisation (§4.4) and of ṁ = T/(g₀ I_sp) (§4.2 eq. (3),
/// §7.3 eq. (3)). Vehicles carry their own g₀ for the mass flow (report-notes.md, "Two mass-flow
/// conventions": the AMS tables imply g₀ ≈ 9.80); this constant is the default.
pub const G0_STANDARD_M_S2: f64 = 9.80665;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn val_egm96_j2_from_normalised_c20() {
        // EGM96 C̄₂₀ = −0.484165371736e-3 (note §6.1); J2 = −√5 C̄₂₀ = 1.08262668e-3.
        const J2_TOL: f64 = 1e-11; // J2 printed to 9 significant figures
        let j2 = -(5.0_f64).sqrt() * (-0.484165371736e-3);
        assert!((j2 - J2_EGM96).abs() < J2_TOL, "J2 from C20 = {j2}, constant = {J2_EGM96}");
    }
}
