//! Piecewise-cubic Hermite table on a shared time axis, with the exact integral: the
//! interpolation kernel of [`super::ThrustCurve`] (linear = Hermite with secant slopes;
//! monotone cubic = Fritsch–Carlson slopes).
//!
//! # References
//! - F. N. Fritsch, R. E. Carlson, "Monotone piecewise cubic interpolation", SIAM J. Numer.
//!   Anal. 17(2):238–246, 1980, doi:10.1137/0717021.
//! - C. Moler, *Numerical Computing with MATLAB*, SIAM 2004, §3.4 (`pchip`: harmonic-mean
//!   interior slopes, shape-preserving one-sided end slopes).

/// How a thrust curve interpolates between its tabulated points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveInterpolation {
    /// Piecewise linear. Integrals are the trapezoid rule, exactly.
    Linear,
    /// Monotone piecewise cubic Hermite (Fritsch–Carlson, "pchip"): C¹, no overshoot, so a
    /// non-negative table stays non-negative. Integrals are exact for the cubic.
    MonotoneCubic,
}

/// Values at the knots, the Hermite end slopes of every interval, and the running integral.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct HermiteTable {
    values: Vec<f64>,
    /// (slope at the left knot, slope at the right knot) per interval.
    slopes: Vec<(f64, f64)>,
    /// ∫ from t₀ to t_k, per knot.
    cumulative: Vec<f64>,
}

impl HermiteTable {
    /// `times` strictly increasing with ≥ 2 entries and `values.len() == times.len()`
    /// (checked by the caller).
    pub(crate) fn new(times: &[f64], values: Vec<f64>, interpolation: CurveInterpolation) -> Self {
        let n = times.len();
        debug_assert!(n >= 2 && values.len() == n, "table shape checked by the caller");
        let secants: Vec<f64> =
            (0..n - 1).map(|k| (values[k + 1] - values[k]) / (times[k + 1] - times[k])).collect();
        let slopes = match interpolation {
            CurveInterpolation::Linear => secants.iter().map(|&d| (d, d)).collect(),
            CurveInterpolation::MonotoneCubic => {
                let knot = pchip_slopes(times, &secants);
                (0..n - 1).map(|k| (knot[k], knot[k + 1])).collect()
            }
        };
        let mut table = Self { values, slopes, cumulative: vec![0.0; n] };
        for k in 0..n - 1 {
            let h = times[k + 1] - times[k];
            table.cumulative[k + 1] = table.cumulative[k] + table.partial_integral(k, h, 1.0);
        }
        table
    }

    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// Index of the interval holding `t` (clamped to the first/last interval).
    pub(crate) fn interval(times: &[f64], t: f64) -> usize {
        let n = times.len();
        times.partition_point(|&x| x <= t).saturating_sub(1).min(n - 2)
    }

    /// Value at `t`, which must lie in [t₀, t_end].
    pub(crate) fn eval(&self, times: &[f64], t: f64) -> f64 {
        let k = Self::interval(times, t);
        let h = times[k + 1] - times[k];
        let s = (t - times[k]) / h;
        let (d0, d1) = self.slopes[k];
        let (y0, y1) = (self.values[k], self.values[k + 1]);
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1
    }

    /// ∫ over interval `k` (width `h`) from its left knot to the fraction `s` ∈ [0, 1].
    fn partial_integral(&self, k: usize, h: f64, s: f64) -> f64 {
        let (d0, d1) = self.slopes[k];
        let (y0, y1) = (self.values[k], self.values[k + 1]);
        let s2 = s * s;
        let s3 = s2 * s;
        let s4 = s3 * s;
        // Integrals of the Hermite basis functions from 0 to s.
        let i00 = s - s3 + 0.5 * s4;
        let i10 = 0.5 * s2 - 2.0 * s3 / 3.0 + 0.25 * s4;
        let i01 = s3 - 0.5 * s4;
        let i11 = -s3 / 3.0 + 0.25 * s4;
        h * (i00 * y0 + i10 * h * d0 + i01 * y1 + i11 * h * d1)
    }

    /// ∫ from t₀ to `t` (clamped to [t₀, t_end]), exact for the interpolant.
    pub(crate) fn integral_to(&self, times: &[f64], t: f64) -> f64 {
        let n = times.len();
        if t <= times[0] {
            return 0.0;
        }
        if t >= times[n - 1] {
            return self.cumulative[n - 1];
        }
        let k = Self::interval(times, t);
        let h = times[k + 1] - times[k];
        self.cumulative[k] + self.partial_integral(k, h, (t - times[k]) / h)
    }

    /// ∫ over the whole table.
    pub(crate) fn total(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// Smallest `t` with ∫ from t₀ to t = `target`, for a non-negative table; `None` if the
    /// total is below `target`. Bisection inside the bracketing interval (the running integral
    /// is monotone there).
    pub(crate) fn time_of_integral(&self, times: &[f64], target: f64) -> Option<f64> {
        if target <= 0.0 {
            return Some(times[0]);
        }
        if target > self.total() {
            return None;
        }
        let k =
            self.cumulative.partition_point(|&c| c < target).saturating_sub(1).min(times.len() - 2);
        let h = times[k + 1] - times[k];
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.cumulative[k] + self.partial_integral(k, h, mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= f64::EPSILON {
                break;
            }
        }
        Some(times[k] + hi * h)
    }
}

/// Fritsch–Carlson knot slopes from the interval secants (Moler's `pchip` variant).
fn pchip_slopes(times: &[f64], secants: &[f64]) -> Vec<f64> {
    let n = times.len();
    if n == 2 {
        return vec![secants[0], secants[0]];
    }
    let h: Vec<f64> = (0..n - 1).map(|k| times[k + 1] - times[k]).collect();
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        let (a, b) = (secants[k - 1], secants[k]);
        if a * b > 0.0 {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / a + w2 / b);
        }
    }
    d[0] = end_slope(h[0], h[1], secants[0], secants[1]);
    d[n - 1] = end_slope(h[n - 2], h[n - 3], secants[n - 2], secants[n - 3]);
    d
}

/// Shape-preserving three-point end slope.
fn end_slope(h0: f64, h1: f64, del0: f64, del1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * del0 - h0 * del1) / (h0 + h1);
    if d * del0 <= 0.0 {
        0.0
    } else if del0 * del1 < 0.0 && d.abs() > 3.0 * del0.abs() {
        3.0 * del0
    } else {
        d
    }
}
