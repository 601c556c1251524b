//! config (being filled in)
