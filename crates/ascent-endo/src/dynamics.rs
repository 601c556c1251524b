//! The dimensionless point-mass dynamics of report §4.4 (eqs. 10–14) in the launch-inertial
//! (plumbline) frame: the vehicle phase (stage) schedule with its prescribed throttle and mass
//! (§4.6, §4.7 eq. 42), the wind field, and the environment evaluation (ρ, p, a, Mach, q, A, N,
//! T) in any dual-number type.
//!
//! # Non-dimensional variables (inside the solver only)
//! Lengths in R₀, time in √(R₀/g₀), speeds in √(R₀g₀), accelerations in g₀ with g₀ = μ/R₀²
//! ([`Scales`]), so gravity is −r/r³ (eq. 10).
//!
//! ```text
//! V_r = V − ω_E × r − V_w(r)                         (14)
//! A   = K V_r² C_A(M, α),  N = K V_r² C_N(M, α),  K = ε ρ(h) R₀ S_ref / (2 m(t))   (11)-(12), (19 of §5.4)
//! T   = (η(t) T_vac − p(h) A_e) / (m(t) g₀)          (13) with ΔT = −p A_e
//! V'  = −r/r³ + (T − A) 1_b + N 1_n                  (10)
//! ```
//!
//! Altitude is h = |r| R₀ − R_s over a sphere of radius R_s (the launch site's geocentric
//! surface radius by default: R₀ is the *equatorial* radius and KSC lies 5 km below it). The
//! target radius of the terminal conditions is unaffected (it is in units of R₀).
//!
//! # Prescribed throttle and mass (§4.6, §4.7 eq. 42)
//! In each [`Phase`] the throttle is the prescribed η_prb until the vacuum thrust acceleration
//! reaches the limit a_max, then η = a_max m/T_vac (eq. 42, the report's form without the back
//! pressure term so that m(t) stays independent of the trajectory), bounded below by η_min. The
//! mass is therefore a closed-form function of time: linear at constant η, exponential
//! m = m_s exp(−a_max (t − t_s)/c) while throttled (c = g₀ I_sp).
//!
//! # Solid motors (§12.2, Figs. 38–39)
//! A phase may burn solid motors ([`SolidGroup`]: a thrust curve, a count and the time since
//! their ignition at the phase start) beside or instead of its liquid engines. Their vacuum
//! thrust T_vac(t) and mass flow ṁ(t) = T_vac(t)/(g₀ I_sp) follow the curve, so thrust and mass
//! stay prescribed functions of time (the costate equations gain no term):
//! m(t) = m₀ − η ṁ_liq τ − Σ n (m_b(e + τ) − m_b(e)), with m_b the propellant a motor has burned
//! since ignition, e the time since ignition at the phase start and τ the time in the phase.
//! The acceleration limit of eq. (42) throttles liquid engines of constant thrust only, so a
//! phase with solids has none.

use crate::dual::{ALPHA_STEP_RAD, ALT_STEP_M, MACH_STEP, V3, carries, taylor1d, taylor2d};
use crate::error::EndoError;
use ascent_frames::Scales;
use ascent_models::aero::AeroData;
use ascent_models::atmosphere::Atmosphere;
use ascent_models::propulsion::{Engine, ThrustCurve};
use ascent_models::wind::WindProfile;
use nalgebra::{Matrix3, Vector3};
use num_dual::DualNum;
use std::sync::Arc;

/// Wind velocity and its spatial gradient at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindSample {
    /// Wind velocity V_w in the plumbline frame, m/s.
    pub velocity_m_s: Vector3<f64>,
    /// ∂V_w/∂r (plumbline frame), 1/s.
    pub gradient_1_s: Matrix3<f64>,
}

/// A C¹ wind field in the plumbline frame (eq. 14). The costate equations use its gradient;
/// its second derivatives are taken as zero in the AD Jacobian (documented limitation).
pub trait WindField: Send + Sync {
    /// Wind at plumbline position `r_m` (m, from the Earth's centre).
    fn wind(&self, r_m: &Vector3<f64>) -> WindSample;
}

/// No wind.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Calm;

impl WindField for Calm {
    fn wind(&self, _r_m: &Vector3<f64>) -> WindSample {
        WindSample { velocity_m_s: Vector3::zeros(), gradient_1_s: Matrix3::zeros() }
    }
}

/// A [`WindProfile`] (east/north vs altitude over the sphere of radius `surface_radius_m`) as a
/// plumbline-frame [`WindField`], via `WindProfile::inertial` (local east = 1_N × up).
/// Where that conversion fails (on the polar axis, non-finite input) the wind is zero.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileWind {
    /// The profile.
    pub profile: WindProfile,
    /// North-pole unit vector 1_N in the plumbline frame.
    pub pole_unit: Vector3<f64>,
    /// Radius of the altitude reference sphere, m.
    pub surface_radius_m: f64,
}

impl WindField for ProfileWind {
    fn wind(&self, r_m: &Vector3<f64>) -> WindSample {
        let alt = r_m.norm() - self.surface_radius_m;
        match self.profile.inertial(r_m, alt, &self.pole_unit) {
            Ok(w) => WindSample { velocity_m_s: w.v_w_m_s, gradient_1_s: w.d_v_w_d_r_1_s },
            Err(_) => Calm.wind(r_m),
        }
    }
}

/// Solid motors burning in a [`Phase`] (module doc "Solid motors").
#[derive(Debug, Clone, PartialEq)]
pub struct SolidGroup {
    /// One motor's vacuum thrust and mass flow against the time since its ignition.
    pub curve: ThrustCurve,
    /// Number of motors. `>= 1`.
    pub count: u32,
    /// Time since the motors' ignition at the phase start, s. `finite, >= 0`.
    pub time_since_ignition_s: f64,
}

/// The inputs of a [`Phase`]: one powered stage (or part of one) flown with one liquid engine
/// set, its solid motors, and one aero data set.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseParams {
    /// The liquid engine of this phase (per engine). With `engine_count = 0` it burns nothing
    /// and only bounds the prescribed throttle (use η = 1).
    pub engine: Engine,
    /// Number of liquid engines burning. `>= 1`, or `0` for a phase of solids only.
    pub engine_count: u32,
    /// Solid motors burning in this phase (module doc "Solid motors"); empty for a liquid
    /// phase.
    pub solids: Vec<SolidGroup>,
    /// Aerodynamic data (reference area + coefficients) of the vehicle in this phase.
    pub aero: AeroData,
    /// Vehicle mass at the start of the phase, kg. `finite, > 0`.
    pub initial_mass_kg: f64,
    /// Burn duration, s, for every phase but the last (`None` = last phase, ends at t_f).
    /// `finite, > 0`.
    pub burn_time_s: Option<f64>,
    /// Prescribed throttle η_prb (fraction of T_vac). `within the engine's throttle range`.
    pub throttle: f64,
    /// Thrust-acceleration limit T_max (§4.5 eq. 17), m/s²; `None` = unlimited. `finite, > 0`.
    pub acceleration_limit_m_s2: Option<f64>,
}

/// A validated phase with its closed-form mass/throttle schedule (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    params: PhaseParams,
    /// Total vacuum thrust at η = 1, N.
    t_vac_newton: f64,
    /// Exhaust velocity c = g₀ I_sp, m/s.
    c_m_s: f64,
    /// Time after phase start at which the acceleration limit becomes active, s.
    tau_limit_s: f64,
    /// Time after phase start at which η reaches η_min while limited, s.
    tau_min_s: f64,
    /// Mass at `tau_limit_s`, kg.
    m_limit_kg: f64,
    /// Mass at `tau_min_s`, kg.
    m_min_kg: f64,
}

impl Phase {
    /// Validates the parameters (ranges on [`PhaseParams`]).
    pub fn new(params: PhaseParams) -> Result<Self, EndoError> {
        positive("phase initial mass (kg)", params.initial_mass_kg)?;
        if params.engine_count == 0 && params.solids.is_empty() {
            return Err(EndoError::InvalidParameter {
                name: "phase engine count",
                value: 0.0,
                allowed: ">= 1 (or 0 with solid motors)",
            });
        }
        for g in &params.solids {
            if g.count == 0 {
                return Err(EndoError::InvalidParameter {
                    name: "phase solid motor count",
                    value: 0.0,
                    allowed: ">= 1",
                });
            }
            if !(g.time_since_ignition_s.is_finite() && g.time_since_ignition_s >= 0.0) {
                return Err(EndoError::InvalidParameter {
                    name: "phase solid motor time since ignition (s)",
                    value: g.time_since_ignition_s,
                    allowed: "finite, >= 0",
                });
            }
        }
        if !params.solids.is_empty() && params.acceleration_limit_m_s2.is_some() {
            return Err(EndoError::InvalidParameter {
                name: "phase acceleration limit with solid motors (m/s^2)",
                value: params.acceleration_limit_m_s2.unwrap_or(0.0),
                allowed: "none (eq. (42) throttles constant-thrust liquid engines only)",
            });
        }
        if let Some(b) = params.burn_time_s {
            positive("phase burn time (s)", b)?;
        }
        if let Some(a) = params.acceleration_limit_m_s2 {
            positive("phase acceleration limit (m/s^2)", a)?;
        }
        let (lo, hi) = params.engine.throttle_range();
        if !(params.throttle.is_finite() && params.throttle >= lo && params.throttle <= hi) {
            return Err(EndoError::InvalidParameter {
                name: "phase prescribed throttle",
                value: params.throttle,
                allowed: "within the engine throttle range",
            });
        }
        let n = f64::from(params.engine_count);
        let t_vac = params.engine.vacuum_thrust_newton() * n;
        let c = params.engine.exhaust_velocity_m_s();
        let mdot_p = params.throttle * t_vac / c;
        let m0 = params.initial_mass_kg;
        let (tau_limit, m_limit, tau_min, m_min) = match params.acceleration_limit_m_s2 {
            None => (f64::INFINITY, 0.0, f64::INFINITY, 0.0),
            Some(a) => {
                let m_s = (params.throttle * t_vac / a).min(m0);
                let tau_s = (m0 - m_s) / mdot_p;
                let m_min = (lo * t_vac / a).min(m_s);
                let tau_m =
                    if m_min > 0.0 { tau_s + c / a * (m_s / m_min).ln() } else { f64::INFINITY };
                (tau_s, m_s, tau_m, m_min)
            }
        };
        Ok(Self {
            params,
            t_vac_newton: t_vac,
            c_m_s: c,
            tau_limit_s: tau_limit,
            tau_min_s: tau_min,
            m_limit_kg: m_limit,
            m_min_kg: m_min,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &PhaseParams {
        &self.params
    }

    /// Total vacuum thrust of the liquid engines at η = 1, N (the solids: [`Self::vacuum_thrust_at`]).
    pub fn vacuum_thrust_newton(&self) -> f64 {
        self.t_vac_newton
    }

    /// Total vacuum thrust at `tau_s` seconds after the phase start and throttle `eta`, N: the
    /// liquid engines at η plus the solids' curves.
    pub fn vacuum_thrust_at(&self, tau_s: f64, eta: f64) -> f64 {
        let solid: f64 = self
            .params
            .solids
            .iter()
            .map(|g| {
                f64::from(g.count) * g.curve.vacuum_thrust_newton(g.time_since_ignition_s + tau_s)
            })
            .sum();
        eta * self.t_vac_newton + solid
    }

    /// Whether solid motors burn in this phase.
    pub fn has_solids(&self) -> bool {
        !self.params.solids.is_empty()
    }

    /// Total nozzle exit area (liquid engines and solids), m².
    pub fn nozzle_exit_area_m2(&self) -> f64 {
        let solid: f64 = self
            .params
            .solids
            .iter()
            .map(|g| f64::from(g.count) * g.curve.nozzle_exit_area_m2())
            .sum();
        self.params.engine.nozzle_exit_area_m2() * f64::from(self.params.engine_count) + solid
    }

    /// Propellant the solids burn from the phase start to `tau_s` after it, kg.
    fn solid_burned_kg(&self, tau_s: f64) -> f64 {
        self.params
            .solids
            .iter()
            .map(|g| {
                let e = g.time_since_ignition_s;
                f64::from(g.count)
                    * (g.curve.propellant_burned_until_kg(e + tau_s)
                        - g.curve.propellant_burned_until_kg(e))
            })
            .sum()
    }

    /// Mass (kg) and throttle η at `tau_s` seconds after the phase start (module doc).
    pub fn mass_and_throttle(&self, tau_s: f64) -> (f64, f64) {
        let p = &self.params;
        let tau = tau_s.max(0.0);
        if tau <= self.tau_limit_s {
            let mdot = p.throttle * self.t_vac_newton / self.c_m_s;
            let solid = if p.solids.is_empty() { 0.0 } else { self.solid_burned_kg(tau) };
            return (p.initial_mass_kg - mdot * tau - solid, p.throttle);
        }
        let a = p.acceleration_limit_m_s2.unwrap_or(f64::INFINITY);
        if tau <= self.tau_min_s {
            let m = self.m_limit_kg * (-a * (tau - self.tau_limit_s) / self.c_m_s).exp();
            return (m, a * m / self.t_vac_newton);
        }
        let (lo, _) = p.engine.throttle_range();
        let mdot = lo * self.t_vac_newton / self.c_m_s;
        (self.m_min_kg - mdot * (tau - self.tau_min_s), lo)
    }
}

fn positive(name: &'static str, v: f64) -> Result<f64, EndoError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(EndoError::InvalidParameter { name, value: v, allowed: "finite, > 0" })
    }
}

/// The inputs of an [`EndoModel`].
#[derive(Clone)]
pub struct ModelParams {
    /// Non-dimensional scales (§4.4); [`Scales::earth`] makes μ = 1.
    pub scales: Scales,
    /// Atmosphere (density, pressure, speed of sound and altitude derivatives).
    pub atmosphere: Arc<dyn Atmosphere>,
    /// Wind field in the plumbline frame.
    pub wind: Arc<dyn WindField>,
    /// Earth rotation vector ω_E in the plumbline frame, rad/s.
    pub earth_rotation_rad_s: Vector3<f64>,
    /// Radius of the sphere altitudes are measured from, m. `finite, > 0`.
    pub surface_radius_m: f64,
    /// Vehicle phases in time order; the first starts at `start_time_s`.
    pub phases: Vec<PhaseParams>,
    /// Mission time at which the first phase starts, s (mass reference). `finite`.
    pub start_time_s: f64,
    /// The |qα| ≤ Q_α limit (§4.5 eq. 16), Pa·rad; `None` = unconstrained. `finite, > 0`.
    pub q_alpha_limit_pa_rad: Option<f64>,
}

/// The dynamics of §4.4 with a vehicle schedule, atmosphere, wind and density continuation ε.
#[derive(Clone)]
pub struct EndoModel {
    scales: Scales,
    atmosphere: Arc<dyn Atmosphere>,
    wind: Arc<dyn WindField>,
    omega_nd: Vector3<f64>,
    surface_radius_m: f64,
    phases: Vec<Phase>,
    /// Phase start times, mission seconds (len = phases.len()).
    phase_start_s: Vec<f64>,
    epsilon: f64,
    q_alpha_limit_pa_rad: Option<f64>,
}

impl std::fmt::Debug for EndoModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EndoModel")
            .field("scales", &self.scales)
            .field("omega_nd", &self.omega_nd)
            .field("surface_radius_m", &self.surface_radius_m)
            .field("phases", &self.phases.len())
            .field("epsilon", &self.epsilon)
            .field("q_alpha_limit_pa_rad", &self.q_alpha_limit_pa_rad)
            .finish()
    }
}

/// Environment quantities at one (t, r, V), in dual type `D`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Env<D> {
    /// Earth-relative velocity V_r (eq. 14), nd.
    pub vr: V3<D>,
    /// |V_r|, nd.
    pub vr_norm: D,
    /// K V_r² = ε ρ R₀ S V_r²/(2m): A = kv2 C_A, N = kv2 C_N.
    pub kv2: D,
    /// Thrust acceleration T, in g₀ (eq. 13).
    pub thrust: D,
    /// Mach number.
    pub mach: D,
    /// Dynamic pressure q = ε ρ V_r²/2, Pa.
    pub q_pa: D,
}

impl<D: DualNum<Primitive = f64> + Copy> Env<D> {
    /// The real parts (the f64 environment at the same point).
    pub fn re(&self) -> Env<f64> {
        let vr = self.vr.re();
        Env {
            vr: V3([vr[0], vr[1], vr[2]]),
            vr_norm: self.vr_norm.re(),
            kv2: self.kv2.re(),
            thrust: self.thrust.re(),
            mach: self.mach.re(),
            q_pa: self.q_pa.re(),
        }
    }
}

impl<E: DualNum<Primitive = f64> + Copy> Env<num_dual::DualVec<E, nalgebra::Const<6>>> {
    /// The outer real parts: the environment in `E` at the same point.
    pub fn inner(&self) -> Env<E> {
        Env {
            vr: self.vr.map(|x| x.re),
            vr_norm: self.vr_norm.re,
            kv2: self.kv2.re,
            thrust: self.thrust.re,
            mach: self.mach.re,
            q_pa: self.q_pa.re,
        }
    }
}

impl<const M: usize, const N: usize> Env<num_dual::HyperDualSVec64<M, N>> {
    /// The ε₁ projection: the environment in `DualSVec64<M>` at the same point (the real
    /// parts and the first-direction derivatives, which do not depend on the ε₂ seeds).
    pub fn outer(&self) -> Env<num_dual::DualSVec64<M>> {
        let p = |x: num_dual::HyperDualSVec64<M, N>| num_dual::DualSVec64::<M>::new(x.re, x.eps1);
        Env {
            vr: self.vr.map(p),
            vr_norm: p(self.vr_norm),
            kv2: p(self.kv2),
            thrust: p(self.thrust),
            mach: p(self.mach),
            q_pa: p(self.q_pa),
        }
    }
}

/// Aerodynamic coefficients (and α-derivatives) in dual type `D`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AeroD<D> {
    pub c_a: D,
    pub c_n: D,
    pub c_a_alpha: D,
    pub c_n_alpha: D,
}

impl EndoModel {
    /// Validates and builds the model with ε = 1.
    pub fn new(params: ModelParams) -> Result<Self, EndoError> {
        positive("surface radius (m)", params.surface_radius_m)?;
        if !params.start_time_s.is_finite() {
            return Err(EndoError::InvalidParameter {
                name: "model start time (s)",
                value: params.start_time_s,
                allowed: "finite",
            });
        }
        if let Some(q) = params.q_alpha_limit_pa_rad {
            positive("q-alpha limit (Pa rad)", q)?;
        }
        if params.phases.is_empty() {
            return Err(EndoError::InvalidParameter {
                name: "number of phases",
                value: 0.0,
                allowed: ">= 1",
            });
        }
        let n = params.phases.len();
        let mut phases = Vec::with_capacity(n);
        let mut starts = Vec::with_capacity(n);
        let mut t = params.start_time_s;
        for (i, p) in params.phases.into_iter().enumerate() {
            if (i + 1 < n) != p.burn_time_s.is_some() {
                return Err(EndoError::InvalidParameter {
                    name: "phase burn time (every phase but the last has one)",
                    value: i as f64,
                    allowed: "Some for phases 0..n-1, None for the last",
                });
            }
            starts.push(t);
            t += p.burn_time_s.unwrap_or(0.0);
            phases.push(Phase::new(p)?);
        }
        let omega_nd = params.earth_rotation_rad_s * params.scales.time_s();
        Ok(Self {
            scales: params.scales,
            atmosphere: params.atmosphere,
            wind: params.wind,
            omega_nd,
            surface_radius_m: params.surface_radius_m,
            phases,
            phase_start_s: starts,
            epsilon: 1.0,
            q_alpha_limit_pa_rad: params.q_alpha_limit_pa_rad,
        })
    }

    /// The scales.
    pub fn scales(&self) -> &Scales {
        &self.scales
    }

    /// Density continuation parameter ε (§5.4 eq. 19).
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Sets ε ∈ [0, 1] (§5.4 eq. 19: ρ̂ = ερ in the state, costate and path constraints; the
    /// pressure of the back-pressure loss is not scaled, as in `ScaledDensity`).
    pub fn set_epsilon(&mut self, epsilon: f64) -> Result<(), EndoError> {
        if !(epsilon.is_finite() && (0.0..=1.0).contains(&epsilon)) {
            return Err(EndoError::InvalidParameter {
                name: "density continuation epsilon",
                value: epsilon,
                allowed: "0 <= epsilon <= 1",
            });
        }
        self.epsilon = epsilon;
        Ok(())
    }

    /// The |qα| limit, Pa·rad.
    pub fn q_alpha_limit_pa_rad(&self) -> Option<f64> {
        self.q_alpha_limit_pa_rad
    }

    /// The phases.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// Mission time at which the first phase starts (its burn clock's zero), s.
    pub fn start_time_s(&self) -> f64 {
        self.phase_start_s[0]
    }

    /// Staging times (mission s): the ends of all phases but the last.
    pub fn staging_times_s(&self) -> Vec<f64> {
        self.phase_start_s[1..].to_vec()
    }

    /// Earth rotation in nd units (rad per time unit).
    pub fn omega_nd(&self) -> Vector3<f64> {
        self.omega_nd
    }

    /// Index of the phase active at mission time `t_s` (staging instants belong to the phase
    /// that ends there; the solver only queries interval midpoints).
    pub fn phase_index(&self, t_s: f64) -> usize {
        self.phase_start_s.iter().rposition(|&s| s < t_s).unwrap_or(0)
    }

    /// Mass (kg), throttle and phase index at mission time `t_s`.
    pub fn mass_throttle(&self, t_s: f64) -> (f64, f64, usize) {
        let i = self.phase_index(t_s);
        let (m, eta) = self.phases[i].mass_and_throttle(t_s - self.phase_start_s[i]);
        (m, eta, i)
    }

    /// Altitude over the reference sphere, m, for a nd radius.
    pub fn altitude_m(&self, r_nd: f64) -> f64 {
        r_nd * self.scales.length_m() - self.surface_radius_m
    }

    /// Environment at nd time `t_nd` and nd state (r, V) in dual type `D`.
    pub(crate) fn environment<D: DualNum<Primitive = f64> + Copy>(
        &self,
        t_nd: f64,
        r: &V3<D>,
        v: &V3<D>,
    ) -> Env<D> {
        let sc = &self.scales;
        let t_s = sc.dim_time(t_nd);
        let (m_kg, eta, ip) = self.mass_throttle(t_s);
        let phase = &self.phases[ip];
        let t_vac_n = phase.vacuum_thrust_at(t_s - self.phase_start_s[ip], eta);
        let r_norm = r.norm();
        let alt = r_norm * sc.length_m() - self.surface_radius_m;
        let alt0 = alt.re();
        let s = self.atmosphere.sample(alt0);
        let second = carries::<D>(2);
        let (rho2, p2, a2) = if second {
            let up = self.atmosphere.sample(alt0 + ALT_STEP_M);
            let dn = self.atmosphere.sample(alt0 - ALT_STEP_M);
            let d = 2.0 * ALT_STEP_M;
            (
                (up.d_density_d_alt_kg_m4 - dn.d_density_d_alt_kg_m4) / d,
                (up.d_pressure_d_alt_pa_m - dn.d_pressure_d_alt_pa_m) / d,
                (up.d_speed_of_sound_d_alt_1_s - dn.d_speed_of_sound_d_alt_1_s) / d,
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        let eps = self.epsilon;
        let rho = taylor1d(alt, eps * s.density_kg_m3, eps * s.d_density_d_alt_kg_m4, eps * rho2);
        let p = taylor1d(alt, s.pressure_pa, s.d_pressure_d_alt_pa_m, p2);
        let a_snd =
            taylor1d(alt, s.speed_of_sound_m_s, s.d_speed_of_sound_d_alt_1_s, a2) / sc.speed_m_s();
        // Wind (eq. 14): Taylor expansion around the real position, first order, plus the
        // second-order term when `D` carries second derivatives (the costate's ∂V_w/∂r makes
        // the wind's second derivatives part of the Jacobian of f). The second derivatives are
        // central differences of the analytic gradient over ±ALT_STEP_M along each axis, as
        // for the atmosphere above.
        let r0 = r.re();
        let r0_m = r0 * sc.length_m();
        let w = self.wind.wind(&r0_m);
        let g_nd = w.gradient_1_s * sc.time_s();
        let vw0 = w.velocity_m_s / sc.speed_m_s();
        let dr = r.sub(&V3::constant(&r0));
        let mut vw = V3([
            dr.0[0] * g_nd[(0, 0)] + dr.0[1] * g_nd[(0, 1)] + dr.0[2] * g_nd[(0, 2)] + vw0[0],
            dr.0[0] * g_nd[(1, 0)] + dr.0[1] * g_nd[(1, 1)] + dr.0[2] * g_nd[(1, 2)] + vw0[1],
            dr.0[0] * g_nd[(2, 0)] + dr.0[1] * g_nd[(2, 1)] + dr.0[2] * g_nd[(2, 2)] + vw0[2],
        ]);
        if second && w.gradient_1_s != Matrix3::zeros() {
            // ∂G/∂r_k in nd: (G(r0 + h e_k) − G(r0 − h e_k)) / (2h), h = ALT_STEP_M.
            let h_nd = ALT_STEP_M / sc.length_m();
            for k in 0..3 {
                let mut step = Vector3::zeros();
                step[k] = ALT_STEP_M;
                let up = self.wind.wind(&(r0_m + step)).gradient_1_s;
                let dn = self.wind.wind(&(r0_m - step)).gradient_1_s;
                let dg_nd = (up - dn) * (sc.time_s() / (2.0 * h_nd));
                // ½ Σ_j Σ_k ∂G_ij/∂r_k dr_j dr_k.
                for i in 0..3 {
                    let row =
                        dr.0[0] * dg_nd[(i, 0)] + dr.0[1] * dg_nd[(i, 1)] + dr.0[2] * dg_nd[(i, 2)];
                    vw.0[i] += row * dr.0[k] * 0.5;
                }
            }
        }
        let omega = V3::<D>::constant(&self.omega_nd);
        let vr = v.sub(&omega.cross(r)).sub(&vw);
        let vr2 = vr.dot(&vr);
        let vr_norm = vr2.sqrt();
        let s_ref = phase.params.aero.reference_area_m2();
        let kv2 = rho * vr2 * (0.5 * sc.length_m() * s_ref / m_kg);
        let thrust_n = -(p * phase.nozzle_exit_area_m2()) + t_vac_n;
        let thrust =
            if thrust_n.re() > 0.0 { thrust_n / (m_kg * sc.accel_m_s2()) } else { D::from(0.0) };
        let mach = vr_norm / a_snd;
        let q_pa = rho * vr2 * (0.5 * sc.speed_m_s() * sc.speed_m_s());
        Env { vr, vr_norm, kv2, thrust, mach, q_pa }
    }

    /// Aerodynamic coefficients of the phase active at `t_nd`, at (Mach, α) in dual type `D`
    /// (second derivatives by central differences of the analytic first derivatives, see
    /// [`crate::dual`]).
    pub(crate) fn aero<D: DualNum<Primitive = f64> + Copy>(
        &self,
        t_nd: f64,
        mach: D,
        alpha: D,
    ) -> AeroD<D> {
        self.aero_impl(t_nd, mach, alpha, carries::<D>(1))
    }

    /// (C_A, C_N) only, equal to those of [`Self::aero`]: their second-order Taylor terms
    /// vanish exactly for first-order duals, so the four extra table evaluations of the
    /// Hessian are made only when `D` carries second derivatives.
    pub(crate) fn aero_forces<D: DualNum<Primitive = f64> + Copy>(
        &self,
        t_nd: f64,
        mach: D,
        alpha: D,
    ) -> (D, D) {
        let c = self.aero_impl(t_nd, mach, alpha, carries::<D>(2));
        (c.c_a, c.c_n)
    }

    fn aero_impl<D: DualNum<Primitive = f64> + Copy>(
        &self,
        t_nd: f64,
        mach: D,
        alpha: D,
        hessian: bool,
    ) -> AeroD<D> {
        let ip = self.phase_index(self.scales.dim_time(t_nd));
        let aero = &self.phases[ip].params.aero;
        let (m0, a0) = (mach.re(), alpha.re());
        let c = aero.coefficients(m0, a0);
        let (ha, hn) = if hessian {
            let mp = aero.coefficients(m0 + MACH_STEP, a0);
            let mm = aero.coefficients((m0 - MACH_STEP).max(0.0), a0);
            let dm = m0 + MACH_STEP - (m0 - MACH_STEP).max(0.0);
            let ap = aero.coefficients(m0, a0 + ALPHA_STEP_RAD);
            let am = aero.coefficients(m0, a0 - ALPHA_STEP_RAD);
            let da = 2.0 * ALPHA_STEP_RAD;
            let ha = (
                (mp.dc_a_dmach - mm.dc_a_dmach) / dm,
                0.5 * ((mp.dc_a_dalpha - mm.dc_a_dalpha) / dm
                    + (ap.dc_a_dmach - am.dc_a_dmach) / da),
                (ap.dc_a_dalpha - am.dc_a_dalpha) / da,
            );
            let hn = (
                (mp.dc_n_dmach - mm.dc_n_dmach) / dm,
                0.5 * ((mp.dc_n_dalpha - mm.dc_n_dalpha) / dm
                    + (ap.dc_n_dmach - am.dc_n_dmach) / da),
                (ap.dc_n_dalpha - am.dc_n_dalpha) / da,
            );
            (ha, hn)
        } else {
            ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        };
        AeroD {
            c_a: taylor2d(mach, alpha, c.c_a, (c.dc_a_dmach, c.dc_a_dalpha), ha),
            c_n: taylor2d(mach, alpha, c.c_n, (c.dc_n_dmach, c.dc_n_dalpha), hn),
            c_a_alpha: taylor2d(mach, alpha, c.dc_a_dalpha, (ha.1, ha.2), (0.0, 0.0, 0.0)),
            c_n_alpha: taylor2d(mach, alpha, c.dc_n_dalpha, (hn.1, hn.2), (0.0, 0.0, 0.0)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_models::aero::{Aerodynamics, DragOnly};
    use ascent_models::propulsion::EngineParams;

    fn phase(limit: Option<f64>) -> Phase {
        let engine = Engine::new(EngineParams {
            vacuum_thrust_newton: 1.0e6,
            vacuum_isp_s: 300.0,
            nozzle_exit_area_m2: 1.0,
            throttle_min: 0.4,
            throttle_max: 1.0,
            g0_m_s2: 9.80665,
        })
        .unwrap();
        let aero =
            AeroData::new(10.0, Aerodynamics::DragOnly(DragOnly::new(0.3).unwrap())).unwrap();
        Phase::new(PhaseParams {
            engine,
            engine_count: 1,
            solids: Vec::new(),
            aero,
            initial_mass_kg: 60_000.0,
            burn_time_s: None,
            throttle: 1.0,
            acceleration_limit_m_s2: limit,
        })
        .unwrap()
    }

    /// Mass never increases, the acceleration limit holds once active, and the schedule is
    /// continuous across its switch points.
    #[test]
    fn mass_schedule_is_monotone_continuous_and_limited() {
        const A_MAX: f64 = 4.0 * 9.80665;
        let ph = phase(Some(A_MAX));
        let mut prev = f64::INFINITY;
        for i in 0..2000 {
            let tau = i as f64 * 0.25;
            let (m, eta) = ph.mass_and_throttle(tau);
            assert!(m <= prev + 1e-9, "mass increased at {tau}");
            assert!(eta * 1.0e6 / m <= A_MAX * (1.0 + 1e-12) || eta <= 0.4 + 1e-12);
            if prev.is_finite() {
                assert!((prev - m).abs() < 0.25 * 1.0e6 / (300.0 * 9.80665) * 1.0001);
            }
            prev = m;
        }
    }

    fn solid_curve() -> ThrustCurve {
        use ascent_models::propulsion::{CurveInterpolation, CurveMassFlow, ThrustCurveParams};
        ThrustCurve::new(ThrustCurveParams {
            times_s: vec![0.0, 1.0, 50.0, 100.0],
            vacuum_thrust_newton: vec![0.0, 2.0e6, 1.5e6, 0.0],
            mass_flow: CurveMassFlow::ConstantIsp { vacuum_isp_s: 260.0 },
            nozzle_exit_area_m2: 2.0,
            g0_m_s2: 9.80665,
            interpolation: CurveInterpolation::Linear,
        })
        .unwrap()
    }

    /// A solids-only phase started 20 s after the motors' ignition: thrust, exit area and mass
    /// follow the curve from that point (module doc "Solid motors").
    #[test]
    fn solid_phase_follows_its_thrust_curve() {
        let base = phase(None);
        let curve = solid_curve();
        let p = Phase::new(PhaseParams {
            engine_count: 0,
            solids: vec![SolidGroup {
                curve: curve.clone(),
                count: 2,
                time_since_ignition_s: 20.0,
            }],
            ..base.params().clone()
        })
        .unwrap();
        assert!(p.has_solids());
        assert_eq!(p.nozzle_exit_area_m2(), 4.0);
        for tau in [0.0, 5.0, 30.0, 79.9] {
            let t = 20.0 + tau;
            assert_eq!(p.vacuum_thrust_at(tau, 1.0), 2.0 * curve.vacuum_thrust_newton(t));
            let burned = 2.0
                * (curve.propellant_burned_until_kg(t) - curve.propellant_burned_until_kg(20.0));
            let (m, eta) = p.mass_and_throttle(tau);
            assert!((m - (60_000.0 - burned)).abs() < 1e-6, "tau {tau}: {m}");
            assert_eq!(eta, 1.0);
        }
    }

    /// Solids take no acceleration limit, and a phase burns something.
    #[test]
    fn solid_phase_parameters_are_validated() {
        let base = phase(None).params().clone();
        let solids =
            vec![SolidGroup { curve: solid_curve(), count: 1, time_since_ignition_s: 0.0 }];
        let limited = PhaseParams {
            solids: solids.clone(),
            acceleration_limit_m_s2: Some(30.0),
            ..base.clone()
        };
        assert!(Phase::new(limited).is_err());
        assert!(Phase::new(PhaseParams { engine_count: 0, ..base.clone() }).is_err());
        let late = vec![SolidGroup { time_since_ignition_s: -1.0, ..solids[0].clone() }];
        assert!(Phase::new(PhaseParams { solids: late, ..base }).is_err());
    }
}
