//! The public, SI-unit description of an exo-atmospheric ascent problem: initial state, mass
//! and a sequence of burn and coast arcs (§7.2–7.3, generalised from burn–coast–burn).

use crate::error::{ArcSequenceError, ExoError};
use ascent_frames::Scales;
use nalgebra::Vector3;

/// Duration of a burn arc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BurnDuration {
    /// Fixed by propellant loading and mass flow (every burn but the last, §7.3), s.
    Fixed {
        /// Burn duration, s. `> 0`.
        duration_s: f64,
    },
    /// Optimised (only the last arc).
    Free,
}

/// One arc of the exo-atmospheric trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArcSpec {
    /// A constant-thrust, constant-mass-flow burn steered along the primer vector.
    Burn {
        /// Vacuum thrust T, N. `> 0`.
        thrust_newton: f64,
        /// Mass flow ṁ = T/(g₀ I_sp), kg/s. `> 0`.
        mass_flow_kg_s: f64,
        /// Fixed or free duration.
        duration: BurnDuration,
        /// Mass dropped at the start of this burn (staging: dry mass of the previous stage), kg.
        /// `≥ 0`.
        jettison_before_kg: f64,
    },
    /// A coast of optimised duration in [0, `max_duration_s`] (§7.8 eq. 36).
    Coast {
        /// Upper bound τ_coast_max of the coast, s. `> 0`.
        max_duration_s: f64,
    },
}

/// A validated exo-atmospheric optimal ascent problem (SI, non-rotating spherical Earth), in an
/// Earth-centred inertial frame: the same frame in which the
/// [`ascent_modes::TerminalConditions`] passed to [`crate::solve`] express their north pole or
/// plane normal (ECI or the launch plumbline frame).
///
/// The body is given by its [`Scales`] (R₀ and g₀ = μ/R₀², §7.3): WGS-84's
/// (μ = 3.986004418e14 m³/s², R₀ = 6,378,137 m) unless [`ExoProblem::with_scales`] sets another.
/// The terminal conditions are non-dimensional in the same scales.
///
/// Invariants (checked by [`ExoProblem::new`]): finite inputs, |r| > 0, positive masses after
/// every jettison and every fixed burn, the last arc is the only free burn, no two coasts in a
/// row.
#[derive(Debug, Clone, PartialEq)]
pub struct ExoProblem {
    r_m: Vector3<f64>,
    v_m_s: Vector3<f64>,
    mass_kg: f64,
    arcs: Vec<ArcSpec>,
    scales: Scales,
}

fn positive(quantity: &'static str, value: f64) -> Result<f64, ExoError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ExoError::InvalidInput { quantity, value })
    }
}

impl ExoProblem {
    /// Builds and validates a problem from the initial inertial position (m), velocity (m/s),
    /// mass (kg) and arcs.
    pub fn new(
        r_m: Vector3<f64>,
        v_m_s: Vector3<f64>,
        mass_kg: f64,
        arcs: Vec<ArcSpec>,
    ) -> Result<Self, ExoError> {
        for (quantity, x) in [("r_m", &r_m), ("v_m_s", &v_m_s)] {
            if let Some(bad) = x.iter().find(|c| !c.is_finite()) {
                return Err(ExoError::InvalidInput { quantity, value: *bad });
            }
        }
        positive("|r_m|", r_m.norm())?;
        let mut mass = positive("mass_kg", mass_kg)?;
        if arcs.is_empty() {
            return Err(ExoError::InvalidArcSequence(ArcSequenceError::Empty));
        }
        let last = arcs.len() - 1;
        for (index, arc) in arcs.iter().enumerate() {
            match *arc {
                ArcSpec::Burn { thrust_newton, mass_flow_kg_s, duration, jettison_before_kg } => {
                    positive("thrust_newton", thrust_newton)?;
                    positive("mass_flow_kg_s", mass_flow_kg_s)?;
                    if !(jettison_before_kg.is_finite() && jettison_before_kg >= 0.0) {
                        return Err(ExoError::InvalidInput {
                            quantity: "jettison_before_kg",
                            value: jettison_before_kg,
                        });
                    }
                    mass -= jettison_before_kg;
                    if mass <= 0.0 {
                        return Err(ExoError::MassDepleted { arc: index, mass_kg: mass });
                    }
                    match duration {
                        BurnDuration::Fixed { duration_s } => {
                            positive("duration_s", duration_s)?;
                            mass -= mass_flow_kg_s * duration_s;
                            if mass <= 0.0 {
                                return Err(ExoError::MassDepleted { arc: index, mass_kg: mass });
                            }
                            if index == last {
                                return Err(ExoError::InvalidArcSequence(
                                    ArcSequenceError::LastNotFreeBurn,
                                ));
                            }
                        }
                        BurnDuration::Free if index != last => {
                            return Err(ExoError::InvalidArcSequence(
                                ArcSequenceError::FreeBurnNotLast { index },
                            ));
                        }
                        BurnDuration::Free => {}
                    }
                }
                ArcSpec::Coast { max_duration_s } => {
                    positive("max_duration_s", max_duration_s)?;
                    if index == last {
                        return Err(ExoError::InvalidArcSequence(
                            ArcSequenceError::LastNotFreeBurn,
                        ));
                    }
                    if index > 0 && matches!(arcs[index - 1], ArcSpec::Coast { .. }) {
                        return Err(ExoError::InvalidArcSequence(
                            ArcSequenceError::ConsecutiveCoasts { index },
                        ));
                    }
                }
            }
        }
        Ok(Self { r_m, v_m_s, mass_kg, arcs, scales: Scales::earth() })
    }

    /// The same problem about the body of `scales` (its R₀ and μ; [`ascent_frames::Earth::scales`]).
    pub fn with_scales(mut self, scales: Scales) -> Self {
        self.scales = scales;
        self
    }

    /// The non-dimensional scales of the body (§7.3).
    pub fn scales(&self) -> &Scales {
        &self.scales
    }

    /// Initial inertial position, m.
    pub fn r_m(&self) -> Vector3<f64> {
        self.r_m
    }
    /// Initial inertial velocity, m/s.
    pub fn v_m_s(&self) -> Vector3<f64> {
        self.v_m_s
    }
    /// Initial mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
    /// The arcs, in flight order.
    pub fn arcs(&self) -> &[ArcSpec] {
        &self.arcs
    }

    /// Mass at the start of every arc (after its jettison), kg.
    pub(crate) fn start_masses_kg(&self) -> Vec<f64> {
        let mut mass = self.mass_kg;
        let mut out = Vec::with_capacity(self.arcs.len());
        for arc in &self.arcs {
            if let ArcSpec::Burn { mass_flow_kg_s, duration, jettison_before_kg, .. } = *arc {
                mass -= jettison_before_kg;
                out.push(mass);
                if let BurnDuration::Fixed { duration_s } = duration {
                    mass -= mass_flow_kg_s * duration_s;
                }
            } else {
                out.push(mass);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn burn(duration: BurnDuration, jettison: f64) -> ArcSpec {
        ArcSpec::Burn {
            thrust_newton: 1e5,
            mass_flow_kg_s: 10.0,
            duration,
            jettison_before_kg: jettison,
        }
    }

    #[test]
    fn validates_sequences_and_masses() {
        let r = Vector3::new(6.5e6, 0.0, 0.0);
        let v = Vector3::new(0.0, 7.0e3, 0.0);
        let fixed = BurnDuration::Fixed { duration_s: 10.0 };
        let coast = ArcSpec::Coast { max_duration_s: 100.0 };
        assert!(ExoProblem::new(r, v, 1000.0, vec![burn(BurnDuration::Free, 0.0)]).is_ok());
        let p = ExoProblem::new(
            r,
            v,
            1000.0,
            vec![burn(fixed, 0.0), coast, burn(BurnDuration::Free, 300.0)],
        )
        .unwrap();
        assert_eq!(p.start_masses_kg(), vec![1000.0, 900.0, 600.0]);
        let err = |arcs| ExoProblem::new(r, v, 1000.0, arcs).unwrap_err();
        assert_eq!(err(vec![]), ExoError::InvalidArcSequence(ArcSequenceError::Empty));
        assert_eq!(
            err(vec![burn(fixed, 0.0)]),
            ExoError::InvalidArcSequence(ArcSequenceError::LastNotFreeBurn)
        );
        assert_eq!(
            err(vec![burn(BurnDuration::Free, 0.0), burn(BurnDuration::Free, 0.0)]),
            ExoError::InvalidArcSequence(ArcSequenceError::FreeBurnNotLast { index: 0 })
        );
        assert_eq!(
            err(vec![coast, coast, burn(BurnDuration::Free, 0.0)]),
            ExoError::InvalidArcSequence(ArcSequenceError::ConsecutiveCoasts { index: 1 })
        );
        assert!(matches!(
            err(vec![
                burn(BurnDuration::Fixed { duration_s: 200.0 }, 0.0),
                burn(BurnDuration::Free, 0.0)
            ]),
            ExoError::MassDepleted { arc: 0, .. }
        ));
        assert!(
            ExoProblem::new(Vector3::zeros(), v, 1.0, vec![burn(BurnDuration::Free, 0.0)]).is_err()
        );
        assert!(ExoProblem::new(r, v, f64::NAN, vec![burn(BurnDuration::Free, 0.0)]).is_err());
    }
}
