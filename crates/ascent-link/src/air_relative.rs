//! The air-relative attitude law a [`crate::Command`] may carry ([`AirRelativeAttitude`]): the
//! guidance's planned angle of attack flown about the vehicle's **sensed** air-relative
//! velocity, with a q·α load-relief limiter, evaluated by the simulator at every derivative
//! evaluation (a state feedback, like an ascent autopilot flying α and load relief rather than
//! an inertial attitude).
//!
//! The guidance plans its body axis 1_b,p at an angle of attack α_p from the air-relative
//! velocity it predicts with the wind it is told, V̂_r,p (report §4.3: α is the angle between
//! 1_b and V_r in the zero-sideslip plane of symmetry). When the vehicle flies through another
//! wind, its actual V̂_r differs from V̂_r,p by ≈ ΔV_w/V_r, so the inertial 1_b,p gives another α
//! (and another q·α) than planned. This law keeps the planned α and its plane instead:
//! ```text
//! α_p = ∠(V̂_r,p, 1_b,p)
//! ê_p = unit(1_b,p − (1_b,p·V̂_r,p) V̂_r,p)       the planned direction of α (⊥ V̂_r,p)
//! ê   = unit(ê_p − (ê_p·V̂_r) V̂_r)               the same direction, ⊥ the sensed V̂_r
//! α   = min(α_p, Q_α / q)                        load relief: |qα| ≤ Q_α with the sensed q
//! 1_b = V̂_r cos α + ê sin α
//! ```
//! With V̂_r = V̂_r,p and q α_p ≤ Q_α it returns 1_b,p exactly (up to rounding). Where the law
//! is undefined (air speed below the simulator's `min_airspeed_m_s`, no atmosphere, planned α
//! ≈ 0 so that ê_p has no direction — then 1_b = V̂_r —, or ê_p ∥ V̂_r) the rules are stated on
//! [`AirRelativeAttitude::body_axis`].
//!
//! **Blend.** [`AlphaBlend`] says how far the commanded axis follows this law before the
//! limiter: all the way ([`AlphaBlend::Alpha`], w = 1), by the normal-force weight
//! ([`AlphaBlend::NormalForce`]), or not at all ([`AlphaBlend::Planned`], w = 0: the planned
//! 1_b,p, only the limiter turning it towards the sensed V̂_r where q|α| would exceed Q_α);
//! 1_b = nlerp(1_b,p, law, w), then the limiter.
//!
//! **Sensing assumption.** The simulator hands the law the true air-relative velocity
//! V_r = V − ω_E × r − V_w of the *actual* wind and the true q (perfect air data, consistent
//! with the perfect navigation of the closed loop). On a real vehicle α (or q·α) comes from an
//! air-data system or from the IMU's normal acceleration, n_z ≈ q S C_Nα α / m.

use crate::command::{CommandError, DirectionLaw};
use nalgebra::Vector3;

/// Below this |ê_p| (= sin α_p) or |ê| the plane of α is undefined (module doc).
const MIN_PLANE_NORM: f64 = 1e-9;

/// Fly the planned α about the sensed air-relative velocity with a q·α limiter (module doc).
/// The command's [`DirectionLaw`] is the planned body axis 1_b,p.
#[derive(Debug, Clone, PartialEq)]
pub struct AirRelativeAttitude {
    /// The planned air-relative velocity direction V̂_r,p over the cycle (ECI), from the wind
    /// the guidance is told.
    pub planned_v_rel: DirectionLaw,
    /// Load-relief limit Q_α on |qα|, Pa·rad (`None`: no limiter).
    /// ```text
    /// finite, > 0 if given
    /// ```
    pub q_alpha_limit_pa_rad: Option<f64>,
    /// How much of the flow-angle error the body axis follows (module doc).
    pub blend: AlphaBlend,
}

/// How far the commanded body axis turns from the planned 1_b,p towards the planned α about
/// the sensed V̂_r (module doc, "Blend").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AlphaBlend {
    /// Not at all: the planned 1_b,p (weight w = 0), only the load-relief limiter acts.
    Planned,
    /// All the way: the planned α about the sensed V̂_r (weight w = 1).
    Alpha,
    /// The weight w = N_α / (T − A + N_α) that keeps the planned normal specific force to first
    /// order in the flow-angle error (N_α = q S ∂C_N/∂α, module doc).
    NormalForce,
}

/// What the vehicle senses for the law at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// Air-relative velocity V_r (ECI), m/s.
    pub v_rel_m_s: Vector3<f64>,
    /// Dynamic pressure q, Pa.
    pub q_pa: f64,
    /// Normal-force slope N_α = q S ∂C_N/∂α at the planned α, N/rad.
    pub normal_force_slope_newton_rad: f64,
    /// Thrust minus axial force T − A at the planned α, N.
    pub thrust_minus_axial_newton: f64,
}

impl AirData {
    /// The weight w of [`AlphaBlend::NormalForce`], in [0, 1].
    pub fn normal_force_weight(&self) -> f64 {
        let (n, t) = (self.normal_force_slope_newton_rad, self.thrust_minus_axial_newton);
        let w = n / (t.max(0.0) + n);
        if w.is_finite() { w.clamp(0.0, 1.0) } else { 0.0 }
    }
}

impl AirRelativeAttitude {
    /// Checks the planned-velocity law and the limit.
    pub fn validate(&self) -> Result<(), CommandError> {
        self.planned_v_rel.validate()?;
        if let Some(q) = self.q_alpha_limit_pa_rad {
            if !q.is_finite() {
                return Err(CommandError::NotFinite { quantity: "q_alpha_limit_pa_rad", value: q });
            }
            if q <= 0.0 {
                return Err(CommandError::OutOfRange {
                    quantity: "q_alpha_limit_pa_rad",
                    value: q,
                    allowed: "> 0",
                });
            }
        }
        Ok(())
    }

    /// The commanded body axis at `t_s` from the planned one `planned_b` (unit) and the sensed
    /// air data (module doc). Returns `planned_b` where the planned V̂_r,p is degenerate or
    /// ê_p is parallel to the sensed V̂_r, and the sensed V̂_r (before the blend) when the planned
    /// α is below 1e-9 rad. The caller passes `None` where there is no air (below the minimum
    /// air speed or without an atmosphere); then `planned_b` is flown.
    pub fn body_axis(
        &self,
        t_s: f64,
        planned_b: &Vector3<f64>,
        sensed: Option<&AirData>,
    ) -> Vector3<f64> {
        let Some(air) = sensed else { return *planned_b };
        let speed = air.v_rel_m_s.norm();
        if !(speed > 0.0 && speed.is_finite()) {
            return *planned_b;
        }
        let w = air.v_rel_m_s / speed;
        let about = self.alpha_about(t_s, planned_b, &w);
        let weight = match self.blend {
            AlphaBlend::Planned => 0.0,
            AlphaBlend::Alpha => 1.0,
            AlphaBlend::NormalForce => air.normal_force_weight(),
        };
        let blended = (planned_b * (1.0 - weight) + about * weight).normalize();
        let u = if blended.iter().all(|x| x.is_finite()) { blended } else { *planned_b };
        match self.q_alpha_limit_pa_rad {
            Some(lim) => limit_alpha(&u, &w, lim / air.q_pa),
            None => u,
        }
    }

    /// The planned α about the sensed unit air-relative velocity `w` (module doc, unclipped).
    fn alpha_about(&self, t_s: f64, planned_b: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
        let Some(w_p) = self.planned_v_rel.direction_at(t_s) else { return *planned_b };
        let perp_p = planned_b - w_p * planned_b.dot(&w_p);
        let sin_p = perp_p.norm();
        let alpha_p = sin_p.atan2(planned_b.dot(&w_p));
        if sin_p < MIN_PLANE_NORM {
            return if alpha_p < 1.0 { *w } else { *planned_b };
        }
        let e_p = perp_p / sin_p;
        let perp = e_p - w * e_p.dot(w);
        let n = perp.norm();
        if n < MIN_PLANE_NORM {
            return *planned_b;
        }
        let (s, c) = alpha_p.sin_cos();
        w * c + perp * (s / n)
    }
}

/// `u` turned towards `w` (both unit) in their plane until ∠(w, u) ≤ `alpha_max_rad`.
fn limit_alpha(u: &Vector3<f64>, w: &Vector3<f64>, alpha_max_rad: f64) -> Vector3<f64> {
    let perp = u - w * u.dot(w);
    let sin_a = perp.norm();
    let alpha = sin_a.atan2(u.dot(w));
    // Within the limit, or NaN (no limit can be applied): unchanged.
    if alpha.partial_cmp(&alpha_max_rad) != Some(std::cmp::Ordering::Greater)
        || sin_a < MIN_PLANE_NORM
    {
        return *u;
    }
    let (s, c) = alpha_max_rad.sin_cos();
    w * c + perp * (s / sin_a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(w_p: Vector3<f64>, lim: Option<f64>) -> AirRelativeAttitude {
        AirRelativeAttitude {
            planned_v_rel: DirectionLaw::fixed(w_p),
            q_alpha_limit_pa_rad: lim,
            blend: AlphaBlend::Alpha,
        }
    }

    fn air(w: Vector3<f64>, q_pa: f64) -> AirData {
        AirData {
            v_rel_m_s: w,
            q_pa,
            normal_force_slope_newton_rad: 3.0e6,
            thrust_minus_axial_newton: 1.0e6,
        }
    }

    fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        a.cross(b).norm().atan2(a.dot(b))
    }

    /// With the planned air-relative velocity sensed and q·α under the limit, the planned body
    /// axis is flown; with another sensed V_r the planned α is kept about it, in the planned
    /// plane when V_r moves within it.
    #[test]
    fn planned_alpha_about_the_sensed_velocity() {
        let a = 0.1_f64;
        let w_p = Vector3::x();
        let b_p = Vector3::new(a.cos(), a.sin(), 0.0);
        let l = law(w_p, Some(1000.0));
        let same = l.body_axis(0.0, &b_p, Some(&air(w_p * 300.0, 5000.0)));
        assert!((same - b_p).norm() < 1e-15);
        // The wind turns V_r by −0.03 rad in the plane: 1_b turns with it.
        let d = -0.03_f64;
        let w = Vector3::new(d.cos(), d.sin(), 0.0);
        let b = l.body_axis(0.0, &b_p, Some(&air(w * 300.0, 5000.0)));
        assert!((angle(&w, &b) - a).abs() < 1e-14);
        assert!((b - Vector3::new((a + d).cos(), (a + d).sin(), 0.0)).norm() < 1e-14);
        // Out-of-plane V_r: α is kept, and 1_b stays on the planned side.
        let w3 = Vector3::new(1.0, 0.0, 0.05).normalize();
        let b3 = l.body_axis(0.0, &b_p, Some(&air(w3 * 300.0, 5000.0)));
        assert!((angle(&w3, &b3) - a).abs() < 1e-14);
        assert!(b3.y > 0.0);
    }

    /// The normal-force blend turns 1_b by the fraction w = N_α/(T − A + N_α) of the flow-angle
    /// error (3/4 here), which keeps the normal specific force to first order:
    /// (T − A) θ + N_α (δ + θ) = 0.
    #[test]
    fn normal_force_blend_turns_by_the_force_weight() {
        let a = 0.1_f64;
        let b_p = Vector3::new(a.cos(), a.sin(), 0.0);
        let l = AirRelativeAttitude { blend: AlphaBlend::NormalForce, ..law(Vector3::x(), None) };
        let d = -0.01_f64;
        let w = Vector3::new(d.cos(), d.sin(), 0.0);
        let sensed = air(w * 300.0, 5000.0);
        assert!((sensed.normal_force_weight() - 0.75).abs() < 1e-15);
        let b = l.body_axis(0.0, &b_p, Some(&sensed));
        let theta = b.y.atan2(b.x) - a;
        // nlerp of the two directions 0.01 rad apart: exact to O(δ³).
        assert!((theta - 0.75 * d).abs() < 1e-6, "theta {theta}");
        let none = AirData { normal_force_slope_newton_rad: 0.0, ..sensed };
        assert!((l.body_axis(0.0, &b_p, Some(&none)) - b_p).norm() < 1e-15);
    }

    /// The limiter holds |qα| at Q_α with the sensed q; no limit, no clipping.
    #[test]
    fn load_relief_clips_q_alpha() {
        let a = 0.1_f64;
        let b_p = Vector3::new(a.cos(), a.sin(), 0.0);
        let l = law(Vector3::x(), Some(1000.0));
        let q = 20_000.0;
        let b = l.body_axis(0.0, &b_p, Some(&air(Vector3::x() * 300.0, q)));
        assert!((q * angle(&Vector3::x(), &b) - 1000.0).abs() < 1e-9);
        let free = law(Vector3::x(), None).body_axis(0.0, &b_p, Some(&air(Vector3::x(), q)));
        assert!((free - b_p).norm() < 1e-15);
    }

    /// The planned blend flies 1_b,p whatever the sensed flow, and the limiter alone turns it
    /// towards the sensed V̂_r, to |qα| = Q_α exactly.
    #[test]
    fn planned_blend_keeps_the_planned_axis_within_the_limit() {
        let a = 0.1_f64;
        let b_p = Vector3::new(a.cos(), a.sin(), 0.0);
        let l =
            AirRelativeAttitude { blend: AlphaBlend::Planned, ..law(Vector3::x(), Some(1000.0)) };
        let d = -0.03_f64;
        let w = Vector3::new(d.cos(), d.sin(), 0.0);
        // q (α_p − δ) = 5000 · 0.13 = 650 < 1000: unchanged although the flow turned.
        let b = l.body_axis(0.0, &b_p, Some(&air(w * 300.0, 5000.0)));
        assert!((b - b_p).norm() < 1e-15);
        // q = 20 000: 2600 > 1000, so α is cut to 0.05 rad about the sensed V̂_r.
        let q = 20_000.0;
        let c = l.body_axis(0.0, &b_p, Some(&air(w * 300.0, q)));
        assert!((q * angle(&w, &c) - 1000.0).abs() < 1e-9);
        assert!((c - Vector3::new((d + 0.05).cos(), (d + 0.05).sin(), 0.0)).norm() < 1e-12);
    }

    /// Degenerate cases: no air data, zero planned α, bad limits.
    #[test]
    fn degenerate_cases() {
        let l = law(Vector3::x(), Some(1000.0));
        let b_p = Vector3::new(0.0, 1.0, 0.0);
        assert_eq!(l.body_axis(0.0, &b_p, None), b_p);
        let w = Vector3::new(1.0, 0.01, 0.0);
        let zero_alpha = l.body_axis(0.0, &Vector3::x(), Some(&air(w, 100.0)));
        assert!((zero_alpha - w.normalize()).norm() < 1e-15);
        assert!(law(Vector3::x(), Some(-1.0)).validate().is_err());
        assert!(law(Vector3::x(), Some(f64::NAN)).validate().is_err());
        assert!(law(Vector3::zeros(), None).validate().is_err());
        assert!(l.validate().is_ok());
    }
}
