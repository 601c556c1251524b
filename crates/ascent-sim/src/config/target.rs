//! The target of a mission: the [`TargetDto`] file form and the validated [`TargetSpec`] — the
//! exo insertion modes of report §9 (31, 41, 43, 44, 46, 51), the endo four- and
//! five-constraint forms of §6.1, and a general element-targeting form.
//!
//! Altitudes in target blocks are above the spherical reference radius R₀ of the report's
//! non-dimensionalisation (§4.4) — the mission Earth's equatorial radius, 6,378,137 m on
//! WGS-84 — so r = R₀ + altitude; derived orbit quantities use the mission Earth's μ.

use serde::Deserialize;

use ascent_frames::Earth;

use super::error::ConfigError;
use super::source::{Source, join};

/// Lowest accepted perigee altitude, m: suborbital insertion orbits are allowed (Ares I inserts
/// into a −11 × 100 nm orbit, Table 18), but not perigees deep inside the Earth.
pub const MIN_PERIGEE_ALT_M: f64 = -500_000.0;

/// Highest accepted target altitude, m (well beyond any launch-vehicle insertion).
pub const MAX_TARGET_ALT_M: f64 = 100_000_000.0;

/// The target block as written (`target: Mode43(perigee_altitude_m: 1000000.0, …)`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TargetDto {
    /// §9.1 Mode 31: a, e, i; insertion point free (γ_f free).
    Mode31 {
        /// Perigee altitude above R₀, m.
        perigee_altitude_m: f64,
        /// Eccentricity, 0 ≤ e < 1.
        eccentricity: f64,
        /// Inclination, deg.
        inclination_deg: f64,
    },
    /// §9.2 Mode 41: a, e, i, Ω; insertion point free.
    Mode41 {
        /// Perigee altitude above R₀, m.
        perigee_altitude_m: f64,
        /// Eccentricity.
        eccentricity: f64,
        /// Inclination, deg.
        inclination_deg: f64,
        /// Right ascension of the ascending node in ECI, deg.
        raan_deg: f64,
    },
    /// §9.3 Mode 43: a, e, i with insertion at perigee (γ_f = 0).
    Mode43 {
        /// Perigee altitude above R₀, m.
        perigee_altitude_m: f64,
        /// Eccentricity.
        eccentricity: f64,
        /// Inclination, deg.
        inclination_deg: f64,
    },
    /// §9.3 Mode 44: a, e, i with insertion at apogee (γ_f = 0).
    Mode44 {
        /// Apogee altitude above R₀, m.
        apogee_altitude_m: f64,
        /// Eccentricity.
        eccentricity: f64,
        /// Inclination, deg.
        inclination_deg: f64,
    },
    /// §9.4 Mode 46: r, V, i, γ at insertion.
    Mode46 {
        /// Insertion altitude above R₀, m.
        altitude_m: f64,
        /// Inertial speed, m/s.
        speed_m_s: f64,
        /// Inclination, deg.
        inclination_deg: f64,
        /// Inertial flight-path angle, deg.
        flight_path_angle_deg: f64,
    },
    /// §9.5 Mode 51: a, e, i, Ω with insertion at perigee.
    Mode51 {
        /// Perigee altitude above R₀, m.
        perigee_altitude_m: f64,
        /// Eccentricity.
        eccentricity: f64,
        /// Inclination, deg.
        inclination_deg: f64,
        /// Right ascension of the ascending node, deg.
        raan_deg: f64,
    },
    /// §6.1 four-constraint problem: r, V, i, γ (eqs. (2)–(4) with V by the final time).
    EndoFour {
        /// Insertion altitude above R₀, m.
        altitude_m: f64,
        /// Inertial speed, m/s; default: circular speed √(μ/r) (only with γ = 0).
        #[serde(default)]
        speed_m_s: Option<f64>,
        /// Inclination, deg.
        inclination_deg: f64,
        /// Inertial flight-path angle, deg (default 0).
        #[serde(default)]
        flight_path_angle_deg: f64,
    },
    /// §6.1 five-constraint problem: r, V, i, Ω with γ = 0 (eqs. (10)–(13)).
    EndoFive {
        /// Insertion altitude above R₀, m.
        altitude_m: f64,
        /// Inertial speed, m/s; default circular speed.
        #[serde(default)]
        speed_m_s: Option<f64>,
        /// Inclination, deg.
        inclination_deg: f64,
        /// Right ascension of the ascending node, deg.
        raan_deg: f64,
    },
    /// Any non-degenerate subset of {a, e, i, Ω, ω, r, V, γ}.
    Elements {
        /// Semi-major axis, m.
        #[serde(default)]
        semi_major_axis_m: Option<f64>,
        /// Eccentricity.
        #[serde(default)]
        eccentricity: Option<f64>,
        /// Inclination, deg.
        #[serde(default)]
        inclination_deg: Option<f64>,
        /// Right ascension of the ascending node, deg.
        #[serde(default)]
        raan_deg: Option<f64>,
        /// Argument of perigee, deg.
        #[serde(default)]
        arg_perigee_deg: Option<f64>,
        /// Insertion radius (from the Earth's centre), m.
        #[serde(default)]
        radius_m: Option<f64>,
        /// Inertial speed at insertion, m/s.
        #[serde(default)]
        speed_m_s: Option<f64>,
        /// Inertial flight-path angle at insertion, deg.
        #[serde(default)]
        flight_path_angle_deg: Option<f64>,
    },
}

/// A general element target: each `Some` is one terminal constraint.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementTargets {
    /// a, m.
    pub semi_major_axis_m: Option<f64>,
    /// e.
    pub eccentricity: Option<f64>,
    /// i, rad.
    pub inclination_rad: Option<f64>,
    /// Ω, rad.
    pub raan_rad: Option<f64>,
    /// ω, rad.
    pub arg_perigee_rad: Option<f64>,
    /// r, m.
    pub radius_m: Option<f64>,
    /// V, m/s.
    pub speed_m_s: Option<f64>,
    /// γ, rad.
    pub flight_path_angle_rad: Option<f64>,
}

impl ElementTargets {
    /// Number of constraints (the `Some` fields).
    pub fn count(&self) -> usize {
        [
            self.semi_major_axis_m,
            self.eccentricity,
            self.inclination_rad,
            self.raan_rad,
            self.arg_perigee_rad,
            self.radius_m,
            self.speed_m_s,
            self.flight_path_angle_rad,
        ]
        .iter()
        .filter(|x| x.is_some())
        .count()
    }
}

/// A validated target (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum TargetSpec {
    /// Mode 31 (§9.1).
    Mode31 {
        /// a, m.
        semi_major_axis_m: f64,
        /// e.
        eccentricity: f64,
        /// i, rad.
        inclination_rad: f64,
    },
    /// Mode 41 (§9.2).
    Mode41 {
        /// a, m.
        semi_major_axis_m: f64,
        /// e.
        eccentricity: f64,
        /// i, rad.
        inclination_rad: f64,
        /// Ω, rad.
        raan_rad: f64,
    },
    /// Mode 43 (§9.3): perigee insertion.
    Mode43 {
        /// a, m.
        semi_major_axis_m: f64,
        /// e.
        eccentricity: f64,
        /// i, rad.
        inclination_rad: f64,
    },
    /// Mode 44 (§9.3): apogee insertion.
    Mode44 {
        /// a, m.
        semi_major_axis_m: f64,
        /// e.
        eccentricity: f64,
        /// i, rad.
        inclination_rad: f64,
    },
    /// Mode 46 (§9.4).
    Mode46 {
        /// r_f, m.
        radius_m: f64,
        /// V_f, m/s.
        speed_m_s: f64,
        /// i, rad.
        inclination_rad: f64,
        /// γ_f, rad.
        flight_path_angle_rad: f64,
    },
    /// Mode 51 (§9.5): perigee insertion in a fixed plane.
    Mode51 {
        /// a, m.
        semi_major_axis_m: f64,
        /// e.
        eccentricity: f64,
        /// i, rad.
        inclination_rad: f64,
        /// Ω, rad.
        raan_rad: f64,
    },
    /// §6.1 four-constraint endo problem.
    EndoFour {
        /// r_f, m.
        radius_m: f64,
        /// V_f, m/s.
        speed_m_s: f64,
        /// i, rad.
        inclination_rad: f64,
        /// γ_f, rad.
        flight_path_angle_rad: f64,
    },
    /// §6.1 five-constraint endo problem (γ_f = 0).
    EndoFive {
        /// r_f, m.
        radius_m: f64,
        /// V_f, m/s.
        speed_m_s: f64,
        /// i, rad.
        inclination_rad: f64,
        /// Ω, rad.
        raan_rad: f64,
    },
    /// General element targeting.
    Elements(ElementTargets),
}

/// Target orbit and insertion quantities derived for display (`None` where the target leaves
/// them free).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TargetSummary {
    /// a, m.
    pub semi_major_axis_m: Option<f64>,
    /// e.
    pub eccentricity: Option<f64>,
    /// i, rad.
    pub inclination_rad: Option<f64>,
    /// Ω, rad.
    pub raan_rad: Option<f64>,
    /// Perigee altitude above R₀, m.
    pub perigee_altitude_m: Option<f64>,
    /// Apogee altitude above R₀, m.
    pub apogee_altitude_m: Option<f64>,
    /// Insertion radius, m.
    pub insertion_radius_m: Option<f64>,
    /// Insertion speed, m/s.
    pub insertion_speed_m_s: Option<f64>,
    /// Insertion flight-path angle, rad.
    pub insertion_flight_path_angle_rad: Option<f64>,
}

impl TargetSpec {
    /// The report's mode number, or a name for the non-numbered forms.
    pub fn mode_name(&self) -> &'static str {
        match self {
            TargetSpec::Mode31 { .. } => "Mode 31 (a, e, i; free insertion point)",
            TargetSpec::Mode41 { .. } => "Mode 41 (a, e, i, RAAN; free insertion point)",
            TargetSpec::Mode43 { .. } => "Mode 43 (a, e, i; insertion at perigee)",
            TargetSpec::Mode44 { .. } => "Mode 44 (a, e, i; insertion at apogee)",
            TargetSpec::Mode46 { .. } => "Mode 46 (r, V, i, gamma)",
            TargetSpec::Mode51 { .. } => "Mode 51 (a, e, i, RAAN; insertion at perigee)",
            TargetSpec::EndoFour { .. } => "endo four-constraint (r, V, i, gamma; §6.1)",
            TargetSpec::EndoFive { .. } => "endo five-constraint (r, V, i, RAAN, gamma = 0; §6.1)",
            TargetSpec::Elements(_) => "element targeting",
        }
    }

    /// Number of orbital insertion constraints (the first digit of the mode number, §9.1).
    pub fn n_constraints(&self) -> usize {
        match self {
            TargetSpec::Mode31 { .. } => 3,
            TargetSpec::Mode41 { .. }
            | TargetSpec::Mode43 { .. }
            | TargetSpec::Mode44 { .. }
            | TargetSpec::Mode46 { .. }
            | TargetSpec::EndoFour { .. } => 4,
            TargetSpec::Mode51 { .. } | TargetSpec::EndoFive { .. } => 5,
            TargetSpec::Elements(e) => e.count(),
        }
    }

    /// Inclination, rad, when the target constrains it.
    pub fn inclination_rad(&self) -> Option<f64> {
        match *self {
            TargetSpec::Mode31 { inclination_rad, .. }
            | TargetSpec::Mode41 { inclination_rad, .. }
            | TargetSpec::Mode43 { inclination_rad, .. }
            | TargetSpec::Mode44 { inclination_rad, .. }
            | TargetSpec::Mode46 { inclination_rad, .. }
            | TargetSpec::Mode51 { inclination_rad, .. }
            | TargetSpec::EndoFour { inclination_rad, .. }
            | TargetSpec::EndoFive { inclination_rad, .. } => Some(inclination_rad),
            TargetSpec::Elements(e) => e.inclination_rad,
        }
    }

    /// Orbit and insertion quantities for display: §9 eqs. (23)–(26) for perigee/apogee
    /// insertion; vis-viva a = 1/(2/r − V²/μ) and e = √(1 − h²/(μa)), h = rV cos γ, for the
    /// (r, V, γ) forms.
    pub fn summary(&self, earth: &Earth) -> TargetSummary {
        let (r0, mu) = (earth.equatorial_radius_m, earth.mu_m3_s2);
        let mut s =
            TargetSummary { inclination_rad: self.inclination_rad(), ..TargetSummary::default() };
        let set_orbit = |s: &mut TargetSummary, a: f64, e: f64| {
            s.semi_major_axis_m = Some(a);
            s.eccentricity = Some(e);
            s.perigee_altitude_m = Some(a * (1.0 - e) - r0);
            s.apogee_altitude_m = Some(a * (1.0 + e) - r0);
        };
        let set_rvg = |s: &mut TargetSummary, r: f64, v: f64, g: f64| {
            s.insertion_radius_m = Some(r);
            s.insertion_speed_m_s = Some(v);
            s.insertion_flight_path_angle_rad = Some(g);
        };
        match *self {
            TargetSpec::Mode31 { semi_major_axis_m: a, eccentricity: e, .. } => {
                set_orbit(&mut s, a, e)
            }
            TargetSpec::Mode41 { semi_major_axis_m: a, eccentricity: e, raan_rad, .. } => {
                set_orbit(&mut s, a, e);
                s.raan_rad = Some(raan_rad);
            }
            TargetSpec::Mode43 { semi_major_axis_m: a, eccentricity: e, .. } => {
                set_orbit(&mut s, a, e);
                let (r, v) = perigee(a, e, mu);
                set_rvg(&mut s, r, v, 0.0);
            }
            TargetSpec::Mode44 { semi_major_axis_m: a, eccentricity: e, .. } => {
                set_orbit(&mut s, a, e);
                let r = a * (1.0 + e);
                let v = (mu * (1.0 - e) / r).sqrt();
                set_rvg(&mut s, r, v, 0.0);
            }
            TargetSpec::Mode51 { semi_major_axis_m: a, eccentricity: e, raan_rad, .. } => {
                set_orbit(&mut s, a, e);
                s.raan_rad = Some(raan_rad);
                let (r, v) = perigee(a, e, mu);
                set_rvg(&mut s, r, v, 0.0);
            }
            TargetSpec::Mode46 { radius_m: r, speed_m_s: v, flight_path_angle_rad: g, .. }
            | TargetSpec::EndoFour {
                radius_m: r, speed_m_s: v, flight_path_angle_rad: g, ..
            } => {
                set_rvg(&mut s, r, v, g);
                if let Some((a, e)) = orbit_from_rvg(r, v, g, mu) {
                    set_orbit(&mut s, a, e);
                }
            }
            TargetSpec::EndoFive { radius_m: r, speed_m_s: v, raan_rad, .. } => {
                set_rvg(&mut s, r, v, 0.0);
                s.raan_rad = Some(raan_rad);
                if let Some((a, e)) = orbit_from_rvg(r, v, 0.0, mu) {
                    set_orbit(&mut s, a, e);
                }
            }
            TargetSpec::Elements(t) => {
                s.semi_major_axis_m = t.semi_major_axis_m;
                s.eccentricity = t.eccentricity;
                s.raan_rad = t.raan_rad;
                if let (Some(a), Some(e)) = (t.semi_major_axis_m, t.eccentricity) {
                    set_orbit(&mut s, a, e);
                }
                s.insertion_radius_m = t.radius_m;
                s.insertion_speed_m_s = t.speed_m_s;
                s.insertion_flight_path_angle_rad = t.flight_path_angle_rad;
            }
        }
        s
    }
}

/// Perigee radius and speed, §9 eqs. (23)–(24) in SI: r = a(1 − e), V = √(μ(1 + e)/r).
fn perigee(a: f64, e: f64, mu_m3_s2: f64) -> (f64, f64) {
    let r = a * (1.0 - e);
    (r, (mu_m3_s2 * (1.0 + e) / r).sqrt())
}

/// (a, e) of the orbit through (r, V, γ) about a body of `mu_m3_s2` when it is bound.
pub fn orbit_from_rvg(r: f64, v: f64, gamma_rad: f64, mu_m3_s2: f64) -> Option<(f64, f64)> {
    let inv_a = 2.0 / r - v * v / mu_m3_s2;
    if inv_a <= 0.0 {
        return None;
    }
    let a = 1.0 / inv_a;
    let h = r * v * gamma_rad.cos();
    let e2 = 1.0 - h * h / (mu_m3_s2 * a);
    Some((a, e2.max(0.0).sqrt()))
}

/// Validates the target block at `at` (normally `"target"`).
pub fn target_from_dto(
    src: &Source,
    at: &str,
    dto: &TargetDto,
    earth: &Earth,
    defaults: &mut Vec<String>,
) -> Result<TargetSpec, ConfigError> {
    let (r0, mu) = (earth.equatorial_radius_m, earth.mu_m3_s2);
    let f = |name: &str| join(at, name);
    let incl = |v: f64| -> Result<f64, ConfigError> {
        Ok(src.within(&f("inclination_deg"), v, 0.0, 180.0, " deg")?.to_radians())
    };
    let raan = |v: f64| -> Result<f64, ConfigError> {
        Ok(src.within(&f("raan_deg"), v, -360.0, 360.0, " deg")?.to_radians())
    };
    let ecc = |v: f64| src.within(&f("eccentricity"), v, 0.0, 0.99, "");
    let sma_from_perigee = |hp: f64, e: f64| -> Result<f64, ConfigError> {
        let hp =
            src.within(&f("perigee_altitude_m"), hp, MIN_PERIGEE_ALT_M, MAX_TARGET_ALT_M, " m")?;
        Ok((r0 + hp) / (1.0 - e))
    };
    let radius = |h: f64| -> Result<f64, ConfigError> {
        Ok(r0 + src.within(&f("altitude_m"), h, 0.0, MAX_TARGET_ALT_M, " m")?)
    };
    let gamma = |g: f64| -> Result<f64, ConfigError> {
        Ok(src.strictly_within(&f("flight_path_angle_deg"), g, -90.0, 90.0, " deg")?.to_radians())
    };
    let speed = |v: f64, r: f64| -> Result<f64, ConfigError> {
        let v_esc = (2.0 * mu / r).sqrt();
        if v.is_finite() && v > 0.0 && v < v_esc {
            Ok(v)
        } else {
            Err(src.invalid(
                &f("speed_m_s"),
                v,
                format!("> 0 and below escape speed {v_esc:.1} m/s at that radius"),
            ))
        }
    };
    let endo_speed = |v: Option<f64>, r: f64, g: f64, defaults: &mut Vec<String>| match v {
        Some(v) => speed(v, r),
        None if g == 0.0 => {
            let vc = (mu / r).sqrt();
            defaults
                .push(format!("{at}.speed_m_s = {vc:.3} (circular speed at the target radius)"));
            Ok(vc)
        }
        None => Err(src.invalid(
            &f("speed_m_s"),
            "None",
            "a speed (the circular default needs flight_path_angle_deg = 0)",
        )),
    };
    Ok(match *dto {
        TargetDto::Mode31 { perigee_altitude_m, eccentricity, inclination_deg } => {
            let e = ecc(eccentricity)?;
            TargetSpec::Mode31 {
                semi_major_axis_m: sma_from_perigee(perigee_altitude_m, e)?,
                eccentricity: e,
                inclination_rad: incl(inclination_deg)?,
            }
        }
        TargetDto::Mode41 { perigee_altitude_m, eccentricity, inclination_deg, raan_deg } => {
            let e = ecc(eccentricity)?;
            TargetSpec::Mode41 {
                semi_major_axis_m: sma_from_perigee(perigee_altitude_m, e)?,
                eccentricity: e,
                inclination_rad: incl(inclination_deg)?,
                raan_rad: raan(raan_deg)?,
            }
        }
        TargetDto::Mode43 { perigee_altitude_m, eccentricity, inclination_deg } => {
            let e = ecc(eccentricity)?;
            TargetSpec::Mode43 {
                semi_major_axis_m: sma_from_perigee(perigee_altitude_m, e)?,
                eccentricity: e,
                inclination_rad: incl(inclination_deg)?,
            }
        }
        TargetDto::Mode44 { apogee_altitude_m, eccentricity, inclination_deg } => {
            let e = ecc(eccentricity)?;
            let ha = src.within(
                &f("apogee_altitude_m"),
                apogee_altitude_m,
                0.0,
                MAX_TARGET_ALT_M,
                " m",
            )?;
            let a = (r0 + ha) / (1.0 + e);
            if a * (1.0 - e) - r0 < MIN_PERIGEE_ALT_M {
                return Err(src.invalid(
                    &f("eccentricity"),
                    e,
                    format!("a value giving a perigee altitude >= {MIN_PERIGEE_ALT_M} m"),
                ));
            }
            TargetSpec::Mode44 {
                semi_major_axis_m: a,
                eccentricity: e,
                inclination_rad: incl(inclination_deg)?,
            }
        }
        TargetDto::Mode46 { altitude_m, speed_m_s, inclination_deg, flight_path_angle_deg } => {
            let r = radius(altitude_m)?;
            TargetSpec::Mode46 {
                radius_m: r,
                speed_m_s: speed(speed_m_s, r)?,
                inclination_rad: incl(inclination_deg)?,
                flight_path_angle_rad: gamma(flight_path_angle_deg)?,
            }
        }
        TargetDto::Mode51 { perigee_altitude_m, eccentricity, inclination_deg, raan_deg } => {
            let e = ecc(eccentricity)?;
            TargetSpec::Mode51 {
                semi_major_axis_m: sma_from_perigee(perigee_altitude_m, e)?,
                eccentricity: e,
                inclination_rad: incl(inclination_deg)?,
                raan_rad: raan(raan_deg)?,
            }
        }
        TargetDto::EndoFour { altitude_m, speed_m_s, inclination_deg, flight_path_angle_deg } => {
            let r = radius(altitude_m)?;
            let g = gamma(flight_path_angle_deg)?;
            if src.map.location_of(&f("flight_path_angle_deg")).is_none() {
                defaults.push(format!("{at}.flight_path_angle_deg = 0"));
            }
            TargetSpec::EndoFour {
                radius_m: r,
                speed_m_s: endo_speed(speed_m_s, r, g, defaults)?,
                inclination_rad: incl(inclination_deg)?,
                flight_path_angle_rad: g,
            }
        }
        TargetDto::EndoFive { altitude_m, speed_m_s, inclination_deg, raan_deg } => {
            let r = radius(altitude_m)?;
            TargetSpec::EndoFive {
                radius_m: r,
                speed_m_s: endo_speed(speed_m_s, r, 0.0, defaults)?,
                inclination_rad: incl(inclination_deg)?,
                raan_rad: raan(raan_deg)?,
            }
        }
        TargetDto::Elements {
            semi_major_axis_m,
            eccentricity,
            inclination_deg,
            raan_deg,
            arg_perigee_deg,
            radius_m,
            speed_m_s,
            flight_path_angle_deg,
        } => {
            let t = ElementTargets {
                semi_major_axis_m: semi_major_axis_m
                    .map(|a| {
                        src.within(
                            &f("semi_major_axis_m"),
                            a,
                            r0 + MIN_PERIGEE_ALT_M,
                            r0 + MAX_TARGET_ALT_M,
                            " m",
                        )
                    })
                    .transpose()?,
                eccentricity: eccentricity.map(ecc).transpose()?,
                inclination_rad: inclination_deg.map(incl).transpose()?,
                raan_rad: raan_deg.map(raan).transpose()?,
                arg_perigee_rad: arg_perigee_deg
                    .map(|w| {
                        src.within(&f("arg_perigee_deg"), w, -360.0, 360.0, " deg")
                            .map(f64::to_radians)
                    })
                    .transpose()?,
                radius_m: radius_m
                    .map(|r| src.within(&f("radius_m"), r, r0, r0 + MAX_TARGET_ALT_M, " m"))
                    .transpose()?,
                speed_m_s: speed_m_s
                    .map(|v| src.strictly_within(&f("speed_m_s"), v, 0.0, 20_000.0, " m/s"))
                    .transpose()?,
                flight_path_angle_rad: flight_path_angle_deg.map(gamma).transpose()?,
            };
            check_element_subset(src, at, &t)?;
            TargetSpec::Elements(t)
        }
    })
}

/// Rejects element subsets that are empty, over-determined or refer to undefined angles.
fn check_element_subset(src: &Source, at: &str, t: &ElementTargets) -> Result<(), ConfigError> {
    let n = t.count();
    if n == 0 {
        return Err(src.invalid(at, "no elements", "at least one of a, e, i, RAAN, ω, r, V, γ"));
    }
    if n > 6 {
        return Err(src.invalid(
            at,
            format!("{n} elements"),
            "at most 6 (an insertion state has 6 degrees of freedom)",
        ));
    }
    if t.semi_major_axis_m.is_some() && t.radius_m.is_some() && t.speed_m_s.is_some() {
        return Err(src.invalid(
            at,
            "a, r and V together",
            "at most two of a, r, V (vis-viva ties them)",
        ));
    }
    if t.eccentricity.is_some()
        && t.radius_m.is_some()
        && t.speed_m_s.is_some()
        && t.flight_path_angle_rad.is_some()
    {
        return Err(src.invalid(
            at,
            "e, r, V and gamma together",
            "at most three of e, r, V, gamma (r, V, gamma fix e)",
        ));
    }
    if t.raan_rad.is_some() {
        match t.inclination_rad {
            Some(i) if i.sin().abs() > 1e-6 => {}
            _ => {
                return Err(src.invalid(
                    &join(at, "raan_deg"),
                    "RAAN without a non-equatorial inclination",
                    "RAAN together with 0 < inclination_deg < 180",
                ));
            }
        }
    }
    if t.arg_perigee_rad.is_some() {
        let ok_e = matches!(t.eccentricity, Some(e) if e > 0.0);
        if !ok_e || t.inclination_rad.is_none() {
            return Err(src.invalid(
                &join(at, "arg_perigee_deg"),
                "argument of perigee without e > 0 and i",
                "arg_perigee_deg together with eccentricity > 0 and inclination_deg",
            ));
        }
    }
    Ok(())
}
