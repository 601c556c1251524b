//! Tests of the aero models: grid reproduction, analytic derivatives against finite differences,
//! C¹ continuity across cell edges and α = 0, symmetry, clamping, validation messages, dispersion,
//! and the surrogate fixture files of `fixtures/aero/`.

use super::*;
use proptest::prelude::*;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A transonic-shaped axial coefficient at α = 0 (the Ares I surrogate's C_A0, ×1.1 table).
const MACH: [f64; 11] = [0.0, 0.5, 0.8, 0.9, 1.0, 1.1, 1.2, 1.5, 2.0, 3.0, 5.0];
const C_A0: [f64; 11] =
    [0.308, 0.308, 0.385, 0.495, 0.704, 0.737, 0.759, 0.704, 0.605, 0.462, 0.363];
const C_N_ALPHA: [f64; 11] = [1.8, 1.82, 1.85, 2.08, 2.3, 2.3, 2.3, 2.3, 2.0, 1.6, 1.6];
const ALPHA_DEG: [f64; 8] = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0];

/// C_A even and C_N odd in α, with α dependence in both, sampled on (MACH, ALPHA_DEG).
/// (Mach axis, α axis in rad, C_A rows, C_N rows).
type Grid = (Vec<f64>, Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>);

fn sample_grid() -> Grid {
    let alpha: Vec<f64> = ALPHA_DEG.iter().map(|a| a * DEG).collect();
    let c_a = (0..MACH.len())
        .map(|i| alpha.iter().map(|a| C_A0[i] * (1.0 + 0.8 * a.sin().powi(2))).collect())
        .collect();
    let c_n = (0..MACH.len())
        .map(|i| {
            alpha.iter().map(|a| C_N_ALPHA[i] * a.sin() * a.cos() + 1.1 * a.sin().powi(2)).collect()
        })
        .collect();
    (MACH.to_vec(), alpha, c_a, c_n)
}

fn sample_table() -> AeroTable {
    let (m, a, ca, cn) = sample_grid();
    AeroTable::new(m, a, ca, cn, AlphaSymmetry::MirrorAlpha).unwrap()
}

/// Central-difference derivatives of (C_A, C_N) with respect to Mach and α.
fn fd(t: &AeroTable, mach: f64, alpha: f64, h: f64) -> [f64; 4] {
    let (mp, mm) = (t.coefficients(mach + h, alpha), t.coefficients(mach - h, alpha));
    let (ap, am) = (t.coefficients(mach, alpha + h), t.coefficients(mach, alpha - h));
    [
        (mp.c_a - mm.c_a) / (2.0 * h),
        (mp.c_n - mm.c_n) / (2.0 * h),
        (ap.c_a - am.c_a) / (2.0 * h),
        (ap.c_n - am.c_n) / (2.0 * h),
    ]
}

#[test]
fn reproduces_grid_values_exactly() {
    let (m, a, ca, cn) = sample_grid();
    let t = sample_table();
    for (i, &mach) in m.iter().enumerate() {
        for (j, &alpha) in a.iter().enumerate() {
            let c = t.coefficients(mach, alpha);
            assert_eq!(c.c_a, ca[i][j], "C_A at node ({i}, {j})");
            assert_eq!(c.c_n, cn[i][j], "C_N at node ({i}, {j})");
            let mirrored = t.coefficients(mach, -alpha);
            assert_eq!(mirrored.c_a, ca[i][j], "C_A(-alpha) at node ({i}, {j})");
            assert_eq!(mirrored.c_n, -cn[i][j], "C_N(-alpha) at node ({i}, {j})");
        }
    }
}

#[test]
fn reproduces_bilinear_data_inside_cells() {
    // f = a + bM + cα + dMα: PCHIP slopes and three-point twists are exact for it, so the
    // bicubic Hermite patches are too.
    const BILINEAR_TOL: f64 = 1e-12;
    let mach = vec![0.0, 0.7, 1.0, 1.6, 3.0];
    let alpha = vec![-0.2, -0.05, 0.0, 0.1, 0.3];
    let f = |m: f64, a: f64| 0.4 + 0.1 * m - 0.7 * a + 0.9 * m * a;
    let g = |m: f64, a: f64| -0.2 + 0.05 * m + 2.0 * a - 0.3 * m * a;
    let ca = mach.iter().map(|&m| alpha.iter().map(|&a| f(m, a)).collect()).collect();
    let cn = mach.iter().map(|&m| alpha.iter().map(|&a| g(m, a)).collect()).collect();
    let t = AeroTable::new(mach, alpha, ca, cn, AlphaSymmetry::Full).unwrap();
    for &(m, a) in &[(0.33, -0.11), (0.95, 0.02), (2.2, 0.25), (1.0, -0.05), (2.999, 0.299)] {
        let c = t.coefficients(m, a);
        assert!(
            (c.c_a - f(m, a)).abs() < BILINEAR_TOL,
            "C_A at ({m}, {a}): {} vs {}",
            c.c_a,
            f(m, a)
        );
        assert!((c.c_n - g(m, a)).abs() < BILINEAR_TOL);
        assert!((c.dc_a_dmach - (0.1 + 0.9 * a)).abs() < BILINEAR_TOL);
        assert!((c.dc_a_dalpha - (-0.7 + 0.9 * m)).abs() < BILINEAR_TOL);
        assert!((c.dc_n_dmach - (0.05 - 0.3 * a)).abs() < BILINEAR_TOL);
        assert!((c.dc_n_dalpha - (2.0 - 0.3 * m)).abs() < BILINEAR_TOL);
    }
}

proptest! {
    #[test]
    fn derivatives_match_central_differences(mach in 0.001..4.999_f64, alpha in -0.349..0.349_f64) {
        // Step 1e-7: round-off ~ 1e-16/1e-7 = 1e-9; when the stencil straddles a knot, the
        // jump of the second derivative (≤ ~40 near M = 1) costs ≤ 40 · 1e-7 / 2 = 2e-6.
        const H: f64 = 1e-7;
        const DERIV_TOL: f64 = 1e-5;
        let t = sample_table();
        let c = t.coefficients(mach, alpha);
        let [ca_m, cn_m, ca_a, cn_a] = fd(&t, mach, alpha, H);
        prop_assert!((c.dc_a_dmach - ca_m).abs() < DERIV_TOL, "dC_A/dM {} vs fd {}", c.dc_a_dmach, ca_m);
        prop_assert!((c.dc_n_dmach - cn_m).abs() < DERIV_TOL, "dC_N/dM {} vs fd {}", c.dc_n_dmach, cn_m);
        prop_assert!((c.dc_a_dalpha - ca_a).abs() < DERIV_TOL, "dC_A/da {} vs fd {}", c.dc_a_dalpha, ca_a);
        prop_assert!((c.dc_n_dalpha - cn_a).abs() < DERIV_TOL, "dC_N/da {} vs fd {}", c.dc_n_dalpha, cn_a);
    }

    #[test]
    fn mirror_symmetry_holds_everywhere(mach in 0.0..5.0_f64, alpha in 0.0..0.349_f64) {
        const SYM_TOL: f64 = 1e-14;
        let t = sample_table();
        let p = t.coefficients(mach, alpha);
        let m = t.coefficients(mach, -alpha);
        prop_assert!((p.c_a - m.c_a).abs() < SYM_TOL);
        prop_assert!((p.c_n + m.c_n).abs() < SYM_TOL);
        prop_assert!((p.dc_a_dalpha + m.dc_a_dalpha).abs() < SYM_TOL);
        prop_assert!((p.dc_n_dalpha - m.dc_n_dalpha).abs() < SYM_TOL);
    }
}

#[test]
fn first_derivatives_are_continuous_across_cell_edges_and_alpha_zero() {
    // Left/right limits at every interior knot: with ε = 1e-10 the difference is bounded by
    // |second derivative| · 2ε ≲ 1e-8 for a C¹ interpolant; a slope jump would be O(0.01–1).
    const EPS: f64 = 1e-10;
    const C1_TOL: f64 = 1e-7;
    let t = sample_table();
    let alphas = t.interpolation_alpha_rad().to_vec();
    let probe_alpha = [-0.3, -0.1, 0.0, 0.013, 0.2];
    for &m in &MACH[1..MACH.len() - 1] {
        for &a in &probe_alpha {
            let (l, r) = (t.coefficients(m - EPS, a), t.coefficients(m + EPS, a));
            for (name, dl, dr) in [
                ("dC_A/dM", l.dc_a_dmach, r.dc_a_dmach),
                ("dC_N/dM", l.dc_n_dmach, r.dc_n_dmach),
                ("dC_A/da", l.dc_a_dalpha, r.dc_a_dalpha),
                ("dC_N/da", l.dc_n_dalpha, r.dc_n_dalpha),
            ] {
                assert!(
                    (dl - dr).abs() < C1_TOL,
                    "{name} jumps at Mach {m}, alpha {a}: {dl} vs {dr}"
                );
            }
        }
    }
    for &a in &alphas[1..alphas.len() - 1] {
        for m in [0.3, 0.95, 1.0, 1.37, 4.0] {
            let (l, r) = (t.coefficients(m, a - EPS), t.coefficients(m, a + EPS));
            assert!(
                (l.dc_a_dalpha - r.dc_a_dalpha).abs() < C1_TOL,
                "dC_A/da jumps at alpha {a}, Mach {m}"
            );
            assert!(
                (l.dc_n_dalpha - r.dc_n_dalpha).abs() < C1_TOL,
                "dC_N/da jumps at alpha {a}, Mach {m}"
            );
            assert!(
                (l.dc_a_dmach - r.dc_a_dmach).abs() < C1_TOL,
                "dC_A/dM jumps at alpha {a}, Mach {m}"
            );
            assert!(
                (l.dc_n_dmach - r.dc_n_dmach).abs() < C1_TOL,
                "dC_N/dM jumps at alpha {a}, Mach {m}"
            );
        }
    }
    // At α = 0 the even C_A has zero slope (mirroring makes the PCHIP slope exactly 0).
    for m in [0.0, 0.5, 1.05, 2.5] {
        assert_eq!(t.coefficients(m, 0.0).dc_a_dalpha, 0.0, "dC_A/da at alpha 0, Mach {m}");
    }
}

#[test]
fn no_overshoot_along_mach_grid_lines() {
    // PCHIP along each grid line: between two knots the curve stays between their values
    // (the transonic peak is not exceeded).
    let (m, a, ca, _) = sample_grid();
    let t = sample_table();
    for j in 0..a.len() {
        for i in 0..m.len() - 1 {
            let (lo, hi) = (ca[i][j].min(ca[i + 1][j]), ca[i][j].max(ca[i + 1][j]));
            for k in 1..50 {
                let mach = m[i] + (m[i + 1] - m[i]) * k as f64 / 50.0;
                let v = t.coefficients(mach, a[j]).c_a;
                assert!(
                    v >= lo - 1e-14 && v <= hi + 1e-14,
                    "C_A({mach}, {}) = {v} outside [{lo}, {hi}]",
                    a[j]
                );
            }
        }
    }
}

#[test]
fn clamps_outside_the_table_and_never_panics() {
    let t = sample_table();
    let edge = t.coefficients(5.0, 0.1);
    let beyond = t.coefficients(25.0, 0.1);
    assert_eq!(beyond.c_a, edge.c_a);
    assert_eq!(beyond.c_n, edge.c_n);
    assert_eq!(beyond.dc_a_dmach, 0.0);
    assert_eq!(beyond.dc_n_dmach, 0.0);
    assert_eq!(beyond.dc_n_dalpha, edge.dc_n_dalpha, "derivative along the edge is kept");
    let below = t.coefficients(-1.0, 0.1);
    assert_eq!(below.c_a, t.coefficients(0.0, 0.1).c_a);
    let a_max = 20.0 * DEG;
    let steep = t.coefficients(1.0, 1.2);
    assert_eq!(steep.c_n, t.coefficients(1.0, a_max).c_n);
    assert_eq!(steep.dc_n_dalpha, 0.0);
    assert_eq!(t.coefficients(1.0, -1.2).c_n, -steep.c_n);
    for (m, a) in
        [(f64::INFINITY, 0.0), (f64::NEG_INFINITY, f64::INFINITY), (1.0, f64::NEG_INFINITY)]
    {
        let c = t.coefficients(m, a);
        assert!(c.c_a.is_finite() && c.c_n.is_finite(), "({m}, {a}) gave {c:?}");
    }
    let nan = t.coefficients(f64::NAN, 0.1);
    assert!(nan.c_a.is_nan() && nan.dc_n_dmach.is_nan());
    assert!(t.coefficients(1.0, f64::NAN).c_n.is_nan());
}

#[track_caller]
fn expect_err(
    mach: Vec<f64>,
    alpha: Vec<f64>,
    ca: Vec<Vec<f64>>,
    cn: Vec<Vec<f64>>,
    symmetry: AlphaSymmetry,
    message: &str,
) {
    match AeroTable::new(mach, alpha, ca, cn, symmetry) {
        Ok(_) => panic!("accepted a table that should fail with: {message}"),
        Err(e) => assert_eq!(e.to_string(), message),
    }
}

#[test]
fn validation_errors_name_the_axis_row_and_index() {
    let ok_a = vec![0.0, 0.1, 0.2];
    let rows = |n: usize| vec![vec![0.3, 0.31, 0.32]; n];
    let cn_rows = |n: usize| vec![vec![0.0, 0.2, 0.4]; n];
    use AlphaSymmetry::{Full, MirrorAlpha};
    expect_err(
        vec![0.0, 0.8, 0.5],
        ok_a.clone(),
        rows(3),
        cn_rows(3),
        MirrorAlpha,
        "aero table Mach axis must be strictly increasing: entry 2 is 0.5, after 0.8",
    );
    expect_err(
        vec![0.0, 1.0],
        vec![0.0, 0.1, 0.1],
        rows(2),
        cn_rows(2),
        MirrorAlpha,
        "aero table alpha axis (rad) must be strictly increasing: entry 2 is 0.1, after 0.1",
    );
    expect_err(
        vec![0.5],
        ok_a.clone(),
        rows(1),
        cn_rows(1),
        MirrorAlpha,
        "aero table Mach axis: needs at least 2 entries, got 1",
    );
    expect_err(
        vec![0.0, f64::NAN],
        ok_a.clone(),
        rows(2),
        cn_rows(2),
        MirrorAlpha,
        "aero table Mach axis: entry 1 is not a finite number (NaN)",
    );
    expect_err(
        vec![0.0, 1.0],
        ok_a.clone(),
        vec![vec![0.3, 0.31, 0.32], vec![0.3, 0.31]],
        cn_rows(2),
        MirrorAlpha,
        "aero table C_A: row 1 (Mach 1) has 2 values, expected 3 (one per alpha entry)",
    );
    expect_err(
        vec![0.0, 1.0],
        ok_a.clone(),
        rows(2),
        cn_rows(3),
        MirrorAlpha,
        "aero table C_N rows (one per Mach entry): expected 2 values, got 3",
    );
    expect_err(
        vec![0.0, 1.0],
        ok_a.clone(),
        vec![vec![0.3, 0.31, 0.32], vec![0.3, f64::NAN, 0.32]],
        cn_rows(2),
        MirrorAlpha,
        "aero table C_A: value at row 1 (Mach 1), column 1 (alpha 0.1 rad) is not a finite number (NaN)",
    );
    expect_err(
        vec![0.0, 1.0],
        vec![0.05, 0.1, 0.2],
        rows(2),
        cn_rows(2),
        MirrorAlpha,
        "aero table alpha axis (rad): with MirrorAlpha symmetry the table is given for alpha >= 0 \
         and the first entry must be exactly 0, got 0.05",
    );
    expect_err(
        vec![0.0, 1.0],
        ok_a.clone(),
        rows(2),
        vec![vec![0.0, 0.2, 0.4], vec![0.01, 0.2, 0.4]],
        MirrorAlpha,
        "aero table C_N: with MirrorAlpha symmetry C_N is odd in alpha, so C_N(alpha = 0) must be 0; \
         row 1 (Mach 1) has 0.01",
    );
    expect_err(
        vec![-0.1, 1.0],
        ok_a.clone(),
        rows(2),
        cn_rows(2),
        Full,
        "aero table first Mach entry = -0.1 is out of range (allowed: >= 0)",
    );
    // The same data with Full symmetry and a non-zero C_N(0) is fine.
    let t =
        AeroTable::new(vec![0.0, 1.0], vec![0.05, 0.1, 0.2], rows(2), cn_rows(2), Full).unwrap();
    assert_eq!(t.interpolation_alpha_rad(), &[0.05, 0.1, 0.2]);
}

#[test]
fn drag_only_and_dispersion_factors() {
    let d = DragOnly::new(0.5).unwrap();
    let model = Aerodynamics::DragOnly(d);
    for (m, a) in [(0.0, 0.0), (1.2, 0.3), (30.0, -1.0)] {
        let c = model.coefficients(m, a);
        assert_eq!(
            (c.c_a, c.c_n, c.dc_a_dalpha, c.dc_n_dalpha, c.dc_a_dmach, c.dc_n_dmach),
            (0.5, 0.0, 0.0, 0.0, 0.0, 0.0)
        );
    }
    assert!(matches!(DragOnly::new(-0.1), Err(ModelError::OutOfRange { .. })));
    assert!(matches!(DragOnly::new(f64::NAN), Err(ModelError::NotFinite { .. })));

    let table = Aerodynamics::Table(sample_table());
    let disp = AeroDispersion::new(1.1, 0.8).unwrap();
    let nominal = table.coefficients(1.05, 0.07);
    let dispersed = table.coefficients_dispersed(1.05, 0.07, &disp);
    assert_eq!(dispersed.c_a, 1.1 * nominal.c_a);
    assert_eq!(dispersed.dc_a_dalpha, 1.1 * nominal.dc_a_dalpha);
    assert_eq!(dispersed.dc_a_dmach, 1.1 * nominal.dc_a_dmach);
    assert_eq!(dispersed.c_n, 0.8 * nominal.c_n);
    assert_eq!(dispersed.dc_n_dalpha, 0.8 * nominal.dc_n_dalpha);
    assert_eq!(dispersed.dc_n_dmach, 0.8 * nominal.dc_n_dmach);
    assert_eq!(table.coefficients_dispersed(1.05, 0.07, &AeroDispersion::NOMINAL), nominal);
    assert!(matches!(AeroDispersion::new(0.0, 1.0), Err(ModelError::OutOfRange { .. })));
    assert!(matches!(AeroDispersion::new(1.0, f64::INFINITY), Err(ModelError::NotFinite { .. })));

    // Eqs. (11)-(12) dimensionally: A = q S C_A, N = q S C_N.
    let data = AeroData::new(23.758, table).unwrap();
    let f = data.forces_newton(30_000.0, &dispersed);
    assert!((f.axial_newton - 30_000.0 * 23.758 * dispersed.c_a).abs() < 1e-9);
    assert!((f.normal_newton - 30_000.0 * 23.758 * dispersed.c_n).abs() < 1e-9);
    assert_eq!(data.coefficients(1.05, 0.07), nominal);
    assert!(matches!(AeroData::new(0.0, model.clone()), Err(ModelError::OutOfRange { .. })));
    assert!(matches!(AeroData::new(f64::NAN, model), Err(ModelError::NotFinite { .. })));
}

/// Literal values shaped like `fixtures/aero/ares-i.ron` (a subset of its rows and columns,
/// copied from the generated file): a file-shaped table must build and behave physically.
#[test]
fn file_shaped_ares_table_builds_and_has_a_transonic_peak() {
    let mach = vec![0.0, 0.8, 1.0, 1.2, 1.5, 3.0, 10.0];
    let alpha_deg = [0.0, 2.0, 4.0, 8.0, 15.0];
    let c_a = vec![
        vec![0.30800; 5],
        vec![0.38500; 5],
        vec![0.70400; 5],
        vec![0.75900; 5],
        vec![0.70400; 5],
        vec![0.46200; 5],
        vec![0.30800; 5],
    ];
    let c_n = vec![
        vec![0.00000, 0.06283, 0.12566, 0.25133, 0.47124],
        vec![0.00000, 0.06458, 0.12915, 0.25831, 0.48433],
        vec![0.00000, 0.08029, 0.16057, 0.32114, 0.60214],
        vec![0.00000, 0.08029, 0.16057, 0.32114, 0.60214],
        vec![0.00000, 0.08029, 0.16057, 0.32114, 0.60214],
        vec![0.00000, 0.05585, 0.11170, 0.22340, 0.41888],
        vec![0.00000, 0.05585, 0.11170, 0.22340, 0.41888],
    ];
    let alpha_rad = alpha_deg.iter().map(|a| a * DEG).collect();
    let t = AeroTable::new(mach, alpha_rad, c_a, c_n, AlphaSymmetry::MirrorAlpha).unwrap();
    let data = AeroData::new(23.758, Aerodynamics::Table(t)).unwrap();
    let peak = data.coefficients(1.2, 0.0);
    assert_eq!(peak.c_a, 0.759);
    assert_eq!(peak.dc_a_dmach, 0.0, "PCHIP slope at the data peak");
    for m in [0.3, 0.9, 1.1, 1.4, 2.0, 5.0] {
        assert!(data.coefficients(m, 0.0).c_a <= 0.759 + 1e-15, "overshoot at Mach {m}");
    }
    // C_N_alpha at α = 0, M 1.2: the mirrored odd data give ≈ 2.3 /rad (0.08029 per 2°).
    let slope = data.coefficients(1.2, 0.0).dc_n_dalpha;
    assert!((slope - 0.08029 / (2.0 * DEG)).abs() < 0.01, "C_N_alpha = {slope} /rad");
}

/// Minimal reader of the fixture files' numeric arrays (test only: models does not parse RON;
/// `ascent-sim::config` does). Returns the bracketed list after `key:`.
fn ron_array(text: &str, key: &str) -> String {
    let stripped: String =
        text.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
    let start = stripped.find(&format!("{key}:")).unwrap_or_else(|| panic!("no `{key}:`"));
    let rest = &stripped[start..];
    let open = rest.find('[').unwrap();
    let mut depth = 0;
    for (k, ch) in rest[open..].char_indices() {
        match ch {
            '[' => depth += 1,
            ']' => {
                depth -= 1;
                if depth == 0 {
                    return rest[open..open + k + 1].to_string();
                }
            }
            _ => {}
        }
    }
    panic!("unbalanced brackets after `{key}:`");
}

fn parse_list(s: &str) -> Vec<f64> {
    s.trim_matches(|c| c == '[' || c == ']')
        .split(',')
        .map(str::trim)
        .filter(|v| !v.is_empty())
        .map(|v| v.parse().unwrap_or_else(|e| panic!("bad number {v:?}: {e}")))
        .collect()
}

fn parse_rows(s: &str) -> Vec<Vec<f64>> {
    let inner = &s[1..s.len() - 1];
    inner
        .split(']')
        .map(|r| r.trim_start_matches([',', ' ', '\n']))
        .filter(|r| r.starts_with('['))
        .map(parse_list)
        .collect()
}

#[test]
fn surrogate_fixture_files_build_valid_physical_tables() {
    let files = [
        ("x33-lifting-body.ron", include_str!("../../../../fixtures/aero/x33-lifting-body.ron")),
        ("winged-rlv.ron", include_str!("../../../../fixtures/aero/winged-rlv.ron")),
        ("winged-rlv-upper.ron", include_str!("../../../../fixtures/aero/winged-rlv-upper.ron")),
        ("ares-i.ron", include_str!("../../../../fixtures/aero/ares-i.ron")),
    ];
    for (name, text) in files {
        assert!(text.contains("symmetry: MirrorAlpha"), "{name}");
        let mach = parse_list(&ron_array(text, "mach"));
        let alpha_rad: Vec<f64> =
            parse_list(&ron_array(text, "alpha_deg")).iter().map(|a| a * DEG).collect();
        let c_a = parse_rows(&ron_array(text, "c_a"));
        let c_n = parse_rows(&ron_array(text, "c_n"));
        let t =
            AeroTable::new(mach.clone(), alpha_rad.clone(), c_a, c_n, AlphaSymmetry::MirrorAlpha)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        let a_max = *alpha_rad.last().unwrap();
        // Physically sensible everywhere in the envelope, not only at the nodes.
        for k in 0..=200 {
            let m = mach[0] + (mach[mach.len() - 1] - mach[0]) * k as f64 / 200.0;
            for l in 0..=20 {
                let a = a_max * l as f64 / 20.0;
                let c = t.coefficients(m, a);
                assert!(c.c_a > 0.0, "{name}: C_A = {} at Mach {m}, alpha {a}", c.c_a);
                assert!(
                    c.c_n >= 0.0 && c.dc_n_dalpha > 0.0,
                    "{name}: C_N at Mach {m}, alpha {a}: {c:?}"
                );
            }
        }
        let peak_mach = (0..=250)
            .map(|k| 0.5 + k as f64 * 0.01)
            .max_by(|x, y| t.coefficients(*x, 0.0).c_a.total_cmp(&t.coefficients(*y, 0.0).c_a))
            .unwrap();
        assert!((0.9..=1.5).contains(&peak_mach), "{name}: C_A0 peak at Mach {peak_mach}");
    }
}

/// The paired evaluation of two surfaces on the same axes (one cell search, one set of Hermite
/// bases) returns bit for bit what two separate evaluations return, inside and outside the grid.
#[test]
fn surface_pair_equals_two_evaluations() {
    use super::surface::HermiteSurface;
    let (mach, alpha, c_a, c_n) = sample_grid();
    let sa = HermiteSurface::new(mach.clone(), alpha.clone(), &c_a);
    let sn = HermiteSurface::new(mach, alpha, &c_n);
    for i in 0..=60 {
        for j in 0..=40 {
            let (m, a) = (-0.5 + 6.0 * i as f64 / 60.0, -0.1 + 0.5 * j as f64 / 40.0);
            let (pa, pn) = sa.eval_pair(&sn, m, a);
            assert_eq!(pa, sa.eval(m, a), "C_A at ({m}, {a})");
            assert_eq!(pn, sn.eval(m, a), "C_N at ({m}, {a})");
        }
    }
}
