//! The "where and why we differ from the report" section of `docs/vv/exo.md`, with its numbers
//! taken from the record.

use super::record::ExoVvRecord;

fn fam_stat(
    r: &ExoVvRecord,
    modes: &[u32],
    f: fn(&super::record::DiffRecord) -> Option<f64>,
) -> (f64, f64, usize) {
    let xs: Vec<f64> =
        r.cases.iter().filter(|c| modes.contains(&c.mode)).filter_map(|c| f(&c.diffs)).collect();
    let n = xs.len();
    if n == 0 {
        return (f64::NAN, f64::NAN, 0);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    let rms = (xs.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
    (mean, rms, n)
}

/// The section text.
pub fn text(r: &ExoVvRecord) -> String {
    let (m1, r1, n1) = fam_stat(r, &[31, 43], |d| d.burn_ol_minus_otis_s);
    let (m2, r2, n2) = fam_stat(r, &[41, 51], |d| d.burn_ol_minus_otis_s);
    let (ma, ra, na) = fam_stat(r, &[31, 43, 41, 51, 46], |d| d.burn_ol_minus_ams_s);
    let coast: Vec<f64> = r
        .cases
        .iter()
        .filter(|c| c.open_loop.converged)
        .map(|c| (c.open_loop.coast_s - c.report.ams.coast_s).abs())
        .collect();
    let coast_max = coast.iter().fold(0.0_f64, |a, x| a.max(*x));
    let range = |xs: Vec<f64>| {
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi, xs.len())
    };
    let cl =
        |c: &super::record::CaseRecord| c.closed_loop.as_ref().filter(|x| x.completed).cloned();
    let (g_lo, g_hi, g_n) = range(
        r.cases
            .iter()
            .filter_map(|c| {
                Some(cl(c)?.burn_s - c.open_loop.burn_s).filter(|_| c.open_loop.converged)
            })
            .collect(),
    );
    let (k_lo, k_hi, k_n) =
        range(r.cases.iter().filter_map(|c| c.diffs.mass_cl_minus_colloc_kg).collect());
    let (a_lo, a_hi, _) = range(
        r.cases.iter().map(|c| c.report.ams.burn_s - c.report.ams_closed_loop.burn_s).collect(),
    );
    let report_above: Vec<f64> = r
        .cases
        .iter()
        .filter_map(|c| Some(c.report.ams_closed_loop.final_mass_kg - c.collocation?.final_mass_kg))
        .collect();
    let n_above = report_above.iter().filter(|x| **x > 0.0).count();
    let (_, ra_hi, ra_n) = range(report_above);
    let above_otis: Vec<f64> = r
        .cases
        .iter()
        .map(|c| c.report.ams_closed_loop.final_mass_kg - c.report.otis.final_mass_kg)
        .collect();
    let n_above_otis = above_otis.iter().filter(|x| **x > 0.0).count();
    let (_, ro_hi, ro_n) = range(above_otis);
    let closed = if g_n == 0 {
        "The closed loop was not flown in this run.".to_string()
    } else {
        format!(
            "Our closed-loop second burn − our open-loop one: {g_lo:+.3} to {g_hi:+.3} s over {g_n} \
             cases (longest for the 1000 km targets, where the linear-gravity model errs most); \
             closed-loop final mass − collocation optimum: {k_lo:+.2} to {k_hi:+.2} kg over {k_n} \
             cases{}.",
            if k_hi <= 0.0 {
                ", i.e. the closed loop flies the true optimum closely and never beats it"
            } else {
                ""
            }
        )
    };
    let report_cl = if ra_n == 0 {
        String::new()
    } else {
        format!(
            " In the report, AMS open-loop − AMS closed-loop second burn is {a_lo:+.2} to {a_hi:+.2} s \
             (the closed loop mostly *shorter*), and its closed-loop masses exceed its own OTIS \
             optimum in {n_above_otis} of {ro_n} cases (by up to {ro_hi:.1} kg) and the collocation optimum \
             for our surrogate state in {n_above} of {ra_n} (by up to {ra_hi:.1} kg), which a closed \
             loop of the same problem cannot do: its closed-loop simulation must use other vehicle \
             numbers (ṁ, g₀ or thrust) than its open-loop solutions. We do not chase that column; burns are compared with it for \
             completeness."
        )
    };
    format!(
        "## Where and why we differ from the report\n\n\
         - **Second burn.** Ours − OTIS: {m1:+.3} s mean, {r1:.3} s RMS over {n1} Mode 31/43 cases; \
         {m2:+.3} s mean, {r2:.3} s RMS over {n2} Mode 41/51 cases. Ours − AMS over all {na} cases: \
         {ma:+.3} s mean, {ra:.3} s RMS. The initial state is a surrogate fitted to the OTIS burns of \
         six Mode 31/43 cases (exo-test-state.md; the report does not publish it), so agreement \
         with OTIS in Modes 31/43 is by construction of the state, and the remaining scatter is the \
         size of OTIS's own scatter against AMS. The three state families are rotations of one \
         another in their target planes, so for plane-free modes cases 7/2, 8/5, 15/10 and 16/13 \
         are the same problem for us, while the report's AMS differs between them by up to 3.6 s.\n\
         - **Modes 41/51: OTIS (and AMS) sub-optimal.** We are shorter than OTIS there, as the \
         independent collocation optimum is (exo-test-state.md: about 3 s, up to 10 s in case 25). \
         The report's own columns violate t(41) ≤ t(51) (see the orderings table: OTIS case 25 > 33, \
         24 > 32, AMS likewise), which no optimal solver can: they are not optima.\n\
         - **Flat optimum in the coast.** The final mass is nearly insensitive to the coast (§11.2–11.3, \
         Fig. 27), so coasts and true anomalies differ from the report by up to {coast_max:.0} s \
         without a matching cost difference; the report itself shows OTIS and AMS coasts 100 s \
         apart for the same case. These are not errors.\n\
         - **Linear gravity per arc.** Our burns use g = −ω²r with ω from the arc's mean radius \
         (§7.3); the open-loop insertion is exact in that model but misses the true inverse-square \
         orbit by 1–3.5 km in radius (ascent-exo test \
         `regress_open_loop_steering_under_inverse_square_gravity`). The closed loop re-solves at \
         1 Hz and removes this. {closed}{report_cl}\n\
         - **Mass-flow convention.** Our ṁ₂ = 9.044265 kg/s (g₀ = 9.80665) equals OTIS's; the \
         report's AMS masses follow ṁ₂ ≈ 9.0502 kg/s, hence masses are compared with OTIS only.\n"
    )
}
