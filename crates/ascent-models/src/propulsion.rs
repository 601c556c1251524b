//! propulsion (being filled in)
