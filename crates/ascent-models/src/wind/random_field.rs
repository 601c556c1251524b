//! Stationary zero-mean, unit-variance Gaussian random profiles on a uniform altitude grid, by
//! spectral synthesis: `ξ(z) = Σ_j √w_j (a_j cos k_j z + b_j sin k_j z)` with `a_j, b_j ~ N(0,1)`
//! and `Σ w_j = 1`, so `Var ξ = 1` exactly and the correlation is `ρ(Δz) = Σ w_j cos(k_j Δz)`.
//! Also the seed-mixing used to give every random ingredient of a wind pair its own stream.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;

/// Weights below this fraction of the largest are dropped.
const MIN_RELATIVE_WEIGHT: f64 = 1e-14;

/// A discretised one-sided spectrum: wavenumbers (rad/m) and normalised weights.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Spectrum {
    modes: Vec<(f64, f64)>,
}

impl Spectrum {
    /// Gaussian correlation `ρ(Δz) = exp(−(Δz/L)²)`: one-sided spectrum ∝ `exp(−k²L²/4)`,
    /// discretised by the trapezoid rule on `k_j = 2πj/P` with period `P = period_m`
    /// (the periodic images at lags `P − Δz` are negligible for `P ≥ span + 8L`).
    pub(super) fn gaussian(corr_length_m: f64, period_m: f64) -> Self {
        let dk = std::f64::consts::TAU / period_m;
        let mut modes = Vec::new();
        for j in 0.. {
            let k = dk * f64::from(j);
            let g = (-(k * corr_length_m).powi(2) / 4.0).exp();
            if g < MIN_RELATIVE_WEIGHT {
                break;
            }
            modes.push((k, if j == 0 { 0.5 * g } else { g }));
        }
        Self::normalised(modes)
    }

    /// Power-law spectrum `S(k) ∝ k^−exponent` for wavelengths in `[min_wavelength_m,
    /// max_wavelength_m]`, on `k_j = 2πj/P`.
    pub(super) fn power_law(
        exponent: f64,
        min_wavelength_m: f64,
        max_wavelength_m: f64,
        period_m: f64,
    ) -> Self {
        let j_min = (period_m / max_wavelength_m).ceil().max(1.0) as u32;
        let j_max = (period_m / min_wavelength_m).floor() as u32;
        let dk = std::f64::consts::TAU / period_m;
        let modes = (j_min..=j_max)
            .map(|j| {
                let k = dk * f64::from(j);
                (k, k.powf(-exponent))
            })
            .collect();
        Self::normalised(modes)
    }

    fn normalised(mut modes: Vec<(f64, f64)>) -> Self {
        let total: f64 = modes.iter().map(|m| m.1).sum();
        for m in &mut modes {
            m.1 /= total;
        }
        Self { modes }
    }

    /// Correlation at lag `dz_m`.
    #[cfg(test)]
    pub(super) fn correlation(&self, dz_m: f64) -> f64 {
        self.modes.iter().map(|(k, w)| w * (k * dz_m).cos()).sum()
    }

    /// One realisation at `z_i = i·dz_m`, `i = 0..n`.
    pub(super) fn sample(&self, n: usize, dz_m: f64, rng: &mut Pcg64Mcg) -> Vec<f64> {
        let mut out = vec![0.0; n];
        for &(k, w) in &self.modes {
            let a: f64 = StandardNormal.sample(rng);
            let b: f64 = StandardNormal.sample(rng);
            let amp = w.sqrt();
            let (a, b) = (amp * a, amp * b);
            // Rotate (cos k z, sin k z) by k·dz per grid step.
            let (s_step, c_step) = (k * dz_m).sin_cos();
            let (mut c, mut s) = (1.0, 0.0);
            for (i, o) in out.iter_mut().enumerate() {
                if i % 64 == 0 {
                    // Re-anchor the recurrence to keep rounding drift at the 1e-16 level.
                    (s, c) = (k * dz_m * i as f64).sin_cos();
                }
                *o += a * c + b * s;
                let c_next = c * c_step - s * s_step;
                s = s * c_step + c * s_step;
                c = c_next;
            }
        }
        out
    }
}

/// SplitMix64 finaliser: a bijective 64-bit mixer (Steele, Lea & Flood, OOPSLA 2014).
pub(super) fn mix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// An independent RNG stream for ingredient `tag` of the pair with seed `seed`.
pub(super) fn stream(seed: u64, tag: u64) -> Pcg64Mcg {
    Pcg64Mcg::seed_from_u64(mix64(seed ^ mix64(tag)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Discretisation error of the Gaussian correlation (trapezoid on a smooth integrand).
    const CORR_TOL: f64 = 1e-6;
    /// Sampling tolerance of the empirical variance: 2000 realisations of 301 correlated points,
    /// 5 standard errors of a χ² variance estimate with ~2000 × 8 effective samples.
    const VAR_TOL: f64 = 0.06;

    #[test]
    fn gaussian_spectrum_reproduces_correlation() {
        let s = Spectrum::gaussian(3500.0, 120_000.0);
        for dz in [0.0, 1000.0, 3500.0, 7000.0] {
            let expected = (-(dz / 3500.0_f64).powi(2)).exp();
            assert!(
                (s.correlation(dz) - expected).abs() < CORR_TOL,
                "lag {dz}: {}",
                s.correlation(dz)
            );
        }
    }

    #[test]
    fn samples_have_unit_variance() {
        let s = Spectrum::power_law(2.4, 200.0, 3000.0, 60_000.0);
        let mut rng = stream(7, 1);
        let (mut sum2, mut n) = (0.0, 0.0);
        for _ in 0..2000 {
            for x in s.sample(301, 100.0, &mut rng) {
                sum2 += x * x;
                n += 1.0;
            }
        }
        let var = sum2 / n;
        assert!((var - 1.0).abs() < VAR_TOL, "variance {var}");
    }
}
