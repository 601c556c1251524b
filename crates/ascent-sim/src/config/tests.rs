//! Tests of the configuration layer on hostile input: files that are not regular files, too
//! large, not UTF-8 or start with a byte-order mark; values far past the physical bounds of
//! [`super::limits`] (a 1e300 kg mission, NaN and infinities in every numeric field of the
//! fixtures); a file of another kind given where a mission is needed; parser messages without
//! Rust type names.

use std::path::{Path, PathBuf};

use super::limits::{MAX_FILE_BYTES, MAX_LOCATED_VALUES};
use super::*;

/// A scratch directory removed on drop.
pub(crate) struct TempDir(PathBuf);

impl TempDir {
    pub(crate) fn new(tag: &str) -> Self {
        let p = std::env::temp_dir().join(format!("ascent-config-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).expect("temp dir");
        Self(p)
    }

    pub(crate) fn path(&self) -> &Path {
        &self.0
    }

    pub(crate) fn write(&self, name: &str, text: impl AsRef<[u8]>) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).expect("write temp file");
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

pub(crate) fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// The fixture mission `name` (under `fixtures/missions/`, one or two folders deep) with its
/// vehicle and site references made absolute, so that it loads from any directory.
pub(crate) fn fixture_mission_text(name: &str) -> String {
    let f = fixtures();
    let text = std::fs::read_to_string(f.join("missions").join(name)).expect("fixture");
    text.replace("\"../../vehicles/", &format!("\"{}/vehicles/", f.display()))
        .replace("\"../../sites/", &format!("\"{}/sites/", f.display()))
        .replace("\"../vehicles/", &format!("\"{}/vehicles/", f.display()))
        .replace("\"../sites/", &format!("\"{}/sites/", f.display()))
}

/// The X-33 mission with absolute references, then `edit` applied.
pub(crate) fn x33_mission(edit: impl Fn(String) -> String) -> String {
    edit(fixture_mission_text("endo/x33-i51.6.ron"))
}

/// The X-33 mission with `block` written before its `initial_state`, loaded from `dir`.
fn x33_with_block(dir: &TempDir, block: &str) -> Result<MissionConfig, ConfigError> {
    let p = dir.write(
        "m.ron",
        x33_mission(|t| {
            t.replace("initial_state: OnPad", &format!("{block}\n    initial_state: OnPad"))
        }),
    );
    load_mission_file(&p)
}

fn err_of(r: Result<Loaded, ConfigError>) -> ConfigError {
    match r {
        Ok(_) => panic!("accepted"),
        Err(e) => e,
    }
}

#[cfg(unix)]
#[test]
fn dev_zero_is_refused_unread_as_a_file_and_as_a_reference() {
    let e = err_of(load_any(Path::new("/dev/zero")));
    assert!(matches!(e, ConfigError::Refused { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("is not a regular file (it is a character device)"), "{msg}");

    let dir = TempDir::new("dev-zero");
    let m = dir.write(
        "m.ron",
        x33_mission(|t| {
            t.replace(&format!("{}/vehicles/x33-surrogate.ron", fixtures().display()), "/dev/zero")
        }),
    );
    let e = err_of(load_any(&m));
    assert!(matches!(e, ConfigError::RefusedReference { .. }), "{e:?}");
    let msg = e.to_string();
    let first = msg.lines().next().unwrap_or_default();
    assert!(first.contains("m.ron:"), "{first}");
    assert!(first.contains("vehicle: referenced file /dev/zero is not a regular file"), "{first}");
}

#[cfg(unix)]
#[test]
fn directories_and_sockets_are_refused_with_what_they_are() {
    let dir = TempDir::new("special");
    let e = err_of(load_any(dir.path()));
    assert!(e.to_string().contains("(it is a directory)"), "{e}");
    let sock = dir.path().join("s.ron");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).expect("socket");
    let e = err_of(load_any(&sock));
    assert!(e.to_string().contains("is not a regular file (it is a socket)"), "{e}");
}

#[test]
fn a_file_over_the_size_limit_is_refused() {
    let dir = TempDir::new("large");
    let mut text = String::from("(schema: 1, name: \"");
    text.push_str(&"x".repeat(MAX_FILE_BYTES as usize));
    text.push_str("\")");
    let p = dir.write("big.ron", text);
    let e = err_of(load_any(&p));
    assert!(matches!(e, ConfigError::Refused { reason: Refusal::TooLarge, .. }), "{e:?}");
    assert!(e.to_string().contains("is larger than the 16 MiB limit for configuration files"));
}

#[test]
fn a_file_that_is_not_utf8_is_refused_with_the_offset() {
    let dir = TempDir::new("utf8");
    let p = dir.write("bin.ron", b"(schema: 1,\xff\xfe)");
    let e = err_of(load_any(&p));
    assert!(e.to_string().contains("is not UTF-8 text (invalid byte at offset 11)"), "{e}");
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let dir = TempDir::new("bom");
    let p = dir.write("bom.ron", format!("\u{feff}{}", x33_mission(|t| t)));
    match load_any(&p) {
        Ok(Loaded::Mission(m)) => assert_eq!(m.name, "x33-i51.6"),
        Ok(other) => panic!("not a mission: {other:?}"),
        Err(e) => panic!("{e}"),
    }
    let src = Source::from_text(Path::new("b.ron"), "\u{feff}LaunchSite(schema: 1)".into());
    assert_eq!(src.map.struct_name.as_deref(), Some("LaunchSite"));
    assert!(src.check_schema().is_ok());
}

/// The mission's initial mass far past the 1e7 kg bound is a range error naming the field;
/// the mission is rejected before any summary is computed (the Δv quadrature's own bound is
/// tested in `ascent_models::vehicle::timeline`).
#[test]
fn an_absurd_initial_mass_is_a_range_error() {
    let dir = TempDir::new("mass");
    for v in ["1e300", "1e12", "inf", "NaN", "-1e300"] {
        let p = dir.write(
            "m.ron",
            x33_mission(|t| {
                t.replace(
                    "initial_state: OnPad",
                    &format!("initial_mass_kg: {v},\n    initial_state: OnPad"),
                )
            }),
        );
        let e = err_of(load_any(&p));
        let msg = e.to_string();
        assert!(matches!(e, ConfigError::Invalid { .. }), "{v}: {msg}");
        assert!(msg.contains("initial_mass_kg = "), "{v}: {msg}");
        assert!(msg.contains("<= 1e7 kg"), "{v}: {msg}");
        assert!(msg.len() < 400, "{v}: the message is one short line: {msg}");
    }
}

#[test]
fn an_initial_mass_that_burns_too_long_names_the_burn_time() {
    // 9,000 t on the X-33's 660 kg/s: a last-stage burn of about 13,400 s.
    let dir = TempDir::new("burn");
    let p = dir.write(
        "m.ron",
        x33_mission(|t| {
            t.replace("initial_state: OnPad", "initial_mass_kg: 9e6,\n    initial_state: OnPad")
        }),
    );
    let msg = err_of(load_any(&p)).to_string();
    assert!(msg.contains("initial_mass_kg = 9000000 (the last stage's load becomes"), "{msg}");
    assert!(msg.contains("a load that burns in at most 10000 s"), "{msg}");
}

#[test]
fn a_stage_whose_load_lasts_too_long_is_refused() {
    let f = fixtures();
    let path = f.join("vehicles/x33-surrogate.ron");
    let text = std::fs::read_to_string(&path).expect("fixture");
    let text = text.replace("thrust_vac_newton: 1151500.0", "thrust_vac_newton: 1.0");
    let e = load_vehicle(&Source::from_text(&path, text)).expect_err("refused");
    let msg = e.to_string();
    assert!(msg.contains("stages[0].propellant_mass_kg = 108926 (a burn of"), "{msg}");
}

#[test]
fn another_kind_of_file_given_as_a_mission_says_what_it_is() {
    let f = fixtures();
    for (rel, what) in [
        ("aero/x33-lifting-body.ron", "an aero table"),
        ("vehicles/ares-i.ron", "a vehicle"),
        ("sites/ksc-lc39b.ron", "a launch site"),
        ("winds/ksc-february-114.ron", "a wind library"),
    ] {
        let e = load_mission_file(&f.join(rel)).expect_err("not a mission");
        let msg = e.to_string();
        assert!(matches!(e, ConfigError::NotAMission { .. }), "{rel}: {msg}");
        assert!(
            msg.contains(&format!("this file is {what}, not a mission; `ascent plan`")),
            "{rel}: {msg}"
        );
    }
    assert!(load_mission_file(&f.join("missions/endo/x33-i51.6.ron")).is_ok());
}

#[test]
fn wind_library_struct_name_is_accepted_and_a_wrong_one_is_named_in_words() {
    let lib = crate::wind_library::generate_ksc_february(
        "t",
        "test",
        crate::wind_library::default_ksc_february_params(),
        1,
        1,
    )
    .expect("library");
    let text = crate::wind_library::library_to_ron(&lib).expect("ron");
    let named = format!("WindLibrary{text}");
    let src = Source::from_text(Path::new("w.ron"), named);
    assert_eq!(detect_kind(&src).ok(), Some(FileKind::WindLibrary));
    crate::wind_library::library_from_source(&src).unwrap_or_else(|e| panic!("{e}"));
    let wrong = Source::from_text(Path::new("w.ron"), format!("Winds{text}"));
    let msg = crate::wind_library::library_from_source(&wrong).expect_err("wrong name").to_string();
    assert!(msg.contains("expected a wind library (`WindLibrary(...)`), found `Winds(`"), "{msg}");
    assert!(!msg.contains("Dto"), "{msg}");
}

/// Byte ranges of the numeric literals of a RON text (outside comments and strings).
fn numeric_literals(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            c if c.is_ascii_alphabetic() || c == b'_' => {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
            }
            c if c.is_ascii_digit() || c == b'-' || c == b'.' => {
                let start = i;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b"-+.".contains(&b[i])) {
                    i += 1;
                }
                if text[start..i].parse::<f64>().is_ok() {
                    out.push((start, i));
                }
            }
            _ => i += 1,
        }
    }
    out
}

/// Loads a source by its detected kind (what `load_any` does after reading).
fn load_source(src: &Source) -> Result<(), ConfigError> {
    match detect_kind(src)? {
        FileKind::Mission => load_mission(src).map(drop),
        FileKind::Vehicle => load_vehicle(src).map(drop),
        FileKind::Site => load_site(src).map(drop),
        FileKind::Aero => load_aero(src).map(drop),
        FileKind::WindLibrary => crate::wind_library::library_from_source(src).map(drop),
    }
}

/// Every numeric field of the fixtures (a sample of the long tables) rejects NaN, ±infinity
/// and ±1e300 with a one-line message that names the file and holds no Rust type names or
/// `Debug` text.
#[test]
fn every_numeric_field_rejects_non_finite_and_absurd_values() {
    let f = fixtures();
    let strap_on = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/strap-on-core.ron");
    let files = [
        f.join("missions/endo/x33-i51.6.ron"),
        f.join("missions/ares-i-iss.ron"),
        f.join("missions/rlv-mc.ron"),
        f.join("missions/exo/case-09.ron"),
        f.join("vehicles/ares-i.ron"),
        f.join("vehicles/rlv-two-stage.ron"),
        f.join("vehicles/super-x33-x37.ron"),
        f.join("sites/ksc-report.ron"),
        f.join("aero/ares-i.ron"),
        strap_on,
    ];
    const PER_FILE: usize = 40;
    let mut n_checked = 0;
    for path in &files {
        // Winds left out: the library is tested on its own, and is large.
        let text = std::fs::read_to_string(path)
            .expect("fixture")
            .replace("RandomFromLibrary(library: \"../winds/ksc-february-114.ron\")", "None");
        load_source(&Source::from_text(path, text.clone()))
            .unwrap_or_else(|e| panic!("{}: the unedited text must load: {e}", path.display()));
        let lits = numeric_literals(&text);
        let step = lits.len().div_ceil(PER_FILE).max(1);
        for &(a, b) in lits.iter().step_by(step) {
            for v in ["NaN", "inf", "-inf", "1e300", "-1e300"] {
                let edited = format!("{}{v}{}", &text[..a], &text[b..]);
                let r = load_source(&Source::from_text(path, edited));
                let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
                let literal = &text[a..b];
                let Err(e) = r else {
                    panic!("{name}: literal {literal} at byte {a} replaced by {v} was accepted")
                };
                let msg = e.to_string();
                let first = msg.lines().next().unwrap_or_default();
                assert!(first.contains(name), "{first}");
                for bad in ["Dto", " { ", "Some(", "\\\""] {
                    assert!(!msg.contains(bad), "{name}: {literal} -> {v}: {msg}");
                }
                n_checked += 1;
            }
        }
    }
    assert!(n_checked > 1000, "{n_checked} edits checked");
}

#[test]
fn the_locator_records_a_bounded_number_of_values() {
    let n = MAX_LOCATED_VALUES + 100;
    let mut text = String::with_capacity(2 * n + 20);
    text.push_str("(schema: 1, x: [");
    for _ in 0..n {
        text.push_str("0,");
    }
    text.push_str("])");
    let map = locate::FieldMap::scan(&text);
    assert!(map.truncated);
    assert!(map.n_located() <= MAX_LOCATED_VALUES + 1, "{}", map.n_located());
    assert_eq!(map.top_fields, ["schema", "x"]);
    assert!(map.location_of("x[5]").is_some());
    assert!(map.location_of(&format!("x[{}]", n - 1)).is_none(), "past the cap: not located");
    assert_eq!(map.location_or_parent(&format!("x[{}]", n - 1)), map.location_of("x"));
}

/// The attitude block: omitted = heads-up (listed as a default); `HeadsDown` and `HeadsUp` as
/// written; a misspelt convention or an unknown field is an error naming the field in words.
#[test]
fn the_attitude_block_defaults_to_heads_up_and_rejects_unknown_conventions() {
    use ascent_frames::RollConvention;
    let dir = TempDir::new("attitude");
    let with = |block: &str| x33_with_block(&dir, block);
    let m = with("").expect("no block");
    assert_eq!(m.attitude.body_frame, RollConvention::HeadsUp);
    assert!(m.defaults.iter().any(|d| d.starts_with("attitude.body_frame = HeadsUp")));
    let m = with("attitude: (body_frame: HeadsDown),").expect("heads-down");
    assert_eq!(m.attitude.body_frame, RollConvention::HeadsDown);
    assert!(!m.defaults.iter().any(|d| d.starts_with("attitude.")));
    let m = with("attitude: (body_frame: HeadsUp),").expect("heads-up");
    assert_eq!(m.attitude.body_frame, RollConvention::HeadsUp);
    assert_eq!(
        with("attitude: (),").expect("empty block").attitude.body_frame,
        RollConvention::HeadsUp
    );
    let msg = with("attitude: (body_frame: Inverted),").expect_err("unknown").to_string();
    assert!(msg.contains(": attitude") && msg.contains("unknown variant `Inverted`"), "{msg}");
    assert!(msg.contains("`HeadsUp`") && msg.contains("`HeadsDown`"), "{msg}");
    assert!(!msg.contains("Dto"), "{msg}");
    let msg = with("attitude: (roll_deg: 180.0),").expect_err("unknown field").to_string();
    assert!(msg.contains("unknown field `roll_deg`") && msg.contains("attitude"), "{msg}");
}

/// The `earth` block: WGS-84 by default; a mission's block sets the constants and places the
/// site on that body; a site's block is used when the mission has none; a value out of range
/// names the field and the range.
#[test]
fn the_earth_block_sets_the_mission_earth_and_its_site() {
    use super::earth::EarthOrigin;
    use ascent_frames::Earth;
    let dir = TempDir::new("earth");
    let with = |block: &str| x33_with_block(&dir, block);
    let m = with("").expect("no block");
    assert_eq!(m.earth.earth, Earth::WGS84);
    assert!(!m.earth.j2_gravity);
    assert_eq!(m.earth.origin, EarthOrigin::Default);
    assert!(m.defaults.iter().any(|d| d.starts_with("earth = WGS-84")));
    let wgs_radius = m.site.site.radius_m();

    let m = with("earth: (flattening: 0.0, rotation_rate_rad_s: 0.0, j2_gravity: true),")
        .expect("a sphere that does not turn");
    assert_eq!(m.earth.origin, EarthOrigin::Mission);
    assert!(m.earth.j2_gravity);
    assert_eq!(m.earth.earth.flattening, 0.0);
    assert_eq!(m.earth.earth.mu_m3_s2, Earth::WGS84.mu_m3_s2, "fields left out are WGS-84's");
    assert_eq!(m.site.site.earth(), &m.earth.earth, "the site is placed on the mission Earth");
    assert!((m.site.site.radius_m() - 6_378_137.0 - m.site.site.altitude_m()).abs() < 1e-6);
    assert!((m.site.site.radius_m() - wgs_radius).abs() > 1000.0);
    let (pad, _) = m.initial_eci_state().expect("pad state");
    assert_eq!(pad.v_m_s, nalgebra::Vector3::zeros(), "a still Earth carries the pad nowhere");
    assert!(!m.defaults.iter().any(|d| d.starts_with("earth =")));

    for (block, field, range) in [
        ("earth: (mu_m3_s2: 398600.4418),", "earth.mu_m3_s2", "1e11 to 1e18"),
        ("earth: (equatorial_radius_m: 6378.137),", "earth.equatorial_radius_m", "1e5 to 1e8"),
        ("earth: (rotation_rate_rad_s: 0.004178),", "earth.rotation_rate_rad_s", "-0.001 to"),
        ("earth: (flattening: 298.257),", "earth.flattening", "0 to 0.1"),
    ] {
        let msg = with(block).expect_err(block).to_string();
        assert!(msg.contains(field) && msg.contains(range), "{block}: {msg}");
        assert!(msg.contains("m.ron"), "{block}: the file is named: {msg}");
    }
    let msg = with("earth: (gm: 1.0),").expect_err("unknown field").to_string();
    assert!(msg.contains("unknown field `gm`"), "{msg}");

    // A site file's block is the mission's Earth when the mission has none.
    let site = dir.write(
        "site.ron",
        "LaunchSite(schema: 1, name: \"still\", provenance: \"test\", latitude_deg: 28.5, \
         longitude_deg: -80.6, earth: (rotation_rate_rad_s: 0.0))",
    );
    let p = dir.write(
        "m2.ron",
        x33_mission(|t| {
            let at = t.find("launch_site: \"").expect("launch_site field");
            let end = t[at + 14..].find('"').expect("closing quote") + at + 14;
            format!("{}launch_site: \"{}\"{}", &t[..at], site.display(), &t[end + 1..])
        }),
    );
    let m = load_mission_file(&p).expect("site with an earth block");
    assert_eq!(m.earth.origin, EarthOrigin::Site);
    assert_eq!(m.earth.earth.rotation_rate_rad_s, 0.0);
    assert_eq!(m.site.site.earth(), &m.earth.earth);
}
