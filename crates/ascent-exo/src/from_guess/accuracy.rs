//! [`GuessAccuracy`]: what the caller knows about how far its [`ExoGuess`] is from the optimum
//! it approximates, its validation, and the test [`GuessAccuracy::admits`] that a root is
//! consistent with it. Used by [`crate::solve_guarded`] (its module doc says why): a root the
//! stated accuracy excludes is not the optimum the guess approximates, so it is compared with
//! the cold start's extremal.
//!
//! Each bound has a value meaning "no bound" (u = ∞, angle = π, factor = ∞, coast floor = ∞),
//! so a caller states only what it knows ([`GuessAccuracy::none`] and struct update syntax).

use super::{ExoGuess, out_of_range};
use crate::error::ExoError;
use crate::solution::ExoSolution;
use nalgebra::Vector3;

/// Bounds on the error of an [`ExoGuess`] with respect to the optimum it approximates (all
/// hold at once). SI; angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuessAccuracy {
    /// u with |t_guess − t_opt| ≤ u·t_opt for the final burn, in [0, ∞]: the optimum's final
    /// burn lies in [t_guess/(1 + u), t_guess/(1 − u)] (no upper end for u ≥ 1).
    pub final_burn_rel: f64,
    /// Largest angle between `primer_eci` and the optimum's initial primer (the initial
    /// thrust direction), rad, in [0, π] (π: no bound).
    pub primer_angle_rad: f64,
    /// Largest angle between `primer_rate_eci_per_s` and the optimum's, rad, in [0, π].
    pub primer_rate_angle_rad: f64,
    /// f with ‖rate_guess‖/‖rate_opt‖ in [1/f, f] for the primer rate, in [1, ∞].
    pub primer_rate_norm_factor: f64,
    /// c with |t_guess − t_opt| ≤ max(c·t_opt, `coast_floor_s`) for every coast, in [0, ∞].
    pub coast_rel: f64,
    /// The absolute floor of the coast bound, s, in [0, ∞] (∞: no bound on the coasts).
    pub coast_floor_s: f64,
}

impl GuessAccuracy {
    /// No bound on anything (admits every root).
    pub fn none() -> Self {
        Self {
            final_burn_rel: f64::INFINITY,
            primer_angle_rad: std::f64::consts::PI,
            primer_rate_angle_rad: std::f64::consts::PI,
            primer_rate_norm_factor: f64::INFINITY,
            coast_rel: f64::INFINITY,
            coast_floor_s: f64::INFINITY,
        }
    }

    /// Checks the ranges of the fields (NaN rejected).
    pub fn validate(&self) -> Result<(), ExoError> {
        let pi = std::f64::consts::PI;
        let inf = f64::INFINITY;
        let checks = [
            ("accuracy.final_burn_rel", self.final_burn_rel, 0.0, inf),
            ("accuracy.primer_angle_rad", self.primer_angle_rad, 0.0, pi),
            ("accuracy.primer_rate_angle_rad", self.primer_rate_angle_rad, 0.0, pi),
            ("accuracy.primer_rate_norm_factor", self.primer_rate_norm_factor, 1.0, inf),
            ("accuracy.coast_rel", self.coast_rel, 0.0, inf),
            ("accuracy.coast_floor_s", self.coast_floor_s, 0.0, inf),
        ];
        for (field, value, min, max) in checks {
            if !(min..=max).contains(&value) {
                return Err(out_of_range(field, 0, value, min, max));
            }
        }
        Ok(())
    }

    /// Whether `root` could be the optimum that `guess` approximates with this accuracy:
    /// its final burn, initial primer direction, primer-rate direction and magnitude and its
    /// coasts are all within the stated bounds of the guess's. An angle involving a zero
    /// vector is not tested (undefined).
    pub fn admits(&self, guess: &ExoGuess, root: &ExoSolution) -> bool {
        let t = root.final_burn_duration_s();
        let u = self.final_burn_rel;
        let burn_ok = t >= guess.final_burn_s / (1.0 + u)
            && (u >= 1.0 || t <= guess.final_burn_s / (1.0 - u));
        let r = root.to_guess();
        let angle_ok = |a: &Vector3<f64>, b: &Vector3<f64>, max: f64| {
            let (na, nb) = (a.norm(), b.norm());
            na == 0.0 || nb == 0.0 || (a.dot(b) / (na * nb)).clamp(-1.0, 1.0).acos() <= max
        };
        let (rate_g, rate_r) = (guess.primer_rate_eci_per_s.norm(), r.primer_rate_eci_per_s.norm());
        let f = self.primer_rate_norm_factor;
        let norm_ok =
            rate_g == 0.0 || rate_r == 0.0 || (rate_g <= f * rate_r && rate_r <= f * rate_g);
        let coast_ok = guess.coast_durations_s.iter().zip(&r.coast_durations_s).all(|(g, t)| {
            // c·t with c = ∞ and t = 0 would be NaN: a zero coast leaves the floor alone.
            let rel = if *t > 0.0 { self.coast_rel * t } else { 0.0 };
            (g - t).abs() <= rel.max(self.coast_floor_s)
        });
        burn_ok
            && coast_ok
            && angle_ok(&guess.primer_eci, &r.primer_eci, self.primer_angle_rad)
            && angle_ok(
                &guess.primer_rate_eci_per_s,
                &r.primer_rate_eci_per_s,
                self.primer_rate_angle_rad,
            )
            && norm_ok
    }
}
