//! # ascent-endo — endo-atmospheric optimal ascent guidance
//!
//! **Status: not yet implemented** (tracked by the endo-atmospheric issue). This crate holds only
//! its charter until then; nothing here is callable.
//!
//! ## What it will own
//! - The dimensionless 3-DOF dynamics of report §4.4 (eqs. 10–14) with Earth-relative velocity,
//!   winds, the zero-sideslip body frame of §4.3 and back-pressure thrust loss.
//! - The optimal control of §4.6: α from eq. (33) (bracketed root), 1_b* from eq. (34), and the
//!   costate equations (22)–(23) of App. A.
//! - The path constraints of §4.7: |qα| ≤ Q_α (eqs. 35–41), T ≤ T_max by throttle (eq. 42),
//!   q ≤ q_max by the throttle feedback law (eqs. 49–52).
//! - The finite-difference transcription of §5.1 (midpoint rule, corrected per the report notes),
//!   the modified Newton method with halving line search (§5.2), block elimination (§5.3) and
//!   faer's sparse LU, density continuation (§5.4) and the final-time secant search (§6.1).
//!
//! ## What it never touches
//! File formats, random numbers, threads and the simulator's integration loop (those belong to
//! `ascent-sim`); the vacuum multiple-shooting solver (that is `ascent-exo`).
