//! # ascent-models — environment and vehicle models (being filled in)

pub mod aero;
pub mod atmosphere;
pub mod dispersion;
pub mod earth;
pub mod error;
pub mod gravity;
pub mod propulsion;
pub mod vehicle;
pub mod wind;

pub use error::ModelError;
