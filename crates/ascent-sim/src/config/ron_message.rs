//! RON parser errors in words: the messages of `ron` and `serde` name the Rust types the files
//! are read into (``Expected struct `WindLibraryDto` ``, ``in enum `EngineDto` ``); [`describe`]
//! says what the file should have held instead ("expected a wind library (`WindLibrary(...)`)").

use ron::error::Error;

/// One file-level type: its serde name, the thing it is in words (with an article) and how it
/// is written.
struct TypeWords {
    serde_name: &'static str,
    noun: &'static str,
    syntax: &'static str,
}

const fn tw(serde_name: &'static str, noun: &'static str, syntax: &'static str) -> TypeWords {
    TypeWords { serde_name, noun, syntax }
}

/// Every type a configuration file is deserialised into, by serde name.
const TYPES: &[TypeWords] = &[
    tw("Mission", "a mission", "`Mission(...)`"),
    tw("Vehicle", "a vehicle", "`Vehicle(...)`"),
    tw("Stage", "a stage", "`Stage(...)` or `(...)`"),
    tw("Booster", "a booster group", "`Booster(...)` or `(...)`"),
    tw("Jettison", "a jettison", "`Jettison(...)` or `(...)`"),
    tw("ThrustCurve", "a thrust curve", "`ThrustCurve(...)` or `(...)`"),
    tw("LaunchSite", "a launch site", "`LaunchSite(...)`"),
    tw("AeroTable", "an aero table", "`AeroTable(...)`"),
    tw("WindLibrary", "a wind library", "`WindLibrary(...)`"),
    tw("Dispersion", "a dispersion", "`(parameter: ..., distribution: ..., scale: ...)`"),
    tw("MonteCarloDto", "a Monte Carlo block", "`(runs: ..., seed: ..., dispersions: [...])`"),
    tw("GuidanceDto", "a guidance block", "`(nodes: ..., guidance_rate_hz: ..., ...)`"),
    tw("ConstraintsDto", "a path-constraints block", "`(q_max_pa: ..., ...)`"),
    tw("PhasesDto", "a phases block", "`(endo_exo_switch: ...)`"),
    tw("AtmosphereDto", "an atmosphere block", "`(model: ..., dispersions: ...)`"),
    tw("AttitudeDto", "an attitude block", "`(body_frame: ...)`"),
    tw("BodyFrameDto", "a body-frame roll convention", "`HeadsUp` or `HeadsDown`"),
    tw("GeneratorDto", "a wind-generator block", "`(master_seed: ..., ksc_february: (...))`"),
    tw("WindPairDto", "a wind pair", "`(index: ..., guidance: (...), actual: (...))`"),
    tw("ProfileDto", "a wind profile", "`(east_m_s: [...], north_m_s: [...])`"),
    tw("KscFebruaryParamsDto", "KSC-February generator parameters", "`(dz_m: ..., ...)`"),
    tw("DispersionParameter", "a dispersed parameter", "`LiftoffMass`, `ThrustVac(stage)`, ..."),
    tw("DistributionDto", "a distribution", "`Gaussian(sigma: ...)` or `Uniform(half_width: ...)`"),
    tw("DispersionScale", "a dispersion scale", "`Relative` or `Absolute`"),
    tw("BoosterDropDto", "a booster drop", "`AtBurnout` or `AtTime(...)`"),
    tw("EngineDto", "an engine", "`Liquid(...)` or `Solid(...)`"),
    tw("CurveScaling", "a thrust-curve scaling", "`None` or `ToStageImpulse`"),
    tw("InterpolationDto", "an interpolation", "`Linear` or `MonotoneCubic`"),
    tw("StagingDto", "a staging event", "`AtBurnout` or `AtTime(...)`"),
    tw("CoastDto", "a coast", "`None`, `Fixed(...)` or `Free(...)`"),
    tw("Symmetry", "an aero-table symmetry", "`MirrorAlpha` or `Full`"),
    tw(
        "TargetDto",
        "a target",
        "`Mode31(...)`, `Mode41(...)`, ..., `EndoFour(...)`, `Elements(...)`",
    ),
    tw("LatitudeKind", "a latitude kind", "`Geodetic` or `Geocentric`"),
    tw("AccelerationDto", "an acceleration limit", "`G0(x)` or `MetersPerSecondSquared(a)`"),
    tw(
        "SwitchDto",
        "an endo/exo switch",
        "`EndoOnly`, `ExoOnly`, `AtStageBurnout(...)`, `AtAltitude(...)` or `AtTime(...)`",
    ),
    tw("WindsDto", "a wind selection", "`None`, `LibraryPair(...)` or `RandomFromLibrary(...)`"),
    tw("AtmosphereModelDto", "an atmosphere model", "`Us76` or `Exponential(...)`"),
    tw("BranchDto", "a launch branch", "`Ascending` or `Descending`"),
    tw("VelocityFrame", "a velocity frame", "`Inertial` or `EarthRelative`"),
    tw("InitialStateDto", "an initial state", "`OnPad(...)`, `Eci(...)` or `Spherical(...)`"),
];

fn lookup(name: &str) -> Option<&'static TypeWords> {
    TYPES.iter().find(|t| t.serde_name == name)
}

/// A type (or struct-variant) name in words: "a wind library (`WindLibrary(...)`)"; names not
/// in the table are enum variants or written names, shown as `` `Name(...)` ``.
fn thing(name: &str) -> String {
    match lookup(name) {
        Some(t) => format!("{} ({})", t.noun, t.syntax),
        None if name.is_empty() => "a value".to_string(),
        None => format!("`{name}(...)`"),
    }
}

/// Where a field sits: "in a stage", "in `OnPad(...)`".
fn within(outer: Option<&str>) -> String {
    match outer {
        Some(o) => match lookup(o) {
            Some(t) => format!(" in {}", t.noun),
            None => format!(" in `{o}(...)`"),
        },
        None => String::new(),
    }
}

/// "expected one of `a`, `b`, `c`" (or "expected `a`", or "no … are allowed here").
fn one_of(alts: &[&str], what: &str) -> String {
    match alts {
        [] => format!("no {what} are allowed here"),
        [one] => format!("expected `{one}`"),
        _ => {
            let list: Vec<String> = alts.iter().map(|a| format!("`{a}`")).collect();
            format!("expected one of {}", list.join(", "))
        }
    }
}

/// serde's description of what a visitor expected (`struct Stage`, `enum EngineDto`,
/// `struct variant EngineDto::Liquid`, `f64`, `a sequence`) in words.
fn expectation(expected: &str) -> String {
    for prefix in ["struct variant ", "tuple variant ", "newtype variant ", "unit variant "] {
        if let Some(rest) = expected.strip_prefix(prefix) {
            let variant = rest.rsplit("::").next().unwrap_or(rest);
            return format!("`{variant}`");
        }
    }
    for prefix in ["struct ", "enum ", "tuple struct ", "unit struct "] {
        if let Some(rest) = expected.strip_prefix(prefix) {
            return thing(rest);
        }
    }
    match expected {
        "f32" | "f64" => "a number (float)".to_string(),
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number >= 0".to_string(),
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number".to_string(),
        "bool" => "`true` or `false`".to_string(),
        other => other.to_string(),
    }
}

/// The parser error in words, with no Rust type names.
pub(crate) fn describe(code: &Error) -> String {
    match code {
        Error::ExpectedDifferentStructName { expected, found } => {
            format!("expected {}, found `{found}(`", thing(expected))
        }
        Error::ExpectedNamedStructLike("") => {
            "expected `(` (this value is written without a name)".to_string()
        }
        Error::ExpectedNamedStructLike(name) => {
            format!("expected `(` opening {}", thing(name))
        }
        Error::ExpectedStructName(name) => format!("expected {}", thing(name)),
        Error::NoSuchEnumVariant { expected, found, outer } => {
            let of = outer
                .as_deref()
                .and_then(lookup)
                .map_or(String::new(), |t| format!(" for {}", t.noun));
            format!("unknown variant `{found}`{of}; {}", one_of(expected, "variants"))
        }
        Error::NoSuchStructField { expected, found, outer } => format!(
            "unknown field `{found}`{}; {}",
            within(outer.as_deref()),
            one_of(expected, "fields")
        ),
        Error::MissingStructField { field, outer } => {
            format!("missing field `{field}`{}", within(outer.as_deref()))
        }
        Error::DuplicateStructField { field, outer } => {
            format!("field `{field}` is written twice{}", within(outer.as_deref()))
        }
        Error::InvalidValueForType { expected, found } => {
            format!("expected {}, found {found}", expectation(expected))
        }
        Error::ExpectedDifferentLength { expected, found } => {
            let n = match found {
                0 => "no elements".to_string(),
                1 => "one element".to_string(),
                n => format!("{n} elements"),
            };
            format!("expected {}, found {n}", expectation(expected))
        }
        Error::ExpectedFloat => "expected a number (float)".to_string(),
        Error::ExpectedInteger => "expected a whole number (integer)".to_string(),
        Error::IntegerOutOfBounds => "whole number out of range for this field".to_string(),
        Error::ExceededRecursionLimit => {
            "values nested too deeply (more than 128 levels)".to_string()
        }
        Error::Eof => "unexpected end of file".to_string(),
        Error::TrailingCharacters => "unexpected text after the end of the value".to_string(),
        Error::Message(m) => message(m),
        other => other.to_string(),
    }
}

/// serde's free-form messages (from `de::Error::custom` and friends) mention type names in
/// backticks; those are replaced by words.
fn message(m: &str) -> String {
    let mut out = m.to_string();
    for t in TYPES {
        if !t.serde_name.ends_with("Dto") && !matches!(t.serde_name, "DispersionParameter") {
            continue;
        }
        for pattern in [format!("struct {}", t.serde_name), format!("enum {}", t.serde_name)] {
            out = out.replace(&pattern, t.noun);
        }
        out = out.replace(&format!("`{}`", t.serde_name), t.noun);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_type_names_in_messages() {
        let cases = [
            Error::ExpectedDifferentStructName { expected: "WindLibrary", found: "Wind".into() },
            Error::NoSuchEnumVariant {
                expected: &["Liquid", "Solid"],
                found: "Hybrid".into(),
                outer: Some("EngineDto".into()),
            },
            Error::NoSuchStructField {
                expected: &["nodes"],
                found: "node".into(),
                outer: Some("GuidanceDto".into()),
            },
            Error::MissingStructField { field: "runs", outer: Some("MonteCarloDto".into()) },
            Error::InvalidValueForType {
                expected: "struct variant EngineDto::Liquid".into(),
                found: "a unit value".into(),
            },
            Error::InvalidValueForType { expected: "enum TargetDto".into(), found: "3".into() },
            Error::Message("invalid type: map, expected struct ProfileDto".into()),
        ];
        for c in &cases {
            let m = describe(c);
            assert!(!m.contains("Dto"), "{m}");
        }
        let m = describe(&cases[0]);
        assert_eq!(m, "expected a wind library (`WindLibrary(...)`), found `Wind(`");
        assert!(describe(&cases[1]).contains("for an engine; expected one of `Liquid`, `Solid`"));
        assert!(describe(&cases[2]).contains("unknown field `node` in a guidance block"));
    }
}
