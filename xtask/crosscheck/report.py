#!/usr/bin/env python3
"""Write docs/vv/exo-crosscheck.{json,md} from the raw results of exo_collocation.py.

Usage: report.py RAW.json OUT.json OUT.md [--runtime-s SECONDS]

Joins our collocation optimum per case with the report's OTIS / AMS / AMS closed-loop rows
(Tables 7, 8, 10, 11, 13, typed in `cases.py`), computes differences, RMS per mode family,
the consistency relations t(31) <= t(43) <= t(51) and t(31) <= t(41) <= t(51)
(exo-test-state.md), and renders the mesh-convergence evidence. Pure Python (no numpy).
"""

import json
import math
import os
import platform
import re
import sys

import cases as C

MASS_TARGET_FRAC = 0.005  # issue target: AMS open-loop final mass within 0.5 % of ours
MESH_TARGET_S = 0.05  # brief: mesh change of burn-2 time below 0.05 s


def wrap180(deg):
    if deg is None:
        return None
    x = math.fmod(deg + 180.0, 360.0)
    if x < 0:
        x += 360.0
    return x - 180.0


def rms(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else float("nan")


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def fmt(x, nd=3):
    if x is None:
        return "—"
    if isinstance(x, float) and math.isnan(x):
        return "nan"
    return f"{x:.{nd}f}"


def family_of(case):
    return {31: "31", 43: "43", 41: "41", 51: "51", 46: "46"}[C.CASES[case]["mode"]]


def target_text(c):
    if c["mode"] == 46:
        return f"{c['alt_km']:g} km, {c['vel_m_s']:g} m/s, i {c['inc_deg']:g}°, γ {c['gamma_deg']:g}°"
    s = f"hp {c['perigee_alt_km']:g} km, e {c['ecc']:g}, i {c['inc_deg']:g}°"
    if c.get("raan_deg") is not None:
        s += f", Ω {c['raan_deg']:g}°"
    return s


FIXTURE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fixtures",
                           "missions", "exo")


def _nums(text):
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", text)]


def fixture_check():
    """Compare cases.py with fixtures/missions/exo/case-NN.ron if they exist (written by
    another helper; optional). Returns (checked, list of mismatch strings) or None."""
    if not os.path.isdir(FIXTURE_DIR):
        return None
    bad, checked = [], 0
    for cno, c in C.CASES.items():
        path = os.path.join(FIXTURE_DIR, f"case-{cno:02d}.ron")
        if not os.path.exists(path):
            bad.append(f"case {cno}: no fixture")
            continue
        text = open(path).read()
        checked += 1
        fam = C.FAMILY_STATES[c["family"]]
        m_r = re.search(r"r_eci_m:\s*\(([^)]*)\)", text)
        m_v = re.search(r"v_eci_m_s:\s*\(([^)]*)\)", text)
        m_t = re.search(r"target:\s*Mode(\d+)\(([^)]*)\)", text)
        m_m = re.search(r"initial_mass_kg:\s*([-\d.eE+]+)", text)
        if not (m_r and m_v and m_t and m_m):
            bad.append(f"case {cno}: fixture not parsed")
            continue
        if any(abs(a - b) > 1e-3 for a, b in zip(_nums(m_r.group(1)), fam["r_m"])):
            bad.append(f"case {cno}: r differs")
        if any(abs(a - b) > 1e-4 for a, b in zip(_nums(m_v.group(1)), fam["v_m_s"])):
            bad.append(f"case {cno}: v differs")
        if abs(float(m_m.group(1)) - C.MASS0_KG) > 1e-6:
            bad.append(f"case {cno}: initial mass differs")
        mode = int(m_t.group(1))
        fields = dict((k, float(v)) for k, v in re.findall(r"(\w+):\s*([-\d.eE+]+)", m_t.group(2)))
        if mode != c["mode"]:
            bad.append(f"case {cno}: mode {mode} != {c['mode']}")
            continue
        if mode == 46:
            want = {"altitude_m": c["alt_km"] * 1e3, "speed_m_s": c["vel_m_s"],
                    "inclination_deg": c["inc_deg"], "flight_path_angle_deg": c["gamma_deg"]}
        else:
            want = {"perigee_altitude_m": c["perigee_alt_km"] * 1e3, "eccentricity": c["ecc"],
                    "inclination_deg": c["inc_deg"]}
            if c.get("raan_deg") is not None:
                want["raan_deg"] = c["raan_deg"]
        for k, v in want.items():
            if k not in fields or abs(fields[k] - v) > 1e-9 * max(1.0, abs(v)):
                bad.append(f"case {cno}: {k} fixture {fields.get(k)} vs ours {v}")
    return checked, bad


REPORT_TEXT = os.environ.get(
    "CROSSCHECK_REPORT_TEXT",
    os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "seed",
                 "000_29aca29a00d40b1f.txt"))


def report_text_check():
    """Re-read Tables 7, 8, 10, 11, 13 from the report text (if available) and compare with the
    typed-in rows of cases.py. Returns (rows matched, mismatching cases) or None."""
    if not os.path.exists(REPORT_TEXT):
        return None
    got, cur = {}, None
    for line in open(REPORT_TEXT, encoding="utf-8"):
        f = [x for x in line.rstrip("\n").split("\t") if x != ""]
        if len(f) >= 5 and f[0].strip().isdigit() and f[1] == "OTIS":
            cur = int(f[0])
            got[cur] = []
            f = f[1:]
        if cur is not None and f and f[0] in ("OTIS", "AMS", "AMS closed-loop"):
            try:
                vals = [None if x.strip() == "N/A" else float(x) for x in f[1:]]
            except ValueError:
                continue
            if len(vals) == 3:
                vals.append(None)
            got[cur].append(vals)
    bad = []
    for cno, rep in C.REPORT_RESULTS.items():
        rows = [[rep[k][q] for q in ("coast_s", "burn2_s", "final_mass_kg", "true_anomaly_deg")]
                for k in ("otis", "ams", "ams_closed_loop")]
        if got.get(cno) != rows:
            bad.append(cno)
    return len(C.REPORT_RESULTS) - len(bad), bad


def build(raw):
    out_cases = {}
    for key, r in raw["results"].items():
        cno = int(key)
        best = r["best"]
        rep = C.REPORT_RESULTS[cno]
        ins = best["insertion"]
        ours = {
            "coast_s": best["coast_s"],
            "burn2_s": best["burn2_s"],
            "final_mass_kg": best["final_mass_kg"],
            "true_anomaly_deg": wrap180(ins["true_anomaly_deg"]),
            "arg_perigee_deg": ins["arg_perigee_deg"],
            "raan_deg": ins["raan_deg"],
            "insertion": ins,
            "terminal_residual_nd_max": best["terminal_residual_nd_max"],
            "ipopt_status": best["status"],
            "converged": best["success"],
            "iterations": best["iterations"],
            "solve_time_s": best["solve_time_s"],
            "winning_guess": best["guess"],
        }
        conv = [a for a in r["attempts"] if a["success"]]
        t_conv = [a["burn2_s"] for a in conv]
        attempts = [{"guess": a["guess"], "status": a["status"], "iterations": a["iterations"],
                     "burn2_s": a["burn2_s"], "coast_s": a["coast_s"],
                     "solve_time_s": a["solve_time_s"]} for a in r["attempts"]]
        diffs = {}
        for col in ("otis", "ams", "ams_closed_loop"):
            diffs[col] = {
                "burn2_s": best["burn2_s"] - rep[col]["burn2_s"],
                "coast_s": best["coast_s"] - rep[col]["coast_s"],
                "final_mass_kg": best["final_mass_kg"] - rep[col]["final_mass_kg"],
                "final_mass_rel": (best["final_mass_kg"] - rep[col]["final_mass_kg"]) / best["final_mass_kg"],
            }
        out_cases[cno] = {
            "case": cno,
            "mode": C.CASES[cno]["mode"],
            "target": C.CASES[cno],
            "ours": ours,
            "attempts": attempts,
            "attempts_converged": len(conv),
            "attempts_total": len(attempts),
            "converged_burn2_spread_s": (max(t_conv) - min(t_conv)) if t_conv else None,
            "report": {"source": f"{rep['table']} of the report (§11), typed in xtask/crosscheck/cases.py",
                       "otis": rep["otis"], "ams": rep["ams"], "ams_closed_loop": rep["ams_closed_loop"]},
            "ours_minus_report": diffs,
        }
    return dict(sorted(out_cases.items()))


def family_stats(cs):
    stats = {}
    for fam in ("31", "43", "41", "51", "46"):
        rows = [c for c in cs.values() if str(c["mode"]) == fam and c["ours"]["converged"]]
        st = {"cases": [c["case"] for c in rows]}
        for col in ("otis", "ams", "ams_closed_loop"):
            d = [c["ours_minus_report"][col]["burn2_s"] for c in rows]
            st[f"burn2_minus_{col}_mean_s"] = mean(d)
            st[f"burn2_minus_{col}_rms_s"] = rms(d)
            st[f"burn2_minus_{col}_max_abs_s"] = max((abs(x) for x in d), default=float("nan"))
        dm = [c["ours_minus_report"]["otis"]["final_mass_rel"] for c in rows]
        st["final_mass_rel_vs_otis_rms"] = rms(dm)
        stats[fam] = st
    return stats


def consistency(cs):
    """Check t(lo) <= t(hi) for every (lo, hi) pair, on ours and on the report's columns."""
    out = {}
    for src in ("ours", "otis", "ams", "ams_closed_loop"):
        checks = []
        for name, lo, hi in C.CONSISTENCY_PAIRS:
            if lo not in cs or hi not in cs:
                continue
            if src == "ours":
                tl, th = cs[lo]["ours"]["burn2_s"], cs[hi]["ours"]["burn2_s"]
            else:
                tl, th = C.REPORT_RESULTS[lo][src]["burn2_s"], C.REPORT_RESULTS[hi][src]["burn2_s"]
            checks.append({"relation": name, "lo_case": lo, "hi_case": hi, "t_lo_s": tl, "t_hi_s": th,
                           "margin_s": th - tl, "holds": th - tl >= -1e-6})
        out[src] = checks
    return out


def write_md(doc, path):
    cs = doc["cases"]
    L = []
    w = L.append
    w("# Exo-atmospheric V&V cross-check: independent direct collocation (CasADi + IPOPT)")
    w("")
    w("Generated by `xtask/crosscheck/run.sh` (do not edit by hand; rerun instead). "
      "Machine-readable twin: `docs/vv/exo-crosscheck.json`.")
    w("")
    w("This page gives, for each of the report's 41 burn–coast–burn cases (§11, Tables 6, 9, 12), "
      "an optimum computed by a direct method that shares no code with the Rust AMS solver "
      "(`ascent-exo`). It is the reference for the issue target *\"open-loop final mass within "
      "0.5 % of the independent collocation optimum for every case\"*: compare `ours.final_mass_kg` "
      "in the JSON (0.5 % ≈ 8–17 kg ≈ 1–2 s of burn 2).")
    w("")
    w("## Problem solved")
    w("")
    w("- Initial state per inclination family, vehicle and constants from "
      "`shared/reference/exo-test-state.md` (90 km, 2556.789 m/s, γ 28.1588°, 70,000 kg); "
      "μ = 3.986004418e14 m³/s², R₀ = 6,378,137 m; inverse-square gravity, no atmosphere, no Earth "
      "rotation; ECI with Z north, RAAN measured in it.")
    w("- Burn 1: 2,303,000 N, Isp 711.395 s, ṁ₁ = 330.1129 kg/s (g₀ = 9.80665), fixed 81.7902 s; "
      "jettison 37,557 kg; free coast, 0 ≤ t_c ≤ 1500 s (upper bound never active); burn 2: 29,269 N, Isp 330 s, ṁ₂ = 9.044265 kg/s, free "
      "duration (not bounded by the X-37 propellant load; bounded above by 95 % of the stack mass so "
      "the mass stays positive). Cost: minimum burn-2 duration (= maximum final mass).")
    w("- Terminal constraints (smooth forms): Mode 31: energy, |h|² = p, h_z = √p cos i. "
      "Mode 41: energy, h = √p·n̂(i, Ω). Mode 43: |r| = r_p, |v| = v_p, r·v = 0, h_z = r_p v_p cos i "
      "(also the circular cases 17–19). Mode 51: |r| = r_p, r·v = 0, h = r_p v_p·n̂(i, Ω) "
      "(also 36–38). Mode 46: |r|, |v|, r·v = r V sin γ, h_z = r V cos γ cos i.")
    w("- Cases 17–19 and 36–38 are circular at 300 / 500 / 1000 km (report-notes.md correction of "
      "Tables 6 and 9).")
    w("")
    m = doc["solver"]["mesh"]
    w("## Transcription and solver")
    w("")
    w(f"- Multiple-interval Legendre–Gauss–Radau collocation, degree {m['degree']} per interval "
      f"(CasADi `collocation_points(d, 'radau')`), intervals burn 1 / coast / burn 2 = "
      f"{m['intervals_burn1']} / {m['intervals_coast']} / {m['intervals_burn2']}; state (r, v, m) "
      "non-dimensionalised (R₀, √(R₀³/μ), phase initial mass), unit-vector thrust control at the "
      "collocation points with |u|² = 1; phases linked by continuity (mass jump at jettison).")
    w(f"- CasADi {doc['solver']['casadi_version']} `Opti`, IPOPT 3.14.19 with MUMPS; options "
      f"`{json.dumps(doc['solver']['ipopt_options'])}`.")
    w("- Initial guesses (deterministic): for each of three coasts (100 s, 200 s with burn 2 ×1.1, "
      "20 s), a constant-pitch shooting guess — pitch above the local horizontal in the initial "
      "orbit plane, chosen on a 5° grid (−30°…+30°) for burn 1 and burn 2 independently; burn 2 "
      "integrated (RK4) until the target orbital energy is reached; the pair with the smallest miss "
      "in radius (100 km scale) and flight-path angle (5° scale) plus burn time (1000 s scale) is "
      "kept. In addition, each case is warm-started from the solutions of the more constrained "
      "cases that are feasible for it (51 → 43, 41; 43, 41 → 31). The best converged attempt is "
      "reported; every attempt is in the JSON.")
    w("- Why not the simpler guess: a first version (tangential burn 1, coast 100 s, horizontal "
      "burn 2 with a rocket-equation duration) let IPOPT converge, for cases 9 and 28, to spurious "
      "local optima with zero coast and burn 2 of 645–882 s (negative final mass, before the "
      "upper bound on burn 2 was added): the guessed trajectory overshot the target altitude by "
      "≈ 350 km. The constant-pitch shooting guess removes this.")
    w("")
    w("## Results")
    w("")
    w("ν is the true anomaly at insertion (wrapped to ±180°), ω the argument of perigee, Ω the "
      "RAAN (ECI). ν and ω are undefined (—) for circular insertions.")
    w("")
    w("| case | mode | target | coast (s) | burn 2 (s) | m_f (kg) | ν (°) | ω (°) | Ω (°) | IPOPT status | iter | time (s) | starts conv./total | spread (s) |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for cno, c in cs.items():
        o = c["ours"]
        sp = c["converged_burn2_spread_s"]
        w(f"| {cno} | {c['mode']} | {target_text(c['target'])} | {fmt(o['coast_s'], 2)} | "
          f"{fmt(o['burn2_s'], 3)} | {fmt(o['final_mass_kg'], 2)} | {fmt(o['true_anomaly_deg'], 2)} | "
          f"{fmt(o['arg_perigee_deg'], 2)} | {fmt(o['raan_deg'], 3)} | {o['ipopt_status']} | "
          f"{o['iterations']} | {fmt(o['solve_time_s'], 2)} | {c['attempts_converged']}/{c['attempts_total']} | "
          f"{fmt(sp, 3)} |")
    w("")
    w("*spread* = largest minus smallest burn-2 time among the converged starts (local optima / "
      "flat optimum).")
    fails = [cno for cno, c in cs.items() if not c["ours"]["converged"]]
    w("")
    if fails:
        w(f"**Not converged:** cases {', '.join(map(str, fails))} (status in the table above).")
    else:
        w("All 41 cases converged (`Solve_Succeeded`).")
    w("")
    w("## Comparison with the report (Tables 7, 8, 10, 11, 13)")
    w("")
    w("Differences are ours − report. Burn durations should be compared with the AMS column and "
      "masses with the OTIS column (report-notes.md: AMS masses use ṁ₂ ≈ 9.0502 kg/s, OTIS ṁ₂ = "
      "9.0443 kg/s, as we do).")
    w("")
    w("| case | mode | burn 2 ours | OTIS | AMS | AMS CL | Δ OTIS | Δ AMS | m_f ours | m_f OTIS | Δm/m OTIS (%) | coast ours | OTIS | AMS | ν ours | ν OTIS | ν AMS |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for cno, c in cs.items():
        o, rp, d = c["ours"], c["report"], c["ours_minus_report"]
        w(f"| {cno} | {c['mode']} | {fmt(o['burn2_s'], 2)} | {fmt(rp['otis']['burn2_s'], 2)} | "
          f"{fmt(rp['ams']['burn2_s'], 2)} | {fmt(rp['ams_closed_loop']['burn2_s'], 2)} | "
          f"{d['otis']['burn2_s']:+.2f} | {d['ams']['burn2_s']:+.2f} | {fmt(o['final_mass_kg'], 1)} | "
          f"{fmt(rp['otis']['final_mass_kg'], 1)} | {100 * d['otis']['final_mass_rel']:+.2f} | "
          f"{fmt(o['coast_s'], 1)} | {fmt(rp['otis']['coast_s'], 1)} | {fmt(rp['ams']['coast_s'], 1)} | "
          f"{fmt(o['true_anomaly_deg'], 2)} | {fmt(rp['otis']['true_anomaly_deg'], 2)} | "
          f"{fmt(rp['ams']['true_anomaly_deg'], 2)} |")
    w("")
    neg = [(cno, c["ours"]["true_anomaly_deg"], c["report"]["otis"]["true_anomaly_deg"])
           for cno, c in cs.items() if c["mode"] in (31, 41)
           and c["ours"]["true_anomaly_deg"] is not None and c["ours"]["true_anomaly_deg"] < -0.5]
    w("Every true anomaly in the report is ≥ 0 (apparently unsigned, from an arccos); ours is "
      "signed (negative = insertion before perigee)."
      + (" Free-attachment cases inserted before perigee here: "
         + ", ".join(f"{cno} (ours {nu:.2f}°, OTIS {o:.2f}°)" for cno, nu, o in neg)
         + "; compare magnitudes." if neg else ""))
    w("")
    same = []
    for a in (1, 2, 3, 4, 5, 6, 9, 10, 11, 12, 13, 14):
        for b in (7, 8, 15, 16):
            if a in cs and b in cs and C.CASES[a]["mode"] == C.CASES[b]["mode"] \
                    and abs(cs[a]["ours"]["burn2_s"] - cs[b]["ours"]["burn2_s"]) < 1e-3:
                same.append((b, a))
    if same:
        w("")
        w("Cases " + ", ".join(f"{b} = {a}" for b, a in same) + " (burn 2 equal within 1 ms): "
          "the 28.5° and 51.6° states share altitude, speed and flight-path angle and start in "
          "the target plane, so without a node constraint the problems are congruent "
          "(exo-test-state.md: \"case 7 at 28.5° costs the same as case 2\"). Between the same "
          "pairs the report's burn-2 times differ by up to "
          + ", ".join(f"{max(abs(C.REPORT_RESULTS[b][col]['burn2_s'] - C.REPORT_RESULTS[a][col]['burn2_s']) for b, a in same):.2f} s ({name})"
                      for col, name in (("otis", "OTIS"), ("ams", "AMS")))
          + ".")
    w("")
    w("### Burn-2 differences per mode family (ours − report, seconds)")
    w("")
    w("| mode | cases | mean vs OTIS | RMS vs OTIS | max |Δ| OTIS | mean vs AMS | RMS vs AMS | max |Δ| AMS | RMS vs AMS closed-loop | RMS Δm/m vs OTIS (%) |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for fam, st in doc["family_stats"].items():
        cl = st["cases"]
        if not cl:
            continue
        w(f"| {fam} | {cl[0]}–{cl[-1]} ({len(cl)}) | {st['burn2_minus_otis_mean_s']:+.2f} | "
          f"{st['burn2_minus_otis_rms_s']:.2f} | {st['burn2_minus_otis_max_abs_s']:.2f} | "
          f"{st['burn2_minus_ams_mean_s']:+.2f} | {st['burn2_minus_ams_rms_s']:.2f} | "
          f"{st['burn2_minus_ams_max_abs_s']:.2f} | {st['burn2_minus_ams_closed_loop_rms_s']:.2f} | "
          f"{100 * st['final_mass_rel_vs_otis_rms']:.2f} |")
    w("")
    w("Expected (exo-test-state.md): ≈ 0.6–0.85 s RMS against OTIS in Modes 31/43; ≈ 3 s shorter "
      "than OTIS on average in Modes 41/51 (up to ≈ 10 s in case 25), because the report's OTIS "
      "(and AMS) solutions are sub-optimal there (see the consistency relations below). Coasts and "
      "ν in Modes 31/41 are weakly determined (flat optimum, §11.2–11.3): differences of tens of "
      "seconds in coast are expected.")
    w("")
    w("## Consistency relations")
    w("")
    w("A solution of the more constrained case is feasible for the less constrained one with the "
      "same (a, e, i), so at the optimum t(31) ≤ t(43) ≤ t(51) and t(31) ≤ t(41) ≤ t(51) "
      "(pairs: 31/43 = cases 1–8 / 9–16, 31/41 = 1–8 / 20–27, 41/51 = 20–27 / 28–35, "
      "43/51 = 9–19 / 28–38).")
    w("")
    w("| source | pairs checked | violations |")
    w("|---|---|---|")
    for src, checks in doc["consistency"].items():
        bad = [c for c in checks if not c["holds"]]
        txt = "; ".join(f"{c['relation']}: case {c['lo_case']} {c['t_lo_s']:.2f} s > case "
                        f"{c['hi_case']} {c['t_hi_s']:.2f} s (by {-c['margin_s']:.2f} s)" for c in bad)
        w(f"| {src} | {len(checks)} | {len(bad)}{': ' + txt if bad else ''} |")
    w("")
    ours = doc["consistency"]["ours"]
    minm = min(ours, key=lambda c: c["margin_s"]) if ours else None
    if minm:
        w(f"Smallest margin in our results: {minm['relation']} cases {minm['lo_case']}/{minm['hi_case']}, "
      f"{minm['margin_s']:.4f} s.")
    w("")
    w("## Mesh convergence and transcription check")
    w("")
    w("Selected cases re-solved on the halved and on the doubled mesh (all interval counts ×0.5 "
      "and ×2), warm-started from the base solution; target |Δ burn 2| < "
      f"{MESH_TARGET_S} s between base and doubled mesh. *Re-propagation*: the base solution's "
      "control (Lagrange-interpolated over each interval's Radau points, renormalised) flown by "
      f"RK4 with {next(iter(doc['mesh_check'].values()))['repropagation_rk4_step_s'] if doc['mesh_check'] else '?'} s "
      "steps from the initial state, independently of the NLP; the miss is against the "
      "collocated final state.")
    w("")
    w("| case | coarse burn 2 (s) | base burn 2 (s) | fine burn 2 (s) | coarse − base (s) | fine − base (s) | coast coarse / base / fine (s) | status coarse, fine | re-propagation miss (m, m/s) |")
    w("|---|---|---|---|---|---|---|---|---|")
    for key, mc in doc["mesh_check"].items():
        w(f"| {key} | {mc['coarse_burn2_s']:.6f} | {mc['base_burn2_s']:.6f} | {mc['fine_burn2_s']:.6f} | "
          f"{mc['delta_coarse_burn2_s']:+.2e} | {mc['delta_burn2_s']:+.2e} | "
          f"{mc['coarse_coast_s']:.2f} / {mc['base_coast_s']:.2f} / {mc['fine_coast_s']:.2f} | "
          f"{mc['coarse_status']}, {mc['fine_status']} | "
          f"{mc['repropagation_pos_err_m']:.1e}, {mc['repropagation_vel_err_m_s']:.1e} |")
    if doc["mesh_check"]:
        worst = max(abs(mc["delta_burn2_s"]) for mc in doc["mesh_check"].values())
        w("")
        w(f"Largest |fine − base| = {worst:.2e} s "
          f"({'meets' if worst < MESH_TARGET_S else 'does NOT meet'} the {MESH_TARGET_S} s target). "
          "In Modes 31/41 the coast can move between meshes without changing burn 2 (flat optimum).")
    w("")
    w("## Typed-in report data")
    w("")
    rc = doc["report_text_check"]
    if rc is None:
        w("The report text was not found; the typed-in rows of Tables 7, 8, 10, 11, 13 were not "
          "re-checked in this run.")
    else:
        w(f"The typed-in OTIS / AMS / closed-loop rows (`cases.py`) were re-read from the report "
          f"text in this run: {rc['cases_matching']}/41 cases match"
          + (f"; mismatching: {rc['mismatching_cases']}." if rc["mismatching_cases"] else "."))
    w("")
    w("## Case table against the mission fixtures")
    w("")
    fc = doc["fixture_check"]
    if fc is None:
        w("`fixtures/missions/exo/` not present: not checked (the script does not depend on it).")
    elif not fc["mismatches"]:
        w(f"The hard-coded case table and initial states (`xtask/crosscheck/cases.py`) agree with "
          f"all {fc['cases_checked']} `fixtures/missions/exo/case-NN.ron` files (target, mode, "
          "initial r, v and mass). The script does not read them.")
    else:
        w("Mismatches between `cases.py` and `fixtures/missions/exo/`: " + "; ".join(fc["mismatches"]))
    w("")
    w("## How to rerun")
    w("")
    w("```sh")
    w("xtask/crosscheck/run.sh            # venv in target/crosscheck-venv (or $CROSSCHECK_VENV)")
    w("target/crosscheck-venv/bin/python xtask/crosscheck/exo_collocation.py --case 25   # one case")
    w("```")
    w("")
    w(f"Last run: {doc['run']['total_runtime_s']:.0f} s wall for {len(cs)} cases incl. multi-starts and "
      f"mesh checks, on {doc['run']['machine']} (2 shared cores). Not part of default CI.")
    w("")
    with open(path, "w") as f:
        f.write("\n".join(L))


def main(argv):
    raw_path, out_json, out_md = argv[1:4]
    runtime = None
    if "--runtime-s" in argv:
        runtime = float(argv[argv.index("--runtime-s") + 1])
    with open(raw_path) as f:
        raw = json.load(f)
    cs = build(raw)
    doc = {
        "description": "Independent direct-collocation (CasADi/IPOPT, LGR) optimum of the 41 "
                       "exo-atmospheric burn-coast-burn cases of report §11, with the report's "
                       "OTIS / AMS / AMS closed-loop results (Tables 7, 8, 10, 11, 13).",
        "generated_by": "xtask/crosscheck/run.sh",
        "units": "s, kg, deg, m, m/s; differences are ours - report",
        "constants": {"mu_m3_s2": C.MU_M3_S2, "r0_m": C.R0_M, "g0_m_s2": C.G0_M_S2,
                      "burn1_mdot_kg_s": C.BURN1_MDOT_KG_S, "burn2_mdot_kg_s": C.BURN2_MDOT_KG_S,
                      "burn1_duration_s": C.BURN1_DURATION_S, "mass0_kg": C.MASS0_KG,
                      "jettison_kg": C.JETTISON_KG},
        "initial_states": {k: v for k, v in C.FAMILY_STATES.items()},
        "initial_state_source": "shared/reference/exo-test-state.md",
        "solver": {"mesh": raw["mesh"], "ipopt_options": raw["ipopt_options"],
                   "casadi_version": raw["casadi_version"], "cold_guesses": raw["cold_guesses"]},
        "run": {"total_runtime_s": runtime if runtime is not None else raw["total_wall_time_s"],
                "solver_wall_time_s": raw["total_wall_time_s"],
                "machine": f"{platform.system()} {platform.machine()}, Python {platform.python_version()}"},
        "cases": cs,
        "family_stats": family_stats(cs),
        "consistency": consistency(cs),
        "mesh_check": raw["mesh_check"],
        "fixture_check": None,
        "report_text_check": None,
    }
    rc = report_text_check()
    if rc is not None:
        doc["report_text_check"] = {"cases_matching": rc[0], "mismatching_cases": rc[1]}
    fc = fixture_check()
    if fc is not None:
        doc["fixture_check"] = {"dir": "fixtures/missions/exo", "cases_checked": fc[0],
                                "mismatches": fc[1]}
    with open(out_json, "w") as f:
        json.dump({**doc, "cases": {str(k): v for k, v in cs.items()}}, f, indent=1)
    write_md(doc, out_md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
