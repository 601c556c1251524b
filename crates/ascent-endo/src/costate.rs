//! The Hamiltonian (§4.6 eq. 21, with the qα term of §4.7 eq. 35) and the costate equations
//! (22)–(23) by **forward-mode AD**: p' = −∂H/∂x at fixed control 1_b, plus −λ_qα ∂S₁/∂x on a
//! qα-constrained arc. Also the complete right-hand side f(t, y) of the TPBVP (§5.1 eq. 1).
//!
//! ```text
//! H = p_rᵀV + p_Vᵀ[−r/r³ + (T − A) 1_b + N 1_n] + λ_qα (q α − Q_α)        (21), (35)
//! ```
//!
//! H is evaluated with x = (r, V) as `DualVec<D, 6>` and p, 1_b, λ held constant, so the
//! gradient carries every dependence App. A writes out by hand: α(V_r, 1_b), V_r(r, V) through
//! ω_E × r and V_w(r), Mach(V_r, a(r)), ρ(r), p(r) (thrust loss) — the f64 models enter
//! through the local Taylor wrappers of [`crate::dual`]. With D = f64 this is the costate
//! equation; with D a dual number (the AD Jacobian of f) it is differentiated once more.
//!
//! REPORT TYPO (App. A eq. 3): the gravity part of p_r' is printed as
//! p_V/r³ − (3 a_pvb/r⁴)(r/r) with a_pvb = p_Vᵀ1_b. Differentiating p_Vᵀ(−r/r³) gives
//! p_V/r³ − 3(p_Vᵀr) r/r⁵, i.e. p_Vᵀr (= r p_Vᵀ1_r) where the report has a_pvb = p_Vᵀ1_b; they
//! agree only when 1_b ∥ r. The AD gradient (checked against differences of H) is used here.
//! App. A eq. (5) also drops a ∂ (it reads ∂α/V for ∂α/∂V).
//!
//! Near α = 0 the normal force is written N 1_n = K V_r² (C_N/sin α)(cos α 1_b − 1_Vr), which
//! is smooth in (r, V); for sin α < [`SIN_ALPHA_SMALL`] the α-dependence of C_A and C_N/sin α is
//! frozen at the current α (their α-derivatives vanish at α = 0 by symmetry; error O(α)).

use crate::control::{AlphaHint, AlphaStatus, Control, optimal_control_with_env};
use crate::dual::V3;
use crate::dynamics::{EndoModel, Env};
use nalgebra::Const;
use num_dual::{Derivative, DualNum, DualVec};

/// sin α below which the small-angle form of the aerodynamic terms is used.
pub const SIN_ALPHA_SMALL: f64 = 1e-7;

/// The acceleration V' of eq. (10) for a given body axis, and the Hamiltonian value, in dual
/// type `E`. `lambda` multiplies S₁ = qα − Q_α (0 off a constrained arc).
pub(crate) fn hamiltonian<E: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    x: &[E; 6],
    p: &[E; 6],
    one_b: &V3<E>,
    lambda: E,
    constrained: bool,
) -> (E, V3<E>) {
    let r = V3::from_slice(&x[0..3]);
    let v = V3::from_slice(&x[3..6]);
    let env = model.environment(t_nd, &r, &v);
    hamiltonian_with_env(model, t_nd, &env, x, p, one_b, lambda, constrained)
}

/// [`hamiltonian`] with the environment at (t, x) already evaluated.
#[allow(clippy::too_many_arguments)]
fn hamiltonian_with_env<E: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    env: &Env<E>,
    x: &[E; 6],
    p: &[E; 6],
    one_b: &V3<E>,
    lambda: E,
    constrained: bool,
) -> (E, V3<E>) {
    let r = V3::from_slice(&x[0..3]);
    let v = V3::from_slice(&x[3..6]);
    let p_r = V3::from_slice(&p[0..3]);
    let p_v = V3::from_slice(&p[3..6]);
    let acc = acceleration(model, t_nd, env, &r, one_b, lambda, constrained);
    let h = p_r.dot(&v) + p_v.dot(&acc.0) + acc.1;
    (h, acc.0)
}

/// V' (eq. 10) and the path-constraint term λ(qα − Q_α), with the environment `env` at (t, r, V).
fn acceleration<E: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    env: &Env<E>,
    r: &V3<E>,
    one_b: &V3<E>,
    lambda: E,
    constrained: bool,
) -> (V3<E>, E) {
    let r3 = r.norm().powi(3);
    let grav = r.scale(-r3.recip());
    if env.kv2.re() == 0.0 || env.vr_norm.re() < crate::control::VR_MIN_ND {
        return (grav.add(&one_b.scale(env.thrust)), E::from(0.0));
    }
    let u_vr = env.vr.scale(env.vr_norm.recip());
    let c = one_b.dot(&u_vr);
    let s = one_b.cross(&u_vr).norm();
    let (alpha, a_acc, n_over_s) = if s.re() > SIN_ALPHA_SMALL {
        let alpha = s.atan2(c);
        let (c_a, c_n) = model.aero_forces(t_nd, env.mach, alpha);
        (alpha, env.kv2 * c_a, env.kv2 * c_n / s)
    } else {
        let frozen = E::from(s.re().atan2(c.re()));
        let co = model.aero(t_nd, env.mach, frozen);
        (s, env.kv2 * co.c_a, env.kv2 * co.c_n_alpha)
    };
    let n_vec = one_b.scale(c).sub(&u_vr).scale(n_over_s);
    let acc = grav.add(&one_b.scale(env.thrust - a_acc)).add(&n_vec);
    let path = if constrained {
        let q_lim = model.q_alpha_limit_pa_rad().unwrap_or(0.0);
        lambda * (env.q_pa * alpha - q_lim)
    } else {
        E::from(0.0)
    };
    (acc, path)
}

/// −∂H/∂x at fixed control (costate equations 22–23 / 35), by forward-mode AD; returns
/// (H, p').
#[cfg(test)]
pub(crate) fn costate_rate<D: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    x: &[D; 6],
    p: &[D; 6],
    ctrl: &Control<D>,
) -> (D, [D; 6]) {
    let xa = seed(x);
    let env = model.environment(t_nd, &V3::from_slice(&xa[0..3]), &V3::from_slice(&xa[3..6]));
    let (h, pdot, _) = costate_rate_and_acceleration(model, t_nd, &env, &xa, p, ctrl);
    (h, pdot)
}

/// x as `DualVec<D, 6>` seeded as num_dual::gradient does (unit derivative directions).
fn seed<D: DualNum<Primitive = f64> + Copy>(x: &[D; 6]) -> [DualVec<D, Const<6>>; 6] {
    std::array::from_fn(|i| {
        DualVec::new(x[i], Derivative::derivative_generic(Const::<6>, Const::<1>, i))
    })
}

/// [`costate_rate`] and V' (eq. 10) from the same AD evaluation of H at the seeded x (`xa`,
/// [`seed`]) with its environment `env`: the real parts of the dual acceleration are V'
/// itself, so f needs one evaluation of the models, not two.
fn costate_rate_and_acceleration<D: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    env: &Env<DualVec<D, Const<6>>>,
    xa: &[DualVec<D, Const<6>>; 6],
    p: &[D; 6],
    ctrl: &Control<D>,
) -> (D, [D; 6], [D; 3]) {
    let constrained = ctrl.status == AlphaStatus::QAlphaLimited;
    let lift = |d: D| DualVec::<D, Const<6>>::from_re(d);
    let pl: [DualVec<D, Const<6>>; 6] = std::array::from_fn(|i| lift(p[i]));
    let bl = ctrl.one_b.map(lift);
    let ll = lift(ctrl.lambda_q_alpha);
    let (h, acc) = hamiltonian_with_env(model, t_nd, env, xa, &pl, &bl, ll, constrained);
    let g = h.eps.unwrap_generic(Const::<6>, Const::<1>);
    (h.re, std::array::from_fn(|i| -g[i]), std::array::from_fn(|i| acc.0[i].re))
}

/// Everything the right-hand side computes at one point.
#[derive(Debug, Clone, Copy)]
pub struct RhsEval<D> {
    /// y' = f(t, y): (r', V', p_r', p_V').
    pub dy: [D; 12],
    /// The Hamiltonian value.
    pub hamiltonian: D,
    /// The optimal control used.
    pub control: Control<D>,
}

/// The TPBVP right-hand side f(t, y) of §5.1 eq. (1): control from eqs. (33)–(34)/(41),
/// state from eq. (10), costate from eqs. (22)–(23)/(35). `t_nd` is nd time.
pub fn rhs<D: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    y: &[D; 12],
) -> RhsEval<D> {
    rhs_hinted(model, t_nd, y, None)
}

/// [`rhs`] with the α root searched near `hint` (an earlier root at a nearby point,
/// [`crate::control`]); the same f to the root tolerance.
pub fn rhs_hinted<D: DualNum<Primitive = f64> + Copy>(
    model: &EndoModel,
    t_nd: f64,
    y: &[D; 12],
    hint: Option<&AlphaHint>,
) -> RhsEval<D> {
    let x: [D; 6] = std::array::from_fn(|i| y[i]);
    let p: [D; 6] = std::array::from_fn(|i| y[6 + i]);
    let r = V3::from_slice(&y[0..3]);
    let v = V3::<D>::from_slice(&y[3..6]);
    let p_v = V3::from_slice(&y[9..12]);
    // One environment evaluation, in the seeded dual type of the costate AD: its real parts
    // are the environment of the control law (the Taylor wrappers of `crate::dual` make them
    // exactly the values an evaluation in `D` gives).
    let xa = seed(&x);
    let env6 = model.environment(t_nd, &V3::from_slice(&xa[0..3]), &V3::from_slice(&xa[3..6]));
    let ctrl = optimal_control_with_env(model, t_nd, &env6.inner(), &r, &p_v, hint);
    let (h, pdot, acc) = costate_rate_and_acceleration(model, t_nd, &env6, &xa, &p, &ctrl);
    let mut dy = [D::from(0.0); 12];
    dy[0..3].copy_from_slice(&v.0);
    dy[3..6].copy_from_slice(&acc);
    dy[6..12].copy_from_slice(&pdot);
    RhsEval { dy, hamiltonian: h, control: ctrl }
}

/// Number of components of y that f depends on non-trivially (r, V, p_V; module doc of
/// [`crate::transcription`]).
pub(crate) const N_SEEDED: usize = 9;
/// Their indices in y.
pub(crate) const SEEDED: [usize; N_SEEDED] = [0, 1, 2, 3, 4, 5, 9, 10, 11];

/// ∂f/∂y at one point by forward-mode AD in **one hyper-dual pass**: the quantities of H are
/// `HyperDualSVec64<9, 6>` numbers whose ε₁ part carries the derivatives with respect to the
/// seeded y components (r, V, p_V, [`SEEDED`]) — through the control 1_b(y), λ_qα(y) as well —
/// and whose ε₂ part the derivatives with respect to x = (r, V) at fixed control, so that
///
/// ```text
/// p'   = −ε₂(H)                 (eqs. 22–23 / 35, the costate rate)
/// ∂p'/∂y_s = −ε₁ε₂(H)ᵀ          (its total derivative, control variation included)
/// ∂V'/∂y_s = ε₁(V')             (eq. 10 through 1_b(y))
/// ```
///
/// This is the same derivative as differentiating [`rhs_hinted`] in `DualSVec64<9>` (whose
/// costate pass nests a `DualVec<DualSVec64<9>, 6>` inside), with the 9 × 6 mixed part held in
/// one matrix instead of six 9-vectors: test `hyperdual_jacobian_equals_nested_dual_jacobian`.
/// The control is found once, in `DualSVec64<9>` (the α root with its implicit derivative,
/// [`crate::control`]), from the ε₁ projection of the same environment. Returns the 12 × 12
/// block with the ∂f/∂p_r columns filled analytically, and f itself (the real parts).
pub(crate) fn rhs_jacobian_hyperdual(
    model: &EndoModel,
    t_nd: f64,
    y: &[f64; 12],
    hint: Option<&AlphaHint>,
) -> (nalgebra::SMatrix<f64, 12, 12>, [f64; 12]) {
    use nalgebra::{Const as C, U1};
    use num_dual::{DualSVec64, HyperDualSVec64};
    type O = DualSVec64<N_SEEDED>;
    type Hd = HyperDualSVec64<N_SEEDED, 6>;
    let outer = |i: usize| -> Derivative<f64, C<N_SEEDED>, U1> {
        match SEEDED.iter().position(|&c| c == i) {
            Some(k) => Derivative::derivative_generic(C::<N_SEEDED>, U1, k),
            None => Derivative::none(),
        }
    };
    let yo: [O; 12] = std::array::from_fn(|i| O::new(y[i], outer(i)));
    let xh: [Hd; 6] = std::array::from_fn(|i| {
        Hd::new(y[i], outer(i), Derivative::derivative_generic(U1, C::<6>, i), Derivative::none())
    });
    let lift = |o: O| Hd::new(o.re, o.eps, Derivative::none(), Derivative::none());
    let env_h = model.environment(t_nd, &V3::from_slice(&xh[0..3]), &V3::from_slice(&xh[3..6]));
    let env_o = env_h.outer();
    let ctrl = optimal_control_with_env(
        model,
        t_nd,
        &env_o,
        &V3::from_slice(&yo[0..3]),
        &V3::from_slice(&yo[9..12]),
        hint,
    );
    let constrained = ctrl.status == AlphaStatus::QAlphaLimited;
    let ph: [Hd; 6] = std::array::from_fn(|i| lift(yo[6 + i]));
    let bh = ctrl.one_b.map(lift);
    let lh = lift(ctrl.lambda_q_alpha);
    let (h, acc) = hamiltonian_with_env(model, t_nd, &env_h, &xh, &ph, &bh, lh, constrained);
    let grad = h.eps2.unwrap_generic(U1, C::<6>);
    let mixed = h.eps1eps2.unwrap_generic(C::<N_SEEDED>, C::<6>);
    let mut j = nalgebra::SMatrix::<f64, 12, 12>::zeros();
    let mut f = [0.0; 12];
    for i in 0..3 {
        // r' = V.
        f[i] = y[3 + i];
        j[(i, 3 + i)] = 1.0;
        // V' (eq. 10).
        f[3 + i] = acc.0[i].re;
        let da = acc.0[i].eps1.unwrap_generic(C::<N_SEEDED>, U1);
        for (k, &c) in SEEDED.iter().enumerate() {
            j[(3 + i, c)] = da[k];
        }
        // ∂p_V'/∂p_r = −I (eq. 23: p_V' = −p_r − ∂(p_Vᵀ V')/∂V).
        j[(9 + i, 6 + i)] = -1.0;
    }
    for i in 0..6 {
        f[6 + i] = -grad[i];
        for (k, &c) in SEEDED.iter().enumerate() {
            j[(6 + i, c)] = -mixed[(k, i)];
        }
    }
    (j, f)
}

/// The state acceleration V' of eq. (10) in SI at mission time `t_s`, position `r_m`,
/// velocity `v_m_s` (plumbline frame) and body axis `one_b` (unit), with the model's ε: for
/// cross-checks of the dynamics by independent codes. m/s².
pub fn state_acceleration_m_s2(
    model: &EndoModel,
    t_s: f64,
    r_m: &nalgebra::Vector3<f64>,
    v_m_s: &nalgebra::Vector3<f64>,
    one_b: &nalgebra::Vector3<f64>,
) -> nalgebra::Vector3<f64> {
    let sc = model.scales();
    let r = r_m / sc.length_m();
    let v = v_m_s / sc.speed_m_s();
    let x = [r[0], r[1], r[2], v[0], v[1], v[2]];
    let b = V3::constant(&one_b.normalize());
    let (_, acc) = hamiltonian(model, sc.nd_time(t_s), &x, &[0.0; 6], &b, 0.0, false);
    nalgebra::Vector3::new(acc.0[0], acc.0[1], acc.0[2]) * sc.accel_m_s2()
}
