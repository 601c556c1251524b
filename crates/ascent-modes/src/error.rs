//! The crate's error type: every invalid target or frame vector is reported with its value.

use crate::general::ElementKind;

/// Which constructor rejected its input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ModeName {
    /// §9.1 Mode 31 (a, e, i).
    Mode31,
    /// §9.2 Mode 41 (a, e, plane normal).
    Mode41,
    /// §9.3 Mode 43 (a, e, i, perigee insertion).
    Mode43,
    /// §9.3 Mode 44 (a, e, i, apogee insertion).
    Mode44,
    /// §9.4 Mode 46 (r, V, i, γ).
    Mode46,
    /// §9.5 Mode 51 (a, e, plane normal, apse insertion).
    Mode51,
    /// §6.1 endo four-constraint problem (r, i, γ at fixed t_f).
    FourConstraint,
    /// §6.1 endo five-constraint problem (r, plane normal, γ = 0 at fixed t_f).
    FiveConstraint,
    /// The general element-subset mode.
    General,
}

impl std::fmt::Display for ModeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

/// A scalar target quantity (non-dimensional unless the name says otherwise).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Quantity {
    /// Semi-major axis a* (R₀).
    SemiMajorAxis,
    /// Eccentricity e*.
    Eccentricity,
    /// Inclination i* (rad).
    Inclination,
    /// Right ascension of the ascending node Ω* (rad).
    Raan,
    /// Argument of perigee ω* (rad).
    ArgPerigee,
    /// True anomaly ν* (rad).
    TrueAnomaly,
    /// Argument of latitude u* (rad).
    ArgLatitude,
    /// Radius r* (R₀).
    Radius,
    /// Inertial speed V* (√(R₀g₀)).
    Speed,
    /// Flight-path angle γ* (rad).
    FlightPathAngle,
    /// Perigee altitude (same length unit as the reference radius).
    PerigeeAltitude,
    /// Reference radius R₀ (same length unit as the altitude).
    ReferenceRadius,
}

/// Which frame vector was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FrameVector {
    /// North-pole unit vector 1_NG (§9.1 eq. 4).
    North,
    /// Target orbit-plane unit normal 1_HG (§9.2 eq. 15).
    PlaneNormal,
    /// ECI x axis (vernal equinox / node reference) in the solver frame.
    EciX,
}

/// Errors of mode construction.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModeError {
    /// A target is outside its valid range (the message states the range).
    #[error("{mode}: {quantity:?} = {value} is outside its valid range {range}")]
    OutOfRange {
        /// Constructor that rejected the input.
        mode: ModeName,
        /// Offending quantity.
        quantity: Quantity,
        /// Value given.
        value: f64,
        /// Valid range, as text.
        range: &'static str,
    },
    /// A frame vector is not finite or not of unit length (|‖v‖ − 1| > 1e-9).
    #[error("{mode}: {vector:?} must be a unit vector, got norm {norm}")]
    NotUnitVector {
        /// Constructor that rejected the input.
        mode: ModeName,
        /// Which vector.
        vector: FrameVector,
        /// Its norm.
        norm: f64,
    },
    /// The ECI x and z axes given are not orthogonal (|x·z| > 1e-9).
    #[error("ECI x and z axes are not orthogonal: x·z = {dot}")]
    AxesNotOrthogonal {
        /// Their dot product.
        dot: f64,
    },
    /// The mode's constraints are rank-deficient for a circular target (e* = 0): the
    /// eccentricity (or argument of perigee) has no smooth gradient there.
    #[error("{mode}: degenerate for a circular target (e* = {e}); use Mode 43/51 or r, V, γ = 0")]
    CircularDegenerate {
        /// Constructor that rejected the input.
        mode: ModeName,
        /// Eccentricity given.
        e: f64,
    },
    /// The mode's constraints are rank-deficient for an equatorial target (sin i* = 0): the
    /// node is undefined and the inclination constraint has no gradient.
    #[error(
        "{mode}: degenerate for an equatorial target (i* = {i_rad} rad); use a plane normal (Mode 41/51)"
    )]
    EquatorialDegenerate {
        /// Constructor that rejected the input.
        mode: ModeName,
        /// Inclination given (rad).
        i_rad: f64,
    },
    /// The general mode needs 1 ≤ k ≤ 6 targets.
    #[error("general mode needs between 1 and 6 targets, got {k}")]
    TargetCount {
        /// Number of targets given.
        k: usize,
    },
    /// The same element was targeted twice.
    #[error("element {element:?} targeted twice")]
    DuplicateElement {
        /// The repeated element.
        element: ElementKind,
    },
    /// The targeted elements are functionally dependent (e.g. {r, V, a}: energy; {e, ν, γ}).
    #[error(
        "targets {elements:?} are functionally dependent: Jacobian rank {rank} < {k} at every generic test state"
    )]
    RedundantTargets {
        /// The targeted elements, in order.
        elements: Vec<ElementKind>,
        /// Numerical rank found.
        rank: usize,
        /// Number of targets.
        k: usize,
    },
    /// The targets cannot be met simultaneously (e.g. r* outside [a(1−e), a(1+e)]).
    #[error("{mode}: inconsistent targets: {detail}")]
    InconsistentTargets {
        /// Constructor that rejected the input.
        mode: ModeName,
        /// What is inconsistent, as text with the numbers.
        detail: InconsistentDetail,
    },
}

/// Detail of an [`ModeError::InconsistentTargets`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum InconsistentDetail {
    /// r* must lie strictly between perigee a(1 − e) and apogee a(1 + e) radii.
    RadiusOutsideOrbit {
        /// Target radius.
        r: f64,
        /// Perigee radius a(1 − e).
        r_perigee: f64,
        /// Apogee radius a(1 + e).
        r_apogee: f64,
    },
    /// With a and r both given, V² = 2/r − 1/a must be positive.
    Unbound {
        /// Target radius.
        r: f64,
        /// Target semi-major axis.
        a: f64,
    },
}

impl std::fmt::Display for InconsistentDetail {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::RadiusOutsideOrbit { r, r_perigee, r_apogee } => write!(
                f,
                "r* = {r} not strictly inside [{r_perigee}, {r_apogee}] (at an apse use γ = 0 instead)"
            ),
            Self::Unbound { r, a } => write!(f, "r* = {r} ≥ 2a* = {} gives V² ≤ 0", 2.0 * a),
        }
    }
}
