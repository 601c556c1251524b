//! What the vehicle actually flies that its guidance is not told (report §12: the Monte Carlo
//! disperses the vehicle, the aerodynamics and the atmosphere, Tables 16 and 19, while the
//! guidance keeps the nominal models of the mission file).
//!
//! [`FlownDispersions`] is the one seam: [`super::fly_dispersed`] builds the simulator's
//! [`crate::flight::FlightSpec`] from it (vehicle, aero factors, atmosphere) and builds the
//! guidance from the mission alone. [`FlownDispersions::NOMINAL`] flies exactly what
//! [`super::fly_with_wind`] flies.

use ascent_models::aero::AeroDispersion;
use ascent_models::atmosphere::Atmosphere;
use ascent_models::dispersion::{DensityDispersionParams, DispersedAtmosphere};
use ascent_models::vehicle::Vehicle;

use super::RunError;
use crate::flight::Environment;

/// The seeded density/pressure dispersion of the flown atmosphere (§12.2.1, "in-house model";
/// environment-and-vehicles.md §5.5): a [`DispersedAtmosphere`] around the mission's own
/// atmosphere, which the guidance keeps modelling undispersed.
#[derive(Debug, Clone, PartialEq)]
pub struct AtmosphereDispersion {
    /// Seed of the perturbation profile.
    pub seed: u64,
    /// Magnitudes and correlation lengths (e.g. [`DensityDispersionParams::ksc_february`]).
    pub params: DensityDispersionParams,
}

/// The flown vehicle, aerodynamics and atmosphere of one flight where they differ from the
/// mission's nominal models (`None` fields: nominal).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlownDispersions {
    /// The vehicle the simulator flies (`None`: the mission's `model`). The guidance always
    /// plans with the mission's nominal vehicle.
    pub vehicle: Option<Vehicle>,
    /// C_A / C_N factors of the flown aerodynamics (`None`: nominal).
    pub aero: Option<AeroDispersion>,
    /// Density/pressure dispersion of the flown atmosphere (`None`: nominal).
    pub atmosphere: Option<AtmosphereDispersion>,
}

impl FlownDispersions {
    /// Nothing dispersed: the flight of [`super::fly_with_wind`].
    pub const NOMINAL: Self = Self { vehicle: None, aero: None, atmosphere: None };

    /// Whether nothing is dispersed.
    pub fn is_nominal(&self) -> bool {
        self.vehicle.is_none() && self.aero.is_none() && self.atmosphere.is_none()
    }

    /// The vehicle the simulator flies: the dispersed one or `nominal`.
    pub(super) fn vehicle<'a>(&'a self, nominal: &'a Vehicle) -> &'a Vehicle {
        self.vehicle.as_ref().unwrap_or(nominal)
    }

    /// Applies the aero factors and the atmosphere dispersion to the flown `environment`,
    /// whose atmosphere is the guidance's nominal `base`.
    ///
    /// # Errors
    /// [`RunError::InvalidOption`] for density-dispersion parameters out of range.
    pub(super) fn apply_to(
        &self,
        environment: &mut Environment,
        base: std::sync::Arc<dyn Atmosphere>,
    ) -> Result<(), RunError> {
        if let Some(aero) = self.aero {
            environment.aero_dispersion = Some(aero);
        }
        if let Some(d) = &self.atmosphere {
            let dispersed =
                DispersedAtmosphere::with_base(base, d.seed, &d.params).map_err(|_| {
                    RunError::InvalidOption {
                        quantity: "density dispersion parameters of the flown atmosphere",
                        value: f64::NAN,
                        allowed: "DensityDispersionParams::validate ranges",
                    }
                })?;
            environment.atmosphere = Some(Box::new(dispersed));
        }
        Ok(())
    }
}
