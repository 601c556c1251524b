//! A C¹ surface f(x, y) on a rectangular grid: tensor-product (bicubic) Hermite patches whose
//! nodal data f, ∂f/∂x, ∂f/∂y, ∂²f/∂x∂y are computed once from the grid values.
//!
//! Nodal slopes are PCHIP slopes along each grid line (see [`super::pchip`]), so the surface is
//! shape preserving (monotone, no overshoot) along every grid line. The cross derivative is the
//! mean of the unlimited three-point derivative of ∂f/∂x along y and of ∂f/∂y along x; with it
//! the surface reproduces bilinear data exactly. Because every node carries one set of data, the
//! value and both first derivatives are continuous across cell edges (C¹ everywhere inside the
//! grid). Between grid lines a cell may depart slightly from monotone (2-D monotone
//! interpolation needs more than nodal limiting), which the tests bound for our data.
//!
//! Outside the grid the query is clamped to the edge: constant extrapolation, derivative across
//! the edge 0 (C⁰, not C¹, at the edge; the derivative along the edge is kept).

use super::pchip::{HermiteBasis, pchip_slopes, three_point_slopes};

/// f and its two first partial derivatives at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SurfaceValue {
    pub f: f64,
    pub df_dx: f64,
    pub df_dy: f64,
}

/// Bicubic Hermite surface; node (i, j) ↔ (x_i, y_j), stored row-major (i slowest).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct HermiteSurface {
    x: Vec<f64>,
    y: Vec<f64>,
    f: Vec<f64>,
    fx: Vec<f64>,
    fy: Vec<f64>,
    fxy: Vec<f64>,
}

impl HermiteSurface {
    /// Builds the surface. Preconditions (checked by the caller, [`super::AeroTable::new`]):
    /// both axes strictly increasing with ≥ 2 finite entries; `values[i][j]` finite, one row per
    /// x, one value per y.
    pub(super) fn new(x: Vec<f64>, y: Vec<f64>, values: &[Vec<f64>]) -> Self {
        let (nx, ny) = (x.len(), y.len());
        let f: Vec<f64> = values.iter().flat_map(|row| row.iter().copied()).collect();
        debug_assert_eq!(f.len(), nx * ny, "surface values do not match the axes");
        let mut fx = vec![0.0; nx * ny];
        let mut fy = vec![0.0; nx * ny];
        for j in 0..ny {
            let column: Vec<f64> = (0..nx).map(|i| f[i * ny + j]).collect();
            for (i, d) in pchip_slopes(&x, &column).into_iter().enumerate() {
                fx[i * ny + j] = d;
            }
        }
        for i in 0..nx {
            let d = pchip_slopes(&y, &f[i * ny..(i + 1) * ny]);
            fy[i * ny..(i + 1) * ny].copy_from_slice(&d);
        }
        let mut fxy = vec![0.0; nx * ny];
        for i in 0..nx {
            for (j, d) in three_point_slopes(&y, &fx[i * ny..(i + 1) * ny]).into_iter().enumerate()
            {
                fxy[i * ny + j] = 0.5 * d;
            }
        }
        for j in 0..ny {
            let column: Vec<f64> = (0..nx).map(|i| fy[i * ny + j]).collect();
            for (i, d) in three_point_slopes(&x, &column).into_iter().enumerate() {
                fxy[i * ny + j] += 0.5 * d;
            }
        }
        Self { x, y, f, fx, fy, fxy }
    }

    /// The x axis.
    pub(super) fn x(&self) -> &[f64] {
        &self.x
    }

    /// The y axis.
    pub(super) fn y(&self) -> &[f64] {
        &self.y
    }

    /// Value and first derivatives at (xq, yq), clamped outside the grid (module doc).
    /// Callers handle NaN queries; any finite or infinite query is safe. (The tables evaluate
    /// their two surfaces together, `eval_pair`; this single form is the tests' reference.)
    #[cfg(test)]
    pub(super) fn eval(&self, xq: f64, yq: f64) -> SurfaceValue {
        self.eval_at(&Query::new(&self.x, &self.y, xq, yq))
    }

    /// `eval` of this surface and of `other` at the same point, locating the cell and
    /// building the Hermite bases once. Precondition: `other` has the same axes (the C_A and
    /// C_N surfaces of one table, built together by [`super::AeroTable::new`]). Bit-identical
    /// to two `eval` calls (test `surface_pair_equals_two_evaluations`).
    pub(super) fn eval_pair(&self, other: &Self, xq: f64, yq: f64) -> (SurfaceValue, SurfaceValue) {
        debug_assert!(self.x == other.x && self.y == other.y, "surfaces on different axes");
        let q = Query::new(&self.x, &self.y, xq, yq);
        (self.eval_at(&q), other.eval_at(&q))
    }

    fn eval_at(&self, q: &Query) -> SurfaceValue {
        let (i, j, bx, by) = (q.i, q.j, &q.bx, &q.by);
        let ny = self.y.len();
        let (mut f, mut df_dx, mut df_dy) = (0.0, 0.0, 0.0);
        for a in 0..2 {
            for b in 0..2 {
                let k = (i + a) * ny + (j + b);
                let (v, vx, vy, vxy) = (self.f[k], self.fx[k], self.fy[k], self.fxy[k]);
                f += bx.value[a] * by.value[b] * v
                    + bx.slope[a] * by.value[b] * vx
                    + bx.value[a] * by.slope[b] * vy
                    + bx.slope[a] * by.slope[b] * vxy;
                df_dx += bx.d_value[a] * by.value[b] * v
                    + bx.d_slope[a] * by.value[b] * vx
                    + bx.d_value[a] * by.slope[b] * vy
                    + bx.d_slope[a] * by.slope[b] * vxy;
                df_dy += bx.value[a] * by.d_value[b] * v
                    + bx.slope[a] * by.d_value[b] * vx
                    + bx.value[a] * by.d_slope[b] * vy
                    + bx.slope[a] * by.d_slope[b] * vxy;
            }
        }
        SurfaceValue {
            f,
            df_dx: if q.outside_x { 0.0 } else { df_dx },
            df_dy: if q.outside_y { 0.0 } else { df_dy },
        }
    }
}

/// A located query point: cell (i, j), Hermite bases along both axes, clamping flags.
struct Query {
    i: usize,
    j: usize,
    bx: HermiteBasis,
    by: HermiteBasis,
    outside_x: bool,
    outside_y: bool,
}

impl Query {
    fn new(x: &[f64], y: &[f64], xq: f64, yq: f64) -> Self {
        let (i, tx, hx, outside_x) = locate(x, xq);
        let (j, ty, hy, outside_y) = locate(y, yq);
        Self {
            i,
            j,
            bx: HermiteBasis::new(tx, hx),
            by: HermiteBasis::new(ty, hy),
            outside_x,
            outside_y,
        }
    }
}

/// Cell index, local coordinate t ∈ [0, 1], cell width and whether `q` was strictly outside
/// the axis (and clamped).
fn locate(axis: &[f64], q: f64) -> (usize, f64, f64, bool) {
    let n = axis.len();
    let (lo, hi) = (axis[0], axis[n - 1]);
    let (qc, outside) = if q < lo {
        (lo, true)
    } else if q > hi {
        (hi, true)
    } else {
        (q, false)
    };
    let i = axis.partition_point(|&v| v <= qc).saturating_sub(1).min(n - 2);
    let h = axis[i + 1] - axis[i];
    let t = ((qc - axis[i]) / h).clamp(0.0, 1.0);
    (i, t, h, outside)
}
