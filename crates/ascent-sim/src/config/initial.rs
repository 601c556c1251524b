//! The initial state of a mission: on the pad with a vertical rise, an ECI state, or a
//! spherical state ([`InitialStateDto`] as written, [`InitialState`] validated).

use nalgebra::Vector3;
use serde::Deserialize;

use super::error::ConfigError;
use super::limits::MAX_TIME_SINCE_LAUNCH_S;
use super::source::{Source, join};

/// Which velocity the spherical form describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum VelocityFrame {
    /// Inertial speed, flight-path angle and azimuth.
    Inertial,
    /// Earth-relative (rotating-frame) speed, flight-path angle and azimuth.
    EarthRelative,
}

/// The initial state as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InitialStateDto {
    /// At rest on the launch pad; the vehicle rises vertically at full thrust for
    /// `vertical_rise_s` before guidance starts (5 s for the X-33, §6.2; 6 s for Ares I,
    /// §12.2.1).
    ///
    /// ```text
    /// vertical_rise_s: 0 to 60
    /// ```
    OnPad {
        /// Vertical-rise duration, s.
        vertical_rise_s: f64,
    },
    /// Position and velocity in ECI (X through Greenwich at lift-off, Z north; §3.1).
    ///
    /// ```text
    /// |r_eci_m| >= R0 - 1 km and <= 1e8 m; |v_eci_m_s| <= 20000 m/s
    /// time_since_launch_s 0 to 86400
    /// ```
    Eci {
        /// Position, m.
        r_eci_m: [f64; 3],
        /// Velocity, m/s.
        v_eci_m_s: [f64; 3],
        /// Time since lift-off, s.
        time_since_launch_s: f64,
    },
    /// Spherical state: r = R₀ + altitude, geocentric latitude, Earth-fixed longitude.
    ///
    /// ```text
    /// altitude_m -1000 to 1e7; speed_m_s 0 to 20000; flight_path_angle_deg -90 to 90
    /// azimuth_deg -360 to 360 (from north, towards east); latitude_deg -90 < x < 90
    /// longitude_deg -360 to 360; time_since_launch_s 0 to 86400
    /// ```
    Spherical {
        /// Altitude above R₀, m.
        altitude_m: f64,
        /// Speed, m/s.
        speed_m_s: f64,
        /// Flight-path angle above the local horizontal, deg.
        flight_path_angle_deg: f64,
        /// Velocity azimuth from north towards east, deg.
        azimuth_deg: f64,
        /// Geocentric latitude, deg.
        latitude_deg: f64,
        /// Earth-fixed longitude (east), deg.
        longitude_deg: f64,
        /// Time since lift-off, s.
        time_since_launch_s: f64,
        /// Whether speed, γ and azimuth are inertial or Earth-relative.
        velocity: VelocityFrame,
    },
}

/// A validated initial state (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialState {
    /// On the pad.
    OnPad {
        /// Vertical-rise duration, s.
        vertical_rise_s: f64,
    },
    /// ECI state.
    Eci {
        /// Position, m.
        r_eci_m: Vector3<f64>,
        /// Velocity, m/s.
        v_eci_m_s: Vector3<f64>,
        /// Time since lift-off, s.
        time_since_launch_s: f64,
    },
    /// Spherical state.
    Spherical {
        /// Altitude above R₀, m.
        altitude_m: f64,
        /// Speed, m/s.
        speed_m_s: f64,
        /// Flight-path angle, rad.
        flight_path_angle_rad: f64,
        /// Azimuth, rad.
        azimuth_rad: f64,
        /// Geocentric latitude, rad.
        latitude_rad: f64,
        /// Earth-fixed longitude, rad.
        longitude_rad: f64,
        /// Time since lift-off, s.
        time_since_launch_s: f64,
        /// Velocity frame.
        velocity: VelocityFrame,
    },
}

/// Validates the initial-state block.
pub fn initial_state(
    src: &Source,
    dto: &InitialStateDto,
    earth: &ascent_frames::Earth,
) -> Result<InitialState, ConfigError> {
    let at = "initial_state";
    let f = |n: &str| join(at, n);
    Ok(match *dto {
        InitialStateDto::OnPad { vertical_rise_s } => InitialState::OnPad {
            vertical_rise_s: src.within(&f("vertical_rise_s"), vertical_rise_s, 0.0, 60.0, " s")?,
        },
        InitialStateDto::Eci { r_eci_m, v_eci_m_s, time_since_launch_s } => {
            for k in 0..3 {
                src.finite(&format!("{at}.r_eci_m[{k}]"), r_eci_m[k])?;
                src.finite(&format!("{at}.v_eci_m_s[{k}]"), v_eci_m_s[k])?;
            }
            let r = Vector3::from(r_eci_m);
            let v = Vector3::from(v_eci_m_s);
            let lo = earth.equatorial_radius_m - 1000.0;
            if !(lo..=1e8).contains(&r.norm()) {
                return Err(src.invalid(
                    &f("r_eci_m"),
                    format!("|r| = {:.1} m", r.norm()),
                    format!("{lo} to 1e8 m from the Earth's centre"),
                ));
            }
            if v.norm() > 20_000.0 {
                return Err(src.invalid(
                    &f("v_eci_m_s"),
                    format!("|v| = {:.1} m/s", v.norm()),
                    "<= 20000 m/s",
                ));
            }
            InitialState::Eci {
                r_eci_m: r,
                v_eci_m_s: v,
                time_since_launch_s: time_since_launch(
                    src,
                    &f("time_since_launch_s"),
                    time_since_launch_s,
                )?,
            }
        }
        InitialStateDto::Spherical {
            altitude_m,
            speed_m_s,
            flight_path_angle_deg,
            azimuth_deg,
            latitude_deg,
            longitude_deg,
            time_since_launch_s,
            velocity,
        } => InitialState::Spherical {
            altitude_m: src.within(&f("altitude_m"), altitude_m, -1000.0, 1e7, " m")?,
            speed_m_s: src.within(&f("speed_m_s"), speed_m_s, 0.0, 20_000.0, " m/s")?,
            flight_path_angle_rad: src
                .within(&f("flight_path_angle_deg"), flight_path_angle_deg, -90.0, 90.0, " deg")?
                .to_radians(),
            azimuth_rad: src
                .within(&f("azimuth_deg"), azimuth_deg, -360.0, 360.0, " deg")?
                .to_radians(),
            latitude_rad: src
                .strictly_within(&f("latitude_deg"), latitude_deg, -90.0, 90.0, " deg")?
                .to_radians(),
            longitude_rad: src
                .within(&f("longitude_deg"), longitude_deg, -360.0, 360.0, " deg")?
                .to_radians(),
            time_since_launch_s: time_since_launch(
                src,
                &f("time_since_launch_s"),
                time_since_launch_s,
            )?,
            velocity,
        },
    })
}

/// A time since lift-off, 0 to [`MAX_TIME_SINCE_LAUNCH_S`].
fn time_since_launch(src: &Source, field: &str, t: f64) -> Result<f64, ConfigError> {
    src.within(field, t, 0.0, MAX_TIME_SINCE_LAUNCH_S, " s")
}

impl std::fmt::Display for VelocityFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            VelocityFrame::Inertial => "inertial",
            VelocityFrame::EarthRelative => "Earth-relative",
        })
    }
}
