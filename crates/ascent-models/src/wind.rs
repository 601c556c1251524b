//! wind (being filled in)
