//! `ascent check FILE|DIR…`: load and validate configuration files, print a readable summary of
//! each (or every error), exit 0 when all are valid, 1 when any is invalid, 2 on usage errors.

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
}

/// The outcome of checking one file.
#[derive(Debug)]
pub struct FileOutcome {
    /// The file.
    pub file: PathBuf,
    /// Its summary, or the error message.
    pub result: Result<Report, String>,
}

/// Expands the arguments into the list of files to check (sorted within each directory).
///
/// # Errors
/// A path that does not exist, or a directory without `.ron` files (usage errors).
pub fn collect_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let before = out.len();
            walk(p, &mut out)
                .map_err(|e| format!("{}: cannot read directory: {e}", p.display()))?;
            if out.len() == before {
                return Err(format!("{}: no .ron files below this directory", p.display()));
            }
        } else if p.is_file() {
            out.push(p.clone());
        } else {
            return Err(format!("{}: no such file or directory", p.display()));
        }
    }
    Ok(out)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(dir)?.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, out)?;
        } else if p.extension().is_some_and(|x| x == "ron") {
            out.push(p);
        }
    }
    Ok(())
}

/// Checks every file (never panics; each error becomes a message).
pub fn check_files(files: &[PathBuf]) -> Vec<FileOutcome> {
    files
        .iter()
        .map(|f| FileOutcome {
            file: f.clone(),
            result: load_any(f).map(|l| report_for(f, &l)).map_err(|e| e.to_string()),
        })
        .collect()
}

/// Runs `ascent check`; returns the exit code.
pub fn run(args: &CheckArgs) -> u8 {
    let files = match collect_files(&args.paths) {
        Ok(f) => f,
        Err(msg) => {
            eprintln!("error: {msg}");
            return EXIT_USAGE;
        }
    };
    let outcomes = check_files(&files);
    let n_bad = outcomes.iter().filter(|o| o.result.is_err()).count();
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
        });
        match serde_json::to_string_pretty(&doc) {
            Ok(s) => println!("{s}"),
            Err(e) => eprintln!("error: cannot format JSON: {e}"),
        }
    } else {
        for o in &outcomes {
            match &o.result {
                Ok(r) if !args.quiet => print!("{}", r.to_text()),
                Ok(_) => {}
                Err(e) => eprintln!("error: {e}\n"),
            }
        }
        let n_ok = outcomes.len() - n_bad;
        let n_unreachable = outcomes
            .iter()
            .filter(|o| o.result.as_ref().is_ok_and(|r| !r.unreachable.is_empty()))
            .count();
        println!(
            "{n_ok} valid, {n_bad} invalid ({} files checked){}",
            outcomes.len(),
            if n_unreachable > 0 {
                format!("; {n_unreachable} valid mission(s) CANNOT REACH their target")
            } else {
                String::new()
            }
        );
    }
    let n_unreachable = outcomes
        .iter()
        .filter(|o| o.result.as_ref().is_ok_and(|r| !r.unreachable.is_empty()))
        .count();
    if n_bad > 0 {
        EXIT_INVALID
    } else if n_unreachable > 0 {
        EXIT_INFEASIBLE
    } else {
        EXIT_OK
    }
}
