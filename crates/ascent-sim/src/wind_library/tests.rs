//! Tests of the wind-library format and of the committed `fixtures/winds/ksc-february-114.ron`.

use std::path::PathBuf;

use super::*;

/// Half the file resolution plus rounding slack (m/s): a regenerated value must round to the
/// written one.
const REGEN_TOL_M_S: f64 = 0.5 * ROUNDING_M_S + 1e-9;

fn committed() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..").join(KSC_FEBRUARY_LIBRARY_PATH)
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn regress_committed_library_has_114_pairs_and_regenerates_from_its_seed() {
    let lib = read_library(&committed()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(lib.pairs.len(), KSC_FEBRUARY_PAIR_COUNT);
    let g = lib.generator.as_ref().expect("the committed library records its generator");
    assert_eq!(g.master_seed, KSC_FEBRUARY_MASTER_SEED);
    let generator = KscFebruaryGenerator::new(g.params.clone()).unwrap();
    for k in [0usize, 1, 57, 113] {
        let regen = generator.generate_indexed(g.master_seed, k as u64);
        let file = &lib.pairs[k];
        assert_eq!(regen.actual.alt_m(), file.actual.alt_m());
        for (which, a, b) in
            [("guidance", &regen.guidance, &file.guidance), ("actual", &regen.actual, &file.actual)]
        {
            let de = max_abs_diff(a.east_m_s(), b.east_m_s());
            let dn = max_abs_diff(a.north_m_s(), b.north_m_s());
            assert!(
                de <= REGEN_TOL_M_S && dn <= REGEN_TOL_M_S,
                "pair {k} {which}: max |diff| east {de}, north {dn}"
            );
        }
    }
    // The recorded parameters are the note's defaults (what `cargo xtask gen-winds` uses).
    assert_eq!(g.params, default_ksc_february_params());
}

#[test]
fn write_then_read_round_trips_within_rounding() {
    let lib = generate_ksc_february("t", "test", default_ksc_february_params(), 5, 3).unwrap();
    let dir = std::env::temp_dir().join(format!("ascent-wind-lib-{}", std::process::id()));
    let path = dir.join("three.ron");
    write_library(&path, &lib).unwrap();
    let back = read_library(&path).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(back.name, "t");
    assert_eq!(back.generator, lib.generator);
    for (a, b) in lib.pairs.iter().zip(&back.pairs) {
        assert!(max_abs_diff(a.actual.east_m_s(), b.actual.east_m_s()) <= REGEN_TOL_M_S);
        assert!(max_abs_diff(a.guidance.north_m_s(), b.guidance.north_m_s()) <= REGEN_TOL_M_S);
    }
}

fn parse_text(text: &str) -> Result<WindLibrary, ConfigError> {
    let src = Source::from_text(Path::new("bad.ron"), text.to_string());
    let dto: WindLibraryDto = src.parse()?;
    from_dto(&src, dto)
}

const SMALL: &str = "(
  schema: 1,
  name: \"x\",
  provenance: \"y\",
  alt_m: [0.0, 100.0, 200.0],
  pairs: [
    (index: 0,
     guidance: (east_m_s: [1.0, 2.0, 3.0], north_m_s: [0.0, 0.0, 0.0]),
     actual: (east_m_s: [1.0, 2.0, 3.0], north_m_s: [0.0, 0.0, 0.0])),
  ],
)";

#[test]
fn small_hand_written_library_loads() {
    let lib = parse_text(SMALL).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(lib.pairs.len(), 1);
    assert!(lib.generator.is_none());
    assert_eq!(lib.pairs[0].actual.at_alt(100.0).east_m_s, 2.0);
}

#[test]
fn errors_name_line_and_field() {
    // Wrong length of one component: names the file, the line of the field, and the field.
    let bad = SMALL.replace("actual: (east_m_s: [1.0, 2.0, 3.0]", "actual: (east_m_s: [1.0, 2.0]");
    let err = parse_text(&bad).unwrap_err();
    let e = err.to_string();
    assert!(matches!(&err, ConfigError::Invalid { site, .. } if site.location.is_some()), "{e}");
    assert!(e.starts_with("bad.ron:") && e.contains("pairs[0].actual.east_m_s = 2 values"), "{e}");
    // Unknown field: rejected by deny_unknown_fields, with its position.
    let bad = SMALL.replace("name: \"x\",", "name: \"x\", colour: 3,");
    let e = parse_text(&bad).unwrap_err().to_string();
    assert!(e.contains("bad.ron:3:") && e.contains("colour"), "{e}");
    // A non-finite value, and one past the physical bound, name the value's own path.
    for v in ["inf", "NaN", "1000.0"] {
        let bad = SMALL.replace(
            "north_m_s: [0.0, 0.0, 0.0]),\n     actual",
            &format!("north_m_s: [0.0, {v}, 0.0]),\n     actual"),
        );
        let e = parse_text(&bad).unwrap_err().to_string();
        assert!(
            e.contains("pairs[0].guidance.north_m_s[1] = ")
                && e.contains("is out of range (allowed: -300 to 300 m/s)"),
            "{e}"
        );
    }
    // Non-increasing grid.
    let bad = SMALL.replace("[0.0, 100.0, 200.0]", "[0.0, 100.0, 100.0]");
    let e = parse_text(&bad).unwrap_err().to_string();
    assert!(e.contains("alt_m") && e.contains("strictly increasing"), "{e}");
    // Wrong schema.
    let e = parse_text(&SMALL.replace("schema: 1", "schema: 2")).unwrap_err().to_string();
    assert!(e.contains("schema"), "{e}");
    // Index out of order.
    let e = parse_text(&SMALL.replace("index: 0", "index: 4")).unwrap_err().to_string();
    assert!(e.contains("pairs[0].index"), "{e}");
}
