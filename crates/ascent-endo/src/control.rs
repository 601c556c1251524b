//! The optimal control for a given state and costate (§4.6–§4.7): the angle of attack from the
//! optimality condition eq. (33) solved by a bracketed Brent iteration, the body axis 1_b* of
//! eq. (34), the |qα| ≤ Q_α path constraint (eqs. 35–41) with its multiplier λ_qα, and the
//! closed-loop max-q throttle law (eqs. 49–52).
//!
//! # The α equation
//! With Φ = ∠(p_V, V_r) ∈ [0, π] and the body axis in the (p_V, V_r) plane at total angle of
//! attack α from V_r, eq. (40) gives
//!
//! ```text
//! ∂H/∂α = p_V G(α),  G(α) = (T − A + N_α) sin(Φ − α) − (A_α + N) cos(Φ − α)
//! ```
//!
//! and eq. (33) is G(α) = 0. At α = 0 (C_A even, C_N odd) G = (T − A + N_α) sin Φ > 0 whenever
//! the thrust exceeds the drag; at α = Φ, G = −(A_α + N) ≤ 0 for a statically normal vehicle.
//! So the physically meaningful root lies in the bracket [0, Φ] (the body axis between the
//! relative wind and the primer vector), where it is a maximum of H. We solve it with Brent's
//! method (derivative-free: the models have no second α-derivatives). If G does not change sign
//! on [0, Φ] (thrust below drag, unusual tables), the α of largest H on a 33-point grid of
//! [0, Φ] is returned and flagged [`AlphaStatus::NoBracket`] — never an unhandled failure.
//!
//! # Starting from the previous root ([`AlphaHint`])
//! Newton evaluates f at the same interval midpoint again and again with states that differ
//! little, so the root moves little. Given the root α_h and slope G_α of an earlier evaluation
//! there, the bracket is found near α_h instead of [0, Φ]: G(α_h), then a step
//! d = −1.1·G(α_h)/G_α (the secant prediction, 10 % past it so that it normally brackets the
//! root) growing ×4 until G changes sign; then one regula-falsi point α_x of the bracket, kept
//! if its Newton error estimate |G(α_x)/G_α| is below half of [`ALPHA_TOL_RAD`], else Brent on
//! the sub-bracket with its end values.
//! Every root is still **bracketed** and converged to [`ALPHA_TOL_RAD`]; if the search reaches
//! 0 or Φ without a sign change, the full-bracket solve above runs (so the hint changes the cost,
//! not the outcome: same root to the tolerance, test `hinted_alpha_root_equals_full_bracket_root`).
//! X-33 warm cycle: 4–5 G evaluations per root instead of ≈ 12 (`docs/benchmarks.md`).
//!
//! # Degenerate cases (explicit)
//! - Vacuum (ε = 0 or ρ = 0): A = N = 0, G = T sin(Φ − α), α = Φ, 1_b = 1_pV (primer vector).
//! - V_r → 0 (lift-off; |V_r| < [`VR_MIN_ND`]): no aerodynamic force, 1_b = 1_pV.
//! - Φ → 0 (p_V ∥ V_r): α = 0, 1_b = 1_Vr = 1_pV.
//! - Φ → π (p_V antiparallel to V_r, the plane of eq. 34 undefined): 1_b = 1_pV (α = π).
//! - p_V = 0: H does not depend on 1_b; 1_b = 1_Vr.
//!
//! # Derivatives through the root (AD Jacobian)
//! The root is found in f64; one Newton correction in dual arithmetic,
//! α = α₀ − G(α₀; x)/G_α(α₀), gives α the derivative of the implicit function, −G_x/G_α
//! (G_α by a central difference in f64, [`G_ALPHA_STEP_RAD`]). On a qα-constrained arc α = Q_α/q(x)
//! directly (eq. 41).

use crate::dual::V3;
use crate::dynamics::{EndoModel, Env};
use num_dual::DualNum;

/// |V_r| below which the relative wind is treated as zero (nd; 8e-6 m/s).
pub const VR_MIN_ND: f64 = 1e-9;
/// sin Φ below which p_V and V_r are treated as parallel.
pub const SIN_PHI_MIN: f64 = 1e-10;
/// Brent tolerance on α, rad.
pub const ALPHA_TOL_RAD: f64 = 1e-13;
/// Step of the central difference of G(α) for the implicit derivative, rad.
pub const G_ALPHA_STEP_RAD: f64 = 1e-6;
/// First step of the hinted bracket search when the hint has no usable slope, rad.
pub const HINT_STEP_RAD: f64 = 1e-6;
/// Largest number of growing steps of the hinted bracket search before the full bracket.
const HINT_MAX_STEPS: usize = 12;

/// The root of eq. (33) found at one point and the slope of G there: where to look for the
/// root at a nearby point (module doc, "Starting from the previous root").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlphaHint {
    /// The root α, rad.
    pub alpha_rad: f64,
    /// G_α = dG/dα near the root (secant over the last bracket), 1/rad; NaN if unknown.
    pub slope: f64,
}

/// How α was obtained (module doc, "Degenerate cases").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AlphaStatus {
    /// Root of eq. (33) bracketed in [0, Φ].
    Root,
    /// No aerodynamic force: α = Φ, 1_b along p_V.
    Vacuum,
    /// |V_r| ≈ 0: 1_b along p_V.
    LiftOff,
    /// p_V ∥ V_r: α = 0.
    Aligned,
    /// p_V antiparallel to V_r: 1_b along p_V.
    Opposed,
    /// p_V = 0: 1_b along V_r.
    ZeroPrimer,
    /// G(α) had no sign change on [0, Φ]: α maximises H on a grid (flagged).
    NoBracket,
    /// The |qα| ≤ Q_α constraint is active: α = Q_α/q (eq. 41).
    QAlphaLimited,
}

/// The optimal control at one point, in dual type `D`.
#[derive(Debug, Clone, Copy)]
pub struct Control<D> {
    /// Body axis 1_b* (eq. 34), unit vector in the plumbline frame.
    pub one_b: V3<D>,
    /// Total angle of attack α, rad.
    pub alpha: D,
    /// Φ = ∠(p_V, V_r), rad (f64).
    pub phi_rad: f64,
    /// λ_qα of eq. (39) (0 off the constrained arc), per Pa.
    pub lambda_q_alpha: D,
    /// How α was obtained.
    pub status: AlphaStatus,
    /// Evaluations of G(α) by the root search (bracket ends included).
    pub root_iterations: usize,
    /// The unconstrained root of eq. (33) and G's slope there (before the qα limit), if G was
    /// bracketed: the hint for the next evaluation nearby.
    pub root: Option<AlphaHint>,
}

/// G(α) of eq. (40) divided by p_V, in f64 (module doc).
fn g_alpha_f64(model: &EndoModel, t_nd: f64, env: &Env<f64>, phi: f64, alpha: f64) -> f64 {
    let c = model.aero(t_nd, env.mach, alpha);
    let k = env.kv2;
    let (a, n, aa, na) = (k * c.c_a, k * c.c_n, k * c.c_a_alpha, k * c.c_n_alpha);
    (env.thrust - a + na) * (phi - alpha).sin() - (aa + n) * (phi - alpha).cos()
}

/// H(α)/p_V restricted to the (p_V, V_r) plane: (T − A) cos(Φ − α) + N sin(Φ − α).
fn h_alpha_f64(model: &EndoModel, t_nd: f64, env: &Env<f64>, phi: f64, alpha: f64) -> f64 {
    let c = model.aero(t_nd, env.mach, alpha);
    let k = env.kv2;
    (env.thrust - k * c.c_a) * (phi - alpha).cos() + k * c.c_n * (phi - alpha).sin()
}

/// G(α) of eq. (40)/p_V in dual type `D`.
fn g_alpha_dual<D: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    env: &Env<D>,
    phi: D,
    alpha: D,
) -> D {
    let c = model.aero(t_nd, env.mach, alpha);
    let k = env.kv2;
    let (a, n, aa, na) = (k * c.c_a, k * c.c_n, k * c.c_a_alpha, k * c.c_n_alpha);
    (env.thrust - a + na) * (phi - alpha).sin() - (aa + n) * (phi - alpha).cos()
}

/// Brent's method on [a, b] with f(a)·f(b) ≤ 0; returns (root, iterations).
/// (R. P. Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4.)
pub fn brent(mut f: impl FnMut(f64) -> f64, a0: f64, b0: f64, tol: f64) -> (f64, usize) {
    let (fa, fb) = (f(a0), f(b0));
    let (x, it, _) = brent_with_values(f, (a0, fa), (b0, fb), tol);
    (x, it)
}

/// [`brent`] with f(a), f(b) already known; also returns the slope of f over the final
/// bracket (NaN if the root was an end point).
fn brent_with_values(
    mut f: impl FnMut(f64) -> f64,
    (a0, fa0): (f64, f64),
    (b0, fb0): (f64, f64),
    tol: f64,
) -> (f64, usize, f64) {
    let (mut a, mut b) = (a0, b0);
    let (mut fa, mut fb) = (fa0, fb0);
    if fa == 0.0 {
        return (a, 0, f64::NAN);
    }
    if fb == 0.0 {
        return (b, 0, f64::NAN);
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for it in 1..=100 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            let slope = if c != b { (fc - fb) / (c - b) } else { f64::NAN };
            return (b, it, slope);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    (b, 100, f64::NAN)
}

/// The root of `g` (decreasing through its root in [0, Φ]) bracketed near the hint (module doc):
/// (root, G evaluations, slope), or `None` if no sign change was found before 0 or Φ.
fn hinted_root(g: impl Fn(f64) -> f64, phi: f64, hint: &AlphaHint) -> Option<(f64, usize, f64)> {
    if !(hint.alpha_rad.is_finite() && hint.alpha_rad > 0.0 && hint.alpha_rad < phi) {
        return None;
    }
    let (mut a, mut ga) = (hint.alpha_rad, g(hint.alpha_rad));
    let mut evals = 1;
    if !ga.is_finite() {
        return None;
    }
    if ga == 0.0 {
        return Some((a, evals, hint.slope));
    }
    // G decreases through the root: the root lies above α_h if G(α_h) > 0.
    let dir = ga.signum();
    let predicted =
        if hint.slope < 0.0 && hint.slope.is_finite() { -1.1 * ga / hint.slope } else { 0.0 };
    let mut d = if predicted * dir > 0.0 { predicted } else { dir * HINT_STEP_RAD };
    for _ in 0..HINT_MAX_STEPS {
        let b = (a + d).clamp(0.0, phi);
        let gb = g(b);
        evals += 1;
        if !gb.is_finite() {
            return None;
        }
        if gb * ga <= 0.0 {
            let slope = (gb - ga) / (b - a);
            // One regula-falsi point; accepted if its Newton error estimate |G/G_α| is below
            // half the tolerance (G is near-linear on the small bracket), else Brent on the
            // sub-bracket that keeps the sign change.
            let x = if slope != 0.0 { (a - ga / slope).clamp(a.min(b), a.max(b)) } else { b };
            let gx = g(x);
            evals += 1;
            if !gx.is_finite() {
                return None;
            }
            if gx.abs() <= 0.5 * ALPHA_TOL_RAD * slope.abs() {
                return Some((x, evals, slope));
            }
            let (lo, hi) = if gx * ga > 0.0 { ((x, gx), (b, gb)) } else { ((a, ga), (x, gx)) };
            let (root, it, _) = brent_with_values(&g, lo, hi, ALPHA_TOL_RAD);
            // `it` counts Brent's loop passes; the last one evaluates nothing.
            return Some((root, evals + it.saturating_sub(1), slope));
        }
        if b == 0.0 || b == phi {
            return None;
        }
        (a, ga) = (b, gb);
        d *= 4.0;
    }
    None
}

/// Unit vector of a dual 3-vector.
fn unit<D: DualNum<Primitive = f64> + Copy>(v: &V3<D>) -> V3<D> {
    v.scale(v.norm().recip())
}

/// The optimal control at nd time `t_nd`, state (r, V) and primer vector p_V (module doc); the
/// α root is searched near `hint` if one is given.
pub(crate) fn optimal_control<D: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    r: &V3<D>,
    v: &V3<D>,
    p_v: &V3<D>,
    hint: Option<&AlphaHint>,
) -> Control<D> {
    let env = model.environment(t_nd, r, v);
    optimal_control_with_env(model, t_nd, &env, r, p_v, hint)
}

/// [`optimal_control`] with the environment `env` at (t, r, V) already evaluated.
pub(crate) fn optimal_control_with_env<D: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    env: &Env<D>,
    r: &V3<D>,
    p_v: &V3<D>,
    hint: Option<&AlphaHint>,
) -> Control<D> {
    let env = *env;
    // The f64 environment is the real part of the dual one: the Taylor wrappers of
    // `crate::dual` and the wind model are evaluated at the real parts (dx.re = 0 exactly).
    let env0 = env.re();
    let zero = D::from(0.0);
    let pv0 = p_v.re();
    let vr0 = env0.vr.re();
    let make = |one_b: V3<D>, alpha: D, phi: f64, status| Control {
        one_b,
        alpha,
        phi_rad: phi,
        lambda_q_alpha: zero,
        status,
        root_iterations: 0,
        root: None,
    };
    if pv0.norm() == 0.0 {
        let b = if vr0.norm() > VR_MIN_ND { unit(&env.vr) } else { unit(r) };
        return make(b, zero, 0.0, AlphaStatus::ZeroPrimer);
    }
    if vr0.norm() < VR_MIN_ND {
        return make(unit(p_v), zero, 0.0, AlphaStatus::LiftOff);
    }
    let sin_phi0 = pv0.cross(&vr0).norm() / (pv0.norm() * vr0.norm());
    let cos_phi0 = pv0.dot(&vr0) / (pv0.norm() * vr0.norm());
    let phi0 = sin_phi0.atan2(cos_phi0);
    if sin_phi0 < SIN_PHI_MIN {
        return if cos_phi0 > 0.0 {
            make(unit(p_v), zero, phi0, AlphaStatus::Aligned)
        } else {
            make(unit(p_v), D::from(std::f64::consts::PI), phi0, AlphaStatus::Opposed)
        };
    }
    // Φ in dual arithmetic.
    let pvd = p_v.norm();
    let vrd = env.vr_norm;
    let phi = p_v.cross(&env.vr).norm().atan2(p_v.dot(&env.vr));
    let plane = |alpha: D| {
        let sp = phi.sin();
        unit(p_v).scale(alpha.sin() / sp).add(&env.vr.scale(((phi - alpha).sin() / sp) / vrd))
    };
    if env0.kv2 == 0.0 {
        return make(unit(p_v), phi, phi0, AlphaStatus::Vacuum);
    }
    let g = |a: f64| g_alpha_f64(model, t_nd, &env0, phi0, a);
    let (mut alpha0, mut status, mut iters) = (0.0, AlphaStatus::Root, 0);
    let mut root = None;
    let near = hint.and_then(|h| hinted_root(g, phi0, h));
    // The full bracket [0, Φ] only without a usable hint (its end values are passed to Brent).
    let ends = if near.is_none() { (g(0.0), g(phi0)) } else { (0.0, 0.0) };
    if let Some((a, it, slope)) = near {
        alpha0 = a;
        iters = it;
        root = Some(AlphaHint { alpha_rad: a, slope });
    } else if ends.0 * ends.1 <= 0.0 {
        let (a, it, slope) = brent_with_values(g, (0.0, ends.0), (phi0, ends.1), ALPHA_TOL_RAD);
        alpha0 = a;
        iters = (it + 1).max(2);
        root = Some(AlphaHint { alpha_rad: a, slope });
    } else {
        status = AlphaStatus::NoBracket;
        let mut best = f64::NEG_INFINITY;
        for i in 0..=32 {
            let a = phi0 * i as f64 / 32.0;
            let h = h_alpha_f64(model, t_nd, &env0, phi0, a);
            if h > best {
                best = h;
                alpha0 = a;
            }
        }
    }
    // qα path constraint (eqs. 35–41), α ≥ 0 is the total angle of attack.
    if let Some(q_lim) = model.q_alpha_limit_pa_rad()
        && env0.q_pa * alpha0 > q_lim
    {
        let alpha = D::from(q_lim) / env.q_pa;
        let ga = g_alpha_dual(model, t_nd, &env, phi, alpha);
        // λ_qα = −(∂H/∂α)/q (eq. 39) with ∂H/∂α = p_V G (eq. 40).
        let lambda = -(pvd * ga) / env.q_pa;
        return Control {
            one_b: plane(alpha),
            alpha,
            phi_rad: phi0,
            lambda_q_alpha: lambda,
            status: AlphaStatus::QAlphaLimited,
            root_iterations: iters,
            root,
        };
    }
    let alpha = if status == AlphaStatus::Root && crate::dual::carries::<D>(1) {
        let h = G_ALPHA_STEP_RAD.min(0.5 * phi0);
        let a_lo = (alpha0 - h).max(0.0);
        let a_hi = alpha0 + h;
        let g_a = (g(a_hi) - g(a_lo)) / (a_hi - a_lo);
        let gd = g_alpha_dual(model, t_nd, &env, phi, D::from(alpha0));
        if g_a != 0.0 && g_a.is_finite() { -(gd / g_a) + alpha0 } else { D::from(alpha0) }
    } else {
        D::from(alpha0)
    };
    Control {
        one_b: plane(alpha),
        alpha,
        phi_rad: phi0,
        lambda_q_alpha: zero,
        status,
        root_iterations: iters,
        root,
    }
}

/// Coefficients of the dynamic-pressure rate q' = a_q η + b_q (eq. 49), Pa/s, for the
/// simulator's max-q throttle feedback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QRate {
    /// a_q: ∂q'/∂η, Pa/s per unit throttle.
    pub a_q_pa_s: f64,
    /// b_q: the throttle-independent part of q', Pa/s.
    pub b_q_pa_s: f64,
}

/// Max-q throttle law, eqs. (51)–(52): η_q = (q_max − q − b_q δ)/(a_q δ), then clamped to
/// [η_min, η_prb]. `delta_s` > 0 is the look-ahead δ. When a_q ≤ 0 the throttle cannot lower
/// q' and η_prb is returned.
pub fn max_q_throttle(
    q_pa: f64,
    q_max_pa: f64,
    rate: &QRate,
    delta_s: f64,
    throttle_min: f64,
    throttle_prescribed: f64,
) -> f64 {
    if rate.a_q_pa_s <= 0.0 || delta_s <= 0.0 {
        return throttle_prescribed;
    }
    let eta_q = (q_max_pa - q_pa - rate.b_q_pa_s * delta_s) / (rate.a_q_pa_s * delta_s);
    if eta_q.is_nan() {
        return throttle_prescribed;
    }
    eta_q.clamp(throttle_min, throttle_prescribed)
}

/// The eq. (49) coefficients from dimensional quantities: density ρ (kg/m³) and dρ/dh, the
/// relative velocity V_r (m/s), the vertical speed ḣ (m/s), the relative acceleration without
/// thrust `accel_no_thrust_m_s2` (gravity, aero, −ω×V, −V̇_w), the thrust direction 1_b, the
/// full vacuum thrust (N), the back-pressure loss (N) and the mass (kg):
/// ```text
/// q' = ½ ρ_h ḣ V_r² + ρ V_rᵀ V_r',  V_r' = a_0 + (η T_vac − p A_e) 1_b / m   (43)–(44)
/// ```
pub fn q_rate(
    rho_kg_m3: f64,
    d_rho_d_alt_kg_m4: f64,
    v_rel_m_s: &nalgebra::Vector3<f64>,
    h_dot_m_s: f64,
    accel_no_thrust_m_s2: &nalgebra::Vector3<f64>,
    one_b: &nalgebra::Vector3<f64>,
    vacuum_thrust_newton: f64,
    back_pressure_loss_newton: f64,
    mass_kg: f64,
) -> QRate {
    let vb = v_rel_m_s.dot(one_b);
    QRate {
        a_q_pa_s: rho_kg_m3 * vb * vacuum_thrust_newton / mass_kg,
        b_q_pa_s: 0.5 * d_rho_d_alt_kg_m4 * h_dot_m_s * v_rel_m_s.norm_squared()
            + rho_kg_m3 * v_rel_m_s.dot(accel_no_thrust_m_s2)
            - rho_kg_m3 * vb * back_pressure_loss_newton / mass_kg,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brent finds the root of a cubic to the tolerance.
    #[test]
    fn brent_finds_cubic_root() {
        let (x, it) = brent(|x| x * x * x - 2.0, 0.0, 2.0, 1e-14);
        assert!((x - 2f64.cbrt()).abs() < 1e-13, "got {x}");
        assert!(it < 50);
    }

    /// Eq. (51)–(52): the commanded throttle keeps the first-order prediction at q_max and is
    /// clamped to [η_min, η_prb].
    #[test]
    fn max_q_law_predicts_q_max_and_clamps() {
        const Q_MAX_PA: f64 = 18_194.4; // §6.3 eq. (18), 380 psf
        let rate = QRate { a_q_pa_s: 300.0, b_q_pa_s: -100.0 };
        let (q, delta) = (18_000.0, 2.0);
        let eta = max_q_throttle(q, Q_MAX_PA, &rate, delta, 0.3, 1.0);
        let predicted = q + (rate.a_q_pa_s * eta + rate.b_q_pa_s) * delta;
        assert!((predicted - Q_MAX_PA).abs() < 1e-9, "predicted q {predicted}");
        assert!(eta > 0.3 && eta < 1.0);
        // Far below q_max: prescribed throttle.
        assert_eq!(max_q_throttle(1000.0, Q_MAX_PA, &rate, delta, 0.3, 1.0), 1.0);
        // Above q_max and rising fast: minimum throttle.
        let fast = QRate { a_q_pa_s: 800.0, b_q_pa_s: 5000.0 };
        assert_eq!(max_q_throttle(18_190.0, Q_MAX_PA, &fast, delta, 0.3, 1.0), 0.3);
    }
}
