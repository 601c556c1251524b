//! # ascent-sim — simulation, mission files and the `ascent` tool (placeholder, being filled in)
