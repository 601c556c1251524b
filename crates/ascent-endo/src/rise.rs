//! The vertical rise from the pad that precedes guidance (§6.2: "the initial conditions
//! correspond to those after 5 seconds of vertical ascent (to clear the tower)"), flown with
//! the model's own dynamics (§4.4 eq. 10: inverse-square gravity, thrust with back pressure,
//! axial and normal aerodynamic forces with ε, the prescribed throttle and mass of the model's
//! phase schedule, the model's wind).
//!
//! # Model of the rise
//! - The vehicle starts at rest on the rotating Earth: r(t₀) = the pad position, V(t₀) = ω_E × r.
//! - The body axis stays along the **local geocentric vertical** 1_b = r/|r| (the plumbline X
//!   axis at lift-off); the Earth-relative velocity then stays almost along 1_b (α of order
//!   ω_E t), so the aerodynamic force is essentially drag.
//! - Classical fourth-order Runge–Kutta with a fixed step (1 ms in [`crate::example`]; the
//!   state after 5 s changes by < 1 mm between 1 ms and 0.5 ms steps, see the test).
//! - A vehicle whose thrust at lift-off does not exceed its weight is rejected (it would sit on
//!   the pad, which this rise does not model).

use crate::continuation::InitialState;
use crate::costate::hamiltonian;
use crate::dual::V3;
use crate::dynamics::EndoModel;
use crate::error::EndoError;
use nalgebra::Vector3;

/// Flies the vertical rise from `pad_position_m` (plumbline frame, m from the Earth's centre)
/// at mission time `t0_s` for `duration_s` with RK4 steps of about `step_s`; returns the state
/// at `t0_s + duration_s` (module doc).
///
/// ```text
/// duration_s: finite, >= 0; step_s: finite, > 0
/// ```
pub fn vertical_rise(
    model: &EndoModel,
    pad_position_m: Vector3<f64>,
    t0_s: f64,
    duration_s: f64,
    step_s: f64,
) -> Result<InitialState, EndoError> {
    if !(duration_s.is_finite() && duration_s >= 0.0) {
        return Err(EndoError::InvalidParameter {
            name: "vertical-rise duration (s)",
            value: duration_s,
            allowed: "finite, >= 0",
        });
    }
    if !(step_s.is_finite() && step_s > 0.0) {
        return Err(EndoError::InvalidParameter {
            name: "vertical-rise step (s)",
            value: step_s,
            allowed: "finite, > 0",
        });
    }
    let sc = *model.scales();
    let r0 = pad_position_m / sc.length_m();
    let v0 = model.omega_nd().cross(&r0);
    let mut x = [r0[0], r0[1], r0[2], v0[0], v0[1], v0[2]];
    let f = |t_nd: f64, x: &[f64; 6]| -> [f64; 6] {
        let r = Vector3::new(x[0], x[1], x[2]);
        let up = V3::constant(&r.normalize());
        let (_, acc) = hamiltonian(model, t_nd, x, &[0.0; 6], &up, 0.0, false);
        [x[3], x[4], x[5], acc.0[0], acc.0[1], acc.0[2]]
    };
    let t0 = sc.nd_time(t0_s);
    // Lift-off check: the radial acceleration at rest must be positive.
    let a0 = f(t0, &x);
    let up0 = r0.normalize();
    let radial = Vector3::new(a0[3], a0[4], a0[5]).dot(&up0)
        + model.omega_nd().cross(&model.omega_nd().cross(&r0)).dot(&up0).abs();
    if duration_s > 0.0 && radial <= 0.0 {
        return Err(EndoError::InvalidParameter {
            name: "thrust-to-weight ratio at lift-off (radial acceleration, g0)",
            value: radial,
            allowed: "> 0 (thrust above weight)",
        });
    }
    let n = (duration_s / step_s).ceil().max(1.0) as usize;
    let h = sc.nd_time(duration_s) / n as f64;
    let add = |a: &[f64; 6], k: &[f64; 6], s: f64| -> [f64; 6] {
        std::array::from_fn(|i| a[i] + s * k[i])
    };
    for i in 0..n {
        let t = t0 + h * i as f64;
        let k1 = f(t, &x);
        let k2 = f(t + 0.5 * h, &add(&x, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &add(&x, &k2, 0.5 * h));
        let k4 = f(t + h, &add(&x, &k3, h));
        for j in 0..6 {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    Ok(InitialState {
        time_s: t0_s + duration_s,
        position_m: Vector3::new(x[0], x[1], x[2]) * sc.length_m(),
        velocity_m_s: Vector3::new(x[3], x[4], x[5]) * sc.speed_m_s(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::{X33Mission, lc39b, x33_surrogate};

    /// Step convergence of the rise (< 1 mm, < 1 mm/s between 1 ms and 0.5 ms), a climb that
    /// agrees with a hand estimate, and typed errors for bad inputs.
    #[test]
    fn rise_converges_in_the_step_and_climbs() {
        /// Position / velocity agreement between the two step sizes, m and m/s.
        const STEP_TOL: f64 = 1e-3;
        let model = x33_surrogate(X33Mission::I51_6).unwrap();
        let pad = Vector3::new(lc39b().unwrap().radius_m(), 0.0, 0.0);
        let a = vertical_rise(&model, pad, 0.0, 5.0, 1e-3).unwrap();
        let b = vertical_rise(&model, pad, 0.0, 5.0, 5e-4).unwrap();
        assert!((a.position_m - b.position_m).norm() < STEP_TOL);
        assert!((a.velocity_m_s - b.velocity_m_s).norm() < STEP_TOL);
        let h = a.position_m.norm() - pad.norm();
        // Hand estimate: T/m − g ≈ (2.303e6 − 101325·5.428)/139926 − 9.79 ≈ 2.74 m/s²,
        // ½·a·t² ≈ 34 m (mass loss raises it, drag lowers it slightly).
        assert!(h > 30.0 && h < 45.0, "rise height {h} m");
        assert!(vertical_rise(&model, pad, 0.0, -1.0, 1e-3).is_err());
        assert!(vertical_rise(&model, pad, 0.0, 5.0, 0.0).is_err());
    }
}
