//! # Mission → endo-atmospheric guidance problem
//!
//! Turns a validated endo-atmospheric mission (`phases.endo_exo_switch: EndoOnly`, an on-pad
//! start) into what the atmospheric optimal guidance (`ascent-endo`, report §4–6) needs every
//! cycle ([`EndoSetup`]):
//! - the launch frames: the site at its inertial longitude at lift-off and the launch azimuth of
//!   the target inclination (§3.2 eq. (1)); the solver works in the launch plumbline frame
//!   (§3.2: X up along the geocentric radial, Z down-range), related to the simulator's ECI by
//!   the constant T_EP (§3.5 eq. (3)), since the ECI frame is frozen at lift-off;
//! - the vehicle as one [`PhaseParams`] (single-stage vehicles with one liquid engine group: the
//!   X-33 class of §6): vacuum thrust, I_sp and exit area of the group, its aerodynamics, the
//!   prescribed throttle η_prb (the engine's nominal setting) and the T ≤ a_max limit (§6.2
//!   eq. (17), mission `constraints.axial_acceleration_max`), rebuilt at every cycle from the
//!   current mass ([`EndoSetup::model`]) because the q feedback makes the flown mass differ
//!   from the prescribed schedule;
//! - the atmosphere ([`mission_atmosphere`]: US-76 or the isothermal exponential model, the
//!   same in the guidance and the simulator), the Earth rate in the plumbline frame, the Q_α limit (§6.2 eq. (16)
//!   without wind, §6.3 eq. (19) with wind: `q_alpha_max_n_rad_m2` /
//!   `q_alpha_max_with_winds_n_rad_m2`), and the wind the guidance is **told** (the `guidance`
//!   profile of the flown pair resampled every [`GUIDANCE_WIND_STEP_M`], or calm); the vehicle
//!   flies the pair's `actual` profile ([`EndoSetup::actual_wind`]);
//! - the terminal set from the target: `EndoFour` → [`FourConstraint`] (r*, i*, γ*),
//!   `EndoFive` → [`FiveConstraint`] (r*, 1_h), and the target energy J* = 1/r* − V*²/2 of the
//!   final-time secant (§6.1 eqs. (1), (8));
//! - the closed-loop throttle law ([`ThrottleLaw`]: eq. (42) and the q ≤ q_max feedback of
//!   eqs. (49)–(52) with the mission's `q_max_pa` and δ = `throttle_feedback_delta_s`);
//! - the cold-start guess of §5.4 ([`EndoSetup::vacuum_guess`]).
//!
//! The same construction is the atmospheric part of a linked mission (`AtStageBurnout`,
//! [`super::linked`]): there the vehicle phase is stage 0 and the terminal set is the insertion
//! target stated as `EndoFour` / `EndoFive` for the cold start; the linked set-up adds one
//! phase per stage ([`super::linked::LinkedSetup::model`]). [`mission_kind`] tells the three
//! mission kinds apart.
//!
//! ## Altitude
//! The solver measures altitude over a sphere of the launch site's geocentric radius (§4.4);
//! the simulator flies the endo and the linked missions with the same spherical altitude
//! ([`crate::flight::AltitudeModel::Spherical`], [`EndoSetup::surface_radius_m`]), so the
//! guidance's and the flown atmosphere agree (the report's spherical Earth). The recorded
//! `geodetic_alt_m` stays geodetic.
//!
//! ## What is supported
//! An `EndoOnly` mission with an `OnPad(vertical_rise_s)` start at a site and inclination with a
//! launch azimuth, a single-stage vehicle with exactly one liquid engine group (any `count`) and
//! an aerodynamic table, US-76 or the exponential atmosphere, an `EndoFour` or `EndoFive` target, and any of the path limits
//! above; calm or a library wind pair. Gravity is inverse-square in the guidance and in the
//! flight (`crate::run::fly` refuses J2 for these missions).
//!
//! ## What is not supported (a [`SetupError`] says so)
//! - Multi-stage vehicles: the endo-only closed loop rebuilds one phase at the current mass every
//!   cycle ([`EndoSetup::model`]). A staged vehicle through the atmosphere flies as a linked
//!   mission, which models every stage up to the junction as a phase ([`super::linked`]).
//! - Several engine groups, solid motors, strap-on boosters, timed jettisons, a stage without
//!   aerodynamic data.
//! - Starts other than `OnPad`, a site and inclination without a launch azimuth.
//! - Targets other than `EndoFour` / `EndoFive` (a linked mission takes the §9 modes).

use std::path::PathBuf;
use std::sync::Arc;

use ascent_endo::{
    Calm, EndoError, EndoModel, FinalTimeOptions, InitialState as InitialStateP, MeshGrading,
    ModelParams, PhaseParams, ProfileWind, Solution, Start, VacuumGuess, WindField,
    solve_free_final_time, target_energy_nd,
};
use ascent_frames::launch::{north_pole_in, orbit_normal_eci};
use ascent_frames::{Dcm, Eci, Plumbline, Scales};
use ascent_models::atmosphere::{Atmosphere, ExponentialAtmosphere, Us76};
use ascent_models::propulsion::Propulsion;
use ascent_models::wind::{WindPair, WindProfile};
use ascent_modes::{FiveConstraint, FourConstraint, TerminalConditions};
use nalgebra::Vector3;

use super::SetupError;
use crate::config::settings::{AtmosphereModelDto, SwitchDto};
use crate::config::{InitialState, MissionConfig, TargetSpec};
use crate::flight::{LaunchFrames, QFeedback, ThrottleLaw};

/// Endo terminal conditions (non-dimensional, plumbline frame).
pub type EndoTerminal = Box<dyn TerminalConditions + Send + Sync>;

/// Down-range angle of the §5.4 cold-start guess's final point, rad (≈ 960 km; the §6.2
/// missions insert ≈ 800–1000 km down-range). Only the starting point of the vacuum solve.
pub const GUESS_DOWNRANGE_RAD: f64 = 0.15;

/// Constant p_r of the cold-start guess along the final local vertical (nd): a linear-tangent
/// primer p_V(t) = p_V(t_f) + p_r (t_f − t) that pitches the thrust up early (§5.4 allows any
/// guess; this one converges the ε = 0 problem in the unit tests of `ascent-endo`).
pub const GUESS_PRIMER_RATE: f64 = 2.0;

/// The closed-loop solver presets of `ascent-endo` (tolerances, the cold t_f retry list
/// from [`EndoSetup::burnout_time_s`], the graded closed-loop mesh), used by every solve here.
pub use ascent_endo::presets::{
    CLOSED_LOOP_MESH_GRADING, COLD_FINAL_TIME_OFFSETS_S, ENERGY_TOLERANCE_ND, NEWTON_ACCEPTABLE_ND,
    NEWTON_TOLERANCE_ND,
};

/// The mesh of one solve: the number of intervals and the node density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshSpec {
    /// Intervals M.
    pub n_intervals: usize,
    /// Node density (`None`: uniform per phase piece, the report's mesh).
    pub grading: Option<MeshGrading>,
}

impl MeshSpec {
    /// `n_intervals` uniform intervals (per phase piece).
    pub fn uniform(n_intervals: usize) -> Self {
        Self { n_intervals, grading: None }
    }
}

/// The wind pair flown by an endo mission: the profile told to the guidance and the one the
/// vehicle flies through (report §6.3).
#[derive(Debug, Clone, PartialEq)]
pub struct FlownWind {
    /// Library index of the pair.
    pub index: usize,
    /// The pair.
    pub pair: WindPair,
}

/// Everything the endo guidance and the simulator need from an endo mission (module doc).
pub struct EndoSetup {
    /// Mission file (for messages).
    pub file: PathBuf,
    /// The launch frames (site at lift-off, azimuth): T_EP.
    pub frames: LaunchFrames,
    /// ECI → plumbline, T_EP (§3.5 eq. (3)).
    pub dcm_p_eci: Dcm<Plumbline, Eci>,
    /// The vehicle phase (its `initial_mass_kg` is replaced by the current mass each cycle).
    pub phase: PhaseParams,
    /// The atmosphere the guidance models.
    pub atmosphere: Arc<dyn Atmosphere>,
    /// The wind the guidance is told (plumbline frame).
    pub guidance_wind: Arc<dyn WindField>,
    /// The wind pair flown (`None`: calm).
    pub wind: Option<FlownWind>,
    /// Earth rotation vector in the plumbline frame, rad/s.
    pub earth_rotation_p_rad_s: Vector3<f64>,
    /// North pole 1_N in the plumbline frame.
    pub north_p: Vector3<f64>,
    /// Radius of the altitude reference sphere (the site's geocentric radius), m.
    pub surface_radius_m: f64,
    /// |qα| limit of the guidance, Pa·rad (without or with wind, module doc).
    pub q_alpha_limit_pa_rad: Option<f64>,
    /// Terminal conditions (nd, plumbline).
    pub terminal: EndoTerminal,
    /// Target energy J* (nd, §6.1 eq. (1)).
    pub target_energy_nd: f64,
    /// Target radius r*, m.
    pub target_radius_m: f64,
    /// Vertical rise from the pad before the guidance takes over, s.
    pub vertical_rise_s: f64,
    /// The simulator's throttle law (acceleration limit, q feedback).
    pub throttle_law: ThrottleLaw,
    /// Nodes M of the closed-loop solves (`guidance.nodes`).
    pub nodes: usize,
    /// Nodes of the open-loop plan (`guidance.plan_nodes`).
    pub plan_nodes: usize,
    /// Node density of the closed-loop solves ([`CLOSED_LOOP_MESH_GRADING`]; `None`: uniform).
    pub closed_loop_grading: Option<MeshGrading>,
    /// Pad state at lift-off (ECI), m.
    pub r_eci_m: Vector3<f64>,
    /// Pad velocity at lift-off (ECI, ω_E × r), m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Lift-off mass, kg.
    pub mass_kg: f64,
    /// Scales (§4.4, μ = 1).
    pub scales: Scales,
}

impl std::fmt::Debug for EndoSetup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EndoSetup")
            .field("file", &self.file)
            .field("frames", &self.frames)
            .field("q_alpha_limit_pa_rad", &self.q_alpha_limit_pa_rad)
            .field("target_radius_m", &self.target_radius_m)
            .field("vertical_rise_s", &self.vertical_rise_s)
            .field("throttle_law", &self.throttle_law)
            .field("nodes", &self.nodes)
            .field("wind", &self.wind.as_ref().map(|w| w.index))
            .finish_non_exhaustive()
    }
}

impl EndoSetup {
    /// The guidance model from mission time `t_s` with the current mass `mass_kg`.
    ///
    /// # Errors
    /// [`EndoError::InvalidParameter`] for a non-positive or non-finite mass or time.
    pub fn model(&self, t_s: f64, mass_kg: f64) -> Result<EndoModel, EndoError> {
        EndoModel::new(ModelParams {
            scales: self.scales,
            atmosphere: self.atmosphere.clone(),
            wind: self.guidance_wind.clone(),
            earth_rotation_rad_s: self.earth_rotation_p_rad_s,
            surface_radius_m: self.surface_radius_m,
            phases: vec![PhaseParams { initial_mass_kg: mass_kg, ..self.phase.clone() }],
            start_time_s: t_s,
            q_alpha_limit_pa_rad: self.q_alpha_limit_pa_rad,
        })
    }

    /// The §5.4 cold-start guess: the final point on the target sphere [`GUESS_DOWNRANGE_RAD`]
    /// down the plumbline Z (azimuth) axis, horizontal at the circular speed there, p_V(t_f)
    /// along it and p_r = [`GUESS_PRIMER_RATE`] along the final vertical.
    pub fn vacuum_guess(&self) -> VacuumGuess {
        let sc = self.scales;
        let rs = self.target_radius_m / sc.length_m();
        let vs = 1.0 / rs.sqrt();
        let (s, c) = GUESS_DOWNRANGE_RAD.sin_cos();
        let up = Vector3::new(c, 0.0, s);
        let fwd = Vector3::new(-s, 0.0, c);
        VacuumGuess {
            final_position_m: up * self.target_radius_m,
            final_velocity_m_s: fwd * vs * sc.speed_m_s(),
            p_r: up * GUESS_PRIMER_RATE,
            p_v: fwd * vs,
        }
    }

    /// The final-time search options of every solve: the closed-loop preset of `ascent-endo`
    /// ([`ascent_endo::presets::closed_loop_final_time_options`]: [`NEWTON_TOLERANCE_ND`],
    /// [`NEWTON_ACCEPTABLE_ND`], [`ENERGY_TOLERANCE_ND`], the forward-AD Jacobian).
    pub fn final_time_options(&self, n_intervals: usize) -> FinalTimeOptions {
        ascent_endo::presets::closed_loop_final_time_options(n_intervals)
    }

    /// The mesh of the closed-loop solves with `n_intervals` intervals
    /// ([`Self::closed_loop_grading`]).
    pub fn closed_loop_mesh(&self, n_intervals: usize) -> MeshSpec {
        MeshSpec { n_intervals, grading: self.closed_loop_grading }
    }

    /// [`Self::final_time_options`] on the mesh `mesh`.
    fn options_on(&self, mesh: MeshSpec) -> FinalTimeOptions {
        let mut o = self.final_time_options(mesh.n_intervals);
        o.mesh_grading = mesh.grading;
        o
    }

    /// The solver's initial state (plumbline frame) from an ECI state at `t_s`.
    pub fn initial_state(
        &self,
        t_s: f64,
        r_eci_m: &Vector3<f64>,
        v_eci_m_s: &Vector3<f64>,
    ) -> InitialStateP {
        InitialStateP {
            time_s: t_s,
            position_m: self.dcm_p_eci.apply(r_eci_m),
            velocity_m_s: self.dcm_p_eci.apply(v_eci_m_s),
        }
    }

    /// The first guess of t_f for a cold start: the instant the prescribed schedule from mass
    /// `mass_kg` at `t_s` would have burned `propellant_kg` (the vehicle cannot fly longer), s
    /// since lift-off (capped at one hour of burn).
    pub fn burnout_time_s(&self, t_s: f64, mass_kg: f64, propellant_kg: f64) -> f64 {
        const MAX_BURN_S: f64 = 3600.0;
        let dry = mass_kg - propellant_kg.max(0.0);
        let Ok(model) = self.model(t_s, mass_kg) else { return t_s + MAX_BURN_S };
        let phase = &model.phases()[0];
        let (mut lo, mut hi) = (0.0_f64, MAX_BURN_S);
        if phase.mass_and_throttle(hi).0 > dry {
            return t_s + hi;
        }
        // Bisection to well below a millisecond.
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if phase.mass_and_throttle(mid).0 > dry { lo = mid } else { hi = mid }
        }
        t_s + lo
    }

    /// Cold solve (§5.4 guess, continuation, §6.1 secant) from an ECI state on `mesh`, t_f
    /// started at `tf_hint_s` (e.g. the last good solution's t_f, when a warm start has failed
    /// mid-flight), then at [`Self::burnout_time_s`] and the offsets
    /// [`COLD_FINAL_TIME_OFFSETS_S`] from it.
    ///
    /// # Errors
    /// The endo solver's error of the last attempt.
    pub fn solve_cold(
        &self,
        t_s: f64,
        r_eci_m: &Vector3<f64>,
        v_eci_m_s: &Vector3<f64>,
        mass_kg: f64,
        propellant_kg: f64,
        mesh: MeshSpec,
        tf_hint_s: Option<f64>,
    ) -> Result<Solution, EndoError> {
        let model = self.model(t_s, mass_kg)?;
        let init = self.initial_state(t_s, r_eci_m, v_eci_m_s);
        let guess = self.vacuum_guess();
        let tf = self.burnout_time_s(t_s, mass_kg, propellant_kg);
        let opts = self.options_on(mesh);
        let mut last = None;
        let guesses =
            tf_hint_s.into_iter().chain(COLD_FINAL_TIME_OFFSETS_S.iter().map(|dt| tf + dt));
        for tf_guess in guesses {
            if tf_guess <= t_s {
                continue;
            }
            match solve_free_final_time(
                &model,
                &init,
                &*self.terminal,
                self.target_energy_nd,
                tf_guess,
                Start::Cold(&guess),
                &opts,
            ) {
                Ok(s) => return Ok(s),
                Err(e) => last = Some(e),
            }
        }
        Err(last.unwrap_or(EndoError::InvalidParameter {
            name: "cold-start final-time guess (s)",
            value: tf,
            allowed: "after the current time",
        }))
    }

    /// Warm solve from `previous` (re-meshed onto `mesh` on [t_s, t_f], ε = 1, t_f from its
    /// t_f).
    ///
    /// # Errors
    /// The endo solver's error.
    pub fn solve_warm(
        &self,
        previous: &Solution,
        t_s: f64,
        r_eci_m: &Vector3<f64>,
        v_eci_m_s: &Vector3<f64>,
        mass_kg: f64,
        mesh: MeshSpec,
    ) -> Result<Solution, EndoError> {
        let model = self.model(t_s, mass_kg)?;
        let init = self.initial_state(t_s, r_eci_m, v_eci_m_s);
        let opts = self.options_on(mesh);
        solve_free_final_time(
            &model,
            &init,
            &*self.terminal,
            self.target_energy_nd,
            previous.final_time_s(),
            Start::Warm(previous),
            &opts,
        )
    }

    /// The actual wind profile the vehicle flies through (`None`: calm).
    pub fn actual_wind(&self) -> Option<WindProfile> {
        self.wind.as_ref().map(|w| w.pair.actual.clone())
    }
}

/// Altitude step of the wind profile told to the guidance, m: the pair's smoothed `guidance`
/// profile resampled every kilometre (and at its top). The profile is C¹ (monotone cubic
/// Hermite) with second-derivative jumps at every grid point; the guidance's costate equations
/// use its gradient and its AD Jacobian neglects the second derivatives, so on the library's
/// 100 m grid Newton stalls and J(t_f) is too rough for the §6.1 secant (measured on pair 0:
/// most warm cycles failed). The smoothed profile has no content below ≈ 3 km wavelength
/// (`smoothing_pass_wavelength_m`), so a 1 km sampling keeps it.
pub const GUIDANCE_WIND_STEP_M: f64 = 1000.0;

/// `profile` resampled every `step_m` from its first to its last altitude.
pub(crate) fn resample(
    profile: &WindProfile,
    step_m: f64,
) -> Result<WindProfile, ascent_models::ModelError> {
    let Some(&lo) = profile.alt_m().first() else { return Ok(profile.clone()) };
    let hi = profile.top_alt_m();
    let mut grid = Vec::new();
    let mut h = lo;
    while h < hi - 1e-6 {
        grid.push(h);
        h += step_m;
    }
    grid.push(hi);
    let (mut east, mut north) = (Vec::with_capacity(grid.len()), Vec::with_capacity(grid.len()));
    for &h in &grid {
        let w = profile.at_alt(h);
        east.push(w.east_m_s);
        north.push(w.north_m_s);
    }
    WindProfile::from_east_north(grid, east, north)
}

/// Which guidance phases fly a mission (from its phase split).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MissionKind {
    /// `ExoOnly`: the exo guidance alone (report §11).
    ExoOnly,
    /// `EndoOnly`: the vertical rise, then the endo guidance to insertion (§6).
    EndoOnly,
    /// The vertical rise, then an atmospheric phase linked to an exo phase (§10, §12): the
    /// linked guidance to the junction τ₁, the exo guidance after it ([`super::linked`]).
    Linked,
}

/// Which guidance phases fly `mission`.
pub fn mission_kind(mission: &MissionConfig) -> MissionKind {
    match mission.phases.endo_exo_switch {
        SwitchDto::EndoOnly => MissionKind::EndoOnly,
        SwitchDto::ExoOnly => MissionKind::ExoOnly,
        _ => MissionKind::Linked,
    }
}

/// The atmosphere of a mission (`atmosphere.model`), the one the guidance models and the
/// simulator flies: US-76 (the report's, §12.2.1), or the isothermal exponential model
/// ρ = ρ₀ e^(−h/H) with the hydrostatically consistent p₀ = ρ₀g₀H and the constant speed of
/// sound √(γg₀H), γ = 1.4 ([`ExponentialAtmosphere::isothermal`]).
///
/// # Errors
/// [`SetupError::Endo`] for parameters the model rejects (the mission loader bounds them
/// first).
pub fn mission_atmosphere(mission: &MissionConfig) -> Result<Arc<dyn Atmosphere>, SetupError> {
    Ok(match mission.atmosphere.model {
        AtmosphereModelDto::Us76 => Arc::new(Us76::new()),
        AtmosphereModelDto::Exponential { density_sea_level_kg_m3, scale_height_m } => Arc::new(
            ExponentialAtmosphere::isothermal(density_sea_level_kg_m3, scale_height_m).map_err(
                |e| SetupError::Endo {
                    file: mission.file.clone(),
                    message: format!("atmosphere.model: {e}"),
                },
            )?,
        ),
    })
}

/// Whether a mission flies through the atmosphere (endo only or linked): winds, the
/// attitude law and the endo mesh apply to it.
pub fn has_atmosphere(mission: &MissionConfig) -> bool {
    mission_kind(mission) != MissionKind::ExoOnly
}

/// Whether a mission is flown by the endo guidance (an `EndoOnly` phase split).
pub fn is_endo_mission(mission: &MissionConfig) -> bool {
    mission_kind(mission) == MissionKind::EndoOnly
}

/// Builds the endo guidance problem of an endo-atmospheric mission (module doc). `wind` is the
/// pair to fly (the caller resolves the mission's `winds` or a command-line override).
///
/// # Errors
/// [`SetupError`] naming the mission file for an unsupported phase split, start, vehicle or
/// target, and for a model the endo crate rejects.
pub fn endo_setup(
    mission: &MissionConfig,
    wind: Option<FlownWind>,
) -> Result<EndoSetup, SetupError> {
    let file = mission.file.clone();
    if !is_endo_mission(mission) {
        return Err(SetupError::EndoUnsupported {
            file,
            what: format!(
                "phases.endo_exo_switch = {:?} (the endo guidance alone flies EndoOnly \
                 missions; a linked mission is set up by `setup::linked_setup`)",
                mission.phases.endo_exo_switch
            ),
        });
    }
    let phase = endo_phase(mission)?;
    endo_setup_with(mission, wind, phase, None)
}

/// The endo-atmospheric part of any mission with an on-pad start: [`endo_setup`] with the
/// vehicle phase `phase` (the first stage's) and, for a linked mission, the insertion target
/// stated as an endo terminal set by `endo_target` (`None`: the mission's `EndoFour` /
/// `EndoFive` target).
pub(crate) fn endo_setup_with(
    mission: &MissionConfig,
    wind: Option<FlownWind>,
    phase: PhaseParams,
    endo_target: Option<TargetSpec>,
) -> Result<EndoSetup, SetupError> {
    let file = mission.file.clone();
    let unsupported = |what: String| SetupError::EndoUnsupported { file: file.clone(), what };
    let InitialState::OnPad { vertical_rise_s } = mission.initial_state else {
        return Err(unsupported("an initial state other than OnPad".into()));
    };
    let atmosphere = mission_atmosphere(mission)?;
    let frames = crate::run::launch_frames(mission)
        .ok_or_else(|| unsupported("a launch site/inclination without a launch azimuth".into()))?;
    let dcm_p_eci = frames.dcm_p_eci();
    let scales = mission.earth.earth.scales();
    let north_p = north_pole_in(&dcm_p_eci);
    let surface_radius_m = frames.site.radius_m();
    let target_err = |source| SetupError::Target {
        file: file.clone(),
        mode: mission.target.mode_name(),
        source,
    };
    let l = scales.length_m();
    let (terminal, radius_m, speed_m_s): (EndoTerminal, f64, f64) = match endo_target
        .unwrap_or(mission.target)
    {
        TargetSpec::EndoFour { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad } => (
            Box::new(
                FourConstraint::new(radius_m / l, inclination_rad, flight_path_angle_rad, north_p)
                    .map_err(target_err)?,
            ),
            radius_m,
            speed_m_s,
        ),
        TargetSpec::EndoFive { radius_m, speed_m_s, inclination_rad, raan_rad } => {
            let h = dcm_p_eci.apply(&orbit_normal_eci(inclination_rad, raan_rad));
            (
                Box::new(FiveConstraint::new(radius_m / l, h).map_err(target_err)?),
                radius_m,
                speed_m_s,
            )
        }
        _ => {
            return Err(SetupError::UnsupportedTarget {
                file: file.clone(),
                mode: mission.target.mode_name(),
                what: "the endo guidance flies EndoFour and EndoFive targets (§6.1)".into(),
            });
        }
    };
    let target_energy_nd = target_energy_nd(radius_m / l, speed_m_s / scales.speed_m_s());
    let guidance_wind: Arc<dyn WindField> = match &wind {
        Some(w) => Arc::new(ProfileWind {
            profile: resample(&w.pair.guidance, GUIDANCE_WIND_STEP_M)
                .map_err(|e| SetupError::Endo { file: file.clone(), message: e.to_string() })?,
            pole_unit: north_p,
            surface_radius_m,
        }),
        None => Arc::new(Calm),
    };
    let c = &mission.constraints;
    let q_alpha_limit_pa_rad = if wind.is_some() {
        c.q_alpha_max_with_winds_n_rad_m2.or(c.q_alpha_max_n_rad_m2)
    } else {
        c.q_alpha_max_n_rad_m2
    };
    let throttle_law = ThrottleLaw {
        prescribed: phase.throttle,
        accel_limit_m_s2: phase.acceleration_limit_m_s2,
        q_feedback: c
            .q_max_pa
            .map(|q_max_pa| QFeedback { q_max_pa, delta_s: c.throttle_feedback_delta_s }),
    };
    throttle_law.validate().map_err(|e| unsupported(format!("throttle law: {e}")))?;
    let (state, _) = mission
        .initial_eci_state()
        .map_err(|e| SetupError::InitialState { file: file.clone(), message: e.to_string() })?;
    let mass_kg = mission.model.ignition_mass_kg(0).unwrap_or(mission.initial_mass_kg);
    let setup = EndoSetup {
        file: file.clone(),
        frames,
        dcm_p_eci,
        phase,
        atmosphere,
        guidance_wind,
        wind,
        earth_rotation_p_rad_s: mission.earth.earth.rotation_in(&dcm_p_eci),
        north_p,
        surface_radius_m,
        q_alpha_limit_pa_rad,
        terminal,
        target_energy_nd,
        target_radius_m: radius_m,
        vertical_rise_s,
        throttle_law,
        nodes: mission.guidance.nodes as usize,
        plan_nodes: mission.guidance.plan_nodes as usize,
        closed_loop_grading: Some(CLOSED_LOOP_MESH_GRADING),
        r_eci_m: state.r_m,
        v_eci_m_s: state.v_m_s,
        mass_kg,
        scales,
    };
    // Validate the model once, at lift-off.
    setup.model(0.0, mass_kg).map_err(|e| SetupError::Endo { file, message: e.to_string() })?;
    Ok(setup)
}

/// The single phase of a single-stage, single-engine-group liquid vehicle (module doc).
fn endo_phase(mission: &MissionConfig) -> Result<PhaseParams, SetupError> {
    let file = &mission.file;
    let model = &mission.model;
    let stages = model.stages();
    let unsupported_stage = |k: usize, what: String| SetupError::EndoUnsupported {
        file: file.clone(),
        what: format!("stage {k} ({}): {what}", stages.get(k).map_or("-", |s| s.name())),
    };
    if stages.len() != 1 {
        return Err(unsupported_stage(
            0,
            format!(
                "a {}-stage vehicle (the closed-loop endo guidance flies one stage)",
                stages.len()
            ),
        ));
    }
    let stage = &stages[0];
    if !stage.boosters().is_empty() {
        return Err(unsupported_stage(0, "strap-on boosters".into()));
    }
    if !stage.jettisons().is_empty() {
        return Err(unsupported_stage(0, "a timed jettison".into()));
    }
    let [group] = stage.engines() else {
        return Err(unsupported_stage(
            0,
            format!("{} engine groups (one is supported)", stage.engines().len()),
        ));
    };
    let Propulsion::Liquid(engine) = &group.propulsion else {
        return Err(unsupported_stage(0, format!("the solid motor `{}`", group.name)));
    };
    let Some(aero) = stage.aero() else {
        return Err(unsupported_stage(0, "no aerodynamic data".into()));
    };
    Ok(PhaseParams {
        engine: engine.clone(),
        engine_count: group.count,
        solids: Vec::new(),
        aero: aero.clone(),
        initial_mass_kg: mission.initial_mass_kg,
        burn_time_s: None,
        throttle: engine.nominal_throttle(),
        acceleration_limit_m_s2: mission.constraints.axial_accel_max_m_s2,
    })
}
