//! `cargo xtask bench [NAME [criterion args…]]`: runs the criterion benches of the workspace —
//! every `benches/*.rs` target of every crate (`cargo bench -p CRATE --benches`, one crate at a
//! time), or only the target `NAME` (`cargo bench -p CRATE --bench NAME`, the crate found from
//! `crates/*/benches/NAME.rs`). Per crate rather than `--workspace`, so that the features of
//! unrelated crates do not force a rebuild of every dependency. Release (`bench`) profile:
//! minutes per crate; results in `$CARGO_TARGET_DIR/criterion/`.

use std::path::Path;
use std::process::Command;

/// (crate, bench name) of every `crates/*/benches/*.rs`, sorted.
pub fn find_benches(root: &Path) -> anyhow::Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(root.join("crates"))? {
        let dir = entry?.path();
        let benches = dir.join("benches");
        let Some(krate) = dir.file_name().and_then(|n| n.to_str()) else { continue };
        if !benches.is_dir() {
            continue;
        }
        for b in std::fs::read_dir(&benches)? {
            let p = b?.path();
            if p.extension().is_some_and(|e| e == "rs")
                && let Some(stem) = p.file_stem().and_then(|s| s.to_str())
            {
                out.push((krate.to_string(), stem.to_string()));
            }
        }
    }
    out.sort();
    Ok(out)
}

fn cargo_bench(
    root: &Path,
    krate: &str,
    target: Option<&str>,
    rest: &[String],
) -> anyhow::Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["bench", "-p", krate]);
    match target {
        Some(t) => cmd.args(["--bench", t]),
        None => cmd.arg("--benches"),
    };
    if !rest.is_empty() {
        cmd.arg("--").args(rest);
    }
    let status = cmd.status()?;
    anyhow::ensure!(status.success(), "cargo bench -p {krate} failed: {status}");
    Ok(())
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let root = super::workspace_root();
    let benches = find_benches(&root)?;
    match args.split_first() {
        None => {
            let mut crates: Vec<&str> = benches.iter().map(|(c, _)| c.as_str()).collect();
            crates.dedup();
            for c in crates {
                cargo_bench(&root, c, None, &[])?;
            }
            Ok(())
        }
        Some((name, rest)) if !name.starts_with('-') => {
            let Some((krate, _)) = benches.iter().find(|(_, b)| b == name) else {
                let all: Vec<String> = benches.iter().map(|(c, b)| format!("{c}/{b}")).collect();
                anyhow::bail!("no bench `{name}` (benches: {})", all.join(", "));
            };
            cargo_bench(&root, krate, Some(name), rest)
        }
        _ => anyhow::bail!("usage: cargo xtask bench [NAME [criterion args…]]"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_exo_guidance_cycle_and_linked_cycle_benches() {
        let b = find_benches(&crate::vv::workspace_root()).unwrap();
        assert!(b.contains(&("ascent-exo".to_string(), "guidance_cycle".to_string())), "{b:?}");
        assert!(b.contains(&("ascent-sim".to_string(), "linked_cycle".to_string())), "{b:?}");
    }
}
