//! Report §11 burn–coast–burn V&V cases: Super X-33 burn of 81.7902 s (fixed), free coast, X-37
//! burn (free), from the exo test states of `exo-test-state.md` (fitted to the report's OTIS
//! burn times; the report does not publish its initial state). Expected numbers: report
//! Tables 7, 8 and 13 (AMS and OTIS rows), targets Tables 6 and 12 (cases 17–19 are circular
//! orbits at 300/500/1000 km, report-notes.md).

use ascent_exo::{
    ArcSpec, BurnDuration, ExoProblem, ExoSolution, SolverOptions, solve, solve_warm,
};
use ascent_modes::{Apsis, Mode31, Mode41, Mode43, Mode46, Mode51, TerminalConditions};
use nalgebra::Vector3;

const R0_M: f64 = 6378137.0;
const MU_M3_S2: f64 = 3.986004418e14;
/// Upper bound of the coast for every case, s (the longest report coast is 319 s).
const MAX_COAST_S: f64 = 600.0;
/// Second-burn duration vs the band [min(AMS, OTIS), max(AMS, OTIS)] of the report's two
/// published solutions, s: our ṁ₂ is 9.044265 kg/s (standard g₀) where AMS used ≈ 9.0502
/// (report-notes.md), the initial state is a fitted surrogate (exo-test-state.md), and AMS and
/// OTIS differ from each other by up to 4.6 s (case 39). Note that the three state families are
/// rotations of one another in their target planes, so for plane-free modes (31, 43) cases 7/2,
/// 8/5, 15/10, 16/13 are the same problem for us, while the report's AMS differs by up to 3.6 s
/// between them (case 15 vs 10): the band, not the AMS value alone, is the oracle.
const BURN_TOL_S: f64 = 3.0;
/// Mode 46 cases: the optimal coast is (near) zero in both AMS and OTIS (< 1 s), s.
const ZERO_COAST_TOL_S: f64 = 1.0;

/// The three initial-state families of exo-test-state.md (ECI position m, velocity m/s).
#[derive(Clone, Copy)]
enum Family {
    I516,
    I285,
    I40,
}

fn initial_state(f: Family) -> (Vector3<f64>, Vector3<f64>) {
    match f {
        Family::I516 => (
            Vector3::new(1120667.7645, -5525518.7160, 3170101.4071),
            Vector3::new(1629.2691, 48.1590, 1969.8560),
        ),
        Family::I285 => (
            Vector3::new(1180442.4562, -5577637.5239, 3055046.8917),
            Vector3::new(2435.9521, -655.2048, 417.1502),
        ),
        Family::I40 => (
            Vector3::new(1151164.0051, -5537590.6641, 3137946.3541),
            Vector3::new(2040.8279, -114.7567, 1535.9110),
        ),
    }
}

/// 70,000 kg; Table 4 (Super X-33: 2,303,000 N, ṁ 330.1129 kg/s, 81.7902 s) and Table 5
/// 29,269 N, ṁ 9.044265 kg/s, jettison of the 37,557 kg X-33 dry mass before it).
fn problem(f: Family) -> ExoProblem {
    let (r, v) = initial_state(f);
    ExoProblem::new(
        r,
        v,
        70000.0,
        vec![
            ArcSpec::Burn {
                thrust_newton: 2303000.0,
                mass_flow_kg_s: 330.1129,
                duration: BurnDuration::Fixed { duration_s: 81.7902 },
                jettison_before_kg: 0.0,
            },
            ArcSpec::Coast { max_duration_s: MAX_COAST_S },
            ArcSpec::Burn {
                thrust_newton: 29269.0,
                mass_flow_kg_s: 9.044265,
                duration: BurnDuration::Free,
                jettison_before_kg: 37557.0,
            },
        ],
    )
    .expect("valid problem")
}

enum Target {
    /// Mode 31 / 43: perigee altitude (m), e, i (deg).
    M31(f64, f64, f64),
    M43(f64, f64, f64),
    /// Mode 46: altitude (m), speed (m/s), i (deg), γ (deg).
    M46(f64, f64, f64, f64),
    /// Mode 41 / 51: perigee altitude (m), e, i (deg), Ω (deg).
    M41(f64, f64, f64, f64),
    M51(f64, f64, f64, f64),
}

/// Target plane normal 1_H = (sin Ω sin i, −cos Ω sin i, cos i) in ECI (§9.5 eq. 51).
fn plane_normal(i_deg: f64, raan_deg: f64) -> Vector3<f64> {
    let (i, o) = (i_deg.to_radians(), raan_deg.to_radians());
    Vector3::new(o.sin() * i.sin(), -o.cos() * i.sin(), i.cos())
}

struct Case {
    id: u32,
    family: Family,
    target: Target,
    /// Table 7/8/13: (coast s, 2nd burn s) for AMS and OTIS.
    ams: (f64, f64),
    otis: (f64, f64),
}

fn mode(t: &Target) -> Box<dyn TerminalConditions> {
    let nd = |alt_m: f64| (R0_M + alt_m) / R0_M;
    match *t {
        Target::M31(hp, e, i) => {
            Box::new(Mode31::new(nd(hp) / (1.0 - e), e, i.to_radians(), Vector3::z()).unwrap())
        }
        Target::M43(hp, e, i) => {
            Box::new(Mode43::new(nd(hp) / (1.0 - e), e, i.to_radians(), Vector3::z()).unwrap())
        }
        Target::M41(hp, e, i, o) => {
            Box::new(Mode41::new(nd(hp) / (1.0 - e), e, plane_normal(i, o)).unwrap())
        }
        Target::M51(hp, e, i, o) => Box::new(
            Mode51::new(nd(hp) / (1.0 - e), e, Apsis::Perigee, plane_normal(i, o)).unwrap(),
        ),
        Target::M46(h, v, i, g) => Box::new(
            Mode46::new(
                nd(h),
                v / (MU_M3_S2 / R0_M).sqrt(),
                i.to_radians(),
                g.to_radians(),
                Vector3::z(),
            )
            .unwrap(),
        ),
    }
}

#[track_caller]
fn check(case: &Case) -> ExoSolution {
    check_with(case, BURN_TOL_S)
}

#[track_caller]
fn check_with(case: &Case, burn_tol_s: f64) -> ExoSolution {
    let m = mode(&case.target);
    let clock = std::time::Instant::now();
    let sol = solve(&problem(case.family), m.as_ref(), &SolverOptions::standard())
        .unwrap_or_else(|e| panic!("case {}: {e}", case.id));
    let ms = clock.elapsed().as_secs_f64() * 1e3;
    let st = sol.stats();
    let r = sol.final_r_m();
    let v = sol.final_v_m_s();
    let gamma = (r.dot(&v) / (r.norm() * v.norm())).asin().to_degrees();
    let coast = sol.coast_durations_s()[0];
    let burn = sol.final_burn_duration_s();
    println!(
        "case {:2}: coast {:8.3} s (AMS {:8.3}, OTIS {:8.3}) | burn {:8.3} s (AMS {:8.3}, OTIS {:8.3}, diff {:+.3}) | m_f {:7.2} kg | \
         alt {:9.1} m V {:8.2} m/s gamma {:+.4} deg | {} it, {} passes, seed {}, {} f, {} J, kappa0 {:.3}, {ms:.1} ms",
        case.id,
        coast,
        case.ams.0,
        case.otis.0,
        burn,
        case.ams.1,
        case.otis.1,
        burn - case.ams.1,
        sol.final_mass_kg(),
        r.norm() - R0_M,
        v.norm(),
        gamma,
        st.n_iterations,
        st.n_passes,
        st.seed,
        st.n_residual_evals,
        st.n_jacobian_evals,
        sol.kappa0()
    );
    let (lo, hi) = (case.ams.1.min(case.otis.1), case.ams.1.max(case.otis.1));
    assert!(
        burn > lo - burn_tol_s && burn < hi + burn_tol_s,
        "case {}: burn {burn} s vs AMS {} s / OTIS {} s",
        case.id,
        case.ams.1,
        case.otis.1
    );
    assert!(
        sol.kappa0() > 0.0,
        "case {}: §8 Property 1 needs kappa0 > 0, got {}",
        case.id,
        sol.kappa0()
    );
    assert!(st.residual_norm < 1e-10);
    sol
}

fn mode43_cases() -> Vec<Case> {
    use Family::*;
    use Target::M43;
    vec![
        Case {
            id: 9,
            family: I516,
            target: M43(300e3, 0.1, 51.6),
            ams: (18.1730, 334.3978),
            otis: (34.1034, 334.7211),
        },
        Case {
            id: 10,
            family: I516,
            target: M43(500e3, 0.1, 51.6),
            ams: (120.9575, 346.9562),
            otis: (159.6698, 346.2189),
        },
        Case {
            id: 11,
            family: I516,
            target: M43(1000e3, 0.1, 51.6),
            ams: (219.6417, 390.9169),
            otis: (307.5751, 390.7985),
        },
        Case {
            id: 12,
            family: I516,
            target: M43(300e3, 0.3, 51.6),
            ams: (35.0215, 386.7056),
            otis: (36.9882, 387.9814),
        },
        Case {
            id: 13,
            family: I516,
            target: M43(500e3, 0.3, 51.6),
            ams: (112.2931, 396.3527),
            otis: (166.2501, 396.8354),
        },
        Case {
            id: 14,
            family: I516,
            target: M43(1000e3, 0.3, 51.6),
            ams: (187.5651, 430.6763),
            otis: (293.3618, 431.1413),
        },
        Case {
            id: 15,
            family: I285,
            target: M43(500e3, 0.1, 28.5),
            ams: (106.7140, 350.5581),
            otis: (170.3501, 348.4420),
        },
        Case {
            id: 16,
            family: I285,
            target: M43(500e3, 0.3, 28.5),
            ams: (115.9672, 395.5898),
            otis: (172.6211, 397.0370),
        },
        Case {
            id: 17,
            family: I516,
            target: M43(300e3, 0.0, 51.6),
            ams: (21.4543, 301.3659),
            otis: (27.7985, 302.1463),
        },
        Case {
            id: 18,
            family: I516,
            target: M43(500e3, 0.0, 51.6),
            ams: (132.5598, 315.9119),
            otis: (174.1365, 315.1391),
        },
        Case {
            id: 19,
            family: I516,
            target: M43(1000e3, 0.0, 51.6),
            ams: (240.3386, 365.9951),
            otis: (319.0053, 366.0883),
        },
    ]
}

fn mode31_cases() -> Vec<Case> {
    use Family::*;
    use Target::M31;
    vec![
        Case {
            id: 1,
            family: I516,
            target: M31(300e3, 0.1, 51.6),
            ams: (20.0371, 334.3829),
            otis: (24.6240, 334.0512),
        },
        Case {
            id: 2,
            family: I516,
            target: M31(500e3, 0.1, 51.6),
            ams: (126.1379, 346.8496),
            otis: (135.2167, 345.9007),
        },
        Case {
            id: 3,
            family: I516,
            target: M31(1000e3, 0.1, 51.6),
            ams: (226.0024, 390.5117),
            otis: (293.8752, 389.6641),
        },
        Case {
            id: 4,
            family: I516,
            target: M31(300e3, 0.3, 51.6),
            ams: (43.9989, 386.6586),
            otis: (54.2115, 386.7927),
        },
        Case {
            id: 5,
            family: I516,
            target: M31(500e3, 0.3, 51.6),
            ams: (132.0432, 396.0864),
            otis: (152.4945, 395.3354),
        },
        Case {
            id: 6,
            family: I516,
            target: M31(1000e3, 0.3, 51.6),
            ams: (207.8629, 429.6897),
            otis: (257.3082, 427.3834),
        },
        Case {
            id: 7,
            family: I285,
            target: M31(500e3, 0.1, 28.5),
            ams: (129.1712, 345.9306),
            otis: (129.0704, 345.5416),
        },
        Case {
            id: 8,
            family: I285,
            target: M31(500e3, 0.3, 28.5),
            ams: (135.5817, 395.3242),
            otis: (126.4071, 394.4810),
        },
    ]
}

/// Burn time of the less constrained mode `easy` in the *same* linear-gravity model as the
/// solution `hard` of the more constrained one: warm start from `hard` with one pass (its ω per
/// arc frozen). The per-arc ω of a self-consistent solve depends on the trajectory, so two
/// independent solves use slightly different gravity models (case 24: 0.04 s); within one model
/// a solution of `hard` is feasible for `easy`, hence t(easy) ≤ t(hard).
fn burn_in_model_of(easy: &Case, hard: &ExoSolution) -> f64 {
    let mut o = SolverOptions::standard();
    o.max_passes = 1;
    let m = mode(&easy.target);
    solve_warm(&problem(easy.family), m.as_ref(), hard, 0.0, &o)
        .unwrap_or_else(|e| panic!("case {} warm from the harder mode: {e}", easy.id))
        .final_burn_duration_s()
}

#[test]
fn val_report_mode43_cases_9_to_19() {
    for c in &mode43_cases() {
        check(c);
    }
}

#[test]
fn val_report_mode31_cases_1_to_8_not_costlier_than_mode43() {
    // Table 6: case n (Mode 31) and case n + 8 (Mode 43) share a, e, i; Mode 43 adds γ_f = 0,
    // so t(31) ≤ t(43) (exo-test-state.md), checked in one gravity model.
    let m43 = mode43_cases();
    for (c31, c43) in mode31_cases().iter().zip(&m43) {
        let t31 = check(c31).final_burn_duration_s();
        let m = mode(&c43.target);
        let s43 = solve(&problem(c43.family), m.as_ref(), &SolverOptions::standard()).unwrap();
        let t31_same = burn_in_model_of(c31, &s43);
        let t43 = s43.final_burn_duration_s();
        println!("  t31 {t31:.4} s (in the Mode 43 model {t31_same:.4} s) <= t43 {t43:.4} s");
        assert!(
            t31_same <= t43 + 1e-6,
            "case {}: Mode 31 burn {t31_same} s > case {} Mode 43 burn {t43} s",
            c31.id,
            c43.id
        );
    }
}

#[test]
fn val_report_mode46_zero_coast_cases_39_to_41() {
    use Family::*;
    use Target::M46;
    let cases = [
        Case {
            id: 39,
            family: I516,
            target: M46(122e3, 7500.0, 51.6, -1.0),
            ams: (0.0, 267.9072),
            otis: (0.9908, 272.5345),
        },
        Case {
            id: 40,
            family: I516,
            target: M46(122e3, 7500.0, 51.6, -2.0),
            ams: (0.1763, 263.2835),
            otis: (0.3931, 267.7783),
        },
        Case {
            id: 41,
            family: I40,
            target: M46(100e3, 7000.0, 40.0, -1.0),
            ams: (0.0007, 222.9545),
            otis: (0.9037, 226.0943),
        },
    ];
    for c in &cases {
        let sol = check(c);
        assert!(
            sol.coast_durations_s()[0] < ZERO_COAST_TOL_S,
            "case {}: coast {}",
            c.id,
            sol.coast_durations_s()[0]
        );
    }
}

/// Flies the open-loop steering of a solution under true inverse-square gravity (RK4, 0.05 s)
/// and returns the insertion errors (radius m, speed m/s, flight-path angle deg) against the
/// solver's linear-gravity prediction.
fn fly_inverse_square(p: &ExoProblem, sol: &ExoSolution) -> (f64, f64, f64) {
    let thrust: Vec<f64> = p
        .arcs()
        .iter()
        .map(|a| match a {
            ArcSpec::Burn { thrust_newton, .. } => *thrust_newton,
            ArcSpec::Coast { .. } => 0.0,
        })
        .collect();
    let acc = |t: f64, r: &Vector3<f64>| {
        let pt = sol.state_at(t);
        let g = -MU_M3_S2 * r / r.norm().powi(3);
        match pt.thrust_direction {
            Some(u) => g + u * (thrust[pt.arc] / pt.mass_kg),
            None => g,
        }
    };
    let (mut r, mut v) = (p.r_m(), p.v_m_s());
    let t_end = sol.final_time_s();
    let n = (t_end / 0.05).ceil() as usize;
    let h = t_end / n as f64;
    for i in 0..n {
        let t = i as f64 * h;
        let (k1r, k1v) = (v, acc(t, &r));
        let (k2r, k2v) = (v + 0.5 * h * k1v, acc(t + 0.5 * h, &(r + 0.5 * h * k1r)));
        let (k3r, k3v) = (v + 0.5 * h * k2v, acc(t + 0.5 * h, &(r + 0.5 * h * k2r)));
        let (k4r, k4v) = (v + h * k3v, acc(t + h, &(r + h * k3r)));
        r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    let gamma =
        |r: &Vector3<f64>, v: &Vector3<f64>| (r.dot(v) / (r.norm() * v.norm())).asin().to_degrees();
    let (rs, vs) = (sol.final_r_m(), sol.final_v_m_s());
    (r.norm() - rs.norm(), v.norm() - vs.norm(), gamma(&r, &v) - gamma(&rs, &vs))
}

/// Open-loop insertion error of the linear-gravity burns under inverse-square gravity: bounds
/// set from the measured values (cases 9, 11, 17: 1.1–3.5 km, 1.6–2.9 m/s, 0.18–0.27°) with a
/// factor ≈ 2 margin; in
/// closed loop the 1 Hz re-solves remove it (§11 "AMS closed-loop" rows).
const OPEN_LOOP_RADIUS_TOL_M: f64 = 7_000.0;
const OPEN_LOOP_SPEED_TOL_M_S: f64 = 6.0;

#[test]
fn regress_open_loop_steering_under_inverse_square_gravity() {
    for c in mode43_cases().iter().filter(|c| matches!(c.id, 9 | 11 | 17)) {
        let m = mode(&c.target);
        let p = problem(c.family);
        let sol = solve(&p, m.as_ref(), &SolverOptions::standard()).unwrap();
        let (dr, dv, dg) = fly_inverse_square(&p, &sol);
        println!(
            "case {}: open-loop insertion error under inverse-square gravity: radius {dr:+.1} m, speed {dv:+.3} m/s, gamma {dg:+.4} deg",
            c.id
        );
        assert!(dr.abs() < OPEN_LOOP_RADIUS_TOL_M && dv.abs() < OPEN_LOOP_SPEED_TOL_M_S);
    }
}

/// Modes 41/51 vs the band of the report's AMS and OTIS burns, s: exo-test-state.md expects an
/// independent optimum about 3 s (up to 10 s, case 25) shorter than OTIS there, and shows OTIS
/// and AMS sub-optimal in these modes.
const BURN_TOL_41_51_S: f64 = 12.0;

fn mode41_cases() -> Vec<Case> {
    use Family::*;
    use Target::M41;
    vec![
        Case {
            id: 20,
            family: I516,
            target: M41(300e3, 0.1, 51.6, 250.0),
            ams: (219.0324, 352.1562),
            otis: (259.9649, 351.9201),
        },
        Case {
            id: 21,
            family: I516,
            target: M41(500e3, 0.1, 51.6, 250.0),
            ams: (191.2724, 363.3863),
            otis: (270.9058, 361.7805),
        },
        Case {
            id: 22,
            family: I516,
            target: M41(1000e3, 0.1, 51.6, 250.0),
            ams: (211.8645, 401.6461),
            otis: (299.9342, 398.2460),
        },
        Case {
            id: 23,
            family: I516,
            target: M41(300e3, 0.3, 51.6, 250.0),
            ams: (210.3717, 397.9093),
            otis: (265.5381, 399.2454),
        },
        Case {
            id: 24,
            family: I516,
            target: M41(500e3, 0.3, 51.6, 250.0),
            ams: (158.6010, 407.3729),
            otis: (222.2749, 407.0645),
        },
        Case {
            id: 25,
            family: I516,
            target: M41(1000e3, 0.3, 51.6, 250.0),
            ams: (149.9988, 438.8672),
            otis: (285.9631, 442.5412),
        },
        Case {
            id: 26,
            family: I285,
            target: M41(500e3, 0.1, 28.5, 180.0),
            ams: (88.9099, 346.4386),
            otis: (130.6578, 345.4328),
        },
        Case {
            id: 27,
            family: I285,
            target: M41(500e3, 0.3, 28.5, 180.0),
            ams: (15.7832, 396.0942),
            otis: (219.2165, 396.1688),
        },
    ]
}

fn mode51_cases() -> Vec<Case> {
    use Family::*;
    use Target::M51;
    vec![
        Case {
            id: 28,
            family: I516,
            target: M51(300e3, 0.1, 51.6, 250.0),
            ams: (168.6447, 356.3202),
            otis: (188.2341, 356.1665),
        },
        Case {
            id: 29,
            family: I516,
            target: M51(500e3, 0.1, 51.6, 250.0),
            ams: (188.8833, 363.5015),
            otis: (228.3949, 366.3698),
        },
        Case {
            id: 30,
            family: I516,
            target: M51(1000e3, 0.1, 51.6, 250.0),
            ams: (230.6249, 401.1288),
            otis: (326.8909, 398.5508),
        },
        Case {
            id: 31,
            family: I516,
            target: M51(300e3, 0.3, 51.6, 250.0),
            ams: (170.6421, 399.4623),
            otis: (182.9739, 399.9333),
        },
        Case {
            id: 32,
            family: I516,
            target: M51(500e3, 0.3, 51.6, 250.0),
            ams: (180.8982, 405.2135),
            otis: (235.0993, 405.9083),
        },
        Case {
            id: 33,
            family: I516,
            target: M51(1000e3, 0.3, 51.6, 250.0),
            ams: (201.6559, 437.9284),
            otis: (317.0431, 438.8030),
        },
        Case {
            id: 34,
            family: I285,
            target: M51(500e3, 0.1, 28.5, 180.0),
            ams: (122.5030, 346.2990),
            otis: (151.4102, 347.6747),
        },
        Case {
            id: 35,
            family: I285,
            target: M51(500e3, 0.3, 28.5, 180.0),
            ams: (114.0376, 395.8322),
            otis: (158.9689, 397.0465),
        },
        // Cases 36–38: circular at 300/500/1000 km (report-notes.md; Table 9 prints 1000/500/500).
        Case {
            id: 36,
            family: I516,
            target: M51(300e3, 0.0, 51.6, 250.0),
            ams: (171.1778, 330.8833),
            otis: (200.4568, 330.3483),
        },
        Case {
            id: 37,
            family: I516,
            target: M51(500e3, 0.0, 51.6, 250.0),
            ams: (196.6761, 337.2291),
            otis: (159.8574, 339.3094),
        },
        Case {
            id: 38,
            family: I516,
            target: M51(1000e3, 0.0, 51.6, 250.0),
            ams: (248.9145, 378.2907),
            otis: (337.8690, 380.0354),
        },
    ]
}

#[test]
fn val_report_mode41_mode51_cases_20_to_38_and_cost_ordering() {
    // Orderings of exo-test-state.md, each checked in one gravity model ([`burn_in_model_of`]):
    // t(31) ≤ t(41) ≤ t(51) and t(43) ≤ t(51), pairing Mode 41 case n (20–27) with Mode 31
    // case n − 19 and Mode 51 case n + 8, and Mode 51 case n (28–35) with Mode 43 case n − 19.
    let m31 = mode31_cases();
    let m43 = mode43_cases();
    let m51 = mode51_cases();
    let s51: Vec<ExoSolution> = m51.iter().map(|c| check_with(c, BURN_TOL_41_51_S)).collect();
    for (k, c41) in mode41_cases().iter().enumerate() {
        let s41 = check_with(c41, BURN_TOL_41_51_S);
        let t41 = s41.final_burn_duration_s();
        let t31 = burn_in_model_of(&m31[k], &s41);
        let t41_in_51 = burn_in_model_of(c41, &s51[k]);
        let t51 = s51[k].final_burn_duration_s();
        println!(
            "  t31 {t31:.4} <= t41 {t41:.4} (in the Mode 51 model {t41_in_51:.4}) <= t51 {t51:.4}"
        );
        assert!(t31 <= t41 + 1e-6, "case {}: t41 {t41} < t31 {t31}", c41.id);
        assert!(t41_in_51 <= t51 + 1e-6, "case {}: t41 {t41_in_51} > t51 {t51}", c41.id);
    }
    for (k, c51) in m51.iter().enumerate().take(8) {
        let t43 = burn_in_model_of(&m43[k], &s51[k]);
        let t51 = s51[k].final_burn_duration_s();
        assert!(t43 <= t51 + 1e-6, "case {}: t51 {t51} < t43 {t43}", c51.id);
    }
}
