//! `cargo xtask` — project automation (placeholder, being filled in).
fn main() {}
