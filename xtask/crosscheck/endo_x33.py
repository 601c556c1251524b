#!/usr/bin/env python3
"""Independent direct-collocation optimum of the three X-33 open-loop missions of report §6.2.

A cross-check for the Rust finite-difference TPBVP solver in `ascent-endo` (indirect method:
maximum principle, midpoint defects, modified Newton). It shares no code with it: the only
input is the *model* exported by `cargo xtask vv endo-export` (constants, initial state after
the vertical rise, prescribed throttle/mass schedule, targets, and the US-76 and aero tables
sampled on fine grids). It is not part of default CI; `run_endo.sh` installs CasADi 3.8.2
(IPOPT 3.14.19 + MUMPS) in a venv and runs it on demand.

Model (report §4.4 eqs. 10-14, the same as the Rust solver's):
  r' = V,  V' = -r/|r|^3 + [(eta T_vac - p(h) A_e) 1_b - A 1_b + N 1_n] / m(t)   (nd, mu = 1)
  V_r = V - w_E x r (no wind),  q = rho(h) |V_r|^2 / 2,  M = |V_r| / a(h)
  A = q S C_A(M, alpha),  N 1_n = q S (C_N/sin alpha)(cos alpha 1_b - 1_Vr)
  h = |r| - R_s (altitude over the site sphere).
  eta, m(t): eta = 1 until the vacuum thrust acceleration reaches 4 g at t_lim, then
  eta = a_max m / T_vac and m = m_lim exp(-a_max (t - t_lim)/c) (report eq. 42).
  Path constraint |q alpha| <= Q_alpha (eq. 16) at every collocation point.
  Terminal: |r| = r*, |V| = V*, r.V = 0, and h.1_N = r* V* cos i* (four constraints) or
  r.1_h = V.1_h = 0 (five constraints, Omega).  Cost: minimum t_f (= maximum m_f, since m(t)
  is prescribed and decreasing; the report's SOCS and DIDO also minimised t_f).

Interpolation (the one modelling difference to the Rust code, documented in
docs/vv/endo-crosscheck.md): CasADi B-splines (cubic) through the Rust model sampled on
grids: ln rho, ln p and a vs altitude (25 m to 100 km, 250 m above); C_A and C_N/sin(alpha)
vs (Mach, signed alpha) (Mach step 0.02 to 3, 0.1 to 10, 0.5 to 30; alpha step 0.5 deg).
The Rust code uses the exact US-76 (with kinks at layer bases) and bicubic PCHIP tables.

Transcription: Hermite-Simpson (separated) on two phases: [t0, t_lim] with fixed end and
[t_lim, t_f] with free t_f (so the kink of the throttle schedule is a mesh point); controls
(alpha, sigma) at nodes and midpoints, body axis
  1_b = cos(alpha) 1_Vr + sin(alpha) [cos(sigma) e_a + sin(sigma) e_b],
  e_a = unit(1_Vr x Y_P), e_b = 1_Vr x e_a,
with a signed alpha (smooth through alpha = 0). Initial guess: straight-line interpolation of
the state from the initial state to a point on the target circle 0.15 rad downrange (the same
kind of guess as the report's §5.4), alpha = sigma = 0, t_f = 330 s; never the FD solution.

Usage:
  endo_x33.py --model target/crosscheck/endo-model.json --out raw.json [--mission x33-i51.6]
              [--intervals 100] [--mesh-check]
"""

import argparse
import json
import math
import sys
import time

import casadi as ca
import numpy as np

IPOPT_OPTS = {
    "ipopt.print_level": 0,
    "ipopt.max_iter": 3000,
    "ipopt.tol": 1e-10,
    "ipopt.acceptable_tol": 1e-8,
    "ipopt.linear_solver": "mumps",
    "print_time": False,
}

# Downrange angle and t_f of the straight-line initial guess.
GUESS_DOWNRANGE_RAD = 0.15
GUESS_TF_S = 330.0
# Bounds of the signed angle of attack, rad (the tables end at 30 deg and are held beyond).
ALPHA_MAX_RAD = math.radians(40.0)


class Model:
    """The exported model of one mission, in non-dimensional units."""

    def __init__(self, data, name):
        sc = data["scales"]
        self.LU = sc["length_m"]
        self.TU = sc["time_s"]
        self.VU = sc["speed_m_s"]
        self.AU = self.LU / self.TU**2
        ms = data["missions"][name]
        self.name = name
        self.m = ms
        self.omega = np.array(ms["omega_rad_s"]) * self.TU
        self.north = np.array(ms["north"])
        self.plane = None if ms["plane_normal"] is None else np.array(ms["plane_normal"])
        self.rs_m = ms["surface_radius_m"]
        ph = ms["phase"]
        self.ph = ph
        self.qa_lim = ms["q_alpha_limit_pa_rad"]
        tg = ms["target"]
        self.r_star = tg["r_m"] / self.LU
        self.v_star = tg["v_m_s"] / self.VU
        self.inc = tg["i_rad"]
        ini = ms["initial"]
        self.t0_s = ini["time_s"]
        self.x0 = np.concatenate([np.array(ini["r_m"]) / self.LU, np.array(ini["v_m_s"]) / self.VU])
        # Throttle floor never reached (checked): eta_min T_vac / a_max below the final mass.
        atm = data["atmosphere"]
        alt = np.array(atm["alt_m"])
        self.ln_rho = ca.interpolant("ln_rho", "bspline", [alt], np.log(atm["density_kg_m3"]))
        self.ln_p = ca.interpolant("ln_p", "bspline", [alt], np.log(atm["pressure_pa"]))
        self.a_snd = ca.interpolant("a_snd", "bspline", [alt], np.array(atm["speed_of_sound_m_s"]))
        ae = data["aero"]
        mach = np.array(ae["mach"])
        alpha = np.array(ae["alpha_rad"])
        # CasADi expects column-major (first grid index fastest) flattened data.
        ca_tab = np.array(ae["c_a"])  # [mach][alpha]
        cn_tab = np.array(ae["c_n_over_sin_alpha"])
        self.c_a = ca.interpolant("c_a", "bspline", [mach, alpha], ca_tab.ravel(order="F"))
        self.c_ns = ca.interpolant("c_ns", "bspline", [mach, alpha], cn_tab.ravel(order="F"))
        self.mach_max = float(mach[-1])
        self.alt_max = float(alt[-1])

    # Prescribed schedule (eq. 42), mission time in s -> (mass kg, throttle).
    def mass_throttle(self, t_s, phase):
        ph = self.ph
        if phase == 1:
            mdot = ph["throttle"] * ph["t_vac_n"] / ph["c_m_s"]
            return ph["m0_kg"] - mdot * t_s, ph["throttle"]
        a = ph["accel_limit_m_s2"]
        m = ph["m_limit_kg"] * ca.exp(-a * (t_s - ph["t_limit_s"]) / ph["c_m_s"])
        return m, a * m / ph["t_vac_n"]

    def body_axis(self, x, u):
        r, v = x[0:3], x[3:6]
        vr = v - ca.cross(ca.DM(self.omega), r)
        vrn = ca.sqrt(ca.dot(vr, vr) + 1e-30)
        uv = vr / vrn
        ea = ca.cross(uv, ca.DM([0.0, 1.0, 0.0]))
        ea = ea / ca.sqrt(ca.dot(ea, ea))
        eb = ca.cross(uv, ea)
        al, sg = u[0], u[1]
        b = ca.cos(al) * uv + ca.sin(al) * (ca.cos(sg) * ea + ca.sin(sg) * eb)
        return b, uv, vrn

    def rhs(self, x, u, t_s, phase):
        """x' (nd) and q*alpha (Pa rad) at mission time t_s."""
        r, v = x[0:3], x[3:6]
        rn = ca.sqrt(ca.dot(r, r))
        alt = rn * self.LU - self.rs_m
        alt_c = ca.fmin(ca.fmax(alt, -400.0), self.alt_max)
        rho = ca.exp(self.ln_rho(alt_c))
        p = ca.exp(self.ln_p(alt_c))
        asnd = self.a_snd(alt_c)
        b, uv, vrn = self.body_axis(x, u)
        vr_ms = vrn * self.VU
        q = 0.5 * rho * vr_ms**2
        mach = ca.fmin(vr_ms / asnd, self.mach_max)
        al = u[0]
        ca_ = self.c_a(ca.vertcat(mach, al))
        cns = self.c_ns(ca.vertcat(mach, al))
        m, eta = self.mass_throttle(t_s, phase)
        ph = self.ph
        thrust = eta * ph["t_vac_n"] - p * ph["exit_area_m2"]
        s = ph["s_ref_m2"]
        force = (thrust - q * s * ca_) * b + q * s * cns * (ca.cos(al) * b - uv)
        acc = -r / rn**3 + force / (m * self.AU)
        return ca.vertcat(v, acc), q * al

    def acc_si(self, r_m, v_m_s, one_b, t_s):
        """Our V' (m/s^2) at an FD node, for the model check."""
        x = np.concatenate([np.array(r_m) / self.LU, np.array(v_m_s) / self.VU])
        vr = x[3:6] - np.cross(self.omega, x[0:3])
        uv = vr / np.linalg.norm(vr)
        b = np.array(one_b) / np.linalg.norm(one_b)
        ea = np.cross(uv, [0.0, 1.0, 0.0])
        ea /= np.linalg.norm(ea)
        eb = np.cross(uv, ea)
        al = math.acos(max(-1.0, min(1.0, float(b @ uv))))
        w = b - math.cos(al) * uv
        sg = math.atan2(float(w @ eb), float(w @ ea)) if np.linalg.norm(w) > 1e-14 else 0.0
        phase = 1 if t_s <= self.ph["t_limit_s"] else 2
        f, _ = self.rhs(ca.DM(x), ca.DM([al, sg]), t_s, phase)
        return np.array(f[3:6]).ravel() * self.AU


def guess_states(model, n_nodes, tf_s):
    """Straight-line interpolation x(t) from x0 to a state on the target circle (doc)."""
    d = GUESS_DOWNRANGE_RAD
    rf = model.r_star * np.array([math.cos(d), 0.0, math.sin(d)])
    vf = model.v_star * np.array([-math.sin(d), 0.0, math.cos(d)])
    xf = np.concatenate([rf, vf])
    w = np.linspace(0.0, 1.0, n_nodes)
    return np.outer(1.0 - w, model.x0) + np.outer(w, xf), np.linspace(model.t0_s, tf_s, n_nodes)


def solve(model, intervals, warm=None):
    """Solves the NLP; returns a result dict (with the trajectory for warm starts)."""
    ph = model.ph
    t_lim = ph["t_limit_s"]
    dur1 = t_lim - model.t0_s
    # Intervals per phase proportional to the guessed durations (at least 4 each).
    n2 = max(4, int(round(intervals * (GUESS_TF_S - t_lim) / (GUESS_TF_S - model.t0_s))))
    n1 = intervals - n2
    opti = ca.Opti()
    tf = opti.variable()
    phases = []
    cons_qa = []
    for k, (n, phase) in enumerate(((n1, 1), (n2, 2))):
        X = opti.variable(6, n + 1)
        Xm = opti.variable(6, n)
        U = opti.variable(2, n + 1)
        Um = opti.variable(2, n)
        ts0 = model.t0_s if phase == 1 else t_lim
        dur = dur1 if phase == 1 else tf - t_lim
        h = dur / n / model.TU
        for j in range(n):
            ta = ts0 + dur * j / n
            tb = ts0 + dur * (j + 1) / n
            tm = 0.5 * (ta + tb)
            fa, qa_a = model.rhs(X[:, j], U[:, j], ta, phase)
            fb, _ = model.rhs(X[:, j + 1], U[:, j + 1], tb, phase)
            fm, qa_m = model.rhs(Xm[:, j], Um[:, j], tm, phase)
            opti.subject_to(Xm[:, j] == 0.5 * (X[:, j] + X[:, j + 1]) + h / 8 * (fa - fb))
            opti.subject_to(X[:, j + 1] == X[:, j] + h / 6 * (fa + 4 * fm + fb))
            cons_qa += [qa_a, qa_m]
        _, qa_end = model.rhs(X[:, n], U[:, n], ts0 + dur, phase)
        cons_qa.append(qa_end)
        opti.subject_to(opti.bounded(-ALPHA_MAX_RAD, ca.vec(U[0, :]), ALPHA_MAX_RAD))
        opti.subject_to(opti.bounded(-ALPHA_MAX_RAD, ca.vec(Um[0, :]), ALPHA_MAX_RAD))
        phases.append((X, Xm, U, Um, n, phase))
    qa = ca.vertcat(*cons_qa) / model.qa_lim
    opti.subject_to(opti.bounded(-1.0, qa, 1.0))
    (X1, _, U1, _, _, _), (X2, _, U2, _, _, _) = phases
    opti.subject_to(X1[:, 0] == model.x0)
    opti.subject_to(X2[:, 0] == X1[:, -1])
    opti.subject_to(U2[:, 0] == U1[:, -1])
    rf, vf = X2[0:3, -1], X2[3:6, -1]
    opti.subject_to(ca.dot(rf, rf) == model.r_star**2)
    opti.subject_to(ca.dot(vf, vf) == model.v_star**2)
    opti.subject_to(ca.dot(rf, vf) == 0)
    if model.plane is None:
        hv = ca.cross(rf, vf)
        opti.subject_to(ca.dot(hv, ca.DM(model.north)) == model.r_star * model.v_star * math.cos(model.inc))
    else:
        opti.subject_to(ca.dot(rf, ca.DM(model.plane)) == 0)
        opti.subject_to(ca.dot(vf, ca.DM(model.plane)) == 0)
    opti.subject_to(tf >= t_lim + 1.0)
    opti.minimize(tf / model.TU)
    # Initial guess.
    if warm is None:
        opti.set_initial(tf, GUESS_TF_S)
        tf_g = GUESS_TF_S
        xs, _ = guess_states(model, 2 * intervals + 1, tf_g)

        def at(s_frac):
            i = s_frac * (xs.shape[0] - 1)
            lo = min(int(math.floor(i)), xs.shape[0] - 2)
            w = i - lo
            return (1 - w) * xs[lo] + w * xs[lo + 1]

        for X, Xm, U, Um, n, phase in phases:
            ts0 = model.t0_s if phase == 1 else t_lim
            te = t_lim if phase == 1 else tf_g
            frac = lambda t: (t - model.t0_s) / (tf_g - model.t0_s)
            for j in range(n + 1):
                opti.set_initial(X[:, j], at(frac(ts0 + (te - ts0) * j / n)))
            for j in range(n):
                opti.set_initial(Xm[:, j], at(frac(ts0 + (te - ts0) * (j + 0.5) / n)))
            opti.set_initial(U, 0.0)
            opti.set_initial(Um, 0.0)
    else:
        opti.set_initial(tf, warm["t_f_s"])
        for (X, Xm, U, Um, n, phase), wp in zip(phases, warm["phases"]):
            tx = np.linspace(0.0, 1.0, wp["X"].shape[1])
            tm = (tx[:-1] + tx[1:]) / 2
            # Interleave nodes and midpoints for interpolation on the finer mesh.
            ta = np.concatenate([tx, tm])
            order = np.argsort(ta)
            xa = np.concatenate([wp["X"], wp["Xm"]], axis=1)[:, order]
            ua = np.concatenate([wp["U"], wp["Um"]], axis=1)[:, order]
            ta = ta[order]
            nx = np.linspace(0.0, 1.0, n + 1)
            nm = (nx[:-1] + nx[1:]) / 2
            for i in range(6):
                opti.set_initial(X[i, :], np.interp(nx, ta, xa[i]))
                opti.set_initial(Xm[i, :], np.interp(nm, ta, xa[i]))
            for i in range(2):
                opti.set_initial(U[i, :], np.interp(nx, ta, ua[i]))
                opti.set_initial(Um[i, :], np.interp(nm, ta, ua[i]))
    opti.solver("ipopt", {"print_time": False}, {k.split(".", 1)[1]: v for k, v in IPOPT_OPTS.items() if k.startswith("ipopt.")})
    clock = time.time()
    try:
        sol = opti.solve()
        ok = True
        val = sol.value
    except RuntimeError:
        ok = False
        val = opti.debug.value
    stats = opti.stats()
    t_f = float(val(tf))
    m_f, _ = model.mass_throttle(t_f, 2)
    qa_max = float(np.max(np.abs(np.array(val(qa)).ravel()))) * model.qa_lim
    out = {
        "converged": ok and stats.get("return_status") in ("Solve_Succeeded", "Solved_To_Acceptable_Level"),
        "return_status": stats.get("return_status"),
        "iterations": int(stats.get("iter_count", -1)),
        "solve_s": time.time() - clock,
        "intervals": [n1, n2],
        "t_f_s": t_f,
        "m_f_kg": float(m_f),
        "max_q_alpha_pa_rad": qa_max,
        "phases": [
            {"X": np.array(val(X)).reshape(6, -1), "Xm": np.array(val(Xm)).reshape(6, -1),
             "U": np.array(val(U)).reshape(2, -1), "Um": np.array(val(Um)).reshape(2, -1)}
            for X, Xm, U, Um, _, _ in phases
        ],
    }
    rfv = np.array(val(rf)).ravel()
    vfv = np.array(val(vf)).ravel()
    out["insertion"] = {
        "d_r_m": (np.linalg.norm(rfv) - model.r_star) * model.LU,
        "d_v_m_s": (np.linalg.norm(vfv) - model.v_star) * model.VU,
        "gamma_deg": math.degrees(math.asin(rfv @ vfv / (np.linalg.norm(rfv) * np.linalg.norm(vfv)))),
    }
    al_all = np.concatenate([out["phases"][k][key][0] for k in range(2) for key in ("U", "Um")])
    out["max_abs_alpha_deg"] = float(np.degrees(np.max(np.abs(al_all))))
    # The throttle floor of eq. (42) must not be reached (the schedule here ignores it).
    m_min = 0.4 * ph["t_vac_n"] / ph["accel_limit_m_s2"]
    out["throttle_floor_reached"] = bool(m_f < m_min)
    return out


def model_check(model):
    """Max |our V' - Rust V'| over the FD nodes, m/s^2 (and relative to |thrust accel|)."""
    nodes = model.m.get("fd_nodes") or []
    worst = 0.0
    for n in nodes:
        a = model.acc_si(n["r_m"], n["v_m_s"], n["one_b"], n["t_s"])
        worst = max(worst, float(np.linalg.norm(a - np.array(n["accel_m_s2"]))))
    return {"nodes": len(nodes), "max_accel_diff_m_s2": worst}


def strip(res):
    return {k: v for k, v in res.items() if k != "phases"}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--mission", action="append")
    ap.add_argument("--intervals", type=int, default=100)
    ap.add_argument("--mesh-check", action="store_true", help="re-solve on the doubled mesh")
    a = ap.parse_args()
    data = json.load(open(a.model))
    names = a.mission or list(data["missions"].keys())
    out = {"casadi": ca.__version__, "intervals": a.intervals, "missions": {}}
    for name in names:
        model = Model(data, name)
        mc = model_check(model)
        print(f"{name}: model check over {mc['nodes']} FD nodes: max |dV'| = {mc['max_accel_diff_m_s2']:.3e} m/s^2", flush=True)
        res = solve(model, a.intervals)
        print(f"{name}: {res['return_status']} in {res['iterations']} it, {res['solve_s']:.1f} s: "
              f"t_f = {res['t_f_s']:.4f} s, m_f = {res['m_f_kg']:.2f} kg, max|qa| = {res['max_q_alpha_pa_rad']:.2f}", flush=True)
        entry = strip(res)
        entry["model_check"] = mc
        if a.mesh_check and res["converged"]:
            fine = solve(model, 2 * a.intervals, warm=res)
            print(f"{name}: mesh check ({2 * a.intervals} intervals): {fine['return_status']}, "
                  f"t_f = {fine['t_f_s']:.4f} s, m_f = {fine['m_f_kg']:.2f} kg", flush=True)
            entry["mesh_check"] = strip(fine)
        out["missions"][name] = entry
    json.dump(out, open(a.out, "w"), indent=1)
    return 0 if all(m["converged"] for m in out["missions"].values()) else 1


if __name__ == "__main__":
    sys.exit(main())
