#!/usr/bin/env python3
"""Writes docs/vv/ascent-crosscheck.{json,md} from the raw results of ascent_collocation.py and
the model export of `cargo xtask vv ascent-export`.

Usage: ascent_report.py RAW.json MODEL.json OUT.json OUT.md --runtime-s N
"""

import argparse
import json
import math

PSF_DEG_PA_RAD = 47.8803 * math.pi / 180.0  # 1 psf-deg in Pa rad (report-notes.md)

# The report's numbers for reference (never used by the solver).
REPORT = {
    "ares-i": {
        "table20_mean_m_f_kg": 45827.58,
        "table20_std_m_f_kg": 336.45,
        "table20_mean_r_f_m": 6507775.52,
        "table20_mean_v_f_m_s": 7797.74,
        "table20_mean_gamma_f_deg": 0.8089,
        "table20_mean_peak_qalpha_psf_deg": 1362.44,
        "note_table20": "500 dispersed closed-loop runs with winds, |alpha_t q| <= 3000 psf-deg (§12.2.3, eq. (2))",
        "penalty_rel": 0.009,
        "penalty_kg": 430.0,
        "note_penalty": "nominal no-wind closed loop, 500 psf-deg vs unconstrained (§12.2.2)",
        "unconstrained_peak_qalpha_psf_deg": 6000.0,
    },
    "rlv": {
        "table15": {"i_deg": 49.1, "e": 0.0, "altitude_km": 200.0, "raan_deg": -107.5},
        "note": "§12.1 gives the target (Table 15) and the Monte-Carlo figures only: no nominal final mass is printed",
    },
}

CASE_ORDER = ["ares-i-unconstrained", "ares-i-qalpha", "rlv"]


def fmt(x, nd=1):
    return "—" if x is None else f"{x:,.{nd}f}"


def alpha_bound_text(cases):
    active = [n for n, c in cases.items()
              if any(m >= b - 1e-3 for m, b in zip(c["max_abs_alpha_deg"], c["alpha_bounds_deg"]))]
    b = next(iter(cases.values()))["alpha_bounds_deg"]
    head = f"The α bounds (±{b[0]:.0f}° stage 1, ±{b[1]:.0f}° stage 2) are "
    return head + ("active in " + ", ".join(active) + "." if active else "inactive in every case.")


def case_json(c):
    keep = ["mission", "constrained", "status", "converged", "iterations", "wall_s", "case_wall_s", "intervals",
            "h1_s", "t_rise_s", "t_b1_s", "tau_s", "t_f_s", "m_f_kg", "m_ig2_kg", "propellant_margin_kg",
            "stage1_residual_kg", "peak_q_pa", "peak_q_alpha_stage1_pa_rad", "peak_q_alpha_upper_pa_rad_info",
            "max_abs_alpha_deg", "alpha_bounds_deg", "insertion", "target_miss", "rk4", "rk4_alpha_relative", "guess", "alt_guess"]
    e = {k: c[k] for k in keep if k in c}
    e["peak_q_alpha_stage1_psf_deg"] = c["peak_q_alpha_stage1_pa_rad"] / PSF_DEG_PA_RAD
    prof = c.get("profile")
    if prof:
        rows = prof["rows"]
        iq = max(range(len(rows)), key=lambda j: rows[j][2])
        e["at_peak_q_node"] = dict(zip(prof["columns"], rows[iq]))
    mc = c.get("mesh_check")
    if mc:
        e["mesh_check"] = {k: mc.get(k) for k in ("status", "converged", "intervals", "h1_s", "mesh_factor", "m_f_kg", "tau_s",
                                                   "peak_q_alpha_stage1_pa_rad", "wall_s", "rk4")}
        e["mesh_check"]["d_m_f_kg"] = mc["m_f_kg"] - c["m_f_kg"]
    return e


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("raw")
    ap.add_argument("model")
    ap.add_argument("out_json")
    ap.add_argument("out_md")
    ap.add_argument("--runtime-s", type=float, default=float("nan"))
    ap.add_argument("--fly", help="ascent-fly.json of `cargo xtask vv ascent-fly` (the Rust replay)")
    a = ap.parse_args()
    raw = json.load(open(a.raw))
    model = json.load(open(a.model))
    cases = {n: case_json(raw["cases"][n]) for n in CASE_ORDER if n in raw["cases"]}
    fly = json.load(open(a.fly))["cases"] if a.fly else {}
    mu = model["earth"]["mu_m3_s2"]
    for n, c in cases.items():
        if n in fly:
            fr = fly[n]
            tg = model["missions"][c["mission"]]["target"]
            r, v = fr["r_eci_m"], fr["v_eci_m_s"]
            rn = math.sqrt(sum(x * x for x in r))
            vn = math.sqrt(sum(x * x for x in v))
            rv = sum(x * y for x, y in zip(r, v))
            h = [r[1] * v[2] - r[2] * v[1], r[2] * v[0] - r[0] * v[2], r[0] * v[1] - r[1] * v[0]]
            hn = math.sqrt(sum(x * x for x in h))
            fr["target_miss"] = {"d_r_m": rn - tg["r_m"], "d_v_m_s": vn - tg["v_m_s"],
                                 "d_gamma_deg": math.degrees(math.asin(rv / (rn * vn)) - tg["gamma_rad"]),
                                 "d_i_deg": math.degrees(math.acos(h[2] / hn) - tg["i_rad"])}
            if tg["kind"] == "Mode51":
                d = math.degrees(math.atan2(h[0], -h[1]) - tg["raan_rad"])
                fr["target_miss"]["d_raan_deg"] = (d + 180.0) % 360.0 - 180.0
            c["rust_replay"] = fr
    pen = None
    if "ares-i-unconstrained" in cases and "ares-i-qalpha" in cases:
        u, c = cases["ares-i-unconstrained"], cases["ares-i-qalpha"]
        if u["converged"] and c["converged"]:
            pen = {"kg": u["m_f_kg"] - c["m_f_kg"], "rel": (u["m_f_kg"] - c["m_f_kg"]) / u["m_f_kg"]}
            if "mesh_check" in u and "mesh_check" in c and u["mesh_check"]["converged"] and c["mesh_check"]["converged"]:
                d = u["mesh_check"]["m_f_kg"] - c["mesh_check"]["m_f_kg"]
                pen["doubled_mesh_kg"] = d
                pen["doubled_mesh_rel"] = d / u["mesh_check"]["m_f_kg"]
    out = {
        "schema": 1,
        "generated_by": "xtask/crosscheck/run_ascent.sh",
        "casadi": raw["casadi"],
        "runtime_s": a.runtime_s,
        "cases": cases,
        "ares_i_qalpha_penalty": pen,
        "report": REPORT,
    }
    json.dump(out, open(a.out_json, "w"), indent=1)
    open(a.out_json, "a").write("\n")

    ares = model["missions"]["ares-i"]
    rlv = model["missions"]["rlv"]
    L = []
    L.append("# §12 cross-check: independent direct collocation of the pad-to-orbit optima (Ares I, two-stage RLV)\n")
    L.append(f"Generated by `xtask/crosscheck/run_ascent.sh` (CasADi {raw['casadi']} + IPOPT, MUMPS) in "
             f"{a.runtime_s:.0f} s; do not edit, rerun. Machine-readable twin: `docs/vv/ascent-crosscheck.json`.\n")
    L.append("This is the **open-loop optimum from the pad** of the two §12 vehicles as the project's mission files "
             "define them (`fixtures/missions/ares-i-iss.ron`, `fixtures/missions/rlv-mc.ron`), computed by code that "
             "shares nothing with the Rust guidance. The report's §12 numbers are closed-loop results (the Ares I "
             "Table 20 ones with winds and dispersions) on the report's own vehicle data and aerodynamics, which are "
             "not public: the surrogate aerodynamics and the RSRM-shaped SRB trace of our fixtures make them a "
             "reference, not a target.\n")

    L.append("## Results\n")
    L.append("| case | IPOPT status | m_f (kg) | t_b1 (s) | t_f (s) | upper-stage burn τ (s) | propellant left (kg) | "
             "peak q (kPa) | peak \\|q α\\| stage 1 (psf-deg) | max \\|α\\| st. 1 / st. 2 (°) | mesh (rise, st. 1, st. 2) | wall (s) |")
    L.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|")
    for n, c in cases.items():
        al = c["max_abs_alpha_deg"]
        L.append(f"| {n} | {c['status']} ({c['iterations']} it) | {fmt(c['m_f_kg'])} | {c['t_b1_s']:.2f} | "
                 f"{c['t_f_s']:.2f} | {c['tau_s']:.2f} | {fmt(c['propellant_margin_kg'])} | {c['peak_q_pa'] / 1e3:.2f} | "
                 f"{fmt(c['peak_q_alpha_stage1_psf_deg'])} | {al[0]:.2f} / {al[1]:.2f} | {c['intervals']} | {c['wall_s']:.0f} |")
    L.append("")
    L.append("Propellant left = m_f − (upper-stage dry mass + payload); the NLP does not bound it (a negative "
             "value would mean the target needs more than the loaded propellant). Peak \\|q α\\| is over the "
             "collocation points of the first stage after the rise (where the constraint applies). "
             + alpha_bound_text(cases) + " α is signed with α < 0 = nose above V_r (away from the "
             "ground, in the lift-off launch plane); at the peak-q node:\n")
    for n, c in cases.items():
        pk = c.get("at_peak_q_node")
        if pk:
            L.append(f"- {n}: t = {pk['t_s']:.1f} s, altitude {pk['alt_site_sphere_m'] / 1e3:.2f} km, q = "
                     f"{pk['q_pa'] / 1e3:.2f} kPa, α = {pk['alpha_deg']:+.3f}°, q α = {pk['q_alpha_pa_rad']:+.1f} N·rad/m².")
    L.append("")

    L.append("### Mesh check and RK4 re-propagation\n")
    L.append("| case | doubled mesh | status | m_f (kg) | Δm_f vs base (kg) | RK4 miss base: Δr (m), ΔV (m/s), Δγ (°), Δi (°) | "
             "RK4 final-state difference vs collocation base / doubled: position (m), velocity (m/s) |")
    L.append("|---|---|---|---:|---:|---|---|")
    for n, c in cases.items():
        mc = c.get("mesh_check")
        rk = c.get("rk4")
        rk_s = "—" if not rk else (f"{rk['d_r_m']:+.2f}, {rk['d_v_m_s']:+.1e}, {rk['d_gamma_deg']:+.1e}, {rk['d_i_deg']:+.1e}"
                                   + (f", ΔΩ {rk['d_raan_deg']:+.1e}°" if "d_raan_deg" in rk else ""))
        if mc:
            rk2 = mc.get("rk4")
            diff = f"{rk['d_pos_vs_collocation_m']:.2f}, {rk['d_vel_vs_collocation_m_s']:.1e}" if rk else "—"
            if rk2:
                diff += f" / {rk2['d_pos_vs_collocation_m']:.2f}, {rk2['d_vel_vs_collocation_m_s']:.1e}"
            L.append(f"| {n} | {mc['intervals']} | {mc['status']} | {fmt(mc['m_f_kg'])} | {mc['d_m_f_kg']:+.2f} | {rk_s} | {diff} |")
        else:
            L.append(f"| {n} | not run | — | — | — | {rk_s} | — |")
    L.append("")

    L.append("RK4 miss = the RK4 final state against the targets, flying the solution's inertial body axis 1_b(t) "
             "(the attitude program a simulator would fly). Flying (α, σ)(t) relative to the *flown* V_r instead "
             "feeds every deviation of V_r back into the thrust direction, which is unstable at low speed just after "
             "the rise; that open-loop sensitivity (not a discretisation error) is listed for information:\n")
    for n, c in cases.items():
        ra = c.get("rk4_alpha_relative")
        if ra:
            L.append(f"- {n}: (α, σ) relative to the flown V_r: final state {ra['d_pos_vs_collocation_m']:,.0f} m, "
                     f"{ra['d_vel_vs_collocation_m_s']:.2f} m/s from the collocation state.")
    L.append("")
    L.append("Between the collocation points (RK4 re-propagation, 1_b(t) flown, steps ≤ 0.1 s in the first stage): peak q and peak "
             "\|q α\| in the first stage after the rise:\n")
    for n, c in cases.items():
        rk = c.get("rk4")
        if rk:
            L.append(f"- {n}: peak q {rk['peak_q_pa'] / 1e3:.2f} kPa, peak \|q α\| {rk['peak_q_alpha_stage1_pa_rad']:.1f} N·rad/m² "
                     f"= {rk['peak_q_alpha_stage1_pa_rad'] / PSF_DEG_PA_RAD:,.1f} psf-deg (collocation points: "
                     f"{c['peak_q_alpha_stage1_pa_rad']:.1f} N·rad/m²).")
    for n, c in cases.items():
        if c["mission"] == "ares-i":
            v = c["peak_q_alpha_upper_pa_rad_info"]
            L.append(f"- {n}, upper stage (information only: the J-2X stage has no aero data and no q·α limit in the "
                     f"mission, whose endo phase ends at SRB burn-out): \|q α\| up to {v:.1f} N·rad/m² = "
                     f"{v / PSF_DEG_PA_RAD:,.1f} psf-deg just after staging.")
    L.append("")
    L.append("Local-optimum check: each case re-solved from the other deterministic guess law (gravity turn ↔ pitch "
             "program):\n")
    for n, c in cases.items():
        ag = c.get("alt_guess")
        g = c.get("guess", {})
        if ag:
            L.append(f"- {n}: base guess {g.get('law')}; from the {ag['law']}: {ag['status']} ({ag['iterations']} it), "
                     f"m_f {ag['m_f_kg']:,.2f} kg (Δ {ag['d_m_f_kg']:+.3f} kg).")
    L.append("")
    if fly:
        L.append("### Model check: the optimal attitude programs flown by the Rust simulator\n")
        L.append("`cargo xtask vv ascent-fly` (`xtask/src/vv/ascent_fly.rs`) flies each solution's body axis 1_b(t) "
                 "(the polyline through its values at every node and midpoint, the rise included) open loop "
                 "through `ascent_sim::flight::simulate` — the project's 100 Hz RK4 simulator with its own "
                 "thrust, back-pressure, aerodynamics, US-76, mass and staging code — from the pad, η = 1, cut-off "
                 "at the collocation's t_f (inverse-square gravity, calm, altitude over the pad sphere; the "
                 "ground-impact altitude lowered to −100 m for the no-hold-down sink at ignition). The difference "
                 "to the collocation's final state is the disagreement of the two implementations of the model "
                 "plus the linear interpolation of 1_b between samples:\n")
        L.append("| case | Rust outcome | Rust m_f (kg) | Δm_f vs collocation (kg) | final state vs collocation: position (m), velocity (m/s) | "
                 "Rust miss: Δr (m), ΔV (m/s), Δγ (°), Δi (°) | Rust peak q (kPa), peak \\|q α\\| (N·rad/m²) |")
        L.append("|---|---|---:|---:|---|---|---|")
        for n, c in cases.items():
            fr = c.get("rust_replay")
            if not fr:
                continue
            tm = fr["target_miss"]
            miss = (f"{tm['d_r_m']:+.2f}, {tm['d_v_m_s']:+.4f}, {tm['d_gamma_deg']:+.1e}, {tm['d_i_deg']:+.1e}"
                    + (f", ΔΩ {tm['d_raan_deg']:+.1e}°" if "d_raan_deg" in tm else ""))
            L.append(f"| {n} | {fr['outcome']} | {fr['mass_kg']:,.2f} | {fr['d_mass_kg']:+.3f} | "
                     f"{fr['d_pos_vs_collocation_m']:.2f}, {fr['d_vel_vs_collocation_m_s']:.4f} | {miss} | "
                     f"{fr['peak_q_pa'] / 1e3:.2f}, {fr['peak_q_alpha_pa_rad']:.1f} |")
        L.append("")
        L.append("(The simulator's peak \\|q α\\| is over the whole flight, the rise and the upper stage included.)\n")
    L.append("### Insertion states (collocation, base mesh)\n")
    L.append("| case | r (m) | V (m/s) | γ (°) | i (°) | Ω (°) | a (m) | e | perigee × apogee above R₀ (km) |")
    L.append("|---|---:|---:|---:|---:|---:|---:|---:|---|")
    for n, c in cases.items():
        s = c["insertion"]
        L.append(f"| {n} | {s['r_m']:,.1f} | {s['v_m_s']:,.2f} | {s['gamma_deg']:.4f} | {s['i_deg']:.5f} | "
                 f"{s['raan_deg']:.4f} | {s['a_m']:,.1f} | {s['e']:.5f} | "
                 f"{s['perigee_alt_above_R0_km']:.1f} × {s['apogee_alt_above_R0_km']:.1f} |")
    L.append("")

    L.append("### Against the report\n")
    r = REPORT["ares-i"]
    if pen:
        L.append(f"- **Ares I q·α penalty** (unconstrained minus \\|α_t q\\| ≤ 500 psf-deg, base mesh): "
                 f"**{pen['kg']:,.1f} kg = {100 * pen['rel']:.2f} %** of the unconstrained final mass"
                 + (f" (doubled mesh: {pen['doubled_mesh_kg']:,.1f} kg = {100 * pen['doubled_mesh_rel']:.2f} %)"
                    if "doubled_mesh_kg" in pen else "")
                 + f". Report §12.2.2: about {100 * r['penalty_rel']:.1f} % = {r['penalty_kg']:.0f} kg "
                 f"(closed loop, nominal, no wind; its unconstrained trajectory peaks at ≈ "
                 f"{r['unconstrained_peak_qalpha_psf_deg']:.0f} psf-deg).")
    else:
        L.append("- **Ares I q·α penalty**: not available (one of the two Ares I cases did not converge, see the status column).")
    if "ares-i-qalpha" in cases:
        c = cases["ares-i-qalpha"]
        L.append(f"- **Ares I final mass**: {fmt(c['m_f_kg'])} kg with the 500 psf-deg limit (open loop, no wind); report "
                 f"Table 20: mean {r['table20_mean_m_f_kg']:,.2f} kg (σ {r['table20_std_m_f_kg']:.2f} kg) over 500 "
                 "dispersed closed-loop runs with winds and the 3000 psf-deg limit of eq. (2), at the same "
                 f"−11 × 100 nm insertion (r_f {r['table20_mean_r_f_m']:,.2f} m, V_f {r['table20_mean_v_f_m_s']:,.2f} m/s, "
                 f"γ_f {r['table20_mean_gamma_f_deg']}°). Our payload (25,406 kg) was *defined* from that mean "
                 "(`fixtures/vehicles/ares-i.ron`), so the propellant left is the figure of merit: the surrogate "
                 f"vehicle (RSRM-shaped SRB trace, surrogate aerodynamics) reaches the insertion with "
                 f"{c['propellant_margin_kg']:,.0f} kg of J-2X propellant to spare, i.e. it delivers "
                 f"{100 * c['propellant_margin_kg'] / r['table20_mean_m_f_kg']:.1f} % more than the report's mean — "
                 "an open-loop optimum without winds against a closed loop with winds, so part of the gap is "
                 "the winds and the guidance, the rest the vehicle data we had to assume.")
    t15 = REPORT["rlv"]["table15"]
    L.append(f"- **RLV**: Table 15 target i = {t15['i_deg']}°, e = {t15['e']}, altitude {t15['altitude_km']} km, "
             f"ascending node {t15['raan_deg']}° (reached: see the insertion table); {REPORT['rlv']['note']}, so the "
             "RLV result is a reference for the Rust linked guidance only.")
    L.append("- **Rust**: at this commit `ascent_sim::run` does not fly these linked lift-off-to-orbit missions "
             "(`setup::exo_setup` refuses an `OnPad` start and `setup::endo_setup` a multi-stage vehicle, "
             "`SetupError::NeedsEndoGuidance` / `EndoUnsupported`), so there is no Rust open-loop number to set "
             "beside these yet; this file is the reference for when there is.\n")

    L.append("## Method\n")
    L.append(
        "- **Same model data, independent code.** `cargo xtask vv ascent-export` (`xtask/src/vv/ascent_export.rs`) "
        "loads both missions through `ascent_sim::config` and writes the WGS-84 μ and ω_E, the pad's ECI position at "
        f"lift-off (θ₀ = {ares['site']['earth_rotation_angle_at_liftoff_rad']}, ECI X through Greenwich), its geocentric "
        f"radius R_site = {ares['site']['radius_m']:,.1f} m, the launch azimuths (§3.2 eq. (1), ascending branch: "
        f"Ares I {math.degrees(ares['launch_azimuth_rad']):.3f}°, RLV {math.degrees(rlv['launch_azimuth_rad']):.3f}°), "
        "the stages (masses, burn times, engines; the SRB's T_vac(t), ṁ(t) tables after the file's ToStageImpulse "
        "scaling, ṁ = T_vac/(g₀ I_sp)), the aero reference areas and C_A, C_N/sin α of the Rust interpolants on "
        "(Mach, signed α) grids (Mach steps 0.02 to 3, 0.1 to 10, 0.5 to 30; α every 0.5° to ±90°), US-76 ρ, p, a "
        "on an altitude grid (25 m to 100 km, 250 m to 300 km), the payload, the vertical rise, the q·α limits and "
        "the targets. `xtask/crosscheck/ascent_collocation.py` writes the dynamics itself in CasADi with cubic "
        "B-splines through those samples.")
    L.append(
        "- **Dynamics** (3-DOF point mass in the ECI frame frozen at lift-off; §4.2, §4.4 eqs. (10)–(14) in "
        "dimensional form): ṙ = V, V̇ = −μ r/|r|³ + [(T − A) 1_b + N 1_n]/m(t); inverse-square gravity (no J2); "
        "V_r = V − ω_E × r (no wind); q = ρ|V_r|²/2; T = max(0, T_vac(t) − p_a A_e) (§4.4 eq. (13)); "
        "A = q S C_A(M, α), N = q S C_N(M, α) along the body normal in the plane of 1_b and V_r (zero sideslip, "
        "§4.3 eqs. (5)–(9)), α the angle between the thrust/body axis and V_r; altitude h = |r| − R_site (the "
        "sphere through the pad, as the Rust endo model, `setup/endo.rs`).")
    L.append(
        "- **Mass and staging** (prescribed, §7.3): liquid stages burn at the rated ṁ; the SRB follows its "
        "piecewise-linear ṁ(t) table, integrated exactly. The first stage burns to its end (Ares I: the SRB curve, "
        f"{ares['stages'][0]['burn_time_s']:.1f} s; RLV: all its propellant, {rlv['stages'][0]['burn_time_s']:.2f} s); "
        "its dry mass drops at burn-out and the upper stage ignites at once (`coast_after: None` in both vehicle "
        "files; `flight/stage_run.rs` models no hold-down). Stages without aero data (the Ares I J-2X stage) feel no "
        "aerodynamic force; the RLV orbiter has its own table (`winged-rlv-upper.ron`).")
    L.append(
        f"- **Vertical rise** ({ares['vertical_rise_s']:.0f} s Ares I, {rlv['vertical_rise_s']:.0f} s RLV, from ignition "
        "at t = 0): thrust along the local geocentric vertical r/|r| from the pad at rest in the rotating frame, "
        "no decision variables. No hold-down, as in the Rust simulator: the SRB thrust ramps from 0 to 13.6 MN in "
        "0.2 s, so the Ares I stack sinks a few centimetres before it climbs (report-notes.md: a hold-down would "
        "save ≈ 20 kg). Aero coefficients at α = 0 during the rise.")
    L.append(
        "- **Optimal control problem**: three phases — rise (fixed), first stage (fixed duration = its burn time), "
        "upper stage (free duration τ); minimise τ, i.e. maximise the final mass. Controls (α, σ) at nodes and "
        "midpoints define 1_b relative to 1_Vr (α signed, σ the roll of the α plane about V_r from the lift-off "
        "launch plane), |α| ≤ 40° in stage 1 and ≤ 85° in stage 2 (see the results for whether they are active). "
        "Terminal conditions: Ares I the §6.1 four-constraint set r*, V*, γ*, i* (EndoFour with r* = R₀ + 129,640 m "
        f"= {ares['target']['r_m']:,.1f} m, V* = {ares['target']['v_m_s']} m/s, γ* = "
        f"{math.degrees(ares['target']['gamma_rad']):.4f}°, i* = {math.degrees(ares['target']['i_rad']):.1f}°); "
        f"RLV Mode 51 (§9.5) e = 0: r* = R₀ + 200 km = {rlv['target']['r_m']:,.1f} m, V* = √(μ/r*) = "
        f"{rlv['target']['v_m_s']:.3f} m/s, γ = 0 and the plane 1_h = (sin Ω sin i, −cos Ω sin i, cos i) with "
        "i = 49.1°, Ω = −107.5° in the lift-off ECI frame (`orbit_normal_eci`, §9 eq. (14)). Ares I constrained case: "
        f"\\|q α\\| ≤ {ares['q_alpha_limit_pa_rad']} N·rad/m² (500 psf-deg, §12.2.1 eq. (1)) at every collocation "
        "point of the first stage after the rise.")
    L.append(
        "- **Transcription**: Hermite–Simpson (separated); mesh nodes on every knot of the SRB table (its thrust is "
        "piecewise linear in time) and at the instant of the ignition ramp where T_vac = p₀ A_e (the kink of "
        "max(0, ·) at 0.017 s), intervals ≤ 0.5 s in the rise, ≤ h₁ = 2 s in the first stage, 60 uniform "
        "intervals in the upper stage; IPOPT (MUMPS, exact Hessian, tol 1e-9). **Mesh check**: re-solved with every "
        "interval split in two (all three phases), warm-started from the base solution. **RK4 check**: the optimal "
        "inertial body axis 1_b(t) (its values at node, midpoint, node of each interval, joined by the quadratic and "
        "normalised) flown from the pad by classical RK4, 20 steps per interval (the rise with r/|r|), and the final "
        "state compared with the targets and with the collocation state.")
    L.append(
        "- **Initial guesses** (deterministic, never a Rust solution): the rise, then for Ares I a gravity turn "
        "(α = kick for 10 s, then α = 0) with the kick found by bisection in log(kick) so that the Earth-relative "
        "flight-path angle at SRB burn-out is 25°; for the RLV a pitch program (body axis in the lift-off launch "
        "plane, pitched above the local horizontal linearly from 90° at the end of the rise to 20° at burn-out) — "
        "the RLV's gravity turn falls over whatever the kick (lift-off T/W 1.37, 150 s first stage: the "
        "Earth-relative gravity turn is unstable and the Coriolis drift alone tips it; IPOPT still converges from "
        "it, see the local-optimum check). Upper stage: body axis in the plane of r and V, pitched above the "
        "local horizontal linearly from the burn-out γ to −5°; τ = 0.95 × the full burn. The constrained Ares I "
        "case starts from the same guess as the unconstrained one, not from its solution.\n")

    L.append("## How this model differs from the Rust guidance model\n")
    L.append(
        "- The Rust §10 linked guidance (`ascent-link`) solves the endo phase with the §4–6 FD method and the exo "
        "phase with the §7 AMS method, which uses a **linear gravity model per exo burn** after the junction; here "
        "gravity is inverse-square everywhere, and both phases are optimised together in one NLP (the exact "
        "open-loop optimum of the whole problem, not of the §10 linked approximation).\n"
        "- The Rust simulator flies the rise with the body axis held at the local vertical of each 1 Hz guidance "
        "cycle start; here it follows r/|r| continuously (≈ 6e-5 rad per second of Earth rotation apart at most).\n"
        "- Smooth B-splines through samples of US-76 (which has kinks at layer bases) and of the bicubic-PCHIP aero "
        "tables, instead of the exact Rust evaluations; the aero tables are clamped at their ends by the Rust "
        "interpolant and the samples carry that. The model check above (the Rust simulator flying the optimal "
        "attitude programs) bounds the combined effect of these differences on the final state.\n"
        "- No wind, no dispersions, no navigation or actuator model; the |q α| limit is imposed pointwise at the "
        "collocation points only (it can be exceeded slightly between them), and only in the first stage.\n"
        "- The final mass is not bounded by the upper stage's load (see the propellant-left column).\n")
    open(a.out_md, "w").write("\n".join(L))


if __name__ == "__main__":
    main()
