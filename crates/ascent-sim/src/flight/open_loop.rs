//! Simple open-loop guidances that plug into the [`Guidance`] seam: a fixed inertial direction
//! ([`FixedDirection`]) and a plumbline pitch program ([`PitchProgram`]: vertical rise, pitch-over,
//! hold). They are the reference laws of the tests and a baseline for the closed-loop ones.

use super::guidance::{Guidance, NavState, VehicleStatus};
use super::options::LaunchFrames;
use ascent_frames::{Dcm, Eci, Plumbline};
use ascent_link::command::{Command, CommandError, DirectionLaw, GuidanceFailure};
use nalgebra::Vector3;

/// Burns along a fixed ECI direction at a fixed throttle, with an optional scheduled cut-off.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedDirection {
    /// Direction, ECI (any length > 0).
    pub u_eci: Vector3<f64>,
    /// Throttle η.
    pub throttle: f64,
    /// Cut-off instant, s since lift-off (`None`: burn to depletion).
    pub cutoff_at_s: Option<f64>,
}

impl Guidance for FixedDirection {
    fn update(
        &mut self,
        _t_s: f64,
        _nav: &NavState,
        _vehicle: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        let mut c = Command::burn(DirectionLaw::fixed(self.u_eci), self.throttle);
        c.cutoff_at_s = self.cutoff_at_s;
        Ok(c)
    }
}

/// A pitch program in the launch plumbline frame (§3.2): the body axis lies in the launch plane
/// (X_P up, Z_P downrange), at elevation ε(t) above the launch site's horizontal plane,
/// piecewise-linear in time and held outside the table:
/// ```text
/// 1_b,P = (sin ε, 0, cos ε),   1_b,ECI = T_EPᵀ 1_b,P
/// ```
/// Each cycle returns a [`DirectionLaw::Polyline`] through the program over the cycle, so the
/// direction varies continuously between updates.
#[derive(Debug, Clone, PartialEq)]
pub struct PitchProgram {
    dcm_eci_p: Dcm<Eci, Plumbline>,
    times_s: Vec<f64>,
    elevation_rad: Vec<f64>,
    /// Throttle η.
    pub throttle: f64,
    /// Length of the polyline handed over per cycle, s (the guidance period).
    pub horizon_s: f64,
    /// Cut-off instant, s since lift-off (`None`: burn to depletion).
    pub cutoff_at_s: Option<f64>,
}

impl PitchProgram {
    /// A program through (`times_s`, `elevation_rad`) (s since lift-off, rad above the site's
    /// horizontal plane).
    ///
    /// ```text
    /// >= 1 point, same lengths; times finite, strictly increasing; elevations finite;
    /// throttle finite, >= 0; horizon_s finite, > 0
    /// ```
    pub fn new(
        frames: &LaunchFrames,
        times_s: Vec<f64>,
        elevation_rad: Vec<f64>,
        throttle: f64,
        horizon_s: f64,
    ) -> Result<Self, CommandError> {
        if times_s.is_empty() || times_s.len() != elevation_rad.len() {
            return Err(CommandError::BadPolyline {
                reason: "pitch program needs matching, non-empty times and elevations",
                index: times_s.len().min(elevation_rad.len()),
            });
        }
        for (i, (t, e)) in times_s.iter().zip(&elevation_rad).enumerate() {
            if !t.is_finite() || !e.is_finite() {
                return Err(CommandError::NotFinite {
                    quantity: "pitch program point",
                    value: t + e,
                });
            }
            if i > 0 && *t <= times_s[i - 1] {
                return Err(CommandError::BadPolyline {
                    reason: "times not strictly increasing",
                    index: i,
                });
            }
        }
        if !throttle.is_finite() || throttle < 0.0 {
            return Err(CommandError::OutOfRange {
                quantity: "throttle",
                value: throttle,
                allowed: "finite, >= 0",
            });
        }
        if !horizon_s.is_finite() || horizon_s <= 0.0 {
            return Err(CommandError::OutOfRange {
                quantity: "horizon_s",
                value: horizon_s,
                allowed: "finite, > 0",
            });
        }
        Ok(Self {
            dcm_eci_p: frames.dcm_p_eci().transpose(),
            times_s,
            elevation_rad,
            throttle,
            horizon_s,
            cutoff_at_s: None,
        })
    }

    /// Vertical rise until `t_vertical_s`, a linear pitch-over to `hold_elevation_rad` ending at
    /// `t_kick_end_s`, then hold that inertial elevation.
    pub fn pitch_over_and_hold(
        frames: &LaunchFrames,
        t_vertical_s: f64,
        t_kick_end_s: f64,
        hold_elevation_rad: f64,
        horizon_s: f64,
    ) -> Result<Self, CommandError> {
        Self::new(
            frames,
            vec![t_vertical_s, t_kick_end_s],
            vec![core::f64::consts::FRAC_PI_2, hold_elevation_rad],
            1.0,
            horizon_s,
        )
    }

    /// Elevation ε(t), rad.
    pub fn elevation_rad(&self, t_s: f64) -> f64 {
        let n = self.times_s.len();
        if t_s <= self.times_s[0] {
            return self.elevation_rad[0];
        }
        if t_s >= self.times_s[n - 1] {
            return self.elevation_rad[n - 1];
        }
        let hi = self.times_s.partition_point(|&x| x <= t_s);
        let lo = hi - 1;
        let w = (t_s - self.times_s[lo]) / (self.times_s[hi] - self.times_s[lo]);
        self.elevation_rad[lo] * (1.0 - w) + self.elevation_rad[hi] * w
    }

    /// Body axis in ECI at `t_s`.
    pub fn direction_eci(&self, t_s: f64) -> Vector3<f64> {
        let e = self.elevation_rad(t_s);
        self.dcm_eci_p.apply(&Vector3::new(e.sin(), 0.0, e.cos()))
    }
}

impl Guidance for PitchProgram {
    fn update(
        &mut self,
        t_s: f64,
        _nav: &NavState,
        _vehicle: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        let end = t_s + self.horizon_s;
        let mut times = vec![t_s];
        times.extend(self.times_s.iter().copied().filter(|&k| k > t_s && k < end));
        times.push(end);
        let directions = times.iter().map(|&t| self.direction_eci(t)).collect();
        let mut c = Command::burn(
            DirectionLaw::Polyline { times_s: times, directions_eci: directions },
            self.throttle,
        );
        c.cutoff_at_s = self.cutoff_at_s;
        Ok(c)
    }
}
