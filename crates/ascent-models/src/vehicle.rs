//! Staged launch vehicles: [`Stage`] (dry mass, propellant, engine groups in parallel, strap-on
//! boosters, timed jettisons, aero data, staging event, coast), [`Vehicle`] (ordered stages +
//! payload), their `ascent check` summaries ([`VehicleSummary`], [`StageSummary`]) and
//! Monte-Carlo dispersions ([`VehicleDispersion`]).
//!
//! # What a stage owns
//! - its **dry mass**, jettisoned at staging together with any residual core propellant;
//! - its **core propellant**, burned in parallel by all its [`EngineGroup`]s (`count` × engine
//!   or motor, e.g. the RLV first stage's 4 engines), from stage ignition;
//! - its **strap-on boosters** ([`BoosterGroup`]): own inert mass and propellant, ignited with
//!   the stage, dropped (inert + remaining propellant) at their burnout or at a given time;
//! - **timed jettisons** (fairing, escape tower) released during its burn;
//! - its **aerodynamics** (`None` for a vacuum stage);
//! - its **staging event** (at burnout, or at a time since ignition) and the **coast** after it.
//!
//! # When masses leave
//! Boosters at their drop time, jettisons at their time, the stage's dry mass and residual
//! propellant at staging. The payload is never jettisoned.
//!
//! # Burn times
//! §7.3: the burn times of all stages but the last are fixed by propellant load and mass flow;
//! §6.1: with staging times known they are placed on grid nodes. At the nominal throttle (η = 1
//! clamped into each engine's range) a liquid core burns load / Σṁ; an all-solid core burns
//! its curves (cut short if its load runs out first). `propellant_limit_enforced = false`
//! (exo V&V, exo-test-state.md) lets the last stage burn past its load. The mass/thrust
//! timeline under a throttle schedule is the simulator's; here the nominal timeline serves
//! validation and the summaries.

mod dispersion;
mod stack;
mod stage;
mod summary;
mod timeline;

#[cfg(test)]
mod tests;

pub use dispersion::{StageDispersion, VehicleDispersion};
pub use stack::{Vehicle, VehicleParams};
pub use stage::{
    BoosterDrop, BoosterGroup, Coast, EngineGroup, Jettison, SOLID_PROPELLANT_MATCH_TOL, Stage,
    StageParams, StagingEvent,
};
pub use summary::{
    BoosterSummary, IGNITION_THRUST_WINDOW_S, SEA_LEVEL_PRESSURE_PA, StageSummary, VehicleSummary,
};

/// Aerodynamic data carried by a stage: reference area and coefficient model
/// ([`crate::aero::AeroData`]).
pub type StageAero = crate::aero::AeroData;
