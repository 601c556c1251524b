//! # Physics checks: can the target be reached, and is a result true?
//!
//! Two questions, asked of every mission and every result before anything is called a success:
//!
//! 1. **Before flight** ([`diagnose`]): can this mission reach its target at all? Cheap,
//!    rigorous necessary conditions, each failure stated in physical terms with its numbers
//!    ([`Unreachable`]): the target lies above the surface and below escape; a launch from the
//!    pad has a launch azimuth for the target inclination (§3.2 eq. (1)), lifts off
//!    (thrust/weight > 1 and an acceleration limit above gravity); and the ideal Δv the vehicle
//!    carries is at least a **lower bound of the Δv the target needs** ([`DeltaVBudget`]).
//! 2. **After a plan or a flight** ([`check_result`]): the final mass is at least the mass of
//!    the stack with every propellant tank empty (the propellant margin is ≥ 0), the
//!    trajectory stayed above the surface, and the insertion state meets the target within
//!    [`InsertionTolerance`] ([`Violation`], [`Verdict`]).
//!
//! ## The Δv lower bound
//!
//! Point-mass gravity, thrust as the only other force (aerodynamic drag only takes energy from
//! an ascent; aerodynamic lift, which could turn the orbit plane, is neglected), any thrust
//! history. Let R_min be the lowest radius the trajectory may reach (the Earth's polar radius,
//! or the initial radius if lower), and define for a specific energy ε the speed
//! w(ε) = √(2(ε + μ/R_min)) the vehicle would have at R_min.
//!
//! - **Energy.** dε/dt = V·a_T ≤ |V| |a_T| and |V| ≤ w(ε) wherever r ≥ R_min, so
//!   dw/dt = (dε/dt)/w ≤ |a_T|: with ideal Δv D = ∫|a_T| dt, w_f ≤ w₀ + D. The target's
//!   energy ε* therefore needs D ≥ w(ε*) − w(ε₀) (the Oberth limit: every impulse applied at
//!   the lowest point at the highest speed).
//! - **Plane.** Gravity is central, so dh/dt = r × a_T and |Δh| ≤ r_max D, where
//!   r_max = μ/(−ε_max) is the apoapsis bound of the largest energy D can give,
//!   ε_max = (w₀ + D)²/2 − μ/R_min. The target fixes |h*| (= √(μp*), or r V cos γ) and its
//!   plane (inclination, and the node where the target fixes it); |Δh| is at least the distance
//!   from h₀ to that set of vectors. The smallest D with r_max(D) D ≥ |Δh|min is a second
//!   bound.
//!
//! The Δv needed is the larger of the two; the Δv available is an **upper** bound (every stage
//!   burned to empty at its vacuum effective exhaust velocity; a last stage whose propellant
//!   load the mission does not enforce is burned down to its dry mass). So "needed > available"
//!   proves the target out of reach; the converse proves nothing (gravity and drag losses,
//!   typically 1–2 km/s for a launch from the pad, come on top).

use std::fmt;

use ascent_frames::Earth;
use ascent_frames::launch::OrbitBranch;
use ascent_frames::orbit_normal_eci;
use nalgebra::Vector3;

use crate::config::{InitialState, MissionConfig, TargetSpec};
use crate::run::InsertionErrors;

/// Why a mission cannot reach its target (proven before flight).
#[derive(Debug, Clone, PartialEq)]
pub enum Unreachable {
    /// A target whose insertion point (or whole orbit) is below the surface.
    TargetBelowSurface {
        /// What is below: "insertion point", "perigee (the insertion point)", "apogee".
        what: &'static str,
        /// Its altitude above R₀, m.
        altitude_m: f64,
    },
    /// A target on an escape trajectory (specific energy ≥ 0).
    TargetEscapes {
        /// The target's specific orbital energy, J/kg.
        energy_j_kg: f64,
    },
    /// No launch azimuth from the site reaches the inclination (§3.2 eq. (1) needs
    /// i ≥ |latitude| and 180° − i ≥ |latitude|): a dog-leg ascent, which this guidance does not
    /// fly, would be needed.
    NoLaunchAzimuth {
        /// Target inclination, rad.
        inclination_rad: f64,
        /// Geocentric latitude of the site, rad.
        latitude_rad: f64,
    },
    /// Thrust below weight at lift-off.
    CannotLiftOff {
        /// Sea-level thrust / weight at lift-off: the engine and booster groups of the first
        /// stage that burn at lift-off, at the peak of their first second
        /// (`ascent_models::vehicle` summary; air-lit groups and upper stages not counted).
        thrust_to_weight: f64,
    },
    /// An axial-acceleration limit at or below gravity: the throttle law can never lift the
    /// vehicle off the pad.
    AccelerationLimitBelowGravity {
        /// The limit, m/s².
        limit_m_s2: f64,
        /// Gravity at the pad, m/s².
        gravity_m_s2: f64,
    },
    /// The vehicle's ideal Δv (an upper bound) is below the lower bound the target needs.
    NotEnoughDeltaV {
        /// Lower bound of the Δv needed, m/s.
        needed_m_s: f64,
        /// Upper bound of the Δv available, m/s.
        available_m_s: f64,
    },
}

impl fmt::Display for Unreachable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::TargetBelowSurface { what, altitude_m } => write!(
                f,
                "the target's {what} is below the surface: altitude {:.1} km",
                altitude_m / 1e3
            ),
            Self::TargetEscapes { energy_j_kg } => write!(
                f,
                "the target is an escape trajectory (specific energy {:+.3} MJ/kg ≥ 0), not an orbit",
                energy_j_kg / 1e6
            ),
            Self::NoLaunchAzimuth { inclination_rad, latitude_rad } => write!(
                f,
                "no launch azimuth reaches inclination {:.3}° from latitude {:.3}° (a direct ascent \
                 needs |latitude| ≤ i ≤ 180° − |latitude|, §3.2 eq. (1)); a dog-leg ascent is not flown",
                inclination_rad.to_degrees(),
                latitude_rad.to_degrees()
            ),
            Self::CannotLiftOff { thrust_to_weight } => write!(
                f,
                "the vehicle cannot lift off: sea-level thrust/weight at lift-off is {thrust_to_weight:.3} \
                 (the groups burning at lift-off, peak of the first 1 s; needs > 1)"
            ),
            Self::AccelerationLimitBelowGravity { limit_m_s2, gravity_m_s2 } => write!(
                f,
                "the axial-acceleration limit {:.3} g is not above gravity at the pad ({:.3} g): the \
                 throttle law cannot lift the vehicle off",
                limit_m_s2 / ascent_models::earth::G0_STANDARD_M_S2,
                gravity_m_s2 / ascent_models::earth::G0_STANDARD_M_S2
            ),
            Self::NotEnoughDeltaV { needed_m_s, available_m_s } => write!(
                f,
                "not enough Δv: the target needs at least {needed_m_s:.0} m/s (a lower bound, \
                 without gravity and drag losses), the vehicle carries at most {available_m_s:.0} m/s \
                 (short by {:.0} m/s)",
                needed_m_s - available_m_s
            ),
        }
    }
}

/// The Δv bounds of a mission (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaVBudget {
    /// The energy bound w(ε*) − w(ε₀), m/s.
    pub energy_bound_m_s: f64,
    /// The angular-momentum (plane and |h|) bound, m/s (0 when the energy bound already covers it
    /// or the target leaves h free).
    pub plane_bound_m_s: f64,
    /// The larger of the two: a lower bound of the Δv the target needs, m/s.
    pub needed_lower_bound_m_s: f64,
    /// Upper bound of the ideal Δv the vehicle carries from the initial state, m/s.
    pub available_m_s: f64,
}

/// The pre-flight diagnosis of a mission.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Diagnosis {
    /// Every proven reason the target cannot be reached (empty: none found; not a proof of
    /// feasibility).
    pub unreachable: Vec<Unreachable>,
    /// The Δv bounds (`None` when the initial state or the target does not define them).
    pub budget: Option<DeltaVBudget>,
}

impl Diagnosis {
    /// No reason found why the target cannot be reached.
    pub fn possibly_reachable(&self) -> bool {
        self.unreachable.is_empty()
    }

    /// The reasons in one sentence each, joined with "; ".
    pub fn reasons(&self) -> String {
        self.unreachable.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ")
    }
}

/// What the target fixes of the final orbit, for the bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TargetOrbit {
    energy_j_kg: Option<f64>,
    angular_momentum_m2_s: Option<f64>,
    inclination_rad: Option<f64>,
    raan_rad: Option<f64>,
}

fn target_orbit(target: &TargetSpec, earth: &Earth) -> TargetOrbit {
    let mu_m3_s2 = earth.mu_m3_s2;
    let s = target.summary(earth);
    let energy = match (s.semi_major_axis_m, s.insertion_radius_m, s.insertion_speed_m_s) {
        (_, Some(r), Some(v)) if r > 0.0 => Some(0.5 * v * v - mu_m3_s2 / r),
        (Some(a), _, _) if a != 0.0 => Some(-mu_m3_s2 / (2.0 * a)),
        _ => None,
    };
    let h = match (
        s.insertion_radius_m,
        s.insertion_speed_m_s,
        s.insertion_flight_path_angle_rad,
        s.semi_major_axis_m,
        s.eccentricity,
    ) {
        (Some(r), Some(v), Some(g), _, _) => Some(r * v * g.cos()),
        (_, _, _, Some(a), Some(e)) if a > 0.0 && e < 1.0 => {
            Some((mu_m3_s2 * a * (1.0 - e * e)).sqrt())
        }
        _ => None,
    };
    TargetOrbit {
        energy_j_kg: energy,
        angular_momentum_m2_s: h,
        inclination_rad: s.inclination_rad,
        raan_rad: s.raan_rad,
    }
}

/// w(ε) = √(2(ε + μ/R_min)), m/s (0 below the bottom of the well).
fn well_speed(energy_j_kg: f64, r_min_m: f64, mu_m3_s2: f64) -> f64 {
    (2.0 * (energy_j_kg + mu_m3_s2 / r_min_m)).max(0.0).sqrt()
}

/// Smallest |h* − h₀| over the angular-momentum vectors the target allows, m²/s.
fn min_angular_momentum_change(h0: &Vector3<f64>, t: &TargetOrbit) -> Option<f64> {
    let h_mag = t.angular_momentum_m2_s?;
    let Some(i) = t.inclination_rad else {
        // Plane free: only |h| is fixed.
        return Some((h_mag - h0.norm()).abs());
    };
    if let Some(raan) = t.raan_rad {
        return Some((orbit_normal_eci(i, raan) * h_mag - h0).norm());
    }
    // Node free: the closest vector of the cone of half-angle i about Z.
    let h_xy = h0.x.hypot(h0.y);
    Some((h_mag * i.sin() - h_xy).hypot(h_mag * i.cos() - h0.z))
}

/// The Δv bounds from an initial state (r₀, v₀, ECI) to a target (module doc).
/// No point of the surface is closer to the centre than the polar radius R₀ (1 − f).
fn delta_v_needed(
    r0: &Vector3<f64>,
    v0: &Vector3<f64>,
    target: &TargetSpec,
    earth: &Earth,
) -> Option<(f64, f64)> {
    let mu_m3_s2 = earth.mu_m3_s2;
    let t = target_orbit(target, earth);
    let r_min = earth.polar_radius_m().min(r0.norm());
    let e0 = 0.5 * v0.norm_squared() - mu_m3_s2 / r0.norm();
    let w0 = well_speed(e0, r_min, mu_m3_s2);
    let energy_bound =
        t.energy_j_kg.map_or(0.0, |e| (well_speed(e, r_min, mu_m3_s2) - w0).max(0.0));
    let plane_bound = match min_angular_momentum_change(&r0.cross(v0), &t) {
        Some(dh) if dh > 0.0 => {
            // r_max(D) D ≥ dh; r_max = μ/(−ε_max) until ε_max reaches 0 (escape: unbounded).
            let d_escape = (2.0 * mu_m3_s2 / r_min).sqrt() - w0;
            let reach = |d: f64| {
                let e_max = 0.5 * (w0 + d).powi(2) - mu_m3_s2 / r_min;
                if e_max >= 0.0 { f64::INFINITY } else { d * mu_m3_s2 / (-e_max) }
            };
            if d_escape <= 0.0 {
                0.0
            } else {
                let (mut lo, mut hi) = (0.0, d_escape);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if reach(mid) >= dh { hi = mid } else { lo = mid }
                }
                hi
            }
        }
        _ => 0.0,
    };
    Some((energy_bound, plane_bound))
}

/// Upper bound of the ideal Δv from the mission's initial mass (module doc), m/s.
pub fn delta_v_available_m_s(mission: &MissionConfig) -> f64 {
    let model = &mission.model;
    let summary = model.summary();
    let n = summary.stages.len();
    let mut total = 0.0;
    for (k, (st, ss)) in model.stages().iter().zip(&summary.stages).enumerate() {
        let c = ss.effective_exhaust_velocity_m_s;
        let m0 = if k == 0 {
            mission.initial_mass_kg.max(ss.ignition_mass_kg)
        } else {
            ss.ignition_mass_kg
        };
        let mf = if k + 1 == n && !st.propellant_limit_enforced() {
            st.dry_mass_kg() + model.mass_above_stage_kg(k)
        } else {
            ss.burnout_mass_kg
        };
        if m0 > mf && mf > 0.0 && c.is_finite() {
            total += c * (m0 / mf).ln();
        }
    }
    total
}

/// Sea-level thrust / weight at lift-off of the engines that burn at lift-off: the first
/// stage's ignition thrust (`ascent_models::vehicle::StageSummary`: the groups burning at
/// ignition, the peak of the first second, so an air-lit strap-on and a solid's 0 N at
/// ignition do not count and the upper stages never do) over the mission's lift-off weight.
fn liftoff_thrust_to_weight(mission: &MissionConfig) -> Option<f64> {
    let summary = mission.model.summary();
    let s0 = summary.stages.first()?;
    // The summary's figure is for the stage's ignition mass; the mission may override it.
    Some(s0.sea_level_thrust_to_weight * s0.ignition_mass_kg / mission.initial_mass_kg)
}

/// The pre-flight diagnosis (module doc). Never panics; a quantity it cannot form is skipped.
pub fn diagnose(mission: &MissionConfig) -> Diagnosis {
    let mut out = Diagnosis::default();
    let earth = &mission.earth.earth;
    let s = mission.target.summary(earth);
    let t = target_orbit(&mission.target, earth);
    // Target geometry.
    let at_point = |what| match what {
        "perigee" => "perigee (the insertion point)",
        "apogee" => "apogee (the insertion point)",
        _ => "insertion point",
    };
    match mission.target {
        TargetSpec::Mode43 { .. } | TargetSpec::Mode51 { .. } => {
            if let Some(h) = s.perigee_altitude_m.filter(|h| *h <= 0.0) {
                out.unreachable.push(Unreachable::TargetBelowSurface {
                    what: at_point("perigee"),
                    altitude_m: h,
                });
            }
        }
        TargetSpec::Mode44 { .. } => {
            if let Some(h) = s.apogee_altitude_m.filter(|h| *h <= 0.0) {
                out.unreachable.push(Unreachable::TargetBelowSurface {
                    what: at_point("apogee"),
                    altitude_m: h,
                });
            }
        }
        _ => {
            if let Some(r) = s.insertion_radius_m.filter(|r| *r <= earth.equatorial_radius_m) {
                out.unreachable.push(Unreachable::TargetBelowSurface {
                    what: at_point("insertion"),
                    altitude_m: r - earth.equatorial_radius_m,
                });
            } else if let Some(h) = s.apogee_altitude_m.filter(|h| *h <= 0.0) {
                out.unreachable.push(Unreachable::TargetBelowSurface {
                    what: "whole orbit (apogee)",
                    altitude_m: h,
                });
            }
        }
    }
    if let Some(e) = t.energy_j_kg.filter(|e| *e >= 0.0) {
        out.unreachable.push(Unreachable::TargetEscapes { energy_j_kg: e });
    }
    // Lift-off from the pad.
    if let InitialState::OnPad { .. } = mission.initial_state {
        if let Some(i) = s.inclination_rad {
            let lat = mission.site.site.geocentric_latitude_rad();
            let branch = OrbitBranch::Ascending;
            if mission.site.site.launch_azimuth_rad(i, branch).is_err() {
                out.unreachable
                    .push(Unreachable::NoLaunchAzimuth { inclination_rad: i, latitude_rad: lat });
            }
        }
        if let Some(tw) = liftoff_thrust_to_weight(mission).filter(|tw| *tw <= 1.0) {
            out.unreachable.push(Unreachable::CannotLiftOff { thrust_to_weight: tw });
        }
        let r = mission.site.site.radius_m();
        let g = earth.mu_m3_s2 / (r * r);
        if let Some(a) = mission.constraints.axial_accel_max_m_s2.filter(|a| *a <= g) {
            out.unreachable.push(Unreachable::AccelerationLimitBelowGravity {
                limit_m_s2: a,
                gravity_m_s2: g,
            });
        }
    }
    // Δv.
    if let Ok((state, _)) = mission.initial_eci_state()
        && let Some((energy, plane)) =
            delta_v_needed(&state.r_m, &state.v_m_s, &mission.target, earth)
    {
        let available = delta_v_available_m_s(mission);
        let needed = energy.max(plane);
        out.budget = Some(DeltaVBudget {
            energy_bound_m_s: energy,
            plane_bound_m_s: plane,
            needed_lower_bound_m_s: needed,
            available_m_s: available,
        });
        if needed > available {
            out.unreachable.push(Unreachable::NotEnoughDeltaV {
                needed_m_s: needed,
                available_m_s: available,
            });
        }
    }
    out
}

/// How close to the target an insertion must be to count as reaching it. Generous against the
/// guidance's accuracy (millimetres and mm/s in the V&V, `docs/vv`): a miss beyond these is a
/// different orbit, not a guidance error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsertionTolerance {
    /// |Δr|, m.
    pub radius_m: f64,
    /// |ΔV|, m/s.
    pub speed_m_s: f64,
    /// |Δγ|, rad.
    pub flight_path_angle_rad: f64,
    /// |Δa|, m.
    pub semi_major_axis_m: f64,
    /// |Δe|.
    pub eccentricity: f64,
    /// |Δi|, |ΔΩ|, rad.
    pub angle_rad: f64,
    /// |Δω|, rad (ill-defined for near-circular orbits, hence looser).
    pub arg_perigee_rad: f64,
}

impl InsertionTolerance {
    /// 100 m, 0.5 m/s, 0.02°, 1 km, 2·10⁻⁴, 0.02°, 1°.
    pub fn standard() -> Self {
        Self {
            radius_m: 100.0,
            speed_m_s: 0.5,
            flight_path_angle_rad: 0.02_f64.to_radians(),
            semi_major_axis_m: 1000.0,
            eccentricity: 2e-4,
            angle_rad: 0.02_f64.to_radians(),
            arg_perigee_rad: 1.0_f64.to_radians(),
        }
    }
}

/// A physics check that a result fails.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// The final mass is below the mass of the stack with every propellant tank empty.
    BelowEmptyMass {
        /// Final mass, kg.
        final_mass_kg: f64,
        /// Mass with every tank empty, kg.
        empty_mass_kg: f64,
    },
    /// The trajectory went below the surface.
    BelowSurface {
        /// Lowest altitude above the ellipsoid, m.
        altitude_m: f64,
        /// When, s since lift-off.
        t_s: f64,
    },
    /// The insertion misses the target by more than the tolerance.
    TargetMissed {
        /// Which quantity ("r", "V", "γ", "a", "e", "i", "Ω", "ω").
        quantity: &'static str,
        /// The miss in display units.
        error: f64,
        /// The tolerance in the same units.
        tolerance: f64,
        /// The display unit.
        unit: &'static str,
    },
    /// The flight ended without insertion.
    NotInserted {
        /// Why, in words.
        why: String,
        /// When, s since lift-off.
        t_s: f64,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BelowEmptyMass { final_mass_kg, empty_mass_kg } => write!(
                f,
                "not enough propellant: the final mass {final_mass_kg:.1} kg is below the {empty_mass_kg:.1} kg \
                 of the stack with every tank empty (short by {:.1} kg of propellant)",
                empty_mass_kg - final_mass_kg
            ),
            Self::BelowSurface { altitude_m, t_s } => write!(
                f,
                "the trajectory goes below the surface: altitude {:.1} km at t = {t_s:.1} s",
                altitude_m / 1e3
            ),
            Self::TargetMissed { quantity, error, tolerance, unit } => write!(
                f,
                "the insertion misses the target: Δ{quantity} = {error:+.4}{unit} (tolerance ±{tolerance}{unit})"
            ),
            Self::NotInserted { why, t_s } => {
                write!(f, "the vehicle did not reach orbit: {why} at t = {t_s:.1} s")
            }
        }
    }
}

/// The physics verdict on a result.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// Every failed check (empty: the result is physically valid).
    pub violations: Vec<Violation>,
    /// Propellant left at the end: final mass − mass with every tank empty, kg (negative: the
    /// result needs more propellant than the vehicle carries).
    pub propellant_margin_kg: f64,
    /// Mass of the stack with every tank empty at the end, kg.
    pub empty_mass_kg: f64,
}

impl Verdict {
    /// A placeholder before the checks run (one "not checked" violation, so it never reads as
    /// feasible).
    pub fn unchecked() -> Self {
        Self {
            violations: vec![Violation::NotInserted { why: "not checked".into(), t_s: f64::NAN }],
            propellant_margin_kg: f64::NAN,
            empty_mass_kg: f64::NAN,
        }
    }

    /// Every check passed.
    pub fn feasible(&self) -> bool {
        self.violations.is_empty()
    }

    /// The first violation, in words (`None` when feasible).
    pub fn reason(&self) -> Option<String> {
        self.violations.first().map(ToString::to_string)
    }
}

/// Mass of the stack with every propellant tank empty while stage `stage_index` burns: its dry
/// mass and everything above it with the upper stages' propellant (still loaded), kg; for the
/// burning stage its jettisons and booster inert masses are counted as already dropped (so the
/// check never rejects a valid result).
pub fn empty_mass_kg(mission: &MissionConfig, stage_index: usize) -> f64 {
    let model = &mission.model;
    let k = stage_index.min(model.stages().len().saturating_sub(1));
    model.stages().get(k).map_or(0.0, |s| s.dry_mass_kg()) + model.mass_above_stage_kg(k)
}

/// What [`check_result`] is given of a result.
#[derive(Debug, Clone, Copy)]
pub struct ResultFacts<'a> {
    /// Stage burning at the end.
    pub stage_index: usize,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// Lowest altitude above the ellipsoid and when, (m, s).
    pub lowest_altitude: Option<(f64, f64)>,
    /// The insertion errors against the target (`None`: not inserted, the miss is not checked).
    pub insertion_error: Option<&'a InsertionErrors>,
}

/// Lowest point of a trajectory above the surface: altitude above `earth`'s ellipsoid of ECI
/// positions (the ellipsoid is symmetric about the Earth's axis, ECI Z, so no Earth rotation
/// is needed), with its time.
pub fn lowest_altitude<I>(samples: I, earth: &Earth) -> Option<(f64, f64)>
where
    I: IntoIterator<Item = (f64, Vector3<f64>)>,
{
    samples
        .into_iter()
        .filter_map(|(t, r)| earth.geodetic_altitude_m(&r).ok().map(|h| (h, t)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// Lowest altitude at which a point on the trajectory still counts as "above the surface", m:
/// a pad below the ellipsoid (KSC is a few metres above it, some sites are below) and the
/// geodesy's rounding are allowed for.
pub const SURFACE_TOLERANCE_M: f64 = -100.0;

/// Checks a result against physics (module doc).
pub fn check_result(
    mission: &MissionConfig,
    facts: &ResultFacts<'_>,
    tolerance: &InsertionTolerance,
) -> Verdict {
    let empty = empty_mass_kg(mission, facts.stage_index);
    let margin = facts.final_mass_kg - empty;
    let mut violations = Vec::new();
    // NaN (a non-finite mass) fails too.
    if margin.is_nan() || margin < -1e-6 {
        violations.push(Violation::BelowEmptyMass {
            final_mass_kg: facts.final_mass_kg,
            empty_mass_kg: empty,
        });
    }
    if let Some((h, t)) = facts.lowest_altitude
        && h < SURFACE_TOLERANCE_M
    {
        violations.push(Violation::BelowSurface { altitude_m: h, t_s: t });
    }
    if let Some(err) = facts.insertion_error {
        let deg = 1.0_f64.to_degrees();
        let checks: [(&'static str, Option<f64>, f64, f64, &'static str); 8] = [
            ("r", err.dr_m, tolerance.radius_m, 1.0, " m"),
            ("V", err.dv_m_s, tolerance.speed_m_s, 1.0, " m/s"),
            ("γ", err.dfpa_rad, tolerance.flight_path_angle_rad, deg, "°"),
            ("a", err.da_m, tolerance.semi_major_axis_m, 1.0, " m"),
            ("e", err.de, tolerance.eccentricity, 1.0, ""),
            ("i", err.di_rad, tolerance.angle_rad, deg, "°"),
            ("Ω", err.draan_rad, tolerance.angle_rad, deg, "°"),
            ("ω", err.dargp_rad, tolerance.arg_perigee_rad, deg, "°"),
        ];
        for (quantity, e, tol, scale, unit) in checks {
            if let Some(e) = e
                && (e.is_nan() || e.abs() > tol)
            {
                violations.push(Violation::TargetMissed {
                    quantity,
                    error: e * scale,
                    tolerance: tol * scale,
                    unit,
                });
            }
        }
    }
    Verdict { violations, propellant_margin_kg: margin, empty_mass_kg: empty }
}

#[cfg(test)]
mod tests;
