//! `cargo xtask` — project automation: architecture checks, fixture generation, and (as the
//! guidance issues land) V&V tables and benchmarks.
//!
//! ```text
//! cargo xtask tidy                 architecture checks (also run by `cargo test --workspace`)
//! cargo xtask gen-winds [opts]     regenerate fixtures/winds/ksc-february-114.ron
//! cargo xtask vv <table> [opts]    V&V tables (docs/vv/), e.g. `vv exo`, `vv exo-robustness`
//! cargo xtask bench [NAME]         criterion benches of the workspace (release)
//! ```

mod gen_winds;
mod tidy;
mod vv;

const USAGE: &str = "usage: cargo xtask <command>

commands:
  tidy         architecture checks: layered crate graph, unsafe forbidden, module docs
  gen-winds    regenerate the committed KSC February wind-pair library (see --help)
  vv           V&V tables: `vv exo [--check] [--cases 1,9,17] [--no-closed-loop]`,
               `vv exo-robustness [--trials 1000] [--seed S] [--check]`, `vv endo [--check]`,
               `vv endo-export`, `vv link [--check]`, `vv ascent [--check]`,
               `vv ascent-export`, `vv ascent-fly` (see `vv --help`)
  bench        run the criterion benches of the workspace, or the one named (`bench NAME`)";

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("tidy") => tidy::run(),
        Some("gen-winds") => gen_winds::run(&args[1..]),
        Some("vv") => vv::run(&args[1..]),
        Some("bench") => vv::bench::run(&args[1..]),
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
