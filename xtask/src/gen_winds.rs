//! `cargo xtask gen-winds`: regenerates the committed synthetic KSC-February wind-pair library
//! (`fixtures/winds/ksc-february-114.ron`) deterministically from a master seed, or checks that
//! the committed file is up to date (`--check`).

use std::path::PathBuf;

use anyhow::{Context, bail};
use ascent_sim::wind_library::{
    KSC_FEBRUARY_LIBRARY_PATH, KSC_FEBRUARY_MASTER_SEED, KSC_FEBRUARY_PAIR_COUNT,
    KSC_FEBRUARY_PROVENANCE, generate_ksc_february, library_to_ron,
};

const USAGE: &str = "usage: cargo xtask gen-winds [--out PATH] [--seed N] [--count N] [--check]
  --out PATH   output file (default: fixtures/winds/ksc-february-114.ron in the workspace)
  --seed N     master seed (default: 20260201); pair k uses pair_seed(N, k)
  --count N    number of pairs (default: 114, report §12)
  --check      do not write: fail if the file differs from what would be generated";

/// Runs the task with the arguments after `gen-winds`.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let workspace = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .context("xtask has no parent directory")?
        .to_path_buf();
    let mut out = workspace.join(KSC_FEBRUARY_LIBRARY_PATH);
    let mut seed = KSC_FEBRUARY_MASTER_SEED;
    let mut count = KSC_FEBRUARY_PAIR_COUNT;
    let mut check = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value =
            |name: &str| it.next().with_context(|| format!("{name} needs a value\n{USAGE}"));
        match a.as_str() {
            "--out" => out = PathBuf::from(value("--out")?),
            "--seed" => {
                let v = value("--seed")?;
                seed = v.parse().with_context(|| format!("--seed {v}: not a u64"))?;
            }
            "--count" => {
                let v = value("--count")?;
                count = v.parse().with_context(|| format!("--count {v}: not a count"))?;
            }
            "--check" => check = true,
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            other => bail!("unknown argument {other}\n{USAGE}"),
        }
    }
    if count == 0 {
        bail!("--count must be at least 1");
    }
    let name =
        out.file_stem().map_or_else(|| "winds".to_string(), |s| s.to_string_lossy().into_owned());
    let params = ascent_sim::wind_library::default_ksc_february_params();
    let library = generate_ksc_february(&name, KSC_FEBRUARY_PROVENANCE, params, seed, count)?;
    let text = library_to_ron(&library)?;
    if check {
        let on_disk = std::fs::read_to_string(&out)
            .with_context(|| format!("cannot read {}", out.display()))?;
        if on_disk != text {
            bail!(
                "{} is out of date: run `cargo xtask gen-winds` and commit the result",
                out.display()
            );
        }
        println!("{} is up to date ({count} pairs, seed {seed})", out.display());
        return Ok(());
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    std::fs::write(&out, &text).with_context(|| format!("cannot write {}", out.display()))?;
    println!("wrote {} ({count} pairs, master seed {seed}, {} bytes)", out.display(), text.len());
    Ok(())
}
