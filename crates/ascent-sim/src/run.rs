//! run (being filled in)
