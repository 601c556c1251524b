//! Atmosphere models: the [`Atmosphere`] trait and its [`AtmosphereSample`], the U.S. Standard
//! Atmosphere 1976 ([`Us76`]), an [`ExponentialAtmosphere`] and the density-continuation wrapper
//! [`ScaledDensity`] of the report's §5.4 eq. (19).
//!
//! # What the guidance needs from an atmosphere
//!
//! - Density ρ(r) for the aerodynamic accelerations, report §4.4 eqs. (11)–(12).
//! - Ambient pressure for the back-pressure thrust loss ΔT(r), report §4.4 eq. (13)
//!   (data note `environment-and-vehicles.md` §4.3: `T = T_vac − p_a A_e`).
//! - The speed of sound for the Mach number of the aerodynamic coefficients C_A(Ma, α), C_N(Ma, α).
//! - The radial derivatives ρ_r = ∂ρ/∂r (report §4.7 eq. (43), the dynamic-pressure constraint) and
//!   ∂V_s/∂r (report App. A, the costate equations differentiate C_A(Ma) through Ma = V_r/V_s).
//!
//! All of them come from one call, [`Atmosphere::sample`], at the *geometric* altitude above the
//! reference surface. For a spherical Earth of radius R₀, ∂/∂r = d/dh; an oblate-Earth caller that
//! uses geodetic altitude converts with its own ∂h/∂r. Every derivative returned here is the exact
//! derivative of the returned value (the tests check it against central finite differences).
//!
//! # Sources
//!
//! - *U.S. Standard Atmosphere, 1976*, NOAA-S/T 76-1562 (NOAA, NASA, USAF, 1976): constants, the
//!   seven-layer lapse-rate model below 86 km, the M/M₀ table 80–86 km and the kinetic temperature
//!   above 86 km. Transcribed in data note `environment-and-vehicles.md` §1.1–§1.4.
//! - S. Pietrobon, *UASA2000* (sworld.com.au/steven/space/atmosphere): natural cubic spline of ln p
//!   and ln ρ through 16 USSA76 levels 86–1000 km, data note §1.5.
//! - Check values: data note §1.6 (recomputed with the USSA76 constants; published cross-checks from
//!   the COESA.jl and `rayference/ussa1976` test suites).

mod exponential;
pub(crate) mod interp;
mod scaled;
mod upper;
mod us76;

pub use exponential::ExponentialAtmosphere;
pub use scaled::ScaledDensity;
pub use us76::{
    GAMMA_AIR, M0_KG_KMOL, R_STAR_J_KMOL_K, US76_G0_M_S2, US76_MAX_ALT_M, US76_MIN_ALT_M,
    US76_R0_M, Us76, geometric_alt_m, geopotential_alt_m,
};

use std::sync::Arc;

/// Thermodynamic state of the atmosphere at one geometric altitude, with the altitude derivatives
/// the optimal-control costates need. All SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereSample {
    /// Kinetic temperature (K). For USSA76 below 80 km it equals the molecular-scale temperature.
    pub temperature_k: f64,
    /// Static pressure (Pa); the ambient pressure of the back-pressure thrust loss, eq. (13).
    pub pressure_pa: f64,
    /// Mass density ρ (kg/m³), eqs. (11)–(12).
    pub density_kg_m3: f64,
    /// Speed of sound V_s (m/s), for the Mach number.
    pub speed_of_sound_m_s: f64,
    /// dρ/dh (kg/m⁴): ρ_r of eq. (43) for a spherical Earth.
    pub d_density_d_alt_kg_m4: f64,
    /// dp/dh (Pa/m).
    pub d_pressure_d_alt_pa_m: f64,
    /// dV_s/dh (1/s): ∂V_s/∂r of the costate equations (report App. A).
    pub d_speed_of_sound_d_alt_1_s: f64,
}

/// An atmosphere model: state and altitude derivatives as a function of geometric altitude.
///
/// Implementations never panic for any finite altitude (each documents what it does outside its
/// domain of validity) and return NaN fields, without panicking, for a NaN altitude.
pub trait Atmosphere: Send + Sync {
    /// State of the atmosphere at geometric altitude `geometric_alt_m` (m) above the reference
    /// surface.
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample;
}

impl<A: Atmosphere + ?Sized> Atmosphere for &A {
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample {
        (**self).sample(geometric_alt_m)
    }
}

impl<A: Atmosphere + ?Sized> Atmosphere for Box<A> {
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample {
        (**self).sample(geometric_alt_m)
    }
}

impl<A: Atmosphere + ?Sized> Atmosphere for Arc<A> {
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample {
        (**self).sample(geometric_alt_m)
    }
}

#[cfg(test)]
pub(crate) mod test_util {
    //! Central-finite-difference checks shared by the atmosphere and dispersion tests.
    use super::{Atmosphere, AtmosphereSample};

    /// Finite-difference step (m). Truncation error of the central difference is
    /// h²·f'''/6 ≈ h²/(6 H²) relative to f' for a scale height H ≥ 5 km: 7e-9 at h = 1 m; the
    /// round-off error is ε·H/h ≈ 1e-12. Stencils must not straddle a layer kink.
    pub(crate) const FD_STEP_M: f64 = 1.0;
    /// Allowed error of d ln ρ/dh and d ln p/dh (1/m): the log-derivatives are ~1e-4 /m at the
    /// bottom and ~1e-6 /m near 1000 km; 1e-10 /m is < 1e-4 relative everywhere and far above
    /// the 7e-9 relative truncation error.
    pub(crate) const LOG_DERIVATIVE_TOL_1_M: f64 = 1e-10;
    /// Allowed error of dV_s/dh (1/s): |dV_s/dh| ≤ ~2 /s; truncation error ~1e-8 of that.
    pub(crate) const SOUND_DERIVATIVE_TOL_1_S: f64 = 1e-7;

    /// Central differences of ln ρ, ln p and V_s at `z_m`, compared with the analytic
    /// derivatives; returns a description of the first failure.
    pub(crate) fn check_derivatives<A: Atmosphere>(atm: &A, z_m: f64) -> Result<(), String> {
        let s: AtmosphereSample = atm.sample(z_m);
        let up = atm.sample(z_m + FD_STEP_M);
        let dn = atm.sample(z_m - FD_STEP_M);
        let fd_ln_rho = (up.density_kg_m3.ln() - dn.density_kg_m3.ln()) / (2.0 * FD_STEP_M);
        let an_ln_rho = s.d_density_d_alt_kg_m4 / s.density_kg_m3;
        let fd_ln_p = (up.pressure_pa.ln() - dn.pressure_pa.ln()) / (2.0 * FD_STEP_M);
        let an_ln_p = s.d_pressure_d_alt_pa_m / s.pressure_pa;
        let fd_a = (up.speed_of_sound_m_s - dn.speed_of_sound_m_s) / (2.0 * FD_STEP_M);
        let an_a = s.d_speed_of_sound_d_alt_1_s;
        if (fd_ln_rho - an_ln_rho).abs() > LOG_DERIVATIVE_TOL_1_M {
            return Err(format!("z={z_m}: dlnrho fd {fd_ln_rho:e} vs analytic {an_ln_rho:e}"));
        }
        if (fd_ln_p - an_ln_p).abs() > LOG_DERIVATIVE_TOL_1_M {
            return Err(format!("z={z_m}: dlnp fd {fd_ln_p:e} vs analytic {an_ln_p:e}"));
        }
        if (fd_a - an_a).abs() > SOUND_DERIVATIVE_TOL_1_S {
            return Err(format!("z={z_m}: da fd {fd_a:e} vs analytic {an_a:e}"));
        }
        Ok(())
    }
}
