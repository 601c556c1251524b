//! The optional `earth` block of a launch-site or mission file: the constants of the body the
//! mission flies about ([`ascent_frames::Earth`]: μ, R₀, flattening, ω_E, J2) and whether the
//! simulator's gravity includes J2. Every field defaults to WGS-84 (EGM96 J2) and J2 gravity to
//! off (the report's central field, §4.4).
//!
//! A mission's block, when written, is the mission's Earth; otherwise the site's block;
//! otherwise WGS-84. Fields a block leaves out take their WGS-84 values, not the other block's.
//! Guidance (the scales of §4.4 and ω̄_E of eq. (14)), simulator (gravity, geodetic altitude,
//! the rotating atmosphere), target altitudes (above R₀), the initial state and the printed
//! orbital elements all read the one resolved value.

use serde::Deserialize;

use ascent_frames::Earth;

use super::error::ConfigError;
use super::source::{Source, join, limit_text, value_text};

/// The `earth` block as written.
///
/// ```text
/// mu_m3_s2:            1e11 to 1e18, default 3.986004418e14 (WGS-84)
/// equatorial_radius_m: 1e5 to 1e8, default 6378137 (WGS-84)
/// flattening:          0 to 0.1, default 1/298.257223563 (WGS-84; 0 is a sphere)
/// rotation_rate_rad_s: -1e-3 to 1e-3, default 7.292115e-5 (WGS-84)
/// j2:                  0 to 0.01, default 1.08262668e-3 (EGM96)
/// j2_gravity:          bool, default false (the simulator's gravity is the central field)
/// ```
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EarthDto {
    /// Gravitational parameter, m³/s².
    #[serde(default)]
    pub mu_m3_s2: Option<f64>,
    /// Equatorial radius R₀, m.
    #[serde(default)]
    pub equatorial_radius_m: Option<f64>,
    /// Flattening f of the reference ellipsoid.
    #[serde(default)]
    pub flattening: Option<f64>,
    /// Rotation rate, rad/s.
    #[serde(default)]
    pub rotation_rate_rad_s: Option<f64>,
    /// Second zonal harmonic.
    #[serde(default)]
    pub j2: Option<f64>,
    /// Whether the simulator's gravity includes J2.
    #[serde(default)]
    pub j2_gravity: Option<bool>,
}

/// Where a mission's Earth comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EarthOrigin {
    /// No block anywhere: WGS-84.
    Default,
    /// The launch-site file's block.
    Site,
    /// The mission file's block.
    Mission,
}

/// A validated Earth: the constants and the simulator's gravity choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthSettings {
    /// The body's constants.
    pub earth: Earth,
    /// Whether the simulated gravity includes J2 (the guidance always uses the central field).
    pub j2_gravity: bool,
    /// Which file set them.
    pub origin: EarthOrigin,
}

impl Default for EarthSettings {
    fn default() -> Self {
        Self { earth: Earth::WGS84, j2_gravity: false, origin: EarthOrigin::Default }
    }
}

impl EarthSettings {
    /// One line for `check` and the plan text, e.g. `WGS-84 (default), central gravity`.
    pub fn describe(&self) -> String {
        let gravity = if self.j2_gravity { "J2 gravity" } else { "central gravity" };
        let body = if self.earth == Earth::WGS84 {
            "WGS-84".to_owned()
        } else {
            let e = &self.earth;
            format!(
                "mu {:.9e} m^3/s^2, R0 {:.1} m, f {:.9}, omega {:.6e} rad/s, J2 {:.6e}",
                e.mu_m3_s2, e.equatorial_radius_m, e.flattening, e.rotation_rate_rad_s, e.j2
            )
        };
        let from = match self.origin {
            EarthOrigin::Default => "default",
            EarthOrigin::Site => "from the launch-site file",
            EarthOrigin::Mission => "from the mission file",
        };
        format!("{body} ({from}), {gravity} in the simulator")
    }
}

/// Validates the `earth` block at `at` of `src`; the fields it leaves out are listed in
/// `defaults` with their WGS-84 values.
pub fn earth_from_dto(
    src: &Source,
    at: &str,
    dto: &EarthDto,
    origin: EarthOrigin,
    defaults: &mut Vec<String>,
) -> Result<EarthSettings, ConfigError> {
    let wgs = Earth::WGS84;
    let written = [
        dto.mu_m3_s2.is_some(),
        dto.equatorial_radius_m.is_some(),
        dto.flattening.is_some(),
        dto.rotation_rate_rad_s.is_some(),
        dto.j2.is_some(),
    ];
    let wgs_values = [
        "3.986004418e14 (WGS-84)",
        "6378137 (WGS-84)",
        "1/298.257223563 (WGS-84)",
        "7.292115e-5 (WGS-84)",
        "1.08262668e-3 (EGM96)",
    ];
    for (((field, _, _), given), value) in Earth::bounds().zip(written).zip(wgs_values) {
        if !given {
            defaults.push(format!("{} = {value}", join(at, field)));
        }
    }
    if dto.j2_gravity.is_none() {
        defaults
            .push(format!("{} = false (central gravity in the simulator)", join(at, "j2_gravity")));
    }
    let given = [
        dto.mu_m3_s2.unwrap_or(wgs.mu_m3_s2),
        dto.equatorial_radius_m.unwrap_or(wgs.equatorial_radius_m),
        dto.flattening.unwrap_or(wgs.flattening),
        dto.rotation_rate_rad_s.unwrap_or(wgs.rotation_rate_rad_s),
        dto.j2.unwrap_or(wgs.j2),
    ];
    for ((field, lo, hi), v) in Earth::bounds().zip(given) {
        if !(v.is_finite() && (lo..=hi).contains(&v)) {
            let range = format!("{} to {}", limit_text(lo), limit_text(hi));
            return Err(src.invalid(&join(at, field), value_text(v), range));
        }
    }
    let [mu, r0, f, w, j2] = given;
    // The bounds above are `Earth::new`'s, so it accepts these; the mapping keeps the message.
    let earth = Earth::new(mu, r0, f, w, j2)
        .map_err(|e| src.invalid(at, format!("{e}"), "the ranges of docs/mission-format.md"))?;
    Ok(EarthSettings { earth, j2_gravity: dto.j2_gravity.unwrap_or(false), origin })
}
