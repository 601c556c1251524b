//! A run's draw applied ([`apply`]): the wind pair the run flies (the guidance is told its
//! smoothed `guidance` profile, the vehicle flies its raw `actual` one, §12.2.3) and the
//! [`FlownDispersions`] of the simulator — the dispersed vehicle ([`super::dispersed_vehicle`]),
//! the C_A / C_N factors (Tables 16 and 19, unknown to the guidance) and, when the mission's
//! `atmosphere.dispersions` is on, the seeded density/pressure dispersion of the flown
//! atmosphere with the KSC-February magnitudes (§12.2.1; environment-and-vehicles.md §5.5;
//! [`DensityDispersionParams::ksc_february`]). The guidance keeps the mission's nominal models.

use ascent_models::aero::AeroDispersion;
use ascent_models::dispersion::DensityDispersionParams;
use ascent_models::wind::WindPair;

use super::draw::RunDraw;
use crate::config::MissionConfig;
use crate::config::monte_carlo::DispersionParameter;
use crate::run::{AtmosphereDispersion, FlownDispersions};
use crate::setup::FlownWind;

/// What a run flies besides the nominal mission.
#[derive(Debug, Clone)]
pub struct AppliedDraw {
    /// The wind pair (`None`: calm).
    pub wind: Option<FlownWind>,
    /// The simulator's dispersed models.
    pub flown: FlownDispersions,
}

/// Applies `draw` to `mission`; `pairs` is the mission's wind library (empty for calm air).
///
/// # Errors
/// Why the draw cannot be flown, in words (a wind-pair index outside the library, an invalid
/// dispersed vehicle or aero factor): the campaign records it as the run's failure.
pub fn apply(
    mission: &MissionConfig,
    draw: &RunDraw,
    pairs: &[WindPair],
) -> Result<AppliedDraw, String> {
    let wind = match draw.wind_pair {
        None => None,
        Some(index) => {
            let pair = pairs.get(index).ok_or_else(|| {
                format!(
                    "wind pair {index} is outside the library (allowed: 0 to {})",
                    pairs.len().saturating_sub(1)
                )
            })?;
            Some(FlownWind { index, pair: pair.clone() })
        }
    };
    let vehicle_draws: Vec<_> = draw
        .dispersions
        .iter()
        .copied()
        .filter(|d| {
            d.parameter.stage().is_some() || d.parameter == DispersionParameter::LiftoffMass
        })
        .collect();
    let vehicle = if vehicle_draws.is_empty() {
        None
    } else {
        Some(
            super::dispersed_vehicle(&mission.model, &vehicle_draws)
                .map_err(|e| format!("the dispersed vehicle is invalid: {e}"))?,
        )
    };
    let factor = |p: DispersionParameter| {
        draw.dispersions.iter().find(|d| d.parameter == p).map_or(1.0, |d| 1.0 + d.delta)
    };
    let has_aero = draw.dispersions.iter().any(|d| {
        matches!(
            d.parameter,
            DispersionParameter::AxialForceCoefficient
                | DispersionParameter::NormalForceCoefficient
        )
    });
    let aero = if has_aero {
        Some(
            AeroDispersion::new(
                factor(DispersionParameter::AxialForceCoefficient),
                factor(DispersionParameter::NormalForceCoefficient),
            )
            .map_err(|e| format!("the dispersed aerodynamics are invalid: {e}"))?,
        )
    } else {
        None
    };
    let atmosphere = mission.atmosphere.dispersions.then(|| AtmosphereDispersion {
        seed: draw.density_seed,
        params: DensityDispersionParams::ksc_february(),
    });
    Ok(AppliedDraw { wind, flown: FlownDispersions { vehicle, aero, atmosphere } })
}
