//! Column-oriented data tables ([`Table`], [`Column`], [`TableBuilder`]): the hand-over format
//! between any producer (open-loop plan, closed-loop flight, Monte Carlo) and the CSV, SVG and
//! figure writers, plus the canonical column names ([`names`]).
//!
//! Column names are machine friendly (`[a-z][a-z0-9_]*`) and carry their unit as a suffix
//! (`t_s`, `alt_m`, `q_alpha_pa_rad`, style.md L6); the separate [`Column::unit`] string is the
//! human-readable unit used in plot axis labels (`"m/s"`, `"Pa·rad"`, `"-"` for dimensionless).

use super::error::OutputError;

/// Canonical column names used by the `ascent` tool's trajectory CSV files and understood by the
/// default column maps of the figure builders. Angles are written in degrees (`_deg`) because
/// these files are read by people and plotting scripts; everything else is SI.
pub mod names {
    /// Time since lift-off, s.
    pub const T_S: &str = "t_s";
    /// ECI position, x component, m.
    pub const R_ECI_X_M: &str = "r_eci_x_m";
    /// ECI position, y component, m.
    pub const R_ECI_Y_M: &str = "r_eci_y_m";
    /// ECI position, z component, m.
    pub const R_ECI_Z_M: &str = "r_eci_z_m";
    /// ECI (inertial) velocity, x component, m/s.
    pub const V_ECI_X_M_S: &str = "v_eci_x_m_s";
    /// ECI (inertial) velocity, y component, m/s.
    pub const V_ECI_Y_M_S: &str = "v_eci_y_m_s";
    /// ECI (inertial) velocity, z component, m/s.
    pub const V_ECI_Z_M_S: &str = "v_eci_z_m_s";
    /// Altitude above the sphere of the equatorial radius R₀ = 6,378,137 m, |r| − R₀, m: the
    /// reference of the mission files' target and initial-state altitudes and of the report
    /// (§4.4); the altitude the figures plot.
    pub const ALT_M: &str = "alt_m";
    /// Geodetic altitude (height above the WGS-84 ellipsoid, the altitude the simulator's
    /// atmosphere and winds are evaluated at), m.
    pub const GEODETIC_ALT_M: &str = "geodetic_alt_m";
    /// Magnitude of the inertial velocity, m/s.
    pub const SPEED_M_S: &str = "speed_m_s";
    /// Inertial flight-path angle, deg.
    pub const FPA_DEG: &str = "fpa_deg";
    /// Vehicle mass, kg.
    pub const MASS_KG: &str = "mass_kg";
    /// Thrust direction (unit vector) in ECI, x component, dimensionless.
    pub const U_ECI_X: &str = "u_eci_x";
    /// Thrust direction (unit vector) in ECI, y component, dimensionless.
    pub const U_ECI_Y: &str = "u_eci_y";
    /// Thrust direction (unit vector) in ECI, z component, dimensionless.
    pub const U_ECI_Z: &str = "u_eci_z";
    /// Pitch θ of the body axis: the first of the 2-3-1 Euler angles of the body frame in the
    /// launch plumbline frame (report §3.5 eq. (8)), deg.
    pub const PITCH_DEG: &str = "pitch_deg";
    /// Yaw ψ of the body axis: the second 2-3-1 Euler angle (§3.5 eq. (8)), deg.
    pub const YAW_DEG: &str = "yaw_deg";
    /// Roll φ: the third 2-3-1 Euler angle (§3.5 eq. (8)), deg, in the roll convention of the
    /// mission's `attitude.body_frame` (heads-up or heads-down, §4.3 eq. (4)).
    pub const ROLL_DEG: &str = "roll_deg";
    /// Yaw ψ of the body axis w.r.t. the launch-site NED frame: the first 3-2-1 Euler angle,
    /// heading from north towards east in (−180°, 180°] (the report's Figs. 34, 42, 46–47;
    /// `ascent_frames::YawPitchRoll`). NED is the geodetic one at the pad, inertial and frozen
    /// at lift-off like the plumbline frame. deg.
    pub const NED_YAW_DEG: &str = "ned_yaw_deg";
    /// Pitch θ of the body axis above the launch-site horizontal: the second 3-2-1 Euler angle
    /// w.r.t. NED, in [−90°, 90°] (90° = along the pad's plumb line; Figs. 33, 42, 46–47), deg.
    pub const NED_PITCH_DEG: &str = "ned_pitch_deg";
    /// Roll (bank) φ: the third 3-2-1 Euler angle w.r.t. NED, in (−180°, 180°] (0 = heads-up
    /// wings level), deg; needs the whole body frame, so it is written where the roll is
    /// (flights, with the roll convention of the mission's `attitude.body_frame`).
    pub const NED_ROLL_DEG: &str = "ned_roll_deg";
    /// Angle of attack α (total angle of attack where sideslip is non-zero), deg.
    pub const ALPHA_DEG: &str = "alpha_deg";
    /// Dynamic pressure q, Pa.
    pub const Q_PA: &str = "q_pa";
    /// Product q·α, Pa·rad (the report's N-rad/m², Table 3).
    pub const Q_ALPHA_PA_RAD: &str = "q_alpha_pa_rad";
    /// Axial (thrust-minus-drag along the body axis) acceleration, m/s².
    pub const AXIAL_ACCEL_M_S2: &str = "axial_accel_m_s2";
    /// Throttle setting, dimensionless (1 = full thrust).
    pub const THROTTLE: &str = "throttle";
    /// Delivered thrust, N.
    pub const THRUST_NEWTON: &str = "thrust_newton";
    /// Mach number, dimensionless.
    pub const MACH: &str = "mach";
    /// Earth-relative airspeed |V_r|, m/s.
    pub const AIRSPEED_M_S: &str = "airspeed_m_s";
    /// Index of the burning stage (0-based), stored as a number.
    pub const STAGE: &str = "stage";
}

/// One named column of a [`Table`].
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Machine-friendly name with unit suffix, `[a-z][a-z0-9_]*` (e.g. `alt_m`).
    pub name: String,
    /// Human-readable unit for plot labels (`"m"`, `"m/s"`, `"deg"`, `"-"`); may be empty.
    pub unit: String,
    /// The samples, one per row; `NaN` marks a missing value.
    pub values: Vec<f64>,
}

impl Column {
    /// A column from its parts (validated when it is put into a [`Table`]).
    pub fn new(name: impl Into<String>, unit: impl Into<String>, values: Vec<f64>) -> Self {
        Self { name: name.into(), unit: unit.into(), values }
    }
}

/// Whether `name` matches `[a-z][a-z0-9_]*`.
fn is_valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// A column-oriented table of `f64` samples: every column has the same length, names are valid
/// and unique. Columns keep their insertion order (that is the CSV column order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    columns: Vec<Column>,
}

impl Table {
    /// A validated table. Errors: [`OutputError::InvalidColumnName`],
    /// [`OutputError::DuplicateColumn`], [`OutputError::ColumnLength`].
    pub fn new(columns: Vec<Column>) -> Result<Self, OutputError> {
        let mut table = Table::default();
        for column in columns {
            table.push_column(column)?;
        }
        Ok(table)
    }

    /// Appends a column after validating its name and length.
    pub fn push_column(&mut self, column: Column) -> Result<(), OutputError> {
        if !is_valid_name(&column.name) {
            return Err(OutputError::InvalidColumnName { name: column.name });
        }
        if self.get(&column.name).is_some() {
            return Err(OutputError::DuplicateColumn { name: column.name });
        }
        if let Some(first) = self.columns.first()
            && first.values.len() != column.values.len()
        {
            return Err(OutputError::ColumnLength {
                column: column.name,
                expected: first.values.len(),
                found: column.values.len(),
            });
        }
        self.columns.push(column);
        Ok(())
    }

    /// Number of rows (0 for a table without columns).
    pub fn n_rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    /// Number of columns.
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }

    /// All columns in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// The column names in order.
    pub fn names(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// The column called `name`, if any.
    pub fn get(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The column called `name`, or [`OutputError::MissingColumn`].
    pub fn column(&self, name: &str) -> Result<&Column, OutputError> {
        self.get(name).ok_or_else(|| OutputError::MissingColumn {
            name: name.to_owned(),
            available: self.names().into_iter().map(str::to_owned).collect(),
        })
    }

    /// The values of the column called `name`, or [`OutputError::MissingColumn`].
    pub fn values(&self, name: &str) -> Result<&[f64], OutputError> {
        self.column(name).map(|c| c.values.as_slice())
    }

    /// Consumes the table and returns its columns.
    pub fn into_columns(self) -> Vec<Column> {
        self.columns
    }
}

/// Row-by-row construction of a [`Table`] with a fixed schema (what a simulator recording one
/// sample per step needs).
#[derive(Debug, Clone)]
pub struct TableBuilder {
    table: Table,
    n_pushed: usize,
}

impl TableBuilder {
    /// A builder for the columns `(name, unit)` in `schema`, validated as in [`Table::new`].
    pub fn new(schema: &[(&str, &str)]) -> Result<Self, OutputError> {
        let columns =
            schema.iter().map(|(name, unit)| Column::new(*name, *unit, Vec::new())).collect();
        Ok(Self { table: Table::new(columns)?, n_pushed: 0 })
    }

    /// Appends one row (one value per column, in schema order), or
    /// [`OutputError::RowLength`] without changing the table.
    pub fn push_row(&mut self, row: &[f64]) -> Result<(), OutputError> {
        if row.len() != self.table.columns.len() {
            return Err(OutputError::RowLength {
                row: self.n_pushed,
                expected: self.table.columns.len(),
                found: row.len(),
            });
        }
        for (column, &value) in self.table.columns.iter_mut().zip(row) {
            column.values.push(value);
        }
        self.n_pushed += 1;
        Ok(())
    }

    /// Number of rows pushed so far.
    pub fn n_rows(&self) -> usize {
        self.n_pushed
    }

    /// The finished table.
    pub fn finish(self) -> Table {
        self.table
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rejects_length_mismatch_with_data() {
        let err = Table::new(vec![
            Column::new("t_s", "s", vec![0.0, 1.0]),
            Column::new("alt_m", "m", vec![0.0]),
        ])
        .unwrap_err();
        match err {
            OutputError::ColumnLength { column, expected, found } => {
                assert_eq!(column, "alt_m");
                assert_eq!((expected, found), (2, 1));
            }
            other => panic!("expected ColumnLength, got {other:?}"),
        }
    }

    #[test]
    fn table_rejects_bad_and_duplicate_names() {
        for bad in ["", "Alt_m", "1x", "alt m", "alt,m", "q[pa]"] {
            assert!(
                matches!(
                    Table::new(vec![Column::new(bad, "", vec![])]),
                    Err(OutputError::InvalidColumnName { .. })
                ),
                "name {bad:?} should be rejected"
            );
        }
        assert!(matches!(
            Table::new(vec![Column::new("t_s", "s", vec![]), Column::new("t_s", "s", vec![])]),
            Err(OutputError::DuplicateColumn { .. })
        ));
    }

    #[test]
    fn missing_column_lists_available() {
        let table = Table::new(vec![Column::new("t_s", "s", vec![1.0])]).unwrap();
        match table.values("alt_m").unwrap_err() {
            OutputError::MissingColumn { name, available } => {
                assert_eq!(name, "alt_m");
                assert_eq!(available, vec!["t_s".to_owned()]);
            }
            other => panic!("expected MissingColumn, got {other:?}"),
        }
    }

    #[test]
    fn builder_pushes_rows_and_rejects_short_rows() {
        let mut b = TableBuilder::new(&[("t_s", "s"), ("alt_m", "m")]).unwrap();
        b.push_row(&[0.0, 10.0]).unwrap();
        b.push_row(&[1.0, 20.0]).unwrap();
        assert!(matches!(
            b.push_row(&[2.0]),
            Err(OutputError::RowLength { row: 2, expected: 2, found: 1 })
        ));
        let t = b.finish();
        assert_eq!(t.n_rows(), 2);
        assert_eq!(t.values("alt_m").unwrap(), &[10.0, 20.0]);
    }
}
