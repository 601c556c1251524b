//! Element targets of the general mode and their constraint functions Ψ_j(r, V).
//!
//! Each constraint is written once, generic over a dual number, so its gradient (and the
//! gradient of its gradient, for the transversality Jacobian) comes from forward-mode AD
//! (`num-dual`). Angles are constrained through a wrapped difference
//! atan2(sin(θ − θ*), cos(θ − θ*)), smooth near the target and without the spurious root at
//! θ* + π that a plain sin(θ − θ*) would have.

use nalgebra::Vector3;
use num_dual::DualNum;

use super::vec3::{V3, cross, dot, lift, norm, scale, sub};
use crate::axes::EciAxes;

/// Which element a target constrains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ElementKind {
    /// Semi-major axis a.
    SemiMajorAxis,
    /// Eccentricity e.
    Eccentricity,
    /// Inclination i.
    Inclination,
    /// Right ascension of the ascending node Ω.
    Raan,
    /// Argument of perigee ω.
    ArgPerigee,
    /// True anomaly ν.
    TrueAnomaly,
    /// Argument of latitude u = ω + ν.
    ArgLatitude,
    /// Radius r.
    Radius,
    /// Inertial speed V.
    Speed,
    /// Inertial flight-path angle γ.
    FlightPathAngle,
}

/// One target: an element and its value (non-dimensional: R₀, √(R₀g₀); angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ElementTarget {
    /// a* (R₀), Ψ = ½V² − 1/r + 1/(2a*) (energy form, §9.1 eq. 7).
    SemiMajorAxis(f64),
    /// e* ∈ (0, 1), Ψ = |e| − e*, e = (V² − 1/r) r − (rᵀV) V.
    Eccentricity(f64),
    /// i* ∈ (0, π), Ψ = 1_Nᵀh/|h| − cos i*.
    Inclination(f64),
    /// Ω* (rad), Ψ = wrap(Ω − Ω*), node n = 1_N × h measured from the ECI x axis.
    Raan(f64),
    /// ω* (rad), Ψ = wrap(ω − ω*), angle from n to e about h.
    ArgPerigee(f64),
    /// ν* (rad), Ψ = wrap(ν − ν*), angle from e to r about h.
    TrueAnomaly(f64),
    /// u* (rad), Ψ = wrap(u − u*), angle from n to r about h.
    ArgLatitude(f64),
    /// r* (R₀), Ψ = |r| − r*.
    Radius(f64),
    /// V* (√(R₀g₀)), Ψ = |V| − V*.
    Speed(f64),
    /// γ* ∈ (−π/2, π/2), Ψ = rᵀV/(|r||V|) − sin γ*.
    FlightPathAngle(f64),
}

impl ElementTarget {
    /// The element constrained.
    pub fn kind(&self) -> ElementKind {
        match self {
            Self::SemiMajorAxis(_) => ElementKind::SemiMajorAxis,
            Self::Eccentricity(_) => ElementKind::Eccentricity,
            Self::Inclination(_) => ElementKind::Inclination,
            Self::Raan(_) => ElementKind::Raan,
            Self::ArgPerigee(_) => ElementKind::ArgPerigee,
            Self::TrueAnomaly(_) => ElementKind::TrueAnomaly,
            Self::ArgLatitude(_) => ElementKind::ArgLatitude,
            Self::Radius(_) => ElementKind::Radius,
            Self::Speed(_) => ElementKind::Speed,
            Self::FlightPathAngle(_) => ElementKind::FlightPathAngle,
        }
    }

    /// The target value.
    pub fn value(&self) -> f64 {
        match *self {
            Self::SemiMajorAxis(x)
            | Self::Eccentricity(x)
            | Self::Inclination(x)
            | Self::Raan(x)
            | Self::ArgPerigee(x)
            | Self::TrueAnomaly(x)
            | Self::ArgLatitude(x)
            | Self::Radius(x)
            | Self::Speed(x)
            | Self::FlightPathAngle(x) => x,
        }
    }

    /// Ψ_j(r, V) over any dual number.
    pub(crate) fn residual<D: DualNum<Primitive = f64> + Copy>(
        &self,
        r: V3<D>,
        v: V3<D>,
        axes: &EciAxes,
    ) -> D {
        let rn = norm(r);
        let h = cross(r, v);
        let north: V3<D> = lift(&axes.north());
        match *self {
            Self::SemiMajorAxis(a) => dot(v, v) * 0.5 - rn.recip() + 0.5 / a,
            Self::Eccentricity(e) => norm(ecc_vector(r, v)) - e,
            Self::Inclination(i) => dot(h, north) / norm(h) - i.cos(),
            Self::Raan(raan) => {
                let n = cross(north, h);
                let (s, c) = raan.sin_cos();
                let n_star: V3<D> = lift(&(axes.x() * c + axes.y() * s));
                dot(north, cross(n_star, n)).atan2(dot(n_star, n))
            }
            Self::ArgPerigee(w) => {
                let n = cross(north, h);
                wrapped_angle(n, ecc_vector(r, v), h, w)
            }
            Self::TrueAnomaly(nu) => wrapped_angle(ecc_vector(r, v), r, h, nu),
            Self::ArgLatitude(u) => wrapped_angle(cross(north, h), r, h, u),
            Self::Radius(rs) => rn - rs,
            Self::Speed(vs) => norm(v) - vs,
            Self::FlightPathAngle(g) => dot(r, v) / (rn * norm(v)) - g.sin(),
        }
    }
}

/// Eccentricity vector e = (V² − 1/r) r − (rᵀV) V (μ = 1).
fn ecc_vector<D: DualNum<Primitive = f64> + Copy>(r: V3<D>, v: V3<D>) -> V3<D> {
    let c = dot(v, v) - norm(r).recip();
    sub(scale(r, c), scale(v, dot(r, v)))
}

/// wrap(θ − θ*) where θ is the angle from `from` to `to` about `axis`:
/// atan2(sin θ cos θ* − cos θ sin θ*, cos θ cos θ* + sin θ sin θ*) with unnormalised
/// sin θ ∝ axisᵀ(from × to)/|axis|, cos θ ∝ fromᵀto (common positive factor cancels).
fn wrapped_angle<D: DualNum<Primitive = f64> + Copy>(
    from: V3<D>,
    to: V3<D>,
    axis: V3<D>,
    target: f64,
) -> D {
    let s = dot(axis, cross(from, to)) / norm(axis);
    let c = dot(from, to);
    let (st, ct) = target.sin_cos();
    (s * ct - c * st).atan2(c * ct + s * st)
}

/// Position and velocity from elements (μ = 1), in the solver frame of `axes`
/// (perifocal → ECI by R₃(−Ω)R₁(−i)R₃(−ω), then ECI → solver with the axes' columns).
pub(crate) fn state_from_elements(el: [f64; 6], axes: &EciAxes) -> (Vector3<f64>, Vector3<f64>) {
    let [a, e, i, raan, w, nu] = el;
    let p = a * (1.0 - e * e);
    let (sn, cn) = nu.sin_cos();
    let rr = p / (1.0 + e * cn);
    let r_pf = Vector3::new(rr * cn, rr * sn, 0.0);
    let v_pf = Vector3::new(-sn, e + cn, 0.0) * (1.0 / p).sqrt();
    let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), raan)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), i)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), w);
    let m = nalgebra::Matrix3::from_columns(&[axes.x(), axes.y(), axes.north()]);
    (m * (rot * r_pf), m * (rot * v_pf))
}
