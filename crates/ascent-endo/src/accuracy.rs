//! Planning accuracy without a fine mesh: Richardson extrapolation of the FD final mass and
//! final time from three nested meshes.
//!
//! The midpoint scheme of §5.1 (eqs. 4–8) is second order: on M intervals the final mass is
//! m_M = m* + C M⁻² + O(M⁻³), as measured against an independent collocation (x33-i51.6:
//! 50 / 100 / 200 / 400 / 800 intervals → 34,197.68 / 34,187.73 / 34,185.05 / 34,184.56 /
//! 34,184.44 kg, `docs/benchmarks.md`). Eliminating C from two meshes M and 2M gives
//! (Richardson, order p = 2, ratio 2)
//!
//! m* ≈ R(M, 2M) = m_2M + (m_2M − m_M)/3,
//!
//! and the same for t_f. [`solve_extrapolated`] solves on M, 2M and 4M intervals (the
//! finer two warm from the coarser, [`crate::final_time::refine_mesh`]: a few bordered Newton
//! steps each), returns R(2M, 4M) and, as its error estimate, the larger of
//! - |m_4M − m_2M|/3, the usual estimate of the error of m_4M itself, which bounds that of the
//!   extrapolation whenever the extrapolation improves on the finest mesh, and
//! - |R(2M, 4M) − R(M, 2M)|, the change of the extrapolation when the meshes are halved.
//!
//! The second alone can vanish by accident (x33-i51.6-raan-104 from 100 / 200 / 400: 0.004 kg
//! while R(2M, 4M) is 0.06 kg from the 800 / 1600 extrapolation), hence the first. On the three
//! X-33 missions the estimate is 0.15–0.25 kg from M = 100 and bounds the measured error
//! (0.01–0.06 kg) in every case (`docs/benchmarks.md`, "Cold solve at scale").
//!
//! The nodes are those of the finest solve; the extrapolation concerns the two scalars only.
//! The knots of the aero tables (C¹ PCHIP) make the error expansion irregular at the
//! 0.1-kg level on coarse meshes, which the estimate shows.

use crate::continuation::InitialState;
use crate::dynamics::EndoModel;
use crate::error::EndoError;
use crate::final_time::{FinalTimeOptions, refine_mesh};
use crate::solution::Solution;
use ascent_modes::TerminalConditions;

/// The Richardson value of a second-order quantity from meshes M (`coarse`) and 2M (`fine`):
/// fine + (fine − coarse)/3 (module doc).
pub fn richardson(coarse: f64, fine: f64) -> f64 {
    fine + (fine - coarse) / 3.0
}

/// A mesh-extrapolated final mass and time (module doc).
#[derive(Debug, Clone)]
pub struct Extrapolated {
    /// R(2M, 4M) of the final mass, kg.
    pub final_mass_kg: f64,
    /// Its error estimate max(|m_4M − m_2M|/3, |R(2M, 4M) − R(M, 2M)|), kg (module doc).
    pub final_mass_error_kg: f64,
    /// R(2M, 4M) of t_f, s.
    pub final_time_s: f64,
    /// Its error estimate, s.
    pub final_time_error_s: f64,
    /// The interval counts M, 2M, 4M.
    pub n_intervals: [usize; 3],
    /// The final masses on them, kg.
    pub final_masses_kg: [f64; 3],
    /// The final times on them, s.
    pub final_times_s: [f64; 3],
}

/// From `base` (a converged solution of the problem on M intervals), the solutions on 2M and
/// 4M intervals of `opts`' grading and the Richardson extrapolation of m_f and t_f (module
/// doc). Returns the 4M solution (its counters include `base`'s and both refinements') and
/// the extrapolation. `opts.n_intervals` is ignored.
///
/// # Errors
/// The refinements' errors.
pub fn solve_extrapolated<TC: TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    target_energy_nd: f64,
    base: &Solution,
    opts: &FinalTimeOptions,
) -> Result<(Solution, Extrapolated), EndoError> {
    let m = base.mesh.n_intervals();
    let on = |n: usize| FinalTimeOptions { n_intervals: n, ..*opts };
    let mid = refine_mesh(model, initial, terminal, target_energy_nd, base, &on(2 * m))?;
    let fine = refine_mesh(model, initial, terminal, target_energy_nd, &mid, &on(4 * m))?;
    let masses = [base.final_mass_kg(), mid.final_mass_kg(), fine.final_mass_kg()];
    let times = [base.final_time_s(), mid.final_time_s(), fine.final_time_s()];
    let (m1, m2) = (richardson(masses[0], masses[1]), richardson(masses[1], masses[2]));
    let (t1, t2) = (richardson(times[0], times[1]), richardson(times[1], times[2]));
    let x = Extrapolated {
        final_mass_kg: m2,
        final_mass_error_kg: ((masses[2] - masses[1]).abs() / 3.0).max((m2 - m1).abs()),
        final_time_s: t2,
        final_time_error_s: ((times[2] - times[1]).abs() / 3.0).max((t2 - t1).abs()),
        n_intervals: [m, 2 * m, 4 * m],
        final_masses_kg: masses,
        final_times_s: times,
    };
    Ok((fine, x))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::example::target_energy_nd as j_star;
    use crate::example::{X33Mission, x33_cold_solution, x33_problem};

    /// A sequenced cold start (30 → 60 intervals) reaches the plain 60-interval extremal, with
    /// a few bordered iterations on top of the coarse solve; the extrapolation from 30 / 60 /
    /// 120 lies beyond the finest mesh, by about a third of the last mesh change.
    #[test]
    fn sequenced_cold_start_and_extrapolation_on_the_x33_case() {
        let (model, tc, init) = x33_problem(X33Mission::I51_6).unwrap();
        let opts = |m: usize, coarse: Option<usize>| {
            let mut o = FinalTimeOptions::auto(m);
            o.cold_coarse_intervals = coarse;
            o
        };
        let coarse = x33_cold_solution(&model, &init, tc.as_ref(), &opts(30, None)).unwrap();
        let plain = x33_cold_solution(&model, &init, tc.as_ref(), &opts(60, None)).unwrap();
        let seq = x33_cold_solution(&model, &init, tc.as_ref(), &opts(60, Some(30))).unwrap();
        assert!((seq.final_mass_kg() - plain.final_mass_kg()).abs() < 1e-3);
        assert!((seq.final_time_s() - plain.final_time_s()).abs() < 1e-4);
        let extra = seq.counters.newton_iterations - coarse.counters.newton_iterations;
        assert!(extra <= 10, "{:?} vs {:?}", seq.counters, coarse.counters);
        assert_eq!(seq.counters.epsilon_steps, coarse.counters.epsilon_steps);
        let (fine, x) =
            solve_extrapolated(&model, &init, tc.as_ref(), j_star(), &coarse, &opts(0, None))
                .unwrap();
        assert_eq!(x.n_intervals, [30, 60, 120]);
        assert_eq!(fine.nodes.len(), 121);
        let [m1, m2, m4] = x.final_masses_kg;
        assert!((m2 - plain.final_mass_kg()).abs() < 1e-3);
        // The masses fall towards m* (second order), the extrapolation continues the fall.
        assert!(m1 > m2 && m2 > m4 && x.final_mass_kg < m4, "{x:?}");
        assert!((m4 - x.final_mass_kg - (m2 - m4) / 3.0).abs() < 1e-9);
        assert!(x.final_mass_error_kg >= (m2 - m4) / 3.0 && x.final_time_error_s >= 0.0);
    }

    /// R eliminates an exact M⁻² term.
    #[test]
    fn richardson_removes_the_second_order_term() {
        let f = |m: f64| 7.0 + 3.0 / (m * m);
        assert!((richardson(f(50.0), f(100.0)) - 7.0).abs() < 1e-14);
    }
}
