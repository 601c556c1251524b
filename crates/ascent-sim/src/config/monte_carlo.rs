//! The Monte Carlo block of a mission: number of runs, master seed and the list of dispersions
//! of report Tables 16 and 19 ([`MonteCarloDto`] as written, [`MonteCarloSettings`] validated).
//!
//! Each run's random stream is derived from `(seed, run index)` (style.md L17), so results do
//! not depend on scheduling.

use serde::Deserialize;

use super::error::ConfigError;
use super::limits::{MAX_ABSOLUTE_DISPERSION, MAX_DISPERSIONS};
use super::source::Source;

/// A dispersed vehicle or model parameter. Stage indices count from 0 (first-burning stage).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum DispersionParameter {
    /// Lift-off (initial) mass of the stack, kg (Table 16 row 1).
    LiftoffMass,
    /// Mass of the stack at the burnout of a stage, kg, i.e. its propellant load (Table 16 row 2).
    BurnoutMass(usize),
    /// Propellant mass flow of a stage, kg/s (Table 16 rows 3, 5; Table 19 row 1).
    MassFlow(usize),
    /// Vacuum thrust of a stage, N (Table 16 rows 4, 6; Table 19 rows 2, 3).
    ThrustVac(usize),
    /// Vacuum specific impulse of a stage, s (Table 19 row 4).
    IspVac(usize),
    /// Multiplier on the axial-force coefficient C_A (Tables 16, 19).
    AxialForceCoefficient,
    /// Multiplier on the normal-force coefficient C_N (Tables 16, 19).
    NormalForceCoefficient,
}

impl DispersionParameter {
    /// The stage index the parameter refers to, if any.
    pub fn stage(&self) -> Option<usize> {
        match *self {
            DispersionParameter::BurnoutMass(s)
            | DispersionParameter::MassFlow(s)
            | DispersionParameter::ThrustVac(s)
            | DispersionParameter::IspVac(s) => Some(s),
            _ => None,
        }
    }
}

/// A zero-mean distribution of the perturbation.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum DistributionDto {
    /// Gaussian with standard deviation `sigma`.
    Gaussian {
        /// One-sigma value (fraction for `Relative`, parameter unit for `Absolute`).
        sigma: f64,
    },
    /// Uniform on [−half_width, +half_width].
    Uniform {
        /// Half width (fraction for `Relative`, parameter unit for `Absolute`).
        half_width: f64,
    },
}

/// Whether the perturbation is a fraction of the nominal value or in the parameter's unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum DispersionScale {
    /// value = nominal × (1 + δ).
    Relative,
    /// value = nominal + δ.
    Absolute,
}

/// One dispersion as written.
///
/// ```text
/// sigma / half_width: > 0; < 1 when Relative, <= 1e10 when Absolute
/// parameter stage index: < number of vehicle stages
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(rename = "Dispersion", deny_unknown_fields)]
pub struct DispersionDto {
    /// What is dispersed.
    pub parameter: DispersionParameter,
    /// Its distribution.
    pub distribution: DistributionDto,
    /// Relative or absolute.
    pub scale: DispersionScale,
}

/// The Monte Carlo block as written.
///
/// ```text
/// runs: 1 to 100000; seed: any u64; dispersions: list of at most 1000 (may be empty)
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloDto {
    /// Number of dispersed runs.
    pub runs: u32,
    /// Master seed.
    pub seed: u64,
    /// Dispersions.
    #[serde(default)]
    pub dispersions: Vec<DispersionDto>,
}

/// A validated dispersion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dispersion {
    /// What is dispersed.
    pub parameter: DispersionParameter,
    /// Distribution.
    pub distribution: DistributionDto,
    /// Relative or absolute.
    pub scale: DispersionScale,
}

/// Validated Monte Carlo settings.
#[derive(Debug, Clone, PartialEq)]
pub struct MonteCarloSettings {
    /// Runs.
    pub runs: u32,
    /// Master seed.
    pub seed: u64,
    /// Dispersions.
    pub dispersions: Vec<Dispersion>,
}

/// Validates the Monte Carlo block against the vehicle's stage count.
pub fn monte_carlo(
    src: &Source,
    dto: &MonteCarloDto,
    n_stages: usize,
) -> Result<MonteCarloSettings, ConfigError> {
    if !(1..=100_000).contains(&dto.runs) {
        return Err(src.invalid("monte_carlo.runs", dto.runs, "1 to 100000"));
    }
    src.at_most_entries(
        "monte_carlo.dispersions",
        dto.dispersions.len(),
        MAX_DISPERSIONS,
        "dispersions",
    )?;
    let mut out = Vec::with_capacity(dto.dispersions.len());
    for (k, d) in dto.dispersions.iter().enumerate() {
        let at = format!("monte_carlo.dispersions[{k}]");
        if let Some(s) = d.parameter.stage()
            && s >= n_stages
        {
            return Err(src.invalid(
                &format!("{at}.parameter"),
                d.parameter.to_string(),
                format!("a stage index 0 to {}", n_stages.saturating_sub(1)),
            ));
        }
        let (name, v) = match d.distribution {
            DistributionDto::Gaussian { sigma } => ("sigma", sigma),
            DistributionDto::Uniform { half_width } => ("half_width", half_width),
        };
        let field = format!("{at}.distribution.{name}");
        src.positive_at_most(&field, v, MAX_ABSOLUTE_DISPERSION, "")?;
        if d.scale == DispersionScale::Relative && v >= 1.0 {
            return Err(src.invalid(&field, v, "< 1 (a fraction of the nominal value)"));
        }
        out.push(Dispersion {
            parameter: d.parameter,
            distribution: d.distribution,
            scale: d.scale,
        });
    }
    Ok(MonteCarloSettings { runs: dto.runs, seed: dto.seed, dispersions: out })
}

impl std::fmt::Display for DispersionParameter {
    /// In words, stages numbered from 0 as in `stages[i]`: "vacuum thrust of stage 0".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DispersionParameter::LiftoffMass => f.write_str("lift-off mass"),
            DispersionParameter::BurnoutMass(s) => write!(f, "burnout mass of stage {s}"),
            DispersionParameter::MassFlow(s) => write!(f, "mass flow of stage {s}"),
            DispersionParameter::ThrustVac(s) => write!(f, "vacuum thrust of stage {s}"),
            DispersionParameter::IspVac(s) => write!(f, "vacuum Isp of stage {s}"),
            DispersionParameter::AxialForceCoefficient => {
                f.write_str("axial-force coefficient C_A")
            }
            DispersionParameter::NormalForceCoefficient => {
                f.write_str("normal-force coefficient C_N")
            }
        }
    }
}

impl std::fmt::Display for DistributionDto {
    /// In words: "Gaussian, sigma 0.003333", "uniform, half-width 0.01".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DistributionDto::Gaussian { sigma } => write!(f, "Gaussian, sigma {sigma}"),
            DistributionDto::Uniform { half_width } => {
                write!(f, "uniform, half-width {half_width}")
            }
        }
    }
}
