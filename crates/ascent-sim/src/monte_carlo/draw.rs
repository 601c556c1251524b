//! Every random number of one run ([`RunDraw`]), drawn by [`draw_run`] from the run's own
//! stream ([`super::run_rng`]) in a fixed order: the wind-pair index (one uniform, §12.2.3
//! "randomly selected" from the library), then each dispersion of the mission's
//! `monte_carlo.dispersions` in file order (Tables 16 and 19: one standard normal × σ, or one
//! uniform on [−h, h]), then the seed of the density-dispersion profile (§12.2.1). All three
//! groups are always drawn, so a run's dispersions do not depend on whether the mission flies
//! winds or atmosphere dispersions.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal, StandardUniform};

use super::campaign::McError;
use crate::config::MissionConfig;
use crate::config::monte_carlo::{
    Dispersion, DispersionParameter, DispersionScale, DistributionDto,
};

/// One drawn dispersion: the perturbation δ of a parameter (value = nominal × (1 + δ) when
/// `Relative`, nominal + δ in the parameter's SI unit when `Absolute`; for the C_A and C_N
/// factors, whose nominal is 1, both read factor = 1 + δ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnDispersion {
    /// What is dispersed.
    pub parameter: DispersionParameter,
    /// Relative or absolute.
    pub scale: DispersionScale,
    /// The drawn perturbation δ.
    pub delta: f64,
}

/// Every random number of run `run` of a campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct RunDraw {
    /// Run index (0-based).
    pub run: usize,
    /// Seed of the run's stream ([`super::run_seed`]).
    pub seed: u64,
    /// The wind pair flown: drawn uniformly for `RandomFromLibrary`, the fixed index of
    /// `LibraryPair`, `None` for calm air.
    pub wind_pair: Option<usize>,
    /// One per mission dispersion, in file order.
    pub dispersions: Vec<DrawnDispersion>,
    /// Seed of the density/pressure perturbation profile (used when the mission's
    /// `atmosphere.dispersions` is on).
    pub density_seed: u64,
}

/// Draws run `run` of a campaign with master seed `master_seed` (module doc for the order).
/// `wind_pairs` is the number of pairs in the mission's wind library (ignored unless the
/// mission's `winds` is `RandomFromLibrary`).
pub fn draw_run(
    mission: &MissionConfig,
    wind_pairs: usize,
    master_seed: u64,
    run: usize,
) -> RunDraw {
    use crate::config::settings::WindSelection;
    let mut rng = super::run_rng(master_seed, run);
    let u_wind: f64 = StandardUniform.sample(&mut rng);
    let wind_pair = match &mission.winds {
        WindSelection::RandomFromLibrary { .. } if wind_pairs > 0 => {
            Some(((u_wind * wind_pairs as f64) as usize).min(wind_pairs - 1))
        }
        WindSelection::LibraryPair { index, .. } => Some(*index),
        WindSelection::RandomFromLibrary { .. } | WindSelection::None => None,
    };
    let settings = mission.monte_carlo.as_ref();
    let dispersions = settings
        .map(|s| s.dispersions.as_slice())
        .unwrap_or_default()
        .iter()
        .map(|d| {
            let delta = match d.distribution {
                DistributionDto::Gaussian { sigma } => {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    sigma * z
                }
                DistributionDto::Uniform { half_width } => {
                    let u: f64 = StandardUniform.sample(&mut rng);
                    half_width * (2.0 * u - 1.0)
                }
            };
            DrawnDispersion { parameter: d.parameter, scale: d.scale, delta }
        })
        .collect();
    let density_seed = rng.next_u64();
    RunDraw { run, seed: super::run_seed(master_seed, run), wind_pair, dispersions, density_seed }
}

/// The `runs.csv` column of a dispersion: the drawn δ with its unit, e.g.
/// `d_thrust_vac_0_n` (absolute, N), `d_mass_flow_0_rel` (relative, fraction),
/// `d_isp_vac_1_s`, `d_liftoff_mass_kg`, `d_c_a_rel`.
pub fn dispersion_column(parameter: DispersionParameter, scale: DispersionScale) -> String {
    let (name, unit) = match parameter {
        DispersionParameter::LiftoffMass => ("d_liftoff_mass".to_owned(), "kg"),
        DispersionParameter::BurnoutMass(s) => (format!("d_burnout_mass_{s}"), "kg"),
        DispersionParameter::MassFlow(s) => (format!("d_mass_flow_{s}"), "kg_s"),
        DispersionParameter::ThrustVac(s) => (format!("d_thrust_vac_{s}"), "n"),
        DispersionParameter::IspVac(s) => (format!("d_isp_vac_{s}"), "s"),
        DispersionParameter::AxialForceCoefficient => ("d_c_a".to_owned(), "rel"),
        DispersionParameter::NormalForceCoefficient => ("d_c_n".to_owned(), "rel"),
    };
    let unit = if scale == DispersionScale::Relative { "rel" } else { unit };
    format!("{name}_{unit}")
}

/// Checks that a mission's dispersions can be applied together: each parameter at most once,
/// and not both the mass flow and the I_sp of one stage (given the thrust, either fixes the
/// other, Table 19 "see above").
///
/// # Errors
/// [`McError::Dispersions`] naming the file and the field `monte_carlo.dispersions[k]`.
pub fn validate_dispersions(
    mission: &MissionConfig,
    dispersions: &[Dispersion],
) -> Result<(), McError> {
    let bad = |k: usize, message: String| McError::Dispersions {
        file: mission.file.clone(),
        field: format!("monte_carlo.dispersions[{k}].parameter"),
        message,
    };
    for (k, d) in dispersions.iter().enumerate() {
        if let Some(j) = dispersions[..k].iter().position(|e| e.parameter == d.parameter) {
            return Err(bad(
                k,
                format!(
                    "{} is dispersed twice (also dispersions[{j}]); allowed: each parameter once",
                    d.parameter
                ),
            ));
        }
        let conflict = match d.parameter {
            DispersionParameter::MassFlow(s) => Some(DispersionParameter::IspVac(s)),
            DispersionParameter::IspVac(s) => Some(DispersionParameter::MassFlow(s)),
            _ => None,
        };
        if let Some(c) = conflict
            && let Some(j) = dispersions[..k].iter().position(|e| e.parameter == c)
        {
            return Err(bad(
                k,
                format!(
                    "{} and {c} (dispersions[{j}]) are both dispersed; allowed: one of them per \
                     stage (with the thrust, either fixes the other)",
                    d.parameter
                ),
            ));
        }
    }
    Ok(())
}
