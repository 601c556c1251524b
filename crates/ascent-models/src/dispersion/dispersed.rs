//! [`DispersedAtmosphere`]: a base atmosphere (USSA76 by default) with one seeded density and
//! pressure perturbation profile applied, implementing [`Atmosphere`] with consistent derivatives.

use super::params::DensityDispersionParams;
use super::perturbation::DensityPerturbation;
use crate::ModelError;
use crate::atmosphere::{Atmosphere, AtmosphereSample, Us76};

/// Below this relative perturbation the factor 1 + δ is continued by a positive exponential
/// (see [`positive_factor`]).
const FLOOR_START_REL: f64 = -0.5;

/// Density (or pressure) factor F(δ): 1 + δ for δ ≥ −0.5, and 0.5 exp(2(δ + 0.5)) below, which
/// matches value and slope at −0.5 (C¹) and stays positive. With σ ≤ 15 % the branch is reached
/// only beyond 3.3 σ at the top of the mesosphere and beyond 25 σ in the troposphere; it exists so
/// that no seed can produce a negative density. Returns (F, dF/dδ).
fn positive_factor(delta: f64) -> (f64, f64) {
    if delta >= FLOOR_START_REL {
        (1.0 + delta, 1.0)
    } else {
        let e = (2.0 * (delta - FLOOR_START_REL)).exp();
        (0.5 * e, e)
    }
}

/// A base [`Atmosphere`] with one realisation of the density/pressure dispersion of data note
/// §5.5 (model in the `dispersion` module doc):
///
/// ```text
/// ρ = ρ_base F(δ),   p = p_base F(k δ),   T = T_base F(kδ)/F(δ),   V_s = V_s,base √(F(kδ)/F(δ))
/// ```
///
/// with F(x) = 1 + x (and a positive C¹ floor far in the tail, never reached in practice), and the
/// derivatives by the product and chain rules with dδ/dz.
#[derive(Debug, Clone, PartialEq)]
pub struct DispersedAtmosphere<A = Us76> {
    base: A,
    perturbation: DensityPerturbation,
}

impl DispersedAtmosphere<Us76> {
    /// USSA76 dispersed with the profile of `seed` (deterministic in `(seed, params)`).
    pub fn new(seed: u64, params: &DensityDispersionParams) -> Result<Self, ModelError> {
        Self::with_base(Us76::new(), seed, params)
    }
}

impl<A: Atmosphere> DispersedAtmosphere<A> {
    /// Any base atmosphere dispersed with the profile of `seed`.
    pub fn with_base(
        base: A,
        seed: u64,
        params: &DensityDispersionParams,
    ) -> Result<Self, ModelError> {
        Ok(Self { base, perturbation: DensityPerturbation::new(seed, params)? })
    }

    /// The undispersed atmosphere.
    pub fn base(&self) -> &A {
        &self.base
    }

    /// The perturbation profile δ(z).
    pub fn perturbation(&self) -> &DensityPerturbation {
        &self.perturbation
    }
}

impl<A: Atmosphere> Atmosphere for DispersedAtmosphere<A> {
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample {
        let b = self.base.sample(geometric_alt_m);
        let d = self.perturbation.sample(geometric_alt_m);
        let k = self.perturbation.params().pressure_to_density_ratio;
        let (f_rho, df_rho_dd) = positive_factor(d.density_rel);
        let (f_p, df_p_dd) = positive_factor(k * d.density_rel);
        let df_rho = df_rho_dd * d.d_density_rel_d_alt_1_m;
        let df_p = df_p_dd * k * d.d_density_rel_d_alt_1_m;
        let ratio = f_p / f_rho;
        let d_ratio = (df_p * f_rho - f_p * df_rho) / (f_rho * f_rho);
        let sqrt_ratio = ratio.sqrt();
        AtmosphereSample {
            temperature_k: b.temperature_k * ratio,
            pressure_pa: b.pressure_pa * f_p,
            density_kg_m3: b.density_kg_m3 * f_rho,
            speed_of_sound_m_s: b.speed_of_sound_m_s * sqrt_ratio,
            d_density_d_alt_kg_m4: b.d_density_d_alt_kg_m4 * f_rho + b.density_kg_m3 * df_rho,
            d_pressure_d_alt_pa_m: b.d_pressure_d_alt_pa_m * f_p + b.pressure_pa * df_p,
            d_speed_of_sound_d_alt_1_s: b.d_speed_of_sound_d_alt_1_s * sqrt_ratio
                + b.speed_of_sound_m_s * d_ratio / (2.0 * sqrt_ratio),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::ExponentialAtmosphere;
    use crate::atmosphere::test_util::check_derivatives;
    use proptest::prelude::*;

    /// Round-off of a few products (relative).
    const REL_TOL: f64 = 1e-13;

    #[test]
    fn applies_delta_to_density_and_half_of_it_to_pressure() {
        let params = DensityDispersionParams::ksc_february();
        let atm = DispersedAtmosphere::new(7, &params).unwrap();
        for z in [0.0, 11e3, 35e3, 80e3] {
            let (s, b) = (atm.sample(z), atm.base().sample(z));
            let d = atm.perturbation().sample(z).density_rel;
            assert!((s.density_kg_m3 / b.density_kg_m3 - 1.0 - d).abs() < REL_TOL);
            assert!((s.pressure_pa / b.pressure_pa - 1.0 - 0.5 * d).abs() < REL_TOL);
            let t_rel = s.temperature_k / b.temperature_k - 1.0;
            // δ_T = (1 + δ_p)/(1 + δ) − 1 ≈ δ_p − δ to second order.
            assert!((t_rel - (0.5 * d - d)).abs() < 2.0 * d * d);
            // Ideal gas with the base molar mass: p/(ρT) unchanged.
            let gas = |x: &AtmosphereSample| x.pressure_pa / (x.density_kg_m3 * x.temperature_k);
            assert!((gas(&s) / gas(&b) - 1.0).abs() < REL_TOL);
        }
    }

    #[test]
    fn deterministic_in_seed() {
        let params = DensityDispersionParams::ksc_february();
        let a = DispersedAtmosphere::new(2024, &params).unwrap();
        let b = DispersedAtmosphere::new(2024, &params).unwrap();
        for z in [0.0, 9e3, 60e3] {
            assert_eq!(a.sample(z), b.sample(z));
        }
    }

    #[test]
    fn floor_is_c1_and_positive() {
        let (v, d) = positive_factor(FLOOR_START_REL);
        let (v2, d2) = positive_factor(FLOOR_START_REL - 1e-12);
        assert!((v - v2).abs() < 1e-11 && (d - d2).abs() < 1e-11);
        assert!(positive_factor(-10.0).0 > 0.0);
    }

    #[test]
    fn finite_for_any_altitude() {
        let atm = DispersedAtmosphere::new(3, &DensityDispersionParams::ksc_february()).unwrap();
        for z in [-f64::MAX, -1e7, 0.0, 2e5, 1e6, 1e9, f64::MAX] {
            let s = atm.sample(z);
            assert!(s.density_kg_m3.is_finite() && s.density_kg_m3 >= 0.0, "{z}: {s:?}");
            assert!(s.d_density_d_alt_kg_m4.is_finite(), "{z}: {s:?}");
            assert!(s.d_speed_of_sound_d_alt_1_s.is_finite(), "{z}: {s:?}");
        }
    }

    /// Altitudes where the dispersed model is only C⁰ or C¹ (layer bases of USSA76 below 86 km,
    /// 86 km, −5 km, 1000 km; σ knots and grid ends are C¹ only, so FD stencils must avoid them).
    fn kinks_m(params: &DensityDispersionParams) -> Vec<f64> {
        let mut k: Vec<f64> = [0.0, 11e3, 20e3, 32e3, 47e3, 51e3, 71e3]
            .iter()
            .map(|&h| crate::atmosphere::geometric_alt_m(h))
            .collect();
        k.extend([-5e3, 86e3, 1e6, params.profile_bottom_m, params.profile_top_m]);
        k.extend(params.sigma_alt_m.iter().copied());
        k
    }

    proptest! {
        #[test]
        fn derivatives_match_finite_differences(seed in 0u64..100_000, z in -4_990.0f64..300e3) {
            let params = DensityDispersionParams::ksc_february();
            prop_assume!(kinks_m(&params).iter().all(|&k| (z - k).abs() > 10.0));
            let atm = DispersedAtmosphere::new(seed, &params).unwrap();
            prop_assert!(check_derivatives(&atm, z).is_ok(), "{:?}", check_derivatives(&atm, z));
        }

        #[test]
        fn derivatives_with_a_smooth_base(seed in 0u64..100_000, z in 0.0f64..150e3) {
            let params = DensityDispersionParams::ksc_february();
            prop_assume!(kinks_m(&params).iter().all(|&k| (z - k).abs() > 10.0));
            let base = ExponentialAtmosphere::isothermal(1.225, 7_000.0).unwrap();
            let atm = DispersedAtmosphere::with_base(base, seed, &params).unwrap();
            prop_assert!(check_derivatives(&atm, z).is_ok(), "{:?}", check_derivatives(&atm, z));
        }
    }
}
