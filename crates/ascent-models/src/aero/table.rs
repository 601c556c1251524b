//! Tabulated C_A(M, α) and C_N(M, α) with C¹ interpolation and analytic ∂/∂α, ∂/∂M.
//!
//! The report fits its tables with analytic curves (§4.4, after eq. (14)) because the
//! optimality condition eq. (33) is solved for α and the costates (App. A) differentiate the
//! coefficients: the interpolant must have continuous first derivatives. Here each coefficient
//! is a tensor-product cubic Hermite surface with shape-preserving (PCHIP) nodal slopes
//! ([`super::surface`]): C¹ in both variables, no overshoot near M = 1 along grid lines,
//! grid values reproduced exactly.
//!
//! # Conventions
//! - α is the total angle of attack (§4.3 eq. (7)) in radians; Mach is dimensionless.
//! - [`AlphaSymmetry::MirrorAlpha`]: tables given for α ≥ 0 (first α entry exactly 0) and
//!   extended to α < 0 with C_A even and C_N odd in α. The mirrored table is built explicitly,
//!   so the PCHIP slope of C_A at α = 0 is exactly 0 (its data change sign of slope there) and
//!   the interpolant is C¹ across α = 0; C_N(α = 0) must be 0 (checked).
//!   [`AlphaSymmetry::Full`]: the α axis is used as given (any sign).
//! - Outside the table the query is clamped: constant extrapolation, and the derivative across
//!   the violated edge is 0 (C⁰, not C¹, at the table edge). Tables should cover the flight
//!   envelope; Mach beyond the last entry is the common (harmless) case.
//! - A NaN Mach or α gives NaN coefficients (never a panic).

use super::AeroCoefficients;
use super::surface::HermiteSurface;
use crate::ModelError;

/// How the α axis of a table extends to negative angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AlphaSymmetry {
    /// Tables given for α ≥ 0 (α axis starts at exactly 0); C_A(−α) = C_A(α), C_N(−α) = −C_N(α).
    MirrorAlpha,
    /// Tables given over the whole α range of interest, used as is.
    Full,
}

/// A 2-D aero table C_A(M, α), C_N(M, α) (module doc for the conventions).
#[derive(Debug, Clone, PartialEq)]
pub struct AeroTable {
    mach: Vec<f64>,
    alpha_rad: Vec<f64>,
    symmetry: AlphaSymmetry,
    /// The C_A and C_N surfaces (boxed: keeps [`super::Aerodynamics`] small).
    surfaces: Box<Surfaces>,
}

/// The two interpolated coefficients of a table.
#[derive(Debug, Clone, PartialEq)]
struct Surfaces {
    c_a: HermiteSurface,
    c_n: HermiteSurface,
}

impl AeroTable {
    /// Builds and validates a table.
    ///
    /// ```text
    /// mach       ≥ 2 entries, finite, strictly increasing, first entry ≥ 0
    /// alpha_rad  ≥ 2 entries, finite, strictly increasing; MirrorAlpha: first entry exactly 0
    /// c_a, c_n   c[i_mach][j_alpha]: one row per Mach entry, one finite value per alpha entry
    ///            MirrorAlpha: c_n[i][0] = 0 (C_N odd in alpha)
    /// ```
    pub fn new(
        mach: Vec<f64>,
        alpha_rad: Vec<f64>,
        c_a: Vec<Vec<f64>>,
        c_n: Vec<Vec<f64>>,
        symmetry: AlphaSymmetry,
    ) -> Result<Self, ModelError> {
        validate_axis("aero table Mach axis", &mach)?;
        validate_axis("aero table alpha axis (rad)", &alpha_rad)?;
        if mach[0] < 0.0 {
            return Err(ModelError::OutOfRange {
                quantity: "aero table first Mach entry",
                value: mach[0],
                allowed: ">= 0",
            });
        }
        if symmetry == AlphaSymmetry::MirrorAlpha && alpha_rad[0] != 0.0 {
            return Err(ModelError::Inconsistent {
                quantity: "aero table alpha axis (rad)",
                reason: format!(
                    "with MirrorAlpha symmetry the table is given for alpha >= 0 and the first \
                     entry must be exactly 0, got {}",
                    alpha_rad[0]
                ),
            });
        }
        validate_values("aero table C_A", &c_a, &mach, &alpha_rad)?;
        validate_values("aero table C_N", &c_n, &mach, &alpha_rad)?;
        if symmetry == AlphaSymmetry::MirrorAlpha
            && let Some((i, row)) = c_n.iter().enumerate().find(|(_, row)| row[0] != 0.0)
        {
            return Err(ModelError::Inconsistent {
                quantity: "aero table C_N",
                reason: format!(
                    "with MirrorAlpha symmetry C_N is odd in alpha, so C_N(alpha = 0) must be \
                     0; row {i} (Mach {}) has {}",
                    mach[i], row[0]
                ),
            });
        }
        let (alpha_full, c_a_full, c_n_full) = match symmetry {
            AlphaSymmetry::Full => (alpha_rad.clone(), c_a, c_n),
            AlphaSymmetry::MirrorAlpha => (
                mirror_axis(&alpha_rad),
                c_a.iter().map(|row| mirror_row(row, 1.0)).collect(),
                c_n.iter().map(|row| mirror_row(row, -1.0)).collect::<Vec<_>>(),
            ),
        };
        let surfaces = Box::new(Surfaces {
            c_a: HermiteSurface::new(mach.clone(), alpha_full.clone(), &c_a_full),
            c_n: HermiteSurface::new(mach.clone(), alpha_full, &c_n_full),
        });
        Ok(Self { surfaces, mach, alpha_rad, symmetry })
    }

    /// C_A, C_N and their first derivatives at (`mach`, `alpha_rad`) (module doc: clamping,
    /// symmetry, NaN).
    pub fn coefficients(&self, mach: f64, alpha_rad: f64) -> AeroCoefficients {
        if mach.is_nan() || alpha_rad.is_nan() {
            return AeroCoefficients::NAN;
        }
        let (a, n) = self.surfaces.c_a.eval_pair(&self.surfaces.c_n, mach, alpha_rad);
        AeroCoefficients {
            c_a: a.f,
            c_n: n.f,
            dc_a_dalpha: a.df_dy,
            dc_n_dalpha: n.df_dy,
            dc_a_dmach: a.df_dx,
            dc_n_dmach: n.df_dx,
        }
    }

    /// The Mach axis as given.
    pub fn mach(&self) -> &[f64] {
        &self.mach
    }

    /// The α axis as given, rad (for [`AlphaSymmetry::MirrorAlpha`], α ≥ 0 only).
    pub fn alpha_rad(&self) -> &[f64] {
        &self.alpha_rad
    }

    /// The α axis actually interpolated on (mirrored to α < 0 for `MirrorAlpha`), rad.
    pub fn interpolation_alpha_rad(&self) -> &[f64] {
        self.surfaces.c_a.y()
    }

    /// The symmetry convention of the table.
    pub fn symmetry(&self) -> AlphaSymmetry {
        self.symmetry
    }

    /// Mach range covered, (first, last); outside it the coefficients are held constant.
    pub fn mach_range(&self) -> (f64, f64) {
        let m = self.surfaces.c_a.x();
        (m[0], m[m.len() - 1])
    }
}

fn validate_axis(quantity: &'static str, axis: &[f64]) -> Result<(), ModelError> {
    if axis.len() < 2 {
        return Err(ModelError::TooFewPoints { quantity, min: 2, got: axis.len() });
    }
    if let Some((i, v)) = axis.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(ModelError::Inconsistent {
            quantity,
            reason: format!("entry {i} is not a finite number ({v})"),
        });
    }
    if let Some(i) = (1..axis.len()).find(|&i| axis[i] <= axis[i - 1]) {
        return Err(ModelError::NonMonotoneAxis {
            quantity,
            index: i,
            previous: axis[i - 1],
            value: axis[i],
        });
    }
    Ok(())
}

fn validate_values(
    quantity: &'static str,
    values: &[Vec<f64>],
    mach: &[f64],
    alpha_rad: &[f64],
) -> Result<(), ModelError> {
    if values.len() != mach.len() {
        return Err(ModelError::ShapeMismatch {
            quantity: match quantity {
                "aero table C_A" => "aero table C_A rows (one per Mach entry)",
                _ => "aero table C_N rows (one per Mach entry)",
            },
            expected: mach.len(),
            got: values.len(),
        });
    }
    for (i, row) in values.iter().enumerate() {
        if row.len() != alpha_rad.len() {
            return Err(ModelError::Inconsistent {
                quantity,
                reason: format!(
                    "row {i} (Mach {}) has {} values, expected {} (one per alpha entry)",
                    mach[i],
                    row.len(),
                    alpha_rad.len()
                ),
            });
        }
        if let Some((j, v)) = row.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(ModelError::Inconsistent {
                quantity,
                reason: format!(
                    "value at row {i} (Mach {}), column {j} (alpha {} rad) is not a finite \
                     number ({v})",
                    mach[i], alpha_rad[j]
                ),
            });
        }
    }
    Ok(())
}

/// [0, a₁, …, aₙ] → [−aₙ, …, −a₁, 0, a₁, …, aₙ].
fn mirror_axis(alpha: &[f64]) -> Vec<f64> {
    alpha.iter().skip(1).rev().map(|a| -a).chain(alpha.iter().copied()).collect()
}

/// Row over α ≥ 0 → row over the mirrored axis, with parity `sign` (+1 even, −1 odd).
fn mirror_row(row: &[f64], sign: f64) -> Vec<f64> {
    row.iter().skip(1).rev().map(|v| sign * v).chain(row.iter().copied()).collect()
}
