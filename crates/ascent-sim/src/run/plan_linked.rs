//! The linked branch of [`super::plan`]: the open-loop optimal ascent of a linked mission from
//! the pad to orbit (report §10, §12). The simulator flies the vertical rise with the
//! mission's own closed-loop guidance ([`crate::guidance::LinkedGuidance`]); its first cycle
//! after the rise is the cold linked solve (the endo solver's optimum to orbit with every
//! stage as a phase, then the §10 fixed point: endo on [t₀, τ₁] with p(τ₁) = p̂, exo arcs
//! from τ₁ to insertion in linear gravity, eqs. 1–3). That first linked solution is the plan
//! ([`LinkedPlanReport`]): the stage burns of its endo part and the exo arcs, τ₁ and the
//! junction state, the final mass, the insertion state of the guidance model and its errors
//! (≈ the solvers' tolerances: they hold in the model only), the peaks at the endo nodes,
//! and the nodes and exo samples as one table. The same solve is the first cycle of
//! `ascent fly`, so a plan and its verification flight start from the same solution.

use std::path::PathBuf;

use ascent_endo::AlphaStatus;
use ascent_exo::ArcKind;
use ascent_link::LinkedSolution;
use nalgebra::Vector3;

use super::RunError;
use super::fly::{FlyOptions, PathLimits};
use super::fly_endo::resolve_wind;
use super::fly_linked::run_linked;
use super::insertion::{Insertion, InsertionErrors, insertion_errors};
use super::output::GEODETIC_ALT_M;
use super::plan::{PLAN_SAMPLE_PERIOD_S, PlanArc, pitch_yaw_rad};
use crate::config::MissionConfig;
use crate::feasibility::{InsertionTolerance, ResultFacts, Verdict, check_result};
use crate::output::{
    ArcSummary, Column, Command, InsertionSummary, OutputError, PhasesSummary, RunSummary, Table,
    names,
};
use crate::setup::SequencePoint;

/// The open-loop linked plan of a mission (module doc).
#[derive(Debug, Clone)]
pub struct LinkedPlanReport {
    /// Mission name.
    pub mission_name: String,
    /// Mission file.
    pub mission_file: PathBuf,
    /// Target description.
    pub target_mode: &'static str,
    /// Start of the optimal ascent (the first linked cycle, after the vertical rise), s since
    /// lift-off.
    pub start_time_s: f64,
    /// Mass at that instant, kg.
    pub start_mass_kg: f64,
    /// K: τ₁ is the burnout of stage K.
    pub junction_stage: usize,
    /// How τ₁ is defined ([`crate::setup::linked::Junction::describe`]).
    pub junction_kind: String,
    /// τ₁, s since lift-off.
    pub junction_time_s: f64,
    /// State at τ₁ (the endo part's last node), ECI.
    pub junction: Insertion,
    /// Mass at τ₁ before staging, kg.
    pub junction_mass_kg: f64,
    /// The stage burns of the endo part, then the exo arcs, in flight order.
    pub arcs: Vec<PlanArc>,
    /// Mass at insertion, kg.
    pub final_mass_kg: f64,
    /// Insertion time, s since lift-off.
    pub insertion_time_s: f64,
    /// Insertion state of the guidance model (the exo part's linear-gravity arcs).
    pub insertion: Insertion,
    /// Its errors against the target (≈ 0: the solvers' own residual, in the model).
    pub insertion_error: InsertionErrors,
    /// Intervals of the endo part's mesh.
    pub n_intervals: usize,
    /// Fixed-point iterations of the link.
    pub link_iterations: usize,
    /// Final defect norm of the endo part (nd).
    pub endo_residual_norm: f64,
    /// κ₀ of the exo part (§8 Property 1, must be > 0).
    pub kappa0: f64,
    /// Largest q at the endo nodes, Pa.
    pub max_q_pa: f64,
    /// Largest |qα| at the endo nodes, Pa·rad.
    pub max_q_alpha_pa_rad: f64,
    /// Largest thrust acceleration at the endo nodes, m/s².
    pub max_thrust_accel_m_s2: f64,
    /// Endo nodes on the |qα| limit.
    pub n_q_alpha_limited: usize,
    /// The limits the plan was solved with (`q_max_pa` is held by the closed loop's throttle
    /// feedback only, §4.7).
    pub limits: PathLimits,
    /// Wind pair told to the planner (`None`: calm).
    pub wind_pair: Option<usize>,
    /// The linked solution (plumbline frame of the launch; the exo part's times from τ₁).
    pub solution: LinkedSolution,
    /// Thrust of each exo arc, N (0 in coasts).
    exo_thrust_newton: Vec<f64>,
    /// ECI ← plumbline rotation for the table.
    dcm_eci_p: ascent_frames::Dcm<ascent_frames::Eci, ascent_frames::Plumbline>,
    /// Launch frames (Euler angles).
    frames: crate::flight::LaunchFrames,
    /// Wall-clock time of the cold linked solve (the first cycle), s.
    pub wall_time_s: f64,
    /// The physics checks of the solution in the guidance model ([`crate::feasibility`]).
    pub verdict: Verdict,
}

/// The open-loop plan of a linked mission (module doc).
///
/// # Errors
/// [`RunError::Setup`] for a mission the linked guidance cannot fly, [`RunError::Flight`] when
/// the vertical rise cannot be flown, [`RunError::LinkSolve`] when the first linked cycle
/// fails (with its reason),
/// [`RunError::InvalidOption`] / [`RunError::Wind`] for bad options.
pub(super) fn plan_linked(
    mission: &MissionConfig,
    options: &FlyOptions,
) -> Result<LinkedPlanReport, RunError> {
    options.validate()?;
    let wind = resolve_wind(mission, options)?;
    let wind_pair = wind.as_ref().map(|w| w.index);
    let setup = crate::setup::linked_setup(mission, wind.clone())?;
    let period_s = 1.0 / mission.guidance.guidance_rate_hz;
    // The first guidance tick at or after the rise solves; stop before a second one matters.
    let stop_s = setup.endo.vertical_rise_s + 1.5 * period_s;
    let run = run_linked(mission, options, wind, Some(stop_s), &super::FlownDispersions::NOMINAL)?;
    let Some(first) = run.guidance.first_linked_solution() else {
        let why = run.result.failures.last().map_or_else(
            || format!("no linked cycle ran before t = {stop_s:.1} s ({})", run.result.outcome),
            |f| format!("the first linked cycle at t = {:.1} s failed: {}", f.t_s, f.failure),
        );
        return Err(RunError::LinkSolve { file: mission.file.clone(), message: why });
    };
    let sol = first.solution.clone();
    let dcm_eci_p = setup.endo.dcm_p_eci.transpose();
    let nodes = &sol.endo.nodes;
    let (Some(n0), Some(nj)) = (nodes.first().copied(), nodes.last().copied()) else {
        return Err(RunError::LinkSolve {
            file: mission.file.clone(),
            message: "the first linked solution has no endo nodes".into(),
        });
    };
    // The guidance's set-up after the first cycle (an altitude junction's K is known then).
    let setup = run.guidance.setup();
    let k = setup.junction_stage;
    let junction_kind = setup.junction.describe(k);
    let mut arcs: Vec<PlanArc> = first
        .stage_spans
        .iter()
        .map(|s| PlanArc {
            kind: ArcKind::Burn,
            stage: Some(s.stage),
            start_time_s: s.start_s,
            duration_s: s.end_s - s.start_s,
            start_mass_kg: s.start_mass_kg,
            end_mass_kg: s.end_mass_kg,
        })
        .collect();
    let exo_stages = setup.exo_vehicle.arc_stages_from(SequencePoint::Burning {
        stage: 0,
        remaining_s: setup.exo_vehicle.stages[0].burn_time_s,
    });
    let tau1 = sol.junction_time_s;
    let mut exo_thrust_newton = Vec::new();
    for (j, a) in sol.exo.arcs().iter().enumerate() {
        let stage = exo_stages.get(j).copied().flatten();
        exo_thrust_newton.push(match (a.kind, stage) {
            (ArcKind::Burn, Some(s)) => setup.exo_vehicle.stages[s].thrust_newton,
            _ => 0.0,
        });
        arcs.push(PlanArc {
            kind: a.kind,
            stage: stage.map(|s| s + setup.exo_stage_offset()),
            start_time_s: tau1 + a.start_time_s,
            duration_s: a.duration_s,
            start_mass_kg: a.start_mass_kg,
            end_mass_kg: a.end_mass_kg,
        });
    }
    let earth = &mission.earth.earth;
    let junction = Insertion::from_state(
        dcm_eci_p.apply(&nj.position_m),
        dcm_eci_p.apply(&nj.velocity_m_s),
        earth,
    );
    let insertion = Insertion::from_state(
        dcm_eci_p.apply(&sol.exo.final_r_m()),
        dcm_eci_p.apply(&sol.exo.final_v_m_s()),
        earth,
    );
    let fold =
        |f: &dyn Fn(&ascent_endo::NodeSolution) -> f64| nodes.iter().map(f).fold(0.0, f64::max);
    let report = LinkedPlanReport {
        mission_name: mission.name.clone(),
        mission_file: mission.file.clone(),
        target_mode: mission.target.mode_name(),
        start_time_s: n0.time_s,
        start_mass_kg: n0.mass_kg,
        junction_stage: k,
        junction_kind,
        junction_time_s: tau1,
        junction,
        junction_mass_kg: nj.mass_kg,
        arcs,
        final_mass_kg: sol.final_mass_kg(),
        insertion_time_s: sol.final_time_s(),
        insertion_error: insertion_errors(&mission.target, &insertion, &mission.earth.earth),
        insertion,
        n_intervals: nodes.len().saturating_sub(1),
        link_iterations: sol.history.len(),
        endo_residual_norm: sol.endo.newton.residual_norm,
        kappa0: sol.exo.kappa0(),
        max_q_pa: fold(&|x| x.q_pa),
        max_q_alpha_pa_rad: fold(&|x| x.q_alpha_pa_rad.abs()),
        max_thrust_accel_m_s2: fold(&|x| x.thrust_accel_m_s2),
        n_q_alpha_limited: nodes
            .iter()
            .filter(|x| x.alpha_status == AlphaStatus::QAlphaLimited)
            .count(),
        limits: run.limits,
        wind_pair,
        exo_thrust_newton,
        dcm_eci_p,
        frames: setup.endo.frames,
        wall_time_s: first.wall_s,
        verdict: Verdict::unchecked(),
        solution: sol,
    };
    Ok(report.with_verdict(mission))
}

/// One row of the plan's table.
struct Sample {
    t_s: f64,
    r: Vector3<f64>,
    v: Vector3<f64>,
    mass_kg: f64,
    u: Vector3<f64>,
    throttle: f64,
    stage: f64,
    alpha_rad: f64,
    q_pa: f64,
    q_alpha_pa_rad: f64,
    thrust_accel_m_s2: f64,
}

impl LinkedPlanReport {
    /// Computes [`Self::verdict`] (the last stage burns at insertion).
    fn with_verdict(mut self, mission: &MissionConfig) -> Self {
        let lowest = self
            .table()
            .ok()
            .and_then(|t| super::lowest_altitude_of_table(&t, &mission.earth.earth));
        let stage_index = self
            .arcs
            .iter()
            .rev()
            .find_map(|a| a.stage)
            .unwrap_or_else(|| mission.model.stages().len().saturating_sub(1));
        self.verdict = check_result(
            mission,
            &ResultFacts {
                stage_index,
                final_mass_kg: self.final_mass_kg,
                lowest_altitude: lowest,
                insertion_error: Some(&self.insertion_error),
            },
            &InsertionTolerance::standard(),
        );
        self
    }

    /// The endo nodes, then the exo part every [`PLAN_SAMPLE_PERIOD_S`] and at its arc ends
    /// (ECI; α, q and qα are NaN after τ₁: the exo model has no atmosphere).
    fn samples(&self) -> Vec<Sample> {
        let d = &self.dcm_eci_p;
        let stage_at = |t: f64| {
            self.arcs
                .iter()
                .filter(|a| a.kind == ArcKind::Burn)
                .rfind(|a| a.start_time_s <= t + 1e-9)
                .or_else(|| self.arcs.first())
                .and_then(|a| a.stage)
                .map_or(f64::NAN, |s| s as f64)
        };
        let mut out: Vec<Sample> = self
            .solution
            .endo
            .nodes
            .iter()
            .map(|n| Sample {
                t_s: n.time_s,
                r: d.apply(&n.position_m),
                v: d.apply(&n.velocity_m_s),
                mass_kg: n.mass_kg,
                u: d.apply(&n.one_b),
                throttle: n.throttle,
                stage: stage_at(n.time_s - 1e-6),
                alpha_rad: n.alpha_rad,
                q_pa: n.q_pa,
                q_alpha_pa_rad: n.q_alpha_pa_rad,
                thrust_accel_m_s2: n.thrust_accel_m_s2,
            })
            .collect();
        let exo = &self.solution.exo;
        let tau1 = self.junction_time_s;
        let t_end = exo.final_time_s();
        let n = (t_end / PLAN_SAMPLE_PERIOD_S).floor() as usize;
        let mut times: Vec<f64> = (1..=n).map(|k| k as f64 * PLAN_SAMPLE_PERIOD_S).collect();
        times.extend(exo.arcs().iter().map(|a| a.start_time_s + a.duration_s));
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        for t in times {
            let p = exo.state_at(t);
            let burning = p.thrust_direction.is_some();
            let u = p.thrust_direction.unwrap_or_else(|| {
                let n = p.primer_nd.norm();
                if n > 0.0 { p.primer_nd / n } else { p.v_m_s.normalize() }
            });
            let thrust = self.exo_thrust_newton.get(p.arc).copied().unwrap_or(0.0);
            out.push(Sample {
                t_s: tau1 + p.time_s,
                r: d.apply(&p.r_m),
                v: d.apply(&p.v_m_s),
                mass_kg: p.mass_kg,
                u: d.apply(&u),
                throttle: if burning { 1.0 } else { 0.0 },
                stage: stage_at(tau1 + p.time_s - 1e-6),
                alpha_rad: f64::NAN,
                q_pa: f64::NAN,
                q_alpha_pa_rad: f64::NAN,
                thrust_accel_m_s2: if burning { thrust / p.mass_kg } else { 0.0 },
            });
        }
        out
    }

    /// The plan as a table with the columns of the atmospheric figures (the endo nodes, then
    /// the exo samples; `axial_accel_m_s2` is the thrust acceleration T/m; roll columns NaN:
    /// the plan has no roll).
    ///
    /// # Errors
    /// [`OutputError`] for inconsistent columns (not expected).
    pub fn table(&self) -> Result<Table, OutputError> {
        let rows = self.samples();
        let p_eci = self.frames.dcm_p_eci();
        let ned_eci = self.frames.dcm_ned_eci();
        let earth = *self.frames.site.earth();
        let r0 = earth.equatorial_radius_m;
        let col = |name: &str, unit: &str, f: &dyn Fn(&Sample) -> f64| {
            Column::new(name, unit, rows.iter().map(f).collect())
        };
        let py = |s: &Sample| pitch_yaw_rad(Some(&p_eci), &s.u);
        let ned =
            |s: &Sample| ascent_frames::YawPitchRoll::yaw_pitch_of_axis_rad(&ned_eci.apply(&s.u));
        // The ellipsoid is symmetric about ECI Z: the ECI position gives the geodetic height.
        let geo = |s: &Sample| earth.geodetic_altitude_m(&s.r).unwrap_or(f64::NAN);
        Table::new(vec![
            col(names::T_S, "s", &|s| s.t_s),
            col(names::R_ECI_X_M, "m", &|s| s.r.x),
            col(names::R_ECI_Y_M, "m", &|s| s.r.y),
            col(names::R_ECI_Z_M, "m", &|s| s.r.z),
            col(names::V_ECI_X_M_S, "m/s", &|s| s.v.x),
            col(names::V_ECI_Y_M_S, "m/s", &|s| s.v.y),
            col(names::V_ECI_Z_M_S, "m/s", &|s| s.v.z),
            col(names::ALT_M, "m", &|s| s.r.norm() - r0),
            col(names::SPEED_M_S, "m/s", &|s| s.v.norm()),
            col(names::FPA_DEG, "deg", &|s| {
                ascent_frames::flight_path_angle_rad(&s.r, &s.v).to_degrees()
            }),
            col(names::MASS_KG, "kg", &|s| s.mass_kg),
            col(names::U_ECI_X, "-", &|s| s.u.x),
            col(names::U_ECI_Y, "-", &|s| s.u.y),
            col(names::U_ECI_Z, "-", &|s| s.u.z),
            col(names::PITCH_DEG, "deg", &|s| py(s).0.to_degrees()),
            col(names::YAW_DEG, "deg", &|s| py(s).1.to_degrees()),
            col(names::NED_YAW_DEG, "deg", &|s| ned(s).0.to_degrees()),
            col(names::NED_PITCH_DEG, "deg", &|s| ned(s).1.to_degrees()),
            col(names::THROTTLE, "-", &|s| s.throttle),
            col(names::STAGE, "-", &|s| s.stage),
            col(names::ROLL_DEG, "deg", &|_| f64::NAN),
            col(names::ALPHA_DEG, "deg", &|s| s.alpha_rad.to_degrees()),
            col(names::Q_PA, "Pa", &|s| s.q_pa),
            col(names::Q_ALPHA_PA_RAD, "Pa rad", &|s| s.q_alpha_pa_rad),
            col(names::AXIAL_ACCEL_M_S2, "m/s^2", &|s| s.thrust_accel_m_s2),
            col(GEODETIC_ALT_M, "m", &geo),
        ])
    }

    /// The `--json` summary (`command: "plan"`; peaks at the endo nodes; `phases` with τ₁,
    /// the junction state and the link's iterations).
    pub fn summary(&self) -> RunSummary {
        let arcs = self
            .arcs
            .iter()
            .map(|a| ArcSummary {
                kind: match a.kind {
                    ArcKind::Burn => crate::output::ArcKind::Burn,
                    ArcKind::Coast => crate::output::ArcKind::Coast,
                },
                duration_s: a.duration_s,
                stage: a.stage,
            })
            .collect();
        let mut s = RunSummary::new(
            Command::Plan,
            true,
            self.final_mass_kg,
            arcs,
            self.insertion.summary(),
            self.link_iterations,
        );
        s.termination = Some("converged".into());
        s.residual_norm = Some(self.endo_residual_norm);
        s.flight_time_s = Some(self.insertion_time_s);
        s.insertion_error = Some(self.insertion_error.summary());
        s.peak_q_pa = Some(self.max_q_pa);
        s.peak_q_alpha_pa_rad = Some(self.max_q_alpha_pa_rad);
        s.peak_axial_accel_g = Some(self.max_thrust_accel_m_s2 / crate::output::G0_M_S2);
        s.wind_pair = self.wind_pair;
        s.phases = Some(PhasesSummary {
            junction_stage: self.junction_stage,
            junction_kind: self.junction_kind.clone(),
            junction_time_s: self.junction_time_s,
            junction_state: Some(self.junction_state_summary()),
            junction_mass_kg: Some(self.junction_mass_kg),
            link_iterations: Some(self.link_iterations),
            endo_intervals: Some(self.n_intervals),
            atmospheric_cycles: None,
            atmospheric_failed_cycles: None,
            exo_cycles: None,
            exo_failed_cycles: None,
            handover_t_s: None,
            handover_plan_continuity_deg: None,
            handover_attitude_jump_deg: None,
            first_linked_final_mass_kg: None,
        });
        s
    }

    fn junction_state_summary(&self) -> InsertionSummary {
        self.junction.summary()
    }
}
