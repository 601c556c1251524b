//! In-process tests of `ascent plan` and `ascent fly` (the binary only prints
//! [`super::CliOutput`]): the `--json` object has the required keys, `--out` writes the CSV and
//! the SVG, bad and unsupported missions exit non-zero with a message.

use super::*;
use crate::cli::fly::{FlyArgs, execute as fly_execute};
use crate::run::{FIGURE_FILE, TRAJECTORY_FILE};

fn mission_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(name)
}

fn json_of(out: &CliOutput) -> serde_json::Value {
    let lines: Vec<&str> = out.stdout.lines().collect();
    assert_eq!(lines.len(), 1, "one JSON object on one line: {}", out.stdout);
    serde_json::from_str(lines[0]).unwrap_or_else(|e| panic!("not JSON ({e}): {}", out.stdout))
}

fn check_required_keys(v: &serde_json::Value) {
    for key in ["converged", "final_mass_kg", "arcs", "insertion", "iterations"] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    let arcs = v["arcs"].as_array().expect("arcs is a list");
    assert!(!arcs.is_empty());
    for a in arcs {
        let kind = a["kind"].as_str().expect("kind");
        assert!(kind == "burn" || kind == "coast", "{kind}");
        assert!(a["duration_s"].as_f64().is_some(), "{a}");
    }
    for key in
        ["a_m", "e", "i_deg", "raan_deg", "argp_deg", "true_anomaly_deg", "r_m", "v_m_s", "fpa_deg"]
    {
        assert!(v["insertion"][key].as_f64().is_some(), "insertion.{key}: {v}");
    }
}

#[test]
fn plan_json_and_out_files() {
    let dir = std::env::temp_dir().join(format!("ascent-plan-test-{}", std::process::id()));
    let args = PlanArgs {
        json: true,
        out: Some(dir.clone()),
        ..PlanArgs::new(mission_path("exo/case-17.ron"))
    };
    let out = execute(&args);
    assert_eq!(out.code, EXIT_OK, "{out:?}");
    let v = json_of(&out);
    check_required_keys(&v);
    assert_eq!(v["converged"], serde_json::Value::Bool(true));
    assert_eq!(v["command"], "plan");
    assert_eq!(v["arcs"].as_array().unwrap().len(), 3);
    assert_eq!(v["files"].as_array().unwrap().len(), 2);
    let csv = std::fs::read_to_string(dir.join(TRAJECTORY_FILE)).expect("csv written");
    let header = csv.lines().next().unwrap();
    for col in
        ["t_s", "r_eci_x_m", "v_eci_z_m_s", "alt_m", "mass_kg", "u_eci_x", "pitch_deg", "yaw_deg"]
    {
        assert!(header.split(',').any(|c| c == col), "{col} not in {header}");
    }
    assert!(csv.lines().count() > 300, "{} rows", csv.lines().count());
    let svg = std::fs::read_to_string(dir.join(FIGURE_FILE)).expect("svg written");
    assert!(svg.starts_with("<?xml") && svg.contains("</svg>"));
    let _ = std::fs::remove_dir_all(&dir);
    // The human summary names the arcs and the orbit.
    let text = execute(&PlanArgs { json: false, out: None, ..args });
    assert_eq!(text.code, EXIT_OK);
    assert!(text.stdout.contains("coast") && text.stdout.contains("orbit:"), "{}", text.stdout);
}

#[test]
fn fly_json_has_the_required_keys_and_out_writes_files() {
    let dir = std::env::temp_dir().join(format!("ascent-fly-test-{}", std::process::id()));
    let args = FlyArgs {
        json: true,
        out: Some(dir.clone()),
        ..FlyArgs::new(mission_path("exo/case-39.ron"))
    };
    let out = fly_execute(&args);
    assert_eq!(out.code, EXIT_OK, "{out:?}");
    let v = json_of(&out);
    check_required_keys(&v);
    assert_eq!(v["command"], "fly");
    assert_eq!(v["failed_cycles"], 0);
    assert!(v["guidance_cycles"].as_u64().unwrap() > 100);
    assert!(dir.join(TRAJECTORY_FILE).is_file() && dir.join(FIGURE_FILE).is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_and_unsupported_missions_exit_nonzero_with_a_message() {
    let missing = execute(&PlanArgs {
        json: true,
        ..PlanArgs::new(PathBuf::from("/nonexistent/mission.ron"))
    });
    assert_eq!(missing.code, EXIT_INVALID, "{missing:?}");
    assert!(missing.stdout.is_empty());
    assert!(missing.stderr.contains("mission.ron"), "{}", missing.stderr);
    let endo =
        fly_execute(&FlyArgs { hold: Some(10.0), ..FlyArgs::new(mission_path("ares-i-iss.ron")) });
    assert_eq!(endo.code, EXIT_INVALID, "{endo:?}");
    assert!(
        endo.stderr.contains("RandomFromLibrary") && endo.stderr.contains("ares-i-iss.ron"),
        "{}",
        endo.stderr
    );
    let bad_hold =
        fly_execute(&FlyArgs { hold: Some(-1.0), ..FlyArgs::new(mission_path("exo/case-09.ron")) });
    assert_eq!(bad_hold.code, EXIT_INVALID, "{bad_hold:?}");
}

/// `ascent fly x33-i51.6.ron --json --wind-pair 0` with the committed library and the default
/// attitude law; `perfect_wind`: `--perfect-wind`.
fn fly_library_pair_0(perfect_wind: bool) -> serde_json::Value {
    let out = fly_execute(&FlyArgs {
        json: true,
        wind_pair: Some(0),
        wind_library: Some(mission_path("../winds/ksc-february-114.ron")),
        perfect_wind,
        ..FlyArgs::new(mission_path("endo/x33-i51.6.ron"))
    });
    assert_eq!(out.code, EXIT_OK, "{out:?}");
    json_of(&out)
}

#[test]
fn fly_perfect_wind_flies_a_library_pair_to_orbit() {
    // The report's Table 3 setting from the command line: the vehicle flies the smoothed
    // profile the guidance is told (pair 0 of the committed library).
    let v = fly_library_pair_0(true);
    assert_eq!(v["converged"], true);
    assert_eq!(v["failed_cycles"], 0);
    assert_eq!(v["wind_pair"], 0);
}

#[test]
fn fly_wind_pair_told_not_flown_flies_to_orbit() {
    // `ascent fly x33-i51.6.ron --wind-pair 0`: the guidance told the smoothed profile, the
    // vehicle flying the raw one (default attitude law, guidance module doc "Winds").
    let v = fly_library_pair_0(false);
    assert_eq!(v["converged"], true);
    assert_eq!(v["failed_cycles"], 0);
}

/// `--nodes N --accurate` on an endo mission prints the extrapolated final mass with its error
/// estimate from N / 2N / 4N intervals; on an exo mission both options are refused.
#[test]
fn endo_plan_nodes_and_accurate() {
    let args = |mission: &str, nodes, accurate| PlanArgs {
        no_fly: true,
        nodes,
        accurate,
        ..PlanArgs::new(mission_path(mission))
    };
    let out = execute(&args("endo/x33-i51.6.ron", Some(20), true));
    assert!(out.stdout.contains("80 intervals"), "{out:?}");
    assert!(out.stdout.contains("accurate:  m_f = ") && out.stdout.contains(" ± "), "{out:?}");
    assert!(out.stdout.contains("20 / 40 / 80 intervals"), "{out:?}");
    let bad = execute(&args("endo/x33-i51.6.ron", Some(2000), true));
    assert_ne!(bad.code, EXIT_OK, "{bad:?}");
    let exo = execute(&args("exo/case-17.ron", Some(50), false));
    assert_eq!(exo.code, crate::cli::EXIT_USAGE, "{exo:?}");
}

#[test]
fn angles_print_without_a_negative_zero_or_a_full_turn() {
    assert_eq!(angle_deg(-1e-9, 4), "0.0000°");
    assert_eq!(angle_deg(std::f64::consts::TAU - 1e-9, 4), "0.0000°");
    assert_eq!(angle_deg(-0.5_f64.to_radians(), 2), "-0.50°");
    assert_eq!(angle_deg(51.6_f64.to_radians(), 4), "51.6000°");
}
