//! The reduced cost along each interior coast, [`ExoSolution::coast_curvature`]: the final
//! burn (∝ the propellant cost J of §7.3 eq. 9, the first burns being fixed) of the
//! neighbouring extremals with that coast *frozen* at t_c − δ, t_c, t_c + δ — every other
//! unknown re-solved by the dog-leg from the solution, the coast's switching row (eq. 37)
//! replaced by z_c = z_c(t_c ± δ), ω held at the solution's (one smooth model).
//!
//! Two things follow from the three final burns (reported, `docs/vv/exo-robustness.md`):
//! - the second difference is the second-order condition along the coast: ≥ 0 at a minimum
//!   of the reduced cost J*(t_c), < 0 at a maximum. It is a second-order necessary condition
//!   in one direction of the free parameters, not the full Jacobi condition;
//! - the central first difference measures how far the switching condition H₀(τ_OMS⁺) = 0
//!   is from dJ*/dt_c = 0 in the report's hybrid coast (Kepler state, linear-gravity costate
//!   eq. 15: not the adjoint of the state it accompanies, so eq. 37 is stationarity only
//!   approximately); −slope/curvature estimates the coast offset to the reduced-cost minimum.

use crate::dogleg::{self, NonlinearSystem, Termination};
use crate::error::ExoError;
use crate::node::block;
use crate::shooting::{NdArc, Shooting};
use crate::solution::ExoSolution;
use crate::solver::SolverOptions;
use ascent_modes::TerminalConditions;
use nalgebra::{DMatrix, DVector};

/// The shooting system with coast `arc`'s switching row replaced by z_c − target.
struct Frozen<'a> {
    sys: &'a Shooting<'a>,
    row: usize,
    col: usize,
    target: f64,
}

impl NonlinearSystem for Frozen<'_> {
    fn dim(&self) -> usize {
        self.sys.layout.n
    }
    fn residual(&self, z: &DVector<f64>) -> Option<DVector<f64>> {
        let mut s = self.sys.residual_checked(z).ok()?;
        s[self.row] = z[self.col] - self.target;
        Some(s)
    }
    fn jacobian(&self, z: &DVector<f64>) -> Option<DMatrix<f64>> {
        let mut j = self.sys.jacobian_checked(z).ok()?;
        j.row_mut(self.row).fill(0.0);
        j[(self.row, self.col)] = 1.0;
        Some(j)
    }
}

/// The final burns of the extremals with one interior coast frozen at t_c − δ, t_c, t_c + δ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoastCurvature {
    /// Arc index of the coast.
    pub arc: usize,
    /// Its duration, s.
    pub duration_s: f64,
    /// δ, s.
    pub step_s: f64,
    /// Final burn with the coast at t_c − δ, s.
    pub final_burn_minus_s: f64,
    /// Final burn at t_c, s (ω held).
    pub final_burn_s: f64,
    /// Final burn with the coast at t_c + δ, s.
    pub final_burn_plus_s: f64,
}

impl CoastCurvature {
    /// Second difference of the final burn, s (≥ 0 at a minimum along the coast).
    pub fn second_difference_s(&self) -> f64 {
        self.final_burn_minus_s + self.final_burn_plus_s - 2.0 * self.final_burn_s
    }
    /// Central estimate of d(final burn)/d(coast), s/s (0 where eq. 37 is exact stationarity).
    pub fn slope(&self) -> f64 {
        (self.final_burn_plus_s - self.final_burn_minus_s) / (2.0 * self.step_s)
    }
    /// Coast change to the minimum of the quadratic through the three points, s (−slope /
    /// curvature); NaN unless the second difference is positive.
    pub fn offset_to_minimum_s(&self) -> f64 {
        let d2 = self.second_difference_s();
        if d2 > 0.0 { -self.slope() * self.step_s * self.step_s / d2 } else { f64::NAN }
    }
}

impl ExoSolution {
    /// The frozen-coast extremals at ± `step_s` around every coast that is interior by more
    /// than `step_s` (module doc of `optimality/coast_curvature.rs`); `mode` must be the one
    /// solved. Costs three dog-leg solves per coast from this solution (the centre one
    /// converges at once). Errors: [`ExoError::InvalidInput`] for a non-positive or
    /// non-finite step; [`ExoError::NotConverged`] if a frozen solve fails (seen on some
    /// other extremals, whose neighbourhood is badly conditioned).
    pub fn coast_curvature(
        &self,
        mode: &dyn TerminalConditions,
        step_s: f64,
        options: &SolverOptions,
    ) -> Result<Vec<CoastCurvature>, ExoError> {
        if !(step_s.is_finite() && step_s > 0.0) {
            return Err(ExoError::InvalidInput { quantity: "step_s", value: step_s });
        }
        let (r0, v0) = (block(&self.starts[0], 0), block(&self.starts[0], 1));
        let sys = Shooting::new(r0, v0, self.arcs_nd.clone(), mode);
        let t_unit = self.units.time_s;
        let n = sys.layout.n;
        let mut out = Vec::new();
        for k in 0..sys.layout.n_arcs {
            let (NdArc::Coast(c), Some(col), Some(row)) =
                (&self.arcs_nd[k], sys.layout.coast_param[k], sys.layout.switch_row[k])
            else {
                continue;
            };
            let t = self.durations_nd[k];
            let d = step_s / t_unit;
            if t - d <= 0.0 || t + d >= c.t_max {
                continue;
            }
            let mut burns = [0.0; 3];
            for (i, tc) in [t - d, t, t + d].into_iter().enumerate() {
                let target = c.parameter(tc);
                let mut z = self.z.clone();
                z[col] = target;
                let f = Frozen { sys: &sys, row, col, target };
                let rep = dogleg::solve(&f, &z, &options.dogleg)?;
                if rep.termination != Termination::Converged {
                    return Err(ExoError::NotConverged {
                        termination: rep.termination,
                        n_iterations: rep.n_iterations,
                        residual_norm: rep.residual_norm,
                    });
                }
                burns[i] = rep.z[n - 1] * t_unit;
            }
            out.push(CoastCurvature {
                arc: k,
                duration_s: t * t_unit,
                step_s,
                final_burn_minus_s: burns[0],
                final_burn_s: burns[1],
                final_burn_plus_s: burns[2],
            });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use crate::from_guess::tests::case9;
    use crate::solver::{SolverOptions, solve};

    #[test]
    fn case9_optimum_is_a_minimum_along_its_coast_and_the_centre_is_the_solution() {
        let (p, m) = case9();
        let opts = SolverOptions::standard();
        let s = solve(&p, &m, &opts).unwrap();
        let c = s.coast_curvature(&m, 10.0, &opts).unwrap();
        assert_eq!(c.len(), 1);
        let c = c[0];
        println!("{c:?}");
        assert_eq!(c.arc, 1);
        assert!((c.duration_s - s.coast_durations_s()[0]).abs() < 1e-9);
        assert!((c.final_burn_s - s.final_burn_duration_s()).abs() < 1e-6);
        // A minimum along the coast; eq. (37) is near-stationary (flat optimum, §11).
        assert!(c.second_difference_s() > 1e-3, "{}", c.second_difference_s());
        assert!(c.slope().abs() < 0.01, "{}", c.slope());
        assert!(c.offset_to_minimum_s().abs() < c.step_s, "{}", c.offset_to_minimum_s());
        assert!(s.coast_curvature(&m, 0.0, &opts).is_err());
        assert!(s.coast_curvature(&m, 1e4, &opts).unwrap().is_empty());
    }
}
