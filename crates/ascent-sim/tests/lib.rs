//! Integration tests of `ascent-sim`: every fixture loads, every broken file is rejected with a
//! message naming file, field and allowed range, the `ascent` binary's exit codes, and the exo
//! V&V case files against report Tables 6, 9 and 12. One test binary (style.md L15).

mod broken;
mod cli;
mod exo_cases;
mod fixtures;
mod support;
mod vehicles;
