//! One-dimensional cubic Hermite building blocks of the aero tables: shape-preserving nodal
//! slopes (PCHIP), plain three-point slopes, and the cubic Hermite basis.
//!
//! PCHIP slopes (Fritsch & Carlson 1980 monotonicity conditions, with the Fritsch & Butland 1984
//! weighted-harmonic-mean interior slopes and the shape-preserving three-point end slopes, as in
//! Moler's `pchip`): an interpolant through monotone data stays monotone, a local extremum of the
//! data is a local extremum of the interpolant (slope 0 there), and there is no overshoot
//! (the Gibbs-like ringing a C² spline shows at the transonic drag rise). The result is C¹.
//!
//! # References
//! - F. N. Fritsch, R. E. Carlson, "Monotone piecewise cubic interpolation", SIAM J. Numer.
//!   Anal. 17(2):238–246, 1980, doi:10.1137/0717021.
//! - F. N. Fritsch, J. Butland, "A method for constructing local monotone piecewise cubic
//!   interpolants", SIAM J. Sci. Stat. Comput. 5(2):300–304, 1984, doi:10.1137/0905021.
//! - C. Moler, *Numerical Computing with MATLAB*, SIAM 2004, §3.4 (`pchip`).

/// Shape-preserving (PCHIP) slopes dy/dx at the nodes of `x` (strictly increasing, ≥ 2
/// entries, same length as `y`). Exact for linear data.
pub(super) fn pchip_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    debug_assert!(n >= 2 && y.len() == n, "pchip needs >= 2 nodes and matching values");
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    if n == 2 {
        return vec![delta[0]; 2];
    }
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        let (d0, d1) = (delta[k - 1], delta[k]);
        if d0 * d1 > 0.0 {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / d0 + w2 / d1);
        }
    }
    d[0] = pchip_end_slope(h[0], h[1], delta[0], delta[1]);
    d[n - 1] = pchip_end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
    d
}

/// Shape-preserving one-sided three-point end slope (Moler's `pchipend`): `h0`, `delta0` belong
/// to the end interval, `h1`, `delta1` to its neighbour.
fn pchip_end_slope(h0: f64, h1: f64, delta0: f64, delta1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
    if d * delta0 <= 0.0 {
        0.0
    } else if delta0 * delta1 < 0.0 && d.abs() > 3.0 * delta0.abs() {
        3.0 * delta0
    } else {
        d
    }
}

/// Unlimited three-point slopes (derivative of the local interpolating parabola; one-sided
/// parabola at the ends, secant for two nodes). Exact for quadratic data. Used for the cross
/// derivative ∂²f/∂x∂y of the tensor-product patches, where monotonicity has no meaning.
pub(super) fn three_point_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    debug_assert!(n >= 2 && y.len() == n, "slopes need >= 2 nodes and matching values");
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    if n == 2 {
        return vec![delta[0]; 2];
    }
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        d[k] = (h[k] * delta[k - 1] + h[k - 1] * delta[k]) / (h[k - 1] + h[k]);
    }
    d[0] = ((2.0 * h[0] + h[1]) * delta[0] - h[0] * delta[1]) / (h[0] + h[1]);
    d[n - 1] = ((2.0 * h[n - 2] + h[n - 3]) * delta[n - 2] - h[n - 2] * delta[n - 3])
        / (h[n - 2] + h[n - 3]);
    d
}

/// Cubic Hermite basis on one cell of width `h`, at local coordinate t ∈ [0, 1].
///
/// `value[a]` multiplies the nodal value at end a (0 = left, 1 = right), `slope[a]` the nodal
/// slope (already scaled by h); `d_value`, `d_slope` are their derivatives with respect to the
/// physical coordinate (d/dx = (1/h) d/dt).
#[derive(Debug, Clone, Copy)]
pub(super) struct HermiteBasis {
    pub value: [f64; 2],
    pub slope: [f64; 2],
    pub d_value: [f64; 2],
    pub d_slope: [f64; 2],
}

impl HermiteBasis {
    pub(super) fn new(t: f64, h: f64) -> Self {
        let t2 = t * t;
        let t3 = t2 * t;
        Self {
            value: [2.0 * t3 - 3.0 * t2 + 1.0, -2.0 * t3 + 3.0 * t2],
            slope: [h * (t3 - 2.0 * t2 + t), h * (t3 - t2)],
            d_value: [(6.0 * t2 - 6.0 * t) / h, (-6.0 * t2 + 6.0 * t) / h],
            d_slope: [3.0 * t2 - 4.0 * t + 1.0, 3.0 * t2 - 2.0 * t],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slopes_are_exact_for_linear_data() {
        let x = [0.0, 0.4, 0.9, 1.0, 2.5, 6.0];
        let y: Vec<f64> = x.iter().map(|v| 0.3 - 1.7 * v).collect();
        for d in pchip_slopes(&x, &y).into_iter().chain(three_point_slopes(&x, &y)) {
            assert!((d + 1.7).abs() < 1e-13, "slope {d}");
        }
    }

    #[test]
    fn three_point_slopes_are_exact_for_quadratics() {
        let x = [0.0, 0.5, 1.25, 2.0, 4.0];
        let y: Vec<f64> = x.iter().map(|v| 1.0 + 2.0 * v - 0.75 * v * v).collect();
        for (xi, d) in x.iter().zip(three_point_slopes(&x, &y)) {
            assert!((d - (2.0 - 1.5 * xi)).abs() < 1e-12, "slope {d} at {xi}");
        }
    }

    #[test]
    fn pchip_slope_is_zero_at_a_data_extremum() {
        // Transonic-peak-shaped data: the peak node gets slope 0, monotone parts keep their sign.
        let x = [0.8, 1.0, 1.2, 1.5, 2.0];
        let y = [0.35, 0.64, 0.69, 0.64, 0.55];
        let d = pchip_slopes(&x, &y);
        assert_eq!(d[2], 0.0);
        assert!(d[0] > 0.0 && d[1] > 0.0 && d[3] < 0.0 && d[4] < 0.0, "{d:?}");
    }
}
