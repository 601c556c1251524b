//! vehicle (being filled in)
