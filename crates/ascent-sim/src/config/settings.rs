//! The settings blocks of a mission file — guidance, path constraints, phase split, winds,
//! atmosphere, attitude — as written ([`GuidanceDto`], [`ConstraintsDto`], [`PhasesDto`],
//! [`WindsDto`], [`AtmosphereDto`], [`AttitudeDto`]) and validated ([`GuidanceSettings`],
//! [`PathConstraints`], [`PhaseSettings`], [`WindSelection`], [`AtmosphereSettings`],
//! [`AttitudeSettings`]). Every default is cited.

use serde::Deserialize;

use super::error::ConfigError;
use super::limits::{MAX_Q_ALPHA_N_RAD_M2, MAX_Q_PA};
use super::source::{Source, join};

/// 1 psf·deg in N·rad/m²: 47.8803 Pa × 0.0174533 rad (report-notes.md, "psf-deg").
pub const PSF_DEG_IN_N_RAD_M2: f64 = 47.880_258_98 * std::f64::consts::PI / 180.0;

/// 1 psf in Pa.
pub const PSF_IN_PA: f64 = 47.880_258_98;

// ---------------------------------------------------------------- guidance

/// Guidance and integration settings as written. Every field has a default.
///
/// ```text
/// nodes: 5 to 1000, default 30 (closed-loop FD nodes, §6.3)
/// plan_nodes: 5 to 1000, default 100 (open-loop FD nodes, §6.2)
/// guidance_rate_hz: 0.01 to 100, default 1 (§6.3, §11, §12.2.1)
/// integration_rate_hz: 1 to 10000 and >= guidance_rate_hz, default 100 (§12.2.1)
/// residual_tolerance: 1e-14 to 1e-2 (non-dimensional, §4.4), default 1e-8
/// max_iterations: 1 to 1000, default 50
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceDto {
    /// Finite-difference nodes of the closed-loop guidance solution.
    #[serde(default)]
    pub nodes: Option<u32>,
    /// Nodes of the open-loop (`plan`) solution.
    #[serde(default)]
    pub plan_nodes: Option<u32>,
    /// Guidance update rate, Hz.
    #[serde(default)]
    pub guidance_rate_hz: Option<f64>,
    /// Trajectory integration rate, Hz.
    #[serde(default)]
    pub integration_rate_hz: Option<f64>,
    /// Convergence tolerance on the max-norm of the non-dimensional residual (§4.4 units).
    #[serde(default)]
    pub residual_tolerance: Option<f64>,
    /// Newton / shooting iteration cap per guidance call.
    #[serde(default)]
    pub max_iterations: Option<u32>,
}

/// Validated guidance settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceSettings {
    /// Closed-loop FD nodes.
    pub nodes: u32,
    /// Open-loop FD nodes.
    pub plan_nodes: u32,
    /// Guidance rate, Hz.
    pub guidance_rate_hz: f64,
    /// Integration rate, Hz.
    pub integration_rate_hz: f64,
    /// Non-dimensional residual tolerance.
    pub residual_tolerance: f64,
    /// Iteration cap.
    pub max_iterations: u32,
}

/// Closed-loop FD nodes default: "Thirty nodes were used in the FD guidance solution" (§6.3).
pub const DEFAULT_NODES: u32 = 30;
/// Open-loop FD nodes default: "100 nodes were used in FD solutions" (§6.2).
pub const DEFAULT_PLAN_NODES: u32 = 100;
/// Guidance rate default: FD called "once every second" (§6.3); 1 Hz (§11, §12.2.1).
pub const DEFAULT_GUIDANCE_RATE_HZ: f64 = 1.0;
/// Integration rate default: "trajectory simulation is performed at 100 HZ" (§12.2.1).
pub const DEFAULT_INTEGRATION_RATE_HZ: f64 = 100.0;
/// Residual tolerance default (our choice: well below the insertion accuracies of Table 3).
pub const DEFAULT_RESIDUAL_TOLERANCE: f64 = 1e-8;
/// Iteration cap default (our choice).
pub const DEFAULT_MAX_ITERATIONS: u32 = 50;

/// Validates the guidance block (`None` = block omitted).
pub fn guidance(
    src: &Source,
    dto: Option<&GuidanceDto>,
    defaults: &mut Vec<String>,
) -> Result<GuidanceSettings, ConfigError> {
    let empty = GuidanceDto {
        nodes: None,
        plan_nodes: None,
        guidance_rate_hz: None,
        integration_rate_hz: None,
        residual_tolerance: None,
        max_iterations: None,
    };
    let d = dto.unwrap_or(&empty);
    let mut int = |name: &str, v: Option<u32>, def: u32, lo: u32, hi: u32, why: &str| {
        let v = v.unwrap_or_else(|| {
            defaults.push(format!("guidance.{name} = {def} ({why})"));
            def
        });
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(src.invalid(&format!("guidance.{name}"), v, format!("{lo} to {hi}")))
        }
    };
    let nodes = int("nodes", d.nodes, DEFAULT_NODES, 5, 1000, "§6.3")?;
    let plan_nodes = int("plan_nodes", d.plan_nodes, DEFAULT_PLAN_NODES, 5, 1000, "§6.2")?;
    let max_iterations =
        int("max_iterations", d.max_iterations, DEFAULT_MAX_ITERATIONS, 1, 1000, "our choice")?;
    let mut real = |name: &str, v: Option<f64>, def: f64, lo: f64, hi: f64, why: &str| {
        let v = v.unwrap_or_else(|| {
            defaults.push(format!("guidance.{name} = {def} ({why})"));
            def
        });
        src.within(&format!("guidance.{name}"), v, lo, hi, "")
    };
    let guidance_rate_hz = real(
        "guidance_rate_hz",
        d.guidance_rate_hz,
        DEFAULT_GUIDANCE_RATE_HZ,
        0.01,
        100.0,
        "§6.3",
    )?;
    let integration_rate_hz = real(
        "integration_rate_hz",
        d.integration_rate_hz,
        DEFAULT_INTEGRATION_RATE_HZ,
        1.0,
        10_000.0,
        "§12.2.1",
    )?;
    let residual_tolerance = real(
        "residual_tolerance",
        d.residual_tolerance,
        DEFAULT_RESIDUAL_TOLERANCE,
        1e-14,
        1e-2,
        "our choice",
    )?;
    if integration_rate_hz < guidance_rate_hz {
        return Err(src.invalid(
            "guidance.integration_rate_hz",
            integration_rate_hz,
            format!(">= guidance_rate_hz = {guidance_rate_hz}"),
        ));
    }
    Ok(GuidanceSettings {
        nodes,
        plan_nodes,
        guidance_rate_hz,
        integration_rate_hz,
        residual_tolerance,
        max_iterations,
    })
}

// ---------------------------------------------------------------- constraints

/// An acceleration limit, in g₀ units or SI.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub enum AccelerationDto {
    /// Multiples of g₀ = 9.80665 m/s² (`G0(4.0)` is the report's "T ≤ 4.0 (g)", §6.2 eq. (17)).
    G0(f64),
    /// m/s².
    MetersPerSecondSquared(f64),
}

/// Path constraints as written. Omitted limits are not enforced.
///
/// ```text
/// q_alpha_max_n_rad_m2, q_alpha_max_with_winds_n_rad_m2: > 0 and <= 1e6 (N·rad/m²;
///     1 psf-deg = 0.835663)
/// axial_acceleration_max: G0(x) with x 0.5 to 20, or MetersPerSecondSquared(a), a 4.9 to 196
/// q_max_pa: > 0 and <= 1e6
/// throttle_feedback_delta_s: 0.01 to 100, default 1 (δ of §4.7 eq. (51))
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintsDto {
    /// |qα| limit without winds, N·rad/m² (§4.7, §6.2 eq. (16)).
    #[serde(default)]
    pub q_alpha_max_n_rad_m2: Option<f64>,
    /// |qα| limit when the mission flies winds, N·rad/m² (§6.3 eq. (19)); defaults to the
    /// no-wind limit.
    #[serde(default)]
    pub q_alpha_max_with_winds_n_rad_m2: Option<f64>,
    /// Axial (thrust) acceleration limit (§4.7, §6.2 eq. (17)).
    #[serde(default)]
    pub axial_acceleration_max: Option<AccelerationDto>,
    /// Dynamic-pressure limit, Pa (§4.7, §6.3 eq. (18)).
    #[serde(default)]
    pub q_max_pa: Option<f64>,
    /// Look-ahead δ of the dynamic-pressure throttle feedback, s (§4.7 eqs. (50)–(52)).
    #[serde(default)]
    pub throttle_feedback_delta_s: Option<f64>,
}

/// Validated path constraints (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathConstraints {
    /// |qα| limit without winds, N·rad/m².
    pub q_alpha_max_n_rad_m2: Option<f64>,
    /// |qα| limit with winds, N·rad/m².
    pub q_alpha_max_with_winds_n_rad_m2: Option<f64>,
    /// Axial acceleration limit, m/s².
    pub axial_accel_max_m_s2: Option<f64>,
    /// q limit, Pa.
    pub q_max_pa: Option<f64>,
    /// δ of §4.7 eq. (51), s.
    pub throttle_feedback_delta_s: f64,
}

/// δ default: one guidance period (our choice; §4.7 remark 2 says any δ above a vehicle-dependent
/// minimum enforces the constraint, larger δ gives a smoother throttle).
pub const DEFAULT_THROTTLE_FEEDBACK_DELTA_S: f64 = 1.0;

/// Validates the constraints block.
pub fn constraints(
    src: &Source,
    dto: Option<&ConstraintsDto>,
    g0_m_s2: f64,
    defaults: &mut Vec<String>,
) -> Result<PathConstraints, ConfigError> {
    let at = "constraints";
    let Some(d) = dto else {
        defaults.push("constraints = none enforced".into());
        return Ok(PathConstraints {
            q_alpha_max_n_rad_m2: None,
            q_alpha_max_with_winds_n_rad_m2: None,
            axial_accel_max_m_s2: None,
            q_max_pa: None,
            throttle_feedback_delta_s: DEFAULT_THROTTLE_FEEDBACK_DELTA_S,
        });
    };
    let qa = d
        .q_alpha_max_n_rad_m2
        .map(|v| {
            src.positive_at_most(
                &join(at, "q_alpha_max_n_rad_m2"),
                v,
                MAX_Q_ALPHA_N_RAD_M2,
                " N rad/m^2",
            )
        })
        .transpose()?;
    let qaw = d
        .q_alpha_max_with_winds_n_rad_m2
        .map(|v| {
            src.positive_at_most(
                &join(at, "q_alpha_max_with_winds_n_rad_m2"),
                v,
                MAX_Q_ALPHA_N_RAD_M2,
                " N rad/m^2",
            )
        })
        .transpose()?;
    let acc = match d.axial_acceleration_max {
        None => None,
        Some(AccelerationDto::G0(x)) => {
            Some(src.within(&join(at, "axial_acceleration_max"), x, 0.5, 20.0, " g0")? * g0_m_s2)
        }
        Some(AccelerationDto::MetersPerSecondSquared(a)) => {
            Some(src.within(&join(at, "axial_acceleration_max"), a, 4.9, 196.0, " m/s^2")?)
        }
    };
    let q = d
        .q_max_pa
        .map(|v| src.positive_at_most(&join(at, "q_max_pa"), v, MAX_Q_PA, " Pa"))
        .transpose()?;
    let delta = match d.throttle_feedback_delta_s {
        Some(v) => src.within(&join(at, "throttle_feedback_delta_s"), v, 0.01, 100.0, " s")?,
        None => {
            defaults.push(format!(
                "constraints.throttle_feedback_delta_s = {DEFAULT_THROTTLE_FEEDBACK_DELTA_S} \
                 (one guidance period)"
            ));
            DEFAULT_THROTTLE_FEEDBACK_DELTA_S
        }
    };
    for (name, v) in
        [("q_alpha_max_n_rad_m2", qa), ("axial_acceleration_max", acc), ("q_max_pa", q)]
    {
        if v.is_none() {
            defaults.push(format!("constraints.{name} = None (not enforced)"));
        }
    }
    let qaw = match (qaw, qa) {
        (Some(w), _) => Some(w),
        (None, Some(q)) => {
            defaults.push(format!(
                "constraints.q_alpha_max_with_winds_n_rad_m2 = {q} (the no-wind limit)"
            ));
            Some(q)
        }
        (None, None) => None,
    };
    Ok(PathConstraints {
        q_alpha_max_n_rad_m2: qa,
        q_alpha_max_with_winds_n_rad_m2: qaw,
        axial_accel_max_m_s2: acc,
        q_max_pa: q,
        throttle_feedback_delta_s: delta,
    })
}

// ---------------------------------------------------------------- phases

/// Where the endo-atmospheric solver hands over to the exo-atmospheric one (§10: the junction
/// τ₁).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SwitchDto {
    /// The whole flight is solved by the endo (FD) method (the X-33 missions of §6).
    EndoOnly,
    /// The whole flight is exo-atmospheric (the 41 cases of §11, which start at 90 km).
    ExoOnly,
    /// At the burnout of stage `stage` (index into the vehicle's stages): the report's τ₁
    /// "at the end point of the first stage" (§10).
    AtStageBurnout {
        /// Stage index, 0 = first.
        stage: usize,
    },
    /// At an altitude above R₀, m.
    AtAltitude {
        /// Switch altitude, m.
        altitude_m: f64,
    },
    /// At a time since launch, s.
    AtTime {
        /// Switch time, s.
        time_since_launch_s: f64,
    },
}

/// Phase settings as written. Coasts are a vehicle property (`coast_after` of a stage).
///
/// ```text
/// endo_exo_switch: required (EndoOnly, ExoOnly, AtStageBurnout(stage: n), AtAltitude(altitude_m:
///                  20000 to 200000), AtTime(time_since_launch_s: 1 to 2000))
/// link_relaxation: 0 < ε <= 1 (§10 eq. (1), the report's plain relaxation); default: Anderson
///                  acceleration of depth 4 on ε = 0.4 (`ascent_link::LinkOptions::auto`)
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhasesDto {
    /// Endo/exo junction.
    pub endo_exo_switch: SwitchDto,
    /// Relaxation ε of the endo/exo fixed-point iteration, §10 eq. (1).
    #[serde(default)]
    pub link_relaxation: Option<f64>,
}

/// Validated phase settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseSettings {
    /// Endo/exo junction.
    pub endo_exo_switch: SwitchDto,
    /// ε of §10 eq. (1) when given (the report's plain relaxation); `None`: the link crate's
    /// accelerated default ([`ascent_link::LinkOptions::auto`]).
    pub link_relaxation: Option<f64>,
}

/// Validates the phases block against the number of stages.
pub fn phases(
    src: &Source,
    dto: &PhasesDto,
    n_stages: usize,
    defaults: &mut Vec<String>,
) -> Result<PhaseSettings, ConfigError> {
    let at = "phases.endo_exo_switch";
    match dto.endo_exo_switch {
        SwitchDto::AtStageBurnout { stage } if n_stages < 2 || stage + 2 > n_stages => {
            return Err(src.invalid(
                &join(at, "stage"),
                stage,
                if n_stages < 2 {
                    "a vehicle with at least 2 stages (use EndoOnly for one stage)".to_string()
                } else {
                    format!("0 to {} (the last stage must burn in the exo phase)", n_stages - 2)
                },
            ));
        }
        SwitchDto::AtAltitude { altitude_m } => {
            src.within(&join(at, "altitude_m"), altitude_m, 20_000.0, 200_000.0, " m")?;
        }
        SwitchDto::AtTime { time_since_launch_s } => {
            src.within(&join(at, "time_since_launch_s"), time_since_launch_s, 1.0, 2000.0, " s")?;
        }
        _ => {}
    }
    let link_relaxation = match dto.link_relaxation {
        Some(e) => {
            if e.is_finite() && e > 0.0 && e <= 1.0 {
                Some(e)
            } else {
                return Err(src.invalid("phases.link_relaxation", e, "0 < x <= 1"));
            }
        }
        None => {
            defaults.push(
                "phases.link_relaxation: Anderson acceleration (depth 4, ε = 0.4) of §10 eq. (1)"
                    .into(),
            );
            None
        }
    };
    Ok(PhaseSettings { endo_exo_switch: dto.endo_exo_switch, link_relaxation })
}

// ---------------------------------------------------------------- winds

/// Winds as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum WindsDto {
    /// No wind (the default).
    None,
    /// One (smoothed, 2-h-later raw) pair of the committed library.
    LibraryPair {
        /// Library file, relative to the mission file.
        library: String,
        /// Pair index, 0-based.
        index: usize,
    },
    /// A pair drawn uniformly from the library for each Monte Carlo run (§12).
    RandomFromLibrary {
        /// Library file, relative to the mission file.
        library: String,
    },
}

/// Validated wind selection.
#[derive(Debug, Clone, PartialEq)]
pub enum WindSelection {
    /// No wind.
    None,
    /// A fixed pair.
    LibraryPair {
        /// Resolved library path.
        library: std::path::PathBuf,
        /// Pair index.
        index: usize,
    },
    /// Random pair per run.
    RandomFromLibrary {
        /// Resolved library path.
        library: std::path::PathBuf,
    },
}

/// Validates the winds block: the library file must load, and a pair index must exist.
pub fn winds(
    src: &Source,
    dto: Option<&WindsDto>,
    defaults: &mut Vec<String>,
) -> Result<WindSelection, ConfigError> {
    let load = |written: &str| -> Result<(std::path::PathBuf, usize), ConfigError> {
        let lib = super::vehicle::referenced(src, "winds.library", written, |inner| {
            crate::wind_library::read_library(&inner.path)
        })?;
        Ok((src.resolve(written), lib.pairs.len()))
    };
    Ok(match dto {
        None => {
            defaults.push("winds = None".into());
            WindSelection::None
        }
        Some(WindsDto::None) => WindSelection::None,
        Some(WindsDto::LibraryPair { library, index }) => {
            let (library, n) = load(library)?;
            if *index >= n {
                return Err(src.invalid(
                    "winds.index",
                    index,
                    format!("0 to {} (the library has {n} pairs)", n.saturating_sub(1)),
                ));
            }
            WindSelection::LibraryPair { library, index: *index }
        }
        Some(WindsDto::RandomFromLibrary { library }) => {
            WindSelection::RandomFromLibrary { library: load(library)?.0 }
        }
    })
}

// ---------------------------------------------------------------- atmosphere

/// Atmosphere model choice.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum AtmosphereModelDto {
    /// U.S. Standard Atmosphere 1976 (the report's, §12.2.1) — the default.
    Us76,
    /// ρ = ρ₀ exp(−h/H).
    Exponential {
        /// Sea-level density, kg/m³.
        density_sea_level_kg_m3: f64,
        /// Scale height, m.
        scale_height_m: f64,
    },
}

/// Atmosphere block as written.
///
/// ```text
/// model: default Us76; Exponential: density 0.1 to 10 kg/m^3, scale height 1000 to 20000 m
/// dispersions: default false (seeded density/pressure perturbations, Monte Carlo only)
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereDto {
    /// The model.
    #[serde(default)]
    pub model: Option<AtmosphereModelDto>,
    /// Whether Monte Carlo runs perturb density and pressure (report-notes.md).
    #[serde(default)]
    pub dispersions: Option<bool>,
}

/// Validated atmosphere settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereSettings {
    /// Model.
    pub model: AtmosphereModelDto,
    /// Dispersions on.
    pub dispersions: bool,
}

/// Validates the atmosphere block.
pub fn atmosphere(
    src: &Source,
    dto: Option<&AtmosphereDto>,
    defaults: &mut Vec<String>,
) -> Result<AtmosphereSettings, ConfigError> {
    let model = match dto.and_then(|d| d.model) {
        None => {
            defaults.push("atmosphere.model = Us76".into());
            AtmosphereModelDto::Us76
        }
        Some(AtmosphereModelDto::Us76) => AtmosphereModelDto::Us76,
        Some(AtmosphereModelDto::Exponential { density_sea_level_kg_m3, scale_height_m }) => {
            AtmosphereModelDto::Exponential {
                density_sea_level_kg_m3: src.within(
                    "atmosphere.model.density_sea_level_kg_m3",
                    density_sea_level_kg_m3,
                    0.1,
                    10.0,
                    " kg/m^3",
                )?,
                scale_height_m: src.within(
                    "atmosphere.model.scale_height_m",
                    scale_height_m,
                    1000.0,
                    20_000.0,
                    " m",
                )?,
            }
        }
    };
    let dispersions = dto.and_then(|d| d.dispersions).unwrap_or_else(|| {
        defaults.push("atmosphere.dispersions = false".into());
        false
    });
    Ok(AtmosphereSettings { model, dispersions })
}

// ---------------------------------------------------------------- attitude

/// The roll convention of the reported body frame as written (report §4.3 eq. (4)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum BodyFrameDto {
    /// 0° bank: 1_y = 1_b × r/‖1_b × r‖ (the RLV, §12.1) — the default.
    HeadsUp,
    /// 180° bank: 1_y = −1_b × r/‖1_b × r‖ (the Shuttle, §4.3).
    HeadsDown,
}

/// Attitude block as written.
///
/// ```text
/// body_frame: HeadsUp (default) or HeadsDown (§4.3 eq. (4))
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeDto {
    /// Roll convention of the body frame.
    #[serde(default)]
    pub body_frame: Option<BodyFrameDto>,
}

/// Validated attitude settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AttitudeSettings {
    /// Roll convention of the body frame the simulator records (the Euler roll angles and the
    /// sign of α). The flight is 3-DOF: the roll about 1_b does not change the trajectory.
    pub body_frame: ascent_frames::RollConvention,
}

/// Validates the attitude block (`None` = block omitted: heads-up).
pub fn attitude(dto: Option<&AttitudeDto>, defaults: &mut Vec<String>) -> AttitudeSettings {
    use ascent_frames::RollConvention;
    let body_frame = match dto.and_then(|d| d.body_frame) {
        Some(BodyFrameDto::HeadsUp) => RollConvention::HeadsUp,
        Some(BodyFrameDto::HeadsDown) => RollConvention::HeadsDown,
        None => {
            defaults.push("attitude.body_frame = HeadsUp (§4.3 eq. (4))".into());
            RollConvention::HeadsUp
        }
    };
    AttitudeSettings { body_frame }
}

impl std::fmt::Display for SwitchDto {
    /// In words; stages are numbered from 0 as in `stages[i]` and the `check` summary's
    /// "stage i" sections: "at burnout of stage 0".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SwitchDto::EndoOnly => f.write_str("endo only"),
            SwitchDto::ExoOnly => f.write_str("exo only"),
            SwitchDto::AtStageBurnout { stage } => write!(f, "at burnout of stage {stage}"),
            SwitchDto::AtAltitude { altitude_m } => {
                write!(f, "at altitude {:.3} km", altitude_m / 1000.0)
            }
            SwitchDto::AtTime { time_since_launch_s } => {
                write!(f, "at t = {time_since_launch_s} s")
            }
        }
    }
}
