//! Parameters of the density/pressure dispersion model, their validation and the KSC-February
//! defaults of data note `environment-and-vehicles.md` §5.5.

use crate::ModelError;
use crate::atmosphere::interp::Pchip;

/// Largest number of grid points of one small-scale profile (memory bound of the validation).
const MAX_GRID_POINTS: f64 = 1.0e6;

/// All parameters of [`DensityPerturbation`](super::DensityPerturbation) and
/// [`DispersedAtmosphere`](super::DispersedAtmosphere). Plain fields; [`validate`](Self::validate)
/// states each range, and every constructor that takes the struct calls it.
#[derive(Debug, Clone, PartialEq)]
pub struct DensityDispersionParams {
    /// Geometric altitudes of the σ table (m).
    /// ```text
    /// finite, strictly increasing, at least 2 entries, same length as sigma_density_rel
    /// ```
    pub sigma_alt_m: Vec<f64>,
    /// 1-σ relative density dispersion at `sigma_alt_m` (fraction, 0.02 = 2 %); interpolated by a
    /// monotone C¹ cubic, held constant below the first and above the last altitude.
    /// ```text
    /// 0 ≤ σ ≤ 0.5
    /// ```
    pub sigma_density_rel: Vec<f64>,
    /// Geometric altitude of the isopycnic level z_iso (m), where the large-scale part changes sign.
    /// ```text
    /// finite
    /// ```
    pub isopycnic_alt_m: f64,
    /// Width w of the sign change s(z) = tanh((z − z_iso)/w) (m).
    /// ```text
    /// finite, > 0
    /// ```
    pub isopycnic_transition_m: f64,
    /// Weight c₁ of the profile-wide large-scale draw; c₂ = √(1 − c₁²) is the small-scale weight.
    /// ```text
    /// 0 ≤ c1 < 1   (c1 = 1 leaves no variability at z_iso and the normalisation undefined)
    /// ```
    pub large_scale_weight: f64,
    /// Correlation length L of the small-scale Gaussian process, exp(−Δz²/(2L²)) (m).
    /// ```text
    /// finite, > 0
    /// ```
    pub correlation_length_m: f64,
    /// Ratio k = δ_p/δ of relative pressure to relative density perturbation.
    /// ```text
    /// 0 ≤ k ≤ 1
    /// ```
    pub pressure_to_density_ratio: f64,
    /// Spacing of the grid on which the small-scale process is drawn (m).
    /// ```text
    /// > 0 and ≤ correlation_length_m / 4   (the convolution kernel must be resolved)
    /// ```
    pub grid_spacing_m: f64,
    /// Lowest altitude of the small-scale grid (m); ξ₂ is constant below.
    /// ```text
    /// finite, < profile_top_m, at most 1e6 grid points up to profile_top_m
    /// ```
    pub profile_bottom_m: f64,
    /// Highest altitude of the small-scale grid (m); ξ₂ is constant above.
    /// ```text
    /// finite, > profile_bottom_m
    /// ```
    pub profile_top_m: f64,
}

fn finite(quantity: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() { Ok(value) } else { Err(ModelError::NotFinite { quantity, value }) }
}

fn in_range(
    quantity: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), ModelError> {
    finite(quantity, value)?;
    if ok { Ok(()) } else { Err(ModelError::OutOfRange { quantity, value, allowed }) }
}

impl DensityDispersionParams {
    /// KSC, February, about USSA76: data note §5.5 \[E\].
    ///
    /// - σ table: the note's recommended 1-σ (%) 2.0, 1.5, 1.0, 0.7, 1.2, 2.0, 2.5, 2.5, 2.0, 2.5,
    ///   3.0, 4.0, 5.0, 7.0, 9.0, 11 at 0, 2, 5, 8, 10, 12, 14, 16, 20, 25, 30, 40, 50, 60, 70,
    ///   80 km; "90+: 12–15 %" is taken as 12 % at 90 km rising to 15 % at 120 km, constant above.
    /// - Isopycnic level 8.5 km ("at KSC take ~8–9 km"), sign change over w = 2 km \[E\].
    /// - c₁ = 0.6 ("c₁ ~ 0.6"), L = 5 km ("L ~ 5 km").
    /// - δ_p = 0.5 δ \[E\] (module doc).
    /// - Small-scale grid: 500 m (L/10) from −5 km (USSA76's floor) to 200 km.
    pub fn ksc_february() -> Self {
        let table_km_pct: [(f64, f64); 18] = [
            (0.0, 2.0),
            (2.0, 1.5),
            (5.0, 1.0),
            (8.0, 0.7),
            (10.0, 1.2),
            (12.0, 2.0),
            (14.0, 2.5),
            (16.0, 2.5),
            (20.0, 2.0),
            (25.0, 2.5),
            (30.0, 3.0),
            (40.0, 4.0),
            (50.0, 5.0),
            (60.0, 7.0),
            (70.0, 9.0),
            (80.0, 11.0),
            (90.0, 12.0),
            (120.0, 15.0),
        ];
        Self {
            sigma_alt_m: table_km_pct.iter().map(|r| r.0 * 1e3).collect(),
            sigma_density_rel: table_km_pct.iter().map(|r| r.1 * 1e-2).collect(),
            isopycnic_alt_m: 8_500.0,
            isopycnic_transition_m: 2_000.0,
            large_scale_weight: 0.6,
            correlation_length_m: 5_000.0,
            pressure_to_density_ratio: 0.5,
            grid_spacing_m: 500.0,
            profile_bottom_m: -5_000.0,
            profile_top_m: 200_000.0,
        }
    }

    /// Checks every field against the range in its doc.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.sigma_interpolant()?;
        for &s in &self.sigma_density_rel {
            in_range(
                "density dispersion sigma (fraction)",
                s,
                (0.0..=0.5).contains(&s),
                "0 ≤ σ ≤ 0.5",
            )?;
        }
        finite("isopycnic altitude (m)", self.isopycnic_alt_m)?;
        let w = self.isopycnic_transition_m;
        in_range("isopycnic transition width (m)", w, w > 0.0, "> 0")?;
        let c1 = self.large_scale_weight;
        in_range("large-scale weight c1", c1, (0.0..1.0).contains(&c1), "0 ≤ c1 < 1")?;
        let l = self.correlation_length_m;
        in_range("small-scale correlation length (m)", l, l > 0.0, "> 0")?;
        let k = self.pressure_to_density_ratio;
        in_range(
            "pressure-to-density perturbation ratio",
            k,
            (0.0..=1.0).contains(&k),
            "0 ≤ k ≤ 1",
        )?;
        let dz = self.grid_spacing_m;
        in_range("small-scale grid spacing (m)", dz, dz > 0.0, "> 0")?;
        if dz > 0.25 * l {
            return Err(ModelError::Inconsistent {
                quantity: "small-scale grid spacing (m)",
                reason: format!(
                    "{dz} m does not resolve the correlation length {l} m (need ≤ L/4)"
                ),
            });
        }
        let (lo, hi) = (self.profile_bottom_m, self.profile_top_m);
        finite("small-scale profile bottom (m)", lo)?;
        finite("small-scale profile top (m)", hi)?;
        if hi <= lo {
            return Err(ModelError::Inconsistent {
                quantity: "small-scale profile altitudes (m)",
                reason: format!("top {hi} m must be above bottom {lo} m"),
            });
        }
        if (hi - lo) / dz > MAX_GRID_POINTS {
            return Err(ModelError::Inconsistent {
                quantity: "small-scale grid",
                reason: format!(
                    "({hi} − {lo}) m / {dz} m exceeds {MAX_GRID_POINTS} points; widen the spacing"
                ),
            });
        }
        Ok(())
    }

    /// The C¹ interpolant of the σ table (validates the table axis).
    pub(crate) fn sigma_interpolant(&self) -> Result<Pchip, ModelError> {
        Pchip::new(
            "density dispersion sigma table (altitude m)",
            self.sigma_alt_m.clone(),
            self.sigma_density_rel.clone(),
        )
    }

    /// Small-scale weight c₂ = √(1 − c₁²).
    pub(crate) fn small_scale_weight(&self) -> f64 {
        (1.0 - self.large_scale_weight.powi(2)).sqrt()
    }

    /// Sign-change function s(z) and ds/dz (1/m).
    pub(crate) fn sign_change(&self, z_m: f64) -> (f64, f64) {
        let s = ((z_m - self.isopycnic_alt_m) / self.isopycnic_transition_m).tanh();
        (s, (1.0 - s * s) / self.isopycnic_transition_m)
    }

    /// The interpolated 1-σ relative density dispersion at `z_m` (builds the interpolant; for
    /// tests and reports, not for inner loops).
    pub fn sigma_density_rel_at(&self, z_m: f64) -> Result<f64, ModelError> {
        self.validate()?;
        Ok(self.sigma_interpolant()?.eval(z_m).0)
    }

    /// Model correlation of δ(z₁) and δ(z₂) over the ensemble of profiles:
    /// [c₁² s(z₁)s(z₂) + c₂² exp(−(z₁−z₂)²/(2L²))] / (n(z₁) n(z₂)). The grid draw reproduces the
    /// squared-exponential factor up to the kernel truncation and interpolation (< 1e-3).
    pub fn model_correlation(&self, z1_m: f64, z2_m: f64) -> Result<f64, ModelError> {
        self.validate()?;
        let c1 = self.large_scale_weight;
        let c2 = self.small_scale_weight();
        let (s1, _) = self.sign_change(z1_m);
        let (s2, _) = self.sign_change(z2_m);
        let d = (z1_m - z2_m) / self.correlation_length_m;
        let n1 = (c1 * c1 * s1 * s1 + c2 * c2).sqrt();
        let n2 = (c1 * c1 * s2 * s2 + c2 * c2).sqrt();
        Ok((c1 * c1 * s1 * s2 + c2 * c2 * (-0.5 * d * d).exp()) / (n1 * n2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_cite_the_note() {
        let p = DensityDispersionParams::ksc_february();
        p.validate().unwrap();
        // Table values of data note §5.5 at its own altitudes.
        for (z, sigma) in [(8e3, 0.007), (60e3, 0.07), (-1e3, 0.02), (500e3, 0.15)] {
            assert!((p.sigma_density_rel_at(z).unwrap() - sigma).abs() < 1e-15, "z={z}");
        }
        // Interpolated values stay between the neighbours (monotone interpolation).
        let s = p.sigma_density_rel_at(9e3).unwrap();
        assert!(s > 0.007 && s < 0.012);
        assert!((p.model_correlation(3e4, 3e4).unwrap() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn each_invalid_field_is_reported() {
        let base = DensityDispersionParams::ksc_february();
        let cases: Vec<(&str, DensityDispersionParams)> = vec![
            (
                "sigma",
                DensityDispersionParams {
                    sigma_density_rel: {
                        let mut v = base.sigma_density_rel.clone();
                        v[3] = -0.01;
                        v
                    },
                    ..base.clone()
                },
            ),
            (
                "sigma big",
                DensityDispersionParams {
                    sigma_density_rel: {
                        let mut v = base.sigma_density_rel.clone();
                        v[3] = 0.9;
                        v
                    },
                    ..base.clone()
                },
            ),
            ("shape", DensityDispersionParams { sigma_density_rel: vec![0.01; 3], ..base.clone() }),
            (
                "axis",
                DensityDispersionParams {
                    sigma_alt_m: {
                        let mut v = base.sigma_alt_m.clone();
                        v.swap(2, 3);
                        v
                    },
                    ..base.clone()
                },
            ),
            ("c1", DensityDispersionParams { large_scale_weight: 1.0, ..base.clone() }),
            ("L", DensityDispersionParams { correlation_length_m: 0.0, ..base.clone() }),
            ("k", DensityDispersionParams { pressure_to_density_ratio: 1.5, ..base.clone() }),
            ("w", DensityDispersionParams { isopycnic_transition_m: f64::NAN, ..base.clone() }),
            ("z_iso", DensityDispersionParams { isopycnic_alt_m: f64::INFINITY, ..base.clone() }),
            ("dz", DensityDispersionParams { grid_spacing_m: 2_000.0, ..base.clone() }),
            ("dz0", DensityDispersionParams { grid_spacing_m: 0.0, ..base.clone() }),
            ("top", DensityDispersionParams { profile_top_m: -6_000.0, ..base.clone() }),
            ("points", DensityDispersionParams { grid_spacing_m: 1e-3, ..base.clone() }),
        ];
        for (name, p) in cases {
            assert!(p.validate().is_err(), "{name} accepted");
        }
        assert!(matches!(
            DensityDispersionParams { large_scale_weight: 1.0, ..base.clone() }.validate(),
            Err(ModelError::OutOfRange { value, .. }) if value == 1.0
        ));
    }
}
