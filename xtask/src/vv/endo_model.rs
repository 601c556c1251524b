//! An endo-atmospheric mission file → the open-loop problem of Table 1: the [`EndoModel`],
//! the §6.1 terminal conditions, the target energy J*, and the initial state after the
//! mission's vertical rise, plus the vehicle [`Variant`]s of the sensitivity studies in
//! `docs/vv/endo.md` (another launch mass, no back-pressure loss), which the closed-loop
//! setup [`ascent_sim::setup::endo::endo_setup`] does not offer. The two builders are kept in
//! agreement by the test `problem_agrees_with_the_closed_loop_setup` (frames, J*, r*, limits,
//! the vehicle phase), so Table 1 and Tables 2–3 solve the same problem.
//!
//! What it assumes:
//! - single-stage vehicle (the X-33 missions): one [`PhaseParams`] from stage 0, all its
//!   liquid engine groups (one engine type), the stage's aero table, the mission's initial mass,
//!   throttle 1 (§6.2: "the engine throttle is set at unity before the thrust acceleration
//!   constraint is active"), the mission's axial-acceleration limit as T_max (eq. 17) and its
//!   no-wind |qα| limit (eq. 16);
//! - atmosphere US-76 (the only model the X-33 missions use; others are refused), no wind;
//! - plumbline frame of the launch site with ECI X through Greenwich rotated by the mission's
//!   Earth rotation angle at lift-off, azimuth from the target inclination and the mission's
//!   branch (§3.2 eq. 1, §3.5 eq. 3); altitude over the sphere of the site's geocentric radius;
//! - `OnPad { vertical_rise_s }`: the state after the rise is flown by
//!   [`ascent_endo::vertical_rise`] with the same model from rest on the rotating Earth at the
//!   pad, body axis along the local geocentric vertical, RK4 with 1 ms steps;
//! - targets `EndoFour` → [`FourConstraint`] (r*, i*, γ*), `EndoFive` → [`FiveConstraint`]
//!   (r*, plane normal T_EP·1_h(i*, Ω*)); V* enters through J* = 1/r* − V*²/2 (§6.1).

use ascent_endo::example::RISE_STEP_S;
use ascent_endo::{Calm, EndoModel, InitialState, ModelParams, PhaseParams, VacuumGuess};
use ascent_frames::Scales;
use ascent_frames::launch::{earth_rotation_in, north_pole_in, orbit_normal_eci, t_ep};
use ascent_models::atmosphere::Us76;
use ascent_models::propulsion::Propulsion;
use ascent_modes::{FiveConstraint, FourConstraint, TerminalConditions};
use ascent_sim::config::settings::AtmosphereModelDto;
use ascent_sim::config::{InitialState as StartSpec, MissionConfig, TargetSpec};
use nalgebra::Vector3;
use std::sync::Arc;

/// The open-loop endo problem of a mission.
pub struct EndoProblem {
    /// Dynamics with the vehicle schedule (ε = 1).
    pub model: EndoModel,
    /// §6.1 terminal conditions (nd, plumbline frame).
    pub terminal: Box<dyn TerminalConditions + Send + Sync>,
    /// J* (nd).
    pub target_energy_nd: f64,
    /// Target radius r* (R₀) and speed V* (√(R₀g₀)).
    pub r_star: f64,
    /// Target speed, nd.
    pub v_star: f64,
    /// Target inclination, rad.
    pub inclination_rad: f64,
    /// Target RAAN, rad (five-constraint missions).
    pub raan_rad: Option<f64>,
    /// Target plane normal 1_h in the plumbline frame (five-constraint missions).
    pub plane_normal: Option<Vector3<f64>>,
    /// North pole 1_N in the plumbline frame.
    pub north: Vector3<f64>,
    /// ECI → plumbline rotation matrix (rows: plumbline axes in ECI).
    pub t_ep: nalgebra::Matrix3<f64>,
    /// State after the vertical rise.
    pub initial: InitialState,
    /// Radius of the altitude sphere, m.
    pub surface_radius_m: f64,
    /// |qα| limit, Pa·rad.
    pub q_alpha_limit_pa_rad: Option<f64>,
    /// Thrust-acceleration limit, m/s².
    pub accel_limit_m_s2: Option<f64>,
    /// Launch mass, kg.
    pub launch_mass_kg: f64,
    /// Dry mass of the stage, kg.
    pub dry_mass_kg: f64,
    /// Nozzle exit area of all engines, m².
    pub exit_area_m2: f64,
    /// Open-loop nodes (mission `guidance.plan_nodes`, §6.2: 100).
    pub plan_nodes: usize,
}

/// A variant of the mission's vehicle for the sensitivity studies of `docs/vv/endo.md`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Variant {
    /// Launch mass replacing the mission's, kg.
    pub launch_mass_kg: Option<f64>,
    /// Drop the back-pressure loss (nozzle exit area 0).
    pub no_back_pressure: bool,
}

/// Builds the open-loop problem of an endo mission (module doc).
pub fn endo_problem(m: &MissionConfig) -> anyhow::Result<EndoProblem> {
    endo_problem_variant(m, &Variant::default())
}

/// As [`endo_problem`], for a [`Variant`] of the vehicle.
pub fn endo_problem_variant(m: &MissionConfig, variant: &Variant) -> anyhow::Result<EndoProblem> {
    let launch_mass_kg = variant.launch_mass_kg;
    let file = m.file.display();
    anyhow::ensure!(
        matches!(m.atmosphere.model, AtmosphereModelDto::Us76),
        "{file}: only the US-76 atmosphere is supported here"
    );
    let stages = m.model.stages();
    anyhow::ensure!(stages.len() == 1, "{file}: only single-stage endo missions are supported");
    let stage = &stages[0];
    let mut engine = None;
    let mut count = 0;
    for g in stage.engines() {
        let Propulsion::Liquid(e) = &g.propulsion else {
            anyhow::bail!("{file}: solid motors are not supported by the endo solver");
        };
        anyhow::ensure!(
            engine.as_ref().is_none_or(|x| x == e),
            "{file}: one engine type per stage"
        );
        engine = Some(e.clone());
        count += g.count;
    }
    let mut engine = engine.ok_or_else(|| anyhow::anyhow!("{file}: stage 0 has no engine"))?;
    if variant.no_back_pressure {
        let mut params = *engine.params();
        params.nozzle_exit_area_m2 = 0.0;
        engine = ascent_models::propulsion::Engine::new(params)?;
    }
    let aero =
        stage.aero().cloned().ok_or_else(|| anyhow::anyhow!("{file}: stage 0 has no aero"))?;
    let exit_area_m2 = engine.nozzle_exit_area_m2() * f64::from(count);
    let site = &m.site.site;
    let (inclination_rad, raan_rad, radius_m, speed_m_s, gamma_rad) = match m.target {
        TargetSpec::EndoFour { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad } => {
            (inclination_rad, None, radius_m, speed_m_s, flight_path_angle_rad)
        }
        TargetSpec::EndoFive { radius_m, speed_m_s, inclination_rad, raan_rad } => {
            (inclination_rad, Some(raan_rad), radius_m, speed_m_s, 0.0)
        }
        _ => anyhow::bail!("{file}: not an endo target (EndoFour / EndoFive)"),
    };
    let az = site.launch_azimuth_rad(inclination_rad, m.launch_branch)?;
    let theta = site.longitude_rad() + m.earth_rotation_angle_rad(0.0);
    let dcm = t_ep(theta, site.geocentric_latitude_rad(), az);
    let omega = earth_rotation_in(&dcm);
    let north = north_pole_in(&dcm);
    let scales = Scales::earth();
    let launch_mass_kg =
        launch_mass_kg.unwrap_or_else(|| m.model.ignition_mass_kg(0).unwrap_or(m.initial_mass_kg));
    let q_alpha = m.constraints.q_alpha_max_n_rad_m2;
    let accel = m.constraints.axial_accel_max_m_s2;
    let model = EndoModel::new(ModelParams {
        scales,
        atmosphere: Arc::new(Us76::new()),
        wind: Arc::new(Calm),
        earth_rotation_rad_s: omega,
        surface_radius_m: site.radius_m(),
        phases: vec![PhaseParams {
            engine,
            engine_count: count,
            solids: Vec::new(),
            aero,
            initial_mass_kg: launch_mass_kg,
            burn_time_s: None,
            throttle: 1.0,
            acceleration_limit_m_s2: accel,
        }],
        start_time_s: 0.0,
        q_alpha_limit_pa_rad: q_alpha,
    })?;
    let r_star = radius_m / scales.length_m();
    let v_star = speed_m_s / scales.speed_m_s();
    let (terminal, plane_normal): (Box<dyn TerminalConditions + Send + Sync>, _) = match raan_rad {
        None => (Box::new(FourConstraint::new(r_star, inclination_rad, gamma_rad, north)?), None),
        Some(raan) => {
            let h = dcm.apply(&orbit_normal_eci(inclination_rad, raan));
            (Box::new(FiveConstraint::new(r_star, h)?), Some(h))
        }
    };
    let pad = Vector3::new(site.radius_m(), 0.0, 0.0);
    let initial = match m.initial_state {
        StartSpec::OnPad { vertical_rise_s } => {
            ascent_endo::vertical_rise(&model, pad, 0.0, vertical_rise_s, RISE_STEP_S)?
        }
        _ => anyhow::bail!("{file}: the endo V&V missions start on the pad (OnPad)"),
    };
    Ok(EndoProblem {
        target_energy_nd: ascent_endo::target_energy_nd(r_star, v_star),
        model,
        terminal,
        r_star,
        v_star,
        inclination_rad,
        raan_rad,
        plane_normal,
        north,
        t_ep: dcm.matrix(),
        initial,
        surface_radius_m: site.radius_m(),
        q_alpha_limit_pa_rad: q_alpha,
        accel_limit_m_s2: accel,
        launch_mass_kg,
        dry_mass_kg: stage.dry_mass_kg(),
        exit_area_m2,
        plan_nodes: m.guidance.plan_nodes as usize,
    })
}

/// The §5.4 cold-start guess of the problem: [`ascent_endo::example::circular_guess`] with the
/// default downrange angle and p_r of [`ascent_endo::example::COLD_GUESS`].
pub fn cold_guess(p: &EndoProblem) -> VacuumGuess {
    let (d, pr) = ascent_endo::example::COLD_GUESS;
    ascent_endo::example::circular_guess(p.r_star, p.v_star, d, pr)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_endo::example as ex;
    use ascent_sim::config::load_mission_file;

    fn mission(name: &str) -> MissionConfig {
        let root = crate::vv::workspace_root();
        load_mission_file(&root.join(format!("fixtures/missions/endo/{name}.ron"))).unwrap()
    }

    /// `ascent_endo::example` (typed-in constants for the benches and unit tests) equals what
    /// the fixture files load to: one source of truth for the X-33 surrogate.
    #[test]
    fn example_model_matches_the_fixture_files() {
        let m = mission("x33-i51.6");
        let st = &m.model.stages()[0];
        assert_eq!(st.aero().unwrap(), &ex::x33_aero().unwrap());
        let g = &st.engines()[0];
        assert_eq!(g.count, ex::ENGINE_COUNT);
        assert_eq!(g.propulsion, Propulsion::Liquid(ex::x33_engine().unwrap()));
        assert_eq!(m.model.liftoff_mass_kg(), ex::LAUNCH_MASS_KG);
        assert_eq!(st.dry_mass_kg(), ex::DRY_MASS_KG);
        let site = ex::lc39b().unwrap();
        assert_eq!(m.site.site.radius_m(), site.radius_m());
        assert_eq!(m.constraints.q_alpha_max_n_rad_m2, Some(ex::Q_ALPHA_LIMIT_PA_RAD));
        assert_eq!(m.constraints.axial_accel_max_m_s2, Some(ex::ACCEL_LIMIT_M_S2));
        // The same initial state from both paths.
        let p = endo_problem(&m).unwrap();
        let e = ex::x33_initial_state(&ex::x33_surrogate(ex::X33Mission::I51_6).unwrap()).unwrap();
        assert!((p.initial.position_m - e.position_m).norm() < 1e-9);
        assert!((p.initial.velocity_m_s - e.velocity_m_s).norm() < 1e-9);
        assert!((p.r_star - ex::r_star()).abs() < 1e-15);
    }

    /// The open-loop problem of Table 1 and the closed-loop setup of Tables 2–3 (and of
    /// `ascent plan`/`fly`) agree on everything they share, for the three §6.2 missions.
    #[test]
    fn problem_agrees_with_the_closed_loop_setup() {
        for name in ["x33-i51.6", "x33-i28.5", "x33-i51.6-raan-104"] {
            let m = mission(name);
            let p = endo_problem(&m).unwrap();
            let s = ascent_sim::setup::endo::endo_setup(&m, None).unwrap();
            assert_eq!(s.target_energy_nd, p.target_energy_nd, "{name}: J*");
            let l = s.scales.length_m();
            assert!((s.target_radius_m / l - p.r_star).abs() < 1e-15, "{name}: r*");
            assert!((s.dcm_p_eci.matrix() - p.t_ep).norm() < 1e-15, "{name}: T_EP");
            assert!((s.north_p - p.north).norm() < 1e-15, "{name}: 1_N");
            assert_eq!(s.surface_radius_m, p.surface_radius_m, "{name}: altitude sphere");
            assert_eq!(s.q_alpha_limit_pa_rad, p.q_alpha_limit_pa_rad, "{name}: |qα| limit");
            assert_eq!(s.plan_nodes, p.plan_nodes, "{name}: plan nodes");
            let phase = &s.phase;
            assert_eq!(phase.acceleration_limit_m_s2, p.accel_limit_m_s2, "{name}: 4 g");
            assert_eq!(phase.throttle, 1.0, "{name}: throttle");
            assert_eq!(phase.burn_time_s, None, "{name}: burn time");
            let st = &m.model.stages()[0];
            assert_eq!(&phase.aero, st.aero().unwrap(), "{name}: aero");
            let exit = phase.engine.nozzle_exit_area_m2() * f64::from(phase.engine_count);
            assert_eq!(exit, p.exit_area_m2, "{name}: exit area");
            // Same dynamics: the guidance model at lift-off equals the problem's model on
            // the mass schedule.
            let model = s.model(0.0, p.launch_mass_kg).unwrap();
            for t in [0.0, 100.0, 300.0] {
                let a = model.phases()[0].mass_and_throttle(t);
                let b = p.model.phases()[0].mass_and_throttle(t);
                assert_eq!(a, b, "{name}: mass schedule at {t} s");
            }
        }
    }
}
