//! Coast arcs (§7.5): state by the Kepler solution (inverse-square gravity, [`crate::kepler`]),
//! costate by the linear-gravity closed form eq. (15) with the coast's own Schuler rate ω,
//! exactly as the report does ("we choose to propagate the costate by Eq. (15) for its
//! simplicity"). Non-dimensional.
//!
//! The coast duration is the sin-parameterised unknown of §7.8 eq. (36):
//! t_c = (t_max/2)(1 + sin z), so t_c ∈ [0, t_max] for every real z and a zero-length coast
//! (z = −π/2) needs no special code.

use crate::burn::ArcMap;
use crate::error::ExoError;
use crate::kepler;
use crate::node::{M12, Y, block, costate_at, costate_transition};

/// A coast arc's fixed parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CoastModel {
    /// Schuler rate ω used for the costate (eq. 15), non-dimensional.
    pub omega: f64,
    /// Upper bound t_max of the coast duration (eq. 36), non-dimensional.
    pub t_max: f64,
}

impl CoastModel {
    /// Coast duration t_c(z) and dt_c/dz (§7.8 eq. 36, with τ_MECO the arc start).
    pub(crate) fn duration(&self, z: f64) -> (f64, f64) {
        (0.5 * self.t_max * (1.0 + z.sin()), 0.5 * self.t_max * z.cos())
    }

    /// The parameter z of a coast of duration `t` (clamped to [0, t_max]).
    pub(crate) fn parameter(&self, t: f64) -> f64 {
        (2.0 * t / self.t_max - 1.0).clamp(-1.0, 1.0).asin()
    }

    /// Propagates node `y0` over a coast of duration `t`; partials w.r.t. y0 and t.
    pub(crate) fn propagate(&self, y0: &Y, t: f64, partials: bool) -> Result<ArcMap, ExoError> {
        let (r0, v0, pr0, pv0) = (block(y0, 0), block(y0, 1), block(y0, 2), block(y0, 3));
        let (pr1, pv1) = costate_at(self.omega, &pr0, &pv0, t);
        let mut y1 = Y::zeros();
        let mut d_y0 = M12::zeros();
        let mut d_t = Y::zeros();
        if partials {
            let k = kepler::propagate_with_stm(&r0, &v0, t)?;
            y1.fixed_rows_mut::<3>(0).copy_from(&k.r);
            y1.fixed_rows_mut::<3>(3).copy_from(&k.v);
            d_y0.fixed_view_mut::<6, 6>(0, 0).copy_from(&k.stm);
            d_y0.fixed_view_mut::<6, 6>(6, 6).copy_from(&costate_transition(self.omega, t));
            d_t.fixed_rows_mut::<6>(0).copy_from(&k.d_dt);
            d_t.fixed_rows_mut::<3>(6).copy_from(&(self.omega * self.omega * pv1));
            d_t.fixed_rows_mut::<3>(9).copy_from(&(-pr1));
        } else {
            let (r, v) = kepler::propagate(&r0, &v0, t)?;
            y1.fixed_rows_mut::<3>(0).copy_from(&r);
            y1.fixed_rows_mut::<3>(3).copy_from(&v);
        }
        y1.fixed_rows_mut::<3>(6).copy_from(&pr1);
        y1.fixed_rows_mut::<3>(9).copy_from(&pv1);
        Ok(ArcMap { y1, d_y0, d_t })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::pack;
    use nalgebra::Vector3;

    #[test]
    fn sin_parameterisation_spans_zero_to_max_and_inverts() {
        let c = CoastModel { omega: 0.95, t_max: 0.4 };
        assert!(c.duration(-std::f64::consts::FRAC_PI_2).0.abs() < 1e-17);
        assert!((c.duration(std::f64::consts::FRAC_PI_2).0 - 0.4).abs() < 1e-15);
        for t in [0.0, 0.01, 0.2, 0.39] {
            assert!((c.duration(c.parameter(t)).0 - t).abs() < 1e-12);
        }
    }

    #[test]
    fn coast_partials_match_central_differences() {
        let c = CoastModel { omega: 0.93, t_max: 0.5 };
        let y = pack(
            &Vector3::new(1.01, 0.05, 0.02),
            &Vector3::new(-0.05, 0.9, 0.3),
            &Vector3::new(0.4, -0.2, 0.1),
            &Vector3::new(0.2, 0.7, 0.5),
        );
        let t = 0.2;
        let m = c.propagate(&y, t, true).unwrap();
        assert!((m.y1 - c.propagate(&y, t, false).unwrap().y1).norm() < 1e-15);
        let h = 1e-6;
        for j in 0..13 {
            let (p, q) = if j < 12 {
                let mut e = Y::zeros();
                e[j] = h;
                (
                    c.propagate(&(y + e), t, false).unwrap().y1,
                    c.propagate(&(y - e), t, false).unwrap().y1,
                )
            } else {
                (
                    c.propagate(&y, t + h, false).unwrap().y1,
                    c.propagate(&y, t - h, false).unwrap().y1,
                )
            };
            let fd = (p - q) / (2.0 * h);
            let an = if j < 12 { m.d_y0.column(j).into_owned() } else { m.d_t };
            assert!((fd - an).norm() < 1e-7 * (1.0 + an.norm()), "column {j}");
        }
    }
}
