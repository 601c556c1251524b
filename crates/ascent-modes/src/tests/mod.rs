//! Property tests of the modes: constraints vanish on target orbits, the transversality oracle
//! of eqs. (25)–(26), analytic vs finite-difference Jacobians, named ⇔ general equivalence,
//! and the report typos/degeneracies found.

mod general;
mod named;
mod support;
mod typos;
