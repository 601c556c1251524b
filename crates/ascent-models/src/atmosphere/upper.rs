//! USSA76 above 86 km by Pietrobon's UASA2000 method (data note §1.4–§1.5): kinetic temperature
//! from the standard's four segment formulas in geometric altitude, ln p and ln ρ from cubic splines
//! through the 16 tabulated USSA76 levels 86, 100, 115, …, 1000 km.
//!
//! # Choices (and why)
//!
//! - **Start of the splines.** The 86 km knot takes the layer model's own p and ρ (they differ
//!   from the 5-digit table entries 3.7338e-1 Pa and 6.958e-6 kg/m³ by 1e-5 and 3e-5 relative),
//!   so p and ρ are continuous to round-off. Both splines start with UASA2000's hydrostatic slope
//!   d ln p/dZ = −g(Z₇)M₇/(R*T₇) = −g(Z₇)M₀/(R*T_M7), which is also the layer model's analytic
//!   d ln p/dZ, so **p is C¹ across 86 km**. For ln ρ the same slope is the standard's physics:
//!   above 86 km T is isothermal (segment 7) and M nearly constant, so d ln ρ/dZ = d ln p/dZ,
//!   while just below, layer 6 has dT_M/dH = −2 K/km. **dρ/dh therefore jumps at 86 km** by
//!   ρ·L₆/T_M7·dH/dZ (6.2 % of dρ/dh), exactly like the jumps at the lower layer bases; forcing
//!   the layer-6 slope into the spline instead would make ρ C¹ but err by 2.2 % at 90 km and
//!   3.9 % at 105 km against the dense table (measured), versus 0.2 % and 3.2 % this way (data
//!   note §1.6 (c)). The end at 1000 km is natural.
//! - **Speed of sound.** USSA76 defines none above 86 km. We use V_s = √(γ p/ρ) with γ = 1.4 and
//!   the splines' p and ρ, dV_s/dZ = V_s/2 · (d ln p/dZ − d ln ρ/dZ): it equals √(γR*T_M/M₀) at
//!   86 km (ideal gas), so V_s is continuous there, and like dρ/dh its slope jumps (from the
//!   layer-6 value −1.4e-3 /s to 0, the isothermal segment 7). Higher up
//!   it follows p/ρ = R*T/M with the falling mean molar mass (V_s ≈ 1.7 km/s at 1000 km). The
//!   dynamic pressure of an ascending vehicle is < 1 Pa above ~100 km, so Mach-dependent aero
//!   does not care (data note §1.4); what matters is that the value is smooth and its derivative
//!   exact.
//! - **Above 1000 km.** ln p and ln ρ continue linearly with their 1000 km slopes (an exponential
//!   tail with the last scale height; C¹, and C² since the end is natural), temperature and speed
//!   of sound are frozen at their 1000 km values with zero derivative (p/ρ would otherwise grow
//!   without bound).
//!
//! Accuracy against the dense USSA76 table between the knots: within 4 % (the data note's own
//! figure for this spline, §1.6 (c)); measured worst: p 1.9 % (110 km), ρ 3.2 % (105–110 km).

use super::AtmosphereSample;
use super::interp::{CubicSpline, EndCondition};
use super::us76::{GAMMA_AIR, US76_MAX_ALT_M};

/// UASA2000 knots \[S\] (data note §1.5): geometric altitude (km), pressure (Pa), density (kg/m³).
/// The 86 km row is replaced by the layer model's values at construction.
pub(crate) const UASA2000_KNOTS: [(f64, f64, f64); 16] = [
    (86.0, 3.7338e-1, 6.958e-6),
    (100.0, 3.2011e-2, 5.604e-7),
    (115.0, 4.0096e-3, 4.289e-8),
    (130.0, 1.2505e-3, 8.152e-9),
    (150.0, 4.5422e-4, 2.076e-9),
    (175.0, 1.7936e-4, 6.339e-10),
    (200.0, 8.4736e-5, 2.541e-10),
    (250.0, 2.4767e-5, 6.073e-11),
    (300.0, 8.7704e-6, 1.916e-11),
    (400.0, 1.4518e-6, 2.803e-12),
    (500.0, 3.0236e-7, 5.215e-13),
    (600.0, 8.2130e-8, 1.137e-13),
    (700.0, 3.1908e-8, 3.070e-14),
    (800.0, 1.7036e-8, 1.136e-14),
    (900.0, 1.0873e-8, 5.759e-15),
    (1000.0, 7.5138e-9, 3.561e-15),
];

/// Kinetic temperature segments 7–10 of USSA76 (data note §1.4).
const T7_K: f64 = 186.8673;
const TC_K: f64 = 263.1905;
const A_ELLIPSE_K: f64 = -76.3232;
const A_ELLIPSE_KM: f64 = -19.9429;
const T9_K: f64 = 240.0;
const L9_K_KM: f64 = 12.0;
const T10_K: f64 = 360.0;
const T_INF_K: f64 = 1000.0;
const LAMBDA_1_KM: f64 = 0.01875;
const R0_KM: f64 = 6356.766;

/// USSA76 kinetic temperature (K) at geometric altitude `z_m` ≥ 86 km.
pub(crate) fn kinetic_temperature_k(z_m: f64) -> f64 {
    let z = z_m * 1e-3;
    if z < 91.0 {
        T7_K
    } else if z < 110.0 {
        let u = (z - 91.0) / A_ELLIPSE_KM;
        TC_K + A_ELLIPSE_K * (1.0 - u * u).max(0.0).sqrt()
    } else if z < 120.0 {
        T9_K + L9_K_KM * (z - 110.0)
    } else {
        let xi = (z - 120.0) * (R0_KM + 120.0) / (R0_KM + z);
        T_INF_K - (T_INF_K - T10_K) * (-LAMBDA_1_KM * xi).exp()
    }
}

/// The spline part of USSA76, 86 km and up.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct UpperAtmosphere {
    ln_p: CubicSpline,
    ln_rho: CubicSpline,
}

impl UpperAtmosphere {
    /// Splines started from the layer model's state `top` at 86 km.
    pub(crate) fn new(top: &AtmosphereSample) -> Self {
        let z: Vec<f64> = UASA2000_KNOTS.iter().map(|k| k.0 * 1e3).collect();
        let mut ln_p: Vec<f64> = UASA2000_KNOTS.iter().map(|k| k.1.ln()).collect();
        let mut ln_rho: Vec<f64> = UASA2000_KNOTS.iter().map(|k| k.2.ln()).collect();
        ln_p[0] = top.pressure_pa.ln();
        ln_rho[0] = top.density_kg_m3.ln();
        let slope_p = top.d_pressure_d_alt_pa_m / top.pressure_pa;
        // The knot table is a compile-time constant (strictly increasing, 16 finite entries) and
        // `top` comes from the layer model at 86 km, so the spline invariants hold.
        Self {
            ln_p: CubicSpline::from_valid(
                z.clone(),
                ln_p,
                EndCondition::Slope(slope_p),
                EndCondition::Natural,
            ),
            ln_rho: CubicSpline::from_valid(
                z,
                ln_rho,
                EndCondition::Slope(slope_p),
                EndCondition::Natural,
            ),
        }
    }

    /// State at geometric altitude `z_m` ≥ 86 km (see the module doc above 1000 km).
    pub(crate) fn sample(&self, z_m: f64) -> AtmosphereSample {
        let (ln_p, slope_p) = self.ln_p.eval(z_m);
        let (ln_rho, slope_rho) = self.ln_rho.eval(z_m);
        let p = ln_p.exp();
        let rho = ln_rho.exp();
        let (temperature_k, a, da) = if z_m > US76_MAX_ALT_M {
            let (lp, _) = self.ln_p.eval(US76_MAX_ALT_M);
            let (lr, _) = self.ln_rho.eval(US76_MAX_ALT_M);
            (kinetic_temperature_k(US76_MAX_ALT_M), (GAMMA_AIR * (lp - lr).exp()).sqrt(), 0.0)
        } else {
            let a = (GAMMA_AIR * (ln_p - ln_rho).exp()).sqrt();
            (kinetic_temperature_k(z_m), a, 0.5 * a * (slope_p - slope_rho))
        };
        AtmosphereSample {
            temperature_k,
            pressure_pa: p,
            density_kg_m3: rho,
            speed_of_sound_m_s: a,
            d_density_d_alt_kg_m4: rho * slope_rho,
            d_pressure_d_alt_pa_m: p * slope_p,
            d_speed_of_sound_d_alt_1_s: da,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::us76::{
        GAMMA_AIR, M0_KG_KMOL, R_STAR_J_KMOL_K, US76_R0_M, Z7_M as UPPER_START_M,
    };
    use crate::atmosphere::{Atmosphere, Us76};

    /// Knots are reproduced to round-off except at 86 km, where the layer model's values replace
    /// the 5-digit table entries (differences 1e-5 and 3e-5); the note asks for 1e-4.
    const KNOT_REL_TOL: f64 = 1e-4;
    /// Between knots: the data note's own error figure for this spline (§1.6 (c)).
    const BETWEEN_KNOTS_REL_TOL: f64 = 0.04;
    /// Temperature formulas reproduce the dense table to its 0.01 K print (data note §1.5).
    const T_TABLE_TOL_K: f64 = 0.006;
    /// Relative continuity of values across 86 km (round-off of exp/ln of the same numbers).
    const CONTINUITY_VALUE_REL_TOL: f64 = 1e-12;
    /// Relative agreement of derivatives that must match analytically at 86 km (dp/dh, and the
    /// dρ/dh jump against its closed form): only round-off of ln/exp and the spline arithmetic.
    const CONTINUITY_DERIVATIVE_REL_TOL: f64 = 1e-9;
    /// Bound on the relative jump of dρ/dh at 86 km, relative to the layer-6 side:
    /// |L₆/T_M7| / |d ln ρ/dZ| = 1.04e-5 / 1.675e-4 = 6.2 %.
    const MAX_DENSITY_SLOPE_JUMP_REL: f64 = 0.065;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn uasa2000_knots_are_reproduced() {
        let atm = Us76::new();
        for (z_km, p, rho) in UASA2000_KNOTS {
            let s = atm.sample(z_km * 1e3);
            assert!(rel(s.pressure_pa, p) < KNOT_REL_TOL, "Z={z_km}: p {}", s.pressure_pa);
            assert!(rel(s.density_kg_m3, rho) < KNOT_REL_TOL, "Z={z_km}: rho {}", s.density_kg_m3);
        }
    }

    #[test]
    fn dense_table_within_four_percent_and_temperature_exact() {
        // Dense USSA76 Table I transcription [S] (stored file id 70625445046) via data note §1.5:
        // (Z km, T K, p Pa, rho kg/m^3). 160 km p has a disputed copy; the note's preferred value.
        let rows: [(f64, f64, f64, f64); 27] = [
            (86.0, 186.87, 3.7338e-1, 6.958e-6),
            (90.0, 186.87, 1.8359e-1, 3.416e-6),
            (91.0, 186.87, 1.5381e-1, 2.860e-6),
            (95.0, 188.42, 7.5966e-2, 1.393e-6),
            (100.0, 195.08, 3.2011e-2, 5.604e-7),
            (105.0, 208.84, 1.4521e-2, 2.325e-7),
            (110.0, 240.00, 7.1042e-3, 9.708e-8),
            (115.0, 300.00, 4.0096e-3, 4.289e-8),
            (120.0, 360.00, 2.5382e-3, 2.222e-8),
            (130.0, 469.27, 1.2505e-3, 8.152e-9),
            (140.0, 559.63, 7.2028e-4, 3.831e-9),
            (150.0, 634.39, 4.5422e-4, 2.076e-9),
            (160.0, 696.29, 3.0395e-4, 1.233e-9),
            (180.0, 790.07, 1.5271e-4, 5.194e-10),
            (200.0, 854.56, 8.4736e-5, 2.541e-10),
            (250.0, 941.33, 2.4767e-5, 6.073e-11),
            (300.0, 976.01, 8.7704e-6, 1.916e-11),
            (350.0, 990.06, 3.4498e-6, 7.014e-12),
            (400.0, 995.83, 1.4518e-6, 2.803e-12),
            (450.0, 998.22, 6.4468e-7, 1.184e-12),
            (500.0, 999.24, 3.0236e-7, 5.215e-13),
            (600.0, 999.85, 8.2130e-8, 1.137e-13),
            (700.0, 999.97, 3.1908e-8, 3.070e-14),
            (750.0, 999.99, 2.2599e-8, 1.788e-14),
            (800.0, 999.99, 1.7036e-8, 1.136e-14),
            (900.0, 1000.0, 1.0873e-8, 5.759e-15),
            (1000.0, 1000.0, 7.5138e-9, 3.561e-15),
        ];
        let atm = Us76::new();
        let mut worst = (0.0f64, 0.0f64);
        for (z_km, t, p, rho) in rows {
            let s = atm.sample(z_km * 1e3);
            assert!((s.temperature_k - t).abs() < T_TABLE_TOL_K, "Z={z_km}: T {}", s.temperature_k);
            let (ep, er) = (rel(s.pressure_pa, p), rel(s.density_kg_m3, rho));
            assert!(ep < BETWEEN_KNOTS_REL_TOL, "Z={z_km}: p {} ({ep:.4})", s.pressure_pa);
            assert!(er < BETWEEN_KNOTS_REL_TOL, "Z={z_km}: rho {} ({er:.4})", s.density_kg_m3);
            worst = (worst.0.max(ep), worst.1.max(er));
        }
        eprintln!("worst relative error vs dense table: p {:.4}, rho {:.4}", worst.0, worst.1);
    }

    #[test]
    fn brief_check_values_above_86_km() {
        // Data note §1.6 (c): (Z km, T, p, rho).
        let atm = Us76::new();
        for (z_km, t, p, rho) in [
            (100.0, 195.08, 3.2011e-2, 5.604e-7),
            (200.0, 854.56, 8.4736e-5, 2.541e-10),
            (500.0, 999.24, 3.0236e-7, 5.215e-13),
        ] {
            let s = atm.sample(z_km * 1e3);
            assert!((s.temperature_k - t).abs() < T_TABLE_TOL_K);
            assert!(rel(s.pressure_pa, p) < KNOT_REL_TOL);
            assert!(rel(s.density_kg_m3, rho) < KNOT_REL_TOL);
        }
    }

    #[test]
    fn continuity_at_86_km() {
        let atm = Us76::new();
        let lo = atm.lower(UPPER_START_M);
        let hi = atm.sample(UPPER_START_M);
        assert!(rel(hi.pressure_pa, lo.pressure_pa) < CONTINUITY_VALUE_REL_TOL);
        assert!(rel(hi.density_kg_m3, lo.density_kg_m3) < CONTINUITY_VALUE_REL_TOL);
        assert!(rel(hi.speed_of_sound_m_s, lo.speed_of_sound_m_s) < CONTINUITY_VALUE_REL_TOL);
        // p is C¹: UASA2000's hydrostatic start slope is the layer model's dp/dh.
        assert!(
            rel(hi.d_pressure_d_alt_pa_m, lo.d_pressure_d_alt_pa_m) < CONTINUITY_DERIVATIVE_REL_TOL
        );
        // dρ/dh jumps by exactly the layer-6 lapse term ρ L6/T_M7 dH/dZ (the T_M slope changes
        // from −2 K/km to 0 at 86 km), which is 6.2 % of dρ/dh.
        let dh_dz = (US76_R0_M / (US76_R0_M + UPPER_START_M)).powi(2);
        let t_m7 = lo.speed_of_sound_m_s.powi(2) * M0_KG_KMOL / (GAMMA_AIR * R_STAR_J_KMOL_K);
        let lapse_term = lo.density_kg_m3 * (-2.0e-3) / t_m7 * dh_dz;
        let jump = hi.d_density_d_alt_kg_m4 - lo.d_density_d_alt_kg_m4;
        assert!(
            rel(jump, lapse_term) < CONTINUITY_DERIVATIVE_REL_TOL,
            "jump {jump:e} vs {lapse_term:e}"
        );
        assert!(
            rel(hi.d_density_d_alt_kg_m4, lo.d_density_d_alt_kg_m4) < MAX_DENSITY_SLOPE_JUMP_REL
        );
        // Speed of sound: layer-6 slope below, isothermal (zero slope) above.
        assert!(hi.d_speed_of_sound_d_alt_1_s.abs() < 1e-12);
        assert!((lo.d_speed_of_sound_d_alt_1_s + 1.43e-3).abs() < 1e-5);
        // Kinetic temperature is continuous too (T7 = T_M7 · M7/M0 = 186.8673 K).
        assert!((hi.temperature_k - lo.temperature_k).abs() < 1e-3);
    }

    #[test]
    fn exponential_tail_above_1000_km() {
        let atm = Us76::new();
        let top = atm.sample(US76_MAX_ALT_M);
        let s1 = atm.sample(1.1e6);
        let s2 = atm.sample(1.2e6);
        let h1 = -s1.density_kg_m3 / s1.d_density_d_alt_kg_m4;
        let h2 = -s2.density_kg_m3 / s2.d_density_d_alt_kg_m4;
        let h_top = -top.density_kg_m3 / top.d_density_d_alt_kg_m4;
        assert!(rel(h1, h_top) < 1e-12 && rel(h2, h_top) < 1e-12);
        assert!(rel(s1.density_kg_m3, top.density_kg_m3 * (-1e5 / h_top).exp()) < 1e-9);
        assert_eq!(s2.speed_of_sound_m_s, s1.speed_of_sound_m_s);
        assert_eq!(s2.d_speed_of_sound_d_alt_1_s, 0.0);
    }
}
