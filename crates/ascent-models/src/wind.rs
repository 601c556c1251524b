//! Winds: altitude profiles of the horizontal wind, (guidance, actual) profile pairs and a seeded
//! generator of synthetic KSC-February pairs.
//!
//! # Executive summary
//! The wind enters the guidance problem only through the Earth-relative velocity of report §4.4
//! eq. (14), `V_r = V − ω_E × r − V_w`, where `V_w` is the wind velocity relative to the rotating
//! Earth, expressed in the inertial frame. The costate equations need `∂V_w/∂r`, which for a
//! horizontal wind that depends on altitude only is, to first order, the altitude derivative of
//! the profile times the local vertical ([`WindProfile::inertial`]).
//!
//! * [`WindProfile`] — east/north wind on a strictly increasing altitude grid, evaluated with a C¹
//!   monotone cubic Hermite interpolant ([`WindProfile::at_alt`]), held constant outside the grid.
//! * [`WindPair`] — report §12: the smoothed profile the guidance is told, and the raw profile
//!   measured about two hours later that the vehicle flies through (§6.3 "correlated but not the
//!   same").
//! * [`KscFebruaryGenerator`] — the synthetic pair recipe of the data note
//!   (`environment-and-vehicles.md` §5.4), because the 114 measured MSFC February pairs used by
//!   the report are not public (`report-notes.md`, "KSC wind pairs").
//!
//! # Assumptions and limitations
//! * Winds are horizontal (no vertical component) and depend on altitude only.
//! * The generator's climatology and change statistics are engineering estimates (\[E\]/\[U\] in the
//!   data note §5.2–5.3), not measured KSC tables.
//!
//! # References
//! * Report: "Assessment of adaptive guidance for responsive launch vehicles", §4.4, §6.3, §12.
//! * Fritsch & Carlson, "Monotone piecewise cubic interpolation", SIAM J. Numer. Anal. 17(2),
//!   1980, doi:10.1137/0717021 (monotone Hermite slopes, in the Fritsch–Butland harmonic form).
//! * Fichtl, "Small-scale wind shear definition for aerospace vehicle design", J. Spacecraft
//!   Rockets 9(2), 1972 (the (Δz)^0.7 shear law).
//! * Merceret, "Rapid temporal changes of midtropospheric winds", J. Appl. Meteor. 36(11), 1997
//!   (lognormal magnitude of the temporal change).
//! * Graham, "On the theory of low-pass filters", Geophysics 28, 1963; Martin, "Digital filters for
//!   data processing", GE TIS 62-SD-214, 1962 (the Martin–Graham low-pass filter).

mod filter;
mod inertial;
mod ksc_february;
mod normal_quantile;
mod pair;
mod profile;
mod random_field;

pub use inertial::InertialWind;
pub use ksc_february::{ClimatologyLevel, KscFebruaryGenerator, KscFebruaryParams, RmsLevel};
pub use pair::WindPair;
pub use profile::{HorizontalWind, WindProfile};
