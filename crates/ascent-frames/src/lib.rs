//! # ascent-frames — coordinate frames and non-dimensional scales (placeholder, being filled in)
