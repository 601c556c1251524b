//! Non-dimensional units of the exo solver (§7.3): lengths in R₀, time in √(R₀/g₀), speeds in
//! √(R₀g₀), with g₀ = μ/R₀² so that the dimensionless gravitational parameter is 1.
//!
//! The factors come from the problem's [`Scales`] (by default
//! [`ascent_frames::scales::Scales::earth`]: WGS-84 R₀ = 6,378,137 m, μ = 3.986004418e14 m³/s²);
//! this file only caches them as plain numbers for the hot loops.

use ascent_frames::scales::Scales;

/// Conversion factors between SI and the solver's non-dimensional variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Units {
    /// Length unit R₀, m.
    pub length_m: f64,
    /// Time unit √(R₀/g₀), s.
    pub time_s: f64,
    /// Speed unit √(R₀g₀) = √(μ/R₀), m/s.
    pub speed_m_s: f64,
    /// Acceleration unit g₀ = μ/R₀², m/s².
    pub accel_m_s2: f64,
}

impl Units {
    /// The report's Earth units (§7.3), μ = 1.
    #[cfg(test)]
    pub(crate) fn earth() -> Self {
        Self::of(&Scales::earth())
    }

    /// The units of `s` (μ = 1 in them).
    pub(crate) fn of(s: &Scales) -> Self {
        Self {
            length_m: s.length_m(),
            time_s: s.time_s(),
            speed_m_s: s.speed_m_s(),
            accel_m_s2: s.accel_m_s2(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circular_speed_at_r0_is_the_speed_unit_and_mu_is_one() {
        let u = Units::earth();
        // √(μ/R₀) = 7905.37 m/s and √(R₀/g₀) = 806.8 s (ascent-frames scales.rs docs).
        assert!((u.speed_m_s - 7905.37).abs() < 0.01, "{}", u.speed_m_s);
        assert!((u.time_s - 806.81).abs() < 0.01, "{}", u.time_s);
        assert!((u.length_m / u.time_s - u.speed_m_s).abs() < 1e-9);
        // μ_nd = μ T²/R³ = 1 with exo-test-state.md's μ.
        let mu_nd = 3.986004418e14 * u.time_s * u.time_s / u.length_m.powi(3);
        assert!((mu_nd - 1.0).abs() < 1e-12);
    }
}
