#!/usr/bin/env python3
"""Independent direct-collocation optimum of the report's §12 lift-off-to-orbit problems.

The open-loop optimal ascent from the pad of the Ares I (§12.2, to the -11 x 100 nm insertion
of Table 18, with and without the nominal |alpha_t q| <= 500 psf-deg limit of §12.2.1 eq. (1))
and of the two-stage RLV (§12.1, Table 15, no path constraint). It shares no code with the Rust
guidance: the only input is the model written by `cargo xtask vv ascent-export` (constants, pad
state, stages with the SRB's scaled T_vac(t) and mdot(t) tables, the US-76 and aero tables
sampled from the Rust interpolants, targets). Not part of CI: `run_ascent.sh` runs it.

Model (3-DOF point mass, inertial ECI frozen at lift-off; report §4.2 and §4.4 eqs. (10)-(14)
in dimensional form):
  r' = V
  V' = -mu r/|r|^3 + [(T - A) 1_b + N 1_n] / m(t)          (central gravity, no J2)
  V_r = V - w_E x r (no wind),  q = rho(h) |V_r|^2 / 2,  M = |V_r| / a(h),  h = |r| - R_site
  T = max(0, T_vac(t) - p(h) A_e)                          (§4.4 eq. (13))
  A = q S C_A(M, alpha),  N 1_n = q S (C_N/sin alpha) (cos alpha 1_b - 1_Vr)
  alpha = angle between the body (thrust) axis and V_r; zero sideslip (the body axis is in
  the plane of V_r and the steering direction), so C_A, C_N are evaluated at |alpha|.
  m(t) prescribed: liquid m = m_ig - mdot (t - t_ig); solid m = m_ig - int mdot (the exported
  piecewise-linear table, integrated exactly). Staging drops the stage's dry mass (and any
  residual) at its burn-out; no coast (the vehicle files have none) and no hold-down (the
  Rust simulator has none: the stack leaves the pad under the SRB's 0 -> 13.6 MN ignition ramp
  and sinks by a few centimetres until thrust exceeds weight).
  Stages without aero data (the Ares I J-2X stage) feel no aerodynamic force.

Phases of the NLP:
  0  vertical rise [0, t_rise]: thrust along the local geocentric vertical r/|r| (the rise of
     `ascent-sim`), no decision variables; the aero coefficients at alpha = 0 (|alpha| < 0.1 deg
     there), the normal-force vector from the true geometry;
  1  first stage [t_rise, t_b1] (fixed: t_b1 = its burn time, the Ares I SRB curve end);
  2  upper stage [t_b1, t_b1 + tau], tau free.  Cost: min tau (= max final mass).
Controls (alpha, sigma) at nodes and midpoints with the body axis
  1_b = cos(alpha) 1_Vr + sin(alpha) [cos(sigma) e_a + sin(sigma) e_b],
  e_a = unit(1_Vr x Y), e_b = 1_Vr x e_a, Y = launch-plane normal at lift-off,
so alpha > 0, sigma = 0 pitches the nose down-range of V_r; alpha is signed (smooth through 0).
Path constraint (Ares I constrained case): |q alpha| <= Q_alpha at every node and midpoint of
phase 1 (after the rise; the report's endo phase ends at SRB burn-out).
Terminal conditions: EndoFour (Ares I): |r| = r*, |V| = V*, r.V = r* V* sin(gamma*),
(r x V).1_z = |r x V| cos(i*) (report §6.1 eqs. (2)-(4)); Mode 51 (RLV): |r| = r*, |V| = V*,
r.V = 0, r.1_h = V.1_h = 0 (report §9.5, 1_h from the exported i, Omega).

Transcription: Hermite-Simpson (separated), mesh nodes on every knot of the SRB table (the
thrust is piecewise linear in time) and where the ignition ramp crosses T_vac = p_pad A_e (the
kink of max(0, .)), intervals of at most h1/4 and h1 seconds in phases 0 and 1 (0.5 s, 2 s by
default) and `n2` uniform intervals in phase 2.  IPOPT (MUMPS), exact Hessian.
Checks: (a) re-solve on the doubled mesh (every interval split in two; warm start from the
base solution interpolated);
(b) RK4 re-propagation from the pad of the optimal inertial body axis 1_b(t) (its values at
node, midpoint, node joined by the quadratic and normalised) with `RK4_SUBSTEPS` steps per
interval, and the miss of the final state against the targets (also, for information, the
same with (alpha, sigma)(t) flown relative to the flown V_r, which is open-loop unstable at low
speed); (c) the re-solve from the other initial-guess law.

Initial guesses (deterministic): the rise, then either a gravity turn (alpha = kick for 10 s,
then alpha = 0 to first-stage burn-out, the kick found by bisection in log(kick) so that the
Earth-relative flight-path angle at burn-out is GUESS_GAMMA_B1_DEG) or a pitch program (the
body axis in the lift-off launch plane pitched above the local horizontal linearly from 90 deg
to GUESS_GAMMA_B1_DEG at burn-out), GUESS_LAW per vehicle; in the upper stage the body axis is
in the plane of r and V, pitched above the local horizontal linearly from the burn-out gamma to
GUESS_PITCH_END_DEG; tau = 0.95 x the stage's full burn time.

Usage:
  ascent_collocation.py --model target/crosscheck/ascent-model.json --out raw.json
                        [--case ares-i-unconstrained] [--mesh-check] [--alt-guess]
                        [--h1 2.0] [--n2 60] [--guess "pitch program"]
"""

import argparse
import json
import math
import sys
import time

import casadi as ca
import numpy as np

IPOPT_OPTS = {
    "print_level": 0,
    "max_iter": 3000,
    "tol": 1e-9,
    "acceptable_tol": 1e-7,
    "acceptable_iter": 10,
    "linear_solver": "mumps",
}

CASES = {
    "ares-i-unconstrained": ("ares-i", False),
    "ares-i-qalpha": ("ares-i", True),
    "rlv": ("rlv", False),
}

# Initial-guess law per vehicle (doc): the gravity turn of the low-T/W RLV (1.37 at lift-off,
# 150 s first stage) falls over whatever the kick (Earth-relative gravity turns are unstable
# and the Coriolis drift alone tips it), so the RLV starts from a pitch program.
GUESS_LAW = {"ares-i": "gravity turn", "rlv": "pitch program"}
GUESS_KICK_S = 10.0
GUESS_GAMMA_B1_DEG = {"ares-i": 25.0, "rlv": 20.0}
GUESS_PITCH_END_DEG = -5.0
GUESS_TAU_FRACTION = 0.95
ALPHA_MAX_DEG = (40.0, 85.0)  # bounds in phases 1 and 2
RK4_SUBSTEPS = 20


def unit(v):
    return v / np.linalg.norm(v)


class Mission:
    """The exported problem of one vehicle (SI in, scaled inside the NLP)."""

    def __init__(self, data, key):
        e = data["earth"]
        self.mu = e["mu_m3_s2"]
        self.LU = e["equatorial_radius_m"]
        self.TU = math.sqrt(self.LU**3 / self.mu)
        self.VU = self.LU / self.TU
        self.AU = self.LU / self.TU**2
        self.omega = np.array(e["omega_eci_rad_s"])  # rad/s
        ms = data["missions"][key]
        self.key = key
        self.ms = ms
        self.r_site = ms["site"]["radius_m"]
        self.x_pad = np.concatenate([np.array(ms["initial"]["r_m"]) / self.LU,
                                     np.array(ms["initial"]["v_m_s"]) / self.VU])
        self.t_rise = ms["vertical_rise_s"]
        # Launch plane at lift-off: up, down-range (azimuth from north towards east), normal.
        r0 = np.array(ms["site"]["r_eci_m"])
        up = unit(r0)
        east = unit(np.cross([0.0, 0.0, 1.0], up))
        north = np.cross(up, east)
        az = ms["launch_azimuth_rad"]
        self.down = math.cos(az) * north + math.sin(az) * east
        self.up0 = up
        self.y_ref = np.cross(self.down, up)
        atm = data["atmosphere"]
        alt = np.array(atm["alt_m"])
        self.alt_lo, self.alt_hi = float(alt[0]), float(alt[-1])
        self.ln_rho = ca.interpolant("ln_rho", "bspline", [alt], np.log(atm["density_kg_m3"]))
        self.ln_p = ca.interpolant("ln_p", "bspline", [alt], np.log(atm["pressure_pa"]))
        self.a_snd = ca.interpolant("a_snd", "bspline", [alt], np.array(atm["speed_of_sound_m_s"]))
        self.stages = [Stage(s, k) for k, s in enumerate(ms["stages"])]
        assert len(self.stages) == 2, "two-stage vehicles only"
        s0, s1 = self.stages
        self.t_b1 = s0.burn_time_s
        assert "None" in ms["stages"][0]["coast_after"], "a coast after stage 1 is not modelled"
        assert abs(s0.staging_time_s - s0.burn_time_s) < 1e-9, "staging at burn-out only"
        self.m_liftoff = ms["liftoff_mass_kg"]
        # Stage 2 ignition mass: stage-1 ignition mass minus its dry mass and all its propellant.
        self.m_ig2 = s1.ignition_mass_kg
        m_b1 = self.m_liftoff - s0.burned_kg(self.t_b1)
        self.residual_1_kg = m_b1 - s0.dry_kg - self.m_ig2
        self.m_empty_final = s1.dry_kg + ms["payload_kg"]
        tg = ms["target"]
        self.target = tg
        self.qa_lim = ms["q_alpha_limit_pa_rad"]
        self.funcs = {}
        self.p_pad = float(ca.exp(self.ln_p(0.0)))

    # --- dynamics -----------------------------------------------------------------------------
    def rhs_function(self, stage_index, mode):
        """CasADi Function (x[6] nd, u[2], m kg, T_vac N) -> (x' nd, q alpha Pa rad, q Pa)."""
        key = (stage_index, mode)
        if key in self.funcs:
            return self.funcs[key]
        st = self.stages[stage_index]
        x = ca.MX.sym("x", 6)
        u = ca.MX.sym("u", 3 if mode == "axis" else 2)
        m = ca.MX.sym("m")
        tv = ca.MX.sym("tv")
        r, v = x[0:3], x[3:6]
        rn = ca.sqrt(ca.dot(r, r))
        alt = ca.fmin(ca.fmax(rn * self.LU - self.r_site, self.alt_lo), self.alt_hi)
        rho = ca.exp(self.ln_rho(alt))
        p = ca.exp(self.ln_p(alt))
        asnd = self.a_snd(alt)
        om = ca.DM(self.omega * self.TU)
        vr = (v - ca.cross(om, r)) * self.VU  # m/s
        speed = ca.sqrt(ca.dot(vr, vr) + 1e-12)
        uv = vr / speed
        if mode == "rise":
            b = r / rn
            al = ca.MX(0.0)
        elif mode == "axis":
            # A given body axis (the RK4 check): alpha from the geometry, >= 0.
            b = u / ca.sqrt(ca.dot(u, u))
            al = ca.atan2(ca.norm_2(ca.cross(b, uv)), ca.dot(b, uv))
        else:
            ea = ca.cross(uv, ca.DM(self.y_ref))
            ea = ea / ca.sqrt(ca.dot(ea, ea))
            eb = ca.cross(uv, ea)
            al, sg = u[0], u[1]
            b = ca.cos(al) * uv + ca.sin(al) * (ca.cos(sg) * ea + ca.sin(sg) * eb)
        q = 0.5 * rho * speed**2
        thrust = ca.fmax(0.0, tv - p * st.exit_area_m2)
        force = thrust * b
        if st.aero is not None:
            mach = ca.fmin(speed / asnd, st.mach_max)
            al_t = ca.fmin(ca.fmax(al, -st.alpha_max), st.alpha_max)
            c_a = st.c_a(ca.vertcat(mach, al_t))
            c_ns = st.c_ns(ca.vertcat(mach, al_t))
            s = st.s_ref
            # N 1_n = q S (C_N / sin a)(cos a 1_b - 1_Vr), written with the true b.V_r.
            force = force - q * s * c_a * b + q * s * c_ns * (ca.dot(b, uv) * b - uv)
        acc = -r / rn**3 + force / (m * self.AU)
        f = ca.Function(f"f{stage_index}{mode}", [x, u, m, tv],
                        [ca.vertcat(v, acc), q * al, q, b])
        self.funcs[key] = f
        return f

    # --- meshes -------------------------------------------------------------------------------
    def mesh(self, h1, n2, factor=1):
        """Node times of phases 0 and 1 (s) and the phase-2 node fractions; `factor` splits
        every interval of the (h1, n2) mesh into that many equal parts (the mesh check)."""
        s0 = self.stages[0]
        knots = s0.knots_s() + s0.back_pressure_knots_s(self.p_pad)

        def piece(a, b, h):
            pts = sorted({a, b} | {k for k in knots if a < k < b})
            out = [pts[0]]
            for lo, hi in zip(pts[:-1], pts[1:]):
                n = factor * max(1, int(math.ceil((hi - lo) / h - 1e-9)))
                out += [lo + (hi - lo) * (j + 1) / n for j in range(n)]
            return np.array(out)

        return (piece(0.0, self.t_rise, h1 / 4.0), piece(self.t_rise, self.t_b1, h1),
                np.linspace(0.0, 1.0, factor * n2 + 1))


class Stage:
    def __init__(self, s, k):
        self.k = k
        self.name = s["name"]
        self.dry_kg = s["dry_mass_kg"]
        self.prop_kg = s["propellant_kg"]
        self.ignition_mass_kg = s["ignition_mass_kg"]
        self.burn_time_s = s["burn_time_s"]
        self.staging_time_s = s["staging_time_s"]
        self.exit_area_m2 = 0.0
        self.solid = None
        self.tvac_liquid = 0.0
        self.mdot_liquid = 0.0
        for e in s["engines"]:
            self.exit_area_m2 += e["count"] * e["exit_area_m2"]
            if e["kind"] == "solid":
                assert e["interpolation"] == "Linear", "piecewise-linear thrust curves only"
                assert self.solid is None and e["count"] == 1
                t = np.array(e["time_s"])
                mdot = np.array(e["mass_flow_kg_s"])
                cum = np.concatenate([[0.0], np.cumsum(0.5 * (mdot[1:] + mdot[:-1]) * np.diff(t))])
                self.solid = (t, np.array(e["thrust_vac_n"]), mdot, cum)
            else:
                self.tvac_liquid += e["count"] * e["thrust_vac_n"] * e["nominal_throttle"]
                self.mdot_liquid += e["count"] * e["mass_flow_kg_s"]
        assert not (self.solid is not None and self.tvac_liquid > 0), "mixed stages not modelled"
        a = s["aero"]
        self.aero = a
        if a is not None:
            mach = np.array(a["mach"])
            alpha = np.array(a["alpha_rad"])
            self.s_ref = a["s_ref_m2"]
            self.mach_max = float(mach[-1])
            self.alpha_max = float(alpha[-1])
            self.c_a = ca.interpolant(f"c_a{k}", "bspline", [mach, alpha],
                                      np.array(a["c_a"]).ravel(order="F"))
            self.c_ns = ca.interpolant(f"c_ns{k}", "bspline", [mach, alpha],
                                       np.array(a["c_n_over_sin_alpha"]).ravel(order="F"))

    def back_pressure_knots_s(self, p_pa):
        """Times where T_vac(t) crosses p A_e (the kink of max(0, T_vac - p A_e)) at pressure p."""
        if self.solid is None or self.exit_area_m2 == 0.0:
            return []
        t, tv, _, _ = self.solid
        lim = p_pa * self.exit_area_m2
        out = []
        for i in range(len(t) - 1):
            a, b = tv[i] - lim, tv[i + 1] - lim
            if a * b < 0:
                return [float(t[i] + (t[i + 1] - t[i]) * a / (a - b))]  # the ignition ramp only
        return out

    def knots_s(self):
        return [] if self.solid is None else list(self.solid[0])

    def tvac(self, tau):
        """Vacuum thrust, N, tau s after ignition (numbers)."""
        if self.solid is None:
            return self.tvac_liquid if 0.0 <= tau <= self.burn_time_s + 1e-9 else 0.0
        t, tv, _, _ = self.solid
        return float(np.interp(tau, t, tv, left=0.0, right=0.0))

    def burned_kg(self, tau):
        if self.solid is None:
            return self.mdot_liquid * tau
        t, _, md, cum = self.solid
        tau = min(max(tau, 0.0), t[-1])
        i = min(int(np.searchsorted(t, tau, side="right")) - 1, len(t) - 2)
        dt = tau - t[i]
        slope = (md[i + 1] - md[i]) / (t[i + 1] - t[i])
        return float(cum[i] + md[i] * dt + 0.5 * slope * dt * dt)


# --- NLP ------------------------------------------------------------------------------------
def hs_defects(opti, f, X, Xm, U, Um, m_n, m_m, tv_n, tv_m, h):
    """Hermite-Simpson defects on one phase; returns (f, q alpha, q) at nodes and midpoints."""
    n = Xm.shape[1]
    fmap = f.map(n + 1)
    fmm = f.map(n)
    fn, qan, qn, _ = fmap(X, U, m_n, tv_n)
    fm, qam, qm, _ = fmm(Xm, Um, m_m, tv_m)
    fa, fb = fn[:, :-1], fn[:, 1:]
    H = ca.repmat(h, 6, 1)
    opti.subject_to(Xm == 0.5 * (X[:, :-1] + X[:, 1:]) + H / 8 * (fa - fb))
    opti.subject_to(X[:, 1:] == X[:, :-1] + H / 6 * (fa + 4 * fm + fb))
    return qan, qam, qn, qm


def terminal(opti, M, rf, vf):
    tg = M.target
    rs, vs = tg["r_m"] / M.LU, tg["v_m_s"] / M.VU
    opti.subject_to(ca.dot(rf, rf) / rs**2 == 1.0)
    opti.subject_to(ca.dot(vf, vf) / vs**2 == 1.0)
    opti.subject_to(ca.dot(rf, vf) / (rs * vs) == math.sin(tg["gamma_rad"]))
    if tg["kind"] == "EndoFour":
        hv = ca.cross(rf, vf)
        # 1_N.h = |h| cos i* (report §6.1 eq. (3); the Rust FourConstraint's Psi_2).
        opti.subject_to((hv[2] - ca.norm_2(hv) * math.cos(tg["i_rad"])) / (rs * vs) == 0.0)
    elif tg["kind"] == "Mode51":
        hn = ca.DM(tg["orbit_normal_eci"])
        opti.subject_to(ca.dot(rf, hn) / rs == 0.0)
        opti.subject_to(ca.dot(vf, hn) / vs == 0.0)
    else:
        raise ValueError(tg["kind"])


def solve(M, constrained, h1, n2, guess, factor=1):
    t0n, t1n, s2 = M.mesh(h1, n2, factor)
    s0, s1 = M.stages
    n0, n1, nn2 = len(t0n) - 1, len(t1n) - 1, len(s2) - 1
    opti = ca.Opti()
    tau = opti.variable()
    # Phase 0 (rise) and 1 (first stage): fixed times, so m and T_vac are numbers.
    mids = lambda tn: 0.5 * (tn[:-1] + tn[1:])
    ph = []
    qa_cons = []
    q_all = []
    for k, (tn, mode) in enumerate(((t0n, "rise"), (t1n, "steer"))):
        n = len(tn) - 1
        X = opti.variable(6, n + 1)
        Xm = opti.variable(6, n)
        U = opti.variable(2, n + 1) if mode == "steer" else ca.DM.zeros(2, n + 1)
        Um = opti.variable(2, n) if mode == "steer" else ca.DM.zeros(2, n)
        tm = mids(tn)
        mn = ca.DM([M.m_liftoff - s0.burned_kg(t) for t in tn]).T
        mm = ca.DM([M.m_liftoff - s0.burned_kg(t) for t in tm]).T
        tvn = ca.DM([s0.tvac(t) for t in tn]).T
        tvm = ca.DM([s0.tvac(t) for t in tm]).T
        h = ca.DM(np.diff(tn) / M.TU).T
        qan, qam, qn, qm = hs_defects(opti, M.rhs_function(0, mode), X, Xm, U, Um, mn, mm, tvn, tvm, h)
        q_all += [qn, qm]
        if mode == "steer":
            amax = math.radians(ALPHA_MAX_DEG[0])
            opti.subject_to(opti.bounded(-amax, U[0, :], amax))
            opti.subject_to(opti.bounded(-amax, Um[0, :], amax))
            opti.subject_to(opti.bounded(-2 * math.pi, U[1, :], 2 * math.pi))
            opti.subject_to(opti.bounded(-2 * math.pi, Um[1, :], 2 * math.pi))
            qa_cons += [qan, qam]
        ph.append(dict(X=X, Xm=Xm, U=U, Um=Um, tn=tn, tm=tm))
    # Phase 2: upper stage, free duration tau.
    X = opti.variable(6, nn2 + 1)
    Xm = opti.variable(6, nn2)
    U = opti.variable(2, nn2 + 1)
    Um = opti.variable(2, nn2)
    sm = mids(s2)
    mn = M.m_ig2 - s1.mdot_liquid * tau * ca.DM(s2).T
    mm = M.m_ig2 - s1.mdot_liquid * tau * ca.DM(sm).T
    assert s1.solid is None, "a solid upper stage is not modelled"
    tvn = ca.DM.ones(1, nn2 + 1) * s1.tvac_liquid
    tvm = ca.DM.ones(1, nn2) * s1.tvac_liquid
    h = tau / M.TU * ca.DM(np.diff(s2)).T
    qan2, qam2, qn2, qm2 = hs_defects(opti, M.rhs_function(1, "steer"), X, Xm, U, Um, mn, mm, tvn, tvm, h)
    amax = math.radians(ALPHA_MAX_DEG[1])
    opti.subject_to(opti.bounded(-amax, U[0, :], amax))
    opti.subject_to(opti.bounded(-amax, Um[0, :], amax))
    opti.subject_to(opti.bounded(-2 * math.pi, U[1, :], 2 * math.pi))
    opti.subject_to(opti.bounded(-2 * math.pi, Um[1, :], 2 * math.pi))
    ph.append(dict(X=X, Xm=Xm, U=U, Um=Um, s=s2, sm=sm))
    # Linkage and boundary conditions.
    opti.subject_to(ph[0]["X"][:, 0] == M.x_pad)
    opti.subject_to(ph[1]["X"][:, 0] == ph[0]["X"][:, -1])
    opti.subject_to(ph[2]["X"][:, 0] == ph[1]["X"][:, -1])
    terminal(opti, M, X[0:3, -1], X[3:6, -1])
    tau_full = s1.prop_kg / s1.mdot_liquid
    opti.subject_to(opti.bounded(0.2 * tau_full, tau, 1.5 * tau_full))
    qa1 = ca.horzcat(*qa_cons)
    if constrained:
        opti.subject_to(opti.bounded(-1.0, qa1 / M.qa_lim, 1.0))
    opti.minimize(10.0 * tau / M.TU)
    # Initial guess.
    opti.set_initial(tau, guess["tau"])
    for k in range(3):
        g = guess["phases"][k]
        for key in ("X", "Xm") + (("U", "Um") if k > 0 else ()):
            opti.set_initial(ph[k][key], g[key])
    opti.solver("ipopt", {"print_time": False}, dict(IPOPT_OPTS))
    clock = time.time()
    try:
        sol = opti.solve()
        val = sol.value
    except RuntimeError:
        val = opti.debug.value
    wall = time.time() - clock
    stats = opti.stats()
    status = stats.get("return_status")
    tau_v = float(val(tau))
    phases = []
    for k in range(3):
        p = {"X": np.array(val(ph[k]["X"])).reshape(6, -1), "Xm": np.array(val(ph[k]["Xm"])).reshape(6, -1)}
        if k == 0:
            p["U"] = np.zeros((2, p["X"].shape[1]))
            p["Um"] = np.zeros((2, p["Xm"].shape[1]))
        else:
            p["U"] = np.array(val(ph[k]["U"])).reshape(2, -1)
            p["Um"] = np.array(val(ph[k]["Um"])).reshape(2, -1)
        phases.append(p)
    qa1v = np.array(val(qa1)).ravel()
    qall = np.concatenate([np.array(val(qq)).ravel() for qq in q_all + [qn2, qm2]])
    qa2v = np.concatenate([np.array(val(qan2)).ravel(), np.array(val(qam2)).ravel()])
    res = {
        "status": status,
        "converged": status in ("Solve_Succeeded", "Solved_To_Acceptable_Level"),
        "iterations": int(stats.get("iter_count", -1)),
        "wall_s": wall,
        "intervals": [n0, n1, nn2],
        "h1_s": h1,
        "mesh_factor": factor,
        "tau_s": tau_v,
        "t_rise_s": M.t_rise,
        "t_b1_s": M.t_b1,
        "t_f_s": M.t_b1 + tau_v,
        "m_f_kg": M.m_ig2 - s1.mdot_liquid * tau_v,
        "peak_q_pa": float(np.max(qall)),
        "peak_q_alpha_stage1_pa_rad": float(np.max(np.abs(qa1v))),
        "peak_q_alpha_upper_pa_rad_info": float(np.max(np.abs(qa2v))),
        "alpha_bounds_deg": list(ALPHA_MAX_DEG),
        "max_abs_alpha_deg": [float(np.degrees(np.max(np.abs(np.concatenate([phases[k]["U"][0], phases[k]["Um"][0]])))))
                              for k in (1, 2)],
        "phases": phases,
        "mesh": {"t0": t0n, "t1": t1n, "s2": s2},
    }
    res["insertion"] = insertion(M, phases[2]["X"][:, -1])
    return res


def insertion(M, x):
    r = x[0:3] * M.LU
    v = x[3:6] * M.VU
    rn, vn = np.linalg.norm(r), np.linalg.norm(v)
    h = np.cross(r, v)
    i = math.acos(h[2] / np.linalg.norm(h))
    raan = math.atan2(h[0], -h[1])
    gamma = math.asin(float(r @ v) / (rn * vn))
    energy = vn**2 / 2 - M.mu / rn
    a = -M.mu / (2 * energy)
    e_vec = ((vn**2 - M.mu / rn) * r - float(r @ v) * v) / M.mu
    tg = M.target
    out = {"r_m": rn, "v_m_s": vn, "gamma_deg": math.degrees(gamma), "i_deg": math.degrees(i),
           "raan_deg": math.degrees(raan), "a_m": a, "e": float(np.linalg.norm(e_vec)),
           "altitude_above_R0_m": rn - tg["altitude"]["R0_m"],
           "perigee_alt_above_R0_km": (a * (1 - np.linalg.norm(e_vec)) - tg["altitude"]["R0_m"]) / 1e3,
           "apogee_alt_above_R0_km": (a * (1 + np.linalg.norm(e_vec)) - tg["altitude"]["R0_m"]) / 1e3}
    return out


def target_miss(M, x):
    """Miss of a final state against the targets."""
    ins = insertion(M, x)
    tg = M.target
    miss = {"d_r_m": ins["r_m"] - tg["r_m"], "d_v_m_s": ins["v_m_s"] - tg["v_m_s"],
            "d_gamma_deg": ins["gamma_deg"] - math.degrees(tg["gamma_rad"]),
            "d_i_deg": ins["i_deg"] - math.degrees(tg["i_rad"])}
    if tg["kind"] == "Mode51":
        d = ins["raan_deg"] - math.degrees(tg["raan_rad"])
        miss["d_raan_deg"] = (d + 180.0) % 360.0 - 180.0
    return miss


# --- forward integration (guess and RK4 check) ---------------------------------------------
def f_num(M, stage, mode, x, u, m, tv):
    f = M.rhs_function(stage, mode)
    o = f(x, u, m, tv)
    return np.array(o[0]).ravel(), float(o[1]), float(o[2])


def rk4(M, stage, mode, x, u_of_t, t_a, t_b, n, mass_of_t, tv_of_t, track=None):
    """Classical RK4 over [t_a, t_b] in n steps; `track` (dict) gets the peak q and |q alpha|
    at the step starts."""
    h = (t_b - t_a) / n
    hs = h / M.TU
    t = t_a
    for _ in range(n):
        def F(tt, xx):
            return f_num(M, stage, mode, xx, u_of_t(tt, xx), mass_of_t(tt), tv_of_t(tt))[0]
        if track is not None:
            _, qa, q = f_num(M, stage, mode, x, u_of_t(t, x), mass_of_t(t), tv_of_t(t))
            track["q"] = max(track.get("q", 0.0), q)
            track["qa"] = max(track.get("qa", 0.0), abs(qa))
        k1 = F(t, x)
        k2 = F(t + h / 2, x + hs / 2 * k1)
        k3 = F(t + h / 2, x + hs / 2 * k2)
        k4 = F(t + h, x + hs * k3)
        x = x + hs / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
    return x


def frame(M, x):
    """1_Vr, e_a, e_b at state x (nd)."""
    r, v = x[0:3], x[3:6]
    vr = v - np.cross(M.omega * M.TU, r)
    uv = unit(vr)
    ea = unit(np.cross(uv, M.y_ref))
    return uv, ea, np.cross(uv, ea)


def controls_for_axis(M, x, b):
    uv, ea, eb = frame(M, x)
    c = float(b @ uv)
    w = b - c * uv
    wn = np.linalg.norm(w)
    if wn < 1e-12:
        return np.array([0.0, 0.0])
    al = math.atan2(wn, c)
    sg = math.atan2(float(w @ eb), float(w @ ea))
    if sg > math.pi / 2:
        al, sg = -al, sg - math.pi
    elif sg < -math.pi / 2:
        al, sg = -al, sg + math.pi
    return np.array([al, sg])


def fly_guess(M, h1, n2, kick_rad, with_states=True):
    """Gravity-turn guess on the mesh (doc); returns the per-phase arrays and gamma_b1."""
    t0n, t1n, s2 = M.mesh(h1, n2)
    s0, s1 = M.stages
    m0 = lambda t: M.m_liftoff - s0.burned_kg(t)
    tv0 = lambda t: s0.tvac(t)
    sub = 4
    out = []
    x = M.x_pad.copy()
    # Phase 0.
    X, Xm = [x], []
    for a, b in zip(t0n[:-1], t0n[1:]):
        xm = rk4(M, 0, "rise", x, lambda t, xx: np.zeros(2), a, 0.5 * (a + b), sub, m0, tv0)
        x = rk4(M, 0, "rise", xm, lambda t, xx: np.zeros(2), 0.5 * (a + b), b, sub, m0, tv0)
        Xm.append(xm)
        X.append(x)
    out.append({"X": np.array(X).T, "Xm": np.array(Xm).T})
    # Phase 1.
    if kick_rad is None:
        # Pitch program: the body axis in the lift-off launch plane, pitched above the local
        # horizontal linearly from 90 deg at the end of the rise to GUESS_GAMMA_B1_DEG.
        th_b1 = math.radians(GUESS_GAMMA_B1_DEG[M.key])

        def ctrl1(t, xx):
            s = (t - M.t_rise) / (M.t_b1 - M.t_rise)
            th = 0.5 * math.pi + (th_b1 - 0.5 * math.pi) * s
            up = unit(xx[0:3])
            dr = unit(np.cross(up, M.y_ref))
            return controls_for_axis(M, xx, math.cos(th) * dr + math.sin(th) * up)
    else:
        ctrl1 = lambda t, xx: np.array([kick_rad if t < M.t_rise + GUESS_KICK_S else 0.0, 0.0])
    X, Xm, U, Um = [x], [], [ctrl1(t1n[0], x)], []
    for a, b in zip(t1n[:-1], t1n[1:]):
        c = 0.5 * (a + b)
        xm = rk4(M, 0, "steer", x, ctrl1, a, c, sub, m0, tv0)
        x = rk4(M, 0, "steer", xm, ctrl1, c, b, sub, m0, tv0)
        Xm.append(xm)
        X.append(x)
        Um.append(ctrl1(c, xm))
        U.append(ctrl1(b, x))
    out.append({"X": np.array(X).T, "Xm": np.array(Xm).T, "U": np.array(U).T, "Um": np.array(Um).T})
    uv, _, _ = frame(M, x)
    gamma_b1 = math.asin(float(uv @ unit(x[0:3])))
    if not with_states:
        return None, gamma_b1
    # Phase 2: body axis pitched above the local horizontal, in the plane of r and V.
    tau = GUESS_TAU_FRACTION * s1.prop_kg / s1.mdot_liquid
    th0, th1 = gamma_b1, math.radians(GUESS_PITCH_END_DEG)

    def ctrl2(t, xx):
        s = (t - M.t_b1) / tau
        th = th0 + (th1 - th0) * min(max(s, 0.0), 1.0)
        up = unit(xx[0:3])
        hor = unit(xx[3:6] - float(xx[3:6] @ up) * up)
        return controls_for_axis(M, xx, math.cos(th) * hor + math.sin(th) * up)

    m1 = lambda t: M.m_ig2 - s1.mdot_liquid * (t - M.t_b1)
    tv1 = lambda t: s1.tvac_liquid
    tn = M.t_b1 + tau * s2
    X, Xm, U, Um = [x], [], [ctrl2(tn[0], x)], []
    for a, b in zip(tn[:-1], tn[1:]):
        c = 0.5 * (a + b)
        xm = rk4(M, 1, "steer", x, ctrl2, a, c, sub, m1, tv1)
        x = rk4(M, 1, "steer", xm, ctrl2, c, b, sub, m1, tv1)
        Xm.append(xm)
        X.append(x)
        Um.append(ctrl2(c, xm))
        U.append(ctrl2(b, x))
    out.append({"X": np.array(X).T, "Xm": np.array(Xm).T, "U": np.array(U).T, "Um": np.array(Um).T})
    return {"tau": tau, "phases": out, "law": "gravity turn" if kick_rad is not None else "pitch program",
            "kick_deg": None if kick_rad is None else math.degrees(kick_rad),
            "gamma_b1_deg": math.degrees(gamma_b1)}, gamma_b1


def initial_guess(M, h1, n2, law):
    if law == "pitch program":
        return fly_guess(M, h1, n2, None)[0]
    target = math.radians(GUESS_GAMMA_B1_DEG[M.key])
    lo, hi = math.log(math.radians(1e-4)), math.log(math.radians(10.0))
    # gamma_b1 decreases with the kick: bisection in log(kick) on a coarse mesh (the low-T/W
    # RLV needs a kick of order 0.01 deg), then the guess on the mesh.
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        _, g = fly_guess(M, 4.0, 10, math.exp(mid), with_states=False)
        if g > target:
            lo = mid
        else:
            hi = mid
    guess, _ = fly_guess(M, h1, n2, math.exp(0.5 * (lo + hi)))
    return guess


def interp_guess(prev, M, h1, n2, factor):
    """The previous solution interpolated onto the mesh (h1, n2, factor)."""
    t0n, t1n, s2 = M.mesh(h1, n2, factor)
    pm = prev["mesh"]
    grids = [(pm["t0"], t0n), (pm["t1"], t1n), (pm["s2"], s2)]
    phases = []
    for k, (old, new) in enumerate(grids):
        p = prev["phases"][k]
        ta = np.concatenate([old, 0.5 * (old[:-1] + old[1:])])
        order = np.argsort(ta)
        ta = ta[order]
        xa = np.concatenate([p["X"], p["Xm"]], axis=1)[:, order]
        ua = np.concatenate([p["U"], p["Um"]], axis=1)[:, order]
        nm = 0.5 * (new[:-1] + new[1:])
        q = {"X": np.array([np.interp(new, ta, xa[i]) for i in range(6)]),
             "Xm": np.array([np.interp(nm, ta, xa[i]) for i in range(6)]),
             "U": np.array([np.interp(new, ta, ua[i]) for i in range(2)]),
             "Um": np.array([np.interp(nm, ta, ua[i]) for i in range(2)])}
        phases.append(q)
    return {"tau": prev["tau_s"], "phases": phases}


def rk4_check(M, res, law="axis"):
    """Re-propagates the optimal control from the pad with RK4 (doc); returns the misses.

    law "axis": the inertial body axis 1_b(t) of the solution (quadratic through its values at
    node, midpoint, node, normalised) -- the attitude program a simulator would fly;
    law "alpha": (alpha, sigma)(t) relative to the flown V_r, which feeds any deviation of V_r
    back into the thrust direction (unstable at low speed: an open-loop sensitivity measure).
    """
    s0, s1 = M.stages
    m0 = lambda t: M.m_liftoff - s0.burned_kg(t)
    tv0 = lambda t: s0.tvac(t)
    tau = res["tau_s"]
    m1 = lambda t: M.m_ig2 - s1.mdot_liquid * (t - M.t_b1)
    tv1 = lambda t: s1.tvac_liquid
    x = M.x_pad.copy()
    mesh = res["mesh"]
    plan = [(0, "rise", mesh["t0"], m0, tv0), (0, "steer", mesh["t1"], m0, tv0),
            (1, "steer", M.t_b1 + tau * mesh["s2"], m1, tv1)]
    tracks = [{}, {}, {}]
    for k, (stage, mode, tn, mf, tvf) in enumerate(plan):
        p = res["phases"][k]
        if law == "axis" and mode == "steer":
            f = M.rhs_function(stage, mode)
            tm = 0.5 * (tn[:-1] + tn[1:])
            bn = np.array([np.array(f(p["X"][:, j], p["U"][:, j], mf(t), tvf(t))[3]).ravel() for j, t in enumerate(tn)]).T
            bm = np.array([np.array(f(p["Xm"][:, j], p["Um"][:, j], mf(t), tvf(t))[3]).ravel() for j, t in enumerate(tm)]).T
            mode = "axis"
        else:
            bn, bm = p["U"], p["Um"]
        for j, (a, b) in enumerate(zip(tn[:-1], tn[1:])):
            ua, um, ub = bn[:, j], bm[:, j], bn[:, j + 1]

            def u_of_t(t, xx, a=a, b=b, ua=ua, um=um, ub=ub):
                s = (t - a) / (b - a)
                # Quadratic through (0, ua), (1/2, um), (1, ub).
                return ua * (2 * s - 1) * (s - 1) + um * 4 * s * (1 - s) + ub * s * (2 * s - 1)

            x = rk4(M, stage, mode, x, u_of_t, a, b, RK4_SUBSTEPS, mf, tvf, track=tracks[k])
    xc = res["phases"][2]["X"][:, -1]
    miss = target_miss(M, x)
    miss["d_pos_vs_collocation_m"] = float(np.linalg.norm(x[0:3] - xc[0:3]) * M.LU)
    miss["d_vel_vs_collocation_m_s"] = float(np.linalg.norm(x[3:6] - xc[3:6]) * M.VU)
    miss["substeps_per_interval"] = RK4_SUBSTEPS
    miss["law"] = law
    miss["peak_q_pa"] = max(tr.get("q", 0.0) for tr in tracks)
    miss["peak_q_alpha_stage1_pa_rad"] = tracks[1].get("qa", 0.0)
    return miss


def replay(M, res):
    """The solution's inertial body axis at every node and midpoint (t, 1_b ECI), for flying it
    through the Rust simulator (`cargo xtask vv ascent-fly`); at the phase joins the last sample
    of a phase is moved 1 us earlier so that the polyline's times increase strictly."""
    s0, s1 = M.stages
    mesh = res["mesh"]
    tau = res["tau_s"]
    tn_all = [mesh["t0"], mesh["t1"], M.t_b1 + tau * mesh["s2"]]
    rows = []
    for k in range(3):
        p = res["phases"][k]
        stage = 0 if k < 2 else 1
        mode = "rise" if k == 0 else "steer"
        f = M.rhs_function(stage, mode)
        tn = tn_all[k]
        tm = 0.5 * (tn[:-1] + tn[1:])
        pts = []
        for j, t in enumerate(tn):
            pts.append((t, p["X"][:, j], p["U"][:, j]))
            if j < len(tm):
                pts.append((tm[j], p["Xm"][:, j], p["Um"][:, j]))
        for i, (t, x, u) in enumerate(pts):
            m = M.m_liftoff - s0.burned_kg(t) if k < 2 else M.m_ig2 - s1.mdot_liquid * (t - M.t_b1)
            tv = s0.tvac(t) if k < 2 else s1.tvac_liquid
            b = np.array(f(x, u, m, tv)[3]).ravel()
            tt = float(t) - (1e-6 if (i == len(pts) - 1 and k < 2) else 0.0)
            rows.append([tt, float(b[0]), float(b[1]), float(b[2])])
    xf = res["phases"][2]["X"][:, -1]
    return {"t_f_s": res["t_f_s"], "m_f_kg": res["m_f_kg"], "samples": rows,
            "r_f_m": list(xf[0:3] * M.LU), "v_f_m_s": list(xf[3:6] * M.VU)}


def profile(M, res):
    """Node samples (t, altitude, V_r, q, alpha, q alpha, mass) for the report."""
    rows = []
    s0, s1 = M.stages
    mesh = res["mesh"]
    tn_all = [mesh["t0"], mesh["t1"], M.t_b1 + res["tau_s"] * mesh["s2"]]
    for k in range(3):
        p = res["phases"][k]
        stage = 0 if k < 2 else 1
        mode = "rise" if k == 0 else "steer"
        for j, t in enumerate(tn_all[k]):
            x = p["X"][:, j]
            u = p["U"][:, j]
            m = M.m_liftoff - s0.burned_kg(t) if k < 2 else M.m_ig2 - s1.mdot_liquid * (t - M.t_b1)
            tv = s0.tvac(t) if k < 2 else s1.tvac_liquid
            _, qa, q = f_num(M, stage, mode, x, u, m, tv)
            rows.append([round(float(t), 4), round(float(np.linalg.norm(x[0:3]) * M.LU - M.r_site), 1),
                         round(float(q), 2), round(math.degrees(float(u[0])), 4), round(qa, 2), round(m, 1)])
    return {"columns": ["t_s", "alt_site_sphere_m", "q_pa", "alpha_deg", "q_alpha_pa_rad", "mass_kg"], "rows": rows}


def strip(res):
    return {k: v for k, v in res.items() if k not in ("phases", "mesh")}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--case", action="append", choices=list(CASES))
    ap.add_argument("--h1", type=float, default=2.0, help="largest phase-1 interval, s")
    ap.add_argument("--n2", type=int, default=60, help="phase-2 intervals")
    ap.add_argument("--mesh-check", action="store_true")
    ap.add_argument("--replay-out", help="write the optimal body-axis programs for `cargo xtask vv ascent-fly`")
    ap.add_argument("--alt-guess", action="store_true", help="re-solve from the other guess law too")
    ap.add_argument("--guess", choices=["gravity turn", "pitch program"], help="override GUESS_LAW")
    a = ap.parse_args()
    data = json.load(open(a.model))
    out = {"casadi": ca.__version__, "h1_s": a.h1, "n2": a.n2, "cases": {}}
    missions = {}
    replays = {}
    for name in a.case or list(CASES):
        key, constrained = CASES[name]
        if key not in missions:
            missions[key] = Mission(data, key)
        M = missions[key]
        clock = time.time()
        guess = initial_guess(M, a.h1, a.n2, a.guess or GUESS_LAW[key])
        print(f"{name}: guess {guess['law']} (kick {guess['kick_deg']} deg), gamma_b1 {guess['gamma_b1_deg']:.2f} deg "
              f"({time.time() - clock:.1f} s)", flush=True)
        res = solve(M, constrained, a.h1, a.n2, guess)
        print(f"{name}: {res['status']} in {res['iterations']} it, {res['wall_s']:.1f} s: tau = {res['tau_s']:.3f} s, "
              f"m_f = {res['m_f_kg']:.2f} kg, peak q = {res['peak_q_pa']:.0f} Pa, "
              f"peak |q alpha| (stage 1) = {res['peak_q_alpha_stage1_pa_rad']:.1f} Pa rad", flush=True)
        entry = strip(res)
        entry["constrained"] = constrained
        entry["mission"] = key
        entry["guess"] = {"law": guess["law"], "kick_deg": guess["kick_deg"], "gamma_b1_deg": guess["gamma_b1_deg"], "tau_s": guess["tau"]}
        entry["m_ig2_kg"] = M.m_ig2
        entry["stage1_residual_kg"] = M.residual_1_kg
        entry["propellant_margin_kg"] = res["m_f_kg"] - M.m_empty_final
        entry["target_miss"] = target_miss(M, res["phases"][2]["X"][:, -1])
        if res["converged"]:
            c = time.time()
            entry["rk4"] = rk4_check(M, res)
            entry["rk4"]["wall_s"] = time.time() - c
            entry["rk4_alpha_relative"] = rk4_check(M, res, law="alpha")
            print(f"{name}: RK4 miss {entry['rk4']}", flush=True)
            entry["profile"] = profile(M, res)
            replays[name] = dict(replay(M, res), mission=key)
        if a.alt_guess:
            other = "pitch program" if guess["law"] == "gravity turn" else "gravity turn"
            alt = solve(M, constrained, a.h1, a.n2, initial_guess(M, a.h1, a.n2, other))
            print(f"{name}: from the {other} guess: {alt['status']}, m_f = {alt['m_f_kg']:.2f} kg", flush=True)
            entry["alt_guess"] = {"law": other, "status": alt["status"], "converged": alt["converged"],
                                  "iterations": alt["iterations"], "m_f_kg": alt["m_f_kg"],
                                  "d_m_f_kg": alt["m_f_kg"] - res["m_f_kg"]}
        if a.mesh_check and res["converged"]:
            fine = solve(M, constrained, a.h1, a.n2, interp_guess(res, M, a.h1, a.n2, 2), factor=2)
            print(f"{name}: doubled mesh {fine['intervals']}: {fine['status']}, m_f = {fine['m_f_kg']:.2f} kg "
                  f"(diff {fine['m_f_kg'] - res['m_f_kg']:+.3f} kg)", flush=True)
            entry["mesh_check"] = strip(fine)
            if fine["converged"]:
                entry["mesh_check"]["rk4"] = rk4_check(M, fine)
        entry["case_wall_s"] = time.time() - clock
        out["cases"][name] = entry
        json.dump(out, open(a.out, "w"), indent=1)
        if a.replay_out:
            json.dump({"schema": 1, "cases": replays}, open(a.replay_out, "w"))
    return 0 if all(c["converged"] for c in out["cases"].values()) else 1


if __name__ == "__main__":
    sys.exit(main())
