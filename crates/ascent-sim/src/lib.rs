//! # ascent-sim — simulation, mission files and the `ascent` tool (being filled in)

pub mod cli;
pub mod config;
pub mod flight;
pub mod guidance;
pub mod output;
pub mod run;
pub mod setup;
pub mod wind_library;
