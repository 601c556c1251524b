//! aero (being filled in)
