//! Output of [`super::PlanReport`], [`super::EndoPlanReport`] and [`super::FlyReport`]: the
//! `--json` [`RunSummary`], the trajectory [`Table`] (time, ECI state, altitude, speed, γ, mass,
//! thrust direction, pitch and yaw in the plumbline frame; the NED pitch and yaw of flights and
//! endo plans; the atmospheric columns of endo flights), the figures of a
//! report ([`RunFigures`]: which set, its title naming the outcome, event markers, the path
//! limits and whether the run enforced them) and [`write_outputs`] (CSV + SVG).
//!
//! Altitude: every table has `alt_m` = |r| − R₀ (R₀ = 6378.137 km, the reference of the mission
//! files' target altitudes and of the report) and [`GEODETIC_ALT_M`] (above the WGS-84
//! ellipsoid); every figure plots `alt_m` and says so on its axis.

use std::path::{Path, PathBuf};

use ascent_exo::ArcKind;
use ascent_frames::flight_path_angle_rad;
use nalgebra::Vector3;

use super::RunError;
use super::fly::{FlownArc, FlyReport, PathLimits};
use super::plan::{PlanArc, PlanReport, pitch_yaw_rad};
use super::plan_endo::EndoPlanReport;
use crate::flight::{CutoffCause, EventKind, FlightEvent, FlightOutcome};
use crate::output::{
    self, AccelQuantity, ArcSummary, AtmosphericColumns, Column, Command, EventMarker,
    FigureOptions, Limit, LimitLines, MarkerKind, OutputError, RunSummary, Table, VacuumColumns,
    names,
};

/// File name of the trajectory CSV written by [`write_outputs`].
pub const TRAJECTORY_FILE: &str = "trajectory.csv";

/// File name of the altitude/speed/pitch/yaw figure written by [`write_outputs`].
pub const FIGURE_FILE: &str = "ascent.svg";

/// Standard gravity for the axial acceleration in g (the report's "4.0 (g)", §6.2 eq. (17)).
const G0_M_S2: f64 = output::G0_M_S2;

/// Events closer than this in time are one instant (one marker), s.
const SAME_INSTANT_S: f64 = 1e-6;

fn arc_kind(k: ArcKind) -> output::ArcKind {
    match k {
        ArcKind::Burn => output::ArcKind::Burn,
        ArcKind::Coast => output::ArcKind::Coast,
    }
}

/// The atmospheric quantities of a flown sample (endo flights, report Figs. 7–13).
struct AtmoRow {
    roll_rad: f64,
    /// NED 3-2-1 roll, rad.
    ned_roll_rad: f64,
    alpha_rad: f64,
    q_pa: f64,
    q_alpha_pa_rad: f64,
    axial_accel_m_s2: f64,
    mach: f64,
    airspeed_m_s: f64,
    thrust_newton: f64,
}

/// One row of the trajectory table.
struct Row {
    t_s: f64,
    r: Vector3<f64>,
    v: Vector3<f64>,
    mass_kg: f64,
    u: Vector3<f64>,
    pitch_rad: f64,
    yaw_rad: f64,
    /// NED 3-2-1 (yaw, pitch), rad (`None`: the table has no NED columns).
    ned_yaw_pitch_rad: Option<(f64, f64)>,
    stage: f64,
    throttle: f64,
    geodetic_alt_m: f64,
    atmo: Option<AtmoRow>,
}

/// The table of `rows`; the `alt_m` column is |r| − R₀ (`r0_m`, the mission Earth's equatorial
/// radius) on the report's spherical Earth (§4.4, exo-test-state.md), as in Figs. 16–17 and the
/// mission files.
fn table(rows: &[Row], r0_m: f64) -> Result<Table, OutputError> {
    let mut t = base_table(rows, r0_m)?;
    if rows.iter().all(|r| r.atmo.is_some()) {
        let nan = AtmoRow {
            roll_rad: f64::NAN,
            ned_roll_rad: f64::NAN,
            alpha_rad: f64::NAN,
            q_pa: f64::NAN,
            q_alpha_pa_rad: f64::NAN,
            axial_accel_m_s2: f64::NAN,
            mach: f64::NAN,
            airspeed_m_s: f64::NAN,
            thrust_newton: f64::NAN,
        };
        let a = |r: &Row, f: &dyn Fn(&AtmoRow) -> f64| f(r.atmo.as_ref().unwrap_or(&nan));
        let col = |name: &str, unit: &str, f: &dyn Fn(&AtmoRow) -> f64| {
            Column::new(name, unit, rows.iter().map(|r| a(r, f)).collect())
        };
        for c in [
            col(names::ROLL_DEG, "deg", &|x| x.roll_rad.to_degrees()),
            col(names::NED_ROLL_DEG, "deg", &|x| x.ned_roll_rad.to_degrees()),
            col(names::ALPHA_DEG, "deg", &|x| x.alpha_rad.to_degrees()),
            col(names::Q_PA, "Pa", &|x| x.q_pa),
            col(names::Q_ALPHA_PA_RAD, "Pa rad", &|x| x.q_alpha_pa_rad),
            col(names::AXIAL_ACCEL_M_S2, "m/s^2", &|x| x.axial_accel_m_s2),
            col(names::MACH, "-", &|x| x.mach),
            col(names::AIRSPEED_M_S, "m/s", &|x| x.airspeed_m_s),
            col(names::THRUST_NEWTON, "N", &|x| x.thrust_newton),
        ] {
            t.push_column(c)?;
        }
    }
    // Last, after the atmospheric columns (where endo tables have always had it).
    t.push_column(Column::new(
        GEODETIC_ALT_M,
        "m",
        rows.iter().map(|r| r.geodetic_alt_m).collect(),
    ))?;
    Ok(t)
}

/// Column of the geodetic altitude (above the WGS-84 ellipsoid) in every table; `alt_m` is
/// |r| − R₀.
pub const GEODETIC_ALT_M: &str = names::GEODETIC_ALT_M;

/// Height above `earth`'s ellipsoid of the ECI position `r` (NaN if undefined). Geodetic
/// altitude does not depend on the Earth's rotation angle (the ellipsoid is symmetric about
/// the pole, ECI Z), so the ECI position serves.
fn geodetic_alt_m(earth: &ascent_frames::Earth, r: &Vector3<f64>) -> f64 {
    earth.geodetic_altitude_m(r).unwrap_or(f64::NAN)
}

fn base_table(rows: &[Row], r0_m: f64) -> Result<Table, OutputError> {
    let col = |name: &str, unit: &str, f: &dyn Fn(&Row) -> f64| {
        Column::new(name, unit, rows.iter().map(f).collect())
    };
    let mut t = Table::new(vec![
        col(names::T_S, "s", &|r| r.t_s),
        col(names::R_ECI_X_M, "m", &|r| r.r.x),
        col(names::R_ECI_Y_M, "m", &|r| r.r.y),
        col(names::R_ECI_Z_M, "m", &|r| r.r.z),
        col(names::V_ECI_X_M_S, "m/s", &|r| r.v.x),
        col(names::V_ECI_Y_M_S, "m/s", &|r| r.v.y),
        col(names::V_ECI_Z_M_S, "m/s", &|r| r.v.z),
        col(names::ALT_M, "m", &|r| r.r.norm() - r0_m),
        col(names::SPEED_M_S, "m/s", &|r| r.v.norm()),
        col(names::FPA_DEG, "deg", &|r| flight_path_angle_rad(&r.r, &r.v).to_degrees()),
        col(names::MASS_KG, "kg", &|r| r.mass_kg),
        col(names::U_ECI_X, "-", &|r| r.u.x),
        col(names::U_ECI_Y, "-", &|r| r.u.y),
        col(names::U_ECI_Z, "-", &|r| r.u.z),
        col(names::PITCH_DEG, "deg", &|r| r.pitch_rad.to_degrees()),
        col(names::YAW_DEG, "deg", &|r| r.yaw_rad.to_degrees()),
        col(names::THROTTLE, "-", &|r| r.throttle),
        col(names::STAGE, "-", &|r| r.stage),
    ])?;
    if rows.iter().all(|r| r.ned_yaw_pitch_rad.is_some()) {
        let ned = |r: &Row| r.ned_yaw_pitch_rad.unwrap_or((f64::NAN, f64::NAN));
        t.push_column(col(names::NED_YAW_DEG, "deg", &|r| ned(r).0.to_degrees()))?;
        t.push_column(col(names::NED_PITCH_DEG, "deg", &|r| ned(r).1.to_degrees()))?;
    }
    Ok(t)
}

impl PlanReport {
    /// The `--json` summary (`command: "plan"`).
    pub fn summary(&self) -> RunSummary {
        let arcs = self
            .arcs
            .iter()
            .map(|a| ArcSummary {
                kind: arc_kind(a.kind),
                duration_s: a.duration_s,
                stage: a.stage,
            })
            .collect();
        let mut s = RunSummary::new(
            Command::Plan,
            self.termination == ascent_exo::Termination::Converged,
            self.final_mass_kg,
            arcs,
            self.insertion.summary(),
            self.n_iterations,
        );
        s.termination = Some(format!("{:?}", self.termination).to_lowercase());
        s.residual_norm = Some(self.residual_norm);
        s.flight_time_s = Some(self.insertion_time_s);
        s.insertion_error = Some(self.insertion_error.summary());
        s
    }

    /// The open-loop trajectory as a table (columns of [`names`]; `alt_m` is |r| − R₀).
    pub fn table(&self) -> Result<Table, OutputError> {
        let rows: Vec<Row> = self
            .trajectory
            .iter()
            .map(|p| Row {
                t_s: p.t_s,
                r: p.r_eci_m,
                v: p.v_eci_m_s,
                mass_kg: p.mass_kg,
                u: p.u_eci,
                pitch_rad: p.pitch_rad,
                yaw_rad: p.yaw_rad,
                ned_yaw_pitch_rad: None,
                stage: self.arcs.get(p.arc).and_then(|a| a.stage).map_or(f64::NAN, |s| s as f64),
                throttle: if p.burning { 1.0 } else { 0.0 },
                geodetic_alt_m: geodetic_alt_m(&self.earth, &p.r_eci_m),
                atmo: None,
            })
            .collect();
        table(&rows, self.earth.equatorial_radius_m)
    }
}

impl FlyReport {
    /// How the wind pair was flown, in words (`"told != flown"` or `"perfect knowledge"`).
    pub fn wind_setting_text(&self) -> &'static str {
        if self.perfect_wind_knowledge { "perfect knowledge" } else { "told != flown" }
    }

    /// The `--json` summary (`command: "fly"`).
    pub fn summary(&self) -> RunSummary {
        let arcs = self
            .arcs
            .iter()
            .map(|a| ArcSummary {
                kind: arc_kind(a.kind),
                duration_s: a.duration_s,
                stage: a.stage,
            })
            .collect();
        let mut s = RunSummary::new(
            Command::Fly,
            self.converged,
            self.final_mass_kg,
            arcs,
            self.insertion.summary(),
            self.guidance.n_iterations,
        );
        s.termination = Some(outcome_words(self));
        s.flight_time_s = Some(self.final_state.t_s);
        s.guidance_cycles = Some(self.guidance.n_cycles);
        s.failed_cycles = Some(self.guidance.n_failures);
        s.failed_cycle_reasons = self
            .failures
            .iter()
            .map(|f| crate::output::FailedCycle { t_s: f.t_s, reason: f.failure.to_string() })
            .collect();
        s.insertion_error = Some(self.insertion_error.summary());
        s.phases = self.linked.as_ref().map(|l| l.summary(&self.guidance));
        if self.atmospheric {
            s.peak_q_pa = Some(self.peaks.max_q_pa);
            s.peak_q_alpha_pa_rad = Some(self.peaks.max_q_alpha_pa_rad);
            s.peak_axial_accel_g = Some(self.peaks.max_axial_accel_m_s2 / G0_M_S2);
            s.wind_pair = self.wind_pair;
            if self.wind_pair.is_some() {
                s.wind_setting = Some(self.wind_setting_text().into());
                s.wind_estimate = Some(self.wind_estimate);
            }
        }
        s
    }

    /// The recorded trajectory as a table (columns of [`names`]; `alt_m` is |r| − R₀; pitch and
    /// yaw in the plumbline frame of the launch, §3.5).
    pub fn table(&self) -> Result<Table, OutputError> {
        let rows: Vec<Row> = self
            .trajectory
            .samples
            .iter()
            .map(|s| {
                let (pitch_rad, yaw_rad) = match s.pitch_yaw_roll {
                    Some(a) => (a.pitch_rad, a.yaw_rad),
                    None => pitch_yaw_rad(None, &s.u_eci),
                };
                let atmo = self.atmospheric.then(|| AtmoRow {
                    roll_rad: s.pitch_yaw_roll.map_or(f64::NAN, |a| a.roll_rad),
                    ned_roll_rad: s.yaw_pitch_roll_ned.map_or(f64::NAN, |a| a.roll_rad),
                    alpha_rad: s.alpha_rad,
                    q_pa: s.q_pa,
                    q_alpha_pa_rad: s.q_alpha_pa_rad,
                    axial_accel_m_s2: s.axial_accel_m_s2,
                    mach: s.mach,
                    airspeed_m_s: s.airspeed_m_s,
                    thrust_newton: s.thrust_newton,
                });
                Row {
                    t_s: s.t_s,
                    r: s.r_eci_m,
                    v: s.v_eci_m_s,
                    mass_kg: s.mass_kg,
                    u: s.u_eci,
                    pitch_rad,
                    yaw_rad,
                    ned_yaw_pitch_rad: Some(
                        s.yaw_pitch_roll_ned
                            .map_or((f64::NAN, f64::NAN), |a| (a.yaw_rad, a.pitch_rad)),
                    ),
                    stage: s.stage_index as f64,
                    throttle: s.throttle,
                    geodetic_alt_m: s.geodetic_alt_m,
                    atmo,
                }
            })
            .collect();
        table(&rows, self.earth.equatorial_radius_m)
    }
}

fn outcome_words(r: &FlyReport) -> String {
    use crate::flight::FlightOutcome as O;
    match r.outcome {
        O::Inserted => "inserted".into(),
        O::LastStageBurnout { .. } => r.outcome.to_string(),
        O::GroundImpact => "impact".into(),
        O::TimeLimit => "time limit".into(),
        O::WallClockLimit { .. } => r.outcome.to_string(),
        O::GuidanceLost { consecutive_failures } => {
            format!("guidance lost after {consecutive_failures} failed cycles")
        }
    }
}

/// Which figures a report's table is drawn as.
#[derive(Debug, Clone, PartialEq)]
pub enum FigureSet {
    /// Altitude, speed, pitch and yaw (report Figs. 16–17) as [`FIGURE_FILE`].
    Vacuum(VacuumColumns),
    /// The report's Figs. 7–13: `altitude_velocity.svg`, `alpha.svg`, `q_alpha.svg`, `q.svg`,
    /// `throttle.svg` (with the acceleration in g) and `euler.svg`.
    Atmospheric(AtmosphericColumns),
}

/// How a report's table is drawn: the figure set and what the figures state beyond the data
/// (title with the outcome, event markers, path limits and their enforcement).
#[derive(Debug, Clone, PartialEq)]
pub struct RunFigures {
    /// The figure set and its columns.
    pub set: FigureSet,
    /// Title, event markers and limits.
    pub options: FigureOptions,
}

/// "stage k" as the summaries and the `stage` column number stages (the 0-based index).
fn stage_name(stage: usize) -> String {
    format!("stage {stage}")
}

/// Order of the events of one instant in a merged label: what ends, then what starts.
fn rank(kind: &EventKind) -> u8 {
    match kind {
        EventKind::Cutoff { .. } | EventKind::BoosterBurnout { .. } => 0,
        EventKind::Staging { .. } | EventKind::BoosterDrop { .. } | EventKind::Jettison { .. } => 1,
        EventKind::Ignition { .. } | EventKind::BoosterIgnition { .. } => 4,
        EventKind::Start | EventKind::End => 5,
    }
}
/// Rank of a coast start (see [`rank`]).
const COAST_START_RANK: u8 = 2;
/// Rank of a coast end.
const COAST_END_RANK: u8 = 3;
/// Rank of the hand-over to the closed-loop guidance.
const HAND_OVER_RANK: u8 = 6;

/// Markers at the arc boundaries of a plan: cut-off, coast start and end, ignition; the last
/// arc's end is the insertion.
fn plan_markers(arcs: &[PlanArc]) -> Vec<EventMarker> {
    let mut out = Vec::new();
    for pair in arcs.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let t = b.start_time_s;
        // Two burns of one stage (a linked plan's time junction) meet without a cut-off.
        if let (ArcKind::Burn, Some(k)) = (a.kind, a.stage)
            && !(b.kind == ArcKind::Burn && b.stage == Some(k))
        {
            out.push(EventMarker::new(t, format!("{} cut-off", stage_name(k)), MarkerKind::Stage));
        }
        match (a.kind, b.kind) {
            (_, ArcKind::Coast) => out.push(EventMarker::new(t, "coast start", MarkerKind::Coast)),
            (ArcKind::Coast, _) => out.push(EventMarker::new(t, "coast end", MarkerKind::Coast)),
            _ => {}
        }
        if let (ArcKind::Burn, Some(m)) = (b.kind, b.stage)
            && a.stage != Some(m)
        {
            out.push(EventMarker::new(t, format!("{} ignition", stage_name(m)), MarkerKind::Stage));
        }
    }
    if let Some(last) = arcs.last()
        && let (ArcKind::Burn, Some(k)) = (last.kind, last.stage)
    {
        out.push(EventMarker::new(
            last.start_time_s + last.duration_s,
            format!("{} cut-off (insertion)", stage_name(k)),
            MarkerKind::Stage,
        ));
    }
    merge_same_instant(out)
}

/// The simulator's events as markers (not the start and end of the flight, nor an ignition at
/// the first sample), the coasts flown, and the hand-over to the closed-loop guidance when it
/// comes after the first sample (the end of the vertical rise).
fn flight_markers(r: &FlyReport) -> Vec<EventMarker> {
    let t_first = r.trajectory.samples.first().map_or(f64::NEG_INFINITY, |s| s.t_s);
    let after_start = |t: f64| t > t_first + SAME_INSTANT_S;
    let mut ranked: Vec<(u8, EventMarker)> = Vec::new();
    if let Some(c) = r.cycles.first()
        && after_start(c.t_s)
    {
        let text = if r.atmospheric { "guidance on (vertical rise ends)" } else { "guidance on" };
        ranked.push((HAND_OVER_RANK, EventMarker::new(c.t_s, text, MarkerKind::HandOver)));
    }
    let last_cutoff = r.events.iter().rposition(|e| matches!(e.kind, EventKind::Cutoff { .. }));
    for (k, e) in r.events.iter().enumerate() {
        if let Some(text) = event_text(e, r.inserted && Some(k) == last_cutoff)
            && (after_start(e.t_s) || !matches!(e.kind, EventKind::Ignition { .. }))
        {
            ranked.push((rank(&e.kind), EventMarker::new(e.t_s, text, MarkerKind::Stage)));
        }
    }
    for arc in r.arcs.iter().filter(|a| a.kind == ArcKind::Coast) {
        push_coast(&mut ranked, arc);
    }
    // By time; within one instant by rank (time ties are exact: events sit on ticks).
    ranked.sort_by(|(ra, a), (rb, b)| a.t_s.total_cmp(&b.t_s).then(ra.cmp(rb)));
    merge_same_instant(ranked.into_iter().map(|(_, m)| m).collect())
}

/// The coast start and end markers of `arc`.
fn push_coast(out: &mut Vec<(u8, EventMarker)>, arc: &FlownArc) {
    let end = arc.start_time_s + arc.duration_s;
    out.push((
        COAST_START_RANK,
        EventMarker::new(arc.start_time_s, "coast start", MarkerKind::Coast),
    ));
    out.push((COAST_END_RANK, EventMarker::new(end, "coast end", MarkerKind::Coast)));
}

/// The marker text of a simulator event (`None`: not marked); `insertion`: the cut-off that
/// inserted.
fn event_text(e: &FlightEvent, insertion: bool) -> Option<String> {
    Some(match e.kind {
        EventKind::Start | EventKind::End => return None,
        EventKind::Ignition { stage } => format!("{} ignition", stage_name(stage)),
        EventKind::Cutoff { stage, cause } => {
            let what = match cause {
                CutoffCause::Commanded if insertion => "cut-off (insertion)",
                CutoffCause::Commanded => "cut-off",
                CutoffCause::PropellantDepleted | CutoffCause::ThrustCurveEnded => "burnout",
                CutoffCause::StagingTime => "cut-off (staging time)",
            };
            format!("{} {what}", stage_name(stage))
        }
        EventKind::BoosterIgnition { stage, group } => {
            format!("{} booster {group} ignition", stage_name(stage))
        }
        EventKind::BoosterBurnout { stage, group } => {
            format!("{} booster {group} burnout", stage_name(stage))
        }
        EventKind::BoosterDrop { stage, group } => {
            format!("{} booster {group} separation", stage_name(stage))
        }
        EventKind::Jettison { stage, index } => format!("{} jettison {index}", stage_name(stage)),
        EventKind::Staging { stage } => format!("{} separation", stage_name(stage)),
    })
}

/// The "stage k " prefix of a marker text, if it has one.
fn stage_prefix(text: &str) -> Option<&str> {
    let rest = text.strip_prefix("stage ")?;
    let digits = rest.find(|c: char| !c.is_ascii_digit())?;
    (digits > 0 && rest[digits..].starts_with(' ')).then(|| &text[..6 + digits + 1])
}

/// Markers at the same instant as one marker (texts joined by " / ", the first one's kind);
/// a "stage k " prefix is not repeated ("stage 0 burnout / separation / coast start").
fn merge_same_instant(markers: Vec<EventMarker>) -> Vec<EventMarker> {
    let mut out: Vec<(Option<String>, EventMarker)> = Vec::new();
    for m in markers {
        match out.last_mut() {
            Some((prefix, last)) if (m.t_s - last.t_s).abs() <= SAME_INSTANT_S => {
                let new_prefix = stage_prefix(&m.label).map(str::to_owned);
                let text = match (&*prefix, &new_prefix) {
                    (Some(p), Some(q)) if p == q => &m.label[q.len()..],
                    _ => m.label.as_str(),
                };
                last.label = format!("{} / {text}", last.label);
                if new_prefix.is_some() {
                    *prefix = new_prefix;
                }
            }
            _ => out.push((stage_prefix(&m.label).map(str::to_owned), m)),
        }
    }
    out.into_iter().map(|(_, m)| m).collect()
}

/// The limits a closed-loop flight was guided to (all enforced).
fn flown_limits(l: &PathLimits) -> LimitLines {
    LimitLines {
        q_alpha_pa_rad: l.q_alpha_max_pa_rad.map(Limit::enforced),
        q_pa: l.q_max_pa.map(Limit::enforced),
        axial_accel_m_s2: l.accel_max_m_s2.map(Limit::enforced),
    }
}

/// The limits of an open-loop endo plan: |qα| (a path constraint of the TPBVP, §4.7) and the
/// thrust acceleration (the eq. (42) throttle) are enforced; q ≤ q_max only by the closed
/// loop's throttle feedback (eqs. (49)–(52)).
fn planned_limits(l: &PathLimits) -> LimitLines {
    LimitLines {
        q_alpha_pa_rad: l.q_alpha_max_pa_rad.map(Limit::enforced),
        q_pa: l.q_max_pa.map(Limit::closed_loop_only),
        axial_accel_m_s2: l.accel_max_m_s2.map(Limit::enforced),
    }
}

/// Why a flight did not insert, in words.
fn not_inserted_cause(outcome: FlightOutcome) -> String {
    match outcome {
        FlightOutcome::Inserted => "inserted".into(),
        FlightOutcome::LastStageBurnout { cause } => match cause {
            CutoffCause::PropellantDepleted => "propellant depleted".into(),
            CutoffCause::ThrustCurveEnded => "last-stage thrust curve ended".into(),
            CutoffCause::StagingTime => "last-stage staging time reached".into(),
            CutoffCause::Commanded => "last stage cut off".into(),
        },
        FlightOutcome::GroundImpact => "ground impact".into(),
        FlightOutcome::TimeLimit => "time limit reached".into(),
        FlightOutcome::WallClockLimit { limit_s } => {
            format!("stopped after {limit_s} s of wall time")
        }
        FlightOutcome::GuidanceLost { consecutive_failures } => {
            format!("guidance lost after {consecutive_failures} consecutive failed cycles")
        }
    }
}

impl PlanReport {
    /// The figures of [`PlanReport::table`]: Figs. 16–17 (no NED panels: the plan's samples
    /// carry the plumbline angles only), titled with the solver's outcome, markers at the arc
    /// boundaries.
    pub fn figures(&self) -> RunFigures {
        let outcome = if self.termination == ascent_exo::Termination::Converged {
            format!("converged, insertion at t = {:.1} s", self.insertion_time_s)
        } else {
            format!(
                "NOT converged ({}), residual {:.2e}",
                format!("{:?}", self.termination).to_lowercase(),
                self.residual_norm
            )
        };
        RunFigures {
            set: FigureSet::Vacuum(VacuumColumns {
                ned_pitch_yaw_deg: None,
                ..VacuumColumns::default()
            }),
            options: FigureOptions {
                title: format!("{} — plan (open loop): {outcome}", self.mission_name),
                events: plan_markers(&self.arcs),
                limits: LimitLines::default(),
            },
        }
    }
}

impl EndoPlanReport {
    /// The figures of [`EndoPlanReport::table`]: Figs. 7–13 of the nodes (the thrust
    /// acceleration T/m; no roll panel: the table's roll column is not computed), titled with
    /// the plan's outcome; |qα| and the thrust acceleration are limits of the plan, q ≤ q_max
    /// is marked "closed loop only" (only the closed loop's throttle feedback holds it).
    pub fn figures(&self) -> RunFigures {
        let wind = self.wind_pair.map_or(String::new(), |n| format!(", told wind pair {n}"));
        RunFigures {
            set: FigureSet::Atmospheric(AtmosphericColumns {
                accel: AccelQuantity::Thrust,
                roll_deg: None,
                ..AtmosphericColumns::default()
            }),
            options: FigureOptions {
                title: format!(
                    "{} — plan (open loop{wind}): converged, insertion at t_f = {:.1} s",
                    self.mission_name, self.insertion_time_s
                ),
                events: vec![EventMarker::new(
                    self.insertion_time_s,
                    format!("{} cut-off (insertion)", stage_name(0)),
                    MarkerKind::Stage,
                )],
                limits: planned_limits(&self.limits),
            },
        }
    }
}

impl super::LinkedPlanReport {
    /// The figures of [`super::LinkedPlanReport::table`]: Figs. 7–13 of the endo nodes and
    /// the exo samples (the thrust acceleration T/m; no roll panel), titled with the plan's
    /// outcome, markers at the stage burns and arcs; limits as in [`EndoPlanReport::figures`].
    pub fn figures(&self) -> RunFigures {
        let wind = self.wind_pair.map_or(String::new(), |n| format!(", told wind pair {n}"));
        RunFigures {
            set: FigureSet::Atmospheric(AtmosphericColumns {
                accel: AccelQuantity::Thrust,
                roll_deg: None,
                ..AtmosphericColumns::default()
            }),
            options: FigureOptions {
                title: format!(
                    "{} — plan (open loop, linked at τ₁ = {:.1} s{wind}): converged, insertion at t = {:.1} s",
                    self.mission_name, self.junction_time_s, self.insertion_time_s
                ),
                events: plan_markers(&self.arcs),
                limits: planned_limits(&self.limits),
            },
        }
    }
}

impl FlyReport {
    /// The figures of [`FlyReport::table`]: Figs. 7–13 for atmospheric flights (limits
    /// enforced), Figs. 16–17 otherwise; titled with the outcome, markers at the events.
    pub fn figures(&self) -> RunFigures {
        let t_end = self.final_state.t_s;
        let outcome = if self.inserted {
            let note = if self.converged { "" } else { " (last guidance solve not converged)" };
            format!("inserted at t = {t_end:.1} s{note}")
        } else {
            format!("NOT inserted: {} at t = {t_end:.1} s", not_inserted_cause(self.outcome))
        };
        let wind = match self.wind_pair {
            Some(n) => format!(", wind pair {n}, {}", self.wind_setting_text()),
            None => String::new(),
        };
        let set = if self.atmospheric {
            FigureSet::Atmospheric(AtmosphericColumns::default())
        } else {
            FigureSet::Vacuum(VacuumColumns::default())
        };
        RunFigures {
            set,
            options: FigureOptions {
                title: format!("{} — fly (closed loop{wind}): {outcome}", self.mission_name),
                events: flight_markers(self),
                limits: if self.atmospheric {
                    flown_limits(&self.limits)
                } else {
                    LimitLines::default()
                },
            },
        }
    }
}

/// Writes `table` as [`TRAJECTORY_FILE`] and its figures (`figures`: [`FIGURE_FILE`] for the
/// vacuum set, the six files of [`FigureSet::Atmospheric`] otherwise) into `dir` (created if
/// missing); `label` names the table in a legend when the figures have no title (a title names
/// the run: no legend). Returns the paths written.
///
/// # Errors
/// [`RunError::Output`] when the directory or a file cannot be written or a column is missing.
pub fn write_outputs(
    dir: &Path,
    table: &Table,
    label: &str,
    figures: &RunFigures,
) -> Result<Vec<PathBuf>, RunError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| RunError::Output(OutputError::Io { path: dir.to_path_buf(), source }))?;
    let csv = dir.join(TRAJECTORY_FILE);
    output::write_csv(&csv, table)?;
    let mut files = vec![csv];
    let options = &figures.options;
    // One table: its name is the legend only when no title names the run.
    let labels: Vec<&str> = if options.title.is_empty() { vec![label] } else { Vec::new() };
    let drawn = match &figures.set {
        FigureSet::Vacuum(columns) => vec![(
            dir.join(FIGURE_FILE),
            output::vacuum_ascent_figure(&[table], columns, &labels, options)?,
        )],
        FigureSet::Atmospheric(columns) => {
            output::atmospheric_ascent_figures(&[table], columns, &labels, options)?
                .into_iter()
                .map(|(stem, figure)| (dir.join(format!("{stem}.svg")), figure))
                .collect()
        }
    };
    for (path, figure) in drawn {
        output::write_svg(&path, &figure)?;
        files.push(path);
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load_mission_file;
    use crate::output::{Enforcement, LimitLine, atmospheric_ascent_figures};

    fn mission(name: &str) -> crate::config::MissionConfig {
        let p = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/missions")
            .join(name);
        load_mission_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    }

    fn plan_arc(kind: ArcKind, stage: Option<usize>, start: f64, duration: f64) -> PlanArc {
        PlanArc {
            kind,
            stage,
            start_time_s: start,
            duration_s: duration,
            start_mass_kg: 1.0,
            end_mass_kg: 1.0,
        }
    }

    /// A plan enforces |qα| and the thrust acceleration but not q (closed loop only); a flight
    /// enforces all three.
    #[test]
    fn plan_limits_mark_q_closed_loop_only() {
        let l = PathLimits {
            q_alpha_max_pa_rad: Some(626.74),
            q_max_pa: Some(18_194.4),
            accel_max_m_s2: Some(4.0 * G0_M_S2),
        };
        let plan = planned_limits(&l);
        assert_eq!(plan.q_pa, Some(Limit::closed_loop_only(18_194.4)));
        assert_eq!(plan.q_alpha_pa_rad.unwrap().enforcement, Enforcement::Enforced);
        assert_eq!(plan.axial_accel_m_s2.unwrap().enforcement, Enforcement::Enforced);
        let fly = flown_limits(&l);
        for limit in [fly.q_pa, fly.q_alpha_pa_rad, fly.axial_accel_m_s2] {
            assert_eq!(limit.unwrap().enforcement, Enforcement::Enforced);
        }
        assert_eq!(flown_limits(&PathLimits::default()), LimitLines::default());
    }

    /// Burn, coast, burn: one marker per boundary with the events in flight order, the stage
    /// named once, and the insertion at the end.
    #[test]
    fn plan_markers_name_the_arc_boundaries() {
        let arcs = [
            plan_arc(ArcKind::Burn, Some(0), 0.0, 81.79),
            plan_arc(ArcKind::Coast, None, 81.79, 43.1),
            plan_arc(ArcKind::Burn, Some(1), 124.89, 334.4),
        ];
        let m = plan_markers(&arcs);
        let labels: Vec<(f64, &str)> = m.iter().map(|e| (e.t_s, e.label.as_str())).collect();
        assert_eq!(
            labels,
            [
                (81.79, "stage 0 cut-off / coast start"),
                (124.89, "coast end / stage 1 ignition"),
                (124.89 + 334.4, "stage 1 cut-off (insertion)"),
            ]
        );
        assert_eq!(m[0].kind, MarkerKind::Stage);
        assert_eq!(m[1].kind, MarkerKind::Coast);
    }

    #[test]
    fn same_instant_markers_merge_without_repeating_the_stage() {
        let m = merge_same_instant(vec![
            EventMarker::new(80.0, "stage 0 burnout", MarkerKind::Stage),
            EventMarker::new(80.0, "stage 0 separation", MarkerKind::Stage),
            EventMarker::new(80.0, "coast start", MarkerKind::Coast),
            EventMarker::new(125.0, "coast end", MarkerKind::Coast),
            EventMarker::new(125.0, "stage 1 ignition", MarkerKind::Stage),
        ]);
        let labels: Vec<&str> = m.iter().map(|e| e.label.as_str()).collect();
        assert_eq!(
            labels,
            ["stage 0 burnout / separation / coast start", "coast end / stage 1 ignition"]
        );
        assert_eq!(stage_prefix("stage 12 ignition"), Some("stage 12 "));
        assert_eq!(stage_prefix("stages"), None);
    }

    /// The closed loop of case 9: the title names the outcome, the markers the events flown,
    /// the files carry both altitude columns and the SVG states the reference and the title.
    #[test]
    fn exo_flight_figures_state_outcome_and_events() {
        let r =
            super::super::fly(&mission("exo/case-09.ron"), &super::super::FlyOptions::standard())
                .unwrap();
        let f = r.figures();
        assert!(matches!(f.set, FigureSet::Vacuum(_)));
        let title = &f.options.title;
        assert!(title.starts_with("exo-case-09 — fly (closed loop): inserted at t = "), "{title}");
        let labels: Vec<&str> = f.options.events.iter().map(|e| e.label.as_str()).collect();
        assert!(
            labels.iter().any(|l| l.starts_with("stage 0 ") && l.ends_with("coast start")),
            "{labels:?}"
        );
        assert!(
            labels.iter().any(|l| l.contains("coast end") && l.contains("stage 1 ignition")),
            "{labels:?}"
        );
        assert_eq!(labels.last(), Some(&"stage 1 cut-off (insertion)"));
        let coast = r.arcs.iter().find(|a| a.kind == ArcKind::Coast).unwrap();
        assert!(f.options.events.iter().any(|e| e.t_s == coast.start_time_s));
        let dir = std::env::temp_dir().join(format!("ascent-run-output-{}", std::process::id()));
        let table = r.table().unwrap();
        let files = write_outputs(&dir, &table, &r.mission_name, &f).unwrap();
        assert_eq!(files, [dir.join(TRAJECTORY_FILE), dir.join(FIGURE_FILE)]);
        let csv = std::fs::read_to_string(&files[0]).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        assert_eq!(&header[..18], &table.names()[..18]);
        assert!(header.contains(&names::ALT_M) && header.last() == Some(&GEODETIC_ALT_M));
        // The NED angles of the flight: heading near the launch azimuth once pitched over.
        let yaw = table.values(names::NED_YAW_DEG).unwrap();
        let pitch = table.values(names::NED_PITCH_DEG).unwrap();
        assert!(yaw.iter().chain(pitch).all(|v| v.is_finite()));
        assert!(pitch.iter().all(|p| p.abs() <= 90.0));
        let svg = std::fs::read_to_string(&files[1]).unwrap();
        assert!(svg.contains(title.as_str()) && svg.contains("altitude |r| − R₀ [km]"));
        assert!(!svg.contains("fill-opacity=\"0.85\" stroke=\"#999999\""), "no legend");
        let _ = std::fs::remove_dir_all(&dir);
        // A flight that did not insert says so, and why.
        let mut failed = r.clone();
        failed.inserted = false;
        failed.converged = false;
        failed.outcome = FlightOutcome::LastStageBurnout { cause: CutoffCause::PropellantDepleted };
        let title = failed.figures().options.title;
        let t_end = format!("{:.1}", r.final_state.t_s);
        assert_eq!(
            title,
            format!(
                "exo-case-09 — fly (closed loop): NOT inserted: propellant depleted at t = {t_end} s"
            )
        );
    }

    /// The open-loop endo plan: the q limit is marked closed loop only (the plan exceeds it),
    /// the acceleration panel is the thrust acceleration in g with the mission's 4 g.
    #[test]
    fn endo_plan_figures_mark_q_closed_loop_only() {
        let m = mission("endo/x33-i51.6.ron");
        let r =
            super::super::plan(&m, &super::super::FlyOptions::standard()).unwrap().endo().unwrap();
        let f = r.figures();
        let FigureSet::Atmospheric(columns) = &f.set else { panic!("atmospheric set") };
        assert_eq!(columns.accel, AccelQuantity::Thrust);
        assert!(columns.roll_deg.is_none());
        assert!(f.options.title.contains("plan (open loop): converged"), "{}", f.options.title);
        let q = f.options.limits.q_pa.unwrap();
        assert_eq!(q.enforcement, Enforcement::ClosedLoopOnly);
        assert!(r.max_q_pa > q.value, "the plan is not held to q_max");
        let table = r.table().unwrap();
        let figs = atmospheric_ascent_figures(&[&table], columns, &[], &f.options).unwrap();
        let panel = |stem: &str, k: usize| {
            figs.iter().find(|(s, _)| s == stem).map(|(_, fig)| fig.panels[k].clone()).unwrap()
        };
        let q_lines: Vec<LimitLine> = panel("q", 0).limits;
        assert_eq!(q_lines.len(), 1);
        assert!(q_lines[0].dotted && q_lines[0].label.contains("(closed loop only)"));
        let accel = panel("throttle", 1);
        assert_eq!(accel.y_label, "T/m [g]");
        assert!((accel.limits[0].y - 4.0).abs() < 1e-12, "{}", accel.limits[0].y);
        assert!(!accel.limits[0].dotted);
        assert!(!panel("q_alpha", 0).limits[0].dotted, "|qα| is a constraint of the plan");
    }
}
