//! The wrong successes of the past, as tests: missions that cannot be flown never exit 0 and
//! never say `"converged": true`; their first error line names the reason in physical terms.
//! Each test writes a mutated copy of a shipped fixture (references made absolute) into a
//! temporary directory.

use std::path::{Path, PathBuf};

use crate::cli::fly::{FlyArgs, execute as fly_execute};
use crate::cli::plan::{CliOutput, PlanArgs, execute as plan_execute};
use crate::cli::{EXIT_INFEASIBLE, EXIT_OK, EXIT_USAGE};

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// A temporary directory unique to the test.
fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ascent-verdict-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `fixture` (under fixtures/) with `replace` applied and its relative references made
/// absolute; returns its path.
fn mutated(dir: &Path, fixture: &str, replace: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(fixtures().join(fixture)).unwrap();
    for (from, to) in replace {
        assert!(text.contains(from), "{fixture} has no `{from}`");
        text = text.replacen(from, to, 1);
    }
    let own_dir = fixtures().join(fixture).parent().unwrap().to_path_buf();
    let text = text.replace("\"../", &format!("\"{}/../", own_dir.display()));
    let p = dir.join(Path::new(fixture).file_name().unwrap());
    std::fs::write(&p, text).unwrap();
    p
}

/// The x33-i51.6 mission on an X-33 loaded with 80 t of propellant instead of 108.9 t: its
/// optimum ends below the 31 t dry mass.
fn x33_with_80_t_of_propellant(tag: &str) -> PathBuf {
    let d = temp_dir(tag);
    let vehicle = mutated(
        &d,
        "vehicles/x33-surrogate.ron",
        &[("propellant_mass_kg: 108926.0", "propellant_mass_kg: 80000.0")],
    );
    mutated(
        &d,
        "missions/endo/x33-i51.6.ron",
        &[("\"../../vehicles/x33-surrogate.ron\"", &format!("\"{}\"", vehicle.display()))],
    )
}

fn plan(mission: PathBuf, json: bool) -> CliOutput {
    plan_execute(&PlanArgs { json, ..PlanArgs::new(mission) })
}

fn fly_args(mission: PathBuf) -> FlyArgs {
    FlyArgs { json: true, ..FlyArgs::new(mission) }
}

fn json(out: &CliOutput) -> serde_json::Value {
    serde_json::from_str(out.stdout.trim()).unwrap_or_else(|e| panic!("not JSON ({e}): {out:?}"))
}

#[test]
fn exo_inclination_below_the_latitude_is_not_a_success() {
    let d = temp_dir("i10");
    let m = mutated(
        &d,
        "missions/exo/case-09.ron",
        &[("inclination_deg: 51.6", "inclination_deg: 10.0")],
    );
    let out = plan(m, true);
    assert_ne!(out.code, EXIT_OK, "{out:?}");
    let v = json(&out);
    assert_eq!(v["converged"], false, "{v}");
    assert_eq!(v["feasible"], false, "{v}");
    assert!(v["reason"].as_str().unwrap().contains("propellant"), "{v}");
    assert!(v["propellant_margin_kg"].as_f64().unwrap() < 0.0, "{v}");
}

#[test]
fn a_perigee_below_the_surface_is_refused_before_the_solve() {
    let d = temp_dir("perigee");
    let m = mutated(
        &d,
        "missions/exo/case-09.ron",
        &[("perigee_altitude_m: 300000.0", "perigee_altitude_m: -400000")],
    );
    let out = plan(m.clone(), false);
    assert_eq!(out.code, EXIT_INFEASIBLE, "{out:?}");
    let first = out.stderr.lines().next().unwrap();
    assert!(
        first.contains("cannot reach the target") && first.contains("below the surface"),
        "{first}"
    );
    let out = fly_execute(&fly_args(m));
    assert_eq!(out.code, EXIT_INFEASIBLE, "{out:?}");
    assert_eq!(json(&out)["feasible"], false);
}

#[test]
fn an_x37_with_50_kg_of_propellant_is_infeasible_with_its_margin() {
    let d = temp_dir("x37");
    let vehicle = mutated(
        &d,
        "vehicles/super-x33-x37.ron",
        &[("propellant_mass_kg: 3628.74", "propellant_mass_kg: 50.0")],
    );
    let m = mutated(
        &d,
        "missions/exo/case-09.ron",
        &[
            ("\"../../vehicles/super-x33-x37.ron\"", &format!("\"{}\"", vehicle.display())),
            ("initial_mass_kg: 70000.0", "initial_mass_kg: 66421.31"),
            ("enforce_last_stage_propellant: false", "enforce_last_stage_propellant: true"),
        ],
    );
    // Proven before the solve: the Δv bound.
    let out = plan(m, true);
    assert_eq!(out.code, EXIT_INFEASIBLE, "{out:?}");
    let v = json(&out);
    assert_eq!(v["converged"], false, "{v}");
    assert!(v["reason"].as_str().unwrap().contains("not enough Δv"), "{v}");
    assert!(out.stderr.starts_with("error: ") && out.stderr.contains("short by"), "{}", out.stderr);
}

#[test]
fn an_endo_plan_below_the_dry_mass_is_infeasible() {
    let m = x33_with_80_t_of_propellant("x33-80t");
    let out = plan(m, true);
    assert_eq!(out.code, EXIT_INFEASIBLE, "{out:?}");
    let v = json(&out);
    assert_eq!(v["converged"], false, "{v}");
    assert!(v["final_mass_kg"].as_f64().unwrap() < 31_000.0, "{v}");
    assert!(v["reason"].as_str().unwrap().starts_with("not enough propellant"), "{v}");
}

#[test]
fn options_that_do_nothing_are_refused() {
    let exo = fixtures().join("missions/exo/case-09.ron");
    let out = fly_execute(&FlyArgs { wind_pair: Some(0), ..fly_args(exo.clone()) });
    assert_eq!(out.code, EXIT_USAGE, "{out:?}");
    assert!(out.stderr.contains("--wind-pair"), "{}", out.stderr);
    let endo = fixtures().join("missions/endo/x33-i51.6.ron");
    let out = fly_execute(&FlyArgs { perfect_wind: true, ..fly_args(endo) });
    assert_eq!(out.code, EXIT_USAGE, "{out:?}");
    assert!(out.stderr.contains("--perfect-wind needs a wind pair"), "{}", out.stderr);
}

#[test]
fn a_good_plan_is_verified_in_the_full_dynamics() {
    let out = plan(fixtures().join("missions/exo/case-09.ron"), true);
    assert_eq!(out.code, EXIT_OK, "{out:?}");
    let v = json(&out);
    assert_eq!(v["feasible"], true, "{v}");
    assert_eq!(v["flown"]["inserted"], true, "{v}");
    assert!(v["flown"]["insertion_error"]["da_m"].as_f64().unwrap().abs() < 1.0, "{v}");
    assert_eq!(v["mission"], "exo-case-09");
}

#[test]
fn check_proves_an_infeasible_optimum_out_of_reach() {
    let m = x33_with_80_t_of_propellant("check-x33-80t");
    let out = crate::cli::check::check_files_with(std::slice::from_ref(&m), true);
    let r = out[0].result.as_ref().expect("valid file");
    assert_eq!(r.unreachable.len(), 1, "{r:?}");
    assert!(r.unreachable[0].contains("not enough propellant"), "{:?}", r.unreachable);
    // Without the solve, the bounds alone cannot tell.
    let out = crate::cli::check::check_files_with(&[m], false);
    assert!(out[0].result.as_ref().unwrap().unreachable.is_empty());
}
