//! The `ascent` binary: exit codes and messages of `ascent check`.

use std::process::Command;

use crate::support::{broken, fixture, fixtures};

fn ascent() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ascent"))
}

#[test]
fn check_on_a_broken_file_exits_1_and_prints_the_message() {
    let out = ascent().arg("check").arg(broken("negative-mass.ron")).output().expect("runs");
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("negative-mass.ron:15:") && err.contains("stages[1].dry_mass_kg = -50"),
        "stderr: {err}"
    );
    assert!(err.contains("allowed: > 0"), "stderr: {err}");
}

#[test]
fn check_reports_every_broken_file_of_a_directory() {
    let dir = broken("");
    let out = ascent().arg("check").arg(&dir).output().expect("runs");
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("0 valid, 10 invalid"), "stdout: {stdout}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.matches("error: ").count(), 10, "stderr: {err}");
}

#[test]
fn check_on_good_files_exits_0_with_a_summary() {
    let out = ascent()
        .arg("check")
        .arg(fixture("missions/endo/x33-i51.6.ron"))
        .arg(fixture("vehicles/ares-i.ron"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let s = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "valid mission \"x33-i51.6\"",
        "launch azimuth",
        "ideal dv",
        "T/W at ignition",
        "left to defaults",
        "626.74 N rad/m^2 (750.0 psf-deg)",
        "18194.4 Pa (380.0 psf)",
        "valid vehicle \"Ares I CLV\"",
        "2 valid, 0 invalid",
    ] {
        assert!(s.contains(needle), "stdout lacks {needle:?}:\n{s}");
    }
}

#[test]
fn check_whole_fixture_tree_is_valid_and_json_parses() {
    let out = ascent().args(["check", "--json"]).arg(fixtures()).output().expect("runs");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON output");
    assert_eq!(v["valid"], serde_json::Value::Bool(true));
    assert_eq!(v["n_invalid"], serde_json::json!(0));
}

#[test]
fn usage_errors_exit_2() {
    let out = ascent().arg("check").output().expect("runs");
    assert_eq!(out.status.code(), Some(2), "no paths: {out:?}");
    let out = ascent().args(["check", "/no/such/path.ron"]).output().expect("runs");
    assert_eq!(out.status.code(), Some(2), "missing path: {out:?}");
    let out = ascent().arg("frobnicate").output().expect("runs");
    assert_eq!(out.status.code(), Some(2), "unknown command: {out:?}");
}
