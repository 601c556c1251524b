//! The general targeting mode: any non-degenerate subset of {a, e, i, Ω, ω, ν, u, r, V, γ}.
//!
//! Ψ_j are the element functions of [`ElementTarget`]; the 6 − k transversality conditions are
//! eq. (28), Γ_i = (p_f + ∂φ/∂x_f)ᵀ ξ_i(x_f), with the smooth orthonormal null basis of
//! [`nullspace`]. Derivatives come from forward-mode AD (`num-dual`): ∂Ψ/∂x with one
//! `DualSVec64<6>` pass; ∂Γ/∂x (which needs ∂ξ/∂x, i.e. second derivatives of Ψ) by running the
//! whole Γ pipeline on nested duals; ∂Γ/∂p = ξᵀ exactly.

mod elements;
mod nullspace;
mod vec3;

pub(crate) use elements::state_from_elements;
pub use elements::{ElementKind, ElementTarget};

use nalgebra::{Const, DMatrix, SMatrix, SVector, Vector3, Vector6};
use num_dual::{DualNum, DualSVec64, DualVec, jacobian};

use crate::axes::EciAxes;
use crate::error::{InconsistentDetail, ModeError, ModeName, Quantity};
use crate::objective::Objective;
use crate::validate;
use crate::{Terminal, TerminalConditions};
use nullspace::{V6, local_frame, null_basis};

/// Relative singular-value threshold below which ∂Ψ/∂x is treated as rank deficient.
const RANK_TOL: f64 = 1e-8;

/// Generic sample orbits (a, e, i, Ω, ω, ν) used at construction to detect structurally
/// dependent target sets and to choose the reference vectors of the null basis. Chosen away
/// from apses, nodes and equatorial/circular orbits.
const SAMPLES: [[f64; 6]; 8] = [
    [1.25, 0.15, 0.9, 0.4, 0.7, 0.3],
    [1.25, 0.15, 0.9, 0.4, 0.7, 1.4],
    [1.25, 0.15, 0.9, 0.4, 0.7, 2.6],
    [1.25, 0.15, 0.9, 0.4, 0.7, 3.9],
    [1.25, 0.15, 0.9, 0.4, 0.7, 5.2],
    [1.05, 0.03, 2.0, 3.0, 2.0, 0.8],
    [1.05, 0.03, 2.0, 3.0, 2.0, 4.4],
    [2.50, 0.60, 0.5, 5.0, 4.0, 1.9],
];

/// General element-subset targeting with eq. (28) transversality.
///
/// Some admissible sets are degenerate only at special states, which no constructor can
/// exclude: {γ, ν} together at the apses (γ = 0 ⇔ ν ∈ {0, π}, ∂γ/∂e = 0 there); ω, ν with
/// e → 0; Ω, u, ω with i → 0; {a, e, r} at r = a(1 ± e).
///
/// The first k residuals are Ψ_j in the order given; the last 6 − k are Γ_i. Use it for any
/// target set the named modes do not cover (argument of perigee, true anomaly / argument of
/// latitude for rendezvous phasing, Ω without a fixed plane normal, …).
#[derive(Debug, Clone, PartialEq)]
pub struct General {
    targets: Vec<ElementTarget>,
    axes: EciAxes,
    objective: Objective,
    /// Indices (into [`local_frame`]) of the 6 − k reference vectors, in Gram–Schmidt order.
    refs: Vec<usize>,
}

impl General {
    /// Validates the targets and picks the null-basis references.
    ///
    /// Rejects: k ∉ 1..=6; duplicates; out-of-range values (a > 0, 0 < e < 1, 0 < i < π,
    /// r > 0, V > 0, |γ| < π/2, finite angles); e* = 0 (use r, V, γ = 0); equatorial i*;
    /// r* ∉ (a(1−e), a(1+e)) or r* ≥ 2a*; and functionally dependent sets ({r, V, a},
    /// {e, ν, γ}, any 4 of {a, e, ν, r, V, γ}, …), detected as rank(∂Ψ/∂x) < k at every
    /// generic sample state.
    pub fn new(
        targets: &[ElementTarget],
        axes: EciAxes,
        objective: Objective,
    ) -> Result<Self, ModeError> {
        let m = ModeName::General;
        let k = targets.len();
        if !(1..=6).contains(&k) {
            return Err(ModeError::TargetCount { k });
        }
        for (j, t) in targets.iter().enumerate() {
            if targets[..j].iter().any(|o| o.kind() == t.kind()) {
                return Err(ModeError::DuplicateElement { element: t.kind() });
            }
            let x = t.value();
            match t {
                ElementTarget::SemiMajorAxis(_) => {
                    validate::semi_major_axis(m, x)?;
                }
                ElementTarget::Eccentricity(_) => {
                    validate::eccentricity_noncircular(m, x)?;
                }
                ElementTarget::Inclination(_) => {
                    validate::inclination_nonequatorial(m, x)?;
                }
                ElementTarget::Raan(_) => {
                    validate::angle(m, Quantity::Raan, x)?;
                }
                ElementTarget::ArgPerigee(_) => {
                    validate::angle(m, Quantity::ArgPerigee, x)?;
                }
                ElementTarget::TrueAnomaly(_) => {
                    validate::angle(m, Quantity::TrueAnomaly, x)?;
                }
                ElementTarget::ArgLatitude(_) => {
                    validate::angle(m, Quantity::ArgLatitude, x)?;
                }
                ElementTarget::Radius(_) => {
                    validate::radius(m, x)?;
                }
                ElementTarget::Speed(_) => {
                    validate::speed(m, x)?;
                }
                ElementTarget::FlightPathAngle(_) => {
                    validate::flight_path_angle(m, x)?;
                }
            }
        }
        let find = |kind: ElementKind| targets.iter().find(|t| t.kind() == kind).map(|t| t.value());
        if let (Some(a), Some(r)) = (find(ElementKind::SemiMajorAxis), find(ElementKind::Radius)) {
            if r >= 2.0 * a {
                return Err(ModeError::InconsistentTargets {
                    mode: m,
                    detail: InconsistentDetail::Unbound { r, a },
                });
            }
            if let Some(e) = find(ElementKind::Eccentricity) {
                let (r_perigee, r_apogee) = (a * (1.0 - e), a * (1.0 + e));
                if r <= r_perigee || r >= r_apogee {
                    return Err(ModeError::InconsistentTargets {
                        mode: m,
                        detail: InconsistentDetail::RadiusOutsideOrbit { r, r_perigee, r_apogee },
                    });
                }
            }
        }

        let mut general = Self { targets: targets.to_vec(), axes, objective, refs: Vec::new() };
        let samples: Vec<(Vector3<f64>, Vector3<f64>)> =
            SAMPLES.iter().map(|el| state_from_elements(*el, &axes)).collect();
        let mut min_rank = usize::MAX;
        let mut max_rank = 0;
        for (r, v) in &samples {
            let j = general.constraint_jacobian(r, v);
            let jk = DMatrix::from_fn(k, 6, |i, c| j[(i, c)]);
            let sv = jk.singular_values();
            let smax = sv.max();
            let rank = sv.iter().filter(|s| **s > RANK_TOL * smax).count();
            min_rank = min_rank.min(rank);
            max_rank = max_rank.max(rank);
        }
        if max_rank < k {
            return Err(ModeError::RedundantTargets {
                elements: targets.iter().map(ElementTarget::kind).collect(),
                rank: max_rank,
                k,
            });
        }
        // Choose the 6 − k local-frame references maximising the worst-case pivot.
        general.refs = general.best_refs(&samples);
        Ok(general)
    }

    /// The same mode with its null-basis references re-chosen for the state (r, V): the
    /// subset of local-frame vectors with the largest Gram–Schmidt pivot there.
    ///
    /// No fixed choice of references spans the null space at *every* state (for {e} alone,
    /// each local direction's ∂e/∂x component vanishes somewhere on the orbit), so the
    /// default choice of [`General::new`] (worst case over generic sample orbits) can lose
    /// rank at special points such as an apse. Re-anchor at the predicted insertion state
    /// once per guidance cycle (not inside a Newton solve, so Γ stays smooth there), or
    /// whenever [`General::basis_conditioning`] drops below ~0.1. Re-anchoring changes Γ's
    /// representation, not its zero set.
    pub fn anchored_at(mut self, r: &Vector3<f64>, v: &Vector3<f64>) -> Self {
        self.refs = self.best_refs(&[(*r, *v)]);
        self
    }

    /// Reference subset (size 6 − k, ascending) maximising the worst-case pivot over `states`.
    fn best_refs(&self, states: &[(Vector3<f64>, Vector3<f64>)]) -> Vec<usize> {
        let n_free = 6 - self.targets.len();
        let mut best: (f64, Vec<usize>) = (-1.0, Vec::new());
        for mask in 0u32..64 {
            if mask.count_ones() as usize != n_free {
                continue;
            }
            let sel: Vec<usize> = (0..6).filter(|b| mask & (1 << b) != 0).collect();
            let worst = states
                .iter()
                .map(|(r, v)| self.basis_with(r, v, &sel).1)
                .fold(f64::INFINITY, f64::min);
            if worst > best.0 {
                best = (worst, sel);
            }
        }
        best.1
    }

    /// The targets, in residual order.
    pub fn targets(&self) -> &[ElementTarget] {
        &self.targets
    }
    /// The objective φ used in eq. (28).
    pub fn objective(&self) -> Objective {
        self.objective
    }
    /// The ECI axes in the solver frame.
    pub fn axes(&self) -> EciAxes {
        self.axes
    }

    /// Ψ(r, V) (first k entries; the rest are 0).
    pub fn constraints(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector6<f64> {
        Vector6::from(self.psi_generic([r.x, r.y, r.z, v.x, v.y, v.z]))
    }

    /// ∂Ψ/∂(r, V) (first k rows; the rest are 0), by forward-mode AD.
    pub fn constraint_jacobian(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> SMatrix<f64, 6, 6> {
        let x = SVector::<f64, 6>::from([r.x, r.y, r.z, v.x, v.y, v.z]);
        jacobian(|x: SVector<DualSVec64<6>, 6>| SVector::from(self.psi_generic(x.into())), &x).1
    }

    /// The orthonormal null-space basis ξ_1..ξ_{6−k} of ∂Ψ/∂x at (r, V) used in eq. (28).
    pub fn null_basis(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vec<Vector6<f64>> {
        self.basis_with(r, v, &self.refs).0.into_iter().map(Vector6::from).collect()
    }

    /// Smallest Gram–Schmidt pivot of the projected references at (r, V), in (0, 1]: a
    /// diagnostic of how well the fixed references span the null space there (near 0: the
    /// transversality rows lose rank; ∂Ψ/∂x itself may be degenerate).
    pub fn basis_conditioning(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
        self.basis_with(r, v, &self.refs).1
    }

    fn basis_with(&self, r: &Vector3<f64>, v: &Vector3<f64>, sel: &[usize]) -> (Vec<V6<f64>>, f64) {
        let j = self.constraint_jacobian(r, v);
        let rows: Vec<V6<f64>> =
            (0..self.targets.len()).map(|i| std::array::from_fn(|c| j[(i, c)])).collect();
        let frame = local_frame([r.x, r.y, r.z], [v.x, v.y, v.z]);
        let refs: Vec<V6<f64>> = sel.iter().map(|&b| frame[b]).collect();
        null_basis(&rows, &refs)
    }

    fn psi_generic<D: DualNum<Primitive = f64> + Copy>(&self, x: [D; 6]) -> [D; 6] {
        let r = [x[0], x[1], x[2]];
        let v = [x[3], x[4], x[5]];
        let mut out = [D::from(0.0); 6];
        for (o, t) in out.iter_mut().zip(&self.targets) {
            *o = t.residual(r, v, &self.axes);
        }
        out
    }

    /// Γ_i(x, p), i = 1..6 − k, over any dual number in x (p is constant).
    fn gamma_generic<D: DualNum<Primitive = f64> + Copy>(&self, x: [D; 6], p: &[f64; 6]) -> Vec<D> {
        let xv = SVector::<D, 6>::from(x);
        let (_, j) = jacobian(
            |xx: SVector<DualVec<D, Const<6>>, 6>| SVector::from(self.psi_generic(xx.into())),
            &xv,
        );
        let k = self.targets.len();
        let rows: Vec<V6<D>> = (0..k).map(|i| std::array::from_fn(|c| j[(i, c)])).collect();
        let frame = local_frame([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
        let refs: Vec<V6<D>> = self.refs.iter().map(|&b| frame[b]).collect();
        let (basis, _) = null_basis(&rows, &refs);
        let grad = self.objective.gradient_generic(&x);
        basis
            .iter()
            .map(|xi| (0..6).fold(D::from(0.0), |s, m| s + xi[m] * (grad[m] + p[m])))
            .collect()
    }
}

fn pack_x(t: &Terminal) -> [f64; 6] {
    [t.r.x, t.r.y, t.r.z, t.v.x, t.v.y, t.v.z]
}

fn pack_p(t: &Terminal) -> [f64; 6] {
    [t.p_r.x, t.p_r.y, t.p_r.z, t.p_v.x, t.p_v.y, t.p_v.z]
}

impl TerminalConditions for General {
    fn n_constraints(&self) -> usize {
        self.targets.len()
    }

    fn residual(&self, t: &Terminal) -> Vector6<f64> {
        let k = self.targets.len();
        let mut f = Vector6::from(self.psi_generic(pack_x(t)));
        for (i, g) in self.gamma_generic(pack_x(t), &pack_p(t)).into_iter().enumerate() {
            f[k + i] = g;
        }
        f
    }

    fn jacobian(&self, t: &Terminal) -> SMatrix<f64, 6, 12> {
        let k = self.targets.len();
        let mut out = SMatrix::<f64, 6, 12>::zeros();
        let jpsi = self.constraint_jacobian(&t.r, &t.v);
        out.view_mut((0, 0), (k, 6)).copy_from(&jpsi.view((0, 0), (k, 6)));
        if k == 6 {
            return out;
        }
        let p = pack_p(t);
        let x = SVector::<f64, 6>::from(pack_x(t));
        let n_free = 6 - k;
        let (_, jx) = jacobian(
            |xx: SVector<DualSVec64<6>, 6>| {
                let g = self.gamma_generic(xx.into(), &p);
                SVector::<DualSVec64<6>, 6>::from_fn(|i, _| {
                    if i < n_free { g[i] } else { DualSVec64::from(0.0) }
                })
            },
            &x,
        );
        let basis = self.null_basis(&t.r, &t.v);
        for i in 0..n_free {
            for c in 0..6 {
                out[(k + i, c)] = jx[(i, c)];
                out[(k + i, 6 + c)] = basis[i][c];
            }
        }
        out
    }
}
