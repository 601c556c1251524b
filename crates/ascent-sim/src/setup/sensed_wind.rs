//! The told wind corrected in flight with the sensed one: a Kalman filter of the sensed − told
//! wind difference over altitude ([`WindEstimator`]) and the told profile plus the filter's
//! prediction above the vehicle ([`EstimatedWind`], the wind the guidance plans with).
//!
//! # Model of the difference
//! The guidance is told the smoothed profile measured ≈ 2 h before the flight; the vehicle flies
//! the raw one (report §6.3, §12). Their difference d(h) = V_w,flown − V_w,told, per horizontal
//! axis, is modelled as the sum of two independent zero-mean Matérn-3/2 processes in altitude
//! (correlation ρ(x) = (1 + x/L) e^(−x/L)):
//! - a **short** part (length L₁ = [`SHORT_LENGTH_M`]): the raw profile's small scales that the
//!   smoothing removed;
//! - a **persistent** part (length L₂, fraction a of the variance): the change of the wind
//!   over the 2 h, which stays with the vehicle for kilometres.
//!
//! The mix depends on altitude, so the model has two bands, split at [`BAND_SPLIT_ALT_M`]
//! (6 km). In each band (L₂, a) and L₁ are the least-squares fit of
//! ρ(x) = (1 − a) ρ₁(x) + a ρ₂(x) to the regression slope β(x) = E[d(h₀+x) d(h₀)]/E[d(h₀)²]
//! of the 114 pairs of `fixtures/winds/ksc-february-114.ron` (east and north pooled, 100 m
//! grid, x = 0 … 4 km; grid a ∈ {0, 0.02, …}, L₁ ∈ {100, 120, …} m, L₂ ∈ {500, 600, …} m;
//! recomputed by the test `constants_are_the_fit_to_the_ksc_february_library`):
//!
//! | band (h₀) | β at 0 / 0.3 / 0.5 / 1 / 2 / 3 / 4 km | a | L₁ | L₂ | rms of d |
//! |---|---|---|---|---|---|
//! | 0–6 km ([`LOW_BAND`]) | 1.00 / 0.81 / 0.68 / 0.45 / 0.41 / 0.21 / −0.03 | 0.60 | 180 m | 1,300 m | 3.00 m/s |
//! | 6–20 km ([`HIGH_BAND`]) | 1.00 / 0.66 / 0.43 / 0.10 / 0.27 / 0.19 / −0.11 | 0.22 | 180 m | 1,900 m | 3.71 m/s |
//!
//! (Sum of squared errors over the 41 lags 0.22 and 0.54; one band over 0.5–12 km gives
//! a = 0.32, L₂ = 1,700 m, flown and not kept, guidance module doc "Winds".) The library is
//! synthetic (`fixtures/winds/PROVENANCE.md`): the fit describes its generator (a 2-h change
//! with a 2.5 km correlation length; small-scale turbulence from 8 km up), and a user with
//! measured pairs refits the constants from them with the same test's procedure.
//!
//! # Filter
//! Each Matérn-3/2 part is a two-state Markov process in altitude (value f, slope f'), with the
//! exact transition over Δh
//! ```text
//! Φ(Δh) = e^(−Δh/L) [[1 + Δh/L, Δh], [−Δh/L², 1 − Δh/L]]      P∞ = diag(σ², σ²/L²)
//! Q(Δh) = P∞ − Φ P∞ Φᵀ
//! ```
//! so the four states (f₁, f₁', f₂, f₂') of each axis are estimated by a linear Kalman filter
//! whose observation is the sensed difference at the vehicle, y = f₁ + f₂ + n, with a small
//! noise n ([`OBSERVATION_NOISE_M_S`], the library's 0.01 m/s rounding and the filter's
//! conditioning; the air data are perfect, as the navigation is). The filter starts from the
//! prior (zero mean, stationary covariance) at the first observation's altitude and predicts
//! over altitude only when the vehicle has climbed (Δh > 0), with the band of the step's
//! start (the prior: the band of the first observation). The three plumbline axes share one
//! covariance (same model, same observation altitudes) and have their own means.
//!
//! # Prediction (the planned wind)
//! Above the last observation h₀, the conditional mean of each part is the first row of Φ:
//! ```text
//! d̂(h₀ + x) = Σₖ e^(−x/Lₖ) [(1 + x/Lₖ) fₖ + x fₖ']        x ≥ 0
//! ```
//! (C¹, its altitude derivative is the second row). Below h₀, where the vehicle has already
//! flown, d̂ continues linearly with the slope at h₀ down to x = −L₁ and is held below (C¹ at h₀,
//! where the plan starts). The lengths are those of h₀'s band for the whole prediction.
//! [`EstimatedWind`] adds d̂ (a plumbline-frame vector, horizontal at the vehicle; over the few
//! km where d̂ matters the local horizontal turns by well under 0.1°) to the told profile.
//!
//! # Why two parts (measured; `ascent-sim` guidance module doc, "Winds")
//! One fade of the point difference (b ρ(h − h₀)) cannot serve both scales: with a short
//! length the persistent error is forgotten within ≈ 1 km, with a long one the small-scale
//! content of one sample is extrapolated over kilometres; the filter separates the two from
//! the history of samples.

use std::sync::Arc;

use ascent_endo::{WindField, WindSample};
use nalgebra::{Matrix4, Matrix4x3, Vector3, Vector4};

/// Altitude separating the two bands of the difference model, m (module doc).
pub const BAND_SPLIT_ALT_M: f64 = 6000.0;
/// Correlation length L₁ of the short part (both bands), m.
pub const SHORT_LENGTH_M: f64 = 180.0;
/// Below [`BAND_SPLIT_ALT_M`]: (L₂ m, a, rms m/s) of the persistent part (module doc).
pub const LOW_BAND: (f64, f64, f64) = (1300.0, 0.60, 3.00);
/// Above [`BAND_SPLIT_ALT_M`]: (L₂ m, a, rms m/s) of the persistent part (module doc).
pub const HIGH_BAND: (f64, f64, f64) = (1900.0, 0.22, 3.71);
/// Standard deviation of the observation noise, m/s (module doc).
pub const OBSERVATION_NOISE_M_S: f64 = 0.1;

/// The statistical model of the sensed − told difference (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DifferenceModel {
    /// (L, σ²) of the short and the persistent part, m and m²/s².
    pub parts: [(f64, f64); 2],
    /// Observation noise variance, m²/s².
    pub noise_variance: f64,
}

impl DifferenceModel {
    /// One band's model from (L₂, a, rms) and the short length (module doc).
    pub fn band(short_length_m: f64, (long_length_m, a, rms_m_s): (f64, f64, f64)) -> Self {
        let var = rms_m_s * rms_m_s;
        Self {
            parts: [(short_length_m, (1.0 - a) * var), (long_length_m, a * var)],
            noise_variance: OBSERVATION_NOISE_M_S * OBSERVATION_NOISE_M_S,
        }
    }

    /// Transition Φ(Δh) and process noise Q(Δh) of the four states (module doc).
    fn transition(&self, dh_m: f64) -> (Matrix4<f64>, Matrix4<f64>) {
        let mut phi = Matrix4::zeros();
        for (k, &(l, _)) in self.parts.iter().enumerate() {
            let i = 2 * k;
            let x = dh_m / l;
            let e = (-x).exp();
            phi[(i, i)] = e * (1.0 + x);
            phi[(i, i + 1)] = e * dh_m;
            phi[(i + 1, i)] = -e * x / l;
            phi[(i + 1, i + 1)] = e * (1.0 - x);
        }
        let p_inf = self.prior();
        let q = p_inf - phi * p_inf * phi.transpose();
        (phi, q)
    }

    /// The stationary (prior) covariance P∞ = diag(σ₁², σ₁²/L₁², σ₂², σ₂²/L₂²).
    fn prior(&self) -> Matrix4<f64> {
        let [(l1, v1), (l2, v2)] = self.parts;
        Matrix4::from_diagonal(&Vector4::new(v1, v1 / (l1 * l1), v2, v2 / (l2 * l2)))
    }
}

/// The difference model in two altitude bands (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandedDifferenceModel {
    /// Altitude where the upper band begins, m.
    pub split_alt_m: f64,
    /// The model below `split_alt_m`.
    pub below: DifferenceModel,
    /// The model from `split_alt_m` up.
    pub above: DifferenceModel,
}

impl BandedDifferenceModel {
    /// The model fitted to the KSC February library (module doc).
    pub fn ksc_february() -> Self {
        Self {
            split_alt_m: BAND_SPLIT_ALT_M,
            below: DifferenceModel::band(SHORT_LENGTH_M, LOW_BAND),
            above: DifferenceModel::band(SHORT_LENGTH_M, HIGH_BAND),
        }
    }

    /// The band's model at altitude `alt_m`.
    pub fn at(&self, alt_m: f64) -> &DifferenceModel {
        if alt_m < self.split_alt_m { &self.below } else { &self.above }
    }
}

/// Kalman filter of the sensed − told wind difference over altitude (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct WindEstimator {
    model: BandedDifferenceModel,
    /// States (f₁, f₁', f₂, f₂') × plumbline axes, m/s and 1/s.
    mean: Matrix4x3<f64>,
    covariance: Matrix4<f64>,
    /// Altitude of the last observation, m.
    alt_m: Option<f64>,
}

impl WindEstimator {
    /// A filter at its prior (no observation yet).
    pub fn new(model: BandedDifferenceModel) -> Self {
        Self { model, mean: Matrix4x3::zeros(), covariance: Matrix4::zeros(), alt_m: None }
    }

    /// Takes the difference sensed at altitude `alt_m` (plumbline frame, m/s). Non-finite
    /// inputs are ignored.
    pub fn observe(&mut self, alt_m: f64, difference_p_m_s: &Vector3<f64>) {
        if !(alt_m.is_finite() && difference_p_m_s.iter().all(|v| v.is_finite())) {
            return;
        }
        match self.alt_m {
            None => {
                self.covariance = self.model.at(alt_m).prior();
                self.alt_m = Some(alt_m);
            }
            Some(h) if alt_m > h => {
                // The band where the step starts (module doc).
                let (phi, q) = self.model.at(h).transition(alt_m - h);
                self.mean = phi * self.mean;
                self.covariance = phi * self.covariance * phi.transpose() + q;
                self.alt_m = Some(alt_m);
            }
            Some(_) => {}
        }
        let h = Vector4::new(1.0, 0.0, 1.0, 0.0);
        let ph = self.covariance * h;
        let s = h.dot(&ph) + self.model.at(alt_m).noise_variance;
        let gain = ph / s;
        let predicted = h.transpose() * self.mean;
        let innovation = difference_p_m_s.transpose() - predicted;
        self.mean += gain * innovation;
        self.covariance -= gain * ph.transpose();
        self.covariance = (self.covariance + self.covariance.transpose()) * 0.5;
    }

    /// The estimated difference at the last observation altitude, m/s (zero before any).
    pub fn difference_p_m_s(&self) -> Vector3<f64> {
        (self.mean.row(0) + self.mean.row(2)).transpose()
    }

    /// The told wind `told` plus this estimate's prediction ([`EstimatedWind`]); `told` itself
    /// before the first observation.
    pub fn corrected(&self, told: Arc<dyn WindField>, surface_radius_m: f64) -> Arc<dyn WindField> {
        let Some(alt0_m) = self.alt_m else { return told };
        let part = |k: usize| Part {
            length_m: self.model.at(alt0_m).parts[k].0,
            value_p_m_s: self.mean.row(2 * k).transpose(),
            slope_p_1_s: self.mean.row(2 * k + 1).transpose(),
        };
        Arc::new(EstimatedWind { told, alt0_m, surface_radius_m, parts: [part(0), part(1)] })
    }
}

/// One part's state at the last observation altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Part {
    length_m: f64,
    value_p_m_s: Vector3<f64>,
    slope_p_1_s: Vector3<f64>,
}

impl Part {
    /// (prediction, its altitude derivative) `x_m` above the observation (module doc).
    fn predict(&self, x_m: f64, below_limit_m: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (f, df) = (self.value_p_m_s, self.slope_p_1_s);
        if x_m < 0.0 {
            let x = x_m.max(-below_limit_m);
            let slope = if x_m < -below_limit_m { Vector3::zeros() } else { df };
            return (f + df * x, slope);
        }
        let l = self.length_m;
        let u = x_m / l;
        let e = (-u).exp();
        (f * (e * (1.0 + u)) + df * (e * x_m), f * (-e * x_m / (l * l)) + df * (e * (1.0 - u)))
    }
}

/// The told wind plus the [`WindEstimator`]'s predicted difference (module doc).
#[derive(Clone)]
pub struct EstimatedWind {
    told: Arc<dyn WindField>,
    alt0_m: f64,
    surface_radius_m: f64,
    parts: [Part; 2],
}

impl std::fmt::Debug for EstimatedWind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EstimatedWind")
            .field("alt0_m", &self.alt0_m)
            .field("parts", &self.parts)
            .finish_non_exhaustive()
    }
}

impl WindField for EstimatedWind {
    fn wind(&self, r_m: &Vector3<f64>) -> WindSample {
        let base = self.told.wind(r_m);
        let r = r_m.norm();
        if r == 0.0 || !r.is_finite() {
            return base;
        }
        let x = r - self.surface_radius_m - self.alt0_m;
        let below = self.parts[0].length_m;
        let (mut v, mut dv) = (Vector3::zeros(), Vector3::zeros());
        for p in &self.parts {
            let (a, b) = p.predict(x, below);
            v += a;
            dv += b;
        }
        let up = r_m / r;
        WindSample {
            velocity_m_s: base.velocity_m_s + v,
            gradient_1_s: base.gradient_1_s + dv * up.transpose(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_endo::Calm;

    /// The transition reproduces the Matérn-3/2 correlation and keeps the stationary covariance.
    #[test]
    fn transition_is_the_matern_process() {
        let m = BandedDifferenceModel::ksc_february().below;
        let p = m.prior();
        for dh in [10.0, 180.0, 1000.0] {
            let (phi, q) = m.transition(dh);
            // Stationary: Φ P∞ Φᵀ + Q = P∞.
            assert!((phi * p * phi.transpose() + q - p).norm() < 1e-12 * p.norm());
            // Covariance of f(h + Δh) with f(h) = σ² (1 + Δh/L) e^(−Δh/L).
            let (l, var) = m.parts[1];
            let c = (phi * p)[(2, 2)];
            let x = dh / l;
            assert!((c - var * (1.0 + x) * (-x).exp()).abs() < 1e-12 * var, "dh {dh}");
            // Q is a covariance.
            assert!(q.symmetric_eigenvalues().iter().all(|&e| e > -1e-12 * p.norm()));
        }
    }

    /// One observation from the prior: each part takes its share of the variance; the
    /// prediction fades with both lengths and its gradient is the field's derivative.
    #[test]
    fn one_observation_splits_by_variance_and_the_prediction_is_c1() {
        let banded = BandedDifferenceModel::ksc_february();
        let m = banded.below;
        let mut f = WindEstimator::new(banded);
        let y = Vector3::new(0.0, 3.0, -4.0);
        f.observe(1000.0, &y);
        let total = m.parts[0].1 + m.parts[1].1 + m.noise_variance;
        let long = f.mean.row(2).transpose();
        assert!((long - y * (m.parts[1].1 / total)).norm() < 1e-12);
        assert!(f.mean.row(1).norm() < 1e-15 && f.mean.row(3).norm() < 1e-15);
        let re = 6.37e6;
        let w = f.corrected(Arc::new(Calm), re);
        let at = |h: f64| w.wind(&Vector3::new(re + h, 0.0, 0.0)).velocity_m_s;
        assert!((at(1000.0) - f.difference_p_m_s()).norm() < 1e-12);
        let x = 1700.0;
        let (l1, l2) = (m.parts[0].0, m.parts[1].0);
        let rho = |x: f64, l: f64| (1.0 + x / l) * (-x / l).exp();
        let expect = f.mean.row(0).transpose() * rho(x, l1) + long * rho(x, l2);
        assert!((at(1000.0 + x) - expect).norm() < 1e-12);
        for h in [800.0, 999.0, 1000.0, 1001.0, 1500.0, 4000.0] {
            let r = Vector3::new(re + h, 20.0, 30.0);
            let g = w.wind(&r).gradient_1_s;
            for k in 0..3 {
                let mut dr = Vector3::zeros();
                dr[k] = 0.01;
                let fd = (w.wind(&(r + dr)).velocity_m_s - w.wind(&(r - dr)).velocity_m_s) / 0.02;
                // 1e-6: central differences across h₀, where the field is C¹ but not C².
                assert!((fd - g.column(k)).norm() < 1e-6, "h {h} k {k}: {fd} vs {}", g.column(k));
            }
        }
    }

    /// The filter is Gaussian-process regression with the model's covariance (its parts are
    /// Markov): after 101 observations of a varying difference between 0 and 5 km, the four
    /// filtered states equal the batch posterior means k(h₀, h)ᵀ K⁻¹ y of each part and its
    /// slope, computed directly from the Matérn-3/2 covariances.
    #[test]
    fn filter_equals_the_batch_gaussian_process_posterior() {
        let banded = BandedDifferenceModel::ksc_february();
        let m = banded.below;
        let mut f = WindEstimator::new(banded);
        let alts: Vec<f64> = (0..=100).map(|i| 50.0 * i as f64).collect();
        let ys: Vec<f64> = alts.iter().map(|h| 5.0 * (h / 800.0).sin() + 2.0).collect();
        for (h, y) in alts.iter().zip(&ys) {
            f.observe(*h, &Vector3::new(0.0, *y, 0.0));
        }
        let kern = |x: f64, (l, var): (f64, f64)| var * (1.0 + x.abs() / l) * (-x.abs() / l).exp();
        let n = alts.len();
        let k = nalgebra::DMatrix::from_fn(n, n, |i, j| {
            let x = alts[i] - alts[j];
            kern(x, m.parts[0]) + kern(x, m.parts[1]) + if i == j { m.noise_variance } else { 0.0 }
        });
        let alpha = k.lu().solve(&nalgebra::DVector::from_column_slice(&ys)).unwrap();
        let h0 = *alts.last().unwrap();
        for (p, &(l, var)) in m.parts.iter().enumerate() {
            let (mut v, mut dv) = (0.0, 0.0);
            for j in 0..n {
                let x = h0 - alts[j];
                v += kern(x, (l, var)) * alpha[j];
                dv += -var * x / (l * l) * (-x / l).exp() * alpha[j];
            }
            let (fv, fdv) = (f.mean[(2 * p, 1)], f.mean[(2 * p + 1, 1)]);
            assert!((fv - v).abs() < 1e-9 * (1.0 + v.abs()), "part {p}: {fv} vs {v}");
            assert!((fdv - dv).abs() < 1e-9 * (1.0 + dv.abs()), "part {p}: {fdv} vs {dv}");
        }
        let y = Vector3::new(0.0, 5.0, 0.0);
        // Non-finite input is ignored; a lower altitude updates without predicting back.
        let before = f.clone();
        f.observe(f64::NAN, &y);
        assert_eq!(f, before);
        f.observe(100.0, &y);
        assert_eq!(f.alt_m, Some(5000.0));
    }
}

/// The fit of the model's constants to the wind library (module doc), recomputed.
#[cfg(test)]
mod fit {
    use super::*;

    /// β(x) of one altitude band (module doc) on the library's 100 m grid, x = 0 … 4 km, and
    /// the rms of the difference over the band; h₀ from `lo_m` to below `hi_m`.
    fn regression(diffs: &[Vec<f64>], lo_m: f64, hi_m: f64) -> (Vec<f64>, f64) {
        let (lo, hi) = ((lo_m / 100.0) as usize, (hi_m / 100.0) as usize);
        let beta = (0..=40)
            .map(|x| {
                let (mut num, mut den) = (0.0, 0.0);
                for d in diffs {
                    for i in lo..hi {
                        num += d[i + x] * d[i];
                        den += d[i] * d[i];
                    }
                }
                num / den
            })
            .collect();
        let (mut s, mut n) = (0.0, 0.0);
        for d in diffs {
            for v in &d[lo..hi] {
                s += v * v;
                n += 1.0;
            }
        }
        (beta, (s / n).sqrt())
    }

    /// Least squares of (1 − a) ρ(x; L₁) + a ρ(x; L₂) to β on the grid a ∈ {0, 0.02, …, 1},
    /// L₁ ∈ {100, 120, …, 800} m, L₂ ∈ {500, 600, …, 5000} m: (a, L₁, L₂).
    fn fit(beta: &[f64]) -> (f64, f64, f64) {
        let rho = |x: f64, l: f64| (1.0 + x / l) * (-x / l).exp();
        let mut best = (f64::INFINITY, 0.0, 0.0, 0.0);
        for ia in 0..=50 {
            let a = 0.02 * ia as f64;
            for l1 in (100..=800).step_by(20) {
                for l2 in (500..=5000).step_by(100) {
                    let (l1, l2) = (l1 as f64, l2 as f64);
                    let sse: f64 = beta
                        .iter()
                        .enumerate()
                        .map(|(x, b)| {
                            let x = 100.0 * x as f64;
                            ((1.0 - a) * rho(x, l1) + a * rho(x, l2) - b).powi(2)
                        })
                        .sum();
                    if sse < best.0 {
                        best = (sse, a, l1, l2);
                    }
                }
            }
        }
        (best.1, best.2, best.3)
    }

    /// The constants of both bands are the least-squares fit to the committed library
    /// (east and north differences of the 114 pairs pooled; bands [0, 6) and [6, 20) km).
    #[test]
    fn constants_are_the_fit_to_the_ksc_february_library() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/winds/ksc-february-114.ron");
        let pairs = crate::wind_library::load_library(&path).unwrap();
        let mut diffs = Vec::new();
        for p in &pairs {
            let grid: Vec<f64> = (0..=300).map(|i| 100.0 * i as f64).collect();
            let (g, a): (Vec<_>, Vec<_>) =
                grid.iter().map(|&h| (p.guidance.at_alt(h), p.actual.at_alt(h))).unzip();
            diffs.push(a.iter().zip(&g).map(|(a, g)| a.east_m_s - g.east_m_s).collect());
            diffs.push(a.iter().zip(&g).map(|(a, g)| a.north_m_s - g.north_m_s).collect());
        }
        assert_eq!(diffs.len(), 228);
        for ((lo, hi), (l2, a, rms)) in
            [((0.0, BAND_SPLIT_ALT_M), LOW_BAND), ((BAND_SPLIT_ALT_M, 20_000.0), HIGH_BAND)]
        {
            let (beta, r) = regression(&diffs, lo, hi);
            let (fa, fl1, fl2) = fit(&beta);
            assert!(
                (fa - a).abs() < 1e-9 && fl1 == SHORT_LENGTH_M && fl2 == l2,
                "{lo}: {fa} {fl1} {fl2}"
            );
            assert!((r - rms).abs() < 0.005, "{lo}: rms {r}");
        }
    }
}
