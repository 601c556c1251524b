//! # ascent-models — environment and vehicle models
//!
//! The physical models that the guidance solvers (`ascent-exo`, `ascent-endo`) and the simulator
//! (`ascent-sim`) share, so that both see one definition of the atmosphere, the vehicle and the
//! winds. Every model validates itself on construction and returns a [`ModelError`] naming the
//! offending quantity, its value and the allowed range; nothing here panics on bad input.
//!
//! | module | owns | report / source |
//! |---|---|---|
//! | [`earth`] | μ, J2 (EGM96), standard g₀, WGS-84 radius and rotation rate | note §6.1 |
//! | [`gravity`] | inverse-square, J2 (simulator only, off by default) and linear gravity with its Schuler rate, each with ∂g/∂r | §4.4, §7.3 eq. (4) |
//! | [`atmosphere`] | US Standard Atmosphere 1976 from −5 to 1000 km with analytic dρ/dh, dp/dh, da/dh; exponential atmosphere; the density scale ε of the continuation | §4.4 eqs. (11)–(13), App. A, §5.4 eq. (19) |
//! | [`dispersion`] | seeded, altitude-correlated density/pressure perturbations around US-76 | §12.2.1; note §5.5 |
//! | [`aero`] | C_A(M, α), C_N(M, α) tables with C¹ interpolation and ∂/∂α, ∂/∂M; drag-only model; dispersion factors | §4.4, §4.6 eq. (33), App. A |
//! | [`propulsion`] | liquid engines (vacuum thrust, Isp, exit area, throttle range, the g₀ of ṁ = T/(g₀I_sp)), solid-motor thrust curves | §4.2 eq. (3), §4.4 eq. (13), §4.7 eq. (42), §12.2 |
//! | [`vehicle`] | staged vehicles: parallel engine groups, strap-on boosters dropped at burnout or time, jettisons, staging events, summaries (burn time, ideal Δv, T/W), dispersions | §6.1, §7.3, Tables 4–5, 14, 16, 17, 19 |
//! | [`wind`] | wind profiles (C¹, with altitude derivative), guidance/actual wind pairs, the seeded KSC-February pair generator | §4.4 eq. (14), §6.3, §12; note §5 |
//!
//! ## Assumptions and limitations
//! - Altitudes are geometric, above the reference surface the caller chooses (the simulator uses
//!   WGS-84 geodetic altitude).
//! - The g₀ that converts specific impulse into mass flow is a per-engine parameter: the report's
//!   tables use two conventions (see `docs/report-typos.md`). The non-dimensional g₀ of the
//!   solvers (μ/R₀²) is unrelated and lives in `ascent_frames::Scales`.
//! - Surrogate data (X-33-class aero, winged RLV, Ares I, KSC winds, density dispersions) are
//!   documented engineering estimates, not published databases; their provenance is in
//!   `fixtures/*/PROVENANCE.md`.
//!
//! ## What it never touches
//! Files, threads, command lines and solvers. Random draws happen only in the seeded generators
//! ([`wind`], [`dispersion`]), from an explicit `u64` seed.

pub mod aero;
pub mod atmosphere;
pub mod dispersion;
pub mod earth;
pub mod error;
pub mod gravity;
pub mod propulsion;
pub mod vehicle;
pub mod wind;

pub use error::ModelError;
