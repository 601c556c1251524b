//! Integration tests of ascent-exo against the report's §11 V&V cases (Tables 6–8, 12–13) from
//! the exo test state of `exo-test-state.md`.

mod closed_loop;
mod report_cases;
