//! The `ascent` command-line tool: a thin wrapper over [`ascent_sim::cli`].

fn main() -> std::process::ExitCode {
    ascent_sim::cli::main()
}
