//! Closed-loop steering in the exo guidance's terminal hold: a small correction of the held
//! thrust direction that nulls the radius and radial-speed errors the sensed thrust would leave
//! at the sensed cut-off.
//!
//! In the last [`super::ExoGuidanceOptions::terminal_hold_s`] of the final burn the guidance
//! stops re-solving (the final-burn problem degenerates as t_go → 0, module doc of
//! [`crate::guidance`], "Terminal phase") and flies the last solution's direction law; its
//! cut-off instant is re-predicted from the sensed thrust ([`super::sensed_cutoff_s`]). The law
//! was planned for the thrust the guidance models: a thrust the vehicle really has that differs
//! by ε turns into radius and radial-speed errors at cut-off that grow like ε·t_go² and ε·t_go
//! (the Ares I Monte Carlo: r_f correlates with the J-2X thrust draw at −0.999, docs/vv/ares1.md).
//!
//! Every hold cycle with at least [`MIN_CORRECTION_T_GO_S`] to go, the correction is solved
//! afresh from the sensed state:
//! - **prediction**: the held law (plus a correction) integrated from the navigation state to the
//!   sensed cut-off with the *sensed* thrust (exhaust speed v_e and mass flow ṁ from the last two
//!   navigation samples, [`SensedThrust`]) and inverse-square gravity, classical RK4 at
//!   [`PREDICTION_STEP_S`];
//! - **correction**: u' = (u + (c₀ + c₁ (t − t_now)) e) / |·|, e the unit vector ⊥ u towards the
//!   local vertical at t_now (a pitch correction linear in time, the linear-tangent form over a
//!   span of seconds);
//! - **targets**: the radius |r| and radial speed r̂·v of the planned cut-off state (the plan
//!   meets the insertion conditions; its speed is met by the sensed cut-off, its plane by the
//!   law itself);
//! - **solve**: one Newton step on (c₀, c₁) from zero with the 2 × 2 Jacobian by forward
//!   differences of the prediction (the map is linear to O(c²) over a hold of seconds).
//!
//! Below [`MIN_CORRECTION_T_GO_S`] (the Jacobian goes singular as t_go → 0) and where the
//! prediction fails or the correction exceeds [`MAX_C0_RAD`] / [`MAX_C1_RAD_S`], the last
//! correction is kept. With the thrust the guidance models the correction only absorbs the
//! linear-gravity model's error over the hold (centimetres). The report does not describe a
//! terminal phase of its closed loop; this one is the classical terminal correction of
//! explicit guidance (the radius and radial-speed steering terms of PEG-type laws), applied to
//! a held optimal law.

use ascent_link::command::DirectionLaw;
use nalgebra::{Matrix2, Vector2, Vector3};

use crate::flight::NavState;

/// Shortest time to go at which the correction is re-solved, s.
pub const MIN_CORRECTION_T_GO_S: f64 = 2.0;

/// Largest constant part |c₀| of a correction, rad (≈ 1.1°).
pub const MAX_C0_RAD: f64 = 0.02;

/// Largest rate |c₁| of a correction, rad/s.
pub const MAX_C1_RAD_S: f64 = 0.01;

/// Integration step of the prediction, s.
pub const PREDICTION_STEP_S: f64 = 0.1;

/// Perturbations of the forward-difference Jacobian: c₀ (rad), c₁ (rad/s).
const JACOBIAN_STEPS: (f64, f64) = (1e-4, 1e-5);

/// Sample spacing of the corrected direction law handed to the simulator, s.
pub const CORRECTED_LAW_STEP_S: f64 = 0.1;

/// The thrust the vehicle really has, sensed over the last navigation interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensedThrust {
    /// Effective exhaust speed v_e, m/s.
    pub exhaust_speed_m_s: f64,
    /// Mass flow ṁ, kg/s.
    pub mass_flow_kg_s: f64,
}

impl SensedThrust {
    /// From two navigation samples 0.1 to 5 s apart with the engine burning in between: the
    /// thrust Δv |v₁ − v₀ − g(r̄)Δt| (inverse-square gravity of `mu_m3_s2` at the mean position)
    /// over ln(m₀/m₁) (the rocket equation, exact for a constant thrust), and (m₀ − m₁)/Δt.
    /// `None` when the samples give no positive thrust Δv or mass flow.
    pub fn from_samples(prev: &NavState, now: &NavState, mu_m3_s2: f64) -> Option<Self> {
        let dt = now.t_s - prev.t_s;
        if !(0.1..=5.0).contains(&dt) {
            return None;
        }
        let mdot = (prev.mass_kg - now.mass_kg) / dt;
        let r_mid = 0.5 * (prev.r_eci_m + now.r_eci_m);
        let thrust_dv =
            (now.v_eci_m_s - prev.v_eci_m_s - gravity_m_s2(&r_mid, mu_m3_s2) * dt).norm();
        if !(mdot > 0.0 && thrust_dv > 0.0) {
            return None;
        }
        let ve = thrust_dv / (prev.mass_kg / now.mass_kg).ln();
        (ve.is_finite() && ve > 0.0).then_some(Self { exhaust_speed_m_s: ve, mass_flow_kg_s: mdot })
    }
}

/// Inverse-square gravity of `mu_m3_s2` at `r_m`, m/s².
pub(crate) fn gravity_m_s2(r_m: &Vector3<f64>, mu_m3_s2: f64) -> Vector3<f64> {
    -mu_m3_s2 * r_m / r_m.norm().powi(3)
}

/// A pitch correction of a direction law (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringCorrection {
    /// Reference instant t_now of the linear term, s since lift-off.
    pub t_ref_s: f64,
    /// Unit correction direction e (⊥ the law's direction at t_ref, towards the vertical), ECI.
    pub e_eci: Vector3<f64>,
    /// Constant part c₀, rad.
    pub c0_rad: f64,
    /// Rate c₁, rad/s.
    pub c1_rad_s: f64,
}

impl SteeringCorrection {
    /// The corrected unit direction at `t_s` of a law whose direction there is `u`.
    pub fn apply(&self, u: &Vector3<f64>, t_s: f64) -> Vector3<f64> {
        let d = u + (self.c0_rad + self.c1_rad_s * (t_s - self.t_ref_s)) * self.e_eci;
        let n = d.norm();
        if n > 0.0 && n.is_finite() { d / n } else { *u }
    }

    /// `law` with this correction, sampled every [`CORRECTED_LAW_STEP_S`] from `from_s` to
    /// `to_s` (held at the end values outside), or `None` where `law` degenerates.
    pub fn corrected_law(
        &self,
        law: &DirectionLaw,
        from_s: f64,
        to_s: f64,
    ) -> Option<DirectionLaw> {
        let n = (((to_s - from_s) / CORRECTED_LAW_STEP_S).ceil().max(1.0)) as usize;
        let mut times_s = Vec::with_capacity(n + 1);
        let mut directions_eci = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let t = if k == n { to_s } else { from_s + k as f64 * CORRECTED_LAW_STEP_S };
            if k > 0 && t <= times_s[k - 1] {
                break;
            }
            times_s.push(t);
            directions_eci.push(self.apply(&law.direction_at(t)?, t));
        }
        Some(DirectionLaw::Polyline { times_s, directions_eci })
    }
}

/// The radius (m) and radial speed (m/s) at `t_end_s` of the burn flown from `nav` along `law`
/// with `correction`, the sensed `thrust` and inverse-square gravity of `mu_m3_s2` (RK4 at
/// [`PREDICTION_STEP_S`]); `None` where the law degenerates or the mass runs out.
fn predict(
    nav: &NavState,
    law: &DirectionLaw,
    correction: &SteeringCorrection,
    thrust: &SensedThrust,
    t_end_s: f64,
    mu_m3_s2: f64,
) -> Option<(f64, f64)> {
    let force_n = thrust.exhaust_speed_m_s * thrust.mass_flow_kg_s;
    let accel = |t: f64, r: &Vector3<f64>| -> Option<Vector3<f64>> {
        let m = nav.mass_kg - thrust.mass_flow_kg_s * (t - nav.t_s);
        if m <= 0.0 {
            return None;
        }
        let u = correction.apply(&law.direction_at(t)?, t);
        Some(gravity_m_s2(r, mu_m3_s2) + u * (force_n / m))
    };
    let (mut t, mut r, mut v) = (nav.t_s, nav.r_eci_m, nav.v_eci_m_s);
    while t < t_end_s - 1e-12 {
        let h = PREDICTION_STEP_S.min(t_end_s - t);
        let k1v = accel(t, &r)?;
        let k1r = v;
        let k2v = accel(t + 0.5 * h, &(r + 0.5 * h * k1r))?;
        let k2r = v + 0.5 * h * k1v;
        let k3v = accel(t + 0.5 * h, &(r + 0.5 * h * k2r))?;
        let k3r = v + 0.5 * h * k2v;
        let k4v = accel(t + h, &(r + h * k3r))?;
        let k4r = v + h * k3v;
        r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        t += h;
    }
    let rn = r.norm();
    (rn.is_finite() && rn > 0.0).then(|| (rn, r.dot(&v) / rn))
}

/// The correction that brings the predicted radius and radial speed at `cutoff_s` to
/// `target_radius_m` and `target_radial_speed_m_s` (module doc), or `None` when it cannot be
/// formed (too little time to go, a degenerate law or Jacobian, a correction beyond the bounds).
pub fn solve_correction(
    nav: &NavState,
    law: &DirectionLaw,
    thrust: &SensedThrust,
    cutoff_s: f64,
    target_radius_m: f64,
    target_radial_speed_m_s: f64,
    mu_m3_s2: f64,
) -> Option<SteeringCorrection> {
    if cutoff_s - nav.t_s < MIN_CORRECTION_T_GO_S {
        return None;
    }
    let u0 = law.direction_at(nav.t_s)?;
    let up = nav.r_eci_m.normalize();
    let e = up - up.dot(&u0) * u0;
    let e_norm = e.norm();
    if e_norm.is_nan() || e_norm <= 1e-6 {
        return None;
    }
    let base =
        SteeringCorrection { t_ref_s: nav.t_s, e_eci: e / e_norm, c0_rad: 0.0, c1_rad_s: 0.0 };
    let at = |c: &SteeringCorrection| predict(nav, law, c, thrust, cutoff_s, mu_m3_s2);
    let (r0, rd0) = at(&base)?;
    let (h0, h1) = JACOBIAN_STEPS;
    let (ra, rda) = at(&SteeringCorrection { c0_rad: h0, ..base })?;
    let (rb, rdb) = at(&SteeringCorrection { c1_rad_s: h1, ..base })?;
    let jac = Matrix2::new((ra - r0) / h0, (rb - r0) / h1, (rda - rd0) / h0, (rdb - rd0) / h1);
    let miss = Vector2::new(target_radius_m - r0, target_radial_speed_m_s - rd0);
    let c = jac.lu().solve(&miss)?;
    let ok =
        c.iter().all(|x| x.is_finite()) && c[0].abs() <= MAX_C0_RAD && c[1].abs() <= MAX_C1_RAD_S;
    ok.then_some(SteeringCorrection { c0_rad: c[0], c1_rad_s: c[1], ..base })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::SimTime;

    const MU: f64 = 3.986004418e14;

    fn nav(t_s: f64, r: Vector3<f64>, v: Vector3<f64>, m: f64) -> NavState {
        NavState { t_s, time: SimTime::ZERO, r_eci_m: r, v_eci_m_s: v, mass_kg: m }
    }

    /// A burn 8 s before cut-off, the law slightly above the horizontal: the correction solved
    /// for targets 3 m higher and 0.5 m/s faster upward reaches both in the prediction, and the
    /// two sensed samples give back the exhaust speed and mass flow of a constant-thrust burn.
    #[test]
    fn the_correction_reaches_its_radius_and_radial_speed() {
        let r = Vector3::new(6.5e6, 0.0, 0.0);
        let v = Vector3::new(0.0, 7600.0, 0.0);
        let law = DirectionLaw::fixed(Vector3::new(0.05, 1.0, 0.0));
        let thrust = SensedThrust { exhaust_speed_m_s: 4400.0, mass_flow_kg_s: 270.0 };
        let n = nav(100.0, r, v, 40_000.0);
        let plain =
            SteeringCorrection { t_ref_s: 100.0, e_eci: Vector3::x(), c0_rad: 0.0, c1_rad_s: 0.0 };
        let (r_plain, rd_plain) = predict(&n, &law, &plain, &thrust, 108.0, MU).unwrap();
        let c = solve_correction(&n, &law, &thrust, 108.0, r_plain + 3.0, rd_plain + 0.5, MU)
            .expect("a correction");
        let (r_c, rd_c) = predict(&n, &law, &c, &thrust, 108.0, MU).unwrap();
        assert!((r_c - r_plain - 3.0).abs() < 1e-3, "radius {}", r_c - r_plain);
        assert!((rd_c - rd_plain - 0.5).abs() < 1e-4, "radial speed {}", rd_c - rd_plain);
        assert!(c.c0_rad.abs() < MAX_C0_RAD && c.c1_rad_s.abs() < MAX_C1_RAD_S, "{c:?}");
        // The corrected law is the correction applied to the law, sampled.
        let poly = c.corrected_law(&law, 100.0, 108.0).unwrap();
        let u = poly.direction_at(104.0).unwrap();
        let want = c.apply(&law.direction_at(104.0).unwrap(), 104.0);
        assert!((u - want).norm() < 1e-12);
        // Too little time to go: no correction.
        assert!(solve_correction(&n, &law, &thrust, 101.0, r_plain, rd_plain, MU).is_none());
    }

    #[test]
    fn sensed_thrust_of_a_constant_burn() {
        // One second of 1.2 MN at v_e 4400 m/s in free space (no gravity: μ = 0 at any r).
        let (ve, mdot, m0): (f64, f64, f64) = (4400.0, 1.2e6 / 4400.0, 40_000.0);
        let m1 = m0 - mdot;
        let dv = ve * (m0 / m1).ln();
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        let a = nav(10.0, r, Vector3::zeros(), m0);
        let b = nav(11.0, r, Vector3::new(0.0, dv, 0.0), m1);
        let s = SensedThrust::from_samples(&a, &b, 0.0).unwrap();
        assert!((s.exhaust_speed_m_s - ve).abs() < 1e-6 && (s.mass_flow_kg_s - mdot).abs() < 1e-9);
        assert!(SensedThrust::from_samples(&a, &a, 0.0).is_none(), "no interval");
    }
}
