//! Typed direction-cosine matrices [`Dcm<To, From>`] and the zero-size frame markers of the
//! report's frames (§3): [`Eci`], [`Ecef`], [`Plumbline`], [`Ned`], [`Body`].
//!
//! `Dcm<To, From>` maps the components of a vector in frame `From` to its components in frame
//! `To`: `v_to = dcm_to_from.apply(&v_from)`. The generic order follows Basilisk's `[BN]`
//! notation (to, from), so composition type-checks with the middle frame cancelling:
//! `Dcm<A, B> * Dcm<B, C> = Dcm<A, C>`.
//!
//! The report's T_EP ("from ECI to the plumbline frame", §3.5 eq. (3)) is `Dcm<Plumbline, Eci>`;
//! its T_BP ("from body frame to plumbline frame", eq. (4)) is `Dcm<Plumbline, Body>`, whose
//! columns are the body axes expressed in the plumbline frame.
//!
//! Vectors stay plain `nalgebra::Vector3<f64>`; the frame is in the variable name (see the crate
//! documentation).

use crate::error::FrameError;
use core::fmt;
use core::marker::PhantomData;
use core::ops::Mul;
use nalgebra::{Matrix3, Vector3};

/// Earth-centred inertial frame X_I Y_I Z_I (§3.1): Z along the rotation axis (north), X through
/// the Greenwich meridian on the equator *at the time of launch*, frozen thereafter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Eci;

/// Earth-centred Earth-fixed frame: coincides with [`Eci`] at launch (t = 0) and rotates with
/// the Earth at ω_E about Z afterwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ecef;

/// Inertial launch plumbline (guidance) frame X_P Y_P Z_P (§3.2), origin at the Earth's centre:
/// X_P up along the launch site's geocentric radial at launch (see [`crate::launch`] for why
/// geocentric), Z_P downrange along the launch azimuth, Y_P completing the right-hand triad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plumbline;

/// Launch-site north-east-down frame (§3.3), inertial, fixed at launch time: X north, Y east,
/// Z down.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ned;

/// Vehicle body frame X_B Y_B Z_B (§3.4): X along the longitudinal axis 1_b, Z in the plane of
/// symmetry pointing "down", Y to the right (1_y).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Body;

/// Tolerance on ‖CᵀC − I‖ (max abs entry) accepted by [`Dcm::from_matrix`]. Orthonormal matrices
/// built from trigonometric functions in f64 are within a few 1e-16.
pub const ORTHONORMALITY_TOL: f64 = 1e-9;

/// Direction-cosine (rotation) matrix from frame `From` to frame `To`.
///
/// Invariant: the matrix is proper orthonormal (CᵀC = I, det C = +1). Constructors other than
/// [`Dcm::from_matrix_unchecked`] guarantee it.
pub struct Dcm<To, From> {
    m: Matrix3<f64>,
    frames: PhantomData<fn() -> (To, From)>,
}

impl<To, From> Dcm<To, From> {
    /// The identity rotation (for frames that coincide).
    pub fn identity() -> Self {
        Self::from_matrix_unchecked(Matrix3::identity())
    }

    /// Wraps a matrix without checking orthonormality. Use for matrices built analytically from
    /// angles; prefer [`Dcm::from_matrix`] for data of unknown quality.
    pub fn from_matrix_unchecked(m: Matrix3<f64>) -> Self {
        Self { m, frames: PhantomData }
    }

    /// Wraps a matrix after checking that it is finite, orthonormal to
    /// [`ORTHONORMALITY_TOL`] and has determinant +1.
    pub fn from_matrix(m: Matrix3<f64>) -> Result<Self, FrameError> {
        for &c in m.iter() {
            crate::error::finite("dcm entry", c)?;
        }
        let err = orthonormality_error(&m);
        if err > ORTHONORMALITY_TOL {
            return Err(FrameError::OutOfRange {
                quantity: "dcm max |CᵀC − I| entry",
                value: err,
                allowed: "<= ORTHONORMALITY_TOL (1e-9)",
            });
        }
        let det = m.determinant();
        if det <= 0.0 {
            return Err(FrameError::OutOfRange {
                quantity: "dcm determinant",
                value: det,
                allowed: "+1 (proper rotation)",
            });
        }
        Ok(Self::from_matrix_unchecked(m))
    }

    /// Builds the DCM whose **rows** are the unit axes of frame `To` expressed in frame `From`
    /// (unchecked; the caller supplies an orthonormal right-handed triad).
    pub fn from_rows_unchecked(
        x_to: &Vector3<f64>,
        y_to: &Vector3<f64>,
        z_to: &Vector3<f64>,
    ) -> Self {
        Self::from_matrix_unchecked(Matrix3::from_rows(&[
            x_to.transpose(),
            y_to.transpose(),
            z_to.transpose(),
        ]))
    }

    /// Builds the DCM whose **columns** are the unit axes of frame `From` expressed in frame
    /// `To` (unchecked). E.g. T_BP from the body axes 1_b, 1_y, 1_z in plumbline components.
    pub fn from_columns_unchecked(
        x_from: &Vector3<f64>,
        y_from: &Vector3<f64>,
        z_from: &Vector3<f64>,
    ) -> Self {
        Self::from_matrix_unchecked(Matrix3::from_columns(&[*x_from, *y_from, *z_from]))
    }

    /// The raw matrix (maps `From` components to `To` components by left multiplication).
    pub fn matrix(&self) -> Matrix3<f64> {
        self.m
    }

    /// The inverse rotation, `Dcm<From, To>`.
    pub fn transpose(&self) -> Dcm<From, To> {
        Dcm::from_matrix_unchecked(self.m.transpose())
    }

    /// Components in `To` of a vector given by its components in `From`.
    pub fn apply(&self, v_from: &Vector3<f64>) -> Vector3<f64> {
        self.m * v_from
    }

    /// Row `i` (0, 1, 2): axis `i` of frame `To` expressed in frame `From`.
    /// Returns `None` for `i > 2`.
    pub fn row(&self, i: usize) -> Option<Vector3<f64>> {
        (i < 3).then(|| self.m.row(i).transpose())
    }

    /// Column `j` (0, 1, 2): axis `j` of frame `From` expressed in frame `To`.
    /// Returns `None` for `j > 2`.
    pub fn column(&self, j: usize) -> Option<Vector3<f64>> {
        (j < 3).then(|| self.m.column(j).into_owned())
    }

    /// Largest absolute entry of CᵀC − I (0 for an exact rotation).
    pub fn orthonormality_error(&self) -> f64 {
        orthonormality_error(&self.m)
    }
}

fn orthonormality_error(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).amax()
}

impl<To, From> Clone for Dcm<To, From> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<To, From> Copy for Dcm<To, From> {}

impl<To, From> PartialEq for Dcm<To, From> {
    fn eq(&self, other: &Self) -> bool {
        self.m == other.m
    }
}

impl<To, From> fmt::Debug for Dcm<To, From> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Dcm<{}, {}>{:?}", short_name::<To>(), short_name::<From>(), self.m)
    }
}

fn short_name<T>() -> &'static str {
    let full = core::any::type_name::<T>();
    full.rsplit("::").next().unwrap_or(full)
}

impl<A, B, C> Mul<Dcm<B, C>> for Dcm<A, B> {
    type Output = Dcm<A, C>;
    fn mul(self, rhs: Dcm<B, C>) -> Dcm<A, C> {
        Dcm::from_matrix_unchecked(self.m * rhs.m)
    }
}

impl<A, B, C> Mul<&Dcm<B, C>> for &Dcm<A, B> {
    type Output = Dcm<A, C>;
    fn mul(self, rhs: &Dcm<B, C>) -> Dcm<A, C> {
        Dcm::from_matrix_unchecked(self.m * rhs.m)
    }
}

impl<A, B> Mul<Vector3<f64>> for Dcm<A, B> {
    type Output = Vector3<f64>;
    fn mul(self, rhs: Vector3<f64>) -> Vector3<f64> {
        self.m * rhs
    }
}

impl<A, B> Mul<&Vector3<f64>> for &Dcm<A, B> {
    type Output = Vector3<f64>;
    fn mul(self, rhs: &Vector3<f64>) -> Vector3<f64> {
        self.m * rhs
    }
}

/// Active rotation by `angle_rad` about X: the matrix `[[1,0,0],[0,c,−s],[0,s,c]]`.
/// (Its transpose is the passive "frame rotation" R1.)
pub(crate) fn rot_x(angle_rad: f64) -> Matrix3<f64> {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Active rotation about Y: `[[c,0,s],[0,1,0],[−s,0,c]]`.
pub(crate) fn rot_y(angle_rad: f64) -> Matrix3<f64> {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Active rotation about Z: `[[c,−s,0],[s,c,0],[0,0,1]]`.
pub(crate) fn rot_z(angle_rad: f64) -> Matrix3<f64> {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const ROT_TOL: f64 = 1e-13; // a few ulps of products of O(1) trigonometric terms

    #[test]
    fn composition_and_transpose() {
        let a: Dcm<Plumbline, Eci> = Dcm::from_matrix_unchecked(rot_z(0.3) * rot_x(-1.1));
        let b: Dcm<Eci, Body> = Dcm::from_matrix_unchecked(rot_y(0.7));
        let c: Dcm<Plumbline, Body> = a * b;
        let v = Vector3::new(1.0, 2.0, 3.0);
        assert!((c.apply(&v) - a.apply(&b.apply(&v))).norm() < ROT_TOL);
        let id: Dcm<Eci, Eci> = a.transpose() * a;
        assert!((id.matrix() - Matrix3::identity()).amax() < ROT_TOL);
        assert!((a * v - a.apply(&v)).norm() == 0.0);
        assert_eq!(a.row(0).map(|r| r.dot(&a.row(1).unwrap()).abs() < ROT_TOL), Some(true));
        assert_eq!(a.row(3), None);
        assert_eq!(a.column(2).unwrap(), a.transpose().row(2).unwrap());
        let s = format!("{a:?}");
        assert!(s.starts_with("Dcm<Plumbline, Eci>"), "{s}");
    }

    #[test]
    fn active_rotation_direction_is_pinned() {
        // Rotating X by +90° about Z gives +Y (right-hand rule).
        let v = rot_z(core::f64::consts::FRAC_PI_2) * Vector3::x();
        assert!((v - Vector3::y()).norm() < ROT_TOL);
        let v = rot_x(core::f64::consts::FRAC_PI_2) * Vector3::y();
        assert!((v - Vector3::z()).norm() < ROT_TOL);
        let v = rot_y(core::f64::consts::FRAC_PI_2) * Vector3::z();
        assert!((v - Vector3::x()).norm() < ROT_TOL);
    }

    #[test]
    fn nalgebra_quaternion_direction_is_pinned() {
        // nalgebra's UnitQuaternion::from_axis_angle(z, a) is the *active* rotation R_z(a),
        // i.e. Dcm<A, B> for a frame B rotated by −a about Z relative to A. Pinned here so that
        // a quaternion-based caller knows which way round to wrap it.
        let q = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
        assert!((q.to_rotation_matrix().into_inner() - rot_z(0.3)).amax() < ROT_TOL);
        let q = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -1.2);
        assert!((q.to_rotation_matrix().into_inner() - rot_x(-1.2)).amax() < ROT_TOL);
    }

    #[test]
    fn from_matrix_rejects_non_rotations() {
        assert!(Dcm::<Eci, Ecef>::from_matrix(Matrix3::identity() * 2.0).is_err());
        assert!(Dcm::<Eci, Ecef>::from_matrix(-Matrix3::identity()).is_err());
        let mut m = Matrix3::identity();
        m[(0, 1)] = f64::NAN;
        assert!(Dcm::<Eci, Ecef>::from_matrix(m).is_err());
        assert!(Dcm::<Eci, Ecef>::from_matrix(rot_y(2.0) * rot_z(-0.4)).is_ok());
    }

    proptest! {
        #[test]
        fn prop_products_stay_orthonormal(a in -7.0..7.0f64, b in -7.0..7.0f64, c in -7.0..7.0f64) {
            let d: Dcm<Body, Ned> = Dcm::from_matrix_unchecked(rot_z(a) * rot_y(b) * rot_x(c));
            prop_assert!(d.orthonormality_error() < ROT_TOL);
            prop_assert!((d.matrix().determinant() - 1.0).abs() < ROT_TOL);
            let back: Dcm<Ned, Ned> = d.transpose() * d;
            prop_assert!((back.matrix() - Matrix3::identity()).amax() < ROT_TOL);
        }
    }
}
