//! [`Progress`]: a [`Guidance`] wrapper that reports a long flight's progress on stderr — once
//! the run has taken [`PROGRESS_AFTER_S`] of wall time, then every [`PROGRESS_EVERY_S`]: the
//! simulated time, altitude above R₀, inertial speed, mass and the failed guidance cycles so far,
//! so that a flight whose guidance keeps failing is never silent. Off for library callers
//! ([`super::FlyOptions::progress`]); the CLI turns it on.

use std::time::Instant;

use crate::flight::{Command, FlightEvent, Guidance, GuidanceFailure, NavState, VehicleStatus};

/// Wall time before the first progress line, s.
pub const PROGRESS_AFTER_S: f64 = 2.0;
/// Wall time between progress lines, s.
pub const PROGRESS_EVERY_S: f64 = 2.0;

/// The wrapper (module doc).
pub struct Progress<'a, G: Guidance> {
    inner: &'a mut G,
    label: &'a str,
    enabled: bool,
    start: Instant,
    next_print_s: f64,
    failures: u64,
    cycles: u64,
    reference_radius_m: f64,
}

impl<'a, G: Guidance> Progress<'a, G> {
    /// Wraps `inner`; prints only when `enabled`; altitudes above `reference_radius_m` (R₀ of
    /// the mission Earth).
    pub fn new(inner: &'a mut G, label: &'a str, enabled: bool, reference_radius_m: f64) -> Self {
        Self {
            reference_radius_m,
            inner,
            label,
            enabled,
            start: Instant::now(),
            next_print_s: PROGRESS_AFTER_S,
            failures: 0,
            cycles: 0,
        }
    }
}

impl<G: Guidance> Guidance for Progress<'_, G> {
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        vehicle: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        let out = self.inner.update(t_s, nav, vehicle);
        self.cycles += 1;
        if out.is_err() {
            self.failures += 1;
        }
        if self.enabled {
            let wall = self.start.elapsed().as_secs_f64();
            if wall >= self.next_print_s {
                self.next_print_s = wall + PROGRESS_EVERY_S;
                eprintln!(
                    "  … {}: t = {:.0} s, altitude {:.1} km, speed {:.0} m/s, mass {:.0} kg, {} of {} guidance cycles failed ({:.0} s wall)",
                    self.label,
                    t_s,
                    (nav.r_eci_m.norm() - self.reference_radius_m) / 1e3,
                    nav.v_eci_m_s.norm(),
                    nav.mass_kg,
                    self.failures,
                    self.cycles,
                    wall
                );
            }
        }
        out
    }

    fn on_event(&mut self, event: &FlightEvent) {
        self.inner.on_event(event);
    }
}
