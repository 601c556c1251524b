//! Tests of the Monte Carlo campaign: the draws are a function of (seed, k) only, the draws
//! reach the flown vehicle, and the campaign files are the same bytes for any thread count and
//! any sharding.

use std::path::PathBuf;

use super::*;
use crate::config::MissionConfig;
use crate::config::load_mission_file;
use crate::config::monte_carlo::{DispersionParameter, DispersionScale};

fn mission(name: &str) -> MissionConfig {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(name);
    load_mission_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_draw_depends_on_the_seed_and_the_run_index_only() {
    let m = mission("ares-i-iss.ron");
    let seed = m.monte_carlo.as_ref().unwrap().seed;
    let a = draw_run(&m, 114, seed, 7);
    let b = draw_run(&m, 114, seed, 7);
    assert_eq!(a, b);
    let c = draw_run(&m, 114, seed, 8);
    assert_ne!(a.seed, c.seed);
    assert_ne!(a.density_seed, c.density_seed);
    assert!(a.dispersions.iter().zip(&c.dispersions).all(|(x, y)| x.delta != y.delta));
    assert_ne!(draw_run(&m, 114, seed + 1, 7), a, "the master seed matters");
    assert_eq!(a.dispersions.len(), 6);
    assert!(a.wind_pair.unwrap() < 114);
    // Table 19: the C_A / C_N factors are uniform within ±1 %.
    for k in 0..200 {
        let d = draw_run(&m, 114, seed, k);
        assert!(d.dispersions[4].delta.abs() <= 0.01 && d.dispersions[5].delta.abs() <= 0.01);
    }
}

#[test]
fn the_sampled_sigmas_match_the_mission_file() {
    // 2000 draws of the RLV's Table 16 thrust sigma 23,803.5 N: the sample sigma is within
    // 5 standard errors (σ/√(2N) = 1.6 %) of it, the mean within 5 σ/√N.
    let m = mission("rlv-mc.ron");
    let seed = m.monte_carlo.as_ref().unwrap().seed;
    let n = 2000;
    let x: Vec<f64> = (0..n).map(|k| draw_run(&m, 114, seed, k).dispersions[3].delta).collect();
    let mean = x.iter().sum::<f64>() / n as f64;
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let sigma = 23_803.5;
    assert!((sd / sigma - 1.0).abs() < 5.0 / (2.0 * n as f64).sqrt(), "sd {sd}");
    assert!(mean.abs() < 5.0 * sigma / (n as f64).sqrt(), "mean {mean}");
}

#[test]
fn a_thrust_draw_changes_the_flown_thrust_and_not_the_guidance_model() {
    let m = mission("rlv-mc.ron");
    let nominal = &m.model;
    let t0 = nominal.stages()[0].engines()[0].propulsion.vacuum_thrust_newton(0.0, 1.0);
    let draws = [DrawnDispersion {
        parameter: DispersionParameter::ThrustVac(0),
        scale: DispersionScale::Relative,
        delta: 0.01,
    }];
    let v = dispersed_vehicle(nominal, &draws).unwrap();
    let t1 = v.stages()[0].engines()[0].propulsion.vacuum_thrust_newton(0.0, 1.0);
    assert!((t1 / t0 - 1.01).abs() < 1e-12, "{t1} / {t0}");
    // No mass-flow draw: I_sp nominal, so the mass flow follows the thrust.
    let m0 = nominal.stages()[0].engines()[0].propulsion.mass_flow_kg_s(0.0, 1.0);
    let m1 = v.stages()[0].engines()[0].propulsion.mass_flow_kg_s(0.0, 1.0);
    assert!((m1 / m0 - 1.01).abs() < 1e-12);
    // The mission (the guidance's model) is untouched.
    let t_again = m.model.stages()[0].engines()[0].propulsion.vacuum_thrust_newton(0.0, 1.0);
    assert_eq!(t_again, t0);
    // An absolute Table 16 draw of +23,803.5 N on the 4-engine stage total.
    let abs = [DrawnDispersion {
        parameter: DispersionParameter::ThrustVac(0),
        scale: DispersionScale::Absolute,
        delta: 23_803.5,
    }];
    let v = dispersed_vehicle(nominal, &abs).unwrap();
    let count = f64::from(v.stages()[0].engines()[0].count);
    let t2 = v.stages()[0].engines()[0].propulsion.vacuum_thrust_newton(0.0, 1.0);
    assert!((count * (t2 - t0) - 23_803.5).abs() < 1e-6, "{}", count * (t2 - t0));
}

#[test]
fn a_solid_burn_rate_draw_keeps_the_grain_and_shortens_the_burn() {
    let m = mission("ares-i-iss.ron");
    let srb = |v: &ascent_models::vehicle::Vehicle| match &v.stages()[0].engines()[0].propulsion {
        ascent_models::propulsion::Propulsion::Solid(c) => c.clone(),
        ascent_models::propulsion::Propulsion::Liquid(_) => panic!("the Ares I SRB is solid"),
    };
    let c0 = srb(&m.model);
    let draws = [
        DrawnDispersion {
            parameter: DispersionParameter::MassFlow(0),
            scale: DispersionScale::Relative,
            delta: 0.01,
        },
        DrawnDispersion {
            parameter: DispersionParameter::ThrustVac(0),
            scale: DispersionScale::Relative,
            delta: 0.005,
        },
    ];
    let c1 = srb(&dispersed_vehicle(&m.model, &draws).unwrap());
    assert!((c1.total_propellant_kg() / c0.total_propellant_kg() - 1.0).abs() < 1e-9);
    assert!((c1.burn_time_s() * 1.01 / c0.burn_time_s() - 1.0).abs() < 1e-9);
    assert!(
        (c1.effective_vacuum_isp_s() / c0.effective_vacuum_isp_s() - 1.005 / 1.01).abs() < 1e-9
    );
    let t = 30.0;
    assert!((c1.vacuum_thrust_newton(t) / c0.vacuum_thrust_newton(1.01 * t) - 1.005).abs() < 1e-9);
}

#[test]
fn an_isp_draw_sets_the_mass_flow_at_the_dispersed_thrust() {
    let m = mission("ares-i-iss.ron");
    let j2x = |v: &ascent_models::vehicle::Vehicle| v.stages()[1].engines()[0].propulsion.clone();
    let draws = [
        DrawnDispersion {
            parameter: DispersionParameter::ThrustVac(1),
            scale: DispersionScale::Relative,
            delta: 0.002,
        },
        DrawnDispersion {
            parameter: DispersionParameter::IspVac(1),
            scale: DispersionScale::Absolute,
            delta: 0.7,
        },
    ];
    let (p0, p1) = (j2x(&m.model), j2x(&dispersed_vehicle(&m.model, &draws).unwrap()));
    let isp = |p: &ascent_models::propulsion::Propulsion| {
        p.vacuum_thrust_newton(0.0, 1.0) / (p.g0_m_s2() * p.mass_flow_kg_s(0.0, 1.0))
    };
    assert!((isp(&p1) - isp(&p0) - 0.7).abs() < 1e-9, "{} {}", isp(&p1), isp(&p0));
    assert!(
        (p1.vacuum_thrust_newton(0.0, 1.0) / p0.vacuum_thrust_newton(0.0, 1.0) - 1.002).abs()
            < 1e-12
    );
}

#[test]
fn a_draw_reaches_the_flown_models() {
    let m = mission("ares-i-iss.ron");
    let pairs = crate::wind_library::load_library(match &m.winds {
        crate::config::settings::WindSelection::RandomFromLibrary { library } => library,
        _ => panic!("ares-i-iss draws its winds"),
    })
    .unwrap();
    let d = draw_run(&m, pairs.len(), 1, 3);
    let a = apply(&m, &d, &pairs).unwrap();
    assert_eq!(a.wind.as_ref().map(|w| w.index), d.wind_pair);
    let aero = a.flown.aero.unwrap();
    assert_eq!(aero.c_a_factor(), 1.0 + d.dispersions[4].delta);
    assert_eq!(aero.c_n_factor(), 1.0 + d.dispersions[5].delta);
    assert_eq!(a.flown.atmosphere.as_ref().map(|x| x.seed), Some(d.density_seed));
    assert!(a.flown.vehicle.is_some() && a.flown.vehicle.as_ref() != Some(&m.model));
}

#[test]
fn shards_parse_and_partition_the_runs() {
    let s: Shard = "1/3".parse().unwrap();
    assert_eq!(s, Shard { index: 1, count: 3 });
    assert!(s.contains(4) && !s.contains(3));
    for bad in ["3/3", "1", "a/2", "0/0", "-1/2"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
    assert_eq!(wilson_interval(0, 0), [0.0, 1.0]);
    let [lo, hi] = wilson_interval(500, 500);
    assert!((lo - 0.99237).abs() < 1e-4 && hi == 1.0, "{lo}");
}

#[test]
fn duplicate_or_conflicting_dispersions_are_refused() {
    let mut m = mission("ares-i-iss.ron");
    let mc = m.monte_carlo.as_mut().unwrap();
    let mut d = mc.dispersions[3];
    d.parameter = DispersionParameter::MassFlow(1);
    mc.dispersions.push(d);
    let e = run_campaign(&m, 1, 1, 1, Shard::ALL).unwrap_err().to_string();
    assert!(e.contains("monte_carlo.dispersions[6].parameter") && e.contains("one of them"), "{e}");
}

fn campaign_csv(m: &MissionConfig, threads: usize, shard: Shard) -> (RunTable, String) {
    let seed = m.monte_carlo.as_ref().unwrap().seed;
    let rows = run_campaign(m, 4, seed, threads, shard).unwrap();
    let table = RunTable { dispersion_columns: dispersion_columns(m).unwrap(), rows };
    let csv = table.runs_csv().unwrap();
    (table, csv)
}

/// 4 dispersed Ares I runs: one thread, two threads, and three shards merged give the same
/// `runs.csv`, `summary.json` and `summary.md` bytes; every run is recorded.
#[test]
fn a_campaign_is_the_same_for_any_thread_count_and_sharding() {
    let m = mission("ares-i-iss.ron");
    let seed = m.monte_carlo.as_ref().unwrap().seed;
    let (t1, one) = campaign_csv(&m, 1, Shard::ALL);
    let (_, two) = campaign_csv(&m, 2, Shard::ALL);
    assert_eq!(one, two);
    assert_eq!(t1.rows.iter().map(|r| r.run).collect::<Vec<_>>(), [0, 1, 2, 3]);
    assert!(t1.rows.iter().all(|r| r.r_m.is_finite()), "every run flew: {:?}", t1.rows);
    let base = std::env::temp_dir().join(format!("ascent-mc-test-{}", std::process::id()));
    let mut dirs = Vec::new();
    for k in 0..3 {
        let shard = Shard { index: k, count: 3 };
        let (table, _) = campaign_csv(&m, 1, shard);
        assert!(table.rows.iter().all(|r| r.run % 3 == k));
        let summary = CampaignSummary::new(&m.name, seed, 4, Some(shard.to_string()), &table);
        let dir = base.join(format!("shard-{k}"));
        write_campaign(&dir, &table, &summary).unwrap();
        dirs.push(dir);
    }
    let merged = merge_dirs(&dirs).unwrap();
    assert_eq!(merged.table.runs_csv().unwrap(), one);
    let single = CampaignSummary::new(&m.name, seed, 4, None, &t1);
    assert_eq!(merged.summary.json().unwrap(), single.json().unwrap());
    assert_eq!(merged.summary.markdown(), single.markdown());
    // The figures too: the shards' traces merged are the unsharded campaign's, byte for byte.
    let whole = base.join("whole");
    let joined = base.join("merged");
    write_campaign(&whole, &t1, &single).unwrap();
    write_campaign(&joined, &merged.table, &merged.summary).unwrap();
    for f in [
        crate::monte_carlo::TRACES_FILE,
        crate::monte_carlo::OVERLAYS_FILE,
        crate::monte_carlo::HISTOGRAMS_FILE,
    ] {
        let a = std::fs::read(whole.join(f)).unwrap();
        assert_eq!(a, std::fs::read(joined.join(f)).unwrap(), "{f}");
        assert!(!a.is_empty());
    }
    let traces = crate::monte_carlo::read_traces(&whole.join(crate::monte_carlo::TRACES_FILE))
        .unwrap()
        .unwrap();
    assert_eq!(traces.iter().map(|t| t.run).collect::<Vec<_>>(), [0, 1, 2, 3]);
    assert!(traces.iter().all(|t| t.rows.len() <= crate::monte_carlo::TRACE_POINTS + 1));
    // Read back exactly (NaN cells compare as their text).
    let again = crate::monte_carlo::traces_csv(&traces.iter().collect::<Vec<_>>());
    assert_eq!(
        again.as_bytes(),
        std::fs::read(whole.join(crate::monte_carlo::TRACES_FILE)).unwrap()
    );
    // A missing shard is refused, naming the missing runs.
    let e = merge_dirs(&dirs[..1]).unwrap_err().to_string();
    assert!(e.contains("missing runs 1, 2"), "{e}");
    let _ = std::fs::remove_dir_all(&base);
}
