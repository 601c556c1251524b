//! One seeded realisation δ(z) of the relative density perturbation (model in the `dispersion`
//! module doc): the profile-wide draw ξ₁, the small-scale Gaussian process ξ₂(z) on a grid, and
//! the C¹ evaluation of δ and dδ/dz.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;

use super::params::DensityDispersionParams;
use crate::ModelError;
use crate::atmosphere::interp::{CubicSpline, EndCondition, Pchip};

/// Half-width of the discrete Gaussian convolution kernel, in kernel standard deviations: the
/// truncated weight is exp(−12.5) ≈ 4e-6 of the central one.
const KERNEL_HALF_WIDTH_SIGMAS: f64 = 5.0;

/// δ and its altitude derivative at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DensityPerturbationSample {
    /// Relative density perturbation δ (ρ = ρ_US76 (1 + δ)), dimensionless.
    pub density_rel: f64,
    /// dδ/dz (1/m).
    pub d_density_rel_d_alt_1_m: f64,
}

/// One realisation of δ(z), deterministic in `(seed, params)`.
#[derive(Debug, Clone, PartialEq)]
pub struct DensityPerturbation {
    seed: u64,
    params: DensityDispersionParams,
    sigma: Pchip,
    large_scale_draw: f64,
    small_scale: CubicSpline,
}

impl DensityPerturbation {
    /// Draws the profile of `seed`: first ξ₁, then the white noise of the small-scale grid, all
    /// from `Pcg64Mcg::seed_from_u64(seed)`.
    ///
    /// ξ₂ on the grid z_i = bottom + i Δz is the discrete convolution Σ_k w_k η_{i+k} / ‖w‖ of
    /// white noise η ~ N(0, 1) with Gaussian weights w_k = exp(−(kΔz)²/(2ℓ²)), ℓ = L/√2: the
    /// convolution of two Gaussians of width ℓ has width √2 ℓ = L, so the correlation is
    /// exp(−Δz²/(2L²)) and the variance exactly 1.
    pub fn new(seed: u64, params: &DensityDispersionParams) -> Result<Self, ModelError> {
        params.validate()?;
        let sigma = params.sigma_interpolant()?;
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let large_scale_draw: f64 = StandardNormal.sample(&mut rng);

        let dz = params.grid_spacing_m;
        let span = params.profile_top_m - params.profile_bottom_m;
        // Validation bounds span/dz by 1e6, so these conversions are exact and in range.
        let n_cells = (span / dz).ceil() as usize;
        let n = n_cells + 1;
        let ell = params.correlation_length_m / std::f64::consts::SQRT_2;
        let half = (KERNEL_HALF_WIDTH_SIGMAS * ell / dz).ceil() as usize;
        let weights: Vec<f64> = (0..=2 * half)
            .map(|j| {
                let x = (j as f64 - half as f64) * dz / ell;
                (-0.5 * x * x).exp()
            })
            .collect();
        let norm = weights.iter().map(|w| w * w).sum::<f64>().sqrt();
        let noise: Vec<f64> = (0..n + 2 * half).map(|_| StandardNormal.sample(&mut rng)).collect();
        let z: Vec<f64> = (0..n).map(|i| params.profile_bottom_m + i as f64 * dz).collect();
        let xi2: Vec<f64> = (0..n)
            .map(|i| weights.iter().zip(&noise[i..]).map(|(w, e)| w * e).sum::<f64>() / norm)
            .collect();
        let small_scale = CubicSpline::new(
            "small-scale density perturbation grid",
            z,
            xi2,
            EndCondition::Slope(0.0),
            EndCondition::Slope(0.0),
        )?;
        Ok(Self { seed, params: params.clone(), sigma, large_scale_draw, small_scale })
    }

    /// The seed this profile was drawn from.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The parameters this profile was drawn with.
    pub fn params(&self) -> &DensityDispersionParams {
        &self.params
    }

    /// The profile-wide large-scale draw ξ₁.
    pub fn large_scale_draw(&self) -> f64 {
        self.large_scale_draw
    }

    /// The small-scale process ξ₂(z) and dξ₂/dz (1/m) (unit variance); constant outside the grid.
    pub fn small_scale(&self, geometric_alt_m: f64) -> (f64, f64) {
        self.small_scale.eval(geometric_alt_m)
    }

    /// δ(z) and dδ/dz at geometric altitude `geometric_alt_m` (m).
    ///
    /// With g = (c₁ s ξ₁ + c₂ ξ₂)/n and n' = c₁² s s'/n:
    /// δ' = σ' g + σ [(c₁ s' ξ₁ + c₂ ξ₂') n − (c₁ s ξ₁ + c₂ ξ₂) n'] / n².
    pub fn sample(&self, geometric_alt_m: f64) -> DensityPerturbationSample {
        let z = geometric_alt_m;
        let c1 = self.params.large_scale_weight;
        let c2 = self.params.small_scale_weight();
        let (sig, dsig) = self.sigma.eval(z);
        let (s, ds) = self.params.sign_change(z);
        let (x2, dx2) = self.small_scale.eval(z);
        let x1 = self.large_scale_draw;
        let n = (c1 * c1 * s * s + c2 * c2).sqrt();
        let dn = c1 * c1 * s * ds / n;
        let num = c1 * s * x1 + c2 * x2;
        let dnum = c1 * ds * x1 + c2 * dx2;
        let g = num / n;
        let dg = (dnum * n - num * dn) / (n * n);
        DensityPerturbationSample {
            density_rel: sig * g,
            d_density_rel_d_alt_1_m: dsig * g + sig * dg,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Number of profiles of the ensemble tests.
    const N_PROFILES: usize = 2000;
    /// Number of standard errors allowed for an ensemble statistic (two-sided 6e-5 per check).
    const N_STANDARD_ERRORS: f64 = 4.0;

    fn ensemble(params: &DensityDispersionParams) -> Vec<DensityPerturbation> {
        (0..N_PROFILES as u64).map(|seed| DensityPerturbation::new(seed, params).unwrap()).collect()
    }

    /// Sample mean and standard deviation of `x`.
    fn mean_std(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
        (m, v.sqrt())
    }

    fn correlation(a: &[f64], b: &[f64]) -> f64 {
        let (ma, sa) = mean_std(a);
        let (mb, sb) = mean_std(b);
        let n = a.len() as f64;
        a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum::<f64>() / ((n - 1.0) * sa * sb)
    }

    #[test]
    fn ensemble_sigma_and_mean_match_the_table() {
        let params = DensityDispersionParams::ksc_february();
        let profiles = ensemble(&params);
        let n = N_PROFILES as f64;
        for z_km in [0.0, 2.0, 5.0, 8.5, 12.0, 20.0, 30.0, 50.0, 70.0, 100.0] {
            let z = z_km * 1e3;
            let d: Vec<f64> = profiles.iter().map(|p| p.sample(z).density_rel).collect();
            let (m, s) = mean_std(&d);
            let sigma = params.sigma_density_rel_at(z).unwrap();
            eprintln!(
                "z={z_km} km: sample std/sigma {:.4}, mean/sigma {:+.4}",
                s / sigma,
                m / sigma
            );
            // Standard error of a Gaussian sample σ is σ/√(2N); of the mean, σ/√N.
            let sigma_bound = N_STANDARD_ERRORS / (2.0 * n).sqrt();
            assert!((s / sigma - 1.0).abs() < sigma_bound, "z={z_km} km: std {s} vs sigma {sigma}");
            assert!(m.abs() < N_STANDARD_ERRORS * sigma / n.sqrt(), "z={z_km} km: mean {m}");
        }
    }

    #[test]
    fn correlations_match_the_model_and_change_sign_across_the_isopycnic_level() {
        let params = DensityDispersionParams::ksc_february();
        let profiles = ensemble(&params);
        let n = N_PROFILES as f64;
        for (z1, z2) in [(5e3, 12e3), (30e3, 33e3), (40e3, 50e3), (2e3, 4e3)] {
            let a: Vec<f64> = profiles.iter().map(|p| p.sample(z1).density_rel).collect();
            let b: Vec<f64> = profiles.iter().map(|p| p.sample(z2).density_rel).collect();
            let r = correlation(&a, &b);
            let model = params.model_correlation(z1, z2).unwrap();
            eprintln!("corr({z1} m, {z2} m): sample {r:+.4}, model {model:+.4}");
            // Standard error of a sample correlation: (1 − ρ²)/√N.
            let bound = N_STANDARD_ERRORS * (1.0 - model * model) / n.sqrt();
            assert!((r - model).abs() < bound, "({z1}, {z2}): sample {r} vs model {model}");
            if (z1, z2) == (5e3, 12e3) {
                // Model −0.082: the large-scale part −c1² s(5)s(12) = −0.32 outweighs the
                // small-scale c2² exp(−0.98) = +0.24 (before normalisation by n(5)n(12) = 0.96).
                assert!(model < -0.05 && r < 0.0, "5 vs 12 km: {r}");
            }
        }
    }

    #[test]
    fn same_seed_same_profile_different_seed_different_profile() {
        let params = DensityDispersionParams::ksc_february();
        let a = DensityPerturbation::new(42, &params).unwrap();
        let b = DensityPerturbation::new(42, &params).unwrap();
        let c = DensityPerturbation::new(43, &params).unwrap();
        assert_eq!(a, b);
        assert_ne!(a.large_scale_draw(), c.large_scale_draw());
        for z in [0.0, 7.3e3, 44e3] {
            assert_eq!(a.sample(z), b.sample(z));
            assert_ne!(a.sample(z), c.sample(z));
        }
        assert_eq!(a.seed(), 42);
    }

    #[test]
    fn invalid_params_are_rejected() {
        let params = DensityDispersionParams {
            correlation_length_m: -1.0,
            ..DensityDispersionParams::ksc_february()
        };
        assert!(DensityPerturbation::new(1, &params).is_err());
    }

    /// FD step (m) and tolerance on dδ/dz (1/m): δ ≤ ~0.6 varies on the scale L = 5 km, the
    /// spline grid is 500 m, so |δ'''| ≲ 0.6/(500 m)³ and h²|δ'''|/6 ≲ 1e-9 /m at h = 1 m;
    /// round-off ε·δ/h ≈ 1e-16. σ(z) and the grid ends are only C¹ (δ'' jumps), so stencils
    /// straddling them are skipped. |dδ/dz| is ~1e-5 /m, so the test is ~1e-4 relative.
    const FD_STEP_M: f64 = 1.0;
    const DELTA_DERIVATIVE_TOL_1_M: f64 = 1e-9;

    proptest! {
        #[test]
        fn derivative_matches_finite_differences(seed in 0u64..1_000_000, z in -20e3f64..250e3) {
            let params = DensityDispersionParams::ksc_february();
            let mut c1_points = params.sigma_alt_m.clone();
            c1_points.extend([params.profile_bottom_m, params.profile_top_m]);
            prop_assume!(c1_points.iter().all(|k| (z - k).abs() > 2.0 * FD_STEP_M));
            let p = DensityPerturbation::new(seed, &params).unwrap();
            let fd = (p.sample(z + FD_STEP_M).density_rel - p.sample(z - FD_STEP_M).density_rel) / (2.0 * FD_STEP_M);
            let an = p.sample(z).d_density_rel_d_alt_1_m;
            prop_assert!((fd - an).abs() < DELTA_DERIVATIVE_TOL_1_M, "z={}: fd {:e} an {:e}", z, fd, an);
        }
    }
}
