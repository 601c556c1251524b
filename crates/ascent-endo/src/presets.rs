//! # Named presets: the tuned settings that make the endo solver fly in a closed loop
//!
//! What a 1 Hz closed loop of the endo guidance (report §6.3) needs beyond the solver's own
//! defaults, measured on the X-33 surrogate of §6.2 (calm and through the wind library) and
//! used by `ascent-sim`'s endo phase; a library user flying this solver gets the same settings:
//! - the Newton and energy tolerances of every closed-loop solve ([`NEWTON_TOLERANCE_ND`],
//!   [`NEWTON_ACCEPTABLE_ND`], [`ENERGY_TOLERANCE_ND`]) with the forward-AD Jacobian, together
//!   in [`closed_loop_final_time_options`];
//! - the graded closed-loop mesh ([`CLOSED_LOOP_MESH_GRADING`]) and the warm retries on meshes
//!   with one more interval each ([`CLOSED_LOOP_MESH_RETRIES`]);
//! - the retry list of cold-start final times ([`COLD_FINAL_TIME_OFFSETS_S`]);
//! - the terminal hold and window of the cycle policy ([`CLOSED_LOOP_TERMINAL_HOLD_S`],
//!   [`CLOSED_LOOP_TERMINAL_WINDOW_S`]).

use crate::final_time::FinalTimeOptions;
use crate::transcription::MeshGrading;

/// Newton tolerance on ‖E‖₂ (nd) of the closed-loop endo solves. The crate's default 1e-9,
/// with its energy tolerance 1e-9, stalls the §6.1 secant at |J − J*| ≈ 2–3e-9 (J carries
/// noise of the order of the defects; measured in the calm X-33 closed loop: 20 secant steps,
/// then a failure, in 8 of 330 cycles).
pub const NEWTON_TOLERANCE_ND: f64 = 1e-10;

/// Stalled Newton runs at or below this ‖E‖₂ count as converged (nd; ≈ 0.6 m in position,
/// 0.8 mm/s in velocity). With a wind profile the AD Jacobian is inexact (the profile is
/// C¹ with second-derivative jumps at its 100 m grid, and the wind's second derivatives are
/// not modelled), Newton converges linearly and stalls at ‖E‖₂ ≈ 1e-11–8e-8 (measured).
pub const NEWTON_ACCEPTABLE_ND: f64 = 1e-7;

/// Energy tolerance |J − J*| of the final-time secant (nd; ≈ 0.8 mm/s of final speed, since
/// δJ = −V δV), above the J noise of [`NEWTON_ACCEPTABLE_ND`].
pub const ENERGY_TOLERANCE_ND: f64 = 1e-7;

/// Offsets of the cold-start t_f guesses from the burnout time of the remaining propellant,
/// s, tried in order until one converges (after the caller's hint, if any): the §6.1 secant
/// from a cold start is sensitive to its first t_f (measured on x33-i28.5, burnout ≈ 365 s,
/// optimum 342.8 s: the list [0, +10, −10, +20] gave 6 failed cycles, this one none). Burnout
/// is an upper bound of t_f when the mission enforces the propellant load, so the search goes
/// down from it first; the positive offsets serve missions that do not.
pub const COLD_FINAL_TIME_OFFSETS_S: [f64; 8] =
    [0.0, -10.0, -20.0, -30.0, -45.0, -60.0, 10.0, 20.0];

/// Node density of the closed-loop solves: twice as many nodes per second before 150 s of
/// mission time as after (with 30 nodes and a ≈ 340 s ascent: ≈ 8 s steps in the atmosphere,
/// ≈ 16 s in near vacuum, instead of ≈ 11 s). Why: on the uniform 30-node mesh the costate
/// rate p_r' peaks inside one interval of the atmospheric ascent (−928 against −481 / −522 at
/// the neighbouring midpoints, nd) and the one-second shift of each warm re-mesh moves that
/// peak between intervals; one wind flight (x33-i51.6-raan-104, pair 7) lost its guidance that
/// way, and flew with 0 failed cycles at 40 or 60 uniform intervals. 150 s covers the
/// atmospheric part of the X-33 ascent (q below ≈ 1 kPa after it) and ratio 2 gives there
/// about the step of 40 uniform nodes, at the cost of 30. One setting, chosen on those grounds
/// and not swept (the measured effect on all flights is in `docs/vv/endo.md`). An open-loop
/// plan (Table 1) stays on the report's uniform mesh.
pub const CLOSED_LOOP_MESH_GRADING: MeshGrading =
    MeshGrading { dense_until_s: 150.0, density_ratio: 2.0 };

/// Warm retries on a mesh with one more interval each before a cold start in the same cycle.
pub const CLOSED_LOOP_MESH_RETRIES: usize = 2;

/// Terminal hold of the closed loop: no re-solve with less than this to go, s (as t_go → 0 the
/// fixed-t_f problems degenerate; the hold costs ≈ 0.011 m/s of ΔV on the X-33 flights).
pub const CLOSED_LOOP_TERMINAL_HOLD_S: f64 = 10.0;

/// Terminal window of the closed loop: a failed solve with less than this to go starts the
/// terminal phase early, s.
pub const CLOSED_LOOP_TERMINAL_WINDOW_S: f64 = 30.0;

/// The final-time search options of every closed-loop solve on `n_intervals` intervals:
/// [`FinalTimeOptions::auto`] with [`NEWTON_TOLERANCE_ND`], [`NEWTON_ACCEPTABLE_ND`] and
/// [`ENERGY_TOLERANCE_ND`], the forward-AD Jacobian (calm or in a wind: the AD carries the
/// wind's second derivatives, `dynamics`' environment).
pub fn closed_loop_final_time_options(n_intervals: usize) -> FinalTimeOptions {
    let mut o = FinalTimeOptions::auto(n_intervals);
    o.continuation.newton.tolerance = NEWTON_TOLERANCE_ND;
    o.continuation.newton.acceptable_tolerance = NEWTON_ACCEPTABLE_ND;
    o.energy_tolerance_nd = ENERGY_TOLERANCE_ND;
    o
}
