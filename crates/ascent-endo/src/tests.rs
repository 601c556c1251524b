//! Crate-level tests: AD costate vs finite differences of H, AD vs FD Jacobian blocks, the two
//! linear solvers, the vacuum limit and the X-33 end-to-end case.

use crate::continuation::{ContinuationOptions, linear_guess, solve_with_continuation};
use crate::control::AlphaStatus;
use crate::costate::{costate_rate, hamiltonian, rhs};
use crate::dynamics::EndoModel;
use crate::final_time::{FinalTimeOptions, Start, solve_free_final_time, target_energy_nd};
use crate::linear::{BandedSolver, BlockSolver, SparseLuSolver};
use crate::newton::NewtonOptions;
use crate::testkit::*;
use crate::transcription::{Block, BlockJacobian, FdSystem, JacobianMethod, Mesh, NY};
use ascent_modes::FourConstraint;
use nalgebra::{SMatrix, Vector3};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};

/// A sample point (t, y) in the atmospheric flight envelope: altitude `alt_m`, Earth-relative
/// speed `speed_m_s` at flight-path angle `gamma`, primer direction at angle `dphi` from V_r.
fn sample_point(
    model: &EndoModel,
    alt_m: f64,
    speed_m_s: f64,
    gamma: f64,
    dphi: f64,
    pr: [f64; 3],
) -> (f64, [f64; NY]) {
    let sc = *model.scales();
    let r0 = initial_state().position_m.norm();
    let r = Vector3::new(r0 + alt_m, 0.0, 0.0) / sc.length_m();
    let dir = Vector3::new(gamma.sin(), 0.02, gamma.cos()).normalize();
    let v = model.omega_nd().cross(&r) + dir * speed_m_s / sc.speed_m_s();
    let pdir = Vector3::new((gamma + dphi).sin(), -0.01, (gamma + dphi).cos()).normalize();
    let pv = pdir * 0.9;
    let t = sc.nd_time(60.0);
    (t, [r[0], r[1], r[2], v[0], v[1], v[2], pr[0], pr[1], pr[2], pv[0], pv[1], pv[2]])
}

/// Relative tolerance of AD vs central differences (FD truncation ~1e-9 relative, round-off
/// ~1e-10; the second-order model terms are themselves central differences).
const AD_FD_REL_TOL: f64 = 1e-6;
/// Relative step of the central differences of H: truncation (δ/H_ρ)²/6 ≈ 1e-9 relative for a
/// 7 km density scale height (δ ≈ 0.6 m), round-off ≈ 1e-16·|H|/δ ≈ 1e-9 relative.
const COSTATE_FD_STEP: f64 = 1e-7;
/// The central difference is repeated with the step divided by this ratio; at smooth points the
/// two agree to O(δ²) (far inside `AD_FD_REL_TOL`).
const FD_CONSISTENCY_RATIO: f64 = 4.0;

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// Costate equations by AD = −∂H/∂x by central differences of H at fixed 1_b (and fixed
    /// λ_qα on the constrained arc).
    #[test]
    fn costate_ad_matches_central_differences_of_h(
        alt in 500.0..70_000.0f64,
        speed in 50.0..2500.0f64,
        gamma in 0.2..1.3f64,
        dphi in -0.3..0.3f64,
        pr in proptest::array::uniform3(-2.0..2.0f64),
        constrained in proptest::bool::ANY,
        windy in proptest::bool::ANY,
    ) {
        let q = if constrained { Some(Q_ALPHA_LIMIT) } else { None };
        let model = crate::testkit::x33_model_full(LAUNCH_MASS_KG, q, None, windy);
        let (t, y) = sample_point(&model, alt, speed, gamma, dphi, pr);
        let x: [f64; 6] = std::array::from_fn(|i| y[i]);
        let p: [f64; 6] = std::array::from_fn(|i| y[6 + i]);
        let ev = rhs(&model, t, &y);
        let ctrl = ev.control;
        let is_c = ctrl.status == AlphaStatus::QAlphaLimited;
        let (_, ad) = costate_rate(&model, t, &x, &p, &ctrl);
        let mut scale: f64 = 1e-3;
        let mut fd = [0.0; 6];
        let mut fd_fine = [0.0; 6];
        let central = |i: usize, d: f64| {
            let (mut xp, mut xm) = (x, x);
            xp[i] += d;
            xm[i] -= d;
            let hp = hamiltonian(&model, t, &xp, &p, &ctrl.one_b, ctrl.lambda_q_alpha, is_c).0;
            let hm = hamiltonian(&model, t, &xm, &p, &ctrl.one_b, ctrl.lambda_q_alpha, is_c).0;
            -(hp - hm) / (2.0 * d)
        };
        for i in 0..6 {
            let d = COSTATE_FD_STEP * (1.0 + x[i].abs());
            fd[i] = central(i, d);
            fd_fine[i] = central(i, d / FD_CONSISTENCY_RATIO);
            scale = scale.max(fd[i].abs());
        }
        // The central difference is an oracle only where H is smooth on the scale of the step.
        // US-76 has kinks in dρ/dh and da/dh at its layer bases (documented physics of the
        // standard); a sample within one step (~0.6 m) of a base gives a central difference that
        // mixes both sides and changes with the step, while AD returns the one-sided derivative.
        // Such samples are rejected (proptest fails if too many are, so a systematic AD error
        // cannot hide here).
        let oracle_consistent = (0..6)
            .all(|i| (fd[i] - fd_fine[i]).abs() <= AD_FD_REL_TOL * scale);
        prop_assume!(oracle_consistent, "FD oracle not converged: sample within a step of a kink");
        for i in 0..6 {
            prop_assert!((ad[i] - fd[i]).abs() <= AD_FD_REL_TOL * scale,
                "component {i}: AD {} vs FD {} (scale {scale}), status {:?}", ad[i], fd[i], ctrl.status);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    /// The α root searched near a hint (the root at a perturbed point, as Newton's next
    /// evaluation sees it) is the full-bracket Brent root to the root tolerance, with the same
    /// status and f, and costs no more G evaluations when the hint is close (4 instead of ≈ 12
    /// typically; equal where Brent converges at once, e.g. at negligible dynamic pressure).
    #[test]
    fn hinted_alpha_root_equals_full_bracket_root(
        alt in 500.0..70_000.0f64,
        speed in 50.0..2500.0f64,
        gamma in 0.2..1.3f64,
        dphi in -0.3..0.3f64,
        pr in proptest::array::uniform3(-2.0..2.0f64),
        rel in prop_oneof![Just(0.0), 1e-9..1e-6f64, 1e-4..1e-2f64],
        windy in proptest::bool::ANY,
    ) {
        /// Two bracketed roots with ALPHA_TOL_RAD = 1e-13 differ by at most about twice that.
        const ROOT_AGREEMENT_RAD: f64 = 1e-12;
        let model = crate::testkit::x33_model_full(LAUNCH_MASS_KG, Some(Q_ALPHA_LIMIT), None, windy);
        let (t, y) = sample_point(&model, alt, speed, gamma, dphi, pr);
        // The hint: the root at a point perturbed by `rel` (relative) in V and p_V.
        let mut yh = y;
        for i in [3, 4, 5, 9, 10, 11] {
            yh[i] *= 1.0 + rel * if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        // Evaluated twice there so that the hint carries a slope, as in a Newton run.
        let first = rhs(&model, t, &yh).control.root;
        let hint = crate::costate::rhs_hinted(&model, t, &yh, first.as_ref()).control.root;
        let full = rhs(&model, t, &y);
        let near = crate::costate::rhs_hinted(&model, t, &y, hint.as_ref());
        prop_assert_eq!(full.control.status, near.control.status);
        if let (Some(a), Some(b)) = (full.control.root, near.control.root) {
            prop_assert!((a.alpha_rad - b.alpha_rad).abs() <= ROOT_AGREEMENT_RAD,
                "roots {} vs {} (hint {:?})", a.alpha_rad, b.alpha_rad, hint);
            let df = (0..NY).map(|i| (full.dy[i] - near.dy[i]).abs()).fold(0.0, f64::max);
            prop_assert!(df <= 1e-9, "f differs by {df:e}");
            if rel <= 1e-6 && hint.is_some_and(|h| h.slope.is_finite()) {
                prop_assert!(near.control.root_iterations <= full.control.root_iterations,
                    "{} G evaluations with the hint vs {} without",
                    near.control.root_iterations, full.control.root_iterations);
            }
        } else {
            prop_assert!(full.control.root.is_none() && near.control.root.is_none());
        }
    }
}

/// Central differences of f at (t, y) with relative step `rel` (δ_j = rel·(1 + |y_j|)).
fn fd_jacobian(model: &EndoModel, t: f64, y: &[f64; NY], rel: f64) -> Block {
    let mut j = Block::zeros();
    for c in 0..NY {
        let d = rel * (1.0 + y[c].abs());
        let (mut yp, mut ym) = (*y, *y);
        yp[c] += d;
        ym[c] -= d;
        let (fp, fm) = (rhs(model, t, &yp).dy, rhs(model, t, &ym).dy);
        for r in 0..NY {
            j[(r, c)] = (fp[r] - fm[r]) / (2.0 * d);
        }
    }
    j
}

/// ∂f/∂y by forward AD (through the α root and the AD costate) agrees with central
/// differences of f, unconstrained and on the qα arc, calm and in a wind (the wind's second
/// derivatives enter through the costate's ∂V_w/∂r). As in the costate property test, the
/// central difference is an oracle only where f is smooth on the scale of its step: f contains
/// ∂C/∂M and ∂C/∂α of the PCHIP aero tables, whose second derivatives jump at table knots, and
/// the US-76 layer kinks. A sample whose central differences at two steps disagree (a knot or
/// kink inside the stencil) is redrawn; at most a quarter of the draws may be redrawn.
#[test]
fn jacobian_blocks_ad_match_finite_differences() {
    /// Largest share of draws whose FD oracle is inconsistent.
    const MAX_REJECTED: usize = 4;
    let mut r = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    let (mut case, mut rejected) = (0, 0);
    while case < 18 {
        let constrained = case % 2 == 1;
        let windy = case % 3 == 2;
        let (model, t, y) = random_point_in(&mut r, constrained, windy);
        let (mesh, tc) = jacobian_test_system(&model);
        let sys =
            FdSystem { model: &model, mesh: &mesh, x0: [0.0; 6], terminal: &tc, alpha_hints: None };
        let ja = sys.rhs_jacobian(t, &y, JacobianMethod::ForwardAd);
        let jf = sys.rhs_jacobian(t, &y, JacobianMethod::FiniteDifference);
        let jf_fine =
            fd_jacobian(&model, t, &y, crate::transcription::FD_REL_STEP / FD_CONSISTENCY_RATIO);
        let scale = jf.abs().max().max(1e-3);
        if (jf - jf_fine).abs().max() > AD_FD_REL_TOL * scale {
            rejected += 1;
            assert!(rejected <= MAX_REJECTED, "too many samples with an inconsistent FD oracle");
            continue;
        }
        let err = (ja - jf).abs().max();
        let status = rhs(&model, t, &y).control.status;
        assert!(
            err <= AD_FD_REL_TOL * scale,
            "case {case} ({status:?}, windy {windy}): |AD − FD| = {err:e}, scale {scale:e}"
        );
        case += 1;
    }
    println!("{rejected} draws redrawn (FD oracle inconsistent at a knot or kink)");
}

/// A random point (t, y) of the Jacobian tests on the X-33 model (with the qα limit if
/// `constrained`): altitude 2–60 km, speed 200–2500 m/s, flight-path angle 0.3–1.2 rad, p_V up
/// to 0.2 rad off V_r, p_r components in [−1, 1].
fn random_point(r: &mut rand_pcg::Pcg64Mcg, constrained: bool) -> (EndoModel, f64, [f64; NY]) {
    random_point_in(r, constrained, false)
}

/// As [`random_point`], in the testkit's jet-like wind profile when `windy`.
fn random_point_in(
    r: &mut rand_pcg::Pcg64Mcg,
    constrained: bool,
    windy: bool,
) -> (EndoModel, f64, [f64; NY]) {
    let q_alpha = if constrained { Some(Q_ALPHA_LIMIT) } else { None };
    let model = crate::testkit::x33_model_full(LAUNCH_MASS_KG, q_alpha, None, windy);
    let alt = r.random_range(2_000.0..60_000.0);
    let speed = r.random_range(200.0..2500.0);
    let gamma = r.random_range(0.3..1.2);
    let dphi = r.random_range(-0.2..0.2);
    let pr = [r.random_range(-1.0..1.0), r.random_range(-1.0..1.0), r.random_range(-1.0..1.0)];
    let (t, y) = sample_point(&model, alt, speed, gamma, dphi, pr);
    (model, t, y)
}

/// The mesh and terminal conditions the Jacobian tests' [`FdSystem`] is built on (only its
/// per-point Jacobian is used).
fn jacobian_test_system(model: &EndoModel) -> (Mesh, FourConstraint) {
    let mesh = Mesh::new(model, 0.0, 100.0, 4).unwrap();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, Vector3::z()).unwrap();
    (mesh, tc)
}

/// The AD Jacobian seeding (r, V, p_V) with ∂f/∂p_r filled in analytically equals the
/// 12-direction AD Jacobian (to rounding), on and off the qα arc.
#[test]
fn ad_jacobian_reduced_seed_matches_full_seed() {
    let mut r = rand_pcg::Pcg64Mcg::seed_from_u64(11);
    for case in 0..12 {
        let constrained = case % 2 == 1;
        let (model, t, y) = random_point(&mut r, constrained);
        let (mesh, tc) = jacobian_test_system(&model);
        let sys =
            FdSystem { model: &model, mesh: &mesh, x0: [0.0; 6], terminal: &tc, alpha_hints: None };
        let j9 = sys.rhs_jacobian(t, &y, JacobianMethod::ForwardAd);
        let j12 = sys.rhs_jacobian_ad12(t, &y);
        let scale = j12.abs().max().max(1e-3);
        let err = (j9 - j12).abs().max();
        let status = rhs(&model, t, &y).control.status;
        assert!(
            err <= 1e-12 * scale,
            "case {case} ({status:?}): |J9 − J12| = {err:e}, scale {scale:e}"
        );
    }
}

/// The one-pass hyper-dual Jacobian equals the nested-dual one (to rounding), on and off the
/// qα arc, with and without an α-root hint; its f equals [`rhs_hinted`]'s with the same hint.
#[test]
fn hyperdual_jacobian_equals_nested_dual_jacobian() {
    let mut r = rand_pcg::Pcg64Mcg::seed_from_u64(13);
    let mut constrained_seen = 0;
    for case in 0..16 {
        let constrained = case % 2 == 1;
        let (model, t, y) = random_point(&mut r, constrained);
        let (mesh, tc) = jacobian_test_system(&model);
        let sys =
            FdSystem { model: &model, mesh: &mesh, x0: [0.0; 6], terminal: &tc, alpha_hints: None };
        let eval = rhs(&model, t, &y);
        if eval.control.status == crate::control::AlphaStatus::QAlphaLimited {
            constrained_seen += 1;
        }
        let hint = if case % 4 < 2 { None } else { eval.control.root };
        let nested = sys.rhs_jacobian_nested9(t, &y, hint);
        let (hyper, f) = crate::costate::rhs_jacobian_hyperdual(&model, t, &y, hint.as_ref());
        let scale = nested.abs().max().max(1e-3);
        let err = (hyper - nested).abs().max();
        assert!(
            err <= 1e-12 * scale,
            "case {case}: |J_hyper − J_nested| = {err:e}, scale {scale:e}"
        );
        let dy = crate::costate::rhs_hinted(&model, t, &y, hint.as_ref()).dy;
        for i in 0..NY {
            let d = (f[i] - dy[i]).abs();
            assert!(d <= 1e-13 * (1.0 + dy[i].abs()), "case {case}: f[{i}] differs by {d:e}");
        }
    }
    assert!(constrained_seen > 0, "no draw on the qα arc");
}

/// A random well-conditioned system with the block-bidiagonal structure.
fn random_block_system(m: usize, seed: u64) -> (BlockJacobian, Vec<f64>) {
    let mut r = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    let mut rnd = |s: f64| -> Block { Block::from_fn(|_, _| s * r.random_range(-1.0..1.0)) };
    let lower = (0..m).map(|_| -Block::identity() + rnd(0.05)).collect();
    let upper = (0..m).map(|_| Block::identity() + rnd(0.05)).collect();
    let mut r2 = rand_pcg::Pcg64Mcg::seed_from_u64(seed + 1);
    let terminal = SMatrix::<f64, 6, NY>::from_fn(
        |i, j| if j == 6 + i { 1.0 } else { 0.0 } + 0.1 * r2.random_range(-1.0..1.0),
    );
    let b = (0..NY * (m + 1)).map(|_| r2.random_range(-1.0..1.0)).collect();
    (BlockJacobian { lower, upper, terminal }, b)
}

/// Tolerance of the two solvers' agreement (well-conditioned systems, n ≤ 2412).
const SOLVER_AGREEMENT_TOL: f64 = 1e-10;

/// Sparse LU and banded elimination give the same step, and it solves the system.
#[test]
fn sparse_and_banded_solvers_agree() {
    for (m, seed) in [(3usize, 1u64), (30, 2), (100, 3)] {
        let (jac, b) = random_block_system(m, seed);
        let mut xs = b.clone();
        let mut xb = b.clone();
        let mut sparse = SparseLuSolver::new();
        sparse.solve(&jac, &mut xs).unwrap();
        // Second call reuses the symbolic factorisation.
        let mut xs2 = b.clone();
        sparse.solve(&jac, &mut xs2).unwrap();
        BandedSolver::new().solve(&jac, &mut xb).unwrap();
        let diff = xs.iter().zip(&xb).map(|(a, c)| (a - c).abs()).fold(0.0, f64::max);
        let reuse = xs.iter().zip(&xs2).map(|(a, c)| (a - c).abs()).fold(0.0, f64::max);
        let res = jac.apply(&xb).iter().zip(&b).map(|(a, c)| (a - c).abs()).fold(0.0, f64::max);
        assert!(diff < SOLVER_AGREEMENT_TOL, "M={m}: solvers differ by {diff:e}");
        assert!(reuse == 0.0, "M={m}: symbolic reuse changed the answer by {reuse:e}");
        assert!(res < SOLVER_AGREEMENT_TOL, "M={m}: residual {res:e}");
    }
}

/// The X-33 §6.2 setup at fixed t_f (cold start from the vacuum guess by continuation).
fn x33_fixed(tf_s: f64, m: usize, method: JacobianMethod) -> crate::solution::Solution {
    let model = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    let init = initial_state();
    let (_, _, north) = ksc();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let mesh = Mesh::new(&model, init.time_s, tf_s, m).unwrap();
    let guess = vacuum_guess(0.15, 2.0);
    let y = linear_guess(&model, &mesh, &init, &guess);
    let mut opts = ContinuationOptions::auto();
    opts.newton.jacobian = method;
    solve_with_continuation(&model, &init, &tc, mesh, y, &opts).unwrap()
}

/// Vacuum limit (ε = 0): 1_b is along p_V at every node, and the discrete solution satisfies
/// the Hamiltonian identity dH/dt = ∂H/∂t = |p_V| dT/dt (T = T(t) through m(t) only).
#[test]
fn vacuum_solution_thrusts_along_primer() {
    let mut model = x33_model(None, Some(ACCEL_LIMIT));
    model.set_epsilon(0.0).unwrap();
    let init = initial_state();
    let (_, _, north) = ksc();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let mesh = Mesh::new(&model, init.time_s, 320.0, 40).unwrap();
    let y0 = linear_guess(&model, &mesh, &init, &vacuum_guess(0.15, 2.0));
    let mut y = y0.clone();
    let rep = crate::continuation::newton_at(
        &model,
        &mesh,
        init.nd(&model),
        &tc,
        &mut y,
        &NewtonOptions::auto(),
        &mut crate::newton::NewtonState::new(NewtonOptions::auto().linear),
    )
    .map_err(|e| e.1)
    .unwrap();
    let sol = crate::solution::Solution::from_y(&model, mesh, y, rep, Default::default());
    for n in &sol.nodes {
        let cosang = n.one_b.dot(&n.p_v) / n.p_v.norm();
        assert!((cosang - 1.0).abs() < 1e-12, "1_b not along p_V at t = {}", n.time_s);
        assert_eq!(n.alpha_status, AlphaStatus::Vacuum);
    }
    println!("vacuum: {:?}, m_f = {}", sol.newton, sol.final_mass_kg());
}

/// X-33 at a fixed t_f = 320 s: the cold start through continuation converges, and the
/// atmosphere costs energy: J(ε = 1) > J(ε = 0) (drag and lift-induced losses; the back
/// pressure is present in both).
#[test]
fn x33_fixed_final_time_atmosphere_costs_energy() {
    let full = x33_fixed(320.0, 40, JacobianMethod::ForwardAd);
    let mut vac_model = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    vac_model.set_epsilon(0.0).unwrap();
    let init = initial_state();
    let (_, _, north) = ksc();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let mesh = Mesh::new(&vac_model, init.time_s, 320.0, 40).unwrap();
    let mut y = linear_guess(&vac_model, &mesh, &init, &vacuum_guess(0.15, 2.0));
    let rep = crate::continuation::newton_at(
        &vac_model,
        &mesh,
        init.nd(&vac_model),
        &tc,
        &mut y,
        &NewtonOptions::auto(),
        &mut crate::newton::NewtonState::new(NewtonOptions::auto().linear),
    )
    .map_err(|e| e.1)
    .unwrap();
    let vac = crate::solution::Solution::from_y(&vac_model, mesh, y, rep, Default::default());
    println!(
        "fixed t_f = 320 s: J(1) = {}, J(0) = {}, {:?}",
        full.final_energy_nd, vac.final_energy_nd, full.counters
    );
    assert!(full.final_energy_nd > vac.final_energy_nd);
}

/// X-33 §6.2 end to end (launch mass 137 t, surrogate aero): cold start, continuation, secant
/// on t_f to the circular speed at 185.2 km, |qα| ≤ 626.74 N·rad/m², T ≤ 4 g.
#[test]
fn x33_free_final_time() {
    /// Constraint slack: the Newton tolerance 1e-9 (nd) on the defects.
    const REL_SLACK: f64 = 1e-6;
    let model = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    let init = initial_state();
    let (_, _, north) = ksc();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let j_star = target_energy_nd(r_star(), 1.0 / r_star().sqrt());
    let guess = vacuum_guess(0.15, 2.0);
    let opts = FinalTimeOptions::auto(40);
    let sol = solve_free_final_time(&model, &init, &tc, j_star, 320.0, Start::Cold(&guess), &opts)
        .unwrap();
    let max_qa = sol.nodes.iter().map(|n| n.q_alpha_pa_rad).fold(0.0, f64::max);
    let max_acc = sol.nodes.iter().map(|n| n.thrust_accel_m_s2).fold(0.0, f64::max);
    println!(
        "t_f = {} s, m_f = {} kg, {:?}, {:?}, max qa {max_qa}, max accel {max_acc}",
        sol.final_time_s(),
        sol.final_mass_kg(),
        sol.counters,
        sol.newton
    );
    for n in sol.nodes.iter().step_by(4) {
        println!(
            "t {:7.2} h {:9.1} v {:8.1} alpha {:6.2} deg q {:8.1} qa {:7.1} {:?}",
            n.time_s,
            n.position_m.norm() - init.position_m.norm(),
            n.velocity_m_s.norm(),
            n.alpha_rad.to_degrees(),
            n.q_pa,
            n.q_alpha_pa_rad,
            n.alpha_status
        );
    }
    assert!(max_qa <= Q_ALPHA_LIMIT * (1.0 + REL_SLACK), "q alpha {max_qa}");
    assert!(max_acc <= ACCEL_LIMIT * (1.0 + REL_SLACK), "accel {max_acc}");
    let sc = model.scales();
    let last = sol.nodes.last().unwrap();
    let rf = last.position_m / sc.length_m();
    let vf = last.velocity_m_s / sc.speed_m_s();
    assert!((rf.norm() - r_star()).abs() < 1e-8, "r_f {}", rf.norm());
    assert!((vf.norm() - 1.0 / r_star().sqrt()).abs() < 1e-8, "V_f {}", vf.norm());
    assert!(rf.dot(&vf).abs() < 1e-8, "gamma_f not 0");
    let h = rf.cross(&vf);
    let inc = (h.dot(&north) / h.norm()).acos();
    assert!((inc - TARGET_INC_RAD).abs() < 1e-8, "inclination {inc}");
    assert!(sol.nodes.iter().any(|n| n.alpha_status == AlphaStatus::QAlphaLimited));
}

/// FD (report §5.2) and AD Jacobians: both converge on the X-33 fixed-t_f problem to the same
/// solution; iteration counts and wall time are printed for the report (the timing comparison
/// proper is `benches/jacobian.rs`).
#[test]
fn x33_fd_and_ad_jacobians_reach_the_same_solution() {
    /// Agreement of the two converged solutions (nd), limited by the FD Jacobian's accuracy
    /// only through the Newton path (both satisfy ‖E‖ ≤ 1e-9).
    const SOLUTION_AGREEMENT_ND: f64 = 1e-7;
    let t = std::time::Instant::now();
    let ad = x33_fixed(330.0, 40, JacobianMethod::ForwardAd);
    let t_ad = t.elapsed();
    let t = std::time::Instant::now();
    let fd = x33_fixed(330.0, 40, JacobianMethod::FiniteDifference);
    let t_fd = t.elapsed();
    let diff = ad
        .unknowns_nd()
        .iter()
        .zip(fd.unknowns_nd())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "AD: {:?} in {t_ad:?}; FD: {:?} in {t_fd:?}; max diff {diff:e}",
        ad.counters, fd.counters
    );
    assert!(diff < SOLUTION_AGREEMENT_ND, "AD and FD solutions differ by {diff:e}");
}

/// Closed-loop warm start: re-mesh the converged solution onto [t₁, t_f] from its own state at
/// the second node and solve at ε = 1 directly (no continuation) in a few iterations.
#[test]
fn x33_warm_start_next_cycle() {
    /// A warm start from a neighbouring solution should need only a handful of iterations.
    const MAX_WARM_ITERATIONS: usize = 6;
    let model = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    let (_, _, north) = ksc();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let sol = x33_fixed(336.0, 40, JacobianMethod::ForwardAd);
    let n1 = sol.nodes[1];
    let next = crate::continuation::InitialState {
        time_s: n1.time_s,
        position_m: n1.position_m,
        velocity_m_s: n1.velocity_m_s,
    };
    let (mesh, y) = sol.remesh(&model, next.time_s, 336.0, 40).unwrap();
    let warm = crate::continuation::solve_warm(&model, &next, &tc, mesh, y, &NewtonOptions::auto())
        .unwrap();
    assert!(warm.newton.iterations <= MAX_WARM_ITERATIONS, "warm start took {:?}", warm.newton);
    // The command of the new cycle is close to the old solution's 1_b at that time.
    let ang = warm.command().one_b.dot(&n1.one_b).clamp(-1.0, 1.0).acos();
    assert!(ang < 0.02, "command moved by {ang} rad");
}

/// A warm solve without its node table gives the final state the node table gives, bit for
/// bit (what `ascent-link`'s fixed point reads from its intermediate endo solves).
#[test]
fn warm_solve_without_nodes_has_the_node_tables_final_state() {
    let model = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    let (_, _, north) = ksc();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let sol = x33_fixed(336.0, 40, JacobianMethod::ForwardAd);
    let n1 = sol.nodes[1];
    let next = crate::continuation::InitialState {
        time_s: n1.time_s,
        position_m: n1.position_m,
        velocity_m_s: n1.velocity_m_s,
    };
    let (mesh, y) = sol.remesh(&model, next.time_s, 336.0, 40).unwrap();
    let opts = NewtonOptions::auto();
    let mut state = crate::NewtonState::new(opts.linear);
    let partial =
        crate::solve_warm_without_nodes(&model, &next, &tc, mesh, y, &opts, &mut state).unwrap();
    let (r_m, v_m_s) = partial.final_position_velocity(&model);
    let y_nd = partial.unknowns_nd().to_vec();
    let newton_iterations = partial.counters().newton_iterations;
    let full = partial.complete(&model).unwrap();
    let last = full.nodes.last().unwrap();
    assert_eq!(full.nodes.len(), 41);
    assert_eq!((r_m, v_m_s), (last.position_m, last.velocity_m_s));
    assert_eq!(full.unknowns_nd(), y_nd.as_slice());
    assert_eq!(full.counters.newton_iterations, newton_iterations);
    assert!(newton_iterations >= 1);
}

/// A chain of warm guidance cycles (X-33 example, 30 nodes, every 10 s from 5 s to 205 s,
/// each from the previous solution's state 10 s later): carrying the LU factors from cycle to
/// cycle (chord steps, `crate::newton`) gives the same t_f and final state as solving every
/// cycle with fresh Jacobians, to the solver tolerances.
#[test]
fn warm_cycles_with_carried_factors_match_fresh_jacobians() {
    use crate::example::{
        COLD_GUESS, T_F_GUESS_S, X33Mission, target_energy_nd, vacuum_guess, x33_problem,
    };
    use crate::final_time::{FinalTimeOptions, Start, solve_free_final_time};
    let (model, tc, init) = x33_problem(X33Mission::I51_6).unwrap();
    let opts = FinalTimeOptions::auto(30);
    let solve = |s: &crate::continuation::InitialState, tf: f64, start: Start<'_>| {
        solve_free_final_time(&model, s, tc.as_ref(), target_energy_nd(), tf, start, &opts).unwrap()
    };
    let guess = vacuum_guess(COLD_GUESS.0, COLD_GUESS.1);
    let mut prev = solve(&init, T_F_GUESS_S, Start::Cold(&guess));
    let (mut jac_carried, mut jac_fresh) = (0, 0);
    for _ in 0..20 {
        let t = prev.nodes[0].time_s + 10.0;
        let n = &prev.nodes;
        let j = n.partition_point(|x| x.time_s <= t).clamp(1, n.len() - 1);
        let w = (t - n[j - 1].time_s) / (n[j].time_s - n[j - 1].time_s);
        let next = crate::continuation::InitialState {
            time_s: t,
            position_m: n[j - 1].position_m * (1.0 - w) + n[j].position_m * w,
            velocity_m_s: n[j - 1].velocity_m_s * (1.0 - w) + n[j].velocity_m_s * w,
        };
        let mut stripped = prev.clone();
        stripped.factors = None;
        let fresh = solve(&next, prev.final_time_s(), Start::Warm(&stripped));
        let carried = solve(&next, prev.final_time_s(), Start::Warm(&prev));
        jac_carried += carried.counters.jacobian_evals;
        jac_fresh += fresh.counters.jacobian_evals;
        assert!(
            (carried.final_time_s() - fresh.final_time_s()).abs() < 1e-6,
            "t = {t}: t_f {} vs {}",
            carried.final_time_s(),
            fresh.final_time_s()
        );
        let (a, b) = (carried.nodes.last().unwrap(), fresh.nodes.last().unwrap());
        assert!((a.position_m - b.position_m).norm() < 1e-3, "t = {t}: final position");
        assert!((a.velocity_m_s - b.velocity_m_s).norm() < 1e-4, "t = {t}: final velocity");
        let ang = carried.command().one_b.dot(&fresh.command().one_b).clamp(-1.0, 1.0).acos();
        assert!(ang < 1e-6, "t = {t}: command differs by {ang} rad");
        prev = carried;
    }
    println!("20 cycles: {jac_carried} Jacobians with carried factors, {jac_fresh} fresh");
    assert!(jac_carried <= jac_fresh);
}

/// A two-stage variant (the same engine, 3 t dropped at t = 150 s): the staging time is a mesh
/// node and the free-t_f problem still converges from a cold start.
#[test]
fn two_stage_vehicle_stages_on_a_node_and_converges() {
    let (_, _, north) = ksc();
    let staging_s = 150.0;
    let model = x33_two_stage_model(staging_s, 3000.0);
    let one = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    let init = initial_state();
    let mesh = Mesh::new(&model, init.time_s, 340.0, 40).unwrap();
    let sc = *model.scales();
    assert!(
        mesh.times_nd().iter().any(|&t| (sc.dim_time(t) - staging_s).abs() < 1e-9),
        "staging time is not a node"
    );
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let j_star = target_energy_nd(r_star(), 1.0 / r_star().sqrt());
    let guess = vacuum_guess(0.15, 2.0);
    let sol = solve_free_final_time(
        &model,
        &init,
        &tc,
        j_star,
        340.0,
        Start::Cold(&guess),
        &FinalTimeOptions::auto(40),
    )
    .unwrap();
    let single = solve_free_final_time(
        &one,
        &init,
        &tc,
        j_star,
        340.0,
        Start::Cold(&guess),
        &FinalTimeOptions::auto(40),
    )
    .unwrap();
    println!(
        "two-stage t_f = {} s, m_f = {} kg; single stage t_f = {} s",
        sol.final_time_s(),
        sol.final_mass_kg(),
        single.final_time_s()
    );
    // Dropping mass lowers the burn time needed.
    assert!(sol.final_time_s() < single.final_time_s());
}

/// Intervals of the five-constraint test: the §6.2 open-loop 100, with the example's t_f guess
/// (330 s), i.e. the `cargo xtask vv endo` setup. Found when the unit tests moved to the full
/// fixture aero table: from t_f = 336 s this mission fails — at M = 40 the last secant solve
/// stalls at ‖E‖ = 8.3e-8 (line search failed, the table-knot limitation of the crate doc), at
/// M = 100 the secant's back-off loop runs out of iterations (J − J* = 0.014).
const FIVE_CONSTRAINT_INTERVALS: usize = 100;

/// §6.2 third mission: the five-constraint insertion (i = 51.6°, Ω = −104°) converges from a
/// cold start; the final state lies in the target plane.
#[test]
fn x33_five_constraint_converges() {
    /// Plane residual |r̂ᵀ1_h| allowed at the converged solution (nd, Newton tolerance 1e-9).
    const PLANE_TOL: f64 = 1e-8;
    let model = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    let init = initial_state();
    let h = plane_normal(TARGET_INC_RAD, (-104.0_f64).to_radians());
    let tc = ascent_modes::FiveConstraint::new(r_star(), h).unwrap();
    let j_star = target_energy_nd(r_star(), 1.0 / r_star().sqrt());
    let guess = vacuum_guess(0.15, 2.0);
    let sol = solve_free_final_time(
        &model,
        &init,
        &tc,
        j_star,
        crate::example::T_F_GUESS_S,
        Start::Cold(&guess),
        &FinalTimeOptions::auto(FIVE_CONSTRAINT_INTERVALS),
    )
    .unwrap();
    let rf = sol.nodes.last().unwrap().position_m / model.scales().length_m();
    println!(
        "five-constraint: t_f = {} s, m_f = {} kg, {:?}",
        sol.final_time_s(),
        sol.final_mass_kg(),
        sol.counters
    );
    assert!(rf.normalize().dot(&h).abs() < PLANE_TOL);
}

/// Winds (§6.3): starting from the zero-wind solution, the fixed-t_f problem with a 60 m/s
/// jet-like profile converges at ε = 1 directly, as the report warm-starts its wind cases.
#[test]
fn x33_wind_case_warm_starts_from_calm_solution() {
    let calm = x33_fixed(336.0, 40, JacobianMethod::ForwardAd);
    let windy = crate::testkit::x33_model_full(
        LAUNCH_MASS_KG,
        Some(Q_ALPHA_LIMIT),
        Some(ACCEL_LIMIT),
        true,
    );
    let init = initial_state();
    let (_, _, north) = ksc();
    let tc = FourConstraint::new(r_star(), TARGET_INC_RAD, 0.0, north).unwrap();
    let (mesh, y) = calm.remesh(&windy, init.time_s, 336.0, 40).unwrap();
    let sol = crate::continuation::solve_warm(&windy, &init, &tc, mesh, y, &NewtonOptions::auto())
        .unwrap();
    let max_qa = sol.nodes.iter().map(|n| n.q_alpha_pa_rad).fold(0.0, f64::max);
    println!(
        "wind: {:?}, J {} vs calm {}, max qa {max_qa}",
        sol.newton, sol.final_energy_nd, calm.final_energy_nd
    );
    assert!(max_qa <= Q_ALPHA_LIMIT * (1.0 + 1e-6));
    assert!(
        (sol.final_energy_nd - calm.final_energy_nd).abs() > 1e-6,
        "the wind must change the optimum"
    );
}

/// A graded mesh (`MeshGrading`): the dense part has `density_ratio` times shorter steps than
/// the rest (one interval may straddle the switch), the staging time of a two-stage vehicle is
/// a node, the ends are exact, and `density_ratio = 1` gives the uniform mesh bit for bit.
#[test]
fn graded_mesh_has_the_stated_density_and_keeps_staging_on_a_node() {
    use crate::transcription::MeshGrading;
    let staging_s = 150.0;
    let model = x33_two_stage_model(staging_s, 3000.0);
    let sc = *model.scales();
    let grading = MeshGrading { dense_until_s: 100.0, density_ratio: 2.0 };
    let mesh = Mesh::graded(&model, 5.0, 340.0, 30, Some(&grading)).unwrap();
    let t: Vec<f64> = mesh.times_nd().iter().map(|&x| sc.dim_time(x)).collect();
    assert_eq!(t.len(), 31);
    assert!((t[0] - 5.0).abs() < 1e-9 && (t[30] - 340.0).abs() < 1e-9);
    assert!(t.iter().any(|&x| (x - staging_s).abs() < 1e-9), "staging time is not a node");
    let steps: Vec<(f64, f64)> = t.windows(2).map(|w| (w[0], w[1] - w[0])).collect();
    let dense: Vec<f64> =
        steps.iter().filter(|(a, h)| a + h <= 100.0 + 1e-9).map(|s| s.1).collect();
    let after: Vec<f64> = steps.iter().filter(|(a, _)| *a >= 150.0 - 1e-9).map(|s| s.1).collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(dense.len() >= 5 && after.len() >= 5);
    let ratio = mean(&after) / mean(&dense);
    assert!((ratio - 2.0).abs() < 0.25, "step ratio {ratio}");
    let flat = MeshGrading { dense_until_s: 100.0, density_ratio: 1.0 };
    assert_eq!(
        Mesh::graded(&model, 5.0, 340.0, 30, Some(&flat)).unwrap(),
        Mesh::new(&model, 5.0, 340.0, 30).unwrap()
    );
    let bad = MeshGrading { dense_until_s: 100.0, density_ratio: 0.5 };
    assert!(Mesh::graded(&model, 5.0, 340.0, 30, Some(&bad)).is_err());
}

/// Flying a solution ([`crate::solution::Solution::flown_state`], RK4 on the model with the
/// nodes' 1_b interpolated) reaches the solution's own node states to the transcription's
/// accuracy, which falls as h² (midpoint rule): at the first node ≥ 40 s after the start
/// (≈ 50 s) the gap is 43.8 m / 1.12 m/s at 30 intervals and 10.4 m / 0.27 m/s at 60, a ratio
/// of 0.24 ≈ (30/60)².
#[test]
fn flown_state_meets_the_nodes_to_second_order() {
    use crate::example::{X33Mission, x33_cold_solution, x33_problem};
    let (model, tc, init) = x33_problem(X33Mission::I51_6).unwrap();
    let gap = |m: usize| {
        let sol =
            x33_cold_solution(&model, &init, tc.as_ref(), &FinalTimeOptions::auto(m)).unwrap();
        let k = sol.nodes.iter().position(|n| n.time_s >= init.time_s + 40.0).unwrap();
        let n = &sol.nodes[k];
        let f = sol.flown_state(&model, n.time_s);
        ((f.position_m - n.position_m).norm(), (f.velocity_m_s - n.velocity_m_s).norm(), n.time_s)
    };
    let (g30, g60) = (gap(30), gap(60));
    let (r_ratio, v_ratio) = (g60.0 / g30.0, g60.1 / g30.1);
    assert!(g30.0 < 100.0 && g30.1 < 3.0, "{g30:?}");
    assert!(
        (0.18..0.32).contains(&r_ratio) && (0.18..0.32).contains(&v_ratio),
        "{r_ratio} {v_ratio}"
    );
}
