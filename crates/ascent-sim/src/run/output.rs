//! Output of [`super::PlanReport`] and [`super::FlyReport`]: the `--json` [`RunSummary`], the
//! trajectory [`Table`] (time, ECI state, altitude, speed, γ, mass, thrust direction, pitch and
//! yaw) and [`write_outputs`] (CSV + the report's Figs. 16–17 as SVG).

use std::path::{Path, PathBuf};

use ascent_exo::ArcKind;
use ascent_frames::flight_path_angle_rad;
use nalgebra::Vector3;

use super::RunError;
use super::fly::FlyReport;
use super::plan::{PlanReport, pitch_yaw_rad};
use crate::output::{
    self, ArcSummary, Column, Command, OutputError, RunSummary, Table, VacuumColumns, names,
};

/// File name of the trajectory CSV written by [`write_outputs`].
pub const TRAJECTORY_FILE: &str = "trajectory.csv";

/// File name of the altitude/speed/pitch/yaw figure written by [`write_outputs`].
pub const FIGURE_FILE: &str = "ascent.svg";

/// Standard gravity for the axial acceleration in g (the report's "4.0 (g)", §6.2 eq. (17)).
const G0_M_S2: f64 = 9.80665;

/// Reference radius of the `alt_m` column, m: altitudes are |r| − R₀ on the report's spherical
/// Earth (§4.4, exo-test-state.md), as in Figs. 16–17.
const R0_M: f64 = ascent_models::earth::EQUATORIAL_RADIUS_M;

fn arc_kind(k: ArcKind) -> output::ArcKind {
    match k {
        ArcKind::Burn => output::ArcKind::Burn,
        ArcKind::Coast => output::ArcKind::Coast,
    }
}

/// The atmospheric quantities of a flown sample (endo flights, report Figs. 7–13).
struct AtmoRow {
    roll_rad: f64,
    alpha_rad: f64,
    q_pa: f64,
    q_alpha_pa_rad: f64,
    axial_accel_m_s2: f64,
    mach: f64,
    airspeed_m_s: f64,
    thrust_newton: f64,
    geodetic_alt_m: f64,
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
    stage: f64,
    throttle: f64,
    atmo: Option<AtmoRow>,
}

fn table(rows: &[Row]) -> Result<Table, OutputError> {
    let mut t = base_table(rows)?;
    if rows.iter().all(|r| r.atmo.is_some()) {
        let nan = AtmoRow {
            roll_rad: f64::NAN,
            alpha_rad: f64::NAN,
            q_pa: f64::NAN,
            q_alpha_pa_rad: f64::NAN,
            axial_accel_m_s2: f64::NAN,
            mach: f64::NAN,
            airspeed_m_s: f64::NAN,
            thrust_newton: f64::NAN,
            geodetic_alt_m: f64::NAN,
        };
        let a = |r: &Row, f: &dyn Fn(&AtmoRow) -> f64| f(r.atmo.as_ref().unwrap_or(&nan));
        let col = |name: &str, unit: &str, f: &dyn Fn(&AtmoRow) -> f64| {
            Column::new(name, unit, rows.iter().map(|r| a(r, f)).collect())
        };
        for c in [
            col(names::ROLL_DEG, "deg", &|x| x.roll_rad.to_degrees()),
            col(names::ALPHA_DEG, "deg", &|x| x.alpha_rad.to_degrees()),
            col(names::Q_PA, "Pa", &|x| x.q_pa),
            col(names::Q_ALPHA_PA_RAD, "Pa rad", &|x| x.q_alpha_pa_rad),
            col(names::AXIAL_ACCEL_M_S2, "m/s^2", &|x| x.axial_accel_m_s2),
            col(names::MACH, "-", &|x| x.mach),
            col(names::AIRSPEED_M_S, "m/s", &|x| x.airspeed_m_s),
            col(names::THRUST_NEWTON, "N", &|x| x.thrust_newton),
            col(GEODETIC_ALT_M, "m", &|x| x.geodetic_alt_m),
        ] {
            t.push_column(c)?;
        }
    }
    Ok(t)
}

/// Column of the geodetic altitude in endo flight tables (`alt_m` is |r| − R₀).
pub const GEODETIC_ALT_M: &str = "geodetic_alt_m";

fn base_table(rows: &[Row]) -> Result<Table, OutputError> {
    let col = |name: &str, unit: &str, f: &dyn Fn(&Row) -> f64| {
        Column::new(name, unit, rows.iter().map(f).collect())
    };
    Table::new(vec![
        col(names::T_S, "s", &|r| r.t_s),
        col(names::R_ECI_X_M, "m", &|r| r.r.x),
        col(names::R_ECI_Y_M, "m", &|r| r.r.y),
        col(names::R_ECI_Z_M, "m", &|r| r.r.z),
        col(names::V_ECI_X_M_S, "m/s", &|r| r.v.x),
        col(names::V_ECI_Y_M_S, "m/s", &|r| r.v.y),
        col(names::V_ECI_Z_M_S, "m/s", &|r| r.v.z),
        col(names::ALT_M, "m", &|r| r.r.norm() - R0_M),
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
    ])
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
                stage: self.arcs.get(p.arc).and_then(|a| a.stage).map_or(f64::NAN, |s| s as f64),
                throttle: if p.burning { 1.0 } else { 0.0 },
                atmo: None,
            })
            .collect();
        table(&rows)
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
        s.insertion_error = Some(self.insertion_error.summary());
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
                    alpha_rad: s.alpha_rad,
                    q_pa: s.q_pa,
                    q_alpha_pa_rad: s.q_alpha_pa_rad,
                    axial_accel_m_s2: s.axial_accel_m_s2,
                    mach: s.mach,
                    airspeed_m_s: s.airspeed_m_s,
                    thrust_newton: s.thrust_newton,
                    geodetic_alt_m: s.geodetic_alt_m,
                });
                Row {
                    t_s: s.t_s,
                    r: s.r_eci_m,
                    v: s.v_eci_m_s,
                    mass_kg: s.mass_kg,
                    u: s.u_eci,
                    pitch_rad,
                    yaw_rad,
                    stage: s.stage_index as f64,
                    throttle: s.throttle,
                    atmo,
                }
            })
            .collect();
        table(&rows)
    }
}

fn outcome_words(r: &FlyReport) -> String {
    use crate::flight::FlightOutcome as O;
    match r.outcome {
        O::Inserted => "inserted".into(),
        O::LastStageBurnout { .. } => r.outcome.to_string(),
        O::GroundImpact => "impact".into(),
        O::TimeLimit => "time limit".into(),
        O::GuidanceLost { consecutive_failures } => {
            format!("guidance lost after {consecutive_failures} failed cycles")
        }
    }
}

/// Writes an atmospheric flight's `table` as [`TRAJECTORY_FILE`] and the report's Figs. 7–13
/// (`altitude_velocity.svg`, `alpha.svg`, `q_alpha.svg` and `q.svg` with the limits of
/// `limits`, `throttle.svg` with the axial acceleration, `euler.svg`) into `dir`.
///
/// # Errors
/// [`RunError::Output`] when the directory or a file cannot be written or a column is missing.
pub fn write_atmospheric_outputs(
    dir: &Path,
    table: &Table,
    label: &str,
    limits: &super::PathLimits,
) -> Result<Vec<PathBuf>, RunError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| RunError::Output(OutputError::Io { path: dir.to_path_buf(), source }))?;
    let csv = dir.join(TRAJECTORY_FILE);
    output::write_csv(&csv, table)?;
    let mut files = vec![csv];
    let columns = output::AtmosphericColumns {
        alt_m: GEODETIC_ALT_M.into(),
        q_alpha_limit_pa_rad: limits.q_alpha_max_pa_rad,
        q_limit_pa: limits.q_max_pa,
        ..output::AtmosphericColumns::default()
    };
    for (stem, figure) in output::atmospheric_ascent_figures(&[table], &columns, &[label])? {
        let path = dir.join(format!("{stem}.svg"));
        output::write_svg(&path, &figure)?;
        files.push(path);
    }
    Ok(files)
}

/// Writes `table` as [`TRAJECTORY_FILE`] and its altitude/speed/pitch/yaw figure (report
/// Figs. 16–17) as [`FIGURE_FILE`] into `dir` (created if missing); returns the paths written.
///
/// # Errors
/// [`RunError::Output`] when the directory or a file cannot be written.
pub fn write_outputs(dir: &Path, table: &Table, label: &str) -> Result<Vec<PathBuf>, RunError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| RunError::Output(OutputError::Io { path: dir.to_path_buf(), source }))?;
    let csv = dir.join(TRAJECTORY_FILE);
    output::write_csv(&csv, table)?;
    let svg = dir.join(FIGURE_FILE);
    let figure = output::vacuum_ascent_figure(&[table], &VacuumColumns::default(), &[label])?;
    output::write_svg(&svg, &figure)?;
    Ok(vec![csv, svg])
}
