//! Liquid (throttleable, constant-I_sp) rocket engine: vacuum thrust, vacuum I_sp, nozzle exit
//! area for the back-pressure loss, throttle range and the g₀ of its mass-flow equation.

use super::{PropulsionDispersion, check};
use crate::ModelError;

/// The inputs of an [`Engine`], as plain data; [`Engine::new`] validates them.
///
/// All values are per engine (a stage multiplies by its engine count).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineParams {
    /// Full (rated, η = 1) vacuum thrust T_vac, N.
    /// ```text
    /// finite, > 0
    /// ```
    pub vacuum_thrust_newton: f64,
    /// Vacuum specific impulse I_sp, s.
    /// ```text
    /// finite, > 0
    /// ```
    pub vacuum_isp_s: f64,
    /// Effective nozzle exit area A_e, m², of the back-pressure loss ΔT = −p_a A_e
    /// (§4.4 eq. (13); `environment-and-vehicles.md` §4.3). 0 for a vacuum-only model.
    /// ```text
    /// finite, >= 0
    /// ```
    pub nozzle_exit_area_m2: f64,
    /// Lowest throttle setting η_min while the engine is on (fraction of T_vac).
    /// ```text
    /// finite, >= 0, <= throttle_max
    /// ```
    pub throttle_min: f64,
    /// Highest throttle setting η_max (may exceed 1: XRS-2200 up to 1.19).
    /// ```text
    /// finite, > 0, >= throttle_min
    /// ```
    pub throttle_max: f64,
    /// g₀ of the mass-flow equation ṁ = η T_vac / (g₀ I_sp), m/s² (§4.2 eq. (3)).
    /// The report's tables use two conventions (9.80665 and ≈ 9.80, report-notes.md);
    /// [`crate::earth::G0_STANDARD_M_S2`] is the standard one.
    /// ```text
    /// finite, > 0
    /// ```
    pub g0_m_s2: f64,
}

/// A validated liquid engine.
///
/// Thrust model (§4.2 eq. (3), §4.4 eq. (13), note §4.3):
/// ```text
/// ṁ(η)      = η T_vac / (g₀ I_sp)               (unaffected by back pressure)
/// T(η, p_a) = max(0, η T_vac − p_a A_e)
/// I_sp(η, p_a) = T(η, p_a) / (g₀ ṁ(η))
/// ```
/// The throttle η is the fraction of the rated vacuum thrust T_vac; mass flow scales with it
/// (§4.4, last sentence). Methods take η as given; use [`Engine::clamp_throttle`] to bring a
/// command into [η_min, η_max]. A negative η is treated as 0 (engine off).
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    params: EngineParams,
}

impl Engine {
    /// Validates `params` (see the ranges on [`EngineParams`]).
    ///
    /// # Errors
    /// [`ModelError::NotFinite`] / [`ModelError::OutOfRange`] naming the field;
    /// [`ModelError::Inconsistent`] with quantity `"engine throttle range"` when
    /// `throttle_min > throttle_max`.
    pub fn new(params: EngineParams) -> Result<Self, ModelError> {
        check::positive("engine vacuum thrust (N)", params.vacuum_thrust_newton)?;
        check::positive("engine vacuum specific impulse (s)", params.vacuum_isp_s)?;
        check::non_negative("engine nozzle exit area (m^2)", params.nozzle_exit_area_m2)?;
        check::non_negative("engine minimum throttle", params.throttle_min)?;
        check::positive("engine maximum throttle", params.throttle_max)?;
        check::positive("engine mass-flow g0 (m/s^2)", params.g0_m_s2)?;
        if params.throttle_min > params.throttle_max {
            return Err(ModelError::Inconsistent {
                quantity: "engine throttle range",
                reason: format!(
                    "throttle_min = {} is greater than throttle_max = {}",
                    params.throttle_min, params.throttle_max
                ),
            });
        }
        Ok(Self { params })
    }

    /// The validated inputs.
    pub fn params(&self) -> &EngineParams {
        &self.params
    }

    /// Rated vacuum thrust T_vac (η = 1), N.
    pub fn vacuum_thrust_newton(&self) -> f64 {
        self.params.vacuum_thrust_newton
    }

    /// Vacuum specific impulse, s.
    pub fn vacuum_isp_s(&self) -> f64 {
        self.params.vacuum_isp_s
    }

    /// Effective nozzle exit area A_e, m².
    pub fn nozzle_exit_area_m2(&self) -> f64 {
        self.params.nozzle_exit_area_m2
    }

    /// Throttle range (η_min, η_max).
    pub fn throttle_range(&self) -> (f64, f64) {
        (self.params.throttle_min, self.params.throttle_max)
    }

    /// g₀ of the mass-flow equation, m/s².
    pub fn g0_m_s2(&self) -> f64 {
        self.params.g0_m_s2
    }

    /// Vacuum effective exhaust velocity c = g₀ I_sp, m/s.
    pub fn exhaust_velocity_m_s(&self) -> f64 {
        self.params.g0_m_s2 * self.params.vacuum_isp_s
    }

    /// The nominal throttle used by summaries and fixed-burn-time computations: the rated
    /// setting η = 1 brought into [η_min, η_max].
    pub fn nominal_throttle(&self) -> f64 {
        self.clamp_throttle(1.0)
    }

    /// `throttle` brought into [η_min, η_max] (NaN maps to η_min).
    pub fn clamp_throttle(&self, throttle: f64) -> f64 {
        if throttle.is_nan() {
            return self.params.throttle_min;
        }
        throttle.clamp(self.params.throttle_min, self.params.throttle_max)
    }

    /// Mass flow ṁ = η T_vac / (g₀ I_sp), kg/s (§4.2 eq. (3)); a positive number (the mass
    /// *rate* is −ṁ). Independent of back pressure.
    pub fn mass_flow_kg_s(&self, throttle: f64) -> f64 {
        throttle.max(0.0) * self.params.vacuum_thrust_newton / self.exhaust_velocity_m_s()
    }

    /// Vacuum thrust η T_vac, N.
    pub fn vacuum_thrust_at_throttle_newton(&self, throttle: f64) -> f64 {
        throttle.max(0.0) * self.params.vacuum_thrust_newton
    }

    /// Delivered thrust T = max(0, η T_vac − p_a A_e), N (§4.4 eq. (13) with ΔT = −p_a A_e,
    /// note §4.3). Never negative; 0 at η ≤ 0.
    pub fn thrust_newton(&self, throttle: f64, ambient_pressure_pa: f64) -> f64 {
        let vac = self.vacuum_thrust_at_throttle_newton(throttle);
        if vac <= 0.0 {
            return 0.0;
        }
        (vac - ambient_pressure_pa.max(0.0) * self.params.nozzle_exit_area_m2).max(0.0)
    }

    /// Delivered specific impulse I_sp = T / (g₀ ṁ), s, at `throttle` and ambient pressure:
    /// I_sp,vac − p_a A_e / (g₀ ṁ) (note §4.3). The loss is absolute in thrust, so it depends
    /// on the throttle. 0 when the engine is off.
    pub fn isp_s_at(&self, throttle: f64, ambient_pressure_pa: f64) -> f64 {
        let mdot = self.mass_flow_kg_s(throttle);
        if mdot <= 0.0 {
            return 0.0;
        }
        self.thrust_newton(throttle, ambient_pressure_pa) / (self.params.g0_m_s2 * mdot)
    }

    /// Burn time of `propellant_kg` at `throttle`, s: m_p / ṁ(η). Infinite at η ≤ 0.
    pub fn burn_time_s(&self, propellant_kg: f64, throttle: f64) -> f64 {
        propellant_kg / self.mass_flow_kg_s(throttle)
    }

    /// The throttle that holds the thrust acceleration at `acceleration_limit_m_s2` for the
    /// total vehicle mass `mass_kg` carried by `engine_count` such engines: §4.7 eq. (42),
    /// η = T_max m g₀ / T_vac (T_max in g₀ there), extended with the back-pressure loss:
    /// ```text
    /// η = (a_max m / n + p_a A_e) / T_vac
    /// ```
    /// (eq. (42) is the p_a = 0 case). Not clamped: the caller takes min(η_prescribed, η) and
    /// then [`Engine::clamp_throttle`].
    pub fn throttle_for_acceleration_limit(
        &self,
        acceleration_limit_m_s2: f64,
        mass_kg: f64,
        engine_count: u32,
        ambient_pressure_pa: f64,
    ) -> f64 {
        let n = f64::from(engine_count.max(1));
        (acceleration_limit_m_s2 * mass_kg / n
            + ambient_pressure_pa.max(0.0) * self.params.nozzle_exit_area_m2)
            / self.params.vacuum_thrust_newton
    }

    /// This engine with `dispersion` applied: T_vac' = k_T T_vac, and the mass flow (hence
    /// I_sp' = T_vac' / (g₀ ṁ')) per [`super::MassFlowDispersion`]. Area, throttle range and
    /// g₀ are unchanged.
    ///
    /// # Errors
    /// The dispersion's own validation errors, or an out-of-range dispersed I_sp.
    pub fn dispersed(&self, dispersion: &PropulsionDispersion) -> Result<Self, ModelError> {
        dispersion.validate()?;
        let ratio = dispersion.mass_flow_ratio(self.params.vacuum_isp_s)?;
        Self::new(EngineParams {
            vacuum_thrust_newton: dispersion.thrust_factor * self.params.vacuum_thrust_newton,
            vacuum_isp_s: dispersion.thrust_factor * self.params.vacuum_isp_s / ratio,
            ..self.params
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth::G0_STANDARD_M_S2;

    fn engine(thrust: f64, isp: f64, area: f64) -> Engine {
        Engine::new(EngineParams {
            vacuum_thrust_newton: thrust,
            vacuum_isp_s: isp,
            nozzle_exit_area_m2: area,
            throttle_min: 0.4,
            throttle_max: 1.19,
            g0_m_s2: G0_STANDARD_M_S2,
        })
        .expect("valid engine")
    }

    #[test]
    fn val_exo_test_state_super_x33_mass_flow_and_burn_time() {
        // exo-test-state.md: Table 4 engine 2,303,000 N, 711.395 s, g0 = 9.80665
        // → ṁ = 330.1129 kg/s; 27,000 kg burns in 81.7902 s.
        const MDOT_TOL_KG_S: f64 = 5e-5; // printed to 7 significant figures
        const BURN_TOL_S: f64 = 5e-5; // printed to 4 decimals
        let e = engine(2_303_000.0, 711.395, 0.0);
        let mdot = e.mass_flow_kg_s(1.0);
        assert!((mdot - 330.1129).abs() < MDOT_TOL_KG_S, "ṁ = {mdot}");
        let tb = e.burn_time_s(27_000.0, 1.0);
        assert!((tb - 81.7902).abs() < BURN_TOL_S, "t_b = {tb}");
    }

    #[test]
    fn val_exo_test_state_x37_mass_flow() {
        // exo-test-state.md: Table 5 engine 29,269 N, 330 s → ṁ = 9.044265 kg/s.
        const MDOT_TOL_KG_S: f64 = 5e-7; // printed to 7 significant figures
        let e = engine(29_269.0, 330.0, 0.0);
        let mdot = e.mass_flow_kg_s(1.0);
        assert!((mdot - 9.044265).abs() < MDOT_TOL_KG_S, "ṁ = {mdot}");
    }

    #[test]
    fn val_note_xrs2200_pair_sea_level_thrust() {
        // environment-and-vehicles.md §3.1: T_vac = 1,184.3 kN and A_e = 2.714 m² per engine;
        // the pair gives T_SL ≈ 1.819 MN at p0 = 101,325 Pa.
        const THRUST_TOL_NEWTON: f64 = 1.0e3; // 1.819 MN printed to 4 significant figures
        let e = engine(1_184_300.0, 436.5, 2.714);
        let pair_sl = 2.0 * e.thrust_newton(1.0, 101_325.0);
        assert!((pair_sl - 1.819e6).abs() < THRUST_TOL_NEWTON, "T_SL = {pair_sl}");
        // Mass flow is unaffected by back pressure; I_sp drops in proportion to thrust.
        let isp_sl = e.isp_s_at(1.0, 101_325.0);
        let ratio = e.thrust_newton(1.0, 101_325.0) / e.thrust_newton(1.0, 0.0);
        assert!((isp_sl - 436.5 * ratio).abs() < 1e-9, "I_sp,SL = {isp_sl}");
    }

    #[test]
    fn thrust_never_negative_and_mass_flow_scales_with_throttle() {
        let e = engine(1.0e5, 300.0, 2.0);
        assert_eq!(e.thrust_newton(0.4, 1.0e6), 0.0);
        assert_eq!(e.thrust_newton(-1.0, 0.0), 0.0);
        assert_eq!(e.mass_flow_kg_s(-1.0), 0.0);
        let r = e.mass_flow_kg_s(0.5) / e.mass_flow_kg_s(1.0);
        assert!((r - 0.5).abs() < 1e-15, "ṁ(0.5)/ṁ(1) = {r}");
        assert_eq!(e.clamp_throttle(2.0), 1.19);
        assert_eq!(e.clamp_throttle(0.1), 0.4);
        assert_eq!(e.nominal_throttle(), 1.0);
    }

    #[test]
    fn acceleration_limit_throttle_reproduces_the_limit() {
        // §4.7 eq. (42): at the returned η, T/m equals the limit (here with back pressure).
        const ACCEL_TOL_M_S2: f64 = 1e-9;
        let e = engine(2.0e6, 350.0, 2.5);
        let (mass, a_max, p) = (150_000.0, 3.0 * G0_STANDARD_M_S2, 500.0);
        let eta = e.throttle_for_acceleration_limit(a_max, mass, 2, p);
        let a = 2.0 * e.thrust_newton(eta, p) / mass;
        assert!((a - a_max).abs() < ACCEL_TOL_M_S2, "a = {a}, limit = {a_max}");
        let eta42 = e.throttle_for_acceleration_limit(a_max, mass, 1, 0.0);
        let expected = (a_max / G0_STANDARD_M_S2) * mass * G0_STANDARD_M_S2 / 2.0e6;
        assert!((eta42 - expected).abs() < 1e-12, "eq. (42): {eta42} vs {expected}");
    }

    #[test]
    fn dispersion_rules() {
        use crate::propulsion::MassFlowDispersion;
        const REL_TOL: f64 = 1e-12; // exact algebra, rounding only
        let e = engine(990_280.0, 350.0, 0.0);
        // Table 16 style: thrust and mass flow drawn independently.
        let d = e
            .dispersed(&PropulsionDispersion {
                thrust_factor: 1.01,
                mass_flow: MassFlowDispersion::Factor(0.98),
            })
            .unwrap();
        assert!((d.vacuum_thrust_newton() / 990_280.0 - 1.01).abs() < REL_TOL);
        assert!((d.mass_flow_kg_s(1.0) / e.mass_flow_kg_s(1.0) - 0.98).abs() < REL_TOL);
        // Table 19 J-2X style: thrust and I_sp drawn, mass flow follows.
        let d = e
            .dispersed(&PropulsionDispersion {
                thrust_factor: 1.01,
                mass_flow: MassFlowDispersion::IspDelta { isp_delta_s: -0.7 },
            })
            .unwrap();
        assert!((d.vacuum_isp_s() - 349.3).abs() < 1e-9, "I_sp' = {}", d.vacuum_isp_s());
        let expected = 1.01 * 990_280.0 / (G0_STANDARD_M_S2 * 349.3);
        assert!((d.mass_flow_kg_s(1.0) / expected - 1.0).abs() < REL_TOL);
        let bad = e.dispersed(&PropulsionDispersion {
            thrust_factor: 0.0,
            mass_flow: MassFlowDispersion::Factor(1.0),
        });
        assert!(matches!(
            bad,
            Err(ModelError::OutOfRange { quantity: "dispersion thrust factor", .. })
        ));
    }

    #[test]
    fn validation_names_the_quantity() {
        let good = EngineParams {
            vacuum_thrust_newton: 1.0e5,
            vacuum_isp_s: 300.0,
            nozzle_exit_area_m2: 1.0,
            throttle_min: 0.5,
            throttle_max: 1.0,
            g0_m_s2: G0_STANDARD_M_S2,
        };
        let zero_isp = Engine::new(EngineParams { vacuum_isp_s: 0.0, ..good });
        assert!(
            matches!(
                zero_isp,
                Err(ModelError::OutOfRange { quantity: "engine vacuum specific impulse (s)", value, .. }) if value == 0.0
            ),
            "{zero_isp:?}"
        );
        let bad_range = Engine::new(EngineParams { throttle_min: 1.1, ..good });
        assert!(
            matches!(
                bad_range,
                Err(ModelError::Inconsistent { quantity: "engine throttle range", .. })
            ),
            "{bad_range:?}"
        );
        let nan_thrust = Engine::new(EngineParams { vacuum_thrust_newton: f64::NAN, ..good });
        assert!(
            matches!(
                nan_thrust,
                Err(ModelError::NotFinite { quantity: "engine vacuum thrust (N)", .. })
            ),
            "{nan_thrust:?}"
        );
    }
}
