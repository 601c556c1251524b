//! `cargo xtask vv …` — verification & validation tables — and `cargo xtask bench`.
//!
//! ```text
//! cargo xtask vv exo [--check] [--cases 1,9,17] [--closed-loop|--no-closed-loop] [--local-loop]
//! cargo xtask vv exo-robustness [--trials 1000] [--seed S] [--check]
//! cargo xtask vv endo [--check]
//! cargo xtask vv endo-export [--out FILE] [--no-fd]
//! cargo xtask vv ascent-export [--out FILE]
//! cargo xtask vv ascent-fly [--replay FILE] [--out FILE]
//! cargo xtask vv link [--check]
//! cargo xtask vv ascent [--check]
//! cargo xtask vv adaptive [--check]
//! cargo xtask bench [NAME]
//! ```

mod adaptive;
mod ascent;
mod ascent_export;
mod ascent_fly;
pub mod bench;
mod campaign;
mod cases;
mod closed_loop;
mod crosscheck;
mod discussion;
mod drift;
mod endo;
mod endo_closed;
mod endo_discussion;
mod endo_drift;
mod endo_export;
mod endo_markdown;
pub mod endo_model;
mod endo_record;
mod exo;
mod insertion;
mod link;
mod markdown;
mod open_loop;
mod record;
mod robustness;
mod sim_loop;
mod summary;

use std::path::PathBuf;

/// The workspace root (parent of the xtask crate).
pub fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(PathBuf::from).unwrap_or(here)
}

const USAGE: &str = "usage: cargo xtask vv <table>

tables:
  exo [--check] [--cases 1,9,17] [--closed-loop|--no-closed-loop] [--local-loop]
                  41 exo V&V cases vs the report (docs/vv/exo.md, docs/vv/exo.json)
  exo-robustness [--trials 1000] [--seed S] [--check]
                  convergence from far-off guesses (docs/vv/exo-robustness.md)
  endo [--check]  the three X-33 open-loop missions of §6.2 vs Table 1 and the collocation
                  optimum (docs/vv/endo.md, docs/vv/endo.json)
  endo-export [--out FILE] [--no-fd]
                  the endo problems as JSON for xtask/crosscheck/endo_x33.py
  ascent-export [--out FILE]
                  the §12 Ares I and RLV pad-to-orbit problems as JSON for
                  xtask/crosscheck/ascent_collocation.py
  ascent-fly [--replay FILE] [--out FILE]
                  flies the collocation's optimal attitude programs through the Rust simulator
  link [--check]  the §10 endo-exo link on the X-33 surrogate vs the endo-only extremals
                  (docs/vv/link.md, docs/vv/link.json)
  ascent [--check]
                  the §12 nominal RLV and Ares I flights from the pad to orbit in closed
                  loop, calm and through wind pairs (docs/vv/ascent.md, docs/vv/ascent.json)
  ares1 [--check] the §12.2 Ares I Monte Carlo, 500 runs, beside Table 20 (docs/vv/ares1.md|json;
                  --check re-flies the first 16 runs)
  rlv [--check]   the §12.1 RLV Monte Carlo, 200 runs (docs/vv/rlv.md|json)
  adaptive [--check]
                  injected guidance faults over the exo cases and X-33 missions, J2 in the
                  simulator (docs/vv/adaptive.md|json; --check re-flies a subset)";

/// Dispatches `cargo xtask vv <table> …`.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    match args.first().map(String::as_str) {
        Some("exo") => exo::run(&args[1..]),
        Some("exo-robustness") => robustness::run(&args[1..]),
        Some("endo") => endo::run(&args[1..]),
        Some("endo-export") => endo_export::run(&args[1..]),
        Some("ascent-export") => ascent_export::run(&args[1..]),
        Some("ascent-fly") => ascent_fly::run(&args[1..]),
        Some("link") => link::run(&args[1..]),
        Some("ascent") => ascent::run(&args[1..]),
        Some("adaptive") => adaptive::run(&args[1..]),
        Some(name @ ("ares1" | "rlv")) => campaign::run(name, &args[1..]),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => {
            eprintln!("{USAGE}");
            std::process::exit(2)
        }
    }
}
