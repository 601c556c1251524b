//! The endo branch of [`super::plan`]: the open-loop optimal ascent of an endo-atmospheric mission (report §6.2,
//! Table 1): the simulator flies the vertical rise from the pad (the vehicle's own physics,
//! [`crate::guidance::VerticalRise`]), then one cold `ascent-endo` solve (§5.4 guess, density
//! continuation, §6.1 secant on t_f) at the mission's `plan_nodes` (or
//! [`EndoPlanOptions::nodes`]) from that state; on more than 100 intervals the cold start is
//! mesh-sequenced (`ascent_endo::final_time`, "Mesh sequencing"). With
//! [`EndoPlanOptions::accurate`] the plan is refined onto 2M and 4M intervals and m_f, t_f are
//! Richardson-extrapolated with an error estimate ([`ascent_endo::accuracy`]). The report
//! ([`EndoPlanReport`]) has t_f, m_f, the solution's insertion state and its errors (≈ the
//! solver's tolerance), the peak q, |qα| and thrust acceleration at the nodes, the solver
//! counters, and the nodes as a table with the Figs. 7–13 columns.

use std::path::PathBuf;
use std::time::Instant;

use ascent_endo::{AlphaStatus, Extrapolated, Solution, SolveCounters};

use super::RunError;
use super::fly::{FlyOptions, PathLimits, sim_options};
use super::fly_endo::resolve_wind;
use super::insertion::{Insertion, InsertionErrors, insertion_errors};
use super::output::GEODETIC_ALT_M;
use crate::config::MissionConfig;
use crate::flight::{SimTime, simulate};
use crate::guidance::VerticalRise;
use crate::output::{ArcKind, ArcSummary, Column, Command, OutputError, RunSummary, Table, names};
use crate::setup::{MeshSpec, endo_setup};

/// The open-loop endo plan of a mission.
#[derive(Debug, Clone)]
pub struct EndoPlanReport {
    /// Mission name.
    pub mission_name: String,
    /// Mission file.
    pub mission_file: PathBuf,
    /// Target description.
    pub target_mode: &'static str,
    /// Start of the optimal ascent (end of the vertical rise), s since lift-off.
    pub start_time_s: f64,
    /// Mass at that instant, kg.
    pub start_mass_kg: f64,
    /// Insertion time t_f, s since lift-off.
    pub insertion_time_s: f64,
    /// Mass at insertion, kg.
    pub final_mass_kg: f64,
    /// Insertion state of the solution.
    pub insertion: Insertion,
    /// Its errors against the target.
    pub insertion_error: InsertionErrors,
    /// Mesh intervals.
    pub n_intervals: usize,
    /// Solver counters (continuation steps, Newton and secant iterations).
    pub counters: SolveCounters,
    /// Final defect norm (nd).
    pub residual_norm: f64,
    /// Largest q at the nodes, Pa.
    pub max_q_pa: f64,
    /// Largest |qα| at the nodes, Pa·rad.
    pub max_q_alpha_pa_rad: f64,
    /// Largest thrust acceleration at the nodes, m/s².
    pub max_thrust_accel_m_s2: f64,
    /// Nodes on the |qα| limit.
    pub n_q_alpha_limited: usize,
    /// The limits the plan was solved with (`q_max_pa` is not part of the TPBVP, §4.7).
    pub limits: PathLimits,
    /// Wind pair told to the planner (`None`: calm).
    pub wind_pair: Option<usize>,
    /// The solution (plumbline frame).
    pub solution: Solution,
    /// ECI ← plumbline rotation for the table.
    dcm_eci_p: ascent_frames::Dcm<ascent_frames::Eci, ascent_frames::Plumbline>,
    /// Launch frames (Euler angles).
    frames: crate::flight::LaunchFrames,
    /// Wall-clock time of the solve, s.
    pub wall_time_s: f64,
    /// The physics checks of the solution in the guidance model ([`crate::feasibility`]).
    pub verdict: crate::feasibility::Verdict,
    /// The mesh-extrapolated m_f and t_f ([`EndoPlanOptions::accurate`]); the solution, t_f
    /// and m_f above are then those of the finest mesh.
    pub extrapolated: Option<Extrapolated>,
}

/// The mesh of an endo plan.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EndoPlanOptions {
    /// Mesh intervals M (`None`: the mission's `plan_nodes`); 5 to [`MAX_PLAN_NODES`].
    pub nodes: Option<usize>,
    /// Solve also on 2M and 4M intervals and Richardson-extrapolate m_f and t_f
    /// ([`ascent_endo::accuracy`]).
    pub accurate: bool,
}

/// The largest [`EndoPlanOptions::nodes`] (4M with [`EndoPlanOptions::accurate`]).
pub const MAX_PLAN_NODES: usize = 4000;

/// The final mass as printed: `34184.40 kg`, or `m_f = 34184.40 ± 0.25 kg, t_f = … (Richardson …)` when
/// extrapolated.
pub fn final_mass_text(r: &EndoPlanReport) -> String {
    match &r.extrapolated {
        None => format!("{:.2} kg", r.final_mass_kg),
        Some(x) => format!(
            "m_f = {:.2} ± {:.2} kg, t_f = {:.3} ± {:.3} s (Richardson from {} / {} / {} intervals: {:.2} / {:.2} / {:.2} kg)",
            x.final_mass_kg,
            x.final_mass_error_kg,
            x.final_time_s,
            x.final_time_error_s,
            x.n_intervals[0],
            x.n_intervals[1],
            x.n_intervals[2],
            x.final_masses_kg[0],
            x.final_masses_kg[1],
            x.final_masses_kg[2],
        ),
    }
}

/// [`plan_endo`] on the mesh of `plan` (nodes, Richardson extrapolation).
///
/// # Errors
/// As [`plan_endo`]; [`RunError::InvalidOption`] for nodes outside 5 to [`MAX_PLAN_NODES`].
pub fn plan_endo_with(
    mission: &MissionConfig,
    options: &FlyOptions,
    plan: &EndoPlanOptions,
) -> Result<EndoPlanReport, RunError> {
    options.validate()?;
    let wind = resolve_wind(mission, options)?;
    let wind_pair = wind.as_ref().map(|w| w.index);
    let setup = endo_setup(mission, wind)?;
    let file = mission.file.clone();
    let environment = super::fly_endo::endo_environment(&setup, mission, options)?;
    let (mut sim, _) = sim_options(mission, options, SimTime::ZERO)?;
    sim.hold_down = true;
    let rise = SimTime::from_seconds(setup.vertical_rise_s).unwrap_or(SimTime::ZERO);
    sim.time_limit = rise.max(SimTime::from_ticks(1));
    let spec = super::fly_endo::endo_flight_spec(&mission.model, &environment, &setup, sim);
    let mut vertical = VerticalRise { law: setup.throttle_law };
    let rise_result = simulate(&spec, &mut vertical)
        .map_err(|source| RunError::Flight { file: file.clone(), source })?;
    let fs = rise_result.final_state;
    let propellant_kg = mission
        .model
        .stages()
        .first()
        .map_or(0.0, |s| s.propellant_mass_kg() - (setup.mass_kg - fs.mass_kg));
    let n = plan.nodes.unwrap_or(setup.plan_nodes);
    let largest = if plan.accurate { 4 * n } else { n };
    if n < 5 || largest > MAX_PLAN_NODES {
        return Err(RunError::InvalidOption {
            quantity: if plan.accurate {
                "plan nodes (× 4 with --accurate)"
            } else {
                "plan nodes"
            },
            value: largest as f64,
            allowed: "5 to 4000",
        });
    }
    let start = Instant::now();
    let solution = setup
        .solve_cold(
            fs.t_s,
            &fs.r_eci_m,
            &fs.v_eci_m_s,
            fs.mass_kg,
            propellant_kg,
            MeshSpec::uniform(n),
            None,
        )
        .map_err(|source| RunError::EndoSolve { file: file.clone(), source })?;
    let (solution, extrapolated) = if plan.accurate {
        let model = setup
            .model(fs.t_s, fs.mass_kg)
            .map_err(|source| RunError::EndoSolve { file: file.clone(), source })?;
        let init = setup.initial_state(fs.t_s, &fs.r_eci_m, &fs.v_eci_m_s);
        let (fine, x) = ascent_endo::solve_extrapolated(
            &model,
            &init,
            &*setup.terminal,
            setup.target_energy_nd,
            &solution,
            &setup.final_time_options(n),
        )
        .map_err(|source| RunError::EndoSolve { file: file.clone(), source })?;
        (fine, Some(x))
    } else {
        (solution, None)
    };
    let n = solution.nodes.len().saturating_sub(1);
    let wall_time_s = start.elapsed().as_secs_f64();
    let dcm_eci_p = setup.dcm_p_eci.transpose();
    let last = solution.nodes.last().copied().unwrap_or(solution.nodes[0]);
    let insertion = Insertion::from_state(
        dcm_eci_p.apply(&last.position_m),
        dcm_eci_p.apply(&last.velocity_m_s),
        &mission.earth.earth,
    );
    let fold = |f: &dyn Fn(&ascent_endo::NodeSolution) -> f64| {
        solution.nodes.iter().map(f).fold(0.0, f64::max)
    };
    Ok(EndoPlanReport {
        mission_name: mission.name.clone(),
        mission_file: mission.file.clone(),
        target_mode: mission.target.mode_name(),
        start_time_s: fs.t_s,
        start_mass_kg: fs.mass_kg,
        insertion_time_s: solution.final_time_s(),
        final_mass_kg: solution.final_mass_kg(),
        insertion_error: insertion_errors(&mission.target, &insertion, &mission.earth.earth),
        insertion,
        n_intervals: n,
        counters: solution.counters,
        residual_norm: solution.newton.residual_norm,
        max_q_pa: fold(&|x| x.q_pa),
        max_q_alpha_pa_rad: fold(&|x| x.q_alpha_pa_rad.abs()),
        max_thrust_accel_m_s2: fold(&|x| x.thrust_accel_m_s2),
        n_q_alpha_limited: solution
            .nodes
            .iter()
            .filter(|x| x.alpha_status == AlphaStatus::QAlphaLimited)
            .count(),
        limits: PathLimits {
            q_alpha_max_pa_rad: setup.q_alpha_limit_pa_rad,
            q_max_pa: setup.throttle_law.q_feedback.map(|q| q.q_max_pa),
            accel_max_m_s2: setup.throttle_law.accel_limit_m_s2,
        },
        wind_pair,
        solution,
        dcm_eci_p,
        frames: setup.frames,
        wall_time_s,
        verdict: crate::feasibility::Verdict::unchecked(),
        extrapolated,
    }
    .with_verdict(mission))
}

impl EndoPlanReport {
    /// Computes [`Self::verdict`] from the solution's nodes (the last stage burns at
    /// insertion).
    fn with_verdict(mut self, mission: &MissionConfig) -> Self {
        use crate::feasibility::{InsertionTolerance, ResultFacts, check_result};
        let lowest = self
            .table()
            .ok()
            .and_then(|t| super::lowest_altitude_of_table(&t, &mission.earth.earth));
        self.verdict = check_result(
            mission,
            &ResultFacts {
                stage_index: mission.model.stages().len().saturating_sub(1),
                final_mass_kg: self.final_mass_kg,
                lowest_altitude: lowest,
                insertion_error: Some(&self.insertion_error),
            },
            &InsertionTolerance::standard(),
        );
        self
    }

    /// The `--json` summary (`command: "plan"`; peaks at the nodes).
    pub fn summary(&self) -> RunSummary {
        let arcs = vec![ArcSummary {
            kind: ArcKind::Burn,
            duration_s: self.insertion_time_s,
            stage: Some(0),
        }];
        let mut s = RunSummary::new(
            Command::Plan,
            true,
            self.final_mass_kg,
            arcs,
            self.insertion.summary(),
            self.counters.newton_iterations,
        );
        s.termination = Some("converged".into());
        s.residual_norm = Some(self.residual_norm);
        s.flight_time_s = Some(self.insertion_time_s);
        s.insertion_error = Some(self.insertion_error.summary());
        s.peak_q_pa = Some(self.max_q_pa);
        s.peak_q_alpha_pa_rad = Some(self.max_q_alpha_pa_rad);
        s.peak_axial_accel_g = Some(self.max_thrust_accel_m_s2 / 9.80665);
        s.wind_pair = self.wind_pair;
        s
    }

    /// The solution's nodes as a table with the columns of the atmospheric figures (`alpha_deg`,
    /// `q_pa`, `q_alpha_pa_rad`, `throttle`, `axial_accel_m_s2` = the thrust acceleration at the
    /// nodes, Euler angles of 1_b in the plumbline frame with zero roll, NED yaw and pitch of
    /// 1_b).
    ///
    /// # Errors
    /// [`OutputError`] for inconsistent columns (not expected).
    pub fn table(&self) -> Result<Table, OutputError> {
        let nodes = &self.solution.nodes;
        let d = &self.dcm_eci_p;
        let r: Vec<_> = nodes.iter().map(|n| d.apply(&n.position_m)).collect();
        let v: Vec<_> = nodes.iter().map(|n| d.apply(&n.velocity_m_s)).collect();
        let u: Vec<_> = nodes.iter().map(|n| d.apply(&n.one_b)).collect();
        let p_eci = self.frames.dcm_p_eci();
        let pitch_yaw: Vec<(f64, f64)> =
            u.iter().map(|x| super::plan::pitch_yaw_rad(Some(&p_eci), x)).collect();
        let ned_eci = self.frames.dcm_ned_eci();
        let ned: Vec<(f64, f64)> = u
            .iter()
            .map(|x| ascent_frames::YawPitchRoll::yaw_pitch_of_axis_rad(&ned_eci.apply(x)))
            .collect();
        let earth = *self.frames.site.earth();
        let r0 = earth.equatorial_radius_m;
        let col = |name: &str, unit: &str, vals: Vec<f64>| Column::new(name, unit, vals);
        // The ellipsoid is symmetric about ECI Z: the ECI position gives the geodetic height.
        let geo: Vec<f64> =
            r.iter().map(|x| earth.geodetic_altitude_m(x).unwrap_or(f64::NAN)).collect();
        Table::new(vec![
            col(names::T_S, "s", nodes.iter().map(|n| n.time_s).collect()),
            col(names::R_ECI_X_M, "m", r.iter().map(|x| x.x).collect()),
            col(names::R_ECI_Y_M, "m", r.iter().map(|x| x.y).collect()),
            col(names::R_ECI_Z_M, "m", r.iter().map(|x| x.z).collect()),
            col(names::V_ECI_X_M_S, "m/s", v.iter().map(|x| x.x).collect()),
            col(names::V_ECI_Y_M_S, "m/s", v.iter().map(|x| x.y).collect()),
            col(names::V_ECI_Z_M_S, "m/s", v.iter().map(|x| x.z).collect()),
            col(names::ALT_M, "m", r.iter().map(|x| x.norm() - r0).collect()),
            col(names::SPEED_M_S, "m/s", v.iter().map(|x| x.norm()).collect()),
            col(
                names::FPA_DEG,
                "deg",
                r.iter()
                    .zip(&v)
                    .map(|(a, b)| ascent_frames::flight_path_angle_rad(a, b).to_degrees())
                    .collect(),
            ),
            col(names::MASS_KG, "kg", nodes.iter().map(|n| n.mass_kg).collect()),
            col(names::U_ECI_X, "-", u.iter().map(|x| x.x).collect()),
            col(names::U_ECI_Y, "-", u.iter().map(|x| x.y).collect()),
            col(names::U_ECI_Z, "-", u.iter().map(|x| x.z).collect()),
            col(names::PITCH_DEG, "deg", pitch_yaw.iter().map(|p| p.0.to_degrees()).collect()),
            col(names::YAW_DEG, "deg", pitch_yaw.iter().map(|p| p.1.to_degrees()).collect()),
            col(names::NED_YAW_DEG, "deg", ned.iter().map(|p| p.0.to_degrees()).collect()),
            col(names::NED_PITCH_DEG, "deg", ned.iter().map(|p| p.1.to_degrees()).collect()),
            col(names::THROTTLE, "-", nodes.iter().map(|n| n.throttle).collect()),
            col(names::STAGE, "-", vec![0.0; nodes.len()]),
            col(names::ROLL_DEG, "deg", vec![0.0; nodes.len()]),
            col(names::ALPHA_DEG, "deg", nodes.iter().map(|n| n.alpha_rad.to_degrees()).collect()),
            col(names::Q_PA, "Pa", nodes.iter().map(|n| n.q_pa).collect()),
            col(names::Q_ALPHA_PA_RAD, "Pa rad", nodes.iter().map(|n| n.q_alpha_pa_rad).collect()),
            col(
                names::AXIAL_ACCEL_M_S2,
                "m/s^2",
                nodes.iter().map(|n| n.thrust_accel_m_s2).collect(),
            ),
            col(GEODETIC_ALT_M, "m", geo),
        ])
    }

    /// The path limits (for the figures' limit lines).
    pub fn limits(&self) -> &PathLimits {
        &self.limits
    }
}
