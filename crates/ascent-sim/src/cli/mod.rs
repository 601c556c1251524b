//! cli (being filled in)
