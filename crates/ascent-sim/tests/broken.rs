//! Each broken file is rejected, and the message names the file, the field path (or position)
//! and the allowed range.

use ascent_sim::config::{ConfigError, load_any};

use crate::support::broken;

/// Loads a broken file and checks that its message contains every substring.
#[track_caller]
fn check(name: &str, expected: &[&str]) -> ConfigError {
    let path = broken(name);
    let err = match load_any(&path) {
        Ok(l) => panic!("{name} was accepted: {l:?}"),
        Err(e) => e,
    };
    let msg = err.to_string();
    assert!(msg.contains(name), "message does not name the file {name}: {msg}");
    for s in expected {
        assert!(msg.contains(s), "message for {name} lacks {s:?}: {msg}");
    }
    err
}

#[test]
fn wrong_type_names_field_line_and_expected_type() {
    let e = check("wrong-type.ron", &["stages[0].dry_mass_kg", ":9:", "float"]);
    assert!(matches!(e, ConfigError::Parse { .. }), "{e:?}");
}

#[test]
fn unknown_field_lists_the_allowed_fields() {
    let e = check("unknown-field.ron", &["stages[0]", ":9:", "dry_mass", "dry_mass_kg"]);
    assert!(matches!(e, ConfigError::Parse { .. }), "{e:?}");
}

#[test]
fn negative_mass_names_path_value_and_range() {
    let e = check(
        "negative-mass.ron",
        &["negative-mass.ron:15:", "stages[1].dry_mass_kg", "-50", "allowed: > 0"],
    );
    assert!(matches!(e, ConfigError::Invalid { .. }), "{e:?}");
}

#[test]
fn bad_isp_names_the_engine() {
    check(
        "bad-isp.ron",
        &["bad-isp.ron:13:", "stages[0].engines[1].isp_vac_s", "-3", "1 to 2000 s"],
    );
}

#[test]
fn out_of_range_angle_names_range_in_degrees() {
    check("out-of-range-angle.ron", &["target.inclination_deg", "200", "0 to 180 deg", ":9:"]);
    check("site-latitude.ron", &["latitude_deg", "95", "strictly between -90 and 90 deg", ":6:"]);
}

#[test]
fn missing_reference_names_the_field_and_the_resolved_path() {
    let e = check("missing-file.ron", &["vehicle", "no-such-vehicle.ron", ":6:"]);
    assert!(matches!(e, ConfigError::MissingReference { .. }), "{e:?}");
}

#[test]
fn unknown_schema_is_reported_before_unknown_fields() {
    let e = check("unknown-schema.ron", &["schema", "version 2", "allowed: 1", ":3:"]);
    assert!(matches!(e, ConfigError::UnknownSchema { found: 2, .. }), "{e:?}");
}

#[test]
fn reference_of_the_wrong_kind_is_named() {
    let e = check(
        "broken-aero-ref.ron",
        &["stages[0].aero", "launch-site file", "expected a aero-table file"],
    );
    assert!(matches!(e, ConfigError::WrongKind { .. }), "{e:?}");
}

#[test]
fn syntax_error_has_a_position() {
    let e = check("syntax.ron", &["syntax.ron:"]);
    assert!(matches!(e, ConfigError::Parse { .. }), "{e:?}");
}

#[test]
fn garbage_never_panics() {
    use ascent_sim::config::{Source, detect_kind, load_mission, load_site, load_vehicle};
    let samples = [
        "",
        "(",
        "Mission(schema: 1)",
        "Vehicle(schema: 1, stages: [])",
        "(schema: 1, stages: [(engines: [Solid(thrust_curve: (time_s: [], thrust_vac_newton: []))])])",
        "LaunchSite(schema: -1)",
        "(schema: 99999999999999999999)",
        "(schema: 1, latitude_deg: nan, longitude_deg: inf, name: \"\", provenance: \"\")",
        "/* unterminated",
        "r#\"",
    ];
    for s in samples {
        let src = Source::from_text(std::path::Path::new("garbage.ron"), s.to_string());
        let _ = detect_kind(&src);
        assert!(load_mission(&src).is_err());
        assert!(load_vehicle(&src).is_err());
        assert!(load_site(&src).is_err());
    }
}
