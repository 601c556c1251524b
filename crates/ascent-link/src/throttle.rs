//! The closed-loop throttle law a [`crate::Command`] may carry ([`ThrottleLaw`]): the prescribed
//! throttle, the thrust-acceleration limit of report §4.7 eq. (42) and the dynamic-pressure
//! feedback q ≤ q_max of §4.7 eqs. (49)–(52), evaluated by the simulator at the start of
//! **every integration step** (a zero-order hold at the integration rate, 100 Hz) rather than
//! once per guidance cycle: a 1 Hz update is too slow for a feedback loop whose look-ahead δ
//! is about one second.
//!
//! ```text
//! η_a  = min(η_prb, a_max m / T_vac)                        (42), no back-pressure term
//! q'   = a_q η + b_q                                        (49) (ascent_endo::q_rate)
//! η    = clamp((q_max − q − b_q δ)/(a_q δ), η_min, η_a)     (51)–(52) (ascent_endo::max_q_throttle)
//! ```
//!
//! T_vac is the rated vacuum thrust of the core's liquid engines at η = 1, m the current mass.
//! Eq. (42) is used without the back-pressure term on purpose: it is the form the endo
//! guidance's mass model assumes (`ascent_endo::dynamics::Phase`), so the flown and the
//! predicted throttle agree whenever the q feedback is inactive. Holding η over a step keeps
//! the simulator's mass an exact quadrature (the mass flow depends on the discrete state only).

use crate::command::CommandError;

/// The eq. (49) coefficients and their evaluation, for the simulator that feeds
/// [`ThrottleInputs::q_rate`].
pub use ascent_endo::{QRate, q_rate};

/// The q ≤ q_max feedback of §4.7 eqs. (49)–(52).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QFeedback {
    /// Dynamic-pressure limit q_max, Pa.
    /// ```text
    /// finite, > 0
    /// ```
    pub q_max_pa: f64,
    /// Look-ahead δ of eq. (51), s.
    /// ```text
    /// finite, > 0
    /// ```
    pub delta_s: f64,
}

/// A throttle law evaluated by the simulator at every integration step (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrottleLaw {
    /// Prescribed throttle η_prb (fraction of rated vacuum thrust; each engine clamps it into
    /// its range).
    /// ```text
    /// finite, > 0
    /// ```
    pub prescribed: f64,
    /// Vacuum thrust-acceleration limit a_max of eq. (42), m/s² (`None`: unlimited).
    /// ```text
    /// finite, > 0 if given
    /// ```
    pub accel_limit_m_s2: Option<f64>,
    /// The q ≤ q_max feedback (`None`: off).
    pub q_feedback: Option<QFeedback>,
}

/// What the simulator knows at the start of a step, for [`ThrottleLaw::throttle`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrottleInputs {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Rated vacuum thrust of the core's liquid engines at η = 1, N.
    pub vacuum_thrust_newton: f64,
    /// Their smallest throttle η_min.
    pub throttle_min: f64,
    /// Dynamic pressure q, Pa.
    pub q_pa: f64,
    /// The coefficients of eq. (49) (`None` in vacuum).
    pub q_rate: Option<QRate>,
}

fn positive(quantity: &'static str, v: f64) -> Result<(), CommandError> {
    if !v.is_finite() {
        return Err(CommandError::NotFinite { quantity, value: v });
    }
    if v <= 0.0 {
        return Err(CommandError::OutOfRange { quantity, value: v, allowed: "> 0" });
    }
    Ok(())
}

impl ThrottleLaw {
    /// Checks the ranges stated on the fields.
    pub fn validate(&self) -> Result<(), CommandError> {
        positive("throttle law prescribed throttle", self.prescribed)?;
        if let Some(a) = self.accel_limit_m_s2 {
            positive("throttle law acceleration limit (m/s^2)", a)?;
        }
        if let Some(q) = self.q_feedback {
            positive("throttle law q_max (Pa)", q.q_max_pa)?;
            positive("throttle law look-ahead delta (s)", q.delta_s)?;
        }
        Ok(())
    }

    /// The acceleration-limited throttle η_a = min(η_prb, a_max m / T_vac) (eq. 42).
    pub fn acceleration_limited(&self, mass_kg: f64, vacuum_thrust_newton: f64) -> f64 {
        match self.accel_limit_m_s2 {
            Some(a) if vacuum_thrust_newton > 0.0 => {
                self.prescribed.min(a * mass_kg / vacuum_thrust_newton)
            }
            _ => self.prescribed,
        }
    }

    /// The throttle to fly over the coming step (module doc).
    pub fn throttle(&self, x: &ThrottleInputs) -> f64 {
        let eta_a = self.acceleration_limited(x.mass_kg, x.vacuum_thrust_newton);
        match (self.q_feedback, x.q_rate) {
            (Some(f), Some(rate)) => ascent_endo::max_q_throttle(
                x.q_pa,
                f.q_max_pa,
                &rate,
                f.delta_s,
                x.throttle_min.min(eta_a),
                eta_a,
            ),
            _ => eta_a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. (42) caps the throttle at a_max m / T_vac; the q feedback lowers it further when q
    /// is about to exceed q_max, never below η_min.
    #[test]
    fn acceleration_limit_and_q_feedback() {
        let law = ThrottleLaw {
            prescribed: 1.0,
            accel_limit_m_s2: Some(4.0 * 9.80665),
            q_feedback: Some(QFeedback { q_max_pa: 18_000.0, delta_s: 1.0 }),
        };
        law.validate().unwrap();
        let base = ThrottleInputs {
            mass_kg: 50_000.0,
            vacuum_thrust_newton: 2.3e6,
            throttle_min: 0.4,
            q_pa: 1000.0,
            q_rate: None,
        };
        let eta = law.throttle(&base);
        assert!((eta - 4.0 * 9.80665 * 50_000.0 / 2.3e6).abs() < 1e-15);
        let heavy = ThrottleInputs { mass_kg: 130_000.0, ..base };
        assert_eq!(law.throttle(&heavy), 1.0);
        let rising = ThrottleInputs {
            q_pa: 17_900.0,
            q_rate: Some(ascent_endo::QRate { a_q_pa_s: 200.0, b_q_pa_s: 0.0 }),
            ..heavy
        };
        let eta = law.throttle(&rising);
        assert!((17_900.0 + 200.0 * eta - 18_000.0).abs() < 1e-9, "eta {eta}");
        let fast = ThrottleInputs {
            q_rate: Some(ascent_endo::QRate { a_q_pa_s: 400.0, b_q_pa_s: 5000.0 }),
            ..rising
        };
        assert_eq!(law.throttle(&fast), 0.4);
        let bad = ThrottleLaw { prescribed: f64::NAN, ..law };
        assert!(bad.validate().is_err());
    }
}
