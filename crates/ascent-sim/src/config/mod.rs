//! # Configuration layer: RON files → validated domain types
//!
//! Four file kinds, each a RON struct with `schema: 1` and `#[serde(deny_unknown_fields)]`:
//! launch site ([`site`]), vehicle ([`vehicle`]), aerodynamic table ([`aero`]) and mission
//! ([`mission`]). The DTOs mirror the files (angles in `_deg`, SI elsewhere) and are converted
//! once into validated domain types of `ascent-frames` / `ascent-models` or into the validated
//! config-level types defined here ([`TargetSpec`], [`InitialState`], …). Domain types are not
//! serde types (style.md L10).
//!
//! Paths written in a file (a mission's `vehicle`, `launch_site`, wind `library`; a stage's
//! `aero`) are relative to the directory of the file that names them.
//!
//! Every failure is a [`ConfigError`] naming file, line:column, field path, value and allowed
//! range. Nothing here panics on any input, and the work done is bounded on any input: files
//! are read only when they are regular files of at most [`limits::MAX_FILE_BYTES`], and every
//! mass, thrust, time, area and list length has an upper bound ([`limits`]). Full format:
//! `docs/mission-format.md`.
//!
//! ## Kind detection
//! [`detect_kind`] uses the top-level struct name when written (`Mission(`, `Vehicle(`,
//! `LaunchSite(`, `AeroTable(`, `WindLibrary(`), otherwise a distinguishing top-level field:
//! `target` / `initial_state` → mission, `stages` → vehicle, `c_a` / `mach` → aero table,
//! `pairs` → wind library ([`crate::wind_library`]), `latitude_deg` → launch site.

pub mod aero;
pub mod earth;
pub mod error;
pub mod initial;
pub mod limits;
pub mod locate;
pub mod mission;
pub mod monte_carlo;
mod ron_message;
pub mod settings;
pub mod site;
pub mod source;
pub mod target;
pub mod vehicle;

#[cfg(test)]
pub(crate) mod tests;

use std::path::Path;

pub use aero::{AeroConfig, load_aero};
pub use error::{ConfigError, Location, Refusal, Site};
pub use initial::{InitialState, VelocityFrame};
pub use mission::{MissionConfig, load_mission};
pub use monte_carlo::{Dispersion, DispersionParameter, DispersionScale, MonteCarloSettings};
pub use settings::{
    AtmosphereSettings, AttitudeSettings, GuidanceSettings, PathConstraints, PhaseSettings,
    WindSelection,
};
pub use site::{SiteConfig, load_site};
pub use source::{SCHEMA_VERSION, Source};
pub use target::{ElementTargets, TargetSpec, TargetSummary};
pub use vehicle::{VehicleConfig, load_vehicle};

/// The five configuration file kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A mission (`Mission(`).
    Mission,
    /// A vehicle (`Vehicle(`).
    Vehicle,
    /// A launch site (`LaunchSite(`).
    Site,
    /// An aerodynamic table (`AeroTable(`).
    Aero,
    /// A wind-pair library (`WindLibrary(`, format owned by [`crate::wind_library`]).
    WindLibrary,
}

impl FileKind {
    /// Lower-case name for messages.
    pub fn name(&self) -> &'static str {
        match self {
            FileKind::Mission => "mission",
            FileKind::Vehicle => "vehicle",
            FileKind::Site => "launch-site",
            FileKind::Aero => "aero-table",
            FileKind::WindLibrary => "wind-library",
        }
    }

    /// The kind in words with its article, for sentences: "an aero table", "a launch site".
    pub fn with_article(&self) -> &'static str {
        match self {
            FileKind::Mission => "a mission",
            FileKind::Vehicle => "a vehicle",
            FileKind::Site => "a launch site",
            FileKind::Aero => "an aero table",
            FileKind::WindLibrary => "a wind library",
        }
    }
}

impl std::fmt::Display for FileKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// How many top-level field names an [`ConfigError::UnknownKind`] hint lists.
const HINT_FIELDS: usize = 8;

/// Tells the kind of a file from its top-level struct name or fields (module doc).
pub fn detect_kind(src: &Source) -> Result<FileKind, ConfigError> {
    match src.map.struct_name.as_deref() {
        Some("Mission") => return Ok(FileKind::Mission),
        Some("Vehicle") => return Ok(FileKind::Vehicle),
        Some("LaunchSite") => return Ok(FileKind::Site),
        Some("AeroTable") => return Ok(FileKind::Aero),
        Some("WindLibrary") => return Ok(FileKind::WindLibrary),
        _ => {}
    }
    let has = |f: &str| src.map.top_fields.iter().any(|x| x == f);
    if has("target") || has("initial_state") {
        Ok(FileKind::Mission)
    } else if has("stages") {
        Ok(FileKind::Vehicle)
    } else if has("c_a") || has("mach") {
        Ok(FileKind::Aero)
    } else if has("pairs") {
        Ok(FileKind::WindLibrary)
    } else if has("latitude_deg") {
        Ok(FileKind::Site)
    } else {
        Err(ConfigError::UnknownKind {
            file: src.path.clone(),
            hint: match &src.map.struct_name {
                Some(n) => format!("found struct name `{n}`"),
                None if src.map.top_fields.is_empty() => "found no top-level fields".into(),
                None => {
                    let shown = &src.map.top_fields[..src.map.top_fields.len().min(HINT_FIELDS)];
                    let more = if src.map.top_fields.len() > HINT_FIELDS { ", …" } else { "" };
                    format!("found fields {}{more}", shown.join(", "))
                }
            },
        })
    }
}

/// Any loaded configuration file.
#[derive(Debug, Clone)]
pub enum Loaded {
    /// A mission with its vehicle and site.
    Mission(Box<MissionConfig>),
    /// A vehicle with its aero tables.
    Vehicle(Box<VehicleConfig>),
    /// A launch site.
    Site(Box<SiteConfig>),
    /// An aerodynamic table.
    Aero(Box<AeroConfig>),
    /// A wind-pair library.
    WindLibrary(Box<crate::wind_library::WindLibrary>),
}

/// Reads `path`, detects its kind and loads it (with everything it references).
pub fn load_any(path: &Path) -> Result<Loaded, ConfigError> {
    let src = Source::read(path)?;
    Ok(match detect_kind(&src)? {
        FileKind::Mission => Loaded::Mission(Box::new(load_mission(&src)?)),
        FileKind::Vehicle => Loaded::Vehicle(Box::new(load_vehicle(&src)?)),
        FileKind::Site => Loaded::Site(Box::new(load_site(&src)?)),
        FileKind::Aero => Loaded::Aero(Box::new(load_aero(&src)?)),
        FileKind::WindLibrary => {
            Loaded::WindLibrary(Box::new(crate::wind_library::library_from_source(&src)?))
        }
    })
}

/// Loads a mission file for the commands that need one (`plan`, `fly`).
///
/// A file recognisably of another kind (a vehicle, launch site, aero table or wind library,
/// module doc "Kind detection") is refused with [`ConfigError::NotAMission`], which names
/// what it is; a file of no recognisable kind is parsed as a mission, so that its errors are
/// the mission parser's.
pub fn load_mission_file(path: &Path) -> Result<MissionConfig, ConfigError> {
    let src = Source::read(path)?;
    match detect_kind(&src) {
        Ok(FileKind::Mission) | Err(_) => load_mission(&src),
        Ok(found) => Err(ConfigError::NotAMission { file: src.path.clone(), found }),
    }
}
