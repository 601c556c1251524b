//! # ascent-exo — exo-atmospheric analytical multiple shooting (placeholder, being filled in)
