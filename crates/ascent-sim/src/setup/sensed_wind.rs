//! The told wind updated near the vehicle with the sensed one ([`BiasedWind`]): the guidance's
//! profile plus the difference b = V_w,sensed − V_w,told measured at the vehicle's altitude h₀,
//! faded with the altitude above it by the correlation of that difference:
//! ```text
//! V_w(r) = V_w,told(r) + b ρ(h − h₀)      ρ(x) = (1 + x/L) e^(−x/L) for x > 0, 1 below h₀
//! ```
//! ρ is the Matérn-3/2 correlation (C¹ at h₀, so the wind gradient the costate equations use
//! stays continuous), L = [`BIAS_CORRELATION_LENGTH_M`]. For a stationary difference process
//! with that correlation, b ρ(h − h₀) is the best linear prediction of the difference at h from
//! its value at h₀, so ρ is measured, not tuned: the empirical correlation of the actual − told
//! east and north differences over the 114 pairs of `fixtures/winds/ksc-february-114.ron`
//! (100 m grid, 0–30 km, pooled) is 0.833 / 0.541 / 0.255 / 0.327 / 0.203 / −0.071 at lags
//! 0.2 / 0.5 / 1 / 2 / 3 / 4 km (rms difference 3.37 m/s); (1 + x/L) e^(−x/L) with L = 320 m
//! gives 0.870 / 0.537 / 0.181 / 0.014 at 0.2 / 0.5 / 1 / 2 km (L fitted at the 0.5 km lag, rounded). Below h₀
//! the vehicle has already flown; the bias is held there.
//!
//! The bias vector is held constant in the plumbline frame (it is horizontal at the vehicle;
//! over the ≈ 1 km of altitude where ρ matters the vehicle moves a few km, and the local
//! horizontal turns by well under 0.1°).

use std::sync::Arc;

use ascent_endo::{WindField, WindSample};
use nalgebra::Vector3;

/// Correlation length L of the sensed-wind bias, m (module doc: fitted to the library's
/// actual − told correlation at 500 m lag).
pub const BIAS_CORRELATION_LENGTH_M: f64 = 320.0;

/// The told wind plus the sensed bias faded with altitude (module doc).
#[derive(Clone)]
pub struct BiasedWind {
    /// The wind the guidance is told (plumbline frame).
    pub told: Arc<dyn WindField>,
    /// The bias b = sensed − told at the vehicle, plumbline frame, m/s.
    pub bias_p_m_s: Vector3<f64>,
    /// The vehicle's altitude h₀ when the bias was sensed, m.
    pub alt0_m: f64,
    /// Radius of the altitude reference sphere, m.
    pub surface_radius_m: f64,
    /// Correlation length L, m.
    pub length_m: f64,
}

impl std::fmt::Debug for BiasedWind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BiasedWind")
            .field("bias_p_m_s", &self.bias_p_m_s)
            .field("alt0_m", &self.alt0_m)
            .field("length_m", &self.length_m)
            .finish_non_exhaustive()
    }
}

/// ρ(x) and dρ/dx of the module doc for an altitude difference `dh_m` and length `l_m`.
pub fn fade(dh_m: f64, l_m: f64) -> (f64, f64) {
    if dh_m <= 0.0 {
        return (1.0, 0.0);
    }
    let x = dh_m / l_m;
    let e = (-x).exp();
    ((1.0 + x) * e, -x * e / l_m)
}

impl WindField for BiasedWind {
    fn wind(&self, r_m: &Vector3<f64>) -> WindSample {
        let base = self.told.wind(r_m);
        let r = r_m.norm();
        if r == 0.0 || !r.is_finite() {
            return base;
        }
        let (rho, d_rho) = fade(r - self.surface_radius_m - self.alt0_m, self.length_m);
        let up = r_m / r;
        WindSample {
            velocity_m_s: base.velocity_m_s + self.bias_p_m_s * rho,
            gradient_1_s: base.gradient_1_s + self.bias_p_m_s * (up * d_rho).transpose(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_endo::Calm;

    /// The bias is the full sensed difference at h₀ and below, 0.537 of it 500 m above, and its
    /// gradient is the derivative of the field (central differences).
    #[test]
    fn bias_fades_with_altitude_and_its_gradient_is_consistent() {
        let re = 6.37e6;
        let w = BiasedWind {
            told: Arc::new(Calm),
            bias_p_m_s: Vector3::new(0.0, 3.0, -4.0),
            alt0_m: 5000.0,
            surface_radius_m: re,
            length_m: BIAS_CORRELATION_LENGTH_M,
        };
        let at = |h: f64| w.wind(&Vector3::new(re + h, 0.0, 0.0));
        assert!((at(5000.0).velocity_m_s.norm() - 5.0).abs() < 1e-12);
        assert!((at(4000.0).velocity_m_s.norm() - 5.0).abs() < 1e-12);
        let rho = at(5500.0).velocity_m_s.norm() / 5.0;
        assert!((rho - 0.5371).abs() < 1e-4, "rho {rho}");
        for h in [4999.0, 5100.0, 5800.0] {
            let r = Vector3::new(re + h, 20.0, 30.0);
            let g = w.wind(&r).gradient_1_s;
            for k in 0..3 {
                let mut dr = Vector3::zeros();
                dr[k] = 0.01;
                let fd = (w.wind(&(r + dr)).velocity_m_s - w.wind(&(r - dr)).velocity_m_s) / 0.02;
                assert!((fd - g.column(k)).norm() < 1e-7, "h {h} k {k}: {fd} vs {}", g.column(k));
            }
        }
    }
}
