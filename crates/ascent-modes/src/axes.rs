//! ECI axes expressed in the solver's inertial frame, and the target plane normal 1_H.
//!
//! The modes never build frames themselves: the caller gives the ECI axes in the solver frame
//! (columns of T_EP, §9.1 eq. 4: 1_NG = T_EP 1_NE). `ascent-frames` owns T_EP; this type only
//! validates the two vectors the modes need.

use nalgebra::{Matrix3, Vector3};

use crate::error::{FrameVector, ModeError, ModeName};
use crate::validate::{UNIT_TOL, unit};

/// ECI x axis (node reference) and z axis (north pole 1_NG) in the solver frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EciAxes {
    x: Vector3<f64>,
    z: Vector3<f64>,
}

impl EciAxes {
    /// Validated axes: both unit (to 1e-9) and orthogonal (|x·z| ≤ 1e-9).
    pub fn new(x: Vector3<f64>, z: Vector3<f64>) -> Result<Self, ModeError> {
        let x = unit(ModeName::General, FrameVector::EciX, x)?;
        let z = unit(ModeName::General, FrameVector::North, z)?;
        let dot = x.dot(&z);
        if dot.abs() > UNIT_TOL {
            return Err(ModeError::AxesNotOrthogonal { dot });
        }
        Ok(Self { x, z })
    }

    /// Axes of a solver frame that is ECI itself.
    pub fn identity() -> Self {
        Self { x: Vector3::x(), z: Vector3::z() }
    }

    /// From T_EP (ECI → solver frame, §9.1 eq. 4): its first and third columns.
    pub fn from_dcm(t_ep: &Matrix3<f64>) -> Result<Self, ModeError> {
        Self::new(t_ep.column(0).into_owned(), t_ep.column(2).into_owned())
    }

    /// ECI x axis (Ω = 0 direction) in the solver frame.
    pub fn x(&self) -> Vector3<f64> {
        self.x
    }

    /// ECI y axis = z × x in the solver frame.
    pub fn y(&self) -> Vector3<f64> {
        self.z.cross(&self.x)
    }

    /// North pole 1_NG (§9.1 eq. 4).
    pub fn north(&self) -> Vector3<f64> {
        self.z
    }

    /// Unit orbit normal 1_HG of the plane (i, Ω), §9.2 eqs. (14)–(15):
    /// 1_HE = (sin Ω sin i, −cos Ω sin i, cos i).
    pub fn orbit_normal(&self, i_rad: f64, raan_rad: f64) -> Vector3<f64> {
        let (si, ci) = i_rad.sin_cos();
        let (so, co) = raan_rad.sin_cos();
        self.x * (so * si) - self.y() * (co * si) + self.z * ci
    }
}
