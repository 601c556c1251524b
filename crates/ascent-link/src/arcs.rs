//! The exo arcs that continue an endo model after the junction τ₁: the rest of the phase
//! burning at τ₁ and every later phase, with the staging drops as jettisons (§7.3 burn arcs,
//! §10 step 2).

use crate::error::LinkError;
use ascent_endo::EndoModel;
use ascent_exo::{ArcSpec, BurnDuration};

/// Burn remainders shorter than this (s) are dropped: τ₁ on a staging instant.
const MIN_REMAINING_S: f64 = 1e-9;

/// The burn arcs after τ₁ (`tau1_s`, mission time) of `model`'s phases: the phase active at τ₁
/// for its remaining burn time (a staging instant belongs to the phase that ends there, so
/// τ₁ = staging starts with the next phase), each later phase with the mass dropped at its
/// start as `jettison_before_kg`; a phase without a burn time (the last) is the free final burn.
/// Thrust and mass flow are the vacuum values at the phase's prescribed throttle. The mass at
/// τ₁ to start the exo problem with is `model.mass_throttle(tau1_s).0`.
///
/// # Errors
/// [`LinkError::Unsupported`] for a phase after τ₁ the exo model cannot represent: an
/// acceleration limit (a throttled schedule; the endo phases' engines are liquid, constant
/// thrust at a given throttle, as the exo burns).
pub fn exo_arcs_after(model: &EndoModel, tau1_s: f64) -> Result<Vec<ArcSpec>, LinkError> {
    let phases = model.phases();
    let first = model.phase_index(tau1_s);
    let mut starts = vec![model.start_time_s()];
    starts.extend(model.staging_times_s());
    let mut arcs = Vec::new();
    for (j, phase) in phases.iter().enumerate().skip(first) {
        let p = phase.params();
        if phase.has_solids() {
            return Err(LinkError::Unsupported {
                phase: j,
                what: "solid motors (the exo burns are constant-thrust)",
            });
        }
        if p.acceleration_limit_m_s2.is_some() {
            return Err(LinkError::Unsupported {
                phase: j,
                what: "an acceleration limit (the exo burns are full-thrust)",
            });
        }
        let duration = match p.burn_time_s {
            Some(burn_s) => {
                let remaining = starts[j] + burn_s - tau1_s.max(starts[j]);
                if remaining <= MIN_REMAINING_S {
                    continue;
                }
                BurnDuration::Fixed { duration_s: remaining }
            }
            None => BurnDuration::Free,
        };
        let jettison_before_kg = if j > first || starts[j] >= tau1_s {
            (model.mass_throttle(starts[j]).0 - p.initial_mass_kg).max(0.0)
        } else {
            0.0
        };
        let thrust_newton = phase.vacuum_thrust_newton() * p.throttle;
        let mass_flow_kg_s = p.engine.mass_flow_kg_s(p.throttle) * f64::from(p.engine_count);
        arcs.push(ArcSpec::Burn { thrust_newton, mass_flow_kg_s, duration, jettison_before_kg });
    }
    Ok(arcs)
}
