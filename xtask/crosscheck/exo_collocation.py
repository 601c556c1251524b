#!/usr/bin/env python3
"""Independent direct-collocation optimum of the report's 41 burn-coast-burn cases (§11).

This is a cross-check for the Rust analytical multiple-shooting (AMS) solver in `ascent-exo`;
it shares no code with it. It is *not* part of default CI: `xtask/crosscheck/run.sh` installs
CasADi 3.8.2 (IPOPT 3.14.19 + MUMPS) in a venv and runs it on demand.

Problem (report §11.1, data in `cases.py`, initial states from exo-test-state.md):
  phase 1  burn 1, Super X-33, fixed duration 81.7902 s, full thrust, free direction;
           then the 37,557 kg stage is jettisoned;
  phase 2  coast, free duration >= 0;
  phase 3  burn 2, X-37, free duration, full thrust, free direction;
  minimise the burn-2 duration (= maximise final mass, burn 1 being fixed), subject to the
  terminal constraints of the insertion mode (report §9; written smoothly, see
  `terminal_constraints`). Dynamics: inverse-square gravity, no atmosphere, no Earth
  rotation, ECI with Z north.

Transcription: multiple-interval Legendre-Gauss-Radau collocation (CasADi
`collocation_points(d, 'radau')`, d points per interval, the last at the interval end),
state (r, v, m) at the interval starts and collocation points, unit thrust-direction control
u at the collocation points with |u|^2 = 1, each phase on its own mesh over its own
(fixed or free) duration, phases linked by continuity (mass jump at the jettison).
Variables are non-dimensional inside the solver: length R0, time sqrt(R0^3/mu), speed
sqrt(mu/R0), mass the phase's initial mass (70,000 kg in burn 1, 5,443 kg after jettison).

Usage:
  exo_collocation.py --case 25             # one case, print the result
  exo_collocation.py --all --out res.json  # all 41 cases (raw results for report.py)
"""

import argparse
import json
import math
import sys
import time

import casadi as ca
import numpy as np

import cases as C

# ---------------------------------------------------------------------------------------------
# Non-dimensional units (internal only)
# ---------------------------------------------------------------------------------------------
LU = C.R0_M  # length unit, m
TU = math.sqrt(C.R0_M**3 / C.MU_M3_S2)  # time unit, s (806.8 s)
VU = LU / TU  # speed unit, m/s
AU = C.MU_M3_S2 / C.R0_M**2  # acceleration unit, m/s^2
M1_KG = C.MASS0_KG  # mass unit in burn 1
M2_KG = C.MASS0_KG - C.BURN1_MDOT_KG_S * C.BURN1_DURATION_S - C.JETTISON_KG  # 5443.0 kg

# Phase propulsion in those units: accel = thrust_nd / m_nd, dm/dt = -mdot_nd.
THRUST1_ND = C.BURN1_THRUST_N / (M1_KG * AU)
MDOT1_ND = C.BURN1_MDOT_KG_S * TU / M1_KG
THRUST2_ND = C.BURN2_THRUST_N / (M2_KG * AU)
MDOT2_ND = C.BURN2_MDOT_KG_S * TU / M2_KG
T1_ND = C.BURN1_DURATION_S / TU

DEG = math.pi / 180.0

# IPOPT settings (documented in the V&V page).
IPOPT_OPTS = {
    "tol": 1e-10,
    "acceptable_tol": 1e-8,
    "constr_viol_tol": 1e-10,
    "max_iter": 500,
    "max_wall_time": 120.0,
    "mu_strategy": "adaptive",
    "linear_solver": "mumps",
    "print_level": 0,
    "sb": "yes",
}


# ---------------------------------------------------------------------------------------------
# LGR collocation matrices
# ---------------------------------------------------------------------------------------------
def radau_matrices(d):
    """Return (tau, Cmat) for d-point Legendre-Gauss-Radau collocation on [0, 1].

    tau[0] = 0 is the interval start, tau[1..d] the Radau points (tau[d] = 1).
    Cmat[j, r] = dL_j/dtau at tau_r (r = 1..d), L_j the Lagrange basis on tau.
    """
    tau = np.append(0.0, ca.collocation_points(d, "radau"))
    cmat = np.zeros((d + 1, d + 1))
    for j in range(d + 1):
        basis = np.poly1d([1.0])
        for r in range(d + 1):
            if r != j:
                basis *= np.poly1d([1.0, -tau[r]]) / (tau[j] - tau[r])
        dbasis = np.polyder(basis)
        for r in range(d + 1):
            cmat[j, r] = dbasis(tau[r])
    return tau, cmat


# ---------------------------------------------------------------------------------------------
# Terminal constraints (report §9 modes), non-dimensional, mu = 1
# ---------------------------------------------------------------------------------------------
def target_of(case):
    """Non-dimensional target numbers for a case."""
    t = {"mode": case["mode"], "inc": case["inc_deg"] * DEG}
    if case["mode"] == 46:
        t["r"] = (C.R0_M + case["alt_km"] * 1e3) / LU
        t["v"] = case["vel_m_s"] / VU
        t["gamma"] = case["gamma_deg"] * DEG
        return t
    rp = (C.R0_M + case["perigee_alt_km"] * 1e3) / LU
    e = case["ecc"]
    t["rp"] = rp
    t["e"] = e
    t["a"] = rp / (1.0 - e)
    t["vp"] = math.sqrt((1.0 + e) / rp)  # perigee speed sqrt(mu (1+e) / (a (1-e)))
    t["p"] = t["a"] * (1.0 - e * e)  # semi-latus rectum = |h|^2
    if case.get("raan_deg") is not None:
        t["raan"] = case["raan_deg"] * DEG
    return t


def terminal_constraints(t, r, v):
    """Smooth terminal equalities g(r, v) = 0 for the insertion mode (report §9).

    Mode 31 (a, e, i):        energy, |h|^2 = p, h_z = sqrt(p) cos i.
    Mode 41 (a, e, i, Omega): energy, h = sqrt(p) (sin i sin O, -sin i cos O, cos i).
    Mode 43 (a, e, i, gamma=0 -> perigee): |r| = rp, |v| = vp, r.v = 0,
                              h_z = rp vp cos i (also circular targets, e = 0).
    Mode 51 (43 + Omega):     |r| = rp, r.v = 0, h = rp vp (unit normal of the plane).
    Mode 46 (r, V, i, gamma): |r| = r*, |v| = V*, r.v = r* V* sin g, h_z = r* V* cos g cos i.
    Energy, angular momentum and r.v avoid acos/atan near singularities; a circular target
    is written with r, v, r.v (the e-constraint alone is degenerate at e = 0).
    """
    h = ca.cross(r, v)
    rr = ca.dot(r, r)
    vv = ca.dot(v, v)
    rv = ca.dot(r, v)
    mode = t["mode"]
    ci, si = math.cos(t["inc"]), math.sin(t["inc"])
    if mode in (31, 41):
        energy = 0.5 * vv - 1.0 / ca.sqrt(rr)
        g = [energy + 0.5 / t["a"]]
        if mode == 31:
            g += [ca.dot(h, h) - t["p"], h[2] - math.sqrt(t["p"]) * ci]
        else:
            om = t["raan"]
            hn = math.sqrt(t["p"]) * np.array([si * math.sin(om), -si * math.cos(om), ci])
            g += [h[0] - hn[0], h[1] - hn[1], h[2] - hn[2]]
        return ca.vertcat(*g)
    if mode in (43, 51):
        rp, vp = t["rp"], t["vp"]
        g = [rr - rp * rp, rv]
        if mode == 43:
            g += [vv - vp * vp, h[2] - rp * vp * ci]
        else:
            om = t["raan"]
            hn = rp * vp * np.array([si * math.sin(om), -si * math.cos(om), ci])
            g += [h[0] - hn[0], h[1] - hn[1], h[2] - hn[2]]
        return ca.vertcat(*g)
    if mode == 46:
        rs, vs, gs = t["r"], t["v"], t["gamma"]
        return ca.vertcat(
            rr - rs * rs,
            vv - vs * vs,
            rv - rs * vs * math.sin(gs),
            h[2] - rs * vs * math.cos(gs) * ci,
        )
    raise ValueError(f"unknown mode {mode}")


# ---------------------------------------------------------------------------------------------
# Dynamics (non-dimensional): r' = v, v' = -r/|r|^3 + (T/m) u, m' = -mdot
# ---------------------------------------------------------------------------------------------
def _dyn_function(thrust_nd, mdot_nd, powered):
    x = ca.SX.sym("x", 7)
    u = ca.SX.sym("u", 3)
    r, v, m = x[0:3], x[3:6], x[6]
    grav = -r / (ca.dot(r, r) ** 1.5)
    if powered:
        acc = grav + thrust_nd / m * u
        dm = -mdot_nd
    else:
        acc = grav
        dm = 0.0
    return ca.Function("f", [x, u], [ca.vertcat(v, acc, dm)])


def _np_dyn(x, u, thrust_nd, mdot_nd):
    r, v, m = x[0:3], x[3:6], x[6]
    acc = -r / np.dot(r, r) ** 1.5
    dm = 0.0
    if thrust_nd > 0.0:
        acc = acc + thrust_nd / m * u
        dm = -mdot_nd
    return np.concatenate([v, acc, [dm]])


# ---------------------------------------------------------------------------------------------
# Mesh
# ---------------------------------------------------------------------------------------------
class Mesh:
    """Intervals per phase and collocation degree."""

    def __init__(self, k1=8, k2=8, k3=24, d=4):
        self.k = (k1, k2, k3)
        self.d = d

    def label(self):
        return f"LGR d={self.d}, intervals burn1/coast/burn2 = {self.k[0]}/{self.k[1]}/{self.k[2]}"

    def as_dict(self):
        return {"degree": self.d, "intervals_burn1": self.k[0], "intervals_coast": self.k[1],
                "intervals_burn2": self.k[2]}

    def scaled(self, factor):
        return Mesh(*(int(round(k * factor)) for k in self.k), d=self.d)


def phase_node_times(mesh, phase, duration):
    """Times (from phase start, same unit as duration) of all state points of a phase."""
    tau, _ = radau_matrices(mesh.d)
    k = mesh.k[phase]
    h = duration / k
    t = [0.0]
    for i in range(k):
        t += [i * h + h * tau[j] for j in range(1, mesh.d + 1)]
    return np.array(t)


# ---------------------------------------------------------------------------------------------
# Initial guesses (deterministic)
# ---------------------------------------------------------------------------------------------
def _rk4_to(x, t_span, u_fun, thrust_nd, mdot_nd, max_step):
    n = max(1, int(math.ceil(abs(t_span) / max_step)))
    h = t_span / n
    for _ in range(n):
        u = u_fun(x)
        k1 = _np_dyn(x, u, thrust_nd, mdot_nd)
        k2 = _np_dyn(x + 0.5 * h * k1, u_fun(x + 0.5 * h * k1), thrust_nd, mdot_nd)
        k3 = _np_dyn(x + 0.5 * h * k2, u_fun(x + 0.5 * h * k2), thrust_nd, mdot_nd)
        k4 = _np_dyn(x + h * k3, u_fun(x + h * k3), thrust_nd, mdot_nd)
        x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def _u_tangential(x):
    return x[3:6] / np.linalg.norm(x[3:6])


def _u_horizontal(x):
    r, v = x[0:3], x[3:6]
    h = np.cross(r, v)
    w = np.cross(h, r)
    return w / np.linalg.norm(w)


def _simulate_phase(x0, node_t, u_fun, thrust_nd, mdot_nd):
    xs = [x0]
    x = x0.copy()
    for a, b in zip(node_t[:-1], node_t[1:]):
        x = _rk4_to(x, b - a, u_fun, thrust_nd, mdot_nd, max_step=2.0 / TU)
        xs.append(x)
    xs = np.array(xs).T
    us = np.array([u_fun(xs[:, i]) for i in range(xs.shape[1])]).T
    return xs, us


def _u_pitch(theta):
    """Thrust direction in the current orbit plane at pitch `theta` above the local horizontal."""
    ct, st = math.cos(theta), math.sin(theta)

    def u(x):
        r = x[0:3] / np.linalg.norm(x[0:3])
        return ct * _u_horizontal(x) + st * r
    return u


def _target_energy_speed(t):
    """(specific energy, speed) of the insertion target, non-dimensional (mu = 1)."""
    if "v" in t:  # Mode 46
        return 0.5 * t["v"] ** 2 - 1.0 / t["r"], t["v"]
    return -0.5 / t["a"], t["vp"]


def _batch_dyn(x, pitch, thrust_nd, mdot_nd):
    """Vectorised dynamics for a batch x (7, n) flying at pitch angles `pitch` (n,) above
    the local horizontal in their own orbit plane (thrust_nd = 0: coast)."""
    r, v, m = x[0:3], x[3:6], x[6]
    rn = np.linalg.norm(r, axis=0)
    acc = -r / rn**3
    dm = np.zeros_like(m)
    if thrust_nd > 0.0:
        rhat = r / rn
        hvec = np.cross(r.T, v.T).T
        w = np.cross(hvec.T, r.T).T
        w = w / np.linalg.norm(w, axis=0)
        u = np.cos(pitch) * w + np.sin(pitch) * rhat
        acc = acc + thrust_nd / m * u
        dm = dm - mdot_nd
    return np.vstack([v, acc, dm])


def _batch_rk4(x, pitch, thrust_nd, mdot_nd, h, active=None):
    k1 = _batch_dyn(x, pitch, thrust_nd, mdot_nd)
    k2 = _batch_dyn(x + 0.5 * h * k1, pitch, thrust_nd, mdot_nd)
    k3 = _batch_dyn(x + 0.5 * h * k2, pitch, thrust_nd, mdot_nd)
    k4 = _batch_dyn(x + h * k3, pitch, thrust_nd, mdot_nd)
    dx = h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    if active is not None:
        dx = dx * active
    return x + dx


PITCH_GRID_DEG = list(range(-30, 31, 5))
TB_MAX_S = 0.95 * M2_KG / C.BURN2_MDOT_KG_S  # keep >= 5 % of the X-37 mass (m > 0 always)
# Upper bound on the coast (never active at an optimum here: the report's longest is 338 s).
# Without it a warm start once wandered to a 90,000 s coast (many revolutions).
COAST_MAX_S = 1500.0


def cold_guess(case, mesh, coast_s, burn2_scale=1.0):
    """Deterministic shooting guess: constant pitch (from a 5-degree grid, in the initial
    orbit plane) in burn 1 and in burn 2, ballistic coast of `coast_s`, burn 2 run until the
    target orbital energy is reached. The (pitch1, pitch2) pair minimising the miss in radius
    (100 km scale) and flight-path angle (5 deg scale) at that point, plus burn-2 time
    (1000 s scale), is kept; burn 2's duration is then multiplied by `burn2_scale`."""
    fam = C.FAMILY_STATES[case["family"]]
    x0 = np.concatenate([np.array(fam["r_m"]) / LU, np.array(fam["v_m_s"]) / VU, [1.0]])
    t = target_of(case)
    r_tgt = t.get("r", t.get("rp"))
    g_tgt = t.get("gamma", 0.0)
    e_tgt, _ = _target_energy_speed(t)
    tc = coast_s / TU
    grid = np.array(PITCH_GRID_DEG, dtype=float) * DEG
    p1 = np.repeat(grid, len(grid))
    p2 = np.tile(grid, len(grid))
    n = len(p1)
    x = np.repeat(x0[:, None], n, axis=1)
    steps = 40
    for _ in range(steps):
        x = _batch_rk4(x, p1, THRUST1_ND, MDOT1_ND, T1_ND / steps)
    x[6] = (x[6] * M1_KG - C.JETTISON_KG) / M2_KG
    if tc > 0:
        steps = max(1, int(math.ceil(coast_s / 5.0)))
        for _ in range(steps):
            x = _batch_rk4(x, p1, 0.0, 0.0, tc / steps)
    h = 2.0 / TU
    tb = np.zeros(n)
    active = np.ones(n)
    while active.any() and tb.max() < TB_MAX_S / TU:
        energy = 0.5 * np.sum(x[3:6] ** 2, axis=0) - 1.0 / np.linalg.norm(x[0:3], axis=0)
        active = (energy < e_tgt).astype(float)
        x = _batch_rk4(x, p2, THRUST2_ND, MDOT2_ND, h, active)
        tb = tb + h * active
    rn = np.linalg.norm(x[0:3], axis=0)
    gam = np.arcsin(np.sum(x[0:3] * x[3:6], axis=0) / (rn * np.linalg.norm(x[3:6], axis=0)))
    miss = ((rn - r_tgt) * LU / 1e5) ** 2 + ((gam - g_tgt) / (5 * DEG)) ** 2 + tb * TU / 1e3
    ib = int(np.argmin(miss))
    best = (miss[ib], int(round(p1[ib] / DEG)), int(round(p2[ib] / DEG)), tb[ib])
    _, p1, p2, tb = best
    tb = min(tb * burn2_scale, TB_MAX_S / TU)
    t1 = phase_node_times(mesh, 0, T1_ND)
    x1, u1 = _simulate_phase(x0, t1, _u_pitch(p1 * DEG), THRUST1_ND, MDOT1_ND)
    xc0 = x1[:, -1].copy()
    xc0[6] = (xc0[6] * M1_KG - C.JETTISON_KG) / M2_KG
    t2 = phase_node_times(mesh, 1, tc)
    x2, _ = _simulate_phase(xc0, t2, _u_tangential, 0.0, 0.0)
    t3 = phase_node_times(mesh, 2, tb)
    x3, u3 = _simulate_phase(x2[:, -1].copy(), t3, _u_pitch(p2 * DEG), THRUST2_ND, MDOT2_ND)
    return {"x": [x1, x2, x3], "u": [u1[:, 1:], u3[:, 1:]], "tc": tc, "tb": tb,
            "label": f"cold: coast {coast_s:g} s, pitch {p1:+d}/{p2:+d} deg, "
                     f"burn 2 {tb * TU:.0f} s"}


def interpolate_guess(sol, mesh, label):
    """Re-sample a previous solution (possibly on another mesh) onto `mesh`."""
    out_x, out_u = [], []
    durs = [T1_ND, sol["tc"], sol["tb"]]
    for ph in range(3):
        tn_old = sol["t"][ph]
        tn_new = phase_node_times(mesh, ph, durs[ph])
        s_old = tn_old / tn_old[-1] if tn_old[-1] > 0 else np.linspace(0, 1, len(tn_old))
        s_new = tn_new / tn_new[-1] if tn_new[-1] > 0 else np.linspace(0, 1, len(tn_new))
        xo = sol["x"][ph]
        out_x.append(np.array([np.interp(s_new, s_old, xo[i]) for i in range(7)]))
        if ph != 1:
            uo = sol["u"][0 if ph == 0 else 1]
            su_old = s_old[1:]
            uu = np.array([np.interp(s_new[1:], su_old, uo[i]) for i in range(3)])
            out_u.append(uu / np.linalg.norm(uu, axis=0))
    return {"x": out_x, "u": out_u, "tc": sol["tc"], "tb": sol["tb"], "label": label}


# ---------------------------------------------------------------------------------------------
# The NLP
# ---------------------------------------------------------------------------------------------
def solve(case, mesh, guess):
    """Solve one case from one initial guess. Returns a result dict (non-dimensional arrays
    kept for warm starts, plus dimensional outputs)."""
    t = target_of(case)
    fam = C.FAMILY_STATES[case["family"]]
    x0 = np.concatenate([np.array(fam["r_m"]) / LU, np.array(fam["v_m_s"]) / VU, [1.0]])
    d = mesh.d
    _, cmat = radau_matrices(d)
    opti = ca.Opti()
    tc = opti.variable()
    tb = opti.variable()
    durations = [T1_ND, tc, tb]
    dyn = [
        _dyn_function(THRUST1_ND, MDOT1_ND, True),
        _dyn_function(0.0, 0.0, False),
        _dyn_function(THRUST2_ND, MDOT2_ND, True),
    ]
    xs, us = [], []
    for ph in range(3):
        k = mesh.k[ph]
        xv = opti.variable(7, k * d + 1)
        xs.append(xv)
        if ph != 1:
            uv = opti.variable(3, k * d)
            us.append(uv)
            opti.subject_to(ca.sum1(uv * uv) == 1)
            fmap = dyn[ph].map(k * d)
            f_all = fmap(xv[:, 1:], uv)
        else:
            fmap = dyn[ph].map(k * d)
            f_all = fmap(xv[:, 1:], ca.DM.zeros(3, k * d))
        h = durations[ph] / k
        for j in range(1, d + 1):
            lhs = 0
            for jj in range(d + 1):
                lhs = lhs + cmat[jj, j] * xv[:, jj: jj + (k - 1) * d + 1: d]
            rhs = h * f_all[:, j - 1:: d]
            opti.subject_to(lhs - rhs == 0)
    # Boundary and linkage conditions.
    opti.subject_to(xs[0][:, 0] == x0)
    opti.subject_to(xs[1][0:6, 0] == xs[0][0:6, -1])
    opti.subject_to(xs[1][6, 0] == (xs[0][6, -1] * M1_KG - C.JETTISON_KG) / M2_KG)
    opti.subject_to(xs[2][:, 0] == xs[1][:, -1])
    rf, vf = xs[2][0:3, -1], xs[2][3:6, -1]
    opti.subject_to(terminal_constraints(t, rf, vf) == 0)
    opti.subject_to(opti.bounded(0.0, tc, COAST_MAX_S / TU))
    opti.subject_to(opti.bounded(30.0 / TU, tb, TB_MAX_S / TU))
    opti.subject_to(opti.bounded(1.0 - 1e-3, ca.vec(ca.sqrt(ca.sum1(xs[1][0:3, :] ** 2))), 10.0))
    opti.minimize(tb)
    # Initial guess.
    for ph in range(3):
        opti.set_initial(xs[ph], guess["x"][ph])
    opti.set_initial(us[0], guess["u"][0])
    opti.set_initial(us[1], guess["u"][1])
    opti.set_initial(tc, guess["tc"])
    opti.set_initial(tb, guess["tb"])
    opti.solver("ipopt", {"print_time": False}, IPOPT_OPTS)
    t_start = time.perf_counter()
    try:
        sol = opti.solve()
        ok = True
    except RuntimeError:
        sol = opti.debug
        ok = False
    wall = time.perf_counter() - t_start
    stats = opti.stats()
    status = stats.get("return_status", "unknown")
    res = {
        "tc": float(sol.value(tc)),
        "tb": float(sol.value(tb)),
        "x": [np.array(sol.value(xv)).reshape(7, -1) for xv in xs],
        "u": [np.array(sol.value(uv)).reshape(3, -1) for uv in us],
        "status": status,
        "success": bool(ok and stats.get("success", False)),
        "iterations": int(stats.get("iter_count", -1)),
        "solve_time_s": wall,
        "guess": guess["label"],
    }
    res["t"] = [phase_node_times(mesh, ph, [T1_ND, res["tc"], res["tb"]][ph]) for ph in range(3)]
    res.update(outputs(case, res, mesh))
    return res


# ---------------------------------------------------------------------------------------------
# Post-processing: orbital elements, constraint residuals, independent re-propagation
# ---------------------------------------------------------------------------------------------
REPROP_STEP_S = 0.25  # RK4 step of the re-propagation check, s


def elements(r, v):
    """Classical elements from dimensional ECI r (m), v (m/s)."""
    mu = C.MU_M3_S2
    rn, vn = np.linalg.norm(r), np.linalg.norm(v)
    h = np.cross(r, v)
    hn = np.linalg.norm(h)
    evec = np.cross(v, h) / mu - r / rn
    e = np.linalg.norm(evec)
    energy = 0.5 * vn * vn - mu / rn
    a = -mu / (2 * energy)
    inc = math.acos(h[2] / hn)
    node = np.array([-h[1], h[0], 0.0])
    raan = math.atan2(h[0], -h[1]) % (2 * math.pi)
    gamma = math.asin(np.dot(r, v) / (rn * vn))
    out = {"a_m": a, "e": e, "inc_deg": inc / DEG, "raan_deg": raan / DEG,
           "gamma_deg": gamma / DEG, "r_m": rn, "v_m_s": vn,
           "perigee_alt_km": (a * (1 - e) - C.R0_M) / 1e3,
           "apogee_alt_km": (a * (1 + e) - C.R0_M) / 1e3}
    if e > 1e-6:
        cnu = np.clip(np.dot(evec, r) / (e * rn), -1, 1)
        nu = math.acos(cnu)
        if np.dot(r, v) < 0:
            nu = 2 * math.pi - nu
        cw = np.clip(np.dot(node, evec) / (np.linalg.norm(node) * e), -1, 1)
        w = math.acos(cw)
        if evec[2] < 0:
            w = 2 * math.pi - w
        out["true_anomaly_deg"] = nu / DEG
        out["arg_perigee_deg"] = w / DEG
    else:
        out["true_anomaly_deg"] = None
        out["arg_perigee_deg"] = None
    return out


def _lagrange_eval(tau_nodes, values, s):
    """Evaluate the Lagrange interpolant through (tau_nodes, values[:, i]) at s."""
    out = np.zeros(values.shape[0])
    for j in range(len(tau_nodes)):
        lj = 1.0
        for r in range(len(tau_nodes)):
            if r != j:
                lj *= (s - tau_nodes[r]) / (tau_nodes[j] - tau_nodes[r])
        out += lj * values[:, j]
    return out


def repropagate(case, res, mesh, step_s=REPROP_STEP_S):
    """Integrate the dynamics with RK4 (step_s) under the collocated control (Lagrange
    interpolation of u over each interval's Radau points, renormalised) and return the
    final state. This checks the transcription, not the optimality."""
    tau, _ = radau_matrices(mesh.d)
    fam = C.FAMILY_STATES[case["family"]]
    x = np.concatenate([np.array(fam["r_m"]) / LU, np.array(fam["v_m_s"]) / VU, [1.0]])
    durs = [T1_ND, res["tc"], res["tb"]]
    props = [(THRUST1_ND, MDOT1_ND), (0.0, 0.0), (THRUST2_ND, MDOT2_ND)]
    for ph in range(3):
        if ph == 1:
            x[6] = (x[6] * M1_KG - C.JETTISON_KG) / M2_KG
        k, d = mesh.k[ph], mesh.d
        h = durs[ph] / k
        if h <= 0:
            continue
        thrust, mdot = props[ph]
        uph = res["u"][0 if ph == 0 else 1] if ph != 1 else None
        for i in range(k):
            if uph is not None:
                uvals = uph[:, i * d: (i + 1) * d]

                def ufun(_x, s, uvals=uvals):
                    u = _lagrange_eval(tau[1:], uvals, s)
                    return u / np.linalg.norm(u)
            else:
                def ufun(_x, s):
                    return np.zeros(3)
            n = max(1, int(math.ceil(h * TU / step_s)))
            dt = h / n
            for q in range(n):
                s0 = q / n
                s1 = (q + 0.5) / n
                s2 = (q + 1.0) / n
                k1 = _np_dyn(x, ufun(x, s0), thrust, mdot)
                k2 = _np_dyn(x + 0.5 * dt * k1, ufun(x, s1), thrust, mdot)
                k3 = _np_dyn(x + 0.5 * dt * k2, ufun(x, s1), thrust, mdot)
                k4 = _np_dyn(x + dt * k3, ufun(x, s2), thrust, mdot)
                x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def outputs(case, res, mesh):
    xf = res["x"][2][:, -1]
    r, v = xf[0:3] * LU, xf[3:6] * VU
    el = elements(r, v)
    t = target_of(case)
    g = np.array(ca.DM(terminal_constraints(t, ca.DM(xf[0:3]), ca.DM(xf[3:6])))).ravel()
    burn2_s = res["tb"] * TU
    return {
        "coast_s": res["tc"] * TU,
        "burn2_s": burn2_s,
        "final_mass_kg": M2_KG - C.BURN2_MDOT_KG_S * burn2_s,
        "final_mass_collocated_kg": xf[6] * M2_KG,
        "insertion": el,
        "terminal_residual_nd_max": float(np.max(np.abs(g))),
        "u_norm_dev_max": float(max(np.max(np.abs(np.sum(u * u, axis=0) - 1)) for u in res["u"])),
    }


def public(res):
    """The JSON-able part of a result."""
    keep = ["coast_s", "burn2_s", "final_mass_kg", "final_mass_collocated_kg", "insertion",
            "terminal_residual_nd_max", "u_norm_dev_max", "status", "success", "iterations",
            "solve_time_s", "guess"]
    return {k: res[k] for k in keep}


# ---------------------------------------------------------------------------------------------
# Multi-start driver
# ---------------------------------------------------------------------------------------------
COLD_GUESSES = [(100.0, 1.0), (200.0, 1.1), (20.0, 1.0)]

# Warm starts from a solution of a *more constrained* case with the same orbit: that solution
# is feasible for the less constrained case, so the result can only be as good or better.
# (less constrained case) -> list of more constrained cases whose solutions are tried.
def warm_sources(case_no):
    src = []
    for _name, lo, hi in C.CONSISTENCY_PAIRS:
        if lo == case_no:
            src.append(hi)
    return src


def solve_case(case_no, mesh, solved, log=print):
    """All attempts for one case: three cold guesses, plus warm starts from already solved
    more-constrained cases. Returns (best, attempts)."""
    case = C.CASES[case_no]
    attempts = []
    for coast_s, scale in COLD_GUESSES:
        g = cold_guess(case, mesh, coast_s, scale)
        attempts.append(solve(case, mesh, g))
    for src in warm_sources(case_no):
        if src in solved and solved[src]["success"]:
            g = interpolate_guess(solved[src], mesh, f"warm: solution of case {src}")
            attempts.append(solve(case, mesh, g))
    ok = [a for a in attempts if a["success"]]
    best = min(ok, key=lambda a: a["tb"]) if ok else attempts[0]
    for a in attempts:
        log(f"  case {case_no:2d} [{a['guess']}] {a['status']}, it {a['iterations']}, "
            f"burn2 {a['burn2_s']:.4f} s, coast {a['coast_s']:.3f} s, {a['solve_time_s']:.2f} s")
    return best, attempts


# Solve order: most constrained first so that warm starts are available.
SOLVE_ORDER = list(range(28, 39)) + list(range(9, 20)) + list(range(20, 28)) + list(range(1, 9)) + [39, 40, 41]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", type=int, action="append", help="case number (repeatable)")
    ap.add_argument("--all", action="store_true")
    ap.add_argument("--mesh-factor", type=float, default=1.0, help="scale the interval counts")
    ap.add_argument("--degree", type=int, default=4)
    ap.add_argument("--mesh-check", type=str, default="",
                    help="comma-separated cases re-solved on the doubled mesh (warm start)")
    ap.add_argument("--out", type=str, help="write raw results JSON here")
    a = ap.parse_args(argv)
    mesh = Mesh(d=a.degree).scaled(a.mesh_factor)
    wanted = SOLVE_ORDER if a.all else [c for c in SOLVE_ORDER if c in (a.case or [])]
    if not wanted:
        ap.error("give --case N or --all")
    print(f"mesh: {mesh.label()}", flush=True)
    t0 = time.perf_counter()
    solved, results = {}, {}
    for cno in wanted:
        best, attempts = solve_case(cno, mesh, solved, log=lambda s: print(s, flush=True))
        solved[cno] = best
        results[cno] = {"best": public(best), "attempts": [public(x) for x in attempts]}
        b = best
        el = b["insertion"]
        print(f"case {cno:2d} mode {C.CASES[cno]['mode']}: {b['status']} coast {b['coast_s']:.3f} s "
              f"burn2 {b['burn2_s']:.4f} s m_f {b['final_mass_kg']:.3f} kg nu {el['true_anomaly_deg']} "
              f"raan {el['raan_deg']:.4f}", flush=True)
    mesh_check = {}
    if a.mesh_check:
        fine, coarse = mesh.scaled(2.0), mesh.scaled(0.5)
        for cno in [int(s) for s in a.mesh_check.split(",")]:
            if cno not in solved:
                continue
            base = solved[cno]
            rf = solve(C.CASES[cno], fine, interpolate_guess(base, fine, "warm: base mesh solution"))
            rc = solve(C.CASES[cno], coarse, interpolate_guess(base, coarse, "warm: base mesh solution"))
            xprop = repropagate(C.CASES[cno], base, mesh)
            xcol = base["x"][2][:, -1]
            mesh_check[cno] = {
                "base_mesh": mesh.as_dict(),
                "fine_mesh": fine.as_dict(),
                "coarse_mesh": coarse.as_dict(),
                "base_burn2_s": base["burn2_s"],
                "fine_burn2_s": rf["burn2_s"],
                "coarse_burn2_s": rc["burn2_s"],
                "delta_burn2_s": rf["burn2_s"] - base["burn2_s"],
                "delta_coarse_burn2_s": rc["burn2_s"] - base["burn2_s"],
                "base_coast_s": base["coast_s"],
                "fine_coast_s": rf["coast_s"],
                "coarse_coast_s": rc["coast_s"],
                "fine_status": rf["status"],
                "coarse_status": rc["status"],
                "fine_iterations": rf["iterations"],
                "repropagation_rk4_step_s": REPROP_STEP_S,
                "repropagation_pos_err_m": float(np.linalg.norm(xprop[0:3] - xcol[0:3]) * LU),
                "repropagation_vel_err_m_s": float(np.linalg.norm(xprop[3:6] - xcol[3:6]) * VU),
            }
            mc = mesh_check[cno]
            print(f"mesh check case {cno}: coarse {rc['burn2_s']:.6f} s ({rc['status']}), base "
                  f"{base['burn2_s']:.6f} s, fine {rf['burn2_s']:.6f} s ({rf['status']}), "
                  f"re-propagation miss {mc['repropagation_pos_err_m']:.3e} m / "
                  f"{mc['repropagation_vel_err_m_s']:.3e} m/s", flush=True)
    total = time.perf_counter() - t0
    print(f"total wall time {total:.1f} s")
    if a.out:
        with open(a.out, "w") as f:
            json.dump({
                "mesh": mesh.as_dict(),
                "ipopt_options": IPOPT_OPTS,
                "cold_guesses": [{"coast_s": c, "burn2_duration_scale": s} for c, s in COLD_GUESSES],
                "casadi_version": ca.__version__,
                "total_wall_time_s": total,
                "results": {str(k): v for k, v in sorted(results.items())},
                "mesh_check": {str(k): v for k, v in mesh_check.items()},
            }, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
