//! The packed state–costate vector at a node of the multiple-shooting grid.
//!
//! One packing everywhere (style L4): `y = (r, V, p_r, p_V)` ∈ R¹², non-dimensional (§7.3),
//! the same order as [`ascent_modes::Terminal::to_vector`]. The unknowns of the shooting problem
//! are these *physical* (unscaled) vectors, not the report's ω-scaled x = (r, V/ω) and
//! λ = (p_V, −p_r/ω) of §7.4 eq. (15), (18): with a different ω in each arc the scaled vectors
//! jump at a junction even though (r, V, p_r, p_V) is continuous, so continuity (eqs. 22–23) is
//! imposed on the physical vector and the scaling is applied only inside each arc's formulas.

use nalgebra::{SMatrix, SVector, Vector3};

/// State and costate (r, V, p_r, p_V), non-dimensional.
pub(crate) type Y = SVector<f64, 12>;
/// 12×12 Jacobian of an arc's end node w.r.t. its start node.
pub(crate) type M12 = SMatrix<f64, 12, 12>;

/// Block `k` (0 = r, 1 = V, 2 = p_r, 3 = p_V) of a node vector.
pub(crate) fn block(y: &Y, k: usize) -> Vector3<f64> {
    y.fixed_rows::<3>(3 * k).into_owned()
}

/// Builds a node vector from its four blocks.
pub(crate) fn pack(
    r: &Vector3<f64>,
    v: &Vector3<f64>,
    p_r: &Vector3<f64>,
    p_v: &Vector3<f64>,
) -> Y {
    let mut y = Y::zeros();
    y.fixed_rows_mut::<3>(0).copy_from(r);
    y.fixed_rows_mut::<3>(3).copy_from(v);
    y.fixed_rows_mut::<3>(6).copy_from(p_r);
    y.fixed_rows_mut::<3>(9).copy_from(p_v);
    y
}

/// The linear-gravity costate solution of §7.4 eq. (15), written for the physical costate with
/// time Δτ from the arc start: p_V(Δτ) = cos(ωΔτ) p_V₀ − sin(ωΔτ)/ω p_r₀,
/// p_r(Δτ) = cos(ωΔτ) p_r₀ + ω sin(ωΔτ) p_V₀. Returns (p_r, p_V).
pub(crate) fn costate_at(
    omega: f64,
    p_r0: &Vector3<f64>,
    p_v0: &Vector3<f64>,
    dtau: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let (s, c) = (omega * dtau).sin_cos();
    (c * p_r0 + omega * s * p_v0, c * p_v0 - (s / omega) * p_r0)
}

/// ∂(p_r, p_V)(Δτ)/∂(p_r₀, p_V₀), the 6×6 block of eq. (15) for the physical costate.
pub(crate) fn costate_transition(omega: f64, dtau: f64) -> SMatrix<f64, 6, 6> {
    let (s, c) = (omega * dtau).sin_cos();
    let mut m = SMatrix::<f64, 6, 6>::zeros();
    for i in 0..3 {
        m[(i, i)] = c;
        m[(i, 3 + i)] = omega * s;
        m[(3 + i, i)] = -s / omega;
        m[(3 + i, 3 + i)] = c;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_and_blocks_round_trip() {
        let y = Y::from_fn(|i, _| i as f64 * 0.5 - 2.0);
        let z = pack(&block(&y, 0), &block(&y, 1), &block(&y, 2), &block(&y, 3));
        assert_eq!(y, z);
    }

    #[test]
    fn costate_solution_satisfies_the_costate_equation_and_keeps_its_norm() {
        // §7.3 eq. (11): p_r' = ω² p_V, p_V' = −p_r; §8 eq. (13): |p_r|² + ω²|p_V|² constant.
        let (w, pr, pv) = (0.93, Vector3::new(0.3, -0.1, 0.2), Vector3::new(0.5, 0.7, -0.4));
        let h = 1e-6;
        let (a, b) = costate_at(w, &pr, &pv, 0.37);
        let (ap, bp) = costate_at(w, &pr, &pv, 0.37 + h);
        let (am, bm) = costate_at(w, &pr, &pv, 0.37 - h);
        assert!(((ap - am) / (2.0 * h) - w * w * b).norm() < 1e-9);
        assert!(((bp - bm) / (2.0 * h) + a).norm() < 1e-9);
        let n0 = pr.norm_squared() + w * w * pv.norm_squared();
        assert!((a.norm_squared() + w * w * b.norm_squared() - n0).abs() < 1e-14);
    }
}
