//! Standard-normal quantile Φ⁻¹ (Acklam's rational approximation, relative error < 1.2e-9), used
//! to map a Rayleigh-distributed magnitude onto a lognormal one in the wind-change model.
//!
//! Reference: P. J. Acklam, "An algorithm for computing the inverse normal cumulative
//! distribution function" (2003), coefficients as published.

const A: [f64; 6] = [
    -3.969683028665376e+01,
    2.209460984245205e+02,
    -2.759285104469687e+02,
    1.383577518672690e+02,
    -3.066479806614716e+01,
    2.506628277459239e+00,
];
const B: [f64; 5] = [
    -5.447609879822406e+01,
    1.615858368580409e+02,
    -1.556989798598866e+02,
    6.680131188771972e+01,
    -1.328068155288572e+01,
];
const C: [f64; 6] = [
    -7.784894002430293e-03,
    -3.223964580411365e-01,
    -2.400758277161838e+00,
    -2.549732539343734e+00,
    4.374664141464968e+00,
    2.938163982698783e+00,
];
const D: [f64; 4] =
    [7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00];
const P_LOW: f64 = 0.02425;

fn tail(q: f64) -> f64 {
    (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
        / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
}

/// Φ⁻¹(p) given both `p` and `1 − p` (each computed accurately by the caller, so that both tails
/// keep full precision). Returns ±∞ at p = 0 or 1.
pub(super) fn standard_normal_quantile(p: f64, one_minus_p: f64) -> f64 {
    if p < P_LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if one_minus_p < P_LOW {
        -tail((-2.0 * one_minus_p.ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// The standard-normal quantile of a Rayleigh(1) magnitude `rayleigh`: Φ⁻¹(1 − exp(−R²/2)).
pub(super) fn normal_score_of_rayleigh(rayleigh: f64) -> f64 {
    let half_r2 = 0.5 * rayleigh * rayleigh;
    standard_normal_quantile(-(-half_r2).exp_m1(), (-half_r2).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Acklam's stated bound is 1.15e-9 relative; table values below have 7 decimals.
    const QUANTILE_TOL: f64 = 1e-7;

    #[test]
    fn val_standard_normal_table() {
        // Standard-normal quantiles (any statistics table): Φ⁻¹(0.975) = 1.9599640,
        // Φ⁻¹(0.95) = 1.6448536, Φ⁻¹(0.999) = 3.0902323, Φ⁻¹(0.01) = −2.3263479.
        for (p, z) in [
            (0.975, 1.9599640),
            (0.95, 1.6448536),
            (0.999, 3.0902323),
            (0.01, -2.3263479),
            (0.5, 0.0),
        ] {
            let got = standard_normal_quantile(p, 1.0 - p);
            assert!((got - z).abs() < QUANTILE_TOL, "p = {p}: got {got}, expected {z}");
        }
    }

    #[test]
    fn rayleigh_median_maps_to_zero_score() {
        // Rayleigh(1) median = sqrt(2 ln 2).
        let median = (2.0 * std::f64::consts::LN_2).sqrt();
        assert!(normal_score_of_rayleigh(median).abs() < QUANTILE_TOL);
        assert!(normal_score_of_rayleigh(9.0) > 8.0, "far upper tail stays finite and large");
    }
}
