//! [`KscFebruaryGenerator`]: seeded synthetic (smoothed, 2-h-later raw) wind pairs with the
//! KSC-February statistics of the data note (`environment-and-vehicles.md` §5.2–5.4), standing
//! in for the 114 measured MSFC pairs of report §12, which are not public.
//!
//! # Model (data note §5.4, per horizontal component c ∈ {u = east, v = north})
//! ```text
//! grid      z_i = i·Δz, 0 ≤ z_i ≤ z_top, plus one blend node z_b > z_top
//! t0 raw    W0(z)  = W̄(z) + σ_LS(z)·J(z)·ξ(z) + s(z)·η(z)
//! smoothed  Ws(z)  = MG_lowpass[W0](z)                            → WindPair::guidance
//! 2 h raw   W2(z)  = W̄(z) + a(z)·σ_LS(z)·J(z)·ξ(z) + ΔW_LF(z)
//!                    + s(z)·η'(z) + gust(z)                        → WindPair::actual
//! both      W(z_b) = W̄(z_top), constant above z_b ("above 30 km use the mean")
//! ```
//! * `W̄`, `σ`: §5.2 table, linear between levels. `σ_LS = √(σ² − s²)` so that the raw profiles
//!   have the table's total σ (large scale plus small scale).
//! * `ξ`: unit Gaussian process, `ρ(Δz) = exp(−(Δz/L)²)`; `ξ_v = r ξ_u + √(1−r²) ξ'` (u–v
//!   correlation r).
//! * `J(z) = exp(b(z)·σ_J·g − b(z)²σ_J²)`, one `g ~ N(0,1)` per pair, `b` = 1 in the jet band and
//!   a raised-cosine taper to 0 outside: the §5.2 lognormal jet-amplitude factor, normalised so
//!   that `E[J²] = 1` (the per-level σ stays the table's, only the tail grows).
//! * `η`: unit process with spectrum `∝ k^−2.4` between the min and max wavelengths (§5.4 step 3);
//!   `s(z)`: small-scale rms table. `η' = c η + √(1−c²) η_new`, `c = 1 − decorrelation`.
//! * `ΔW_LF`: 2-D vector with lognormal magnitude at every level (Merceret 1997, §5.3): a unit
//!   2-D Gaussian process `(g_u, g_v)` with `ρ = exp(−(Δz/L_LF)²)` keeps its direction, and its
//!   Rayleigh magnitude `R` is mapped by quantiles to `m·exp(σ_ln Φ⁻¹(1 − e^{−R²/2}))`.
//! * `a(z) = √(1 − Var(ΔW_LF,c)/σ_LS²)` keeps W2 on the same climatology as W0 (a stationary,
//!   AR(1)-like change); `Var(ΔW_LF,c) = m² e^{2σ_ln²}/2`. At jet level `a ≈ 0.99`.
//! * gust: with probability p per pair, one 1−cos gust of amplitude A, half-wavelength H,
//!   random horizontal direction, its peak on a grid node (so a 100 m grid always shows it).
//!
//! Every ingredient draws from its own PCG stream seeded from (pair seed, ingredient tag), and the
//! pair seed comes from (master seed, index) ([`KscFebruaryGenerator::pair_seed`]), so a library
//! never depends on generation order or threads.

use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};

use super::filter::MartinGraham;
use super::normal_quantile::normal_score_of_rayleigh;
use super::random_field::{Spectrum, mix64, stream};
use super::{WindPair, WindProfile};
use crate::ModelError;

#[cfg(test)]
mod tests;

/// One level of the climatology table (data note §5.2): mean and inter-profile σ of each
/// component, u toward east, v toward north.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClimatologyLevel {
    /// Altitude (m).
    pub alt_m: f64,
    /// Mean eastward component (m/s).
    pub u_mean_m_s: f64,
    /// Mean northward component (m/s).
    pub v_mean_m_s: f64,
    /// Standard deviation of the eastward component (m/s), total (large plus small scale).
    pub sigma_u_m_s: f64,
    /// Standard deviation of the northward component (m/s), total.
    pub sigma_v_m_s: f64,
}

/// One level of the small-scale rms table (m/s), linear in altitude between levels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RmsLevel {
    /// Altitude (m).
    pub alt_m: f64,
    /// Rms of each small-scale component (m/s).
    pub rms_m_s: f64,
}

/// Parameters of [`KscFebruaryGenerator`]. Defaults: [`KscFebruaryParams::from_note`].
///
/// Valid ranges are listed on each field and enforced by [`KscFebruaryParams::validate`].
#[derive(Debug, Clone, PartialEq)]
pub struct KscFebruaryParams {
    /// Grid spacing Δz (m). Range: `10 ≤ Δz ≤ 500, z_top/Δz an integer ≥ 10`.
    pub dz_m: f64,
    /// Top of the random profile z_top (m). Range: `0 < z_top ≤ 100 000`.
    pub top_alt_m: f64,
    /// Blend node z_b where both profiles equal the mean at z_top; constant above (m).
    /// Range: `z_b > z_top`.
    pub mean_blend_alt_m: f64,
    /// Mean and σ table (§5.2). Range: `≥ 2 levels, strictly increasing, first ≤ 0, last ≥ z_top, σ > 0`.
    pub climatology: Vec<ClimatologyLevel>,
    /// Vertical correlation length L of the large-scale process (m). Range: `Δz ≤ L ≤ 20 000`.
    pub large_scale_corr_length_m: f64,
    /// Correlation r of the u and v large-scale processes. Range: `−1 < r < 1`.
    pub uv_correlation: f64,
    /// σ_J of the lognormal jet-amplitude factor. Range: `0 ≤ σ_J ≤ 1`.
    pub jet_sigma_ln: f64,
    /// Bottom of the jet band where the factor applies fully (m). Range: `0 ≤ bottom < top`.
    pub jet_bottom_alt_m: f64,
    /// Top of the jet band (m).
    pub jet_top_alt_m: f64,
    /// Width of the raised-cosine taper on each side of the jet band (m). Range: `≥ 0`.
    pub jet_taper_m: f64,
    /// Exponent p of the small-scale spectrum S(k) ∝ k^−p. Range: `1 < p < 5`.
    pub small_scale_spectral_slope: f64,
    /// Shortest small-scale wavelength (m). Range: `≥ 2Δz (the grid's Nyquist wavelength)`.
    pub small_scale_min_wavelength_m: f64,
    /// Longest small-scale wavelength (m). Range: `> min wavelength`.
    pub small_scale_max_wavelength_m: f64,
    /// Small-scale rms s(z) per component. Range: `≥ 1 level, strictly increasing, rms ≥ 0, s < σ at every level`.
    pub small_scale_rms: Vec<RmsLevel>,
    /// Smoothing: wavelengths at or above this pass unchanged (m). Range: `> stop wavelength`.
    pub smoothing_pass_wavelength_m: f64,
    /// Smoothing: wavelengths at or below this are removed (m). Range: `> 2Δz`.
    pub smoothing_stop_wavelength_m: f64,
    /// Median m of the 2-h low-frequency change magnitude (m/s). Range: `≥ 0`.
    pub change_median_m_s: f64,
    /// σ_ln of the 2-h low-frequency change magnitude. Range: `0 ≤ σ_ln ≤ 1.5`.
    pub change_sigma_ln: f64,
    /// Vertical correlation length of the low-frequency change (m). Range: `Δz ≤ L_LF ≤ 20 000`.
    pub change_corr_length_m: f64,
    /// Fraction by which the 2-h small-scale realisation is decorrelated from the first.
    /// Range: `0 ≤ d ≤ 1`.
    pub small_scale_decorrelation: f64,
    /// Probability that the actual profile carries one discrete gust. Range: `0 ≤ p ≤ 1`.
    pub gust_probability: f64,
    /// Gust amplitude (m/s). Range: `≥ 0`.
    pub gust_amplitude_m_s: f64,
    /// Shortest gust half-wavelength H (m). Range: `> 0`.
    pub gust_half_wavelength_min_m: f64,
    /// Longest gust half-wavelength (m). Range: `≥ min`.
    pub gust_half_wavelength_max_m: f64,
    /// Lowest gust peak altitude (m). Range: `0 ≤ min ≤ max ≤ z_top`.
    pub gust_min_alt_m: f64,
    /// Highest gust peak altitude (m).
    pub gust_max_alt_m: f64,
}

/// The §5.2 table of the data note ([E]/[U]: representative targets, Florida under the winter
/// subtropical jet): (z km, u_mean, v_mean, σ_u, σ_v) in m/s.
const NOTE_TABLE_5_2: [(f64, f64, f64, f64, f64); 16] = [
    (0.0, 2.0, 0.0, 4.0, 4.0),
    (1.0, 6.0, 1.0, 6.0, 6.0),
    (2.0, 8.0, 1.0, 7.0, 7.0),
    (4.0, 12.0, 1.0, 8.0, 8.0),
    (6.0, 18.0, 1.0, 10.0, 9.0),
    (8.0, 24.0, 1.0, 12.0, 10.0),
    (10.0, 30.0, 1.0, 14.0, 11.0),
    (11.0, 33.0, 1.0, 15.0, 12.0),
    (12.0, 35.0, 1.0, 15.0, 12.0),
    (13.0, 34.0, 1.0, 15.0, 11.0),
    (14.0, 31.0, 1.0, 14.0, 10.0),
    (16.0, 22.0, 0.0, 11.0, 8.0),
    (18.0, 13.0, 0.0, 8.0, 6.0),
    (20.0, 7.0, 0.0, 6.0, 5.0),
    (25.0, 2.0, 0.0, 5.0, 4.0),
    (30.0, 5.0, 0.0, 6.0, 4.0),
];

impl KscFebruaryParams {
    /// The data note's recipe (`environment-and-vehicles.md` §5.2–5.4); every value is \[E\]
    /// (engineering estimate) or \[U\] there, chosen inside the note's stated range.
    pub fn from_note() -> Self {
        Self {
            // §5.4 step 1: Δz = 50–100 m; 100 m keeps the 114-pair library ≈ 1 MB.
            dz_m: 100.0,
            // §5.4: 0–30 km, "above 30 km use the mean".
            top_alt_m: 30_000.0,
            mean_blend_alt_m: 32_000.0,
            // §5.2 table.
            climatology: NOTE_TABLE_5_2
                .iter()
                .map(|&(z_km, u, v, su, sv)| ClimatologyLevel {
                    alt_m: z_km * 1000.0,
                    u_mean_m_s: u,
                    v_mean_m_s: v,
                    sigma_u_m_s: su,
                    sigma_v_m_s: sv,
                })
                .collect(),
            // §5.4 step 2: L ~ 3–4 km (3 km: the low end, see the 1-km difference check below),
            // r ~ 0.1–0.2.
            large_scale_corr_length_m: 3000.0,
            uv_correlation: 0.15,
            // §5.2: lognormal factor with σ_ln ~ 0.25 on the 8–16 km perturbation.
            jet_sigma_ln: 0.25,
            jet_bottom_alt_m: 8000.0,
            jet_top_alt_m: 16_000.0,
            jet_taper_m: 2000.0,
            // §5.4 step 3: S ∝ k^−2.4 for 100 m < λ < ~3 km (200 m = Nyquist of the 100 m grid);
            // rms ~1.5 m/s below 8 km and ~2.5 m/s at 10–14 km (linear between; back to 1.5 m/s
            // at 16 km and above: [E] here, the note gives no stratospheric value).
            small_scale_spectral_slope: 2.4,
            small_scale_min_wavelength_m: 200.0,
            small_scale_max_wavelength_m: 3000.0,
            small_scale_rms: vec![
                RmsLevel { alt_m: 8000.0, rms_m_s: 1.5 },
                RmsLevel { alt_m: 10_000.0, rms_m_s: 3.5 },
                RmsLevel { alt_m: 14_000.0, rms_m_s: 3.5 },
                RmsLevel { alt_m: 16_000.0, rms_m_s: 1.5 },
            ],
            // §5.4 step 4: Martin–Graham, cutoff λ_c ~ 1.5–3 km: pass ≥ 3 km, stop ≤ 1.5 km
            // (half amplitude at 2 km).
            smoothing_pass_wavelength_m: 3000.0,
            smoothing_stop_wavelength_m: 1500.0,
            // §5.3: raw 2-h change median ~3.5 m/s, σ_ln ~0.55–0.6; LF share 60–70 %: the upper
            // ends (0.7 × 3.5 m/s, 0.6), calibrated to the §5.4 step-6 raw-minus-smoothed check.
            change_median_m_s: 2.45,
            change_sigma_ln: 0.6,
            // §5.4 step 5: L ~ 2–3 km; new small scales 70–90 % decorrelated.
            change_corr_length_m: 2500.0,
            small_scale_decorrelation: 0.8,
            // §5.4 step 5 / §5.2: 9 m/s 1−cos gust, half-wavelength 30–150 m, ~5–10 % of profiles.
            gust_probability: 0.075,
            gust_amplitude_m_s: 9.0,
            gust_half_wavelength_min_m: 30.0,
            gust_half_wavelength_max_m: 150.0,
            // [E]: gusts anywhere between 1 and 20 km (the note does not say).
            gust_min_alt_m: 1000.0,
            gust_max_alt_m: 20_000.0,
        }
    }

    /// Checks every range stated on the fields.
    pub fn validate(&self) -> Result<(), ModelError> {
        let finite = [
            ("wind generator dz (m)", self.dz_m),
            ("wind generator top altitude (m)", self.top_alt_m),
            ("wind generator mean-blend altitude (m)", self.mean_blend_alt_m),
            ("wind generator large-scale correlation length (m)", self.large_scale_corr_length_m),
            ("wind generator u-v correlation", self.uv_correlation),
            ("wind generator jet sigma_ln", self.jet_sigma_ln),
            ("wind generator jet bottom altitude (m)", self.jet_bottom_alt_m),
            ("wind generator jet top altitude (m)", self.jet_top_alt_m),
            ("wind generator jet taper (m)", self.jet_taper_m),
            ("wind generator small-scale spectral slope", self.small_scale_spectral_slope),
            ("wind generator small-scale min wavelength (m)", self.small_scale_min_wavelength_m),
            ("wind generator small-scale max wavelength (m)", self.small_scale_max_wavelength_m),
            ("wind generator smoothing pass wavelength (m)", self.smoothing_pass_wavelength_m),
            ("wind generator smoothing stop wavelength (m)", self.smoothing_stop_wavelength_m),
            ("wind generator change median (m/s)", self.change_median_m_s),
            ("wind generator change sigma_ln", self.change_sigma_ln),
            ("wind generator change correlation length (m)", self.change_corr_length_m),
            ("wind generator small-scale decorrelation", self.small_scale_decorrelation),
            ("wind generator gust probability", self.gust_probability),
            ("wind generator gust amplitude (m/s)", self.gust_amplitude_m_s),
            ("wind generator gust min half-wavelength (m)", self.gust_half_wavelength_min_m),
            ("wind generator gust max half-wavelength (m)", self.gust_half_wavelength_max_m),
            ("wind generator gust min altitude (m)", self.gust_min_alt_m),
            ("wind generator gust max altitude (m)", self.gust_max_alt_m),
        ];
        for (quantity, value) in finite {
            if !value.is_finite() {
                return Err(ModelError::NotFinite { quantity, value });
            }
        }
        let range = |quantity, value: f64, ok: bool, allowed| {
            if ok { Ok(()) } else { Err(ModelError::OutOfRange { quantity, value, allowed }) }
        };
        let dz = self.dz_m;
        range("wind generator dz (m)", dz, (10.0..=500.0).contains(&dz), "10 <= dz <= 500")?;
        let top = self.top_alt_m;
        range(
            "wind generator top altitude (m)",
            top,
            top > 0.0 && top <= 100_000.0,
            "0 < top <= 100000",
        )?;
        let cells = top / dz;
        range(
            "wind generator top altitude / dz",
            cells,
            (cells - cells.round()).abs() < 1e-9 && cells.round() >= 10.0,
            "an integer >= 10",
        )?;
        range(
            "wind generator mean-blend altitude (m)",
            self.mean_blend_alt_m,
            self.mean_blend_alt_m > top,
            "> top altitude",
        )?;
        self.validate_climatology()?;
        let l = self.large_scale_corr_length_m;
        range(
            "wind generator large-scale correlation length (m)",
            l,
            l >= dz && l <= 20_000.0,
            "dz <= L <= 20000",
        )?;
        let r = self.uv_correlation;
        range("wind generator u-v correlation", r, r > -1.0 && r < 1.0, "-1 < r < 1")?;
        let sj = self.jet_sigma_ln;
        range("wind generator jet sigma_ln", sj, (0.0..=1.0).contains(&sj), "0 <= sigma_ln <= 1")?;
        range(
            "wind generator jet bottom altitude (m)",
            self.jet_bottom_alt_m,
            self.jet_bottom_alt_m >= 0.0 && self.jet_bottom_alt_m < self.jet_top_alt_m,
            "0 <= bottom < jet top altitude",
        )?;
        range("wind generator jet taper (m)", self.jet_taper_m, self.jet_taper_m >= 0.0, ">= 0")?;
        let p = self.small_scale_spectral_slope;
        range("wind generator small-scale spectral slope", p, p > 1.0 && p < 5.0, "1 < p < 5")?;
        let lmin = self.small_scale_min_wavelength_m;
        range(
            "wind generator small-scale min wavelength (m)",
            lmin,
            lmin >= 2.0 * dz * (1.0 - 1e-12),
            ">= 2 dz (Nyquist wavelength of the grid)",
        )?;
        range(
            "wind generator small-scale max wavelength (m)",
            self.small_scale_max_wavelength_m,
            self.small_scale_max_wavelength_m > lmin
                && self.small_scale_max_wavelength_m <= 20_000.0,
            "min wavelength < max <= 20000",
        )?;
        self.validate_small_scale_rms()?;
        let stop = self.smoothing_stop_wavelength_m;
        range("wind generator smoothing stop wavelength (m)", stop, stop > 2.0 * dz, "> 2 dz")?;
        range(
            "wind generator smoothing pass wavelength (m)",
            self.smoothing_pass_wavelength_m,
            self.smoothing_pass_wavelength_m > stop && self.smoothing_pass_wavelength_m <= 50_000.0,
            "stop wavelength < pass <= 50000",
        )?;
        range(
            "wind generator change median (m/s)",
            self.change_median_m_s,
            self.change_median_m_s >= 0.0,
            ">= 0",
        )?;
        range(
            "wind generator change sigma_ln",
            self.change_sigma_ln,
            (0.0..=1.5).contains(&self.change_sigma_ln),
            "0 <= sigma_ln <= 1.5",
        )?;
        let llf = self.change_corr_length_m;
        range(
            "wind generator change correlation length (m)",
            llf,
            llf >= dz && llf <= 20_000.0,
            "dz <= L <= 20000",
        )?;
        let d = self.small_scale_decorrelation;
        range(
            "wind generator small-scale decorrelation",
            d,
            (0.0..=1.0).contains(&d),
            "0 <= d <= 1",
        )?;
        let pg = self.gust_probability;
        range("wind generator gust probability", pg, (0.0..=1.0).contains(&pg), "0 <= p <= 1")?;
        range(
            "wind generator gust amplitude (m/s)",
            self.gust_amplitude_m_s,
            self.gust_amplitude_m_s >= 0.0,
            ">= 0",
        )?;
        range(
            "wind generator gust min half-wavelength (m)",
            self.gust_half_wavelength_min_m,
            self.gust_half_wavelength_min_m > 0.0,
            "> 0",
        )?;
        range(
            "wind generator gust max half-wavelength (m)",
            self.gust_half_wavelength_max_m,
            self.gust_half_wavelength_max_m >= self.gust_half_wavelength_min_m,
            ">= min half-wavelength",
        )?;
        range(
            "wind generator gust min altitude (m)",
            self.gust_min_alt_m,
            self.gust_min_alt_m >= 0.0 && self.gust_min_alt_m <= self.gust_max_alt_m,
            "0 <= min <= max gust altitude",
        )?;
        range(
            "wind generator gust max altitude (m)",
            self.gust_max_alt_m,
            self.gust_max_alt_m <= top,
            "<= top altitude",
        )?;
        // The altitude band must hold at least one grid node.
        if (self.gust_max_alt_m / dz).floor() < (self.gust_min_alt_m / dz).ceil() {
            return Err(ModelError::Inconsistent {
                quantity: "wind generator gust altitude band",
                reason: format!(
                    "[{}, {}] m holds no node of the {} m grid",
                    self.gust_min_alt_m, self.gust_max_alt_m, dz
                ),
            });
        }
        Ok(())
    }

    fn validate_climatology(&self) -> Result<(), ModelError> {
        const Q: &str = "wind generator climatology altitude (m)";
        let levels = &self.climatology;
        if levels.len() < 2 {
            return Err(ModelError::TooFewPoints { quantity: Q, min: 2, got: levels.len() });
        }
        for lv in levels {
            for (quantity, value) in [
                (Q, lv.alt_m),
                ("wind generator climatology u mean (m/s)", lv.u_mean_m_s),
                ("wind generator climatology v mean (m/s)", lv.v_mean_m_s),
                ("wind generator climatology sigma u (m/s)", lv.sigma_u_m_s),
                ("wind generator climatology sigma v (m/s)", lv.sigma_v_m_s),
            ] {
                if !value.is_finite() {
                    return Err(ModelError::NotFinite { quantity, value });
                }
            }
            for (quantity, value) in [
                ("wind generator climatology sigma u (m/s)", lv.sigma_u_m_s),
                ("wind generator climatology sigma v (m/s)", lv.sigma_v_m_s),
            ] {
                if value <= 0.0 {
                    return Err(ModelError::OutOfRange { quantity, value, allowed: "> 0" });
                }
            }
        }
        check_increasing(Q, levels.iter().map(|l| l.alt_m))?;
        if levels[0].alt_m > 0.0 {
            return Err(ModelError::OutOfRange {
                quantity: Q,
                value: levels[0].alt_m,
                allowed: "first level <= 0",
            });
        }
        let last = levels[levels.len() - 1].alt_m;
        if last < self.top_alt_m {
            return Err(ModelError::OutOfRange {
                quantity: Q,
                value: last,
                allowed: "last level >= top altitude",
            });
        }
        Ok(())
    }

    fn validate_small_scale_rms(&self) -> Result<(), ModelError> {
        const Q: &str = "wind generator small-scale rms altitude (m)";
        let levels = &self.small_scale_rms;
        if levels.is_empty() {
            return Err(ModelError::TooFewPoints { quantity: Q, min: 1, got: 0 });
        }
        for lv in levels {
            if !lv.alt_m.is_finite() {
                return Err(ModelError::NotFinite { quantity: Q, value: lv.alt_m });
            }
            if !(lv.rms_m_s.is_finite() && lv.rms_m_s >= 0.0) {
                return Err(ModelError::OutOfRange {
                    quantity: "wind generator small-scale rms (m/s)",
                    value: lv.rms_m_s,
                    allowed: "finite, >= 0",
                });
            }
        }
        check_increasing(Q, levels.iter().map(|l| l.alt_m))
    }
}

fn check_increasing(
    quantity: &'static str,
    xs: impl Iterator<Item = f64>,
) -> Result<(), ModelError> {
    let xs: Vec<f64> = xs.collect();
    match (1..xs.len()).find(|&i| xs[i] <= xs[i - 1]) {
        Some(i) => Err(ModelError::NonMonotoneAxis {
            quantity,
            index: i,
            previous: xs[i - 1],
            value: xs[i],
        }),
        None => Ok(()),
    }
}

/// Piecewise-linear interpolation in a table, clamped at the ends.
fn interp_linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let hi = xs.partition_point(|&v| v <= x);
    let t = (x - xs[hi - 1]) / (xs[hi] - xs[hi - 1]);
    ys[hi - 1] + t * (ys[hi] - ys[hi - 1])
}

/// Stream tags: one independent random stream per ingredient of a pair.
mod tag {
    pub const LARGE_U: u64 = 1;
    pub const LARGE_V: u64 = 2;
    pub const JET: u64 = 3;
    pub const SMALL_U: u64 = 4;
    pub const SMALL_V: u64 = 5;
    pub const SMALL_NEW_U: u64 = 6;
    pub const SMALL_NEW_V: u64 = 7;
    pub const CHANGE_U: u64 = 8;
    pub const CHANGE_V: u64 = 9;
    pub const GUST: u64 = 10;
}

/// Seeded generator of synthetic KSC-February wind pairs (module docs give the model).
#[derive(Debug, Clone)]
pub struct KscFebruaryGenerator {
    params: KscFebruaryParams,
    /// Uniform grid 0..=z_top (m), without the blend node.
    grid_m: Vec<f64>,
    mean_u: Vec<f64>,
    mean_v: Vec<f64>,
    sigma_ls_u: Vec<f64>,
    sigma_ls_v: Vec<f64>,
    /// Persistence factor a(z) of the large-scale perturbation over the 2 h.
    persist_u: Vec<f64>,
    persist_v: Vec<f64>,
    small_rms: Vec<f64>,
    jet_weight: Vec<f64>,
    top_mean_u: f64,
    top_mean_v: f64,
    large: Spectrum,
    small: Spectrum,
    change: Spectrum,
    smoother: MartinGraham,
}

impl KscFebruaryGenerator {
    /// Validates `params` and precomputes the grid, the climatology on it, the spectra and the
    /// smoothing filter.
    pub fn new(params: KscFebruaryParams) -> Result<Self, ModelError> {
        params.validate()?;
        let dz = params.dz_m;
        let n = (params.top_alt_m / dz).round() as usize + 1;
        let grid_m: Vec<f64> = (0..n).map(|i| i as f64 * dz).collect();
        let clim = &params.climatology;
        let cz: Vec<f64> = clim.iter().map(|l| l.alt_m).collect();
        let col = |f: fn(&ClimatologyLevel) -> f64| -> Vec<f64> { clim.iter().map(f).collect() };
        let (cu, cv, csu, csv) = (
            col(|l| l.u_mean_m_s),
            col(|l| l.v_mean_m_s),
            col(|l| l.sigma_u_m_s),
            col(|l| l.sigma_v_m_s),
        );
        let rz: Vec<f64> = params.small_scale_rms.iter().map(|l| l.alt_m).collect();
        let rv: Vec<f64> = params.small_scale_rms.iter().map(|l| l.rms_m_s).collect();
        let at = |ys: &[f64]| -> Vec<f64> {
            grid_m.iter().map(|&z| interp_linear(&cz, ys, z)).collect()
        };
        let (mean_u, mean_v, sigma_u, sigma_v) = (at(&cu), at(&cv), at(&csu), at(&csv));
        let small_rms: Vec<f64> = grid_m.iter().map(|&z| interp_linear(&rz, &rv, z)).collect();

        // Var of one component of the lognormal-magnitude, isotropic change: E|ΔW|²/2.
        let change_var =
            0.5 * params.change_median_m_s.powi(2) * (2.0 * params.change_sigma_ln.powi(2)).exp();
        let large_sigma = |sigma: &[f64]| -> Result<(Vec<f64>, Vec<f64>), ModelError> {
            let mut ls = Vec::with_capacity(n);
            let mut persist = Vec::with_capacity(n);
            for i in 0..n {
                let var_ls = sigma[i].powi(2) - small_rms[i].powi(2);
                if var_ls <= change_var {
                    return Err(ModelError::Inconsistent {
                        quantity: "wind generator variance budget",
                        reason: format!(
                            "at {} m the table sigma {} m/s leaves {var_ls:.3} (m/s)^2 after the small-scale rms {} m/s, \
                             not more than the 2-h change variance {change_var:.3} (m/s)^2",
                            grid_m[i], sigma[i], small_rms[i]
                        ),
                    });
                }
                ls.push(var_ls.sqrt());
                persist.push((1.0 - change_var / var_ls).sqrt());
            }
            Ok((ls, persist))
        };
        let (sigma_ls_u, persist_u) = large_sigma(&sigma_u)?;
        let (sigma_ls_v, persist_v) = large_sigma(&sigma_v)?;

        let jet_weight = grid_m
            .iter()
            .map(|&z| {
                band_weight(z, params.jet_bottom_alt_m, params.jet_top_alt_m, params.jet_taper_m)
            })
            .collect();
        let span = params.top_alt_m;
        let large = Spectrum::gaussian(
            params.large_scale_corr_length_m,
            2.0 * span + 8.0 * params.large_scale_corr_length_m,
        );
        let change = Spectrum::gaussian(
            params.change_corr_length_m,
            2.0 * span + 8.0 * params.change_corr_length_m,
        );
        let small = Spectrum::power_law(
            params.small_scale_spectral_slope,
            params.small_scale_min_wavelength_m,
            params.small_scale_max_wavelength_m,
            (20.0 * params.small_scale_max_wavelength_m).max(2.0 * span),
        );
        let smoother = MartinGraham::new(
            dz,
            params.smoothing_pass_wavelength_m,
            params.smoothing_stop_wavelength_m,
        );
        let top_mean_u = interp_linear(&cz, &cu, params.top_alt_m);
        let top_mean_v = interp_linear(&cz, &cv, params.top_alt_m);
        Ok(Self {
            params,
            grid_m,
            mean_u,
            mean_v,
            sigma_ls_u,
            sigma_ls_v,
            persist_u,
            persist_v,
            small_rms,
            jet_weight,
            top_mean_u,
            top_mean_v,
            large,
            small,
            change,
            smoother,
        })
    }

    /// The parameters in use.
    pub fn params(&self) -> &KscFebruaryParams {
        &self.params
    }

    /// The altitude grid of every generated profile (m): 0..=z_top by Δz, then the blend node.
    pub fn alt_grid_m(&self) -> Vec<f64> {
        let mut g = self.grid_m.clone();
        g.push(self.params.mean_blend_alt_m);
        g
    }

    /// The seed of pair `index` of a library with master seed `master_seed` (SplitMix64 mixing of
    /// both, so neighbouring indices and seeds give unrelated streams).
    pub fn pair_seed(master_seed: u64, index: u64) -> u64 {
        mix64(mix64(master_seed) ^ index)
    }

    /// Pair `index` of the library with master seed `master_seed`.
    pub fn generate_indexed(&self, master_seed: u64, index: u64) -> WindPair {
        self.generate_pair(Self::pair_seed(master_seed, index))
    }

    /// One (guidance = smoothed, actual = raw 2 h later) pair, a pure function of `seed`.
    pub fn generate_pair(&self, seed: u64) -> WindPair {
        self.assemble(self.realise(seed))
    }

    /// The pair of a realisation: both profiles on the grid plus the blend node.
    fn assemble(&self, parts: Realisation) -> WindPair {
        let grid = self.alt_grid_m();
        let close = |mut w: Vec<f64>, top: f64| {
            w.push(top);
            w
        };
        WindPair {
            guidance: WindProfile::from_trusted(
                grid.clone(),
                close(parts.guidance_u, self.top_mean_u),
                close(parts.guidance_v, self.top_mean_v),
            ),
            actual: WindProfile::from_trusted(
                grid,
                close(parts.actual_u, self.top_mean_u),
                close(parts.actual_v, self.top_mean_v),
            ),
        }
    }

    /// Every ingredient of the pair with seed `seed`, on the uniform grid (no blend node).
    fn realise(&self, seed: u64) -> Realisation {
        let p = &self.params;
        let n = self.grid_m.len();
        let dz = p.dz_m;

        // Large scale, with the u–v correlation and the jet-amplitude factor.
        let xi_u = self.large.sample(n, dz, &mut stream(seed, tag::LARGE_U));
        let xi_w = self.large.sample(n, dz, &mut stream(seed, tag::LARGE_V));
        let r = p.uv_correlation;
        let rc = (1.0 - r * r).sqrt();
        let g: f64 = StandardNormal.sample(&mut stream(seed, tag::JET));
        let sj = p.jet_sigma_ln;
        let jet: Vec<f64> =
            self.jet_weight.iter().map(|&b| (b * sj * g - b * b * sj * sj).exp()).collect();
        let large_u: Vec<f64> = (0..n).map(|i| self.sigma_ls_u[i] * jet[i] * xi_u[i]).collect();
        let large_v: Vec<f64> =
            (0..n).map(|i| self.sigma_ls_v[i] * jet[i] * (r * xi_u[i] + rc * xi_w[i])).collect();

        // Small scale at t0 and its partly decorrelated 2-h-later realisation.
        let c = 1.0 - p.small_scale_decorrelation;
        let cc = (1.0 - c * c).sqrt();
        let small = |tag_first: u64, tag_new: u64| {
            let first = self.small.sample(n, dz, &mut stream(seed, tag_first));
            let new = self.small.sample(n, dz, &mut stream(seed, tag_new));
            let later: Vec<f64> =
                (0..n).map(|i| self.small_rms[i] * (c * first[i] + cc * new[i])).collect();
            let first: Vec<f64> = (0..n).map(|i| self.small_rms[i] * first[i]).collect();
            (first, later)
        };
        let (small_u, small_u2) = small(tag::SMALL_U, tag::SMALL_NEW_U);
        let (small_v, small_v2) = small(tag::SMALL_V, tag::SMALL_NEW_V);

        // Smoothed profile of the first (t0) raw measurement.
        let raw0_u: Vec<f64> = (0..n).map(|i| self.mean_u[i] + large_u[i] + small_u[i]).collect();
        let raw0_v: Vec<f64> = (0..n).map(|i| self.mean_v[i] + large_v[i] + small_v[i]).collect();
        let guidance_u = self.smoother.apply(&raw0_u);
        let guidance_v = self.smoother.apply(&raw0_v);

        // Low-frequency 2-h change: direction of a 2-D Gaussian process, lognormal magnitude.
        let gu = self.change.sample(n, dz, &mut stream(seed, tag::CHANGE_U));
        let gv = self.change.sample(n, dz, &mut stream(seed, tag::CHANGE_V));
        let mut change_u = Vec::with_capacity(n);
        let mut change_v = Vec::with_capacity(n);
        for i in 0..n {
            let rayleigh = gu[i].hypot(gv[i]);
            let (du, dv) = if rayleigh > 0.0 {
                let mag = p.change_median_m_s
                    * (p.change_sigma_ln * normal_score_of_rayleigh(rayleigh)).exp();
                (mag * gu[i] / rayleigh, mag * gv[i] / rayleigh)
            } else {
                (0.0, 0.0)
            };
            change_u.push(du);
            change_v.push(dv);
        }
        let mut actual_u: Vec<f64> = (0..n)
            .map(|i| self.mean_u[i] + self.persist_u[i] * large_u[i] + change_u[i] + small_u2[i])
            .collect();
        let mut actual_v: Vec<f64> = (0..n)
            .map(|i| self.mean_v[i] + self.persist_v[i] * large_v[i] + change_v[i] + small_v2[i])
            .collect();
        let gust = self.add_gust(seed, &mut actual_u, &mut actual_v);
        Realisation {
            raw0_u,
            raw0_v,
            change_u,
            change_v,
            guidance_u,
            guidance_v,
            actual_u,
            actual_v,
            gust,
        }
    }

    /// With probability p, one 1−cos gust `A·½(1 − cos(π (z − z_pk + H)/H))` on `|z − z_pk| < H`,
    /// peak `A` at a grid node `z_pk`, random horizontal direction.
    /// Returns whether a gust was added.
    fn add_gust(&self, seed: u64, u: &mut [f64], v: &mut [f64]) -> bool {
        let p = &self.params;
        let mut rng = stream(seed, tag::GUST);
        let occurs = rng.random::<f64>() < p.gust_probability;
        let i_min = (p.gust_min_alt_m / p.dz_m).ceil() as usize;
        let i_max = (p.gust_max_alt_m / p.dz_m).floor() as usize;
        let i_peak = rng.random_range(i_min..=i_max);
        let half = if p.gust_half_wavelength_max_m > p.gust_half_wavelength_min_m {
            rng.random_range(p.gust_half_wavelength_min_m..p.gust_half_wavelength_max_m)
        } else {
            p.gust_half_wavelength_min_m
        };
        let azimuth = rng.random_range(0.0..std::f64::consts::TAU);
        if !occurs {
            return false;
        }
        let z_peak = self.grid_m[i_peak];
        let (s, c) = azimuth.sin_cos();
        for (i, &z) in self.grid_m.iter().enumerate() {
            let x = z - z_peak;
            if x.abs() < half {
                let shape = 0.5 * (1.0 - (std::f64::consts::PI * (x + half) / half).cos());
                u[i] += p.gust_amplitude_m_s * shape * s;
                v[i] += p.gust_amplitude_m_s * shape * c;
            }
        }
        true
    }
}

/// All ingredients of one pair on the uniform grid (m/s), kept for the validation tests.
#[derive(Debug, Clone)]
struct Realisation {
    /// Raw profile at t0 (never flown; its low-pass is the guidance profile).
    #[cfg_attr(not(test), allow(dead_code))]
    raw0_u: Vec<f64>,
    #[cfg_attr(not(test), allow(dead_code))]
    raw0_v: Vec<f64>,
    /// Low-frequency 2-h change ΔW_LF.
    #[cfg_attr(not(test), allow(dead_code))]
    change_u: Vec<f64>,
    #[cfg_attr(not(test), allow(dead_code))]
    change_v: Vec<f64>,
    guidance_u: Vec<f64>,
    guidance_v: Vec<f64>,
    actual_u: Vec<f64>,
    actual_v: Vec<f64>,
    /// Whether the actual profile carries a discrete gust.
    #[cfg_attr(not(test), allow(dead_code))]
    gust: bool,
}

/// 1 inside `[bottom, top]`, raised-cosine taper to 0 over `taper` on each side.
fn band_weight(z: f64, bottom: f64, top: f64, taper: f64) -> f64 {
    let d = if z < bottom {
        bottom - z
    } else if z > top {
        z - top
    } else {
        return 1.0;
    };
    if d >= taper { 0.0 } else { 0.5 * (1.0 + (std::f64::consts::PI * d / taper).cos()) }
}
