//! # ascent-models — environment and vehicle models (placeholder, being filled in)
