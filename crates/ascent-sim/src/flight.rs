//! flight (being filled in)
