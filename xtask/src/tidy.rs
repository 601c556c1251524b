//! `cargo xtask tidy`: mechanical architecture checks, also run as `#[test]`s under
//! `cargo test --workspace`.
//!
//! What it enforces (see `docs/architecture.md`, "Invariants"):
//! - the crate graph is layered (frames → models, modes → exo, endo → link → sim → xtask) and
//!   nothing imports upward or sideways;
//! - file formats (`serde`, `ron`, `serde_json`, `csv`), command-line parsing (`clap`), threads
//!   (`rayon`) and plotting live only in `ascent-sim` and `xtask`; `faer` only where the sparse
//!   Newton step lives (`ascent-endo`) and above;
//! - the simulator (`crates/ascent-sim/src/flight/`) names no solver crate (`ascent_exo`,
//!   `ascent_endo`): the commands, attitude and throttle laws it flies come from the guidance
//!   library (`ascent-link`);
//! - every crate inherits the workspace lints (which forbid `unsafe_code`);
//! - every `.rs` file starts with a `//!` module doc;
//! - no placeholder macros (`todo` or `unimplemented` invocations) in the code.
//!
//! The manifests are parsed line by line (no TOML crate): our manifests only use the
//! `name.workspace = true` and `name = { … }` forms, and the check fails loudly on anything else
//! under a dependency table.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// One violated rule, with the file it was found in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Violation {
    /// The file that breaks the rule.
    pub file: PathBuf,
    /// What is wrong.
    pub message: String,
}

/// The workspace root (the parent of this crate's manifest directory).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map(Path::to_path_buf).unwrap_or_default()
}

/// The crates of the workspace in layer order, with the internal crates each may depend on.
/// `ascent-link` is the guidance from lift-off to orbit (phases, junction, the closed-loop cycle
/// policy, the commands the simulator flies); `ascent-sim` flies it.
const LAYERS: &[(&str, &[&str])] = &[
    ("ascent-frames", &[]),
    ("ascent-models", &["ascent-frames"]),
    ("ascent-modes", &["ascent-frames"]),
    ("ascent-exo", &["ascent-frames", "ascent-models", "ascent-modes"]),
    ("ascent-endo", &["ascent-frames", "ascent-models", "ascent-modes"]),
    (
        "ascent-link",
        &["ascent-frames", "ascent-models", "ascent-modes", "ascent-exo", "ascent-endo"],
    ),
    (
        "ascent-sim",
        &[
            "ascent-frames",
            "ascent-models",
            "ascent-modes",
            "ascent-exo",
            "ascent-endo",
            "ascent-link",
        ],
    ),
    (
        "xtask",
        &[
            "ascent-frames",
            "ascent-models",
            "ascent-modes",
            "ascent-exo",
            "ascent-endo",
            "ascent-link",
            "ascent-sim",
        ],
    ),
];

/// External crates that only the top layers may use, with the crates allowed to use them.
const RESTRICTED: &[(&str, &[&str])] = &[
    ("serde", &["ascent-sim", "xtask"]),
    ("serde_json", &["ascent-sim", "xtask"]),
    ("ron", &["ascent-sim", "xtask"]),
    ("csv", &["ascent-sim", "xtask"]),
    ("clap", &["ascent-sim", "xtask"]),
    ("rayon", &["ascent-sim", "xtask"]),
    ("plotters", &["ascent-sim", "xtask"]),
    ("anyhow", &["ascent-sim", "xtask"]),
    ("faer", &["ascent-endo", "ascent-link", "ascent-sim", "xtask"]),
];

/// Whether the manifest has `[lints]` followed by `workspace = true`.
fn inherits_workspace_lints(manifest: &str) -> bool {
    let mut lines = manifest.lines().map(str::trim).filter(|l| !l.is_empty());
    while let Some(line) = lines.next() {
        if line == "[lints]" {
            return lines.next().is_some_and(|l| l.replace(' ', "") == "workspace=true");
        }
    }
    false
}

/// Dependencies of a manifest (normal, dev and build), keyed by section name.
fn dependencies(manifest: &str) -> Result<BTreeMap<String, Vec<String>>, String> {
    let mut sections: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut current: Option<String> = None;
    for (n, raw) in manifest.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if line.starts_with('[') {
            let name = line.trim_matches(|c| c == '[' || c == ']').trim().to_string();
            current = name.ends_with("dependencies").then_some(name);
            continue;
        }
        let Some(section) = &current else { continue };
        let Some((key, _)) = line.split_once('=') else {
            return Err(format!("line {}: cannot read dependency entry `{line}`", n + 1));
        };
        let name = key.trim().split('.').next().unwrap_or("").trim().to_string();
        sections.entry(section.clone()).or_default().push(name);
    }
    Ok(sections)
}

/// The manifest path of a workspace member.
fn manifest_of(root: &Path, krate: &str) -> PathBuf {
    if krate == "xtask" {
        root.join("xtask/Cargo.toml")
    } else {
        root.join("crates").join(krate).join("Cargo.toml")
    }
}

/// Check the crate graph and the restricted dependencies.
pub fn check_manifests(root: &Path) -> Vec<Violation> {
    let mut out = Vec::new();
    // Every crate directory must be a known layer (a new crate needs a deliberate place).
    if let Ok(entries) = fs::read_dir(root.join("crates")) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().to_string();
            if !LAYERS.iter().any(|(k, _)| *k == name) {
                out.push(Violation {
                    file: entry.path(),
                    message: format!("crate `{name}` has no place in the layer table of tidy.rs"),
                });
            }
        }
    }
    for (krate, allowed) in LAYERS {
        let path = manifest_of(root, krate);
        let text = match fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) => {
                out.push(Violation { file: path, message: format!("cannot read: {e}") });
                continue;
            }
        };
        if !inherits_workspace_lints(&text) {
            out.push(Violation {
                file: path.clone(),
                message: "must inherit the workspace lints (`[lints] workspace = true`), which \
                          forbid unsafe code"
                    .into(),
            });
        }
        let sections = match dependencies(&text) {
            Ok(s) => s,
            Err(e) => {
                out.push(Violation { file: path, message: e });
                continue;
            }
        };
        for (section, deps) in &sections {
            let is_dev = section.contains("dev-dependencies");
            for dep in deps {
                if dep.starts_with("ascent-") && !allowed.contains(&dep.as_str()) {
                    out.push(Violation {
                        file: path.clone(),
                        message: format!(
                            "`{krate}` depends on `{dep}` in [{section}]: that edge goes upward \
                             or sideways in the layer graph"
                        ),
                    });
                }
                if is_dev {
                    continue;
                }
                if let Some((_, users)) = RESTRICTED.iter().find(|(name, _)| name == dep)
                    && !users.contains(krate)
                {
                    out.push(Violation {
                        file: path.clone(),
                        message: format!(
                            "`{krate}` depends on `{dep}`, which only {users:?} may use \
                             (file formats, threads, CLI and plotting stay at the top)"
                        ),
                    });
                }
            }
        }
    }
    out
}

/// All `.rs` files under the workspace's `crates/` and `xtask/` folders.
fn rust_files(root: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = fs::read_dir(dir) else { return };
        for entry in entries.flatten() {
            let p = entry.path();
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n == "target") {
                    continue;
                }
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&root.join("crates"), &mut out);
    walk(&root.join("xtask"), &mut out);
    out.sort();
    out
}

/// Check module docs and leftover placeholders in every Rust file.
pub fn check_sources(root: &Path) -> Vec<Violation> {
    let mut out = Vec::new();
    let todo = ["todo", "!("].concat();
    let unimpl = ["unimplemented", "!("].concat();
    for file in rust_files(root) {
        let Ok(text) = fs::read_to_string(&file) else { continue };
        let first = text.lines().map(str::trim).find(|l| !l.is_empty()).unwrap_or("");
        if !first.starts_with("//!") {
            out.push(Violation {
                file: file.clone(),
                message: "must start with a `//!` module doc saying what the file owns".into(),
            });
        }
        for (n, line) in text.lines().enumerate() {
            if line.contains(&todo) || line.contains(&unimpl) {
                out.push(Violation {
                    file: file.clone(),
                    message: format!("line {}: placeholder macro left in the code", n + 1),
                });
            }
        }
    }
    out
}

/// The simulator's folder, and the solver crates it must not name (module doc).
const SIMULATOR_DIR: &str = "crates/ascent-sim/src/flight";
const SOLVER_CRATES: &[&str] = &["ascent_exo", "ascent_endo"];

/// Check that the simulator names no solver crate (its laws come from the guidance library).
pub fn check_simulator_imports(root: &Path) -> Vec<Violation> {
    let dir = root.join(SIMULATOR_DIR);
    let mut out = Vec::new();
    for file in rust_files(root).into_iter().filter(|f| f.starts_with(&dir)) {
        let Ok(text) = fs::read_to_string(&file) else { continue };
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if let Some(krate) = SOLVER_CRATES.iter().find(|k| code.contains(*k)) {
                out.push(Violation {
                    file: file.clone(),
                    message: format!(
                        "line {}: the simulator names the solver crate `{krate}`; fly the \
                         guidance library's commands and laws (`ascent_link`) instead",
                        n + 1
                    ),
                });
            }
        }
    }
    out
}

/// Run every check; print violations; error if any.
pub fn run() -> anyhow::Result<()> {
    let root = workspace_root();
    let mut all = check_manifests(&root);
    all.extend(check_sources(&root));
    all.extend(check_simulator_imports(&root));
    for v in &all {
        eprintln!("{}: {}", v.file.display(), v.message);
    }
    if all.is_empty() {
        println!("tidy: ok");
        Ok(())
    } else {
        anyhow::bail!("tidy: {} violation(s)", all.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_clean(v: Vec<Violation>) {
        let msg: Vec<String> =
            v.iter().map(|v| format!("{}: {}", v.file.display(), v.message)).collect();
        assert!(msg.is_empty(), "tidy violations:\n{}", msg.join("\n"));
    }

    #[test]
    fn crate_graph_is_layered_and_formats_stay_on_top() {
        assert_clean(check_manifests(&workspace_root()));
    }

    #[test]
    fn every_file_has_a_module_doc_and_no_placeholders() {
        assert_clean(check_sources(&workspace_root()));
    }

    #[test]
    fn the_simulator_names_no_solver_crate() {
        assert_clean(check_simulator_imports(&workspace_root()));
    }

    #[test]
    fn the_checker_catches_an_upward_edge() {
        // A synthetic manifest: models importing exo must be reported.
        let dir = std::env::temp_dir().join(format!("ascent-tidy-{}", std::process::id()));
        let models = dir.join("crates/ascent-models");
        fs::create_dir_all(&models).unwrap();
        fs::write(
            models.join("Cargo.toml"),
            "[package]\nname = \"ascent-models\"\n[dependencies]\nascent-exo.workspace = true\n\
             serde.workspace = true\n[lints]\nworkspace = true\n",
        )
        .unwrap();
        let v = check_manifests(&dir);
        let _ = fs::remove_dir_all(&dir);
        assert!(v.iter().any(|v| v.message.contains("`ascent-models` depends on `ascent-exo`")));
        assert!(v.iter().any(|v| v.message.contains("depends on `serde`")));
    }

    #[test]
    fn lint_inheritance_is_detected() {
        assert!(inherits_workspace_lints("[package]\n[lints]\nworkspace = true\n"));
        assert!(!inherits_workspace_lints("[dependencies]\na.workspace = true\n[lints]\n"));
    }

    #[test]
    fn dependency_parser_reads_both_forms() {
        let deps = dependencies(
            "[dependencies]\na.workspace = true\nb = { version = \"1\" }\n[dev-dependencies]\nc = \"2\"\n",
        )
        .unwrap();
        assert_eq!(deps["dependencies"], vec!["a", "b"]);
        assert_eq!(deps["dev-dependencies"], vec!["c"]);
    }
}
