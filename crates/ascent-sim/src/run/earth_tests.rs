//! Missions about another Earth: the constants of a mission's `earth` block reach the guidance
//! (scales, ω̄_E), the simulator (gravity, geodesy, the rotating atmosphere, the pad), the
//! target altitudes and the printed elements together. The oracle is the insertion itself: the
//! errors are computed in the full dynamics with the mission's μ and R₀, so a part still on
//! WGS-84 would miss by tens of metres per second.

use super::*;
use crate::config::load_mission_file;
use crate::config::tests::{TempDir, fixture_mission_text};
use ascent_frames::Earth;

/// The fixture mission `name` (under `fixtures/missions/`) with absolute references and
/// `block` inserted before its `initial_state`.
fn with_block(dir: &TempDir, name: &str, block: &str) -> crate::config::MissionConfig {
    let text = fixture_mission_text(name).replacen(
        "initial_state:",
        &format!("{block}\n    initial_state:"),
        1,
    );
    let p = dir.write("mission.ron", text);
    load_mission_file(&p).unwrap_or_else(|e| panic!("{name} with {block}: {e}"))
}

fn assert_inserts(r: &FlyReport, what: &str) {
    assert!(r.inserted && r.verdict.feasible(), "{what}: {:?} {:?}", r.outcome, r.verdict);
    assert_eq!(r.guidance.n_failures, 0, "{what}: {:?}", r.failures);
    let e = &r.insertion_error;
    assert!(e.dr_m.unwrap().abs() < 1.0, "{what}: {e:?}");
    assert!(e.dv_m_s.unwrap().abs() < 0.1, "{what}: {e:?}");
    assert!(e.di_rad.unwrap().abs().to_degrees() < 1e-3, "{what}: {e:?}");
}

/// Exo case 39 (Mode 46) about a heavier, larger body: it inserts on that body's target
/// (r = R₀ + 122 km, V = 7500 m/s, in its own dynamics), 21.9 km higher than on WGS-84.
#[test]
fn an_exo_mission_flies_to_its_target_about_another_earth() {
    let dir = TempDir::new("earth-exo");
    let wgs = fly(&with_block(&dir, "exo/case-39.ron", ""), &FlyOptions::standard()).unwrap();
    let m = with_block(
        &dir,
        "exo/case-39.ron",
        "earth: (mu_m3_s2: 4.0e14, equatorial_radius_m: 6400000.0, rotation_rate_rad_s: 0.0),",
    );
    assert_eq!(m.earth.earth.mu_m3_s2, 4.0e14);
    let other = fly(&m, &FlyOptions::standard()).unwrap();
    assert_inserts(&wgs, "WGS-84");
    assert_inserts(&other, "other Earth");
    assert_eq!(other.earth, m.earth.earth);
    let dr = other.insertion.radius_m - wgs.insertion.radius_m;
    assert!((dr - (6_400_000.0 - 6_378_137.0)).abs() < 2.0, "radius moved by {dr} m");
    // The elements are those of the mission's μ: vis-viva closes with 4.0e14, not WGS-84's.
    let el = other.insertion.elements.unwrap();
    let (r, v) = (other.insertion.radius_m, other.insertion.speed_m_s);
    let a = 1.0 / (2.0 / r - v * v / 4.0e14);
    assert!(
        (el.semi_major_axis_m - a).abs() < 1e-3 * a.abs().max(1.0),
        "{} vs {a}",
        el.semi_major_axis_m
    );
}

/// The RLV from the pad of the report's spherical Earth (§4.4: flattening 0), turning 10 %
/// faster than the Earth: the guidance models the air as turning at that rate (ω̄_E in the
/// plumbline frame), the pad moves with it, the heights are spherical, and the linked guidance
/// inserts on the Table 15 orbit with a little more mass than on WGS-84 (the faster turn gives
/// more eastward speed). On a sphere that does not turn at all the same vehicle runs out of
/// propellant 142 m/s short: the Earth's ≈ 270 m/s boost along this azimuth is more
/// than its margin (checked by hand; not a test, it is the physics of the vehicle).
#[test]
fn the_rlv_flies_from_the_pad_of_a_faster_sphere() {
    let dir = TempDir::new("earth-rlv");
    let omega = 1.1 * Earth::WGS84.rotation_rate_rad_s;
    let m = with_block(
        &dir,
        "rlv-nominal.ron",
        &format!("earth: (flattening: 0.0, rotation_rate_rad_s: {omega:e}),"),
    );
    let setup = crate::setup::linked_setup(&m, None).unwrap();
    assert!((setup.endo.earth_rotation_p_rad_s.norm() - omega).abs() < 1e-18);
    assert_eq!(setup.endo.scales, m.earth.earth.scales());
    let r = fly(&m, &FlyOptions::standard()).unwrap();
    assert_inserts(&r, "faster sphere");
    let s0 = &r.trajectory.samples[0];
    let pad_speed = omega * s0.r_eci_m.x.hypot(s0.r_eci_m.y);
    assert!(
        (s0.v_eci_m_s.norm() - pad_speed).abs() < 1e-6,
        "{} vs {pad_speed}",
        s0.v_eci_m_s.norm()
    );
    // The geodetic altitude of a sphere is |r| − R₀ (the recorder uses the mission's Earth).
    let s = r.trajectory.samples.last().unwrap();
    let spherical = s.r_eci_m.norm() - Earth::WGS84.equatorial_radius_m;
    assert!((s.geodetic_alt_m - spherical).abs() < 1e-6, "{} vs {spherical}", s.geodetic_alt_m);
    let wgs = fly(&with_block(&dir, "rlv-nominal.ron", ""), &FlyOptions::standard()).unwrap();
    assert!(r.final_mass_kg > wgs.final_mass_kg, "{} vs {}", r.final_mass_kg, wgs.final_mass_kg);
}

/// J2 in the simulator (`earth.j2_gravity`), which the guidance does not model: the RLV from
/// the pad still inserts with no failed cycle, and the flight differs from the central field's.
#[test]
fn the_rlv_flies_through_j2_it_is_not_told_of() {
    let dir = TempDir::new("earth-j2");
    let central = fly(&with_block(&dir, "rlv-nominal.ron", ""), &FlyOptions::standard()).unwrap();
    let m = with_block(&dir, "rlv-nominal.ron", "earth: (j2_gravity: true),");
    assert!(m.earth.j2_gravity && m.earth.earth == Earth::WGS84);
    let j2 = fly(&m, &FlyOptions::standard()).unwrap();
    assert_inserts(&central, "central");
    assert_inserts(&j2, "J2");
    let dm = j2.final_mass_kg - central.final_mass_kg;
    assert!(dm.abs() > 0.01, "J2 must change the flight: Δm = {dm} kg");
}
