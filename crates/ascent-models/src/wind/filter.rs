//! Zero-phase Martin–Graham low-pass filter for uniformly sampled profiles (the "smoothed"
//! design profile of the data note §5.4 step 4; DOLILU uses Martin–Graham filtering, §5.1).
//!
//! Frequency response (spatial frequency f = 1/λ):
//! ```text
//! H(f) = 1                                   f ≤ f_c  (λ ≥ pass wavelength)
//!      = ½[1 + cos(π (f − f_c)/(f_t − f_c))]  f_c < f < f_t
//!      = 0                                   f ≥ f_t  (λ ≤ stop wavelength)
//! ```
//! The symmetric weights are `h_n = Δz · 2∫₀^{f_t} H(f) cos(2π f n Δz) df` (evaluated by Simpson
//! quadrature instead of the closed form, which has removable singularities), truncated at
//! `|n Δz| ≤ 3/(f_t − f_c)` and normalised to unit DC gain. Ends are handled by odd (point)
//! reflection about the end samples, `x(−n) = 2x(0) − x(n)`: linear trends pass unchanged up to the
//! ends and the end values are kept (an even reflection biases a sloping mean profile, e.g. the
//! 4 m/s per km rise of the mean wind above the surface).

/// Simpson intervals for the weight integrals (the integrand is smooth; 2000 intervals give
/// ~1e-12 accuracy on the weights).
const SIMPSON_INTERVALS: usize = 2000;

/// A symmetric FIR low-pass filter.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MartinGraham {
    /// `h_0, h_1, …, h_M` (the filter is symmetric).
    half_weights: Vec<f64>,
}

impl MartinGraham {
    /// Filter for spacing `dz_m`, passing wavelengths ≥ `pass_wavelength_m` and removing
    /// wavelengths ≤ `stop_wavelength_m` (caller guarantees `2 dz < stop < pass`).
    pub(super) fn new(dz_m: f64, pass_wavelength_m: f64, stop_wavelength_m: f64) -> Self {
        let f_c = 1.0 / pass_wavelength_m;
        let f_t = 1.0 / stop_wavelength_m;
        let m = (3.0 / ((f_t - f_c) * dz_m)).ceil() as usize;
        let response = |f: f64| {
            if f <= f_c {
                1.0
            } else if f >= f_t {
                0.0
            } else {
                0.5 * (1.0 + (std::f64::consts::PI * (f - f_c) / (f_t - f_c)).cos())
            }
        };
        let df = f_t / SIMPSON_INTERVALS as f64;
        let mut half_weights: Vec<f64> = (0..=m)
            .map(|n| {
                let x = n as f64 * dz_m;
                let g = |f: f64| response(f) * (std::f64::consts::TAU * f * x).cos();
                let mut s = g(0.0) + g(f_t);
                for i in 1..SIMPSON_INTERVALS {
                    let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                    s += w * g(df * i as f64);
                }
                2.0 * dz_m * s * df / 3.0
            })
            .collect();
        let dc: f64 = half_weights[0] + 2.0 * half_weights[1..].iter().sum::<f64>();
        for h in &mut half_weights {
            *h /= dc;
        }
        Self { half_weights }
    }

    /// Amplitude response at wavelength `wavelength_m` for spacing `dz_m`.
    #[cfg(test)]
    pub(super) fn gain(&self, wavelength_m: f64, dz_m: f64) -> f64 {
        let k = std::f64::consts::TAU / wavelength_m;
        self.half_weights[0]
            + 2.0
                * self.half_weights[1..]
                    .iter()
                    .enumerate()
                    .map(|(i, h)| h * (k * dz_m * (i + 1) as f64).cos())
                    .sum::<f64>()
    }

    /// Filtered copy of `x`, with odd reflection about the first and last samples.
    pub(super) fn apply(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let last = n - 1;
        // Samples beyond one kernel length from the ends are never needed twice over: reflect
        // once, and clamp (holding the reflected end value) if the kernel is longer than x.
        let at = |i: isize| -> f64 {
            if i < 0 {
                let j = ((-i) as usize).min(last);
                2.0 * x[0] - x[j]
            } else if i as usize > last {
                let j = (i as usize - last).min(last);
                2.0 * x[last] - x[last - j]
            } else {
                x[i as usize]
            }
        };
        (0..n as isize)
            .map(|i| {
                let mut s = self.half_weights[0] * x[i as usize];
                for (m, h) in self.half_weights.iter().enumerate().skip(1) {
                    let m = m as isize;
                    s += h * (at(i - m) + at(i + m));
                }
                s
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pass-band and stop-band ripple allowed by the truncated kernel.
    const RIPPLE: f64 = 0.01;

    #[test]
    fn response_passes_long_and_removes_short_wavelengths() {
        let f = MartinGraham::new(100.0, 3000.0, 1500.0);
        for lambda in [3000.0, 5000.0, 20_000.0] {
            assert!(
                (f.gain(lambda, 100.0) - 1.0).abs() < RIPPLE,
                "λ = {lambda}: {}",
                f.gain(lambda, 100.0)
            );
        }
        for lambda in [1500.0, 1000.0, 300.0] {
            assert!(
                f.gain(lambda, 100.0).abs() < RIPPLE,
                "λ = {lambda}: {}",
                f.gain(lambda, 100.0)
            );
        }
        // Half amplitude at the centre of the raised-cosine band, f = (f_c + f_t)/2 → λ = 2 km.
        assert!((f.gain(2000.0, 100.0) - 0.5).abs() < RIPPLE);
    }

    #[test]
    fn constant_and_linear_profiles_are_kept_up_to_the_ends() {
        let f = MartinGraham::new(100.0, 3000.0, 1500.0);
        let x: Vec<f64> = (0..301).map(|i| 3.0 + 0.01 * f64::from(i)).collect();
        let y = f.apply(&x);
        for i in 0..301 {
            assert!(
                (y[i] - x[i]).abs() < 1e-9,
                "linear trend changed at {i}: {} vs {}",
                y[i],
                x[i]
            );
        }
        let c = f.apply(&[5.0; 50]);
        assert!(c.iter().all(|v| (v - 5.0).abs() < 1e-12));
    }
}
