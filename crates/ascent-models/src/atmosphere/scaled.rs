//! The density continuation of the report's §5.4 eq. (19), ρ̂ = ερ with 0 ≤ ε ≤ 1: a wrapper that
//! scales density and dρ/dh of any [`Atmosphere`] and leaves pressure, temperature and the speed
//! of sound unchanged (rationale on [`ScaledDensity`]).

use super::{Atmosphere, AtmosphereSample};
use crate::ModelError;

/// [`Atmosphere`] with density scaled by the continuation parameter ε ∈ [0, 1] (report §5.4
/// eq. (19)): ρ̂ = ερ and dρ̂/dh = ε dρ/dh; pressure, temperature and speed of sound unchanged.
///
/// Why only density: eq. (19) is a homotopy on the *aerodynamic* forces. The report substitutes ρ̂
/// "everywhere ρ appears in the state-, costate-equations, and path constraints" (§5.4): the
/// accelerations A and N of eqs. (11)–(12), their costate terms with ρ_r (App. A) and the q and qα
/// constraints (§4.7 eq. (43)). The back-pressure thrust loss ΔT(r) of eq. (13) depends on the
/// ambient *pressure*, which the report does not scale; scaling it too would also morph the
/// propulsion model along the homotopy. We keep the real pressure, so ε = 0 is "no aerodynamic
/// force, real engine" and ε = 1 is the full problem. The speed of sound is a property of the gas
/// temperature, unchanged by scaling the amount of gas, so the Mach number (and therefore
/// C_A(Ma, α), C_N(Ma, α)) is the same along the homotopy.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledDensity<A> {
    inner: A,
    epsilon: f64,
}

fn check_epsilon(epsilon: f64) -> Result<f64, ModelError> {
    const QUANTITY: &str = "density continuation parameter epsilon";
    if !epsilon.is_finite() {
        return Err(ModelError::NotFinite { quantity: QUANTITY, value: epsilon });
    }
    if !(0.0..=1.0).contains(&epsilon) {
        return Err(ModelError::OutOfRange {
            quantity: QUANTITY,
            value: epsilon,
            allowed: "0 ≤ ε ≤ 1",
        });
    }
    Ok(epsilon)
}

impl<A: Atmosphere> ScaledDensity<A> {
    /// Wraps `inner` with continuation parameter `epsilon` ∈ [0, 1].
    pub fn new(inner: A, epsilon: f64) -> Result<Self, ModelError> {
        Ok(Self { inner, epsilon: check_epsilon(epsilon)? })
    }

    /// The continuation parameter ε.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Sets ε (the report steps it by 0.1 from 0 to 1, §5.4); rejects values outside [0, 1].
    pub fn set_epsilon(&mut self, epsilon: f64) -> Result<(), ModelError> {
        self.epsilon = check_epsilon(epsilon)?;
        Ok(())
    }

    /// The unscaled atmosphere.
    pub fn inner(&self) -> &A {
        &self.inner
    }

    /// Unwraps the unscaled atmosphere.
    pub fn into_inner(self) -> A {
        self.inner
    }
}

impl<A: Atmosphere> Atmosphere for ScaledDensity<A> {
    fn sample(&self, geometric_alt_m: f64) -> AtmosphereSample {
        let s = self.inner.sample(geometric_alt_m);
        AtmosphereSample {
            density_kg_m3: self.epsilon * s.density_kg_m3,
            d_density_d_alt_kg_m4: self.epsilon * s.d_density_d_alt_kg_m4,
            ..s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::Us76;
    use crate::atmosphere::test_util::check_derivatives;

    #[test]
    fn scales_density_only() {
        let base = Us76::new();
        let mut scaled = ScaledDensity::new(&base, 0.3).unwrap();
        for z in [0.0, 12e3, 60e3, 150e3] {
            let (s, b) = (scaled.sample(z), base.sample(z));
            assert_eq!(s.density_kg_m3, 0.3 * b.density_kg_m3);
            assert_eq!(s.d_density_d_alt_kg_m4, 0.3 * b.d_density_d_alt_kg_m4);
            assert_eq!(s.pressure_pa, b.pressure_pa);
            assert_eq!(s.d_pressure_d_alt_pa_m, b.d_pressure_d_alt_pa_m);
            assert_eq!(s.speed_of_sound_m_s, b.speed_of_sound_m_s);
            assert_eq!(s.temperature_k, b.temperature_k);
            check_derivatives(&scaled, z + 123.0).unwrap();
        }
        scaled.set_epsilon(0.0).unwrap();
        assert_eq!(scaled.sample(0.0).density_kg_m3, 0.0);
        assert!(scaled.set_epsilon(1.1).is_err());
        assert!(scaled.set_epsilon(f64::NAN).is_err());
        assert_eq!(scaled.epsilon(), 0.0);
        assert!(matches!(ScaledDensity::new(&base, -0.1), Err(ModelError::OutOfRange { .. })));
        let one = ScaledDensity::new(&base, 1.0).unwrap();
        assert_eq!(one.sample(5e3), base.sample(5e3));
    }
}
