//! Simulation time as an integer tick count ([`SimTime`], nanoseconds since lift-off), so that
//! event instants and step ends are exact and time never accumulates `t += dt` in `f64`
//! (style.md L7, after Basilisk's `sec2nano` and hifitime).

use std::fmt;

/// Ticks per second: one tick is one nanosecond.
pub const TICKS_PER_SECOND: u64 = 1_000_000_000;

/// A simulation instant or duration: nanoseconds since lift-off (the epoch at which the ECI frame
/// is frozen, `ascent_frames` §3.1). `u64` covers 584 years.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct SimTime(u64);

impl SimTime {
    /// Lift-off (or a zero duration).
    pub const ZERO: Self = Self(0);
    /// The latest representable instant (used as "never").
    pub const MAX: Self = Self(u64::MAX);

    /// From a tick count (ns).
    pub const fn from_ticks(ticks: u64) -> Self {
        Self(ticks)
    }

    /// From whole milliseconds.
    pub const fn from_millis(ms: u64) -> Self {
        Self(ms * 1_000_000)
    }

    /// From whole seconds.
    pub const fn from_secs(s: u64) -> Self {
        Self(s * TICKS_PER_SECOND)
    }

    /// From seconds, rounded to the nearest tick; `None` for NaN, negative or too large values.
    pub fn from_seconds(seconds: f64) -> Option<Self> {
        if !seconds.is_finite() || seconds < 0.0 {
            return None;
        }
        let ticks = (seconds * TICKS_PER_SECOND as f64).round();
        if ticks >= u64::MAX as f64 { None } else { Some(Self(ticks as u64)) }
    }

    /// From seconds, rounded to the nearest tick and clamped into [0, [`SimTime::MAX`]] (NaN
    /// maps to [`SimTime::MAX`]: "never").
    pub fn from_seconds_saturating(seconds: f64) -> Self {
        if seconds.is_nan() {
            return Self::MAX;
        }
        if seconds <= 0.0 {
            return Self::ZERO;
        }
        Self::from_seconds(seconds).unwrap_or(Self::MAX)
    }

    /// The tick count (ns).
    pub const fn ticks(self) -> u64 {
        self.0
    }

    /// Seconds as `f64` (exact to the f64 rounding of the tick count: 1 ns resolution up to
    /// 104 days).
    pub fn seconds(self) -> f64 {
        // Split to keep full precision: whole seconds and the nanosecond remainder.
        (self.0 / TICKS_PER_SECOND) as f64 + (self.0 % TICKS_PER_SECOND) as f64 * 1e-9
    }

    /// `self + d`, saturating at [`SimTime::MAX`].
    pub const fn saturating_add(self, d: Self) -> Self {
        Self(self.0.saturating_add(d.0))
    }

    /// `self − d`, saturating at zero.
    pub const fn saturating_sub(self, d: Self) -> Self {
        Self(self.0.saturating_sub(d.0))
    }

    /// Seconds from `earlier` to `self` (negative if `self` is earlier), exact in ticks.
    pub fn seconds_since(self, earlier: Self) -> f64 {
        if self >= earlier {
            Self(self.0 - earlier.0).seconds()
        } else {
            -Self(earlier.0 - self.0).seconds()
        }
    }

    /// The first multiple of `period` (counted from `origin`) strictly after `self`;
    /// [`SimTime::MAX`] for a zero period or on overflow.
    pub fn next_multiple_after(self, origin: Self, period: Self) -> Self {
        if period.0 == 0 {
            return Self::MAX;
        }
        if self < origin {
            return origin;
        }
        let k = (self.0 - origin.0) / period.0 + 1;
        k.checked_mul(period.0).and_then(|d| origin.0.checked_add(d)).map_or(Self::MAX, Self)
    }
}

impl fmt::Display for SimTime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{:09} s", self.0 / TICKS_PER_SECOND, self.0 % TICKS_PER_SECOND)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_round_trip_to_the_tick() {
        let t = SimTime::from_seconds(81.790_211_234).unwrap();
        assert_eq!(t.ticks(), 81_790_211_234);
        assert_eq!(SimTime::from_seconds(t.seconds()), Some(t));
        assert_eq!(SimTime::from_seconds(-1.0), None);
        assert_eq!(SimTime::from_seconds(f64::NAN), None);
        assert_eq!(SimTime::from_seconds_saturating(-3.0), SimTime::ZERO);
        assert_eq!(format!("{}", SimTime::from_millis(1_500)), "1.500000000 s");
    }

    #[test]
    fn a_million_steps_land_exactly_on_the_grid() {
        // 10^6 steps of 10 ms in ticks are exactly 10^4 s; the same sum in f64 drifts.
        let dt = SimTime::from_millis(10);
        let mut t = SimTime::ZERO;
        let mut t_f64 = 0.0_f64;
        for _ in 0..1_000_000 {
            t = t.saturating_add(dt);
            t_f64 += 0.01;
        }
        assert_eq!(t, SimTime::from_secs(10_000));
        assert!((t_f64 - 10_000.0).abs() > 1e-9, "f64 accumulation happened to be exact");
    }

    #[test]
    fn next_multiple_is_strictly_after() {
        let p = SimTime::from_secs(1);
        let o = SimTime::from_millis(250);
        assert_eq!(SimTime::from_millis(250).next_multiple_after(o, p), SimTime::from_millis(1250));
        assert_eq!(
            SimTime::from_millis(1249).next_multiple_after(o, p),
            SimTime::from_millis(1250)
        );
        assert_eq!(SimTime::ZERO.next_multiple_after(o, p), o);
        assert_eq!(o.next_multiple_after(o, SimTime::ZERO), SimTime::MAX);
    }
}
