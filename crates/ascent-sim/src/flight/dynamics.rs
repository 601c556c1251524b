//! Point-mass equations of motion in ECI (report §4.2, dimensional form of §4.4 eqs. (10)–(14)):
//! gravity, thrust along the flown body axis 1_b with the back-pressure loss, axial and normal
//! aerodynamic forces in the zero-sideslip frame of §4.3, winds through V_r; and the classical
//! fixed-step RK4 step over one segment of constant discrete state.
//!
//! ```text
//! ṙ = V
//! V̇ = g(r) + [ (T − A) 1_b + N 1_n ] / m(t)
//! T  = Σ η T_vac − p_a A_e   (≥ 0 per engine, §4.4 eq. (13))
//! A  = q S C_A(M, α),  N = q S C_N(M, α),  q = ½ ρ |V_r|²,  M = |V_r| / V_s   (eqs. (11)–(12))
//! V_r = V − ω_E × r − V_w   (eq. (14))
//! ```
//! m(t) is the exact mass of the step (see `stage_run`). 1_n is the body normal of the
//! zero-sideslip frame (the plane of symmetry contains 1_b and V_r, §4.3 eqs. (5)–(9)); the
//! coefficients are evaluated at the total angle of attack |α| and the normal force points away
//! from the cross-flow, whatever the sign convention of α.

use super::guidance::ActuatorModel;
use super::options::{AltitudeModel, Environment};
use super::stage_run::Burners;
use ascent_frames::{Earth, ZeroSideslipFrame, heads_up_y_axis};
use ascent_link::air_relative::{AirData, AirRelativeAttitude};
use ascent_link::command::DirectionLaw;
use ascent_models::aero::AeroData;
use ascent_models::gravity::Gravity;
use nalgebra::Vector3;

/// Everything constant over one integration step.
pub(crate) struct Segment<'a> {
    pub(crate) env: &'a Environment,
    pub(crate) burners: &'a Burners<'a>,
    /// Aero data of the stack flying (`None`: no aerodynamic force).
    pub(crate) aero: Option<&'a AeroData>,
    pub(crate) direction: &'a DirectionLaw,
    /// The command's air-relative attitude law, if any (flown about the sensed V_r and q).
    pub(crate) air: Option<&'a AirRelativeAttitude>,
    pub(crate) actuator: &'a dyn ActuatorModel,
    /// Direction flown where the law degenerates.
    pub(crate) fallback_u: Vector3<f64>,
    /// Mass at the step start, kg.
    pub(crate) mass_start_kg: f64,
    pub(crate) min_airspeed_m_s: f64,
}

/// The forces and flight quantities at one instant.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PointEval {
    pub(crate) accel_m_s2: Vector3<f64>,
    pub(crate) mass_kg: f64,
    pub(crate) thrust_newton: f64,
    /// Flown body axis 1_b (ECI, unit).
    pub(crate) u_b: Vector3<f64>,
    /// Body lateral axis 1_y of the zero-sideslip frame (heads-up reference for the sign of α).
    pub(crate) y_b: Vector3<f64>,
    pub(crate) alt_m: f64,
    pub(crate) v_rel_m_s: Vector3<f64>,
    pub(crate) q_pa: f64,
    /// Signed α (sign from the heads-up reference axis, `ascent_frames::body`), rad.
    pub(crate) alpha_rad: f64,
    pub(crate) mach: f64,
    pub(crate) axial_newton: f64,
    pub(crate) normal_newton: f64,
}

/// Altitude for the atmosphere and winds at ECI `r` and `t_s` since lift-off, per the
/// environment's altitude model and Earth.
pub(crate) fn altitude_m(env: &Environment, r_eci_m: &Vector3<f64>, t_s: f64) -> f64 {
    match env.altitude {
        AltitudeModel::Spherical { radius_m } => r_eci_m.norm() - radius_m,
        AltitudeModel::Geodetic => geodetic_altitude_m(&env.earth, r_eci_m, t_s),
    }
}

/// Height above `earth`'s ellipsoid of ECI `r` at `t_s` since lift-off (the spherical height
/// on the impossible error path of the geodesy).
pub(crate) fn geodetic_altitude_m(earth: &Earth, r_eci_m: &Vector3<f64>, t_s: f64) -> f64 {
    earth
        .geodetic_altitude_m(&earth.eci_to_ecef(r_eci_m, t_s))
        .unwrap_or_else(|_| r_eci_m.norm() - earth.equatorial_radius_m)
}

/// A deterministic lateral axis ⊥ `u` when the heads-up axis is undefined (vertical flight).
fn fallback_lateral(u: &Vector3<f64>) -> Vector3<f64> {
    let e = if u.x.abs() <= u.y.abs() && u.x.abs() <= u.z.abs() {
        Vector3::x()
    } else if u.y.abs() <= u.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    u.cross(&e).normalize()
}

impl Segment<'_> {
    /// The commanded unit direction at `t_s` with the sensed air data (`None`: no air data;
    /// only used by an [`AirRelativeAttitude`]).
    fn commanded_axis(&self, t_s: f64, sensed: Option<&AirData>) -> Option<Vector3<f64>> {
        let u = self.direction.direction_at(t_s)?;
        Some(match self.air {
            Some(law) => law.body_axis(t_s, &u, sensed),
            None => u,
        })
    }

    /// The flown unit body axis at `t_s` (through the actuator).
    fn body_axis(&self, t_s: f64, sensed: Option<&AirData>) -> Vector3<f64> {
        let u_cmd = self.commanded_axis(t_s, sensed).unwrap_or(self.fallback_u);
        let b = self.actuator.body_axis(t_s, &u_cmd);
        let n = b.norm();
        if n > 0.0 && n.is_finite() { b / n } else { u_cmd }
    }

    /// The air-relative velocity V_r = V − ω_E × r − V_w (§4.4 eq. (14); the wind only with an
    /// atmosphere) at (r, V), ECI.
    fn v_rel(&self, r: &Vector3<f64>, v: &Vector3<f64>, alt_m: f64) -> Vector3<f64> {
        let env = self.env;
        let mut v_rel = env.earth.relative_velocity_eci_m_s(r, v);
        if let (Some(w), true) = (&env.wind, env.atmosphere.is_some())
            && let Ok(iw) = w.inertial(r, alt_m, &Vector3::z())
        {
            v_rel -= iw.v_w_m_s;
        }
        v_rel
    }

    /// The air data of an [`AirRelativeAttitude`] at `t_s` (`None` without one, without air or
    /// below the minimum air speed): V_r, q and the normal-force slope and T − A at the angle
    /// of attack the planned body axis would have.
    fn air_data(
        &self,
        t_s: f64,
        v_rel: &Vector3<f64>,
        sample: Option<&ascent_models::atmosphere::AtmosphereSample>,
        thrust_newton: f64,
    ) -> Option<AirData> {
        let (_, s) = (self.air?, sample?);
        let speed = v_rel.norm();
        if speed < self.min_airspeed_m_s {
            return None;
        }
        let q_pa = 0.5 * s.density_kg_m3 * speed * speed;
        let (mut slope, mut axial) = (0.0, 0.0);
        if let (Some(aero), Some(u)) = (self.aero, self.direction.direction_at(t_s)) {
            let alpha = u.cross(v_rel).norm().atan2(u.dot(v_rel));
            let mach = speed / s.speed_of_sound_m_s;
            let c = match &self.env.aero_dispersion {
                Some(d) => aero.coefficients_dispersed(mach, alpha, d),
                None => aero.coefficients(mach, alpha),
            };
            let qs = q_pa * aero.reference_area_m2();
            slope = qs * c.dc_n_dalpha;
            axial = qs * c.c_a;
        }
        Some(AirData {
            v_rel_m_s: *v_rel,
            q_pa,
            normal_force_slope_newton_rad: slope,
            thrust_minus_axial_newton: thrust_newton - axial,
        })
    }

    /// The commanded unit direction at `t_s` and (r, V) (with the air data an air-relative law
    /// needs), `None` where the law degenerates.
    pub(crate) fn commanded_axis_at(
        &self,
        t_s: f64,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
    ) -> Option<Vector3<f64>> {
        let env = self.env;
        let air = match (self.air, &env.atmosphere) {
            (Some(_), Some(atm)) => {
                let alt_m = altitude_m(env, r, t_s);
                let s = atm.sample(alt_m);
                let thrust = if self.burners.is_empty() {
                    0.0
                } else {
                    self.burners.thrust_newton(t_s, s.pressure_pa.max(0.0))
                };
                self.air_data(t_s, &self.v_rel(r, v, alt_m), Some(&s), thrust)
            }
            _ => None,
        };
        self.commanded_axis(t_s, air.as_ref())
    }

    /// Forces and flight quantities at `t_s` (s since lift-off) and (r, V). With `full`, the
    /// zero-sideslip frame and α are computed even in vacuum (for recording).
    pub(crate) fn evaluate(
        &self,
        t_s: f64,
        r: &Vector3<f64>,
        v: &Vector3<f64>,
        full: bool,
    ) -> PointEval {
        let env = self.env;
        let mass_kg = self.mass_start_kg - self.burners.total_burned_kg(t_s);
        let mut accel = env.gravity.acceleration_m_s2(r);
        let aero_on = env.atmosphere.is_some() && self.aero.is_some();
        let need_alt = env.atmosphere.is_some() || full;
        let alt_m = if need_alt { altitude_m(env, r, t_s) } else { f64::NAN };
        let sample = env.atmosphere.as_ref().map(|a| a.sample(alt_m));
        let p_a = sample.map_or(0.0, |s| s.pressure_pa.max(0.0));
        let thrust_newton =
            if self.burners.is_empty() { 0.0 } else { self.burners.thrust_newton(t_s, p_a) };
        let need_air = aero_on || full || self.air.is_some();
        let v_rel = if need_air { self.v_rel(r, v, alt_m) } else { Vector3::zeros() };
        let speed = v_rel.norm();
        let air = self.air_data(t_s, &v_rel, sample.as_ref(), thrust_newton);
        let u_b = self.body_axis(t_s, air.as_ref());

        let mut out = PointEval {
            accel_m_s2: accel,
            mass_kg,
            thrust_newton,
            u_b,
            y_b: Vector3::zeros(),
            alt_m,
            v_rel_m_s: Vector3::zeros(),
            q_pa: 0.0,
            alpha_rad: 0.0,
            mach: 0.0,
            axial_newton: 0.0,
            normal_newton: 0.0,
        };
        let mut force = u_b * thrust_newton;
        if aero_on || full {
            let v_frame = if speed >= self.min_airspeed_m_s { v_rel } else { Vector3::zeros() };
            let y_ref = heads_up_y_axis(&u_b, r).unwrap_or_else(|_| fallback_lateral(&u_b));
            let frame = ZeroSideslipFrame::new(&u_b, &v_frame, &y_ref).ok();
            out.v_rel_m_s = v_rel;
            if let Some(f) = frame {
                out.alpha_rad = f.alpha_rad;
                out.y_b = f.axes.y_b;
            } else {
                out.y_b = y_ref;
            }
            if let (true, Some(s), Some(aero), Some(f)) = (aero_on, sample, self.aero, frame)
                && speed >= self.min_airspeed_m_s
            {
                let q = 0.5 * s.density_kg_m3 * speed * speed;
                let mach = speed / s.speed_of_sound_m_s;
                let alpha_t = f.alpha_rad.abs();
                let c = match &env.aero_dispersion {
                    Some(d) => aero.coefficients_dispersed(mach, alpha_t, d),
                    None => aero.coefficients(mach, alpha_t),
                };
                let forces = aero.forces_newton(q, &c);
                // N along the true body normal: C_N(|α|) · sgn(α) · 1_n(frame), see module doc.
                let n_dir = f.n_b() * f.alpha_rad.signum();
                force += -u_b * forces.axial_newton + n_dir * forces.normal_newton;
                out.q_pa = q;
                out.mach = mach;
                out.axial_newton = forces.axial_newton;
                out.normal_newton = forces.normal_newton;
            }
        }
        accel += force / mass_kg;
        out.accel_m_s2 = accel;
        out
    }
}

/// Position and velocity (the ODE state; mass is exact outside it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kinematics {
    pub(crate) r: Vector3<f64>,
    pub(crate) v: Vector3<f64>,
}

/// One classical RK4 step of length `h_s` from `t_s`; returns the new state and the number of
/// derivative evaluations (4).
pub(crate) fn rk4_step(seg: &Segment<'_>, t_s: f64, x: &Kinematics, h_s: f64) -> Kinematics {
    let f = |t: f64, k: &Kinematics| (k.v, seg.evaluate(t, &k.r, &k.v, false).accel_m_s2);
    let half = 0.5 * h_s;
    let (dr1, dv1) = f(t_s, x);
    let x2 = Kinematics { r: x.r + dr1 * half, v: x.v + dv1 * half };
    let (dr2, dv2) = f(t_s + half, &x2);
    let x3 = Kinematics { r: x.r + dr2 * half, v: x.v + dv2 * half };
    let (dr3, dv3) = f(t_s + half, &x3);
    let x4 = Kinematics { r: x.r + dr3 * h_s, v: x.v + dv3 * h_s };
    let (dr4, dv4) = f(t_s + h_s, &x4);
    let w = h_s / 6.0;
    Kinematics {
        r: x.r + (dr1 + (dr2 + dr3) * 2.0 + dr4) * w,
        v: x.v + (dv1 + (dv2 + dv3) * 2.0 + dv4) * w,
    }
}
