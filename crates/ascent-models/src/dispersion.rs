//! dispersion (being filled in)
