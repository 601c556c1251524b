//! # ascent-sim — simulation, mission files and the `ascent` tool (being filled in)

pub mod cli;
pub mod config;
pub mod wind_library;
