//! [`WindProfile`]: the horizontal wind (east, north) on an altitude grid, with C¹ monotone cubic
//! Hermite interpolation and its altitude derivative.

use crate::ModelError;

/// The horizontal wind and its altitude derivative at one altitude (components in the local
/// east-north frame; the wind velocity is the velocity *toward which* the air moves, relative to
/// the rotating Earth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HorizontalWind {
    /// Eastward wind component (m/s).
    pub east_m_s: f64,
    /// Northward wind component (m/s).
    pub north_m_s: f64,
    /// Altitude derivative of the eastward component (1/s).
    pub d_east_d_alt_1_s: f64,
    /// Altitude derivative of the northward component (1/s).
    pub d_north_d_alt_1_s: f64,
}

/// A horizontal wind profile: east and north components tabulated on a strictly increasing
/// altitude grid.
///
/// Interpolation is piecewise cubic Hermite with the monotone (Fritsch–Carlson) node slopes in
/// the Fritsch–Butland weighted-harmonic form, so the profile and its altitude derivative are
/// continuous (C¹), grid values are reproduced exactly and no overshoot is created between nodes.
/// The node slopes at the first and last grid altitude are set to zero, and the wind is **held
/// constant** at the end values outside the grid: the profile stays C¹ everywhere, and above the
/// top (30 km, or the blend node of the generator) the wind is a constant (the data note §5.4:
/// "above 30 km use the mean"; q is small there).
#[derive(Debug, Clone, PartialEq)]
pub struct WindProfile {
    alt_m: Vec<f64>,
    east_m_s: Vec<f64>,
    north_m_s: Vec<f64>,
    slope_east_1_s: Vec<f64>,
    slope_north_1_s: Vec<f64>,
}

impl WindProfile {
    /// A profile from east and north components (m/s) at altitudes `alt_m` (m).
    ///
    /// ```text
    /// alt_m: at least 2 entries, finite, strictly increasing
    /// east_m_s, north_m_s: same length as alt_m, finite
    /// ```
    pub fn from_east_north(
        alt_m: Vec<f64>,
        east_m_s: Vec<f64>,
        north_m_s: Vec<f64>,
    ) -> Result<Self, ModelError> {
        validate_axis(&alt_m)?;
        check_values("wind profile east component (m/s)", &east_m_s, alt_m.len())?;
        check_values("wind profile north component (m/s)", &north_m_s, alt_m.len())?;
        let slope_east_1_s = monotone_slopes(&alt_m, &east_m_s);
        let slope_north_1_s = monotone_slopes(&alt_m, &north_m_s);
        Ok(Self { alt_m, east_m_s, north_m_s, slope_east_1_s, slope_north_1_s })
    }

    /// A profile from scalar speed (m/s) and the meteorological direction the wind blows
    /// **from** (rad, clockwise from true north: π/2 = from the east, 3π/2 = from the west),
    /// converted at construction: `east = −speed·sin(dir)`, `north = −speed·cos(dir)`.
    ///
    /// ```text
    /// alt_m: at least 2 entries, finite, strictly increasing
    /// speed_m_s: same length, finite, ≥ 0
    /// from_direction_rad: same length, finite
    /// ```
    pub fn from_speed_direction(
        alt_m: Vec<f64>,
        speed_m_s: &[f64],
        from_direction_rad: &[f64],
    ) -> Result<Self, ModelError> {
        check_values("wind speed (m/s)", speed_m_s, alt_m.len())?;
        check_values("wind from-direction (rad)", from_direction_rad, alt_m.len())?;
        if let Some(&s) = speed_m_s.iter().find(|&&s| s < 0.0) {
            return Err(ModelError::OutOfRange {
                quantity: "wind speed (m/s)",
                value: s,
                allowed: ">= 0",
            });
        }
        let east = speed_m_s.iter().zip(from_direction_rad).map(|(s, d)| -s * d.sin()).collect();
        let north = speed_m_s.iter().zip(from_direction_rad).map(|(s, d)| -s * d.cos()).collect();
        Self::from_east_north(alt_m, east, north)
    }

    /// A profile from data the caller has already validated (finite values, strictly increasing
    /// grid of at least two points, equal lengths), e.g. the generator's own output.
    pub(super) fn from_trusted(alt_m: Vec<f64>, east_m_s: Vec<f64>, north_m_s: Vec<f64>) -> Self {
        debug_assert!(validate_axis(&alt_m).is_ok());
        debug_assert!(check_values("east", &east_m_s, alt_m.len()).is_ok());
        debug_assert!(check_values("north", &north_m_s, alt_m.len()).is_ok());
        let slope_east_1_s = monotone_slopes(&alt_m, &east_m_s);
        let slope_north_1_s = monotone_slopes(&alt_m, &north_m_s);
        Self { alt_m, east_m_s, north_m_s, slope_east_1_s, slope_north_1_s }
    }

    /// The calm profile: zero wind at every altitude.
    pub fn zero() -> Self {
        Self {
            alt_m: vec![0.0, 1.0],
            east_m_s: vec![0.0; 2],
            north_m_s: vec![0.0; 2],
            slope_east_1_s: vec![0.0; 2],
            slope_north_1_s: vec![0.0; 2],
        }
    }

    /// The altitude grid (m).
    pub fn alt_m(&self) -> &[f64] {
        &self.alt_m
    }

    /// East components at the grid altitudes (m/s).
    pub fn east_m_s(&self) -> &[f64] {
        &self.east_m_s
    }

    /// North components at the grid altitudes (m/s).
    pub fn north_m_s(&self) -> &[f64] {
        &self.north_m_s
    }

    /// Highest grid altitude (m); the wind is constant above it.
    pub fn top_alt_m(&self) -> f64 {
        self.alt_m[self.alt_m.len() - 1]
    }

    /// `true` when every tabulated component is exactly zero.
    pub fn is_calm(&self) -> bool {
        self.east_m_s.iter().chain(&self.north_m_s).all(|&w| w == 0.0)
    }

    /// Horizontal wind and its altitude derivative at `alt_m` (m).
    ///
    /// Below the first and above the last grid altitude the end value is held and the derivative
    /// is zero (continuous with the zero end-node slopes). A NaN altitude gives NaN components.
    pub fn at_alt(&self, alt_m: f64) -> HorizontalWind {
        if alt_m.is_nan() {
            return HorizontalWind {
                east_m_s: f64::NAN,
                north_m_s: f64::NAN,
                d_east_d_alt_1_s: f64::NAN,
                d_north_d_alt_1_s: f64::NAN,
            };
        }
        let n = self.alt_m.len();
        let held = |i: usize| HorizontalWind {
            east_m_s: self.east_m_s[i],
            north_m_s: self.north_m_s[i],
            d_east_d_alt_1_s: 0.0,
            d_north_d_alt_1_s: 0.0,
        };
        if alt_m <= self.alt_m[0] {
            return held(0);
        }
        if alt_m >= self.alt_m[n - 1] {
            return held(n - 1);
        }
        // First node strictly above alt_m is at index `hi` (1 ≤ hi ≤ n − 1).
        let hi = self.alt_m.partition_point(|&z| z <= alt_m);
        let lo = hi - 1;
        let h = self.alt_m[hi] - self.alt_m[lo];
        let t = (alt_m - self.alt_m[lo]) / h;
        let (east_m_s, d_east_d_alt_1_s) = hermite(
            t,
            h,
            self.east_m_s[lo],
            self.east_m_s[hi],
            self.slope_east_1_s[lo],
            self.slope_east_1_s[hi],
        );
        let (north_m_s, d_north_d_alt_1_s) = hermite(
            t,
            h,
            self.north_m_s[lo],
            self.north_m_s[hi],
            self.slope_north_1_s[lo],
            self.slope_north_1_s[hi],
        );
        HorizontalWind { east_m_s, north_m_s, d_east_d_alt_1_s, d_north_d_alt_1_s }
    }
}

/// Cubic Hermite value and x-derivative on one interval of width `h` at `t ∈ [0, 1]`.
fn hermite(t: f64, h: f64, y0: f64, y1: f64, m0: f64, m1: f64) -> (f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    let value = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * h * m0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * h * m1;
    let deriv = ((6.0 * t2 - 6.0 * t) * (y0 - y1)
        + (3.0 * t2 - 4.0 * t + 1.0) * h * m0
        + (3.0 * t2 - 2.0 * t) * h * m1)
        / h;
    (value, deriv)
}

/// Monotone node slopes: zero at the ends and where the data has a local extremum, the
/// Fritsch–Butland weighted harmonic mean of the adjacent secants elsewhere (Fritsch & Carlson
/// 1980 conditions hold, so each interval is monotone when its data is).
fn monotone_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; n];
    for k in 1..n - 1 {
        let h0 = x[k] - x[k - 1];
        let h1 = x[k + 1] - x[k];
        let d0 = (y[k] - y[k - 1]) / h0;
        let d1 = (y[k + 1] - y[k]) / h1;
        if d0 * d1 > 0.0 {
            let w0 = 2.0 * h1 + h0;
            let w1 = h1 + 2.0 * h0;
            m[k] = (w0 + w1) / (w0 / d0 + w1 / d1);
        }
    }
    m
}

fn validate_axis(alt_m: &[f64]) -> Result<(), ModelError> {
    const QUANTITY: &str = "wind profile altitude grid (m)";
    if alt_m.len() < 2 {
        return Err(ModelError::TooFewPoints { quantity: QUANTITY, min: 2, got: alt_m.len() });
    }
    if let Some(&z) = alt_m.iter().find(|z| !z.is_finite()) {
        return Err(ModelError::NotFinite { quantity: QUANTITY, value: z });
    }
    if let Some(i) = (1..alt_m.len()).find(|&i| alt_m[i] <= alt_m[i - 1]) {
        return Err(ModelError::NonMonotoneAxis {
            quantity: QUANTITY,
            index: i,
            previous: alt_m[i - 1],
            value: alt_m[i],
        });
    }
    Ok(())
}

fn check_values(quantity: &'static str, values: &[f64], expected: usize) -> Result<(), ModelError> {
    if values.len() != expected {
        return Err(ModelError::ShapeMismatch { quantity, expected, got: values.len() });
    }
    if let Some(&v) = values.iter().find(|v| !v.is_finite()) {
        return Err(ModelError::NotFinite { quantity, value: v });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Central-difference step for the derivative check (m): small against the 100 m cells,
    /// large against rounding (truncation error ~ h² |w'''| ≈ 1e-6 m/s²).
    const FD_STEP_M: f64 = 0.01;
    /// Agreement of analytic and central-difference derivative (1/s).
    const FD_TOL_1_S: f64 = 1e-6;

    fn sample_profile() -> WindProfile {
        let alt: Vec<f64> =
            (0..40).map(|i| 100.0 * f64::from(i) + 7.0 * f64::from(i % 3)).collect();
        let east = alt.iter().map(|z| 10.0 * (z / 700.0).sin() + z / 200.0).collect();
        let north = alt.iter().map(|z| 5.0 * (z / 300.0).cos()).collect();
        WindProfile::from_east_north(alt, east, north).unwrap()
    }

    #[test]
    fn interpolation_reproduces_grid_values() {
        let p = sample_profile();
        for (i, &z) in p.alt_m().iter().enumerate() {
            let w = p.at_alt(z);
            assert_eq!(w.east_m_s, p.east_m_s()[i], "east at node {i}");
            assert_eq!(w.north_m_s, p.north_m_s()[i], "north at node {i}");
        }
    }

    #[test]
    fn held_constant_outside_grid_and_continuous_at_ends() {
        let p = sample_profile();
        let top = p.top_alt_m();
        let above = p.at_alt(top + 5000.0);
        let just_below = p.at_alt(top - 1e-6);
        assert_eq!(above.east_m_s, *p.east_m_s().last().unwrap());
        assert_eq!(above.d_east_d_alt_1_s, 0.0);
        assert!(just_below.d_east_d_alt_1_s.abs() < 1e-6, "C¹ at the top: {just_below:?}");
        assert_eq!(p.at_alt(-100.0).north_m_s, p.north_m_s()[0]);
    }

    #[test]
    fn speed_direction_convention_from_west_is_eastward() {
        let p = WindProfile::from_speed_direction(
            vec![0.0, 1000.0],
            &[10.0, 20.0],
            &[1.5 * std::f64::consts::PI, std::f64::consts::PI],
        )
        .unwrap();
        approx::assert_abs_diff_eq!(p.east_m_s()[0], 10.0, epsilon = 1e-12);
        approx::assert_abs_diff_eq!(p.north_m_s()[0], 0.0, epsilon = 1e-12);
        // From the south (π) blows toward the north.
        approx::assert_abs_diff_eq!(p.north_m_s()[1], 20.0, epsilon = 1e-12);
    }

    #[test]
    fn validation_rejects_bad_input() {
        assert!(matches!(
            WindProfile::from_east_north(vec![0.0, 0.0], vec![1.0; 2], vec![1.0; 2]),
            Err(ModelError::NonMonotoneAxis { index: 1, .. })
        ));
        assert!(matches!(
            WindProfile::from_east_north(vec![0.0], vec![1.0], vec![1.0]),
            Err(ModelError::TooFewPoints { .. })
        ));
        assert!(matches!(
            WindProfile::from_east_north(vec![0.0, 1.0], vec![1.0; 3], vec![1.0; 2]),
            Err(ModelError::ShapeMismatch { expected: 2, got: 3, .. })
        ));
        assert!(matches!(
            WindProfile::from_east_north(vec![0.0, 1.0], vec![1.0, f64::NAN], vec![1.0; 2]),
            Err(ModelError::NotFinite { .. })
        ));
        assert!(matches!(
            WindProfile::from_speed_direction(vec![0.0, 1.0], &[1.0, -1.0], &[0.0; 2]),
            Err(ModelError::OutOfRange { .. })
        ));
    }

    #[test]
    fn zero_profile_is_calm_everywhere() {
        let p = WindProfile::zero();
        assert!(p.is_calm());
        for z in [-10.0, 0.0, 0.5, 3.0e4, 1.0e6] {
            let w = p.at_alt(z);
            assert_eq!((w.east_m_s, w.north_m_s, w.d_east_d_alt_1_s), (0.0, 0.0, 0.0));
        }
    }

    #[test]
    fn monotone_data_gives_no_overshoot() {
        let p = WindProfile::from_east_north(
            vec![0.0, 100.0, 200.0, 300.0],
            vec![0.0, 0.0, 10.0, 10.0],
            vec![0.0; 4],
        )
        .unwrap();
        for i in 0..=300 {
            let w = p.at_alt(f64::from(i));
            assert!((-1e-12..=10.0 + 1e-12).contains(&w.east_m_s), "overshoot at {i} m: {w:?}");
        }
    }

    proptest! {
        #[test]
        fn derivative_matches_central_difference(alt in 0.0f64..3950.0) {
            let p = sample_profile();
            let w = p.at_alt(alt);
            let up = p.at_alt(alt + FD_STEP_M);
            let dn = p.at_alt(alt - FD_STEP_M);
            let fd_e = (up.east_m_s - dn.east_m_s) / (2.0 * FD_STEP_M);
            let fd_n = (up.north_m_s - dn.north_m_s) / (2.0 * FD_STEP_M);
            prop_assert!((w.d_east_d_alt_1_s - fd_e).abs() < FD_TOL_1_S,
                "east: analytic {} fd {}", w.d_east_d_alt_1_s, fd_e);
            prop_assert!((w.d_north_d_alt_1_s - fd_n).abs() < FD_TOL_1_S,
                "north: analytic {} fd {}", w.d_north_d_alt_1_s, fd_n);
        }
    }
}
