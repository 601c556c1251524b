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
//! - no placeholder macros (`todo` or `unimplemented` invocations) in the code;
//! - the crate graph drawn in `docs/architecture.md` ("Crate map and layers") is the one the
//!   manifests declare ([`check_documented_graph`]);
//! - no unused dependency: every `[dependencies]` entry of a crate is named in its sources, and
//!   every `[workspace.dependencies]` entry is used by a member ([`check_unused_dependencies`]);
//! - habits ([`check_habits`]): `#[ignore]` only with a reason string; no environment reads
//!   (`std::env::var`) in library source (test-only files — `tests.rs`, `*_tests.rs`, a `tests/`
//!   folder — may read diagnostics switches); every cargo step of `.ci/run` that resolves the
//!   dependency graph runs with `--locked` (the committed `Cargo.lock`; `cargo xtask` through
//!   its alias in `.cargo/config.toml`).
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

/// The internal `[dependencies]` of `krate` (the `ascent-*` ones), sorted.
fn internal_dependencies(root: &Path, krate: &str) -> Result<Vec<String>, String> {
    let path = manifest_of(root, krate);
    let text = fs::read_to_string(&path).map_err(|e| format!("cannot read: {e}"))?;
    let sections = dependencies(&text)?;
    let mut deps: Vec<String> = sections
        .get("dependencies")
        .map(|d| d.iter().filter(|n| n.starts_with("ascent-")).cloned().collect())
        .unwrap_or_default();
    deps.sort();
    Ok(deps)
}

/// The edges of the crate map drawn in `docs/architecture.md`: `crate (deps)` per line of the
/// first text block after "## Crate map and layers"; the parenthesis lists short names
/// (`frames` for `ascent-frames`), or says "all six crates below" / "all seven crates", or
/// names no internal crate ("no internal dependency", "none: …").
fn documented_graph(doc: &str) -> Result<BTreeMap<String, Vec<String>>, String> {
    let section = doc.split("## Crate map and layers").nth(1).ok_or("no \"Crate map\" section")?;
    let block = section.split("```text").nth(1).and_then(|b| b.split("```").next());
    let block = block.ok_or("no text block in the \"Crate map\" section")?;
    let all: Vec<String> =
        LAYERS.iter().map(|(k, _)| k.to_string()).filter(|k| k != "xtask").collect();
    let mut out = BTreeMap::new();
    for line in block.lines() {
        let Some(krate) =
            line.split_whitespace().find(|w| w.starts_with("ascent-") || *w == "xtask")
        else {
            continue;
        };
        let inner = line.rsplit_once('(').and_then(|(_, r)| r.strip_suffix(')'));
        let inner = inner.ok_or_else(|| format!("`{krate}`: no (dependencies) at the line end"))?;
        let mut deps: Vec<String> = if inner.starts_with("all ") {
            all.iter().filter(|k| *k != krate).cloned().collect()
        } else if inner.starts_with("no internal") || inner.starts_with("none") {
            Vec::new()
        } else {
            inner.split(',').map(|d| format!("ascent-{}", d.trim())).collect()
        };
        deps.sort();
        out.insert(krate.to_string(), deps);
    }
    Ok(out)
}

/// The crate graph of `docs/architecture.md` against the manifests.
pub fn check_documented_graph(root: &Path) -> Vec<Violation> {
    let doc_path = root.join("docs/architecture.md");
    let doc = match fs::read_to_string(&doc_path) {
        Ok(t) => t,
        Err(e) => return vec![Violation { file: doc_path, message: format!("cannot read: {e}") }],
    };
    let graph = match documented_graph(&doc) {
        Ok(g) => g,
        Err(message) => return vec![Violation { file: doc_path, message }],
    };
    let mut out = Vec::new();
    for (krate, _) in LAYERS {
        let Some(documented) = graph.get(*krate) else {
            out.push(Violation {
                file: doc_path.clone(),
                message: format!("`{krate}` is missing from the crate map"),
            });
            continue;
        };
        match internal_dependencies(root, krate) {
            Ok(actual) if &actual != documented => out.push(Violation {
                file: doc_path.clone(),
                message: format!(
                    "the crate map gives `{krate}` the dependencies {documented:?}; its manifest \
                     has {actual:?}"
                ),
            }),
            Ok(_) => {}
            Err(message) => out.push(Violation { file: manifest_of(root, krate), message }),
        }
    }
    out
}

/// Whether the Rust sources under `dir` name the crate `ident` (`ident::` or `use ident`).
fn sources_name(dir: &Path, ident: &str) -> bool {
    let mut files = Vec::new();
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        if let Ok(entries) = fs::read_dir(dir) {
            for e in entries.flatten() {
                let p = e.path();
                if p.is_dir() {
                    walk(&p, out);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    out.push(p);
                }
            }
        }
    }
    walk(dir, &mut files);
    let path_use = format!("{ident}::");
    let use_stmt = format!("use {ident}");
    files.iter().any(|f| {
        fs::read_to_string(f).is_ok_and(|t| t.contains(&path_use) || t.contains(&use_stmt))
    })
}

/// Unused dependencies (module doc).
pub fn check_unused_dependencies(root: &Path) -> Vec<Violation> {
    let mut out = Vec::new();
    let mut used_anywhere: Vec<String> = Vec::new();
    for (krate, _) in LAYERS {
        let path = manifest_of(root, krate);
        let Ok(text) = fs::read_to_string(&path) else { continue };
        let Ok(sections) = dependencies(&text) else { continue };
        for (section, deps) in &sections {
            used_anywhere.extend(deps.iter().cloned());
            if section != "dependencies" {
                continue;
            }
            let src = path.parent().map(|d| d.join("src")).unwrap_or_default();
            for dep in deps {
                let ident = dep.replace('-', "_");
                if !sources_name(&src, &ident) {
                    out.push(Violation {
                        file: path.clone(),
                        message: format!(
                            "`{krate}` declares `{dep}` but its sources never name `{ident}`"
                        ),
                    });
                }
            }
        }
    }
    let ws = root.join("Cargo.toml");
    if let Ok(text) = fs::read_to_string(&ws)
        && let Ok(sections) = dependencies(&text)
        && let Some(declared) = sections.get("workspace.dependencies")
    {
        for dep in declared {
            if !used_anywhere.contains(dep) {
                out.push(Violation {
                    file: ws.clone(),
                    message: format!("workspace dependency `{dep}` is used by no member"),
                });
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

/// Whether `file` is test-only by its name (module doc, habits).
fn is_test_file(file: &Path) -> bool {
    let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("");
    name == "tests.rs"
        || name.ends_with("_tests.rs")
        || file.components().any(|c| c.as_os_str() == "tests" || c.as_os_str() == "benches")
}

/// Cargo subcommands of `.ci/run` that need no `--locked` (they resolve no dependency graph).
const CI_UNLOCKED_COMMANDS: &[&str] = &["fmt", "--version"];

/// Check the habits of the module doc: reasons on `#[ignore]`, no environment reads in library
/// source, `--locked` cargo steps in CI.
pub fn check_habits(root: &Path) -> Vec<Violation> {
    let mut out = Vec::new();
    let bare_ignore = ["#[ignore", "]"].concat();
    let env_read = ["env::", "var"].concat();
    for file in rust_files(root) {
        let Ok(text) = fs::read_to_string(&file) else { continue };
        let library = file.starts_with(root.join("crates")) && !is_test_file(&file);
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if code.contains(&bare_ignore) {
                out.push(Violation {
                    file: file.clone(),
                    message: format!(
                        "line {}: `{bare_ignore}` without a reason (write `#[ignore = \"why\"]`)",
                        n + 1
                    ),
                });
            }
            if library && code.contains(&env_read) {
                out.push(Violation {
                    file: file.clone(),
                    message: format!(
                        "line {}: library code reads the environment; pass an explicit option",
                        n + 1
                    ),
                });
            }
        }
    }
    // `cargo xtask` is the alias of `.cargo/config.toml`: locked when the alias is.
    let alias_locked = fs::read_to_string(root.join(".cargo/config.toml")).is_ok_and(|c| {
        c.lines().any(|l| l.trim_start().starts_with("xtask") && l.contains("--locked"))
    });
    let ci = root.join(".ci/run");
    if let Ok(text) = fs::read_to_string(&ci) {
        for (n, line) in text.lines().enumerate() {
            let code = line.split('#').next().unwrap_or("").trim();
            let Some(at) = code.split_whitespace().position(|w| w == "cargo") else { continue };
            let words: Vec<&str> = code.split_whitespace().skip(at + 1).collect();
            let first = words.first().copied().unwrap_or("");
            if code.starts_with("echo")
                || CI_UNLOCKED_COMMANDS.contains(&first)
                || (first == "xtask" && alias_locked)
            {
                continue;
            }
            if !words.contains(&"--locked") {
                out.push(Violation {
                    file: ci.clone(),
                    message: format!("line {}: cargo step without `--locked`: {code}", n + 1),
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
    all.extend(check_documented_graph(&root));
    all.extend(check_unused_dependencies(&root));
    all.extend(check_habits(&root));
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
    fn the_documented_crate_graph_is_the_manifests() {
        assert_clean(check_documented_graph(&workspace_root()));
    }

    #[test]
    fn no_dependency_is_unused() {
        assert_clean(check_unused_dependencies(&workspace_root()));
    }

    #[test]
    fn ignores_have_reasons_libraries_read_no_environment_and_ci_is_locked() {
        assert_clean(check_habits(&workspace_root()));
    }

    #[test]
    fn the_habit_checker_catches_each_habit() {
        let dir = std::env::temp_dir().join(format!("ascent-tidy-habits-{}", std::process::id()));
        let src = dir.join("crates/ascent-x/src");
        fs::create_dir_all(&src).unwrap();
        fs::create_dir_all(dir.join(".ci")).unwrap();
        let ignore = ["#[ignore", "]"].concat();
        let env = ["std::env::", "var(\"X\")"].concat();
        fs::write(src.join("lib.rs"), format!("//! x\n{ignore}\nfn f() {{ {env}; }}\n")).unwrap();
        fs::write(src.join("run_tests.rs"), format!("//! x\nfn g() {{ {env}; }}\n")).unwrap();
        fs::write(dir.join(".ci/run"), "cargo fmt --all --check\ncargo test --workspace\n")
            .unwrap();
        let v = check_habits(&dir);
        let msgs: Vec<&str> = v.iter().map(|v| v.message.as_str()).collect();
        assert_eq!(v.len(), 3, "{msgs:?}");
        assert!(msgs[0].contains("without a reason") && msgs[1].contains("environment"));
        assert!(msgs[2].contains("cargo test --workspace"), "{msgs:?}");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_graph_parser_reads_the_forms_of_the_crate_map() {
        let doc = "## Crate map and layers\n\n```text\nlayer 0   ascent-frames  x  (no internal dependency)\n          ascent-modes   y  (none: nalgebra)\nlayer 2   ascent-exo     z  (frames, modes)\nlayer 5   xtask          w  (all seven crates)\n```\n";
        let g = documented_graph(doc).unwrap();
        assert!(g["ascent-frames"].is_empty() && g["ascent-modes"].is_empty());
        assert_eq!(g["ascent-exo"], vec!["ascent-frames", "ascent-modes"]);
        assert_eq!(g["xtask"].len(), 7);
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
