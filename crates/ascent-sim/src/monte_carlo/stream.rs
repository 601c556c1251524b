//! The random stream of one run: a PCG64 (MCG variant, as the density dispersions of
//! `ascent-models`) seeded from (master seed, run index) only, so that run k draws the same
//! numbers whichever thread, shard or order flies it (lib.rs "Assumptions").

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijection of u64 with full avalanche.
const fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `run` of a campaign with master seed `master_seed`:
/// splitmix64(master ⊕ splitmix64(k)), distinct for distinct k under one master seed.
pub fn run_seed(master_seed: u64, run: usize) -> u64 {
    splitmix64(master_seed ^ splitmix64(run as u64))
}

/// The random stream of run `run` ([`run_seed`]).
pub fn run_rng(master_seed: u64, run: usize) -> Pcg64Mcg {
    Pcg64Mcg::seed_from_u64(run_seed(master_seed, run))
}
