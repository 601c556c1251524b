//! Validation of [`KscFebruaryGenerator`] against the data note's targets
//! (`environment-and-vehicles.md` §5.2–5.4 step 6), on a seeded sample of pairs.

use std::sync::OnceLock;

use rand_distr::{Distribution, StandardNormal};

use super::*;

/// Pairs in the statistical sample (≈ 1 s at the dev profile).
const N_PAIRS: usize = 1000;
const MASTER_SEED: u64 = 0x5EED_0002_2026;
/// Tolerance in standard errors for the per-level mean and σ checks (64 checks; a 4-SE excursion
/// of any one has probability ~4e-3 for a correct model).
const N_SE: f64 = 4.0;
/// Kurtosis used for the standard error of σ̂: the jet factor makes the jet-level perturbation
/// `J·ξ` leptokurtic, κ = 3·E[J⁴] = 3·exp(4σ_J²) = 3.85 for σ_J = 0.25; 4 is a safe bound.
const KURTOSIS_BOUND: f64 = 4.0;

struct Sample {
    generator: KscFebruaryGenerator,
    parts: Vec<Realisation>,
    pairs: Vec<WindPair>,
}

fn sample() -> &'static Sample {
    static SAMPLE: OnceLock<Sample> = OnceLock::new();
    SAMPLE.get_or_init(|| {
        let generator = KscFebruaryGenerator::new(KscFebruaryParams::from_note()).unwrap();
        let seeds: Vec<u64> =
            (0..N_PAIRS as u64).map(|k| KscFebruaryGenerator::pair_seed(MASTER_SEED, k)).collect();
        let parts: Vec<Realisation> = seeds.iter().map(|&s| generator.realise(s)).collect();
        let pairs = parts.iter().map(|r| generator.assemble(r.clone())).collect();
        Sample { generator, parts, pairs }
    })
}

fn index_of(g: &KscFebruaryGenerator, alt_m: f64) -> usize {
    (alt_m / g.params.dz_m).round() as usize
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// Linear-interpolated empirical quantile, `q ∈ [0, 1]`.
fn quantile(x: &[f64], q: f64) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let pos = q * (s.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    s[lo] + (pos - lo as f64) * (s[hi] - s[lo])
}

#[test]
fn val_note_5_2_per_level_mean_and_sigma() {
    let s = sample();
    let g = &s.generator;
    let n = N_PAIRS as f64;
    let mut report = String::new();
    for lv in &g.params.climatology {
        if lv.alt_m > g.params.top_alt_m {
            continue;
        }
        let i = index_of(g, lv.alt_m);
        let rms = g.small_rms[i];
        for (name, mean_t, sigma_t, actual, guidance) in [
            (
                "u",
                lv.u_mean_m_s,
                lv.sigma_u_m_s,
                s.pairs.iter().map(|p| p.actual.east_m_s()[i]).collect::<Vec<_>>(),
                s.pairs.iter().map(|p| p.guidance.east_m_s()[i]).collect::<Vec<_>>(),
            ),
            (
                "v",
                lv.v_mean_m_s,
                lv.sigma_v_m_s,
                s.pairs.iter().map(|p| p.actual.north_m_s()[i]).collect(),
                s.pairs.iter().map(|p| p.guidance.north_m_s()[i]).collect(),
            ),
        ] {
            let se_mean = sigma_t / n.sqrt();
            let se_sigma = sigma_t * ((KURTOSIS_BOUND - 1.0) / (4.0 * n)).sqrt();
            let (m_a, s_a) = mean_std(&actual);
            let (m_g, s_g) = mean_std(&guidance);
            report += &format!(
                "z={:>6} {name}: mean act {m_a:6.2} guid {m_g:6.2} table {mean_t:5.1} (tol {:.2}); \
                 sigma act {s_a:5.2} guid {s_g:5.2} table {sigma_t:5.1} (tol {:.2})\n",
                lv.alt_m,
                N_SE * se_mean,
                N_SE * se_sigma
            );
            assert!(
                (m_a - mean_t).abs() < N_SE * se_mean,
                "{report}actual {name} mean at {} m",
                lv.alt_m
            );
            assert!(
                (s_a - sigma_t).abs() < N_SE * se_sigma,
                "{report}actual {name} sigma at {} m",
                lv.alt_m
            );
            // The 2 km smoothing removes at most the small-scale variance s².
            assert!(
                (m_g - mean_t).abs() < N_SE * se_mean,
                "{report}guidance {name} mean at {} m",
                lv.alt_m
            );
            let sigma_lo = (sigma_t * sigma_t - rms * rms).sqrt() - N_SE * se_sigma;
            assert!(
                s_g > sigma_lo && s_g < sigma_t + N_SE * se_sigma,
                "{report}guidance {name} sigma {s_g} at {} m outside [{sigma_lo}, {}]",
                lv.alt_m,
                sigma_t + N_SE * se_sigma
            );
        }
    }
    eprintln!("{report}");
}

/// Scalar-speed mean and σ of the table's bivariate Gaussian at one level, by Monte Carlo with
/// an independent seeded stream (200 000 draws: error ≈ 0.03 m/s, negligible against the test
/// tolerance). `rho` is the u–v correlation of the totals.
fn gaussian_speed_stats(lv: &ClimatologyLevel, rho: f64) -> (f64, f64) {
    let mut rng = stream(0xC11A, lv.alt_m.to_bits());
    let n = 200_000;
    let speeds: Vec<f64> = (0..n)
        .map(|_| {
            let a: f64 = StandardNormal.sample(&mut rng);
            let b: f64 = StandardNormal.sample(&mut rng);
            let u = lv.u_mean_m_s + lv.sigma_u_m_s * a;
            let v = lv.v_mean_m_s + lv.sigma_v_m_s * (rho * a + (1.0 - rho * rho).sqrt() * b);
            u.hypot(v)
        })
        .collect();
    mean_std(&speeds)
}

#[test]
fn val_note_5_2_speed_mean_and_spread_by_altitude() {
    let s = sample();
    let g = &s.generator;
    let n = N_PAIRS as f64;
    let mut report = String::new();
    for lv in &g.params.climatology {
        if lv.alt_m > g.params.top_alt_m {
            continue;
        }
        let i = index_of(g, lv.alt_m);
        // Total u–v correlation: only the large scale is correlated (r σ_LS,u σ_LS,v).
        let rho = g.params.uv_correlation * g.sigma_ls_u[i] * g.sigma_ls_v[i]
            / (lv.sigma_u_m_s * lv.sigma_v_m_s);
        let (m_ref, sd_ref) = gaussian_speed_stats(lv, rho);
        let speed: Vec<f64> =
            s.pairs.iter().map(|p| p.actual.east_m_s()[i].hypot(p.actual.north_m_s()[i])).collect();
        let (m, sd) = mean_std(&speed);
        let tol_mean = N_SE * sd_ref / n.sqrt();
        let tol_sd = N_SE * sd_ref * ((KURTOSIS_BOUND - 1.0) / (4.0 * n)).sqrt();
        // Exact: the jet factor keeps second moments, E|W|² = |W̄|² + σ_u² + σ_v².
        let ms_ref = lv.u_mean_m_s.powi(2)
            + lv.v_mean_m_s.powi(2)
            + lv.sigma_u_m_s.powi(2)
            + lv.sigma_v_m_s.powi(2);
        let sq: Vec<f64> = speed.iter().map(|x| x * x).collect();
        let (ms, ms_sd) = mean_std(&sq);
        report += &format!(
            "z={:>6}: speed mean {m:6.2} (table Gaussian {m_ref:6.2} ± {tol_mean:.2}), sigma {sd:5.2} ({sd_ref:5.2} ± {tol_sd:.2}), \
             rms {:6.2} ({:6.2})\n",
            lv.alt_m,
            ms.sqrt(),
            ms_ref.sqrt()
        );
        assert!((m - m_ref).abs() < tol_mean, "{report}mean speed at {} m", lv.alt_m);
        assert!((sd - sd_ref).abs() < tol_sd, "{report}speed sigma at {} m", lv.alt_m);
        assert!(
            (ms - ms_ref).abs() < N_SE * ms_sd / n.sqrt(),
            "{report}mean square speed at {} m",
            lv.alt_m
        );
    }
    eprintln!("{report}");
}

#[test]
fn val_note_5_2_scalar_speed_percentiles_at_12_km() {
    let s = sample();
    let i = index_of(&s.generator, 12_000.0);
    let speed: Vec<f64> =
        s.pairs.iter().map(|p| p.actual.east_m_s()[i].hypot(p.actual.north_m_s()[i])).collect();
    let (p50, p95, p99) = (quantile(&speed, 0.5), quantile(&speed, 0.95), quantile(&speed, 0.99));
    eprintln!(
        "12 km scalar speed: median {p50:.1}, p95 {p95:.1}, p99 {p99:.1}, max {:.1}",
        quantile(&speed, 1.0)
    );
    // Note §5.2 [C]: the table's Gaussian gives median 37, p95 61, p99 71 m/s; the design 95 %
    // envelope is ~75-76 m/s [U]; the lognormal jet factor moves p95 and p99 up from the
    // Gaussian values. Sampling error (N = 1000) of p50 ≈ 0.6 m/s, of p95 ≈ 1.2 m/s.
    const MEDIAN_TOL_M_S: f64 = 2.5;
    assert!((p50 - 37.0).abs() < MEDIAN_TOL_M_S, "median {p50}");
    assert!((61.0..=76.0).contains(&p95), "p95 {p95} outside the note's 61-76 m/s");
    assert!(p99 > 71.0 - 2.0 && p99 < 90.0, "p99 {p99}");
}

#[test]
fn val_note_5_4_raw_minus_smoothed_8_to_14_km() {
    let s = sample();
    let g = &s.generator;
    let (lo, hi) = (index_of(g, 8000.0), index_of(g, 14_000.0));
    let mut diff = Vec::new();
    for p in &s.pairs {
        for i in lo..=hi {
            let du = p.actual.east_m_s()[i] - p.guidance.east_m_s()[i];
            let dv = p.actual.north_m_s()[i] - p.guidance.north_m_s()[i];
            diff.push(du.hypot(dv));
        }
    }
    let (p50, p95) = (quantile(&diff, 0.5), quantile(&diff, 0.95));
    eprintln!("|W2 raw - W smooth| 8-14 km: median {p50:.2}, p95 {p95:.2} m/s");
    // Note §5.4 step 6: median ~4-5 m/s, 95th ~10-12 m/s. Pooled over 61 levels x 1000 pairs;
    // the sampling error (~0.1 m/s) is well inside the ranges, which are used as they stand.
    assert!((4.0..=5.0).contains(&p50), "median {p50}");
    assert!((10.0..=12.0).contains(&p95), "p95 {p95}");
}

#[test]
fn val_note_5_2_one_km_vector_difference_at_12_km() {
    let s = sample();
    let g = &s.generator;
    let (a, b) = (index_of(g, 11_500.0), index_of(g, 12_500.0));
    let d: Vec<f64> = s
        .pairs
        .iter()
        .map(|p| {
            let w = &p.actual;
            (w.east_m_s()[b] - w.east_m_s()[a]).hypot(w.north_m_s()[b] - w.north_m_s()[a])
        })
        .collect();
    let p95 = quantile(&d, 0.95);
    eprintln!("1 km vector difference at 12 km: median {:.1}, p95 {p95:.1} m/s", quantile(&d, 0.5));
    // Note §5.2 [U]: 95 % |ΔW| over 1 km at jet altitude ~20-30 m/s.
    assert!((20.0..=30.0).contains(&p95), "p95 {p95}");
}

#[test]
fn val_fichtl_shear_scales_as_dz_to_0_7() {
    let s = sample();
    let g = &s.generator;
    let (lo, hi) = (index_of(g, 8000.0), index_of(g, 14_000.0));
    let lags = [1usize, 2, 3, 4, 5, 7, 10];
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for &lag in &lags {
        let mut d = Vec::new();
        for p in &s.pairs {
            let w = &p.actual;
            for i in (lo..=hi - lag).step_by(lag) {
                d.push(
                    (w.east_m_s()[i + lag] - w.east_m_s()[i])
                        .hypot(w.north_m_s()[i + lag] - w.north_m_s()[i]),
                );
            }
        }
        xs.push((lag as f64 * g.params.dz_m).ln());
        ys.push(quantile(&d, 0.5).ln());
    }
    let (mx, my) = (xs.iter().sum::<f64>() / 7.0, ys.iter().sum::<f64>() / 7.0);
    let slope = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>()
        / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
    eprintln!("Fichtl exponent of the median |dW| over 100-1000 m at 8-14 km: {slope:.3}");
    // Fichtl (1972) [S]: 0.7. The 100 m grid truncates the k^-2.4 spectrum at λ = 200 m and the
    // large-scale process is smooth (exponent 1): the fit is allowed 0.7 ± 0.15.
    assert!((0.55..=0.85).contains(&slope), "exponent {slope}");
}

#[test]
fn val_note_5_3_low_frequency_change_is_lognormal() {
    let s = sample();
    let g = &s.generator;
    let (lo, hi) = (index_of(g, 8000.0), index_of(g, 14_000.0));
    let mut ln_mag = Vec::new();
    let mut raw_change = Vec::new();
    for r in &s.parts {
        for i in lo..=hi {
            ln_mag.push(r.change_u[i].hypot(r.change_v[i]).ln());
        }
    }
    for (r, p) in s.parts.iter().zip(&s.pairs) {
        for i in lo..=hi {
            raw_change.push(
                (p.actual.east_m_s()[i] - r.raw0_u[i]).hypot(p.actual.north_m_s()[i] - r.raw0_v[i]),
            );
        }
    }
    let (m, sd) = mean_std(&ln_mag);
    let median = m.exp();
    eprintln!(
        "LF change 8-14 km: median {median:.2} m/s, sigma_ln {sd:.3}; raw-raw 2 h change median {:.2}, p95 {:.2}",
        quantile(&raw_change, 0.5),
        quantile(&raw_change, 0.95)
    );
    // By construction (quantile mapping) ln|ΔW_LF| ~ N(ln m, σ_ln) at every level. Pooled over
    // correlated levels: ~1000 × 3 effective samples → SE(σ) ≈ 0.006, SE(ln median) ≈ 0.01.
    const LN_TOL: f64 = 0.05;
    assert!((median.ln() - g.params.change_median_m_s.ln()).abs() < LN_TOL, "median {median}");
    assert!((sd - g.params.change_sigma_ln).abs() < LN_TOL, "sigma_ln {sd}");
}

#[test]
fn gust_frequency_matches_probability() {
    let s = sample();
    let p = s.generator.params.gust_probability;
    let f = s.parts.iter().filter(|r| r.gust).count() as f64 / N_PAIRS as f64;
    let se = (p * (1.0 - p) / N_PAIRS as f64).sqrt();
    assert!((f - p).abs() < N_SE * se, "gust fraction {f}, expected {p}");
}

#[test]
fn same_seed_gives_identical_pair_and_order_does_not_matter() {
    let g = KscFebruaryGenerator::new(KscFebruaryParams::from_note()).unwrap();
    assert_eq!(g.generate_pair(42), g.generate_pair(42));
    assert_ne!(g.generate_pair(42).actual, g.generate_pair(43).actual);
    let forward: Vec<WindPair> = (0..5).map(|k| g.generate_indexed(9, k)).collect();
    let backward: Vec<WindPair> = (0..5).rev().map(|k| g.generate_indexed(9, k)).collect();
    for k in 0..5 {
        assert_eq!(forward[k], backward[4 - k]);
    }
    assert_ne!(KscFebruaryGenerator::pair_seed(1, 0), KscFebruaryGenerator::pair_seed(0, 1));
}

#[test]
fn mean_is_used_above_the_top_of_the_profile() {
    let s = sample();
    let p = &s.pairs[0];
    for w in [p.guidance.at_alt(31_900.0 + 1000.0), p.actual.at_alt(45_000.0)] {
        // Note §5.2 table at 30 km: u = 5, v = 0 m/s.
        assert_eq!((w.east_m_s, w.north_m_s), (5.0, 0.0));
    }
    assert_eq!(p.actual.alt_m().len(), 302);
}

#[test]
fn validation_rejects_bad_parameters() {
    let base = KscFebruaryParams::from_note();
    assert!(base.validate().is_ok());
    let mut p = base.clone();
    p.dz_m = 70.0; // 30 km / 70 m is not an integer
    assert!(KscFebruaryGenerator::new(p).is_err());
    let mut p = base.clone();
    p.small_scale_min_wavelength_m = 150.0; // below the 200 m Nyquist wavelength
    assert!(KscFebruaryGenerator::new(p).is_err());
    let mut p = base.clone();
    p.uv_correlation = 1.0;
    assert!(KscFebruaryGenerator::new(p).is_err());
    let mut p = base.clone();
    p.climatology[0].sigma_u_m_s = 1.0; // smaller than the 1.5 m/s small-scale rms
    assert!(matches!(KscFebruaryGenerator::new(p), Err(ModelError::Inconsistent { .. })));
    let mut p = base;
    p.climatology.swap(3, 4);
    assert!(matches!(KscFebruaryGenerator::new(p), Err(ModelError::NonMonotoneAxis { .. })));
}
