//! atmosphere (being filled in)
