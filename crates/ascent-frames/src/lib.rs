//! # ascent-frames — coordinate frames, launch geometry, geodesy, orbital elements and scales
//!
//! ## Executive summary
//! The bottom layer of the `ascent` workspace. It implements §3 of the report ("Assessment of
//! adaptive guidance for responsive launch vehicles": ECI, the launch plumbline frame, NED and
//! the body frame, launch azimuth, T_EP and T_BP), the zero-sideslip body frame of §4.3, the
//! non-dimensionalisation of §4.4 / §7.3, WGS-84 geodesy, classical orbital elements and
//! spherical flight coordinates. It depends on `nalgebra` and `thiserror` only, does no I/O,
//! holds no global state, and never panics on bad input (it returns [`FrameError`]).
//!
//! ## Frames
//! | marker | frame | definition |
//! |---|---|---|
//! | [`Eci`] | Earth-centred inertial (§3.1) | Z north along the spin axis, X through Greenwich on the equator **at launch**, frozen afterwards |
//! | [`Ecef`] | Earth-fixed | equals ECI at t = 0, rotates at ω_E about Z ([`geodesy::dcm_eci_ecef`]) |
//! | [`Plumbline`] | launch guidance frame P (§3.2) | inertial, origin at the Earth's centre; X_P up along the site's *geocentric* radial (eq. (3); see [`launch`]), Z_P downrange along the launch azimuth, Y_P = Z_P × X_P |
//! | [`Ned`] | launch-site NED (§3.3) | inertial, fixed at launch: north, east, down (ellipsoid normal) |
//! | [`Body`] | vehicle body (§3.4) | X_B = 1_b longitudinal, Z_B down in the plane of symmetry, Y_B = 1_y right |
//!
//! [`Dcm<To, From>`](Dcm) maps `From` components to `To` components; composition
//! `Dcm<A, B> * Dcm<B, C> = Dcm<A, C>` type-checks (Basilisk's `[BN]` order). The report's
//! T_EP (eq. (3), ECI → plumbline) is `Dcm<Plumbline, Eci>` ([`t_ep`]); T_BP (eq. (4),
//! body → plumbline) is `Dcm<Plumbline, Body>` ([`PitchYawRoll::t_bp`]). **nalgebra warning**
//! (adapted from Basilisk's Eigen `[NB]`-vs-`[BN]` note): `Matrix3 * Vector3` is a left
//! multiplication, so `dcm.matrix() * v_from` is `v_to`; never multiply `v.transpose() * m`
//! unless you mean the transpose.
//!
//! Vectors stay plain `nalgebra::Vector3<f64>`. The frame and unit are in the variable name.
//!
//! ## Naming and units
//! Names read *quantity, frame, unit*: `r_p_m` (position in the plumbline frame, m),
//! `v_eci_m_s`, `omega_e_p_rad_s`, `dcm_p_eci` (a `Dcm<Plumbline, Eci>`), `x_b` (a unit vector:
//! no unit suffix). Frame tags: `eci`, `ecef`, `p` (plumbline), `ned`, `b` (body).
//! Non-dimensional quantities (§4.4) are suffixed `_nd` and appear only inside solvers.
//!
//! | suffix | unit | suffix | unit |
//! |---|---|---|---|
//! | `_m` | metre | `_rad` | radian |
//! | `_s` | second | `_rad_s` | radian per second |
//! | `_m_s` | metre per second | `_m3_s2` | m³/s² (gravitational parameter) |
//! | `_m_s2` | metre per second² | `_m2_s` / `_m2_s2` | specific angular momentum / energy |
//! | `_deg` | degree (RON files only) | `_nd` | non-dimensional, [`Scales`] |
//!
//! Angles: latitudes north-positive, longitudes east-positive, azimuths from north towards
//! east in [0, 2π), flight-path angles above the local horizontal.
//!
//! ## Modules
//! - [`wgs84`]: WGS-84 constants, μ, ω_E (NIMA TR8350.2), EGM96 J2.
//! - [`earth`]: [`Earth`], the body's constants (μ, R₀, f, ω_E, J2) as one value, WGS-84 by
//!   default; every Earth-dependent conversion has a method on it.
//! - [`scales`]: [`Scales`] (R₀, g₀ = μ/R₀² so the dimensionless μ is 1).
//! - [`dcm`]: [`Dcm`] and the frame markers.
//! - [`launch`]: [`LaunchSite`], launch azimuth (eq. (1), descending branch corrected),
//!   [`t_ep`], NED, 1_NG ([`north_pole_in`]), ω̄_E ([`earth_rotation_in`]), 1_HE
//!   ([`orbit_normal_eci`]).
//! - [`euler`]: [`PitchYawRoll`] (T_BP, eqs. (4)–(8)), [`YawPitchRoll`] (3-2-1 w.r.t. the
//!   geodetic launch-site NED, from a body → NED DCM or from body axes in ECI), [`BodyAxes`].
//! - [`body`]: [`ZeroSideslipFrame`] (§4.3 eqs. (5)–(9)), the heads-up axis (eq. (4)) and the
//!   heads-up / heads-down [`RollConvention`], total α.
//! - [`geodesy`]: latitude conversion (eq. (2)), geodetic ↔ ECEF, ECEF ↔ ECI.
//! - [`elements`]: [`OrbitalElements`] ↔ [`CartesianState`].
//! - [`spherical`]: [`SphericalState`] ↔ ECI (inertial and Earth-relative flavours).
//! - [`error`][]: [`FrameError`].
//!
//! ## Assumptions and limitations
//! - The ECI frame is frozen at launch with X through Greenwich (§3.1): no precession,
//!   nutation, polar motion or sidereal-time epoch; Earth rotation is a uniform ω_E about Z.
//! - The plumbline X axis follows eq. (3) (geocentric radial), not true gravity (§3.2's words).
//! - Launch azimuths are inertial (non-rotating Earth), as in eq. (1).
//! - Orbital elements are osculating two-body elements for a given μ (no J2 averaging).
//!
//! ## What it never touches
//! Gravity and atmosphere models (`ascent-models`), insertion conditions (`ascent-modes`),
//! solvers, file formats and serialisation (`ascent-sim::config`), time keeping (`ascent-sim`).
//!
//! # References
//! - Report, §3 (frames), §4.3–4.4, §6.1, §9 eqs. (4), (14).
//! - NIMA TR8350.2, *DoD World Geodetic System 1984*, 3rd ed. (2000).

pub mod body;
pub mod dcm;
pub mod earth;
pub mod elements;
pub mod error;
pub mod euler;
pub mod geodesy;
pub mod launch;
pub mod scales;
pub mod spherical;
pub mod wgs84;

pub use body::{RollConvention, ZeroSideslipFrame, heads_up_y_axis, total_angle_of_attack_rad};
pub use dcm::{Body, Dcm, Ecef, Eci, Ned, Plumbline};
pub use earth::Earth;
pub use elements::{CartesianState, OrbitalElements, flight_path_angle_rad};
pub use error::FrameError;
pub use euler::{BodyAxes, PitchYawRoll, YawPitchRoll};
pub use geodesy::Geodetic;
pub use launch::{
    LaunchSite, OrbitBranch, earth_rotation_in, launch_azimuth_rad, north_pole_in,
    orbit_normal_eci, t_ep,
};
pub use scales::Scales;
pub use spherical::SphericalState;
