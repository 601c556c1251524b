//! Readable summaries of loaded configuration files ([`Report`]: titled sections of key/value
//! rows), printed as aligned text or JSON by `ascent check`. Degrees, km and t appear here only
//! for display; everything upstream is SI.

use std::fmt::Write as _;
use std::path::Path;

use ascent_frames::OrbitalElements;
use ascent_frames::launch::OrbitBranch;
use ascent_models::propulsion::Propulsion;
use ascent_models::vehicle::{Coast, Vehicle};

use crate::config::earth::EarthSettings;
use crate::config::settings::{AtmosphereModelDto, PSF_DEG_IN_N_RAD_M2, PSF_IN_PA, SwitchDto};
use crate::config::{
    AeroConfig, DispersionScale, InitialState, Loaded, MissionConfig, SiteConfig, VehicleConfig,
    WindSelection,
};

/// One titled block of rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Title.
    pub title: String,
    /// (key, value) rows.
    pub rows: Vec<(String, String)>,
}

impl Section {
    fn new(title: impl Into<String>) -> Self {
        Self { title: title.into(), rows: Vec::new() }
    }

    fn row(&mut self, k: impl Into<String>, v: impl Into<String>) {
        self.rows.push((k.into(), v.into()));
    }
}

/// The summary of one valid file.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The file.
    pub file: String,
    /// Its kind (`mission`, `vehicle`, …).
    pub kind: &'static str,
    /// Its name.
    pub name: String,
    /// The sections.
    pub sections: Vec<Section>,
    /// For a mission: every proven reason it cannot reach its target
    /// ([`crate::feasibility::diagnose`]); empty otherwise.
    pub unreachable: Vec<String>,
    /// Findings that do not make the file or the mission invalid (printed on stderr).
    pub warnings: Vec<String>,
}

impl Report {
    /// Aligned text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}: valid {} \"{}\"", self.file, self.kind, self.name);
        for u in &self.unreachable {
            let _ = writeln!(s, "  CANNOT REACH THE TARGET: {u}");
        }
        for sec in &self.sections {
            let _ = writeln!(s, "  {}", sec.title);
            let w = sec.rows.iter().map(|(k, _)| k.chars().count()).max().unwrap_or(0);
            for (k, v) in &sec.rows {
                let pad = w - k.chars().count();
                let _ = writeln!(s, "    {k}{}  {v}", " ".repeat(pad));
            }
        }
        s.push('\n');
        s
    }

    /// JSON object: `{file, kind, name, valid: true, sections: {title: {key: value}}}`.
    pub fn to_json(&self) -> serde_json::Value {
        let sections: serde_json::Map<String, serde_json::Value> = self
            .sections
            .iter()
            .map(|sec| {
                let rows: serde_json::Map<String, serde_json::Value> = sec
                    .rows
                    .iter()
                    .map(|(k, v)| (k.clone(), serde_json::Value::String(v.clone())))
                    .collect();
                (sec.title.clone(), serde_json::Value::Object(rows))
            })
            .collect();
        serde_json::json!({
            "file": self.file,
            "kind": self.kind,
            "name": self.name,
            "valid": true,
            "reachable": self.unreachable.is_empty(),
            "unreachable": self.unreachable,
            "warnings": self.warnings,
            "sections": sections,
        })
    }
}

/// Builds the report of a loaded file.
pub fn report_for(file: &Path, loaded: &Loaded) -> Report {
    let file = file.display().to_string();
    match loaded {
        Loaded::Mission(m) => {
            let d = crate::feasibility::diagnose(m);
            let mut sections = mission_sections(m);
            sections.insert(2, feasibility_section(&d));
            Report {
                file,
                kind: "mission",
                name: m.name.clone(),
                sections,
                unreachable: d.unreachable.iter().map(ToString::to_string).collect(),
                warnings: Vec::new(),
            }
        }
        Loaded::Vehicle(v) => Report {
            file,
            kind: "vehicle",
            name: v.name.clone(),
            unreachable: Vec::new(),
            warnings: Vec::new(),
            sections: {
                let mut s = vehicle_sections(v, &v.model);
                s.push(defaults_section(&v.defaults));
                s
            },
        },
        Loaded::Site(s) => Report {
            file,
            kind: "launch site",
            name: s.name.clone(),
            sections: vec![site_section(s, &s.earth), defaults_section(&s.defaults)],
            unreachable: Vec::new(),
            warnings: Vec::new(),
        },
        Loaded::Aero(a) => Report {
            file,
            kind: "aero table",
            name: a.name.clone(),
            sections: vec![aero_section(a)],
            unreachable: Vec::new(),
            warnings: Vec::new(),
        },
        Loaded::WindLibrary(w) => {
            let mut sec = Section::new("wind library");
            sec.row("pairs", w.pairs.len().to_string());
            sec.row("provenance", w.provenance.clone());
            if let Some(g) = &w.generator {
                sec.row("generator master seed", g.master_seed.to_string());
            }
            Report {
                file,
                kind: "wind library",
                name: w.name.clone(),
                sections: vec![sec],
                unreachable: Vec::new(),
                warnings: Vec::new(),
            }
        }
    }
}

/// The pre-flight diagnosis as a section: the Δv bounds and the verdict.
fn feasibility_section(d: &crate::feasibility::Diagnosis) -> Section {
    let mut sec = Section::new("feasibility");
    if let Some(b) = d.budget {
        sec.row(
            "dv needed",
            format!(
                "at least {:.0} m/s (lower bound without gravity and drag losses: energy {:.0}, \
                 plane {:.0})",
                b.needed_lower_bound_m_s, b.energy_bound_m_s, b.plane_bound_m_s
            ),
        );
        sec.row("dv carried", format!("at most {:.0} m/s (ideal, vacuum)", b.available_m_s));
    }
    if d.unreachable.is_empty() {
        sec.row(
            "verdict",
            "no reason found why the target cannot be reached (`ascent plan` decides)",
        );
    } else {
        for u in &d.unreachable {
            sec.row("CANNOT REACH THE TARGET", u.to_string());
        }
    }
    sec
}

fn deg(x_rad: f64) -> String {
    format!("{:.4} deg", x_rad.to_degrees())
}

fn km(x_m: f64) -> String {
    format!("{:.3} km", x_m / 1000.0)
}

fn kg(x: f64) -> String {
    format!("{x:.2} kg")
}

fn site_section(s: &SiteConfig, earth: &EarthSettings) -> Section {
    let mut sec = Section::new("launch site");
    sec.row("name", s.name.clone());
    sec.row("geodetic latitude", deg(s.site.geodetic_latitude_rad()));
    sec.row("geocentric latitude", deg(s.site.geocentric_latitude_rad()));
    sec.row("longitude", deg(s.site.longitude_rad()));
    sec.row("altitude", format!("{:.1} m above the ellipsoid", s.site.altitude_m()));
    sec.row("radius", format!("{:.1} m", s.site.radius_m()));
    sec.row("latitude given as", s.latitude_kind.to_string());
    sec.row("earth", earth.describe());
    sec
}

fn aero_section(a: &AeroConfig) -> Section {
    let mut sec = Section::new("aerodynamic table");
    sec.row("reference area", format!("{} m^2", a.reference_area_m2));
    sec.row("grid", format!("{} Mach x {} alpha", a.mach.len(), a.alpha_rad.len()));
    if let (Some(lo), Some(hi)) = (a.mach.first(), a.mach.last()) {
        sec.row("Mach range", format!("{lo} to {hi}"));
    }
    if let (Some(lo), Some(hi)) = (a.alpha_rad.first(), a.alpha_rad.last()) {
        sec.row("alpha range", format!("{:.2} to {:.2} deg", lo.to_degrees(), hi.to_degrees()));
    }
    sec.row("symmetry", a.symmetry.to_string());
    sec.row("provenance", a.provenance.clone());
    sec
}

fn engine_line(count: u32, name: &str, p: &Propulsion) -> String {
    match p {
        Propulsion::Liquid(e) => {
            let (lo, hi) = e.throttle_range();
            format!(
                "{count} x {name}: liquid, T_vac {:.1} kN, Isp_vac {} s, A_e {} m^2, mdot {:.3} kg/s, throttle {lo}-{hi}",
                e.vacuum_thrust_newton() / 1000.0,
                e.vacuum_isp_s(),
                e.nozzle_exit_area_m2(),
                e.mass_flow_kg_s(1.0),
            )
        }
        Propulsion::Solid(c) => format!(
            "{count} x {name}: solid, {} points, burn {:.1} s, peak T_vac {:.1} kN, impulse {:.5e} N s, propellant {:.1} kg, Isp_eff {:.2} s, A_e {} m^2",
            c.times_s().len(),
            c.burn_time_s(),
            c.peak_vacuum_thrust_newton() / 1000.0,
            c.total_impulse_newton_s(),
            c.total_propellant_kg(),
            c.effective_vacuum_isp_s(),
            c.nozzle_exit_area_m2(),
        ),
    }
}

/// Vehicle sections for the vehicle as flown (`model`), with file-level notes from `v`.
fn vehicle_sections(v: &VehicleConfig, model: &Vehicle) -> Vec<Section> {
    let sum = model.summary();
    let mut head = Section::new("vehicle");
    head.row("name", v.name.clone());
    head.row("file", v.file.display().to_string());
    head.row("g0 in mdot", format!("{} m/s^2", v.g0_m_s2));
    head.row("lift-off mass", kg(sum.liftoff_mass_kg));
    head.row("payload", kg(sum.payload_mass_kg));
    head.row("total ideal dv", format!("{:.1} m/s", sum.total_ideal_delta_v_m_s));
    let mut out = vec![head];
    for (k, (st, ss)) in model.stages().iter().zip(&sum.stages).enumerate() {
        let mut sec = Section::new(format!("stage {k} (stages[{k}]): {}", ss.name));
        sec.row("dry mass", kg(st.dry_mass_kg()));
        sec.row("propellant", kg(st.propellant_mass_kg()));
        sec.row("ignition mass", kg(ss.ignition_mass_kg));
        sec.row("mass at staging", kg(ss.burnout_mass_kg));
        sec.row(
            "burn time",
            format!(
                "{:.3} s{}",
                ss.burn_time_s,
                if st.propellant_limit_enforced() {
                    ""
                } else {
                    " (propellant limit NOT enforced)"
                }
            ),
        );
        sec.row("ideal dv", format!("{:.1} m/s", ss.ideal_delta_v_m_s));
        sec.row(
            "T/W at ignition",
            format!(
                "{:.3} vacuum, {:.3} sea level ({}: groups burning at ignition, peak of the first {} s)",
                ss.vacuum_thrust_to_weight,
                ss.sea_level_thrust_to_weight,
                if k == 0 { "lift-off" } else { "stage ignition" },
                ascent_models::vehicle::IGNITION_THRUST_WINDOW_S,
            ),
        );
        for g in st.engines() {
            sec.row("engines", engine_line(g.count, &g.name, &g.propulsion));
        }
        for (b, bs) in st.boosters().iter().zip(&ss.boosters) {
            sec.row(
                "boosters",
                format!(
                    "{}; inert {:.1} kg and propellant {:.1} kg each; {}, burnout {:.3} s, dropped {:.3} s",
                    engine_line(b.count, &b.name, &b.propulsion),
                    b.inert_mass_kg,
                    b.propellant_mass_kg,
                    if b.ignites_with_stage() {
                        "ground-lit (ignites with the stage)".to_owned()
                    } else {
                        format!("air-lit at {:.3} s", b.ignition_delay_s)
                    },
                    bs.burnout_s,
                    bs.drop_s
                ),
            );
        }
        for j in st.jettisons() {
            sec.row(
                "jettison",
                format!("{} {:.1} kg at {:.3} s", j.name, j.mass_kg, j.time_since_stage_ignition_s),
            );
        }
        let aero = v
            .stage_aero
            .get(k)
            .and_then(|a| a.as_ref())
            .map_or("none (vacuum stage)".to_string(), |a| {
                format!("{} (S_ref {} m^2)", a.file.display(), a.reference_area_m2)
            });
        sec.row("aero", aero);
        match st.coast_after() {
            Coast::None => {}
            Coast::Fixed { duration_s } => sec.row("coast after", format!("fixed {duration_s} s")),
            Coast::Free { min_duration_s, max_duration_s } => sec.row(
                "coast after",
                format!(
                    "free, {min_duration_s} s to {}",
                    max_duration_s.map_or("unbounded".to_string(), |m| format!("{m} s"))
                ),
            ),
        }
        out.push(sec);
    }
    out
}

fn defaults_section(defaults: &[String]) -> Section {
    let mut sec = Section::new("left to defaults");
    if defaults.is_empty() {
        sec.row("-", "nothing");
    }
    for d in defaults {
        match d.split_once(" = ") {
            Some((k, v)) => sec.row(k, v),
            None => sec.row(d.clone(), ""),
        }
    }
    sec
}

fn mission_sections(m: &MissionConfig) -> Vec<Section> {
    let mut out = Vec::new();
    let mut head = Section::new("mission");
    head.row("name", m.name.clone());
    if !m.description.is_empty() {
        head.row("description", m.description.clone());
    }
    head.row("provenance", m.provenance.clone());
    out.push(head);
    out.push(site_section(&m.site, &m.earth));
    let (r0_m, mu_m3_s2) = (m.earth.earth.equatorial_radius_m, m.earth.earth.mu_m3_s2);

    // Target and launch azimuth.
    let mut tgt = Section::new("target");
    tgt.row("mode", m.target.mode_name());
    tgt.row("constraints", m.target.n_constraints().to_string());
    let ts = m.target.summary(&m.earth.earth);
    if let Some(a) = ts.semi_major_axis_m {
        tgt.row("a", km(a));
    }
    if let Some(e) = ts.eccentricity {
        tgt.row("e", format!("{e:.6}"));
    }
    if let Some(i) = ts.inclination_rad {
        tgt.row("i", deg(i));
    }
    if let Some(o) = ts.raan_rad {
        tgt.row("RAAN", deg(o));
    }
    if let Some(h) = ts.perigee_altitude_m {
        tgt.row("perigee altitude", km(h));
    }
    if let Some(h) = ts.apogee_altitude_m {
        tgt.row("apogee altitude", km(h));
    }
    match ts.insertion_radius_m {
        Some(r) => tgt.row("insertion r", format!("{:.1} m (altitude {})", r, km(r - r0_m))),
        None => tgt.row("insertion r", "free"),
    }
    match ts.insertion_speed_m_s {
        Some(v) => tgt.row("insertion V", format!("{v:.3} m/s")),
        None => tgt.row("insertion V", "free"),
    }
    match ts.insertion_flight_path_angle_rad {
        Some(g) => tgt.row("insertion gamma", deg(g)),
        None => tgt.row("insertion gamma", "free"),
    }
    if let Some(i) = ts.inclination_rad {
        let branch = m.launch_branch;
        let name = match branch {
            OrbitBranch::Ascending => "ascending",
            OrbitBranch::Descending => "descending",
        };
        match m.site.site.launch_azimuth_rad(i, branch) {
            Ok(az) => tgt.row(
                "launch azimuth",
                format!("{} ({name} branch, inertial, §3.2 eq. (1))", deg(az)),
            ),
            Err(e) => tgt.row("launch azimuth", format!("none: {e}")),
        }
    }
    out.push(tgt);

    // Initial state.
    let mut init = Section::new("initial state");
    match m.initial_state {
        InitialState::OnPad { vertical_rise_s } => {
            init.row("form", "on the pad");
            init.row("vertical rise", format!("{vertical_rise_s} s"));
        }
        InitialState::Eci { .. } => init.row("form", "ECI position/velocity"),
        InitialState::Spherical { velocity, .. } => {
            init.row("form", format!("spherical ({velocity} velocity, Earth-fixed longitude)"))
        }
    }
    match m.initial_eci_state() {
        Ok((s, t)) => {
            let r = s.r_m.norm();
            let v = s.v_m_s.norm();
            init.row("time since launch", format!("{t} s"));
            init.row("altitude (above R0)", km(r - r0_m));
            init.row("inertial speed", format!("{v:.3} m/s"));
            if v > 0.0 {
                let g = (s.r_m.dot(&s.v_m_s) / (r * v)).clamp(-1.0, 1.0).asin();
                init.row("inertial flight-path angle", deg(g));
            }
            init.row("geocentric latitude", deg((s.r_m.z / r).clamp(-1.0, 1.0).asin()));
            init.row("inertial longitude", deg(s.r_m.y.atan2(s.r_m.x)));
            if v > 1000.0
                && let Ok(el) = OrbitalElements::from_state(&s.r_m, &s.v_m_s, mu_m3_s2)
            {
                init.row(
                    "osculating orbit",
                    format!(
                        "a {}, e {:.5}, i {}, RAAN {}",
                        km(el.semi_major_axis_m),
                        el.eccentricity,
                        deg(el.inclination_rad),
                        deg(el.raan_rad)
                    ),
                );
            }
        }
        Err(e) => init.row("ECI state", format!("cannot convert: {e}")),
    }
    init.row(
        "initial mass",
        format!(
            "{}{}",
            kg(m.initial_mass_kg),
            if m.initial_mass_overridden {
                format!(
                    " (override; vehicle file stacks {})",
                    kg(m.vehicle.model.liftoff_mass_kg())
                )
            } else {
                String::new()
            }
        ),
    );
    init.row("Earth rotation angle at lift-off", deg(m.earth_rotation_angle_at_liftoff_rad));
    out.push(init);

    // Constraints.
    let c = &m.constraints;
    let mut con = Section::new("path constraints");
    let qa = |x: Option<f64>| {
        x.map_or("not enforced".to_string(), |q| {
            format!("{q} N rad/m^2 ({:.1} psf-deg)", q / PSF_DEG_IN_N_RAD_M2)
        })
    };
    con.row("|q alpha| max", qa(c.q_alpha_max_n_rad_m2));
    con.row("|q alpha| max with winds", qa(c.q_alpha_max_with_winds_n_rad_m2));
    con.row(
        "axial acceleration max",
        c.axial_accel_max_m_s2.map_or("not enforced".into(), |a| {
            format!("{a:.4} m/s^2 ({:.3} g0)", a / m.vehicle.g0_m_s2)
        }),
    );
    con.row(
        "q max",
        c.q_max_pa.map_or("not enforced".into(), |q| format!("{q} Pa ({:.1} psf)", q / PSF_IN_PA)),
    );
    con.row("throttle feedback delta", format!("{} s", c.throttle_feedback_delta_s));
    out.push(con);

    // Guidance, phases, environment.
    let g = &m.guidance;
    let mut gd = Section::new("guidance");
    gd.row("nodes (closed loop / plan)", format!("{} / {}", g.nodes, g.plan_nodes));
    gd.row("guidance rate", format!("{} Hz", g.guidance_rate_hz));
    gd.row("integration rate", format!("{} Hz", g.integration_rate_hz));
    gd.row("residual tolerance", format!("{:e}", g.residual_tolerance));
    gd.row("max iterations", g.max_iterations.to_string());
    gd.row(
        "endo/exo switch",
        match m.phases.endo_exo_switch {
            SwitchDto::EndoOnly => "endo only".to_string(),
            SwitchDto::ExoOnly => "exo only".to_string(),
            SwitchDto::AtStageBurnout { stage } => format!(
                "at burnout of stage {stage}{}",
                m.model.stages().get(stage).map_or(String::new(), |s| format!(" ({})", s.name()))
            ),
            SwitchDto::AtAltitude { altitude_m } => format!("at altitude {}", km(altitude_m)),
            SwitchDto::AtTime { time_since_launch_s } => format!("at t = {time_since_launch_s} s"),
        },
    );
    gd.row(
        "link relaxation",
        m.phases.link_relaxation.map_or_else(
            || "Anderson acceleration (depth 4, ε = 0.4), §10 eq. (1)".to_string(),
            |e| format!("ε = {e} (plain relaxation, §10 eq. (1))"),
        ),
    );
    gd.row(
        "last-stage propellant limit",
        if m.enforce_last_stage_propellant { "enforced" } else { "NOT enforced (exo V&V)" },
    );
    out.push(gd);

    let mut env = Section::new("environment");
    env.row(
        "winds",
        match &m.winds {
            WindSelection::None => "none".to_string(),
            WindSelection::LibraryPair { library, index } => {
                format!("pair {index} of {}", library.display())
            }
            WindSelection::RandomFromLibrary { library } => {
                format!("random pair per run from {}", library.display())
            }
        },
    );
    env.row(
        "atmosphere",
        match m.atmosphere.model {
            AtmosphereModelDto::Us76 => "US-76".to_string(),
            AtmosphereModelDto::Exponential { density_sea_level_kg_m3, scale_height_m } => {
                format!("exponential, rho0 {density_sea_level_kg_m3} kg/m^3, H {scale_height_m} m")
            }
        },
    );
    env.row("atmosphere dispersions", if m.atmosphere.dispersions { "on" } else { "off" });
    out.push(env);

    if let Some(mc) = &m.monte_carlo {
        let mut sec = Section::new("Monte Carlo");
        sec.row("runs", mc.runs.to_string());
        sec.row("seed", mc.seed.to_string());
        for d in &mc.dispersions {
            let unit = match d.scale {
                DispersionScale::Relative => "relative",
                DispersionScale::Absolute => "absolute",
            };
            sec.row(d.parameter.to_string(), format!("{} ({unit})", d.distribution));
        }
        out.push(sec);
    }

    out.extend(vehicle_sections(&m.vehicle, &m.model));
    let mut defaults = m.defaults.clone();
    defaults.extend(m.vehicle.defaults.iter().map(|d| format!("vehicle: {d}")));
    defaults.extend(m.site.defaults.iter().map(|d| format!("site: {d}")));
    out.push(defaults_section(&defaults));
    out
}
