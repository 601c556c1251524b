//! gravity (being filled in)
