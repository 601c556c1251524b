//! Smooth orthonormal basis ξ_i of the null space of ∂Ψ/∂x_f (§4.6 eq. 28), over any dual number.
//!
//! # Construction (and why)
//! A raw SVD or pivoted-QR null basis is only defined up to sign and rotation inside the null
//! space, and LAPACK-style choices flip as x_f moves: Γ_i = (p + ∂φ/∂x)ᵀξ_i would then jump
//! and Newton would stall. Instead we take a **fixed, ordered selection of reference
//! vectors** b_j and
//! 1. project them onto the null space, w_j = P b_j with P = I − Jᵀ(JJᵀ)⁻¹J (Cholesky of the
//!    k×k Gram matrix JJᵀ; P is smooth wherever J has full row rank);
//! 2. orthonormalise w_1, …, w_{6−k} by modified Gram–Schmidt in that fixed order.
//!
//! Every step is a smooth function of x_f as long as the projected vectors stay independent,
//! so ξ_i(x_f) is smooth and its derivative is exact under forward-mode AD. The references b_j
//! are columns of the local orbital frame (r̂, θ̂, ĥ) ⊗ {position, velocity}, which rotates
//! with the state, so the null space seen in that frame barely changes along an ascent; which
//! 6 − k columns to use is chosen once, at construction, as the subset whose worst-case
//! Gram–Schmidt pivot over a set of generic states is largest ([`super::General::new`]).

use num_dual::DualNum;

use super::vec3::{V3, cross, norm, scale};

/// A 6-vector (packing (r, V)) of dual numbers.
pub(crate) type V6<D> = [D; 6];

fn dot6<D: DualNum<Primitive = f64> + Copy>(a: &V6<D>, b: &V6<D>) -> D {
    (0..6).fold(D::from(0.0), |s, m| s + a[m] * b[m])
}

/// Columns of the local orbital frame: (r̂,0), (θ̂,0), (ĥ,0), (0,r̂), (0,θ̂), (0,ĥ), θ̂ = ĥ × r̂.
fn local_axes<D: DualNum<Primitive = f64> + Copy>(r: V3<D>, v: V3<D>) -> [V6<D>; 6] {
    let rh = scale(r, norm(r).recip());
    let h = cross(r, v);
    let hh = scale(h, norm(h).recip());
    let th = cross(hh, rh);
    let z = D::from(0.0);
    let pos = |u: V3<D>| [u[0], u[1], u[2], z, z, z];
    let vel = |u: V3<D>| [z, z, z, u[0], u[1], u[2]];
    [pos(rh), pos(th), pos(hh), vel(rh), vel(th), vel(hh)]
}

/// A fixed generic orthogonal 6×6 matrix (Gram–Schmidt of a hard-coded full matrix).
///
/// Null directions of element constraints are often exactly local axes at special points
/// (e.g. radial velocity at an apse for {a, e, i, Ω, u}); a reference equal to a local axis
/// is then exactly orthogonal to the null space there. Mixing the local axes by a generic
/// rotation moves those losses of rank away from the physically special states.
fn generic_mix() -> [[f64; 6]; 6] {
    const M: [[f64; 6]; 6] = [
        [0.82, -0.31, 0.27, 0.45, -0.12, 0.38],
        [0.21, 0.77, -0.43, 0.16, 0.52, -0.29],
        [-0.35, 0.18, 0.69, -0.41, 0.33, 0.47],
        [0.44, 0.39, 0.15, -0.72, -0.27, 0.11],
        [-0.13, 0.46, 0.36, 0.28, -0.68, 0.53],
        [0.31, -0.24, -0.51, 0.19, 0.42, 0.64],
    ];
    let mut q = M;
    for j in 0..6 {
        for m in 0..j {
            let c: f64 = (0..6).map(|i| q[j][i] * q[m][i]).sum();
            for i in 0..6 {
                q[j][i] -= c * q[m][i];
            }
        }
        let n: f64 = (0..6).map(|i| q[j][i] * q[j][i]).sum::<f64>().sqrt();
        for i in 0..6 {
            q[j][i] /= n;
        }
    }
    q
}

/// The six candidate reference vectors: the local orbital axes (r̂, θ̂, ĥ) ⊗ {position,
/// velocity} mixed by the fixed rotation [`generic_mix`]. Orthonormal, smooth in (r, V)
/// wherever r × V ≠ 0.
pub(crate) fn local_frame<D: DualNum<Primitive = f64> + Copy>(r: V3<D>, v: V3<D>) -> [V6<D>; 6] {
    let axes = local_axes(r, v);
    let q = generic_mix();
    std::array::from_fn(|j| {
        let mut out = [D::from(0.0); 6];
        for (m, ax) in axes.iter().enumerate() {
            for i in 0..6 {
                out[i] += ax[i] * q[j][m];
            }
        }
        out
    })
}

/// Orthonormal null-space basis ξ_1..ξ_{6−k} of the k×6 matrix `jac` (rows), from the reference
/// vectors `refs` (6 − k of them, in order), and the smallest Gram–Schmidt pivot |w_j| (a
/// conditioning measure: 0 means the references failed to span the null space).
pub(crate) fn null_basis<D: DualNum<Primitive = f64> + Copy>(
    jac: &[V6<D>],
    refs: &[V6<D>],
) -> (Vec<V6<D>>, f64) {
    let k = jac.len();
    // Cholesky of G = J Jᵀ (k×k, SPD when J has full row rank).
    let mut l = vec![vec![D::from(0.0); k]; k];
    for i in 0..k {
        for j in 0..=i {
            let mut s = dot6(&jac[i], &jac[j]);
            for m in 0..j {
                s -= l[i][m] * l[j][m];
            }
            if i == j {
                // A non-positive pivot means rank deficiency; keep the value finite so the
                // caller's conditioning check (not a panic) reports it.
                let re = s.re();
                l[i][i] = if re > 0.0 { s.sqrt() } else { D::from(f64::MIN_POSITIVE) };
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let solve = |b: &[D]| -> Vec<D> {
        // L Lᵀ y = b.
        let mut y = b.to_vec();
        for i in 0..k {
            for m in 0..i {
                let t = l[i][m] * y[m];
                y[i] -= t;
            }
            y[i] /= l[i][i];
        }
        for i in (0..k).rev() {
            for m in i + 1..k {
                let t = l[m][i] * y[m];
                y[i] -= t;
            }
            y[i] /= l[i][i];
        }
        y
    };
    let mut basis: Vec<V6<D>> = Vec::with_capacity(refs.len());
    let mut min_pivot = f64::INFINITY;
    for b in refs {
        let jb: Vec<D> = jac.iter().map(|row| dot6(row, b)).collect();
        let y = solve(&jb);
        let mut w = *b;
        for (row, yi) in jac.iter().zip(&y) {
            for m in 0..6 {
                w[m] -= row[m] * *yi;
            }
        }
        for xi in &basis {
            let c = dot6(xi, &w);
            for m in 0..6 {
                w[m] -= xi[m] * c;
            }
        }
        let n = dot6(&w, &w).sqrt();
        min_pivot = min_pivot.min(n.re());
        let inv = if n.re() > 0.0 { n.recip() } else { D::from(0.0) };
        basis.push(w.map(|c| c * inv));
    }
    (basis, min_pivot)
}
