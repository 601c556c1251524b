//! The U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562) from −5 km to 1000 km, with analytic
//! altitude derivatives: the seven-layer lapse-rate model below 86 km (this file) and the UASA2000
//! spline above (`upper.rs`).
//!
//! # Below 86 km (data note §1.1–§1.3)
//!
//! Molecular-scale temperature T_M is piecewise linear in geopotential height
//! H = r₀Z/(r₀ + Z). With the hydrostatic constant GMR = g₀M₀/R*:
//!
//! ```text
//! T_M = T_b + L_b (H − H_b)
//! p   = p_b (T_b/T_M)^(GMR/L_b)          (L_b ≠ 0)      p = p_b exp(−GMR (H − H_b)/T_b)   (L_b = 0)
//! ρ   = p M₀/(R* T_M),   V_s = sqrt(γ R* T_M/M₀),   T = T_M · (M/M₀)   (M/M₀ ≠ 1 only for 80–86 km)
//! ```
//!
//! and the derivatives (exact, from the same formulas):
//!
//! ```text
//! dH/dZ = (r₀/(r₀ + Z))²,   dp/dZ = −GMR p/T_M · dH/dZ   (hydrostatic equation, ρ g(Z) = −dp/dZ)
//! dρ/dZ = ρ (dp/dZ / p − L_b/T_M · dH/dZ),    dV_s/dZ = V_s L_b/(2 T_M) · dH/dZ.
//! ```
//!
//! **dρ/dZ and dV_s/dZ jump at the layer bases** (11, 20, 32, 47, 51, 71 km geopotential) because
//! the lapse rate L_b changes there (and at 86 km, see `upper.rs`): that is the standard's
//! physics, not a numerical artefact.
//! p and dp/dZ are continuous everywhere.
//!
//! # Outside the standard's range
//!
//! - Below −5 km (the standard's lower limit) the state is frozen at its −5 km value, with zero
//!   derivatives (consistent with the constant values).
//! - Above 1000 km: see `upper.rs` (ln p, ln ρ continue linearly with their 1000 km slopes,
//!   temperature and speed of sound are frozen).

use super::upper::UpperAtmosphere;
use super::{Atmosphere, AtmosphereSample};

/// USSA76 universal gas constant R* (J/(kmol·K)); the standard's value, not CODATA's 8314.462.
pub const R_STAR_J_KMOL_K: f64 = 8314.32;
/// USSA76 sea-level mean molar mass M₀ (kg/kmol).
pub const M0_KG_KMOL: f64 = 28.9644;
/// USSA76 standard gravity g₀ (m/s²), also the geopotential unit.
pub const US76_G0_M_S2: f64 = 9.80665;
/// USSA76 effective Earth radius r₀ (m), used only for the H ↔ Z conversion and g(Z).
pub const US76_R0_M: f64 = 6_356_766.0;
/// Ratio of specific heats of air γ used by USSA76 for the speed of sound.
pub const GAMMA_AIR: f64 = 1.40;
/// Lower limit of USSA76 (geometric, m); the model is frozen below.
pub const US76_MIN_ALT_M: f64 = -5_000.0;
/// Upper limit of USSA76 (geometric, m); an exponential tail continues above.
pub const US76_MAX_ALT_M: f64 = 1_000_000.0;
/// Geometric altitude where the lapse-rate model hands over to the UASA2000 spline (m).
pub(crate) const Z7_M: f64 = 86_000.0;

/// Hydrostatic constant GMR = g₀M₀/R* (K/m).
const GMR_K_M: f64 = US76_G0_M_S2 * M0_KG_KMOL / R_STAR_J_KMOL_K;
/// Sea-level temperature and pressure (K, Pa).
const T0_K: f64 = 288.15;
const P0_PA: f64 = 101_325.0;
/// Layer bases H_b (geopotential m') and lapse rates L_b (K/m'), data note §1.2.
const LAYER_BASE_H_M: [f64; 7] = [0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0];
const LAYER_LAPSE_K_M: [f64; 7] = [-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3];
/// M/M₀ on 80–86 km every 0.5 km, USSA76 Table 8 (data note §1.3).
const MOLAR_RATIO: [f64; 13] = [
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786,
    0.999741, 0.999694, 0.999641, 0.999579,
];
const MOLAR_RATIO_START_M: f64 = 80_000.0;
const MOLAR_RATIO_STEP_M: f64 = 500.0;

/// Geopotential altitude H (m') of geometric altitude `z_m` (m), USSA76 r₀.
pub fn geopotential_alt_m(z_m: f64) -> f64 {
    US76_R0_M * z_m / (US76_R0_M + z_m)
}

/// Geometric altitude Z (m) of geopotential altitude `h_m` (m'), USSA76 r₀.
pub fn geometric_alt_m(h_m: f64) -> f64 {
    US76_R0_M * h_m / (US76_R0_M - h_m)
}

/// One lapse-rate layer, with its base state computed from the layers below.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Layer {
    base_h_m: f64,
    lapse_k_m: f64,
    base_t_k: f64,
    base_p_pa: f64,
}

impl Layer {
    /// (T_M, p) at geopotential height `h_m` inside or beyond this layer's base.
    fn state(&self, h_m: f64) -> (f64, f64) {
        let dh = h_m - self.base_h_m;
        if self.lapse_k_m == 0.0 {
            (self.base_t_k, self.base_p_pa * (-GMR_K_M * dh / self.base_t_k).exp())
        } else {
            let t = self.base_t_k + self.lapse_k_m * dh;
            (t, self.base_p_pa * (self.base_t_k / t).powf(GMR_K_M / self.lapse_k_m))
        }
    }
}

/// U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), −5 km to 1000 km geometric altitude, with
/// analytic derivatives dρ/dh, dp/dh, dV_s/dh.
///
/// - **Below 86 km:** the seven-layer lapse-rate model in geopotential height with the USSA76
///   constants ([`R_STAR_J_KMOL_K`], [`M0_KG_KMOL`], [`US76_G0_M_S2`], [`US76_R0_M`]); the
///   reported temperature is kinetic (T_M·M/M₀, USSA76 Table 8 on 80–86 km); ρ and V_s use T_M.
///   dp/dh is continuous, but **dρ/dh and dV_s/dh jump at the layer bases** (11, 20, 32, 47, 51,
///   71 km geopotential) because the lapse rate changes there: that is the standard's physics.
/// - **86–1000 km:** Pietrobon's UASA2000: natural cubic splines of ln p and ln ρ through the 16
///   USSA76 levels, started at 86 km from the layer model's values with the hydrostatic slope
///   (p is C¹ across 86 km; dρ/dh jumps there by 6.2 %, like at the lower layer bases, because
///   T_M goes from −2 K/km to isothermal); kinetic T from the standard's segment formulas.
///   Within 4 % of the dense USSA76 table between knots (worst ρ 3.2 % at 105–110 km).
/// - **Speed of sound:** below 86 km the standard's √(γR*T_M/M₀); above 86 km, where the standard
///   defines none (data note §1.4), √(γ p/ρ) with the model's own p and ρ (γ = 1.4): continuous
///   at 86 km, smooth above, ≈ 1.7 km/s at 1000 km where p/ρ reflects the light thermosphere gas.
///   Aerodynamics is negligible there (q < 1 Pa above ~100 km).
/// - **Outside the standard:** below −5 km the state is frozen at −5 km with zero derivatives;
///   above 1000 km ln p and ln ρ continue linearly with their 1000 km slopes (exponential tail
///   with the last scale heights), T and V_s are frozen with zero derivative. Never panics for
///   any finite altitude; a NaN altitude gives NaN fields.
#[derive(Debug, Clone, PartialEq)]
pub struct Us76 {
    layers: [Layer; 7],
    upper: UpperAtmosphere,
}

impl Default for Us76 {
    fn default() -> Self {
        Self::new()
    }
}

impl Us76 {
    /// Builds the model: base temperatures and pressures of the seven layers by marching the
    /// layer formulas upward from sea level (they agree with PDAS to every digit, data note §1.2),
    /// then the UASA2000 spline started from the layer model's state at 86 km. No inputs, so
    /// nothing to validate.
    pub fn new() -> Self {
        let mut layers =
            [Layer { base_h_m: 0.0, lapse_k_m: 0.0, base_t_k: T0_K, base_p_pa: P0_PA }; 7];
        for b in 0..7 {
            layers[b].base_h_m = LAYER_BASE_H_M[b];
            layers[b].lapse_k_m = LAYER_LAPSE_K_M[b];
            if b > 0 {
                let (t, p) = layers[b - 1].state(LAYER_BASE_H_M[b]);
                layers[b].base_t_k = t;
                layers[b].base_p_pa = p;
            }
        }
        let upper = UpperAtmosphere::new(&lower_sample(&layers, Z7_M));
        Self { layers, upper }
    }

    /// The layer model (valid for −5 km ≤ Z ≤ 86 km; evaluated as is outside).
    pub(crate) fn lower(&self, z_m: f64) -> AtmosphereSample {
        lower_sample(&self.layers, z_m)
    }
}

/// The layer model at geometric altitude `z_m` for the given layer table.
fn lower_sample(layers: &[Layer; 7], z_m: f64) -> AtmosphereSample {
    let h = geopotential_alt_m(z_m);
    let dh_dz = (US76_R0_M / (US76_R0_M + z_m)).powi(2);
    let b = layers.iter().rposition(|l| h >= l.base_h_m).unwrap_or(0);
    let layer = &layers[b];
    let (t_m, p) = layer.state(h);
    let rho = p * M0_KG_KMOL / (R_STAR_J_KMOL_K * t_m);
    let a = (GAMMA_AIR * R_STAR_J_KMOL_K * t_m / M0_KG_KMOL).sqrt();
    let dt_dz = layer.lapse_k_m * dh_dz;
    let dp_dz = -GMR_K_M * p / t_m * dh_dz;
    AtmosphereSample {
        temperature_k: t_m * molar_ratio(z_m),
        pressure_pa: p,
        density_kg_m3: rho,
        speed_of_sound_m_s: a,
        d_density_d_alt_kg_m4: rho * (dp_dz / p - dt_dz / t_m),
        d_pressure_d_alt_pa_m: dp_dz,
        d_speed_of_sound_d_alt_1_s: a * dt_dz / (2.0 * t_m),
    }
}

/// M/M₀ at geometric altitude `z_m`: 1 below 80 km, linear in Z through USSA76 Table 8 on 80–86 km.
fn molar_ratio(z_m: f64) -> f64 {
    if z_m <= MOLAR_RATIO_START_M {
        return 1.0;
    }
    let s = (z_m - MOLAR_RATIO_START_M) / MOLAR_RATIO_STEP_M;
    let last = MOLAR_RATIO.len() - 1;
    if s >= last as f64 {
        return MOLAR_RATIO[last];
    }
    // 0 ≤ s < 12 here, so the truncation is in range.
    let i = s.floor() as usize;
    let f = s - i as f64;
    MOLAR_RATIO[i] + f * (MOLAR_RATIO[i + 1] - MOLAR_RATIO[i])
}

impl Atmosphere for Us76 {
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample {
        let z = geometric_alt_m;
        if z < US76_MIN_ALT_M {
            let s = self.lower(US76_MIN_ALT_M);
            return AtmosphereSample {
                d_density_d_alt_kg_m4: 0.0,
                d_pressure_d_alt_pa_m: 0.0,
                d_speed_of_sound_d_alt_1_s: 0.0,
                ..s
            };
        }
        if z < Z7_M { self.lower(z) } else { self.upper.sample(z) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::test_util::check_derivatives;
    use proptest::prelude::*;

    /// Relative tolerance on p and ρ against the note's §1.6 values below 86 km: they were
    /// computed with the same constants and printed to 6 significant digits, so the only
    /// difference is the last-digit rounding (≤ 5e-6 relative).
    const REL_TOL_COMPUTED: f64 = 1e-5;
    /// Absolute tolerance on T (K) and V_s (m/s) against values printed with 3 decimals.
    const ABS_TOL_3_DECIMALS: f64 = 1e-3;
    /// Relative tolerance against the published USSA76 table (5 significant digits, COESA.jl,
    /// rayference): last-digit rounding up to 5e-5 relative (one unit in 1.0000e-4 relative
    /// for leading digit 1 is 1e-4; the tabulated values are also rounded from the
    /// standard's computation).
    const REL_TOL_PUBLISHED_5_DIGITS: f64 = 1e-4;
    /// Absolute tolerance on T and V_s (K, m/s) against published values with 2 decimals.
    const ABS_TOL_2_DECIMALS: f64 = 6e-3;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn layer_boundaries_match_note_table_a() {
        // Data note §1.6 (a) [C]: (H km, T kinetic, p Pa, rho, a) at the layer boundaries.
        let rows: [(f64, f64, f64, f64, f64); 8] = [
            (0.000, 288.150, 101325.0, 1.225, 340.294),
            (11.000, 216.650, 22632.1, 0.363918, 295.070),
            (20.000, 216.650, 5474.89, 0.0880348, 295.070),
            (32.000, 228.650, 868.019, 0.0132250, 303.131),
            (47.000, 270.650, 110.906, 1.42753e-3, 329.799),
            (51.000, 270.650, 66.9389, 8.61605e-4, 329.799),
            (71.000, 214.650, 3.95642, 6.42110e-5, 293.704),
            (84.852, 186.867, 0.373384, 6.95788e-6, 274.096),
        ];
        let atm = Us76::new();
        for (h_km, t, p, rho, a) in rows {
            let z = geometric_alt_m(h_km * 1e3);
            // The top row is H = 84.852 km to 3 decimals, i.e. Z = 86 km within 0.05 m'; evaluate
            // the layer model there (the values are printed for its top).
            let s = atm.lower(z.min(Z7_M));
            assert!(
                (s.temperature_k - t).abs() < ABS_TOL_3_DECIMALS,
                "H={h_km}: T {}",
                s.temperature_k
            );
            assert!(rel(s.pressure_pa, p) < REL_TOL_COMPUTED, "H={h_km}: p {}", s.pressure_pa);
            assert!(
                rel(s.density_kg_m3, rho) < REL_TOL_COMPUTED,
                "H={h_km}: rho {}",
                s.density_kg_m3
            );
            assert!(
                (s.speed_of_sound_m_s - a).abs() < ABS_TOL_3_DECIMALS,
                "H={h_km}: a {}",
                s.speed_of_sound_m_s
            );
        }
    }

    #[test]
    fn geometric_altitudes_match_note_table_b() {
        // Data note §1.6 (b) [C]: (Z km, T kinetic, p Pa, rho, a).
        let rows: [(f64, f64, f64, f64, f64); 21] = [
            (0.0, 288.150, 101325.0, 1.22500, 340.294),
            (1.0, 281.651, 89876.3, 1.11166, 336.435),
            (5.0, 255.676, 54048.3, 0.736428, 320.546),
            (10.0, 223.252, 26499.9, 0.413510, 299.532),
            (11.0, 216.774, 22700.0, 0.364802, 295.154),
            (15.0, 216.650, 12111.8, 0.194755, 295.070),
            (20.0, 216.650, 5529.31, 0.0889099, 295.070),
            (25.0, 221.552, 2549.22, 0.0400839, 298.389),
            (30.0, 226.509, 1197.03, 0.0184102, 301.709),
            (32.0, 228.490, 889.064, 0.0135552, 303.025),
            (40.0, 250.350, 287.144, 3.99568e-3, 317.189),
            (47.0, 269.684, 115.851, 1.49652e-3, 329.210),
            (50.0, 270.650, 79.7791, 1.02688e-3, 329.799),
            (51.0, 270.650, 70.4580, 9.06902e-4, 329.799),
            (60.0, 247.021, 21.9587, 3.09678e-4, 315.074),
            (70.0, 219.585, 5.22090, 8.28286e-5, 297.061),
            (71.0, 216.846, 4.47956, 7.19652e-5, 295.203),
            (75.0, 208.399, 2.38814, 3.99211e-5, 289.396),
            (80.0, 198.639, 1.05247, 1.84580e-5, 282.538),
            (85.0, 188.835, 0.445681, 8.21950e-6, 275.520),
            (86.0, 186.867, 0.373380, 6.95782e-6, 274.096),
        ];
        let atm = Us76::new();
        for (z_km, t, p, rho, a) in rows {
            let s = atm.sample(z_km * 1e3);
            assert!(
                (s.temperature_k - t).abs() < ABS_TOL_3_DECIMALS,
                "Z={z_km}: T {}",
                s.temperature_k
            );
            assert!(rel(s.pressure_pa, p) < REL_TOL_COMPUTED, "Z={z_km}: p {}", s.pressure_pa);
            assert!(
                rel(s.density_kg_m3, rho) < REL_TOL_COMPUTED,
                "Z={z_km}: rho {}",
                s.density_kg_m3
            );
            assert!(
                (s.speed_of_sound_m_s - a).abs() < ABS_TOL_3_DECIMALS,
                "Z={z_km}: a {}",
                s.speed_of_sound_m_s
            );
        }
    }

    #[test]
    fn published_coesa_cross_checks() {
        // COESA.jl test suite (stored id 2625118024, quoting the USSA76 tables), data note §1.6:
        // (Z km, T, p, rho, a). The 85 km row gives T_M, checked below separately.
        let rows: [(f64, f64, f64, f64, f64); 8] = [
            (-5.0, 320.676, 1.7776e5, 1.9311, 358.99),
            (5.0, 255.676, 5.4048e4, 0.73643, 320.55),
            (15.0, 216.650, 1.2111e4, 0.19476, 295.07),
            (25.0, 221.552, 2.5492e3, 4.0084e-2, 298.39),
            (40.0, 250.350, 2.8714e2, 3.9957e-3, 317.19),
            (50.0, 270.650, 7.9779e1, 1.0269e-3, 329.80),
            (60.0, 247.021, 2.1958e1, 3.0968e-4, 315.07),
            (75.0, 208.399, 2.3881, 3.9921e-5, 289.40),
        ];
        let atm = Us76::new();
        for (z_km, t, p, rho, a) in rows {
            let s = atm.sample(z_km * 1e3);
            assert!(
                (s.temperature_k - t).abs() < ABS_TOL_3_DECIMALS,
                "Z={z_km}: T {}",
                s.temperature_k
            );
            assert!(
                rel(s.pressure_pa, p) < REL_TOL_PUBLISHED_5_DIGITS,
                "Z={z_km}: p {}",
                s.pressure_pa
            );
            assert!(
                rel(s.density_kg_m3, rho) < REL_TOL_PUBLISHED_5_DIGITS,
                "Z={z_km}: rho {}",
                s.density_kg_m3
            );
            assert!(
                (s.speed_of_sound_m_s - a).abs() < ABS_TOL_2_DECIMALS,
                "Z={z_km}: a {}",
                s.speed_of_sound_m_s
            );
        }
        // 85 km: T_M = 188.893 K (kinetic T / (M/M0)), p = 4.4568e-1, rho = 8.2196e-6, a = 275.52.
        let s = atm.sample(85e3);
        assert!((s.temperature_k / molar_ratio(85e3) - 188.893).abs() < ABS_TOL_3_DECIMALS);
        assert!(rel(s.pressure_pa, 4.4568e-1) < REL_TOL_PUBLISHED_5_DIGITS);
        assert!(rel(s.density_kg_m3, 8.2196e-6) < REL_TOL_PUBLISHED_5_DIGITS);
        assert!((s.speed_of_sound_m_s - 275.52).abs() < ABS_TOL_2_DECIMALS);
    }

    #[test]
    fn published_rayference_cross_checks_by_geopotential_height() {
        // rayference/ussa1976 tests/test_core.py via data note §1.6: (H m', T, p, rho).
        let rows: [(f64, f64, f64, f64); 7] = [
            (200.0, 286.850, 98945.0, 1.2017),
            (9800.0, 224.450, 27255.0, 0.42304),
            (17900.0, 216.650, 7624.1, 0.12259),
            (37200.0, 243.210, 408.7, 0.0058542),
            (49400.0, 270.650, 81.919, 0.0010544),
            (61500.0, 241.250, 16.456, 2.3764e-4),
            (79500.0, 197.650, 0.96649, 1.7035e-5),
        ];
        let atm = Us76::new();
        for (h, t, p, rho) in rows {
            let s = atm.lower(geometric_alt_m(h));
            let t_m = s.temperature_k / molar_ratio(geometric_alt_m(h));
            assert!((t_m - t).abs() < ABS_TOL_3_DECIMALS, "H={h}: T {t_m}");
            // p at 37.2 km is printed with 4 digits (408.7): 1.3e-4 relative rounding.
            let p_tol = if h == 37200.0 { 2e-4 } else { REL_TOL_PUBLISHED_5_DIGITS };
            assert!(rel(s.pressure_pa, p) < p_tol, "H={h}: p {}", s.pressure_pa);
            assert!(
                rel(s.density_kg_m3, rho) < REL_TOL_PUBLISHED_5_DIGITS,
                "H={h}: rho {}",
                s.density_kg_m3
            );
        }
    }

    #[test]
    fn frozen_below_minus_5_km_and_finite_everywhere() {
        let atm = Us76::new();
        let at_min = atm.sample(US76_MIN_ALT_M);
        let below = atm.sample(-1e7);
        assert_eq!(below.density_kg_m3, at_min.density_kg_m3);
        assert_eq!(below.d_density_d_alt_kg_m4, 0.0);
        for z in [-f64::MAX, -1e9, -5e3, 0.0, 86e3, 1e6, 2e6, 1e9, f64::MAX] {
            let s = atm.sample(z);
            for v in [s.temperature_k, s.pressure_pa, s.density_kg_m3, s.speed_of_sound_m_s] {
                assert!(v.is_finite() && v >= 0.0, "z={z}: {s:?}");
            }
            for v in
                [s.d_density_d_alt_kg_m4, s.d_pressure_d_alt_pa_m, s.d_speed_of_sound_d_alt_1_s]
            {
                assert!(v.is_finite(), "z={z}: {s:?}");
            }
        }
        // NaN in, NaN out, no panic.
        assert!(atm.sample(f64::NAN).density_kg_m3.is_nan());
    }

    #[test]
    fn pressure_is_continuous_and_density_derivative_jumps_at_layer_bases() {
        let atm = Us76::new();
        for &h_b in &LAYER_BASE_H_M[1..] {
            let z = geometric_alt_m(h_b);
            let (lo, hi) = (atm.sample(z - 1e-6), atm.sample(z + 1e-6));
            assert!(rel(lo.pressure_pa, hi.pressure_pa) < 1e-9);
            assert!(rel(lo.density_kg_m3, hi.density_kg_m3) < 1e-9);
            assert!(rel(lo.d_pressure_d_alt_pa_m, hi.d_pressure_d_alt_pa_m) < 1e-9);
            // The lapse rate changes, so dρ/dh does too (the standard's physics).
            assert!(rel(lo.d_density_d_alt_kg_m4, hi.d_density_d_alt_kg_m4) > 1e-3, "H_b={h_b}");
        }
    }

    /// Geometric altitudes where a derivative of the model is discontinuous (m).
    fn kinks_m() -> Vec<f64> {
        let mut k: Vec<f64> = LAYER_BASE_H_M.iter().map(|&h| geometric_alt_m(h)).collect();
        k.extend([US76_MIN_ALT_M, Z7_M, US76_MAX_ALT_M]);
        k
    }

    proptest! {
        #[test]
        fn derivatives_match_finite_differences(z in -5_000.0f64..1_050_000.0) {
            prop_assume!(kinks_m().iter().all(|&k| (z - k).abs() > 10.0));
            let atm = Us76::new();
            prop_assert!(check_derivatives(&atm, z).is_ok(), "{:?}", check_derivatives(&atm, z));
        }
    }

    #[test]
    fn derivatives_match_finite_differences_on_a_grid() {
        let atm = Us76::new();
        let kinks = kinks_m();
        for k in 0..=2100 {
            let z = -4_987.0 + 500.0 * f64::from(k);
            if kinks.iter().all(|&kk| (z - kk).abs() > 10.0) {
                check_derivatives(&atm, z).unwrap();
            }
        }
    }
}
