//! wind_library (being filled in)
