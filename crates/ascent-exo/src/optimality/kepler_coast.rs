//! Lawden's primer in a coast with the costate *adjoint to the coast's own dynamics*: the coast
//! state follows Kepler (inverse-square gravity, §7.5), so the costate that makes
//! p_r·δr + p_V·δV constant along it is λ(t) = Φ(t₁, t)ᵀ λ(t₁), Φ the Kepler state-transition
//! matrix ∂(r, V)(t₁)/∂(r, V)(t) that the coast code already computes ([`crate::kepler`]), t₁
//! the ignition that ends the coast. Equivalently p̈_V = G(r) p_V with the inverse-square
//! gravity gradient G = (3r̂r̂ᵀ − I)/r³ (μ = 1), instead of the report's −ω²I (eq. 15).
//!
//! Propagated *backward from the ignition*: there the costate is the solver's (continuous with
//! the final burn's), and in a coast m and p_m are constant, so Lawden's condition S̃ ≤ 0 reads
//! ‖p_V(t)‖ ≤ ‖p_V(t₁)‖. The costate so obtained need not match the solver's at the coast
//! start (the linear-gravity model is not the adjoint of the Kepler coast); it is a diagnostic.

use crate::error::ExoError;
use crate::kepler;
use crate::node::{Y, block};
use crate::shooting::NdArc;
use crate::solution::ExoSolution;
use nalgebra::Vector6;

/// Samples of the Kepler-adjoint coast primer per coast.
const SAMPLES: usize = 32;

impl ExoSolution {
    /// For every coast followed by a burn, in flight order: (arc index, max ‖p_V‖ over the
    /// coast / ‖p_V‖ at ignition) with the costate adjoint to the Kepler coast (module doc of
    /// `optimality/kepler_coast.rs`; Lawden's condition asks ≤ 1). The eq. (15) counterpart is
    /// [`crate::ArcOptimality::primer_ratio_max`]. Reported, not required; 32 Kepler
    /// propagations with their state-transition matrix per coast, so not part of
    /// [`ExoSolution::optimality`]. NaN if a propagation fails.
    pub fn coast_primer_ratio_kepler(&self) -> Vec<(usize, f64)> {
        (0..self.arcs_nd.len().saturating_sub(1))
            .filter(|&k| matches!(self.arcs_nd[k], NdArc::Coast(_)))
            .map(|k| {
                let ratio = coast_primer_norms(&self.starts[k + 1], self.durations_nd[k], SAMPLES)
                    .map_or(f64::NAN, |p| p.iter().copied().fold(0.0, f64::max) / p[0]);
                (k, ratio)
            })
            .collect()
    }
}

/// ‖p_V‖ at `samples + 1` equally spaced times t₁ − j·t/samples (j = 0 … samples) before the
/// ignition node `y_ignition`, over a coast of duration `t` (non-dimensional), with the
/// Kepler-adjoint costate (module doc). Index 0 is the ignition.
pub(crate) fn coast_primer_norms(
    y_ignition: &Y,
    t: f64,
    samples: usize,
) -> Result<Vec<f64>, ExoError> {
    let (r1, v1) = (block(y_ignition, 0), block(y_ignition, 1));
    let mut lambda1 = Vector6::zeros();
    lambda1.fixed_rows_mut::<3>(0).copy_from(&block(y_ignition, 2));
    lambda1.fixed_rows_mut::<3>(3).copy_from(&block(y_ignition, 3));
    let mut out = Vec::with_capacity(samples + 1);
    out.push(block(y_ignition, 3).norm());
    for j in 1..=samples {
        let back = t * j as f64 / samples as f64;
        // State at t₁ − back, then Φ(t₁, t₁ − back) from it; λ(t) = Φᵀ λ(t₁).
        let (r, v) = kepler::propagate(&r1, &v1, -back)?;
        let k = kepler::propagate_with_stm(&r, &v, back)?;
        let lambda = k.stm.transpose() * lambda1;
        out.push(lambda.fixed_rows::<3>(3).norm());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::pack;
    use nalgebra::{Matrix3, Vector3};

    /// RK4 of (r, V, p_r, p_V)' = (V, −r/r³, −G(r)p_V, −p_r): the independent oracle.
    fn rk4_back(y: &Y, t: f64, n: usize) -> Y {
        let f = |y: &Y| {
            let (r, v, pr, pv) = (block(y, 0), block(y, 1), block(y, 2), block(y, 3));
            let rn = r.norm();
            let u = r / rn;
            let g = (3.0 * u * u.transpose() - Matrix3::identity()) / rn.powi(3);
            pack(&v, &(-r / rn.powi(3)), &(-(g * pv)), &(-pr))
        };
        let h = -t / n as f64;
        let mut y = *y;
        for _ in 0..n {
            let k1 = f(&y);
            let k2 = f(&(y + 0.5 * h * k1));
            let k3 = f(&(y + 0.5 * h * k2));
            let k4 = f(&(y + h * k3));
            y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        y
    }

    #[test]
    fn stm_adjoint_matches_the_integrated_primer_equation() {
        let y = pack(
            &Vector3::new(1.02, 0.1, 0.05),
            &Vector3::new(-0.1, 0.95, 0.2),
            &Vector3::new(0.3, -0.4, 0.1),
            &Vector3::new(0.6, 0.5, -0.2),
        );
        let t = 0.4;
        let norms = coast_primer_norms(&y, t, 4).unwrap();
        assert_eq!(norms.len(), 5);
        assert_eq!(norms[0], block(&y, 3).norm());
        for j in 1..=4 {
            let yb = rk4_back(&y, t * j as f64 / 4.0, 400 * j);
            let e = (norms[j] - block(&yb, 3).norm()).abs();
            assert!(e < 1e-10, "sample {j}: {e:e}");
        }
        // And it differs from the linear-gravity primer of eq. (15) (else the test is vacuous).
        let w = 1.02f64.powf(-1.5);
        let (_, pv) = crate::node::costate_at(w, &block(&y, 2), &block(&y, 3), -t);
        assert!((pv.norm() - norms[4]).abs() > 1e-3, "{} vs {}", pv.norm(), norms[4]);
    }
}
