//! Mission files (`fixtures/missions/**.ron`): the [`MissionDto`] file format and its validated
//! form [`MissionConfig`], which holds the loaded vehicle and launch site and everything the
//! `plan`, `fly` and `mc` commands need.

use serde::Deserialize;

use ascent_frames::launch::OrbitBranch;
use ascent_models::vehicle::{Stage, Vehicle, VehicleParams};

use super::earth::{EarthDto, EarthOrigin, EarthSettings, earth_from_dto};
use super::error::ConfigError;
use super::initial::{InitialState, InitialStateDto, initial_state};
use super::limits::MAX_MASS_KG;
use super::monte_carlo::{MonteCarloDto, MonteCarloSettings, monte_carlo};
use super::settings::{
    AtmosphereDto, AtmosphereSettings, AttitudeDto, AttitudeSettings, ConstraintsDto, GuidanceDto,
    GuidanceSettings, PathConstraints, PhaseSettings, PhasesDto, WindSelection, WindsDto,
    atmosphere, attitude, constraints, guidance, phases, winds,
};
use super::site::{SiteConfig, load_site};
use super::source::Source;
use super::source::{limit_text, value_text};
use super::target::{TargetDto, TargetSpec, target_from_dto};
use super::vehicle::{VehicleConfig, check_burn_time, load_vehicle, referenced};

/// Which branch of the launch-azimuth formula (§3.2 eq. (1)) a mission uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum BranchDto {
    /// Northbound crossing of the site latitude (the default).
    Ascending,
    /// Southbound crossing.
    Descending,
}

/// A mission file as written. Field-by-field documentation: `docs/mission-format.md`.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename = "Mission", deny_unknown_fields)]
pub struct MissionDto {
    /// File format version, must be 1.
    pub schema: u32,
    /// Short name.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from.
    pub provenance: String,
    /// Vehicle file, relative to this file.
    pub vehicle: String,
    /// Launch-site file, relative to this file.
    pub launch_site: String,
    /// The Earth's constants (default: the site file's block, else WGS-84; `config::earth`).
    #[serde(default)]
    pub earth: Option<EarthDto>,
    /// Earth rotation angle (Greenwich meridian from ECI X) at lift-off, deg; default 0
    /// (ECI X through Greenwich at lift-off, §3.1).
    #[serde(default)]
    pub earth_rotation_angle_at_liftoff_deg: Option<f64>,
    /// Launch-azimuth branch, default Ascending.
    #[serde(default)]
    pub launch_branch: Option<BranchDto>,
    /// Initial state.
    pub initial_state: InitialStateDto,
    /// Total initial mass, kg, replacing the vehicle's stacked mass (difference taken from the
    /// last stage's propellant).
    #[serde(default)]
    pub initial_mass_kg: Option<f64>,
    /// The target.
    pub target: TargetDto,
    /// Guidance settings.
    #[serde(default)]
    pub guidance: Option<GuidanceDto>,
    /// Path constraints.
    #[serde(default)]
    pub constraints: Option<ConstraintsDto>,
    /// Phase split.
    pub phases: PhasesDto,
    /// Winds.
    #[serde(default)]
    pub winds: Option<WindsDto>,
    /// Atmosphere.
    #[serde(default)]
    pub atmosphere: Option<AtmosphereDto>,
    /// Monte Carlo block.
    #[serde(default)]
    pub monte_carlo: Option<MonteCarloDto>,
    /// Attitude (body-frame roll convention).
    #[serde(default)]
    pub attitude: Option<AttitudeDto>,
    /// Whether the last stage's propellant load bounds its burn (default true). The exo V&V
    /// cases set false: "the X-37's propellant load does not bound the burn" (exo-test-state.md).
    #[serde(default)]
    pub enforce_last_stage_propellant: Option<bool>,
}

/// A validated mission with its vehicle and launch site loaded.
#[derive(Debug, Clone)]
pub struct MissionConfig {
    /// Short name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Provenance.
    pub provenance: String,
    /// The mission file.
    pub file: std::path::PathBuf,
    /// The vehicle as its file describes it.
    pub vehicle: VehicleConfig,
    /// The vehicle this mission flies: the file's vehicle with the mass override applied to
    /// the last stage's propellant and its propellant limit per
    /// `enforce_last_stage_propellant`.
    pub model: Vehicle,
    /// The launch site, placed on [`MissionConfig::earth`].
    pub site: SiteConfig,
    /// The Earth every part of the mission uses: guidance scales and ω̄_E, simulator gravity
    /// and geodesy, target altitudes, initial state and printed elements.
    pub earth: EarthSettings,
    /// Earth rotation angle at lift-off, rad.
    pub earth_rotation_angle_at_liftoff_rad: f64,
    /// Launch-azimuth branch.
    pub launch_branch: OrbitBranch,
    /// Initial state.
    pub initial_state: InitialState,
    /// Total initial mass, kg (override or the vehicle's stacked mass).
    pub initial_mass_kg: f64,
    /// Whether `initial_mass_kg` came from an override.
    pub initial_mass_overridden: bool,
    /// Target.
    pub target: TargetSpec,
    /// Guidance settings.
    pub guidance: GuidanceSettings,
    /// Path constraints.
    pub constraints: PathConstraints,
    /// Phase split.
    pub phases: PhaseSettings,
    /// Winds.
    pub winds: WindSelection,
    /// Atmosphere.
    pub atmosphere: AtmosphereSettings,
    /// Monte Carlo settings, if any.
    pub monte_carlo: Option<MonteCarloSettings>,
    /// Attitude settings (the recorded body frame's roll convention).
    pub attitude: AttitudeSettings,
    /// Whether the last stage's propellant bounds its burn.
    pub enforce_last_stage_propellant: bool,
    /// Fields the mission file left to defaults, as `field = value (why)`.
    pub defaults: Vec<String>,
}

/// Loads and validates a mission file, its vehicle (with aero tables) and its launch site.
pub fn load_mission(src: &Source) -> Result<MissionConfig, ConfigError> {
    let dto: MissionDto = src.parse()?;
    let mut defaults = Vec::new();
    let vehicle = referenced(src, "vehicle", &dto.vehicle, load_vehicle)?;
    let mut site = referenced(src, "launch_site", &dto.launch_site, load_site)?;
    let earth = match &dto.earth {
        Some(e) => {
            let earth = earth_from_dto(src, "earth", e, EarthOrigin::Mission, &mut defaults)?;
            site.site = site.on(&earth.earth).map_err(|source| ConfigError::Frame {
                site: src.site("earth"),
                field: "earth".into(),
                source,
            })?;
            earth
        }
        None => {
            if site.earth.origin == EarthOrigin::Default {
                defaults.push("earth = WGS-84, central gravity in the simulator".into());
            }
            site.earth
        }
    };
    let era = match dto.earth_rotation_angle_at_liftoff_deg {
        Some(v) => src
            .within("earth_rotation_angle_at_liftoff_deg", v, -360.0, 360.0, " deg")?
            .to_radians(),
        None => {
            defaults.push(
                "earth_rotation_angle_at_liftoff_deg = 0 (ECI X through Greenwich at lift-off)"
                    .into(),
            );
            0.0
        }
    };
    let launch_branch = match dto.launch_branch {
        Some(BranchDto::Ascending) => OrbitBranch::Ascending,
        Some(BranchDto::Descending) => OrbitBranch::Descending,
        None => {
            defaults.push("launch_branch = Ascending".into());
            OrbitBranch::Ascending
        }
    };
    let init = initial_state(src, &dto.initial_state, &earth.earth)?;
    let stacked = vehicle.model.liftoff_mass_kg();
    let last_prop = vehicle.model.stages().last().map_or(0.0, |s| s.propellant_mass_kg());
    let (initial_mass_kg, initial_mass_overridden) = match dto.initial_mass_kg {
        None => {
            defaults.push(format!("initial_mass_kg = {stacked:.2} (the vehicle's stacked mass)"));
            (stacked, false)
        }
        Some(m) => {
            let lo = stacked - last_prop;
            if !(m.is_finite() && m > lo && m <= MAX_MASS_KG) {
                return Err(src.invalid(
                    "initial_mass_kg",
                    value_text(m),
                    format!(
                        "> {lo:.2} kg (the stack without last-stage propellant; the \
                         difference from {stacked:.2} kg is taken from that propellant) and \
                         <= {} kg",
                        limit_text(MAX_MASS_KG)
                    ),
                ));
            }
            (m, true)
        }
    };
    let target = target_from_dto(src, "target", &dto.target, &earth.earth, &mut defaults)?;
    let guidance = guidance(src, dto.guidance.as_ref(), &mut defaults)?;
    let constraints = constraints(src, dto.constraints.as_ref(), vehicle.g0_m_s2, &mut defaults)?;
    let phases = phases(src, &dto.phases, vehicle.n_stages(), &mut defaults)?;
    let winds = winds(src, dto.winds.as_ref(), &mut defaults)?;
    let atmosphere = atmosphere(src, dto.atmosphere.as_ref(), &mut defaults)?;
    let monte_carlo =
        dto.monte_carlo.as_ref().map(|m| monte_carlo(src, m, vehicle.n_stages())).transpose()?;
    let attitude = attitude(dto.attitude.as_ref(), &mut defaults);
    if matches!(winds, WindSelection::RandomFromLibrary { .. }) && monte_carlo.is_none() {
        return Err(src.invalid(
            "winds",
            "RandomFromLibrary",
            "RandomFromLibrary only together with a monte_carlo block (use LibraryPair)",
        ));
    }
    let enforce = dto.enforce_last_stage_propellant.unwrap_or_else(|| {
        defaults.push("enforce_last_stage_propellant = true".into());
        true
    });
    let model = effective_vehicle(src, &vehicle.model, initial_mass_kg - stacked, enforce)?;
    if let Some(last) = model.stages().last() {
        check_burn_time(src, "initial_mass_kg", last).map_err(|e| match e {
            ConfigError::Invalid { site, value, allowed, .. } => ConfigError::Invalid {
                site,
                field: "initial_mass_kg".into(),
                value: format!(
                    "{} (the last stage's load becomes {value})",
                    value_text(initial_mass_kg)
                ),
                allowed,
            },
            other => other,
        })?;
    }
    Ok(MissionConfig {
        name: dto.name,
        description: dto.description,
        provenance: dto.provenance,
        file: src.path.clone(),
        vehicle,
        model,
        site,
        earth,
        earth_rotation_angle_at_liftoff_rad: era,
        launch_branch,
        initial_state: init,
        initial_mass_kg,
        initial_mass_overridden,
        target,
        guidance,
        constraints,
        phases,
        winds,
        atmosphere,
        monte_carlo,
        attitude,
        enforce_last_stage_propellant: enforce,
        defaults,
    })
}

/// The vehicle flown by the mission: `extra_propellant_kg` added to the last stage's load and
/// its propellant limit set to `enforce`.
fn effective_vehicle(
    src: &Source,
    vehicle: &Vehicle,
    extra_propellant_kg: f64,
    enforce: bool,
) -> Result<Vehicle, ConfigError> {
    if extra_propellant_kg == 0.0 && enforce {
        return Ok(vehicle.clone());
    }
    let mut params: VehicleParams = vehicle.params().clone();
    if let Some(last) = params.stages.last_mut() {
        let mut sp = last.params().clone();
        sp.propellant_mass_kg += extra_propellant_kg;
        sp.propellant_limit_enforced = enforce;
        *last = src.model("initial_mass_kg", Stage::new(sp))?;
    }
    src.model("initial_mass_kg", Vehicle::new(params))
}

impl MissionConfig {
    /// Earth rotation angle between the ECI X axis and Greenwich `t_since_launch_s` after
    /// lift-off, rad: θ₀ + ω_E t (§3.1; θ₀ = `earth_rotation_angle_at_liftoff_deg`).
    pub fn earth_rotation_angle_rad(&self, t_since_launch_s: f64) -> f64 {
        self.earth_rotation_angle_at_liftoff_rad
            + self.earth.earth.rotation_rate_rad_s * t_since_launch_s
    }

    /// The initial state in ECI and its time since lift-off, s. `OnPad` gives the pad state at
    /// lift-off (t = 0, at rest on the rotating Earth); the vertical rise is flown by the
    /// simulator. A spherical state's longitude is Earth-fixed (rotated by θ₀ + ω_E t).
    pub fn initial_eci_state(
        &self,
    ) -> Result<(ascent_frames::CartesianState, f64), ascent_frames::FrameError> {
        use ascent_frames::spherical::{SphericalState, inertial_spherical_to_eci};
        let earth = &self.earth.earth;
        match self.initial_state {
            InitialState::OnPad { .. } => {
                let rot = ascent_frames::geodesy::dcm_eci_ecef_from_angle(
                    self.earth_rotation_angle_rad(0.0),
                );
                let r = rot.apply(&self.site.site.position_ecef_m());
                let v = earth.rotation_eci_rad_s().cross(&r);
                Ok((ascent_frames::CartesianState { r_m: r, v_m_s: v }, 0.0))
            }
            InitialState::Eci { r_eci_m, v_eci_m_s, time_since_launch_s } => Ok((
                ascent_frames::CartesianState { r_m: r_eci_m, v_m_s: v_eci_m_s },
                time_since_launch_s,
            )),
            InitialState::Spherical {
                altitude_m,
                speed_m_s,
                flight_path_angle_rad,
                azimuth_rad,
                latitude_rad,
                longitude_rad,
                time_since_launch_s,
                velocity,
            } => {
                let angle = self.earth_rotation_angle_rad(time_since_launch_s);
                let mut s = SphericalState {
                    radius_m: earth.equatorial_radius_m + altitude_m,
                    speed_m_s,
                    flight_path_angle_rad,
                    azimuth_rad: azimuth_rad.rem_euclid(std::f64::consts::TAU),
                    geocentric_latitude_rad: latitude_rad,
                    longitude_rad,
                };
                let state = match velocity {
                    super::initial::VelocityFrame::Inertial => {
                        s.longitude_rad += angle;
                        inertial_spherical_to_eci(&s)?
                    }
                    super::initial::VelocityFrame::EarthRelative => {
                        earth.earth_relative_spherical_to_eci(&s, angle)?
                    }
                };
                Ok((state, time_since_launch_s))
            }
        }
    }
}
