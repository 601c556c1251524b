//! earth (being filled in)
