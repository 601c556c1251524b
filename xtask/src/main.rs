//! `cargo xtask` — project automation (being filled in).

mod gen_winds;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("gen-winds") => gen_winds::run(&args[1..]),
        _ => {
            eprintln!("usage: cargo xtask <gen-winds>");
            std::process::exit(2)
        }
    }
}
