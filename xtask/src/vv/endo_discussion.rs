//! The "why we differ from the report" text of `docs/vv/endo.md`, with every number taken
//! from the V&V record.

use super::endo_record::EndoVvRecord;

/// The discussion section.
pub fn text(r: &EndoVvRecord) -> String {
    let mut s = String::from("## Where and why our numbers differ from the report's Table 1\n\n");
    let ok: Vec<_> = r.missions.iter().filter(|m| m.open_loop.converged).collect();
    if ok.is_empty() {
        s.push_str("No mission converged in this run; nothing to compare.\n");
        return s;
    }
    let dtf: Vec<f64> = ok.iter().map(|m| m.open_loop.t_f_s - m.report.fd.t_f_s).collect();
    let dmf: Vec<f64> = ok.iter().map(|m| m.open_loop.m_f_kg - m.report.fd.m_f_kg).collect();
    let rng = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let (tl, th) = rng(&dtf);
    let (ml, mh) = rng(&dmf);
    let m0 = ok[0];
    s.push_str(&format!(
        "**The vehicle is a surrogate, so Table 1's absolute numbers are not reproduced.** The \
         report gives no X-33 mass, aerodynamics or engine back-pressure data (report-notes.md). Our \
         t_f is {tl:+.1} to {th:+.1} s and our m_f {ml:+.0} to {mh:+.0} kg from the report's FD \
         column. The causes:\n\n"
    ));
    let b = &m0.open_loop.budget;
    let nbp = r.launch_mass_study.as_ref().and_then(|l| l.no_back_pressure);
    // US-76 sea-level pressure, Pa, and the lift-off weight with standard g₀.
    let loss_sl = 101_325.0 * m0.exit_area_m2;
    let weight = m0.launch_mass_kg * 9.80665;
    s.push_str(&format!(
        "1. **Back pressure of the surrogate engine.** T = T_vac − p A_e with A_e = 2 × 2.714 m² \
         (the XRS-2200's sea-level/vacuum thrust difference, note §3.1) is {:.0} % of the vacuum \
         thrust at lift-off: it lowers the lift-off thrust-to-weight from {:.2} to {:.2}, costs \
         {:.0} m/s directly on the {} mission and more through the slower climb (gravity loss). \
         {} The report's X-33 engine model is not published (its \"Super X-33\" doubles the \
         I_sp; the thrust loss it used is unknown).\n",
        loss_sl / m0.thrust_vac_newton * 100.0,
        m0.thrust_vac_newton / weight,
        (m0.thrust_vac_newton - loss_sl) / weight,
        b.back_pressure_m_s,
        m0.name,
        match nbp {
            Some(n) => format!(
                "Without it (A_e = 0, everything else equal) the same mission gives t_f = {:.2} s \
                 and m_f = {:.0} kg ({:+.0} kg).",
                n.t_f_s,
                n.m_f_kg,
                n.m_f_kg - m0.open_loop.m_f_kg
            ),
            None => "(The solve without back pressure did not converge in this run.)".into(),
        }
    ));
    s.push_str(&format!(
        "2. **Surrogate aerodynamics** (`fixtures/aero/PROVENANCE.md`: C_D0 0.07 subsonic, 0.175 \
         transonic peak, a conservative lift-dependent drag). Axial aerodynamic loss {:.0} m/s, \
         gravity loss {:.0} m/s, ideal Δv {:.0} m/s on the {} mission.\n",
        b.axial_aero_m_s, b.gravity_m_s, b.ideal_m_s, m0.name
    ));
    match &r.launch_mass_study {
        Some(l) => s.push_str(&format!(
            "3. **Launch mass** ({:.0} kg, a first estimate from a rocket-equation fit of Table 1, \
             `fixtures/vehicles/x33-surrogate.ron`). Sensitivity on {} (two cold solves, {:+.0} kg): \
             dt_f/dm₀ = {:.2} s/t, dm_f/dm₀ = {:.3}. Putting t_f on the report's {:.2} s would take \
             a launch mass of {:.0} kg (linear extrapolation) and would give m_f ≈ {:.0} kg — so \
             with this surrogate, no launch mass matches both t_f and m_f of Table 1: the \
             surrogate's losses are larger than the report vehicle's. We therefore keep the \
             fixture's launch mass and do not tune anything to the table.\n",
            m0.launch_mass_kg,
            l.mission,
            l.delta_kg,
            l.dtf_dm0_s_per_kg * 1e3,
            l.dmf_dm0,
            m0.report.fd.t_f_s,
            l.m0_for_report_tf_kg,
            l.m_f_at_report_tf_kg
        )),
        None => s.push_str("3. **Launch mass**: the sensitivity solve failed in this run.\n"),
    }
    let below: Vec<String> = ok
        .iter()
        .filter(|m| m.open_loop.m_f_kg < m.dry_mass_kg)
        .map(|m| format!("{} ({:.0} kg short)", m.name, m.dry_mass_kg - m.open_loop.m_f_kg))
        .collect();
    if !below.is_empty() {
        s.push_str(&format!(
            "4. **The surrogate cannot reach this orbit with its propellant load.** m_f is below the \
             dry mass {:.0} kg on {}. The §6.2 problem, like the report's, prescribes m(t) and has no \
             propellant bound, so the open-loop optimum is still well defined and comparable with the \
             collocation optimum of the same model, but a flight would run dry before insertion. The \
             vehicle fixture's launch mass and propellant load are the lead's to re-fit (the fixture \
             says \"to be re-fitted by the endo V&V\"); see item 3 for why a t_f fit alone does not \
             help.\n",
            m0.dry_mass_kg,
            below.join(", ")
        ));
    } else {
        let reserves: Vec<String> = ok
            .iter()
            .map(|m| format!("{} {:.0} kg", m.name, m.open_loop.m_f_kg - m.dry_mass_kg))
            .collect();
        s.push_str(&format!(
            "4. **Propellant reserve.** The §6.2 problem, like the report's, prescribes m(t) and has \
             no propellant bound; the vehicle's dry mass ({:.0} kg, the low end of the X-33's public \
             dry + residuals, `fixtures/vehicles/x33-surrogate.ron`) only decides whether a flight \
             can finish the burn. Propellant left at the open-loop insertion: {}. (Table 4's Super \
             X-33 empty weight, 37,557 kg, used at first, left every mission 2.9–3.7 t short.)\n",
            m0.dry_mass_kg,
            reserves.join(", ")
        ));
    }
    let mf = |n: &str| ok.iter().find(|m| m.name == n).map(|m| m.open_loop.m_f_kg);
    if let (Some(a), Some(b), Some(c)) =
        (mf("x33-i28.5"), mf("x33-i51.6"), mf("x33-i51.6-raan-104"))
    {
        let same = a > b && b > c;
        s.push_str(&format!(
            "\nMission ordering: m_f(28.5°) = {a:.0} kg, m_f(51.6°) = {b:.0} kg, m_f(Ω = −104°) = \
             {c:.0} kg — {} the report's ordering (28.5° cheapest thanks to the Earth's rotation, \
             the Ω-constrained mission the most expensive).\n",
            if same { "the same as" } else { "NOT" }
        ));
    }
    s.push_str(
        "\nWhat *is* comparable is the relation between the methods: the report's FD, SOCS and DIDO \
         agree within 0.4 % in m_f and 0.6 s in t_f; our FD and our independent collocation \
         optimum of the same model are compared in the Table 1 columns above (target 0.2 %).\n\n\
         Other modelling choices that differ from or are unstated in the report: t_f is counted \
         from lift-off (the report does not say; its table would differ by the 5 s of rise if it \
         counted from the start of guidance); \"100 nodes\" is read as M = 100 intervals; the launch \
         site is LC-39B on the WGS-84 ellipsoid with altitudes over the sphere of its geocentric \
         radius; the thrust limit is met by the mass-only throttle law of eq. (42).\n",
    );
    s
}
