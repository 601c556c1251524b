//! Unit tests of the flight simulator (fast: each flight is at most a few hundred thousand
//! cheap RK4 steps). Shared vehicle and guidance builders live in [`support`].

mod aero;
mod burn;
mod coast;
mod forces;
mod guidance;
mod staging;
mod support;
mod termination;
