//! setup (being filled in)
