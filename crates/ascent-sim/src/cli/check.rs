//! `ascent check FILE|DIR…`: load and validate configuration files, print a readable summary of
//! each (or every error), exit 0 when all are valid, 1 when any is invalid, 2 on usage errors.
//!
//! A directory is walked once: every real file and directory is visited at most once (by its
//! canonical path), so symbolic links to a directory already walked, links that loop, and files
//! reached twice (two links, or named twice on the command line) are skipped and counted, never
//! followed again. Entries are visited in sorted order, so the output does not depend on the
//! file system.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use clap::Args;

use super::report::{Report, report_for};
use super::{EXIT_INFEASIBLE, EXIT_INVALID, EXIT_OK, EXIT_USAGE};
use crate::config::load_any;

/// Arguments of `ascent check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Files or directories (every `.ron` file below a directory is checked).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
    /// Print only errors and the final count.
    #[arg(long, short)]
    pub quiet: bool,
    /// Do not solve the open-loop optimum of exo- and endo-atmospheric missions (by default
    /// `check` solves it, a few milliseconds to a second per mission, and reports a plan that
    /// fails a physics check as a target that cannot be reached).
    #[arg(long)]
    pub no_solve: bool,
}

/// The outcome of checking one file.
#[derive(Debug)]
pub struct FileOutcome {
    /// The file.
    pub file: PathBuf,
    /// Its summary, or the error message.
    pub result: Result<Report, String>,
}

/// The files to check, and what the walk left out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Collected {
    /// Files to check, each real file once, in argument order and sorted within directories.
    pub files: Vec<PathBuf>,
    /// Paths skipped because they lead to a file or directory already visited (symbolic links,
    /// link loops, repeated arguments).
    pub skipped: Vec<PathBuf>,
}

/// The state of one walk: canonical paths of the directories and files already visited.
#[derive(Default)]
struct Walk {
    dirs: HashSet<PathBuf>,
    files: HashSet<PathBuf>,
    out: Collected,
}

impl Walk {
    /// Adds a file unless its real file was already added.
    fn file(&mut self, p: &Path) {
        // A path that cannot be resolved (a dangling link) is kept: reading it gives the error
        // that names it.
        let new = std::fs::canonicalize(p).map_or(true, |real| self.files.insert(real));
        if new {
            self.out.files.push(p.to_path_buf());
        } else {
            self.out.skipped.push(p.to_path_buf());
        }
    }

    /// Walks `root` depth first, entries in sorted order, each real directory once.
    fn dir(&mut self, root: &Path) -> Result<(), String> {
        // An explicit stack (no recursion, whatever the depth), entries pushed in reverse so
        // that they pop in sorted order.
        let mut stack = vec![root.to_path_buf()];
        while let Some(p) = stack.pop() {
            if !p.is_dir() {
                if p.extension().is_some_and(|x| x == "ron") {
                    self.file(&p);
                }
                continue;
            }
            let real = std::fs::canonicalize(&p)
                .map_err(|e| format!("{}: cannot read directory: {e}", p.display()))?;
            if !self.dirs.insert(real) {
                self.out.skipped.push(p);
                continue;
            }
            let mut entries: Vec<PathBuf> = std::fs::read_dir(&p)
                .map_err(|e| format!("{}: cannot read directory: {e}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .collect();
            entries.sort();
            stack.extend(entries.into_iter().rev());
        }
        Ok(())
    }
}

/// Expands the arguments into the files to check (module doc: each real file once).
///
/// # Errors
/// A path that does not exist, a directory that cannot be read, or a directory without `.ron`
/// files (usage errors).
pub fn collect(paths: &[PathBuf]) -> Result<Collected, String> {
    let mut walk = Walk::default();
    for p in paths {
        if p.is_dir() {
            let (before, skipped) = (walk.out.files.len(), walk.out.skipped.len());
            walk.dir(p)?;
            if walk.out.files.len() == before && walk.out.skipped.len() == skipped {
                return Err(format!("{}: no .ron files below this directory", p.display()));
            }
        } else if std::fs::symlink_metadata(p).is_ok() {
            // Anything else that exists (a file, a device, a FIFO, a dangling link) is checked
            // and gets its own error when it is not a readable regular file.
            walk.file(p);
        } else {
            return Err(format!("{}: no such file or directory", p.display()));
        }
    }
    Ok(walk.out)
}

/// The files to check ([`collect`] without the list of skipped paths).
///
/// # Errors
/// As [`collect`].
pub fn collect_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    collect(paths).map(|c| c.files)
}

/// Checks every file (never panics; each error becomes a message), solving the open-loop
/// optimum of the missions that pass the pre-flight bounds ([`check_files_with`]).
pub fn check_files(files: &[PathBuf]) -> Vec<FileOutcome> {
    check_files_with(files, true)
}

/// [`check_files`], with the open-loop solve of each mission on or off.
pub fn check_files_with(files: &[PathBuf], solve: bool) -> Vec<FileOutcome> {
    files
        .iter()
        .map(|f| FileOutcome {
            file: f.clone(),
            result: load_any(f)
                .map(|l| {
                    let mut r = report_for(f, &l);
                    if solve && let crate::config::Loaded::Mission(m) = &l {
                        plan_verdict(&mut r, m);
                    }
                    r
                })
                .map_err(|e| e.to_string()),
        })
        .collect()
}

/// Solves the open-loop optimum of a mission whose pre-flight bounds pass (exo, endo or
/// linked), and records its physics verdict: a plan below the empty stack, below the surface
/// or off the target proves the target out of reach for this vehicle in the guidance model
/// (the optimum is the best the vehicle can do).
fn plan_verdict(r: &mut super::report::Report, m: &crate::config::MissionConfig) {
    if !r.unreachable.is_empty() {
        return;
    }
    if matches!(m.winds, crate::config::settings::WindSelection::RandomFromLibrary { .. }) {
        // A Monte Carlo mission draws its wind pair per run: its nominal plan is the calm one.
        let mut calm = m.clone();
        calm.winds = crate::config::settings::WindSelection::None;
        return plan_verdict(r, &calm);
    }
    let verdict = crate::run::plan(m, &crate::run::FlyOptions::standard()).map(|p| match p {
        crate::run::MissionPlan::Exo(r) => r.verdict,
        crate::run::MissionPlan::Endo(r) => r.verdict,
        crate::run::MissionPlan::Linked(r) => r.verdict,
    });
    let row = match verdict {
        Ok(v) if v.feasible() => format!(
            "the open-loop optimum passes the physics checks (propellant margin {:.1} kg)",
            v.propellant_margin_kg
        ),
        Ok(v)
            if !m.enforce_last_stage_propellant
                && v.violations
                    .iter()
                    .all(|x| matches!(x, crate::feasibility::Violation::BelowEmptyMass { .. })) =>
        {
            // The mission opts out of the last stage's propellant bound (the report's exo V&V
            // cases): the shortfall is reported, and `plan`/`fly` call the result infeasible.
            let reason = v.reason().unwrap_or_default();
            let warning = format!(
                "{reason}; the mission does not enforce the last stage's propellant (an algorithm \
                 V&V case, not a flyable vehicle): `ascent plan` and `ascent fly` report it infeasible"
            );
            r.warnings.push(warning.clone());
            format!("WARNING: {warning}")
        }
        Ok(v) => {
            let reason = v.reason().unwrap_or_default();
            r.unreachable.push(format!("the open-loop optimum fails a physics check: {reason}"));
            format!("fails: {reason}")
        }
        Err(e) => format!("the open-loop solve did not converge ({e}); `ascent plan` says more"),
    };
    if let Some(sec) = r.sections.iter_mut().find(|s| s.title.starts_with("feasibility")) {
        sec.rows.push(("open-loop optimum".into(), row));
    }
}

/// Runs `ascent check`; returns the exit code.
pub fn run(args: &CheckArgs) -> u8 {
    let collected = match collect(&args.paths) {
        Ok(c) => c,
        Err(msg) => {
            eprintln!("error: {msg}");
            return EXIT_USAGE;
        }
    };
    let outcomes = check_files_with(&collected.files, !args.no_solve);
    let n_skipped = collected.skipped.len();
    let n_bad = outcomes.iter().filter(|o| o.result.is_err()).count();
    let n_unreachable = outcomes
        .iter()
        .filter(|o| o.result.as_ref().is_ok_and(|r| !r.unreachable.is_empty()))
        .count();
    if args.json {
        let doc = serde_json::json!({
            "files": outcomes.iter().map(|o| match &o.result {
                Ok(r) => r.to_json(),
                Err(e) => serde_json::json!({
                    "file": o.file.display().to_string(),
                    "valid": false,
                    "error": e,
                }),
            }).collect::<Vec<_>>(),
            "valid": n_bad == 0,
            "n_files": outcomes.len(),
            "n_invalid": n_bad,
            "n_unreachable": n_unreachable,
            "n_skipped_duplicates": n_skipped,
            "skipped_duplicates": collected
                .skipped
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>(),
        });
        match serde_json::to_string_pretty(&doc) {
            Ok(s) => println!("{s}"),
            Err(e) => eprintln!("error: cannot format JSON: {e}"),
        }
    } else {
        for o in &outcomes {
            match &o.result {
                Ok(r) => {
                    if !args.quiet {
                        print!("{}", r.to_text());
                    }
                    for u in &r.unreachable {
                        eprintln!("error: {}: cannot reach the target: {u}", o.file.display());
                    }
                    for w in &r.warnings {
                        eprintln!("warning: {}: {w}", o.file.display());
                    }
                }
                Err(e) => eprintln!("error: {e}\n"),
            }
        }
        let n_ok = outcomes.len() - n_bad;
        let skipped = match n_skipped {
            0 => String::new(),
            1 => "; 1 path skipped: it leads to a file or directory already checked \
                  (symbolic link or repeated argument)"
                .to_string(),
            n => format!(
                "; {n} paths skipped: they lead to files or directories already checked \
                 (symbolic links or repeated arguments)"
            ),
        };
        let unreachable = if n_unreachable > 0 {
            format!("; {n_unreachable} valid mission(s) CANNOT REACH their target")
        } else {
            String::new()
        };
        println!(
            "{n_ok} valid, {n_bad} invalid ({} files checked{skipped}){unreachable}",
            outcomes.len()
        );
    }
    if n_bad > 0 {
        EXIT_INVALID
    } else if n_unreachable > 0 {
        EXIT_INFEASIBLE
    } else {
        EXIT_OK
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::tests::{TempDir, x33_mission};

    #[cfg(unix)]
    #[test]
    fn symbolic_link_loops_are_walked_once_and_counted() {
        use std::os::unix::fs::symlink;
        let dir = TempDir::new("check-loops");
        let root = dir.path().join("d");
        std::fs::create_dir_all(root.join("sub")).expect("dirs");
        std::fs::write(root.join("a.ron"), "x").expect("file");
        std::fs::write(root.join("sub/b.ron"), "x").expect("file");
        // Two links to the directory itself, one back up from a subdirectory, one to a file.
        symlink(".", root.join("l1")).expect("link");
        symlink(".", root.join("l2")).expect("link");
        symlink("..", root.join("sub/up")).expect("link");
        symlink("a.ron", root.join("c.ron")).expect("link");
        let c = collect(std::slice::from_ref(&root)).expect("walk");
        assert_eq!(c.files, [root.join("a.ron"), root.join("sub/b.ron")]);
        assert_eq!(
            c.skipped,
            [root.join("c.ron"), root.join("l1"), root.join("l2"), root.join("sub/up")]
        );
        // Named again on the command line: still once.
        let again = collect(&[root.clone(), root.join("a.ron"), root.clone()]).expect("walk");
        assert_eq!(again.files.len(), 2);
        assert_eq!(again.skipped.len(), c.skipped.len() + 2);
    }

    #[cfg(unix)]
    #[test]
    fn one_self_link_checks_each_file_once() {
        use std::os::unix::fs::symlink;
        let dir = TempDir::new("check-self");
        std::fs::write(dir.path().join("m.ron"), x33_mission(|t| t)).expect("file");
        symlink(".", dir.path().join("again")).expect("link");
        let c = collect(&[dir.path().to_path_buf()]).expect("walk");
        assert_eq!(c.files.len(), 1);
        assert_eq!(c.skipped, [dir.path().join("again")]);
        let out = check_files(&c.files);
        assert!(out[0].result.is_ok(), "{:?}", out[0].result);
    }

    /// A directory of hostile files: every one gets an outcome (no panic), every invalid one a
    /// first line naming the file and the reason without Rust type names. The work each does is
    /// bounded by construction (file size limit, value bounds, the Δv split budget tested in
    /// `ascent_models`); this test asserts the outcomes, not a time.
    #[cfg(unix)]
    #[test]
    fn a_directory_of_hostile_files_gives_one_message_each() {
        use std::os::unix::fs::symlink;
        let dir = TempDir::new("check-hostile");
        let mass = |v: &str| {
            let v = v.to_string();
            x33_mission(move |t| {
                t.replace(
                    "initial_state: OnPad",
                    &format!("initial_mass_kg: {v}, initial_state: OnPad"),
                )
            })
        };
        let cases: Vec<(&str, String, &str)> = vec![
            ("mass-1e300.ron", mass("1e300"), "initial_mass_kg = 1e300 is out of range"),
            ("mass-nan.ron", mass("NaN"), "initial_mass_kg = NaN is out of range"),
            (
                "deep.ron",
                format!("Vehicle(schema: 1, stages: {})", "[".repeat(100_000)),
                "deep.ron:",
            ),
            ("open-comment.ron", "(schema: 1, /* never closed".into(), "open-comment.ron"),
            ("empty.ron", String::new(), "empty.ron"),
            (
                "dto.ron",
                "WindLibrary(schema: 1, name: \"x\", provenance: \"p\", alt_m: [0, 1], \
                 pairs: [(index: 0, guidance: Profile(east_m_s: [0, 0]))])"
                    .into(),
                "expected a wind profile (`(east_m_s: [...], north_m_s: [...])`), found `Profile(`",
            ),
            (
                "fields.ron",
                format!("(schema: 1, {})", "a: 1, ".repeat(100_000)),
                "found fields schema, a, a",
            ),
            ("bom.ron", format!("\u{feff}{}", x33_mission(|t| t)), ""),
        ];
        for (name, text, _) in &cases {
            std::fs::write(dir.path().join(name), text).expect("write");
        }
        std::fs::write(dir.path().join("binary.ron"), [0xffu8, 0x00, 0xfe]).expect("write");
        symlink("/dev/zero", dir.path().join("zero.ron")).expect("link");
        symlink("no-such-file", dir.path().join("dangling.ron")).expect("link");
        symlink(".", dir.path().join("loop")).expect("link");
        let c = collect(&[dir.path().to_path_buf()]).expect("walk");
        assert_eq!(c.files.len(), cases.len() + 3);
        assert_eq!(c.skipped.len(), 1);
        let outcomes = check_files(&c.files);
        for o in &outcomes {
            let name = o.file.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            let expected = cases.iter().find(|c| c.0 == name).map_or("", |c| c.2);
            match &o.result {
                Ok(_) => assert_eq!(name, "bom.ron", "{name} was accepted"),
                Err(e) => {
                    let first = e.lines().next().unwrap_or_default();
                    assert!(first.contains(name), "{first}");
                    assert!(first.contains(expected), "{name}: {first}");
                    assert!(!e.contains("Dto") && !e.contains(" { "), "{name}: {e}");
                    assert!(e.len() < 1000, "{name}: {} bytes of message", e.len());
                }
            }
        }
        let by_name = |n: &str| {
            outcomes.iter().find(|o| o.file.ends_with(n)).and_then(|o| o.result.as_ref().err())
        };
        assert!(by_name("zero.ron").is_some_and(|e| e.contains("is not a regular file")));
        assert!(by_name("binary.ron").is_some_and(|e| e.contains("is not UTF-8 text")));
        assert!(by_name("dangling.ron").is_some_and(|e| e.contains("cannot read file")));
    }
}
