//! Solid-motor thrust curve: vacuum thrust and mass flow tabulated against time since ignition,
//! with nozzle exit area for the back-pressure loss, exact integrals (impulse, propellant) and
//! the scaling transformations used to build the Ares I first stage from the RSRM trace.

use super::table::{CurveInterpolation, HermiteTable};
use super::{PropulsionDispersion, check};
use crate::ModelError;

/// Where the mass flow of a [`ThrustCurve`] comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum CurveMassFlow {
    /// ṁ(t_k), kg/s, tabulated on the same time axis as the thrust.
    /// ```text
    /// same length as times_s; finite, >= 0
    /// ```
    Tabulated(Vec<f64>),
    /// ṁ(t_k) = T_vac(t_k) / (g₀ I_sp) with a constant vacuum I_sp (note §2.4).
    ConstantIsp {
        /// Vacuum specific impulse, s.
        /// ```text
        /// finite, > 0
        /// ```
        vacuum_isp_s: f64,
    },
}

/// The inputs of a [`ThrustCurve`], as plain data; [`ThrustCurve::new`] validates them.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustCurveParams {
    /// Time since ignition of each tabulated point, s.
    /// ```text
    /// >= 2 entries; first = 0; strictly increasing; finite
    /// ```
    pub times_s: Vec<f64>,
    /// Vacuum thrust at each point, N.
    /// ```text
    /// same length as times_s; finite, >= 0; not all zero
    /// ```
    pub vacuum_thrust_newton: Vec<f64>,
    /// Mass flow, tabulated or from a constant I_sp.
    pub mass_flow: CurveMassFlow,
    /// Effective nozzle exit area A_e, m²: T = max(0, T_vac(t) − p_a A_e) (note §4.3).
    /// ```text
    /// finite, >= 0
    /// ```
    pub nozzle_exit_area_m2: f64,
    /// g₀ used to turn I_sp into mass flow (and mass flow back into a reported I_sp), m/s².
    /// ```text
    /// finite, > 0
    /// ```
    pub g0_m_s2: f64,
    /// Interpolation between the points (the same for thrust and mass flow).
    pub interpolation: CurveInterpolation,
}

/// A validated solid-motor thrust curve. Thrust and mass flow are zero before ignition and
/// after the last point (burn time = last tabulated time). Not throttleable.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustCurve {
    times_s: Vec<f64>,
    thrust: HermiteTable,
    mass_flow: HermiteTable,
    nozzle_exit_area_m2: f64,
    g0_m_s2: f64,
    interpolation: CurveInterpolation,
}

impl ThrustCurve {
    /// Validates `params` (see the ranges on [`ThrustCurveParams`]).
    ///
    /// # Errors
    /// [`ModelError::TooFewPoints`], [`ModelError::ShapeMismatch`],
    /// [`ModelError::NonMonotoneAxis`] (time axis), [`ModelError::NotFinite`],
    /// [`ModelError::OutOfRange`] (first time ≠ 0, negative thrust or mass flow, area, g₀,
    /// I_sp), [`ModelError::Inconsistent`] (zero total impulse or propellant).
    pub fn new(params: ThrustCurveParams) -> Result<Self, ModelError> {
        let ThrustCurveParams {
            times_s,
            vacuum_thrust_newton,
            mass_flow,
            nozzle_exit_area_m2,
            g0_m_s2,
            interpolation,
        } = params;
        let n = times_s.len();
        if n < 2 {
            return Err(ModelError::TooFewPoints {
                quantity: "thrust-curve time axis",
                min: 2,
                got: n,
            });
        }
        if vacuum_thrust_newton.len() != n {
            return Err(ModelError::ShapeMismatch {
                quantity: "thrust-curve vacuum thrust table",
                expected: n,
                got: vacuum_thrust_newton.len(),
            });
        }
        for &t in &times_s {
            check::finite("thrust-curve time since ignition (s)", t)?;
        }
        if times_s[0] != 0.0 {
            return Err(ModelError::OutOfRange {
                quantity: "thrust-curve first time since ignition (s)",
                value: times_s[0],
                allowed: "= 0",
            });
        }
        for k in 1..n {
            if times_s[k] <= times_s[k - 1] {
                return Err(ModelError::NonMonotoneAxis {
                    quantity: "thrust-curve time since ignition (s)",
                    index: k,
                    previous: times_s[k - 1],
                    value: times_s[k],
                });
            }
        }
        for &f in &vacuum_thrust_newton {
            check::non_negative("thrust-curve vacuum thrust (N)", f)?;
        }
        check::non_negative("thrust-curve nozzle exit area (m^2)", nozzle_exit_area_m2)?;
        check::positive("thrust-curve g0 (m/s^2)", g0_m_s2)?;
        let mdot = match mass_flow {
            CurveMassFlow::Tabulated(m) => {
                if m.len() != n {
                    return Err(ModelError::ShapeMismatch {
                        quantity: "thrust-curve mass-flow table",
                        expected: n,
                        got: m.len(),
                    });
                }
                for &v in &m {
                    check::non_negative("thrust-curve mass flow (kg/s)", v)?;
                }
                m
            }
            CurveMassFlow::ConstantIsp { vacuum_isp_s } => {
                check::positive("thrust-curve vacuum specific impulse (s)", vacuum_isp_s)?;
                vacuum_thrust_newton.iter().map(|&f| f / (g0_m_s2 * vacuum_isp_s)).collect()
            }
        };
        let thrust = HermiteTable::new(&times_s, vacuum_thrust_newton, interpolation);
        let mass_flow = HermiteTable::new(&times_s, mdot, interpolation);
        if thrust.total() <= 0.0 || mass_flow.total() <= 0.0 {
            return Err(ModelError::Inconsistent {
                quantity: "thrust curve",
                reason: format!(
                    "total impulse {} N·s and total propellant {} kg must both be positive",
                    thrust.total(),
                    mass_flow.total()
                ),
            });
        }
        Ok(Self { times_s, thrust, mass_flow, nozzle_exit_area_m2, g0_m_s2, interpolation })
    }

    /// Tabulated times since ignition, s.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// Tabulated vacuum thrust, N.
    pub fn vacuum_thrust_table_newton(&self) -> &[f64] {
        self.thrust.values()
    }

    /// Tabulated mass flow, kg/s (derived from I_sp if the curve was built that way).
    pub fn mass_flow_table_kg_s(&self) -> &[f64] {
        self.mass_flow.values()
    }

    /// Effective nozzle exit area A_e, m².
    pub fn nozzle_exit_area_m2(&self) -> f64 {
        self.nozzle_exit_area_m2
    }

    /// g₀ of the I_sp ↔ mass-flow conversion, m/s².
    pub fn g0_m_s2(&self) -> f64 {
        self.g0_m_s2
    }

    /// Interpolation between the tabulated points.
    pub fn interpolation(&self) -> CurveInterpolation {
        self.interpolation
    }

    /// Burn time (last tabulated time), s.
    pub fn burn_time_s(&self) -> f64 {
        self.times_s[self.times_s.len() - 1]
    }

    fn burning(&self, time_since_ignition_s: f64) -> bool {
        (0.0..=self.burn_time_s()).contains(&time_since_ignition_s)
    }

    /// Vacuum thrust T_vac(t), N; 0 outside [0, burn time].
    pub fn vacuum_thrust_newton(&self, time_since_ignition_s: f64) -> f64 {
        if !self.burning(time_since_ignition_s) {
            return 0.0;
        }
        self.thrust.eval(&self.times_s, time_since_ignition_s).max(0.0)
    }

    /// Delivered thrust max(0, T_vac(t) − p_a A_e), N (§4.4 eq. (13), note §4.3).
    pub fn thrust_newton(&self, time_since_ignition_s: f64, ambient_pressure_pa: f64) -> f64 {
        let vac = self.vacuum_thrust_newton(time_since_ignition_s);
        if vac <= 0.0 {
            return 0.0;
        }
        (vac - ambient_pressure_pa.max(0.0) * self.nozzle_exit_area_m2).max(0.0)
    }

    /// Mass flow ṁ(t), kg/s (positive); 0 outside [0, burn time]. Unaffected by back pressure.
    pub fn mass_flow_kg_s(&self, time_since_ignition_s: f64) -> f64 {
        if !self.burning(time_since_ignition_s) {
            return 0.0;
        }
        self.mass_flow.eval(&self.times_s, time_since_ignition_s).max(0.0)
    }

    /// Total vacuum impulse ∫ T_vac dt over the curve, N·s (exact for the interpolant).
    pub fn total_impulse_newton_s(&self) -> f64 {
        self.thrust.total()
    }

    /// Total propellant ∫ ṁ dt over the curve, kg (exact for the interpolant).
    pub fn total_propellant_kg(&self) -> f64 {
        self.mass_flow.total()
    }

    /// Vacuum impulse delivered from ignition to `time_since_ignition_s`, N·s.
    pub fn impulse_until_newton_s(&self, time_since_ignition_s: f64) -> f64 {
        self.thrust.integral_to(&self.times_s, time_since_ignition_s)
    }

    /// Propellant burned from ignition to `time_since_ignition_s`, kg.
    pub fn propellant_burned_until_kg(&self, time_since_ignition_s: f64) -> f64 {
        self.mass_flow.integral_to(&self.times_s, time_since_ignition_s)
    }

    /// Earliest time since ignition at which `propellant_kg` has been burned, s; `None` if the
    /// whole curve burns less.
    pub fn time_to_burn_s(&self, propellant_kg: f64) -> Option<f64> {
        self.mass_flow.time_of_integral(&self.times_s, propellant_kg)
    }

    /// Impulse-averaged vacuum specific impulse I / (g₀ m_p), s.
    pub fn effective_vacuum_isp_s(&self) -> f64 {
        self.total_impulse_newton_s() / (self.g0_m_s2 * self.total_propellant_kg())
    }

    /// Largest tabulated vacuum thrust, N (also the peak of the interpolant: both
    /// interpolations stay between neighbouring points).
    pub fn peak_vacuum_thrust_newton(&self) -> f64 {
        self.thrust.values().iter().copied().fold(0.0, f64::max)
    }

    /// First tabulated time with positive thrust, s (the end of the ignition transient;
    /// 0.2 s for the RSRM trace). Used for "thrust at ignition" in summaries.
    pub fn ignition_time_s(&self) -> f64 {
        self.times_s
            .iter()
            .zip(self.thrust.values())
            .find(|(_, f)| **f > 0.0)
            .map_or(0.0, |(t, _)| *t)
    }

    fn rebuilt(
        &self,
        times_s: Vec<f64>,
        thrust: Vec<f64>,
        mdot: Vec<f64>,
    ) -> Result<Self, ModelError> {
        Self::new(ThrustCurveParams {
            times_s,
            vacuum_thrust_newton: thrust,
            mass_flow: CurveMassFlow::Tabulated(mdot),
            nozzle_exit_area_m2: self.nozzle_exit_area_m2,
            g0_m_s2: self.g0_m_s2,
            interpolation: self.interpolation,
        })
    }

    /// The note §2.4 construction ("option C") as a data transformation:
    /// ```text
    /// T'(t) = min(k T(t/s), T_cap),   ṁ'(t) = ṁ(t/s) · T'(t) / T(t/s)
    /// ```
    /// with k = `thrust_factor`, s = `time_stretch`, T_cap = `thrust_cap_newton` (none if
    /// `None`). The mass flow keeps the instantaneous I_sp (ratio k where T = 0). Without a cap,
    /// impulse and propellant scale by exactly k·s. With a cap, the times where k T crosses the
    /// cap are inserted as new points, so a linear curve is exactly min(k T(t/s), T_cap); a
    /// monotone-cubic curve is re-interpolated through the new points.
    ///
    /// # Errors
    /// Non-positive or non-finite factors or cap (named), or an invalid resulting curve.
    pub fn scaled(
        &self,
        thrust_factor: f64,
        time_stretch: f64,
        thrust_cap_newton: Option<f64>,
    ) -> Result<Self, ModelError> {
        check::positive("thrust-curve thrust factor", thrust_factor)?;
        check::positive("thrust-curve time stretch", time_stretch)?;
        let cap = match thrust_cap_newton {
            Some(c) => check::positive("thrust-curve thrust cap (N)", c)?,
            None => f64::INFINITY,
        };
        // Original-time points: the knots plus the cap crossings of k·T.
        let mut taus: Vec<f64> = Vec::with_capacity(self.times_s.len() * 2);
        for k in 0..self.times_s.len() {
            if k > 0 && cap.is_finite() {
                let (a, b) = (self.times_s[k - 1], self.times_s[k]);
                let (fa, fb) = (
                    thrust_factor * self.thrust.values()[k - 1] - cap,
                    thrust_factor * self.thrust.values()[k] - cap,
                );
                if fa * fb < 0.0 {
                    taus.push(self.cap_crossing(a, b, fa < 0.0, thrust_factor, cap));
                }
            }
            taus.push(self.times_s[k]);
        }
        let mut times = Vec::with_capacity(taus.len());
        let mut thrust = Vec::with_capacity(taus.len());
        let mut mdot = Vec::with_capacity(taus.len());
        for &tau in &taus {
            let f = self.thrust.eval(&self.times_s, tau).max(0.0);
            let m = self.mass_flow.eval(&self.times_s, tau).max(0.0);
            let f_new = (thrust_factor * f).min(cap);
            let ratio = if f > 0.0 { f_new / f } else { thrust_factor };
            times.push(time_stretch * tau);
            thrust.push(f_new);
            mdot.push(ratio * m);
        }
        self.rebuilt(times, thrust, mdot)
    }

    /// Bisection for k T(τ) = cap on [a, b] (T is monotone there for both interpolations).
    fn cap_crossing(&self, a: f64, b: f64, rising: bool, k: f64, cap: f64) -> f64 {
        let (mut lo, mut hi) = (a, b);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let below = k * self.thrust.eval(&self.times_s, mid) < cap;
            if below == rising {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= f64::EPSILON * b.abs().max(1.0) {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    /// Thrust and mass flow both scaled by I'/I so that the total vacuum impulse is
    /// `total_impulse_newton_s` (time axis and instantaneous I_sp unchanged).
    ///
    /// # Errors
    /// Non-positive or non-finite target (named).
    pub fn rescaled_to_impulse(&self, total_impulse_newton_s: f64) -> Result<Self, ModelError> {
        check::positive("thrust-curve target total impulse (N s)", total_impulse_newton_s)?;
        let k = total_impulse_newton_s / self.total_impulse_newton_s();
        self.scaled(k, 1.0, None)
    }

    /// Thrust scaled by I'/I and mass flow by m'/m (time axis unchanged), so that the curve
    /// delivers `total_impulse_newton_s` from `total_propellant_kg`: effective I_sp
    /// I'/(g₀ m'). Report-notes (Table 17): the Ares I first stage is the RSRM trace rescaled
    /// to 504,516 kg × 268.8 s × g₀ from 504,516 kg.
    ///
    /// # Errors
    /// Non-positive or non-finite targets (named).
    pub fn rescaled_to_totals(
        &self,
        total_impulse_newton_s: f64,
        total_propellant_kg: f64,
    ) -> Result<Self, ModelError> {
        check::positive("thrust-curve target total impulse (N s)", total_impulse_newton_s)?;
        check::positive("thrust-curve target total propellant (kg)", total_propellant_kg)?;
        let kf = total_impulse_newton_s / self.total_impulse_newton_s();
        let km = total_propellant_kg / self.total_propellant_kg();
        self.rebuilt(
            self.times_s.clone(),
            self.thrust.values().iter().map(|f| kf * f).collect(),
            self.mass_flow.values().iter().map(|m| km * m).collect(),
        )
    }

    /// This curve with `dispersion` applied at every point: T' = k_T T, and ṁ' per
    /// [`super::MassFlowDispersion`] (for `IspDelta` the instantaneous I_sp = T/(g₀ ṁ) is used,
    /// or the curve's effective I_sp at points where T or ṁ is zero). Table 19: SRB thrust and
    /// mass-flow scale factors.
    ///
    /// # Errors
    /// The dispersion's own validation errors, or an invalid resulting curve.
    pub fn dispersed(&self, dispersion: &PropulsionDispersion) -> Result<Self, ModelError> {
        dispersion.validate()?;
        let isp_eff = self.effective_vacuum_isp_s();
        let mut thrust = Vec::with_capacity(self.times_s.len());
        let mut mdot = Vec::with_capacity(self.times_s.len());
        for (&f, &m) in self.thrust.values().iter().zip(self.mass_flow.values()) {
            let isp = if f > 0.0 && m > 0.0 { f / (self.g0_m_s2 * m) } else { isp_eff };
            thrust.push(dispersion.thrust_factor * f);
            mdot.push(dispersion.mass_flow_ratio(isp)? * m);
        }
        self.rebuilt(self.times_s.clone(), thrust, mdot)
    }
}
