//! The insertion state of a plan or flight ([`Insertion`]: osculating elements, r, V, γ) and
//! its errors against the mission's target ([`InsertionErrors`], the Δ rows of report
//! Table 3: only what the target constrains).

use ascent_frames::{Earth, OrbitalElements, flight_path_angle_rad};
use nalgebra::Vector3;

use crate::config::TargetSpec;
use crate::output::{InsertionError, InsertionSummary};

/// State and osculating orbit at insertion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Insertion {
    /// ECI position, m.
    pub r_eci_m: Vector3<f64>,
    /// ECI inertial velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Osculating elements (`None` for a degenerate state).
    pub elements: Option<OrbitalElements>,
    /// Radius |r|, m.
    pub radius_m: f64,
    /// Inertial speed |V|, m/s.
    pub speed_m_s: f64,
    /// Inertial flight-path angle γ, rad.
    pub flight_path_angle_rad: f64,
    /// R₀ of the printed altitude |r| − R₀ (the mission Earth's equatorial radius), m.
    pub reference_radius_m: f64,
}

impl Insertion {
    /// From an ECI state about `earth` (the mission Earth: its μ for the elements, R₀ for the
    /// altitude).
    pub fn from_state(r_eci_m: Vector3<f64>, v_eci_m_s: Vector3<f64>, earth: &Earth) -> Self {
        Self {
            r_eci_m,
            v_eci_m_s,
            elements: OrbitalElements::from_state(&r_eci_m, &v_eci_m_s, earth.mu_m3_s2).ok(),
            reference_radius_m: earth.equatorial_radius_m,
            radius_m: r_eci_m.norm(),
            speed_m_s: v_eci_m_s.norm(),
            flight_path_angle_rad: flight_path_angle_rad(&r_eci_m, &v_eci_m_s),
        }
    }

    /// The output module's JSON form (degrees); NaN elements for a degenerate state.
    pub fn summary(&self) -> InsertionSummary {
        let nan = f64::NAN;
        let e = self.elements;
        InsertionSummary::from_radians(
            e.map_or(nan, |e| e.semi_major_axis_m),
            e.map_or(nan, |e| e.eccentricity),
            e.map_or(nan, |e| e.inclination_rad),
            e.map_or(nan, |e| e.raan_rad),
            e.map_or(nan, |e| e.arg_periapsis_rad),
            e.map_or(nan, |e| e.true_anomaly_rad),
            self.radius_m,
            self.speed_m_s,
            self.flight_path_angle_rad,
        )
    }
}

/// Achieved minus targeted insertion quantities; `None` where the target leaves it free.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct InsertionErrors {
    /// Δa, m.
    pub da_m: Option<f64>,
    /// Δe.
    pub de: Option<f64>,
    /// Δi, rad.
    pub di_rad: Option<f64>,
    /// ΔΩ, rad, wrapped into (−π, π].
    pub draan_rad: Option<f64>,
    /// Δω, rad, wrapped.
    pub dargp_rad: Option<f64>,
    /// Δr, m.
    pub dr_m: Option<f64>,
    /// ΔV, m/s.
    pub dv_m_s: Option<f64>,
    /// Δγ, rad.
    pub dfpa_rad: Option<f64>,
}

impl InsertionErrors {
    /// The output module's JSON form (degrees).
    pub fn summary(&self) -> InsertionError {
        InsertionError {
            dr_m: self.dr_m,
            dv_m_s: self.dv_m_s,
            da_m: self.da_m,
            de: self.de,
            di_deg: self.di_rad.map(f64::to_degrees),
            draan_deg: self.draan_rad.map(f64::to_degrees),
            dargp_deg: self.dargp_rad.map(f64::to_degrees),
            dfpa_deg: self.dfpa_rad.map(f64::to_degrees),
        }
    }
}

/// a − b wrapped into (−π, π].
fn wrap(d: f64) -> f64 {
    let w = d.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI { w - std::f64::consts::TAU } else { w }
}

/// Errors of `ins` against `target` (what the target constrains: the mode's elements and, for
/// the modes that fix the insertion point, r, V and γ; [`TargetSpec::summary`]).
pub fn insertion_errors(target: &TargetSpec, ins: &Insertion, earth: &Earth) -> InsertionErrors {
    let s = target.summary(earth);
    let el = ins.elements;
    let mut out = InsertionErrors {
        da_m: s.semi_major_axis_m.and_then(|a| el.map(|e| e.semi_major_axis_m - a)),
        de: s.eccentricity.and_then(|x| el.map(|e| e.eccentricity - x)),
        di_rad: s.inclination_rad.and_then(|x| el.map(|e| e.inclination_rad - x)),
        draan_rad: s.raan_rad.and_then(|x| el.map(|e| wrap(e.raan_rad - x))),
        dargp_rad: None,
        dr_m: s.insertion_radius_m.map(|r| ins.radius_m - r),
        dv_m_s: s.insertion_speed_m_s.map(|v| ins.speed_m_s - v),
        dfpa_rad: s.insertion_flight_path_angle_rad.map(|g| ins.flight_path_angle_rad - g),
    };
    if let TargetSpec::Elements(t) = target {
        out.dargp_rad = t.arg_perigee_rad.and_then(|w| el.map(|e| wrap(e.arg_periapsis_rad - w)));
        out.dr_m = t.radius_m.map(|r| ins.radius_m - r);
        out.dv_m_s = t.speed_m_s.map(|v| ins.speed_m_s - v);
        out.dfpa_rad = t.flight_path_angle_rad.map(|g| ins.flight_path_angle_rad - g);
        out.da_m = t.semi_major_axis_m.and_then(|a| el.map(|e| e.semi_major_axis_m - a));
        out.de = t.eccentricity.and_then(|x| el.map(|e| e.eccentricity - x));
        out.raan_from(t.raan_rad, el);
    }
    out
}

impl InsertionErrors {
    fn raan_from(&mut self, raan: Option<f64>, el: Option<OrbitalElements>) {
        self.draan_rad = raan.and_then(|x| el.map(|e| wrap(e.raan_rad - x)));
    }
}
