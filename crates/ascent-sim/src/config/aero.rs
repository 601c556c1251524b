//! Aerodynamic-table files (`fixtures/aero/*.ron`, written by the aero model's author): the
//! [`AeroTableDto`] file format and its validated form [`AeroConfig`].
//!
//! The table gives the axial and normal force coefficients C_A(Ma, α), C_N(Ma, α) of report
//! §4.4 eqs. (11)–(12) on a rectangular Mach × α grid; rows are Mach numbers, columns angles of
//! attack (`c_a[i][j]` is at `mach[i]`, `alpha_deg[j]`).

use ascent_models::aero::{AeroData, AeroTable, Aerodynamics, AlphaSymmetry};
use serde::Deserialize;

use super::error::ConfigError;
use super::limits::{MAX_AERO_BREAKPOINTS, MAX_AERO_COEFFICIENT, MAX_REFERENCE_AREA_M2};
use super::source::Source;

/// How the table extends to negative angles of attack.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Symmetry {
    /// Only α ≥ 0 is tabulated; C_A(−α) = C_A(α), C_N(−α) = −C_N(α) (axisymmetric or
    /// left-right symmetric body in the plane of α).
    MirrorAlpha,
    /// The table covers the whole α range it is used on.
    Full,
}

/// An aerodynamic-table file as written.
///
/// ```text
/// schema: 1
/// 0 < reference_area_m2 <= 10000
/// mach: strictly increasing, 0 to 100, 2 to 200 entries
/// alpha_deg: strictly increasing, within -180 to 180, 2 to 200 entries
///            (>= 0 with symmetry MirrorAlpha)
/// c_a, c_n: one row per Mach entry, one column per alpha entry, finite, |x| <= 1000
/// ```
#[derive(Debug, Clone, Deserialize)]
#[serde(rename = "AeroTable", deny_unknown_fields)]
pub struct AeroTableDto {
    /// File format version, must be 1.
    pub schema: u32,
    /// Short name.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from.
    pub provenance: String,
    /// Reference area S of the coefficients, m².
    pub reference_area_m2: f64,
    /// Extension to negative α.
    pub symmetry: Symmetry,
    /// Mach breakpoints.
    pub mach: Vec<f64>,
    /// Angle-of-attack breakpoints, degrees.
    pub alpha_deg: Vec<f64>,
    /// Axial-force coefficient, `c_a[mach][alpha]`.
    pub c_a: Vec<Vec<f64>>,
    /// Normal-force coefficient, `c_n[mach][alpha]`.
    pub c_n: Vec<Vec<f64>>,
}

/// A validated aerodynamic table (angles in radians).
#[derive(Debug, Clone)]
pub struct AeroConfig {
    /// Short name.
    pub name: String,
    /// Provenance text.
    pub provenance: String,
    /// The file it came from.
    pub file: std::path::PathBuf,
    /// Reference area, m².
    pub reference_area_m2: f64,
    /// Extension to negative α.
    pub symmetry: Symmetry,
    /// Mach breakpoints.
    pub mach: Vec<f64>,
    /// α breakpoints, rad.
    pub alpha_rad: Vec<f64>,
    /// C_A rows (per Mach).
    pub c_a: Vec<Vec<f64>>,
    /// C_N rows (per Mach).
    pub c_n: Vec<Vec<f64>>,
    /// The domain model built from the table (with its reference area).
    pub model: AeroData,
}

/// Loads and validates an aerodynamic-table file.
pub fn load_aero(src: &Source) -> Result<AeroConfig, ConfigError> {
    let dto: AeroTableDto = src.parse()?;
    let s_ref = src.positive_at_most(
        "reference_area_m2",
        dto.reference_area_m2,
        MAX_REFERENCE_AREA_M2,
        " m^2",
    )?;
    axis(src, "mach", &dto.mach, 0.0, 100.0)?;
    let alpha_lo = if dto.symmetry == Symmetry::MirrorAlpha { 0.0 } else { -180.0 };
    axis(src, "alpha_deg", &dto.alpha_deg, alpha_lo, 180.0)?;
    grid(src, "c_a", &dto.c_a, dto.mach.len(), dto.alpha_deg.len())?;
    grid(src, "c_n", &dto.c_n, dto.mach.len(), dto.alpha_deg.len())?;
    let alpha_rad: Vec<f64> = dto.alpha_deg.iter().map(|a| a.to_radians()).collect();
    let symmetry = match dto.symmetry {
        Symmetry::MirrorAlpha => AlphaSymmetry::MirrorAlpha,
        Symmetry::Full => AlphaSymmetry::Full,
    };
    let table = src.model(
        "c_n",
        AeroTable::new(
            dto.mach.clone(),
            alpha_rad.clone(),
            dto.c_a.clone(),
            dto.c_n.clone(),
            symmetry,
        ),
    )?;
    let model = src.model("reference_area_m2", AeroData::new(s_ref, Aerodynamics::Table(table)))?;
    Ok(AeroConfig {
        name: dto.name,
        provenance: dto.provenance,
        file: src.path.clone(),
        reference_area_m2: s_ref,
        symmetry: dto.symmetry,
        mach: dto.mach,
        alpha_rad,
        c_a: dto.c_a,
        c_n: dto.c_n,
        model,
    })
}

/// A strictly increasing breakpoint list within `[lo, hi]` with at least two entries.
fn axis(src: &Source, field: &str, v: &[f64], lo: f64, hi: f64) -> Result<(), ConfigError> {
    if v.len() < 2 {
        return Err(src.invalid(field, format!("{} entries", v.len()), "at least 2 entries"));
    }
    src.at_most_entries(field, v.len(), MAX_AERO_BREAKPOINTS, "entries")?;
    for (i, &x) in v.iter().enumerate() {
        src.within(&format!("{field}[{i}]"), x, lo, hi, "")?;
        if i > 0 && x <= v[i - 1] {
            return Err(src.invalid(
                &format!("{field}[{i}]"),
                x,
                format!("> {} (strictly increasing)", v[i - 1]),
            ));
        }
    }
    Ok(())
}

/// A `rows × cols` grid of finite numbers of magnitude at most [`MAX_AERO_COEFFICIENT`].
fn grid(
    src: &Source,
    field: &str,
    g: &[Vec<f64>],
    rows: usize,
    cols: usize,
) -> Result<(), ConfigError> {
    if g.len() != rows {
        return Err(src.invalid(
            field,
            format!("{} rows", g.len()),
            format!("{rows} rows (one per Mach entry)"),
        ));
    }
    for (i, row) in g.iter().enumerate() {
        if row.len() != cols {
            return Err(src.invalid(
                &format!("{field}[{i}]"),
                format!("{} values", row.len()),
                format!("{cols} values (one per alpha entry)"),
            ));
        }
        for (j, &x) in row.iter().enumerate() {
            src.within(
                &format!("{field}[{i}][{j}]"),
                x,
                -MAX_AERO_COEFFICIENT,
                MAX_AERO_COEFFICIENT,
                "",
            )?;
        }
    }
    Ok(())
}

impl std::fmt::Display for Symmetry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Symmetry::MirrorAlpha => "mirrored in alpha (C_A even, C_N odd)",
            Symmetry::Full => "full (used as written)",
        })
    }
}
