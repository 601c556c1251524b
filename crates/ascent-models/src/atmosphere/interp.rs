//! One-dimensional C¹/C² interpolants with analytic derivatives, shared by the upper atmosphere
//! (UASA2000 spline of ln p and ln ρ) and the dispersion profiles: a cubic spline with natural or
//! clamped ends, and a shape-preserving monotone cubic Hermite (PCHIP) with zero end slopes.
//!
//! Both extrapolate with their end slope (linear continuation), so they stay C¹ everywhere.

use crate::ModelError;

/// End condition of a [`CubicSpline`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum EndCondition {
    /// Zero second derivative at the end.
    Natural,
    /// Prescribed first derivative at the end.
    Slope(f64),
}

/// Interpolating cubic spline (C²) stored as knots and second derivatives.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivative at each knot.
    m: Vec<f64>,
    /// Slopes used for the linear extrapolation below the first and above the last knot: the
    /// prescribed slope of a clamped end (exactly, so a zero slope extrapolates exactly
    /// constant), the spline's own end slope for a natural end.
    end_slopes: (f64, f64),
}

/// Validates an interpolation axis and its values.
fn validate_axis(quantity: &'static str, x: &[f64], y: &[f64]) -> Result<(), ModelError> {
    if x.len() != y.len() {
        return Err(ModelError::ShapeMismatch { quantity, expected: x.len(), got: y.len() });
    }
    if x.len() < 2 {
        return Err(ModelError::TooFewPoints { quantity, min: 2, got: x.len() });
    }
    for (&xi, &yi) in x.iter().zip(y) {
        if !xi.is_finite() {
            return Err(ModelError::NotFinite { quantity, value: xi });
        }
        if !yi.is_finite() {
            return Err(ModelError::NotFinite { quantity, value: yi });
        }
    }
    for (index, w) in x.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(ModelError::NonMonotoneAxis {
                quantity,
                index: index + 1,
                previous: w[0],
                value: w[1],
            });
        }
    }
    Ok(())
}

/// Index `i` of the interval `[x[i], x[i+1]]` holding `t`, clamped to `0..=len-2` (also for NaN).
fn interval(x: &[f64], t: f64) -> usize {
    let k = x.partition_point(|&xi| xi <= t);
    k.saturating_sub(1).min(x.len() - 2)
}

impl CubicSpline {
    /// Validated constructor: `x` strictly increasing and finite, `y` finite, same length ≥ 2.
    pub(crate) fn new(
        quantity: &'static str,
        x: Vec<f64>,
        y: Vec<f64>,
        start: EndCondition,
        end: EndCondition,
    ) -> Result<Self, ModelError> {
        validate_axis(quantity, &x, &y)?;
        for c in [start, end] {
            if let EndCondition::Slope(s) = c
                && !s.is_finite()
            {
                return Err(ModelError::NotFinite { quantity, value: s });
            }
        }
        Ok(Self::from_valid(x, y, start, end))
    }

    /// Constructor for data already known to satisfy the invariants of [`CubicSpline::new`]
    /// (compile-time tables). Solves the tridiagonal system for the knot second derivatives with
    /// the Thomas algorithm (diagonally dominant, so no pivoting is needed).
    pub(crate) fn from_valid(
        x: Vec<f64>,
        y: Vec<f64>,
        start: EndCondition,
        end: EndCondition,
    ) -> Self {
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let secant: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        // Row i: a[i] m[i-1] + b[i] m[i] + c[i] m[i+1] = d[i].
        let mut a = vec![0.0; n];
        let mut b = vec![1.0; n];
        let mut c = vec![0.0; n];
        let mut d = vec![0.0; n];
        match start {
            EndCondition::Natural => {}
            EndCondition::Slope(s0) => {
                b[0] = 2.0 * h[0];
                c[0] = h[0];
                d[0] = 6.0 * (secant[0] - s0);
            }
        }
        for i in 1..n - 1 {
            a[i] = h[i - 1];
            b[i] = 2.0 * (h[i - 1] + h[i]);
            c[i] = h[i];
            d[i] = 6.0 * (secant[i] - secant[i - 1]);
        }
        match end {
            EndCondition::Natural => {}
            EndCondition::Slope(sn) => {
                a[n - 1] = h[n - 2];
                b[n - 1] = 2.0 * h[n - 2];
                d[n - 1] = 6.0 * (sn - secant[n - 2]);
            }
        }
        // Forward elimination.
        for i in 1..n {
            let w = a[i] / b[i - 1];
            b[i] -= w * c[i - 1];
            d[i] -= w * d[i - 1];
        }
        let mut m = vec![0.0; n];
        m[n - 1] = d[n - 1] / b[n - 1];
        for i in (0..n - 1).rev() {
            m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
        }
        let mut spline = Self { x, y, m, end_slopes: (0.0, 0.0) };
        let first = match start {
            EndCondition::Slope(s0) => s0,
            EndCondition::Natural => spline.eval_in(0, spline.x[0]).1,
        };
        let last = match end {
            EndCondition::Slope(sn) => sn,
            EndCondition::Natural => spline.eval_in(n - 2, spline.x[n - 1]).1,
        };
        spline.end_slopes = (first, last);
        spline
    }

    /// Value and first derivative inside interval `i` at `t`.
    fn eval_in(&self, i: usize, t: f64) -> (f64, f64) {
        let h = self.x[i + 1] - self.x[i];
        let u = self.x[i + 1] - t;
        let v = t - self.x[i];
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let c0 = self.y[i] / h - m0 * h / 6.0;
        let c1 = self.y[i + 1] / h - m1 * h / 6.0;
        let value = m0 * u * u * u / (6.0 * h) + m1 * v * v * v / (6.0 * h) + c0 * u + c1 * v;
        let slope = -m0 * u * u / (2.0 * h) + m1 * v * v / (2.0 * h) - c0 + c1;
        (value, slope)
    }

    /// Value and first derivative at `t`; linear extrapolation with the end slope outside the knots.
    pub(crate) fn eval(&self, t: f64) -> (f64, f64) {
        let n = self.x.len();
        if t < self.x[0] {
            let s0 = self.end_slopes.0;
            return (self.y[0] + s0 * (t - self.x[0]), s0);
        }
        if t > self.x[n - 1] {
            let sn = self.end_slopes.1;
            return (self.y[n - 1] + sn * (t - self.x[n - 1]), sn);
        }
        self.eval_in(interval(&self.x, t), t)
    }
}

/// Monotone piecewise-cubic Hermite interpolant (Fritsch–Carlson with the Fritsch–Butland
/// harmonic-mean slopes, as in SciPy's `PchipInterpolator`), with zero slope at both end knots and
/// constant extrapolation: C¹ everywhere, no overshoot of the tabulated values.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    slope: Vec<f64>,
}

impl Pchip {
    /// Validated constructor: `x` strictly increasing and finite, `y` finite, same length ≥ 2.
    pub(crate) fn new(
        quantity: &'static str,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Result<Self, ModelError> {
        validate_axis(quantity, &x, &y)?;
        let n = x.len();
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let secant: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let mut slope = vec![0.0; n];
        for k in 1..n - 1 {
            let (d0, d1) = (secant[k - 1], secant[k]);
            if d0 * d1 > 0.0 {
                let w1 = 2.0 * h[k] + h[k - 1];
                let w2 = h[k] + 2.0 * h[k - 1];
                slope[k] = (w1 + w2) / (w1 / d0 + w2 / d1);
            }
        }
        Ok(Self { x, y, slope })
    }

    /// Value and first derivative at `t`; constant (slope 0) outside the knots.
    pub(crate) fn eval(&self, t: f64) -> (f64, f64) {
        let n = self.x.len();
        if t <= self.x[0] {
            return (self.y[0], 0.0);
        }
        if t >= self.x[n - 1] {
            return (self.y[n - 1], 0.0);
        }
        let i = interval(&self.x, t);
        let h = self.x[i + 1] - self.x[i];
        let s = (t - self.x[i]) / h;
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let (d0, d1) = (self.slope[i] * h, self.slope[i + 1] * h);
        let s2 = s * s;
        let s3 = s2 * s;
        let value = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
            + (s3 - 2.0 * s2 + s) * d0
            + (-2.0 * s3 + 3.0 * s2) * y1
            + (s3 - s2) * d1;
        let deriv = ((6.0 * s2 - 6.0 * s) * y0
            + (3.0 * s2 - 4.0 * s + 1.0) * d0
            + (-6.0 * s2 + 6.0 * s) * y1
            + (3.0 * s2 - 2.0 * s) * d1)
            / h;
        (value, deriv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off bound for splines of O(1) data (dimensionless).
    const ROUND_OFF_TOL: f64 = 1e-12;

    #[test]
    fn spline_reproduces_a_cubic_with_exact_end_slopes() {
        // A clamped spline with the true end slopes reproduces any cubic exactly.
        let f = |t: f64| 0.5 * t * t * t - t * t + 2.0 * t - 1.0;
        let df = |t: f64| 1.5 * t * t - 2.0 * t + 2.0;
        let x: Vec<f64> = vec![-1.0, -0.2, 0.5, 1.3, 2.0, 3.5];
        let y: Vec<f64> = x.iter().map(|&t| f(t)).collect();
        let s = CubicSpline::new(
            "test",
            x,
            y,
            EndCondition::Slope(df(-1.0)),
            EndCondition::Slope(df(3.5)),
        )
        .unwrap();
        for k in 0..=90 {
            let t = -1.0 + 4.5 * f64::from(k) / 90.0;
            let (v, d) = s.eval(t);
            assert!((v - f(t)).abs() < ROUND_OFF_TOL, "t={t}");
            assert!((d - df(t)).abs() < 1e3 * ROUND_OFF_TOL, "t={t}");
        }
    }

    #[test]
    fn natural_spline_has_zero_end_curvature_and_linear_extrapolation() {
        let s = CubicSpline::new(
            "test",
            vec![0.0, 1.0, 2.0, 4.0],
            vec![0.0, 1.0, 0.0, 2.0],
            EndCondition::Natural,
            EndCondition::Natural,
        )
        .unwrap();
        assert_eq!(s.m[0], 0.0);
        assert_eq!(s.m[3], 0.0);
        let (y4, d4) = s.eval(4.0);
        let (y6, d6) = s.eval(6.0);
        assert!((y6 - (y4 + 2.0 * d4)).abs() < ROUND_OFF_TOL);
        assert_eq!(d4, d6);
    }

    #[test]
    fn pchip_is_monotone_and_hits_knots() {
        let x = vec![0.0, 2.0, 5.0, 8.0, 10.0];
        let y = vec![2.0, 1.5, 1.0, 0.7, 1.2];
        let p = Pchip::new("test", x.clone(), y.clone()).unwrap();
        for (&xi, &yi) in x.iter().zip(&y) {
            assert!((p.eval(xi).0 - yi).abs() < ROUND_OFF_TOL);
        }
        // Decreasing on [0, 8]: no overshoot below the tabulated minimum.
        let mut prev = f64::INFINITY;
        for k in 0..=800 {
            let t = 8.0 * f64::from(k) / 800.0;
            let v = p.eval(t).0;
            assert!(v <= prev + ROUND_OFF_TOL && v >= 0.7 - ROUND_OFF_TOL);
            prev = v;
        }
        assert_eq!(p.eval(-3.0), (2.0, 0.0));
        assert_eq!(p.eval(30.0), (1.2, 0.0));
    }

    #[test]
    fn invalid_axes_are_rejected() {
        assert!(matches!(
            Pchip::new("t", vec![0.0, 0.0], vec![1.0, 2.0]),
            Err(ModelError::NonMonotoneAxis { index: 1, .. })
        ));
        assert!(matches!(
            Pchip::new("t", vec![0.0], vec![1.0]),
            Err(ModelError::TooFewPoints { .. })
        ));
        assert!(matches!(
            CubicSpline::new(
                "t",
                vec![0.0, 1.0],
                vec![1.0],
                EndCondition::Natural,
                EndCondition::Natural
            ),
            Err(ModelError::ShapeMismatch { .. })
        ));
        assert!(matches!(
            CubicSpline::new(
                "t",
                vec![0.0, f64::NAN],
                vec![1.0, 2.0],
                EndCondition::Natural,
                EndCondition::Natural
            ),
            Err(ModelError::NotFinite { .. })
        ));
    }
}
