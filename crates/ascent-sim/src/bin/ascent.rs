//! The `ascent` command-line tool (being filled in).
fn main() {}
