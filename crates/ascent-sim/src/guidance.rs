//! guidance (being filled in)
