//! The exo branch of [`super::plan`]: the open-loop optimal exo-atmospheric trajectory of a
//! mission ([`PlanReport`]).

use std::path::PathBuf;
use std::time::Instant;

use ascent_exo::{ArcKind, ExoSolution, SolverOptions, Termination, solve};
use ascent_frames::{Dcm, Eci, LaunchSite, Plumbline};
use nalgebra::Vector3;

use super::RunError;
use super::insertion::{Insertion, InsertionErrors, insertion_errors};
use crate::config::MissionConfig;
use crate::feasibility::{InsertionTolerance, ResultFacts, Verdict, check_result, lowest_altitude};
use crate::flight::LaunchFrames;
use crate::setup::{SequencePoint, exo_setup};

/// Sample period of the open-loop trajectory in [`PlanReport::trajectory`], s (arc ends are
/// sampled too).
pub const PLAN_SAMPLE_PERIOD_S: f64 = 1.0;

/// One arc of the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanArc {
    /// Burn or coast.
    pub kind: ArcKind,
    /// Burning stage (`None` for coasts).
    pub stage: Option<usize>,
    /// Start, s since lift-off.
    pub start_time_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Mass at the start (after any jettison), kg.
    pub start_mass_kg: f64,
    /// Mass at the end, kg.
    pub end_mass_kg: f64,
}

/// One sample of the open-loop trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSample {
    /// Time, s since lift-off.
    pub t_s: f64,
    /// Index into [`PlanReport::arcs`].
    pub arc: usize,
    /// ECI position, m.
    pub r_eci_m: Vector3<f64>,
    /// ECI velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Whether the engine burns.
    pub burning: bool,
    /// Attitude: the thrust direction in burns, the primer direction (the attitude the guidance
    /// holds) in coasts, ECI.
    pub u_eci: Vector3<f64>,
    /// Pitch of `u_eci` in the plumbline frame (§3.5 eq. (8)), rad (NaN without frames).
    pub pitch_rad: f64,
    /// Yaw of `u_eci` in the plumbline frame, rad (NaN without frames).
    pub yaw_rad: f64,
}

/// The open-loop plan of a mission.
#[derive(Debug, Clone)]
pub struct PlanReport {
    /// Mission name.
    pub mission_name: String,
    /// Mission file.
    pub mission_file: PathBuf,
    /// The mission Earth (altitudes above R₀, geodetic heights and elements use it).
    pub earth: ascent_frames::Earth,
    /// Target description.
    pub target_mode: &'static str,
    /// Initial time, s since lift-off.
    pub start_time_s: f64,
    /// Arcs in flight order.
    pub arcs: Vec<PlanArc>,
    /// Mass at insertion, kg.
    pub final_mass_kg: f64,
    /// Insertion time, s since lift-off.
    pub insertion_time_s: f64,
    /// Insertion state and orbit of the solver's (linear-gravity) trajectory.
    pub insertion: Insertion,
    /// Insertion errors of that state against the target (≈ 0: the solver's own residual).
    pub insertion_error: InsertionErrors,
    /// Dog-leg termination.
    pub termination: Termination,
    /// Dog-leg iterations, all passes and seeds.
    pub n_iterations: usize,
    /// ω-update passes.
    pub n_passes: usize,
    /// Cold-start seed that converged.
    pub seed: usize,
    /// Final residual 2-norm (non-dimensional).
    pub residual_norm: f64,
    /// κ₀ of §8 Property 1 (must be > 0).
    pub kappa0: f64,
    /// Last-stage propellant left at insertion when the mission enforces the load, kg
    /// (negative: the plan needs more than the stage carries).
    pub propellant_margin_kg: Option<f64>,
    /// The open-loop trajectory, every [`PLAN_SAMPLE_PERIOD_S`] and at arc ends.
    pub trajectory: Vec<PlanSample>,
    /// The solution itself (time 0 = `start_time_s`).
    pub solution: ExoSolution,
    /// Wall-clock time of the solve, s.
    pub wall_time_s: f64,
    /// The physics checks of the solution in the guidance model (final mass, surface, target;
    /// [`crate::feasibility`]).
    pub verdict: Verdict,
}

/// The launch frames of the recorded Euler angles: the mission's site at its inertial
/// longitude at lift-off (Earth rotation angle θ₀ added, §3.1) and the launch azimuth of the
/// target inclination (§3.2 eq. (1)), or due east when the target leaves i free; the body
/// frame in the mission's roll convention (`attitude.body_frame`).
pub(crate) fn launch_frames(mission: &MissionConfig) -> Option<LaunchFrames> {
    let site = &mission.site.site;
    let rot =
        ascent_frames::geodesy::dcm_eci_ecef_from_angle(mission.earth_rotation_angle_rad(0.0));
    let inertial = LaunchSite::from_ecef(&rot.apply(&site.position_ecef_m())).ok()?;
    let azimuth_rad = mission
        .target
        .inclination_rad()
        .and_then(|i| inertial.launch_azimuth_rad(i, mission.launch_branch).ok())
        .unwrap_or(std::f64::consts::FRAC_PI_2);
    Some(LaunchFrames { site: inertial, azimuth_rad, body_frame: mission.attitude.body_frame })
}

/// Pitch and yaw of a direction in the plumbline frame, §3.5 eq. (8) (they depend on 1_b only).
pub(crate) fn pitch_yaw_rad(dcm: Option<&Dcm<Plumbline, Eci>>, u_eci: &Vector3<f64>) -> (f64, f64) {
    let Some(dcm) = dcm else { return (f64::NAN, f64::NAN) };
    let b = dcm.apply(u_eci);
    let pitch = (-b.z).atan2(b.x);
    let yaw = b.y.atan2(b.x.hypot(b.z));
    (pitch, yaw)
}

/// The open-loop optimal trajectory of an exo-atmospheric mission from its initial state.
///
/// # Errors
/// [`RunError::Setup`] for a mission the exo guidance cannot fly, [`RunError::Solve`] when the
/// solver fails.
pub(super) fn plan_exo(mission: &MissionConfig) -> Result<PlanReport, RunError> {
    let setup = exo_setup(mission)?;
    let start = Instant::now();
    let solution = solve(&setup.problem, &*setup.terminal, &SolverOptions::standard())
        .map_err(|source| RunError::Solve { file: mission.file.clone(), source })?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let t0 = setup.start_time_s;
    let point =
        SequencePoint::Burning { stage: 0, remaining_s: setup.vehicle.stages[0].burn_time_s };
    let stages = setup.vehicle.arc_stages_from(point);
    let arcs: Vec<PlanArc> = solution
        .arcs()
        .iter()
        .enumerate()
        .map(|(k, a)| PlanArc {
            kind: a.kind,
            stage: stages.get(k).copied().flatten(),
            start_time_s: t0 + a.start_time_s,
            duration_s: a.duration_s,
            start_mass_kg: a.start_mass_kg,
            end_mass_kg: a.end_mass_kg,
        })
        .collect();
    let insertion =
        Insertion::from_state(solution.final_r_m(), solution.final_v_m_s(), &mission.earth.earth);
    let propellant_margin_kg = setup.vehicle.final_burn_limit_s.map(|limit| {
        let last = setup.vehicle.stages.last().map_or(0.0, |s| s.mass_flow_kg_s);
        (limit - solution.final_burn_duration_s()) * last
    });
    let frames = launch_frames(mission);
    let dcm = frames.map(|f| f.dcm_p_eci());
    let trajectory = sample_plan(&solution, t0, dcm.as_ref());
    let stats = *solution.stats();
    let insertion_error = insertion_errors(&mission.target, &insertion, &mission.earth.earth);
    let stage_index = arcs
        .iter()
        .rev()
        .find_map(|a| a.stage)
        .unwrap_or_else(|| mission.model.stages().len().saturating_sub(1));
    let verdict = check_result(
        mission,
        &ResultFacts {
            stage_index,
            final_mass_kg: solution.final_mass_kg(),
            lowest_altitude: lowest_altitude(
                trajectory.iter().map(|p| (p.t_s, p.r_eci_m)),
                &mission.earth.earth,
            ),
            insertion_error: Some(&insertion_error),
        },
        &InsertionTolerance::standard(),
    );
    Ok(PlanReport {
        mission_name: mission.name.clone(),
        mission_file: mission.file.clone(),
        earth: mission.earth.earth,
        target_mode: mission.target.mode_name(),
        start_time_s: t0,
        final_mass_kg: solution.final_mass_kg(),
        insertion_time_s: t0 + solution.final_time_s(),
        insertion_error,
        insertion,
        arcs,
        termination: stats.termination,
        n_iterations: stats.n_iterations,
        n_passes: stats.n_passes,
        seed: stats.seed,
        residual_norm: stats.residual_norm,
        kappa0: solution.kappa0(),
        propellant_margin_kg,
        trajectory,
        solution,
        wall_time_s,
        verdict,
    })
}

/// Samples the solution every [`PLAN_SAMPLE_PERIOD_S`] and at every arc end.
fn sample_plan(sol: &ExoSolution, t0: f64, dcm: Option<&Dcm<Plumbline, Eci>>) -> Vec<PlanSample> {
    let t_end = sol.final_time_s();
    let mut times: Vec<f64> = Vec::new();
    let n = (t_end / PLAN_SAMPLE_PERIOD_S).floor() as usize;
    times.extend((0..=n).map(|k| k as f64 * PLAN_SAMPLE_PERIOD_S));
    times.extend(sol.arcs().iter().map(|a| a.start_time_s + a.duration_s));
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    times
        .into_iter()
        .map(|t| {
            let p = sol.state_at(t);
            let burning = p.thrust_direction.is_some();
            let u = p.thrust_direction.unwrap_or_else(|| {
                let n = p.primer_nd.norm();
                if n > 0.0 { p.primer_nd / n } else { p.v_m_s.normalize() }
            });
            let (pitch_rad, yaw_rad) = pitch_yaw_rad(dcm, &u);
            PlanSample {
                t_s: t0 + p.time_s,
                arc: p.arc,
                r_eci_m: p.r_m,
                v_eci_m_s: p.v_m_s,
                mass_kg: p.mass_kg,
                burning,
                u_eci: u,
                pitch_rad,
                yaw_rad,
            }
        })
        .collect()
}
