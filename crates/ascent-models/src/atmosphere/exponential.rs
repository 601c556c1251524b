//! An isothermal exponential atmosphere ρ = ρ₀ exp(−h/H), p = p₀ exp(−h/H), constant speed of
//! sound: the classic analytic model for quick studies and for solver tests with a closed-form
//! ∂ρ/∂r (peers.md: exponential-atmosphere drag is what most open ascent optimisers use).

use super::us76::{GAMMA_AIR, M0_KG_KMOL, R_STAR_J_KMOL_K, US76_G0_M_S2, US76_MIN_ALT_M};
use super::{Atmosphere, AtmosphereSample};
use crate::ModelError;

/// ρ(h) = ρ₀ e^(−h/H) and p(h) = p₀ e^(−h/H) with a constant speed of sound.
///
/// Temperature is reported as the ideal-gas value p₀M₀/(ρ₀R*) (USSA76 constants), constant.
/// Below −5 km (USSA76's lower limit, kept here for a common convention) the state is frozen with
/// zero derivatives, so a trajectory diving through the surface cannot overflow the exponential.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExponentialAtmosphere {
    surface_density_kg_m3: f64,
    scale_height_m: f64,
    surface_pressure_pa: f64,
    speed_of_sound_m_s: f64,
}

fn positive(quantity: &'static str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::NotFinite { quantity, value });
    }
    if value <= 0.0 {
        return Err(ModelError::OutOfRange { quantity, value, allowed: "> 0" });
    }
    Ok(value)
}

impl ExponentialAtmosphere {
    /// Fully specified model. Every argument must be finite and > 0.
    pub fn new(
        surface_density_kg_m3: f64,
        scale_height_m: f64,
        surface_pressure_pa: f64,
        speed_of_sound_m_s: f64,
    ) -> Result<Self, ModelError> {
        Ok(Self {
            surface_density_kg_m3: positive("surface density (kg/m^3)", surface_density_kg_m3)?,
            scale_height_m: positive("density scale height (m)", scale_height_m)?,
            surface_pressure_pa: positive("surface pressure (Pa)", surface_pressure_pa)?,
            speed_of_sound_m_s: positive("speed of sound (m/s)", speed_of_sound_m_s)?,
        })
    }

    /// Hydrostatically consistent isothermal model: p₀ = ρ₀g₀H (an isothermal atmosphere in
    /// constant gravity g₀ has H = RT/g₀) and V_s = √(γp₀/ρ₀) = √(γg₀H), γ = 1.4.
    pub fn isothermal(surface_density_kg_m3: f64, scale_height_m: f64) -> Result<Self, ModelError> {
        let rho0 = positive("surface density (kg/m^3)", surface_density_kg_m3)?;
        let h = positive("density scale height (m)", scale_height_m)?;
        let p0 = rho0 * US76_G0_M_S2 * h;
        Self::new(rho0, h, p0, (GAMMA_AIR * p0 / rho0).sqrt())
    }

    /// Surface density ρ₀ (kg/m³).
    pub fn surface_density_kg_m3(&self) -> f64 {
        self.surface_density_kg_m3
    }

    /// Scale height H (m).
    pub fn scale_height_m(&self) -> f64 {
        self.scale_height_m
    }

    /// Surface pressure p₀ (Pa).
    pub fn surface_pressure_pa(&self) -> f64 {
        self.surface_pressure_pa
    }

    /// Constant speed of sound (m/s).
    pub fn speed_of_sound_m_s(&self) -> f64 {
        self.speed_of_sound_m_s
    }
}

impl Atmosphere for ExponentialAtmosphere {
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample {
        let frozen = geometric_alt_m < US76_MIN_ALT_M;
        let h = if frozen { US76_MIN_ALT_M } else { geometric_alt_m };
        let f = (-h / self.scale_height_m).exp();
        let rho = self.surface_density_kg_m3 * f;
        let p = self.surface_pressure_pa * f;
        let slope = if frozen { 0.0 } else { -1.0 / self.scale_height_m };
        AtmosphereSample {
            temperature_k: self.surface_pressure_pa * M0_KG_KMOL
                / (self.surface_density_kg_m3 * R_STAR_J_KMOL_K),
            pressure_pa: p,
            density_kg_m3: rho,
            speed_of_sound_m_s: self.speed_of_sound_m_s,
            d_density_d_alt_kg_m4: rho * slope,
            d_pressure_d_alt_pa_m: p * slope,
            d_speed_of_sound_d_alt_1_s: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::test_util::check_derivatives;
    use proptest::prelude::*;

    /// Round-off of one exp and a product (relative).
    const REL_TOL: f64 = 1e-14;

    #[test]
    fn values_and_validation() {
        let atm = ExponentialAtmosphere::new(1.225, 7200.0, 101_325.0, 340.0).unwrap();
        let s = atm.sample(7200.0);
        assert!((s.density_kg_m3 - 1.225 / std::f64::consts::E).abs() < REL_TOL * 1.225);
        assert!((s.pressure_pa - 101_325.0 / std::f64::consts::E).abs() < REL_TOL * 101_325.0);
        assert!((s.d_density_d_alt_kg_m4 + s.density_kg_m3 / 7200.0).abs() < REL_TOL);
        assert_eq!(s.speed_of_sound_m_s, 340.0);
        assert!(matches!(
            ExponentialAtmosphere::new(-1.0, 7200.0, 1e5, 340.0),
            Err(ModelError::OutOfRange { .. })
        ));
        assert!(matches!(
            ExponentialAtmosphere::new(1.2, f64::NAN, 1e5, 340.0),
            Err(ModelError::NotFinite { .. })
        ));
        assert!(ExponentialAtmosphere::isothermal(1.2, 0.0).is_err());
        // Frozen below −5 km, underflows to 0 (not NaN) far above.
        assert_eq!(atm.sample(-1e300).density_kg_m3, atm.sample(US76_MIN_ALT_M).density_kg_m3);
        assert_eq!(atm.sample(1e300).density_kg_m3, 0.0);
    }

    #[test]
    fn isothermal_is_hydrostatic() {
        // dp/dh = −ρ g0 exactly for the isothermal construction.
        let atm = ExponentialAtmosphere::isothermal(1.225, 8434.0).unwrap();
        for h in [0.0, 1e4, 5e4] {
            let s = atm.sample(h);
            let hydro = -s.density_kg_m3 * US76_G0_M_S2;
            assert!((s.d_pressure_d_alt_pa_m - hydro).abs() < 1e-12 * hydro.abs());
        }
        // T = g0 H M0 / R* ≈ 288.1 K for H = 8434 m.
        let t = atm.sample(0.0).temperature_k;
        assert!((t - US76_G0_M_S2 * 8434.0 * M0_KG_KMOL / R_STAR_J_KMOL_K).abs() < 1e-9);
    }

    proptest! {
        #[test]
        fn derivatives_match_finite_differences(z in -4_990.0f64..300_000.0, h in 3_000.0f64..20_000.0) {
            let atm = ExponentialAtmosphere::isothermal(1.225, h).unwrap();
            prop_assert!(check_derivatives(&atm, z).is_ok(), "{:?}", check_derivatives(&atm, z));
        }
    }
}
