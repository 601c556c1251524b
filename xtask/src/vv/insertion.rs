//! Insertion quantities of a final state: osculating elements, the true anomaly as the report
//! tabulates it, and the errors against a case's target where the mode targets them.

use super::cases::{MU_M3_S2, R0_M, Target};
use super::record::InsertionErrors;
use ascent_frames::OrbitalElements;
use nalgebra::Vector3;

/// Wraps an angle in degrees to (−180, 180].
pub fn wrap180(deg: f64) -> f64 {
    let w = deg.rem_euclid(360.0);
    if w > 180.0 { w - 360.0 } else { w }
}

/// True anomaly at insertion, deg in (−180, 180], or None where the report prints N/A (circular
/// targets, Mode 46) or the state has no orbit.
pub fn true_anomaly_deg(target: &Target, r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> Option<f64> {
    if matches!(target, Target::M46 { .. }) || target.eccentricity() == Some(0.0) {
        return None;
    }
    let el = OrbitalElements::from_state(r_m, v_m_s, MU_M3_S2).ok()?;
    Some(wrap180(el.true_anomaly_rad.to_degrees()))
}

/// Achieved − target for every quantity the target constrains (a, e, i, Ω; r, V, γ).
pub fn errors(target: &Target, r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> InsertionErrors {
    let mut out = InsertionErrors::default();
    let r = r_m.norm();
    let gamma_deg = (r_m.dot(v_m_s) / (r * v_m_s.norm())).asin().to_degrees();
    let el = OrbitalElements::from_state(r_m, v_m_s, MU_M3_S2).ok();
    let h = r_m.cross(v_m_s);
    let i_deg = (h.z / h.norm()).acos().to_degrees();
    out.d_i_deg = Some(i_deg - target.inclination_deg());
    if let (Some(a), Some(e), Some(el)) = (target.semi_major_axis_m(), target.eccentricity(), el) {
        out.d_a_m = Some(el.semi_major_axis_m - a);
        out.d_e = Some(el.eccentricity - e);
    }
    if let (Some(raan), Some(el)) = (target.raan_deg(), el) {
        out.d_raan_deg = Some(wrap180(el.raan_rad.to_degrees() - raan));
    }
    match *target {
        Target::M43 { .. } | Target::M51 { .. } => out.d_gamma_deg = Some(gamma_deg),
        Target::M46 { h_m, v_m_s: v_star, gamma_deg: g_star, .. } => {
            out.d_r_m = Some(r - (R0_M + h_m));
            out.d_v_m_s = Some(v_m_s.norm() - v_star);
            out.d_gamma_deg = Some(gamma_deg - g_star);
        }
        _ => {}
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perigee_of_the_target_orbit_has_zero_errors_and_zero_anomaly() {
        // Case 9 target: perigee 300 km, e 0.1, i 51.6°; a state at perigee of that orbit with
        // node at Ω = 30°.
        let t = Target::M43 { hp_m: 300e3, e: 0.1, i_deg: 51.6 };
        let rp = R0_M + 300e3;
        let a = rp / 0.9;
        let vp = (MU_M3_S2 * (2.0 / rp - 1.0 / a)).sqrt();
        let el = OrbitalElements {
            semi_major_axis_m: a,
            eccentricity: 0.1,
            inclination_rad: 51.6_f64.to_radians(),
            raan_rad: 30_f64.to_radians(),
            arg_periapsis_rad: 0.4,
            true_anomaly_rad: 0.0,
        };
        let s = el.to_state(MU_M3_S2).unwrap();
        assert!((s.v_m_s.norm() - vp).abs() < 1e-6);
        let e = errors(&t, &s.r_m, &s.v_m_s);
        assert!(e.d_a_m.unwrap().abs() < 1e-4);
        assert!(e.d_e.unwrap().abs() < 1e-12);
        assert!(e.d_i_deg.unwrap().abs() < 1e-10);
        assert!(e.d_gamma_deg.unwrap().abs() < 1e-10);
        assert!(e.d_raan_deg.is_none() && e.d_r_m.is_none());
        assert!(true_anomaly_deg(&t, &s.r_m, &s.v_m_s).unwrap().abs() < 1e-8);
        let t51 = Target::M51 { hp_m: 300e3, e: 0.1, i_deg: 51.6, raan_deg: 35.0 };
        assert!((errors(&t51, &s.r_m, &s.v_m_s).d_raan_deg.unwrap() + 5.0).abs() < 1e-9);
    }

    #[test]
    fn wrap180_maps_into_the_half_open_interval() {
        assert_eq!(wrap180(190.0), -170.0);
        assert_eq!(wrap180(-190.0), 170.0);
        assert_eq!(wrap180(180.0), 180.0);
        assert_eq!(wrap180(-5.0), -5.0);
    }
}
