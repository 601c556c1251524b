//! [`WindPair`]: the (guidance, actual) wind profiles of one simulated "day of launch"
//! (report §12).

use super::WindProfile;

/// One day-of-launch wind pair (report §12: "The first of each pair is a smoothed (filtered)
/// profile of measured wind data; the second is unfiltered and measured on average 2 hours
/// later. The smoothed profile in each pair is used in the guidance solution, and the unfiltered
/// profile is used in simulation of the trajectory").
///
/// For the §6.3 "same smoothed profile" runs, use [`WindPair::same`] with the smoothed profile.
#[derive(Debug, Clone, PartialEq)]
pub struct WindPair {
    /// The profile the guidance is told: smoothed (low-pass) profile of the earlier measurement.
    pub guidance: WindProfile,
    /// The profile the vehicle meets: raw (unfiltered) profile about two hours later.
    pub actual: WindProfile,
}

impl WindPair {
    /// A pair whose guidance and actual profiles are the same (report §6.3, "perfect wind
    /// information").
    pub fn same(profile: WindProfile) -> Self {
        Self { guidance: profile.clone(), actual: profile }
    }

    /// The calm pair: zero wind for guidance and vehicle.
    pub fn calm() -> Self {
        Self::same(WindProfile::zero())
    }
}
