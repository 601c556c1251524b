//! Atmospheric (density and pressure) dispersions for Monte Carlo runs: seeded,
//! altitude-correlated perturbations around USSA76 with the structure and magnitudes of data note
//! `environment-and-vehicles.md` §5.5 (the report used a GRAM-like in-house model, report-notes.md).
//!
//! # Model (data note §5.5, GRAM-style structure \[S\], KSC-February numbers \[E\])
//!
//! ```text
//! ρ(z) = ρ_US76(z) [1 + δ(z)],    δ(z) = σ(z) [c₁ s(z) ξ₁ + c₂ ξ₂(z)] / n(z)
//! s(z) = tanh((z − z_iso)/w),     n(z) = √(c₁² s(z)² + c₂²),     c₁² + c₂² = 1
//! ```
//!
//! - ξ₁ ~ N(0, 1) is one profile-wide draw (the large-scale part). s(z) changes sign across the
//!   isopycnic level z_iso ≈ 8–9 km at KSC, so large-scale anomalies below and above it are
//!   anticorrelated (J. Appl. Meteor. 3(3):290, 1964, via the data note).
//! - ξ₂(z) is a stationary unit Gaussian process with squared-exponential correlation
//!   exp(−Δz²/(2L²)), L ≈ 5 km (the small-scale part).
//! - The normalisation n(z) makes the standard deviation of δ(z) exactly σ(z), the tabulated 1-σ
//!   (also near z_iso, where s → 0 and the small-scale part carries all of it).
//! - σ(z) is the note's table, interpolated by a monotone C¹ cubic (PCHIP), constant outside it.
//!
//! Pressure varies less than density: δ_p = k δ with k = 0.5 by default, and the temperature
//! follows from the ideal gas at fixed molar mass, 1 + δ_T = (1 + δ_p)/(1 + δ), i.e.
//! δ_T ≈ δ_p − δ = −0.5 δ (data note §5.5: "p varies less than ρ, with δ_T ≈ δ_p − δ_ρ"). The
//! sign is physical (a warm anomaly is a light one) and the size is an engineering choice \[E\]:
//! hydrostatics makes δ_p(z) a vertical average of the density anomalies above z, which smooths
//! the sign-changing large-scale part and the small-scale part, so |δ_p| < |δ|; with σ = 2 % at the
//! surface, k = 0.5 gives σ_p = 1 % (10 hPa) and σ_T ≈ 1 % (≈ 3 K). The speed of sound follows
//! the temperature, V_s = V_s,US76 √((1 + δ_p)/(1 + δ)).
//!
//! # Smoothness
//!
//! δ(z) is C¹ and its derivative is analytic, so dρ/dh, dp/dh and dV_s/dh of a
//! [`DispersedAtmosphere`] are consistent with the values (the optimal-control costates
//! differentiate ρ and V_s, report App. A). ξ₂ is drawn on a uniform grid by a discrete Gaussian
//! convolution of white noise (exact squared-exponential correlation up to the kernel
//! truncation at 5 kernel widths) and interpolated by a C² cubic spline with zero end slopes; s
//! and n are smooth; σ is C¹.
//!
//! # Sources
//!
//! Earth-GRAM 2010 (NASA/TM-2011-216467) for the large-scale/small-scale split; Quiroz 1961
//! (AD0254761) and J. Appl. Meteor. 3(3):290 (1964) for the magnitudes and the isopycnic layer, as
//! summarised in data note §5.5. USSA76 (NOAA-S/T 76-1562) is the mean.

mod dispersed;
mod params;
mod perturbation;

pub use dispersed::DispersedAtmosphere;
pub use params::DensityDispersionParams;
pub use perturbation::{DensityPerturbation, DensityPerturbationSample};
