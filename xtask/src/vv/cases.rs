//! The 41 exo-atmospheric V&V cases of report §11 (Tables 6, 9, 12 targets; Tables 7, 8, 10,
//! 11, 13 results), the three initial-state families of `fixtures/exo-test-state.md`, and the
//! burn–coast–burn [`ExoProblem`] and terminal mode of each case. Moved here from
//! `crates/ascent-exo/tests/report_cases` (targets, states, vehicle) and extended with every
//! published row (coast, second burn, final mass, true anomaly for OTIS, AMS and AMS
//! closed-loop), which was extracted from the report text by a script and checked by the unit
//! tests below against the mission files `fixtures/missions/exo/case-NN.ron`.

use ascent_exo::{ArcSpec, BurnDuration, ExoProblem};
use ascent_modes::{Apsis, Mode31, Mode41, Mode43, Mode46, Mode51, TerminalConditions};
use nalgebra::Vector3;

/// Reference radius R₀ of the report's non-dimensionalisation and of target altitudes, m.
pub const R0_M: f64 = 6_378_137.0;
/// Earth gravitational parameter, m³/s² (exo-test-state.md).
pub const MU_M3_S2: f64 = 3.986004418e14;
/// Upper bound of the optimised coast, s (the longest published coast is 338 s).
pub const MAX_COAST_S: f64 = 600.0;
/// Super X-33 vacuum burn (Table 4): thrust N, ṁ kg/s (g₀ = 9.80665, Isp 711.395 s), s.
pub const BURN1: (f64, f64, f64) = (2_303_000.0, 330.1129, 81.7902);
/// X-37 burn (Table 5): thrust N, ṁ kg/s (g₀ = 9.80665, Isp 330 s).
pub const BURN2: (f64, f64) = (29_269.0, 9.044265);
/// Super X-33 dry mass jettisoned before the X-37 burn, kg (exo-test-state.md).
pub const JETTISON_KG: f64 = 37_557.0;
/// Initial mass, kg (37,557 + 27,000 + 5,443, report-notes.md).
pub const INITIAL_MASS_KG: f64 = 70_000.0;

/// The initial-state families of exo-test-state.md (one per target inclination).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// 51.6° plane (RAAN 255°).
    I516,
    /// 28.5° plane (RAAN 182.7°).
    I285,
    /// 40° plane (case 41).
    I40,
}

impl Family {
    /// ECI position (m) and velocity (m/s) at 90 km (exo-test-state.md table).
    pub fn state(self) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            Family::I516 => (
                Vector3::new(1120667.7645, -5525518.7160, 3170101.4071),
                Vector3::new(1629.2691, 48.1590, 1969.8560),
            ),
            Family::I285 => (
                Vector3::new(1180442.4562, -5577637.5239, 3055046.8917),
                Vector3::new(2435.9521, -655.2048, 417.1502),
            ),
            Family::I40 => (
                Vector3::new(1151164.0051, -5537590.6641, 3137946.3541),
                Vector3::new(2040.8279, -114.7567, 1535.9110),
            ),
        }
    }
}

/// A terminal target in the units of the report's tables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Mode 31 (§9.1): perigee altitude m, e, i deg.
    M31 { hp_m: f64, e: f64, i_deg: f64 },
    /// Mode 43 (§9.3): perigee altitude m, e, i deg; insertion at perigee.
    M43 { hp_m: f64, e: f64, i_deg: f64 },
    /// Mode 41 (§9.2): perigee altitude m, e, i deg, Ω deg.
    M41 { hp_m: f64, e: f64, i_deg: f64, raan_deg: f64 },
    /// Mode 51 (§9.5): perigee altitude m, e, i deg, Ω deg; insertion at perigee.
    M51 { hp_m: f64, e: f64, i_deg: f64, raan_deg: f64 },
    /// Mode 46 (§9.4): altitude m, speed m/s, i deg, γ deg.
    M46 { h_m: f64, v_m_s: f64, i_deg: f64, gamma_deg: f64 },
}

impl Target {
    /// The report's mode number.
    pub fn mode_number(&self) -> u32 {
        match self {
            Target::M31 { .. } => 31,
            Target::M43 { .. } => 43,
            Target::M41 { .. } => 41,
            Target::M51 { .. } => 51,
            Target::M46 { .. } => 46,
        }
    }

    /// Target semi-major axis, m (None for Mode 46).
    pub fn semi_major_axis_m(&self) -> Option<f64> {
        match *self {
            Target::M31 { hp_m, e, .. }
            | Target::M43 { hp_m, e, .. }
            | Target::M41 { hp_m, e, .. }
            | Target::M51 { hp_m, e, .. } => Some((R0_M + hp_m) / (1.0 - e)),
            Target::M46 { .. } => None,
        }
    }

    /// Target eccentricity (None for Mode 46).
    pub fn eccentricity(&self) -> Option<f64> {
        match *self {
            Target::M31 { e, .. }
            | Target::M43 { e, .. }
            | Target::M41 { e, .. }
            | Target::M51 { e, .. } => Some(e),
            Target::M46 { .. } => None,
        }
    }

    /// Target inclination, deg.
    pub fn inclination_deg(&self) -> f64 {
        match *self {
            Target::M31 { i_deg, .. }
            | Target::M43 { i_deg, .. }
            | Target::M41 { i_deg, .. }
            | Target::M51 { i_deg, .. }
            | Target::M46 { i_deg, .. } => i_deg,
        }
    }

    /// Target RAAN, deg (Modes 41 and 51 only).
    pub fn raan_deg(&self) -> Option<f64> {
        match *self {
            Target::M41 { raan_deg, .. } | Target::M51 { raan_deg, .. } => Some(raan_deg),
            _ => None,
        }
    }

    /// The ascent-modes terminal conditions (non-dimensional, ECI with Z north).
    pub fn mode(&self) -> anyhow::Result<Box<dyn TerminalConditions + Send + Sync>> {
        let nd = |alt_m: f64| (R0_M + alt_m) / R0_M;
        let z = Vector3::z();
        Ok(match *self {
            Target::M31 { hp_m, e, i_deg } => {
                Box::new(Mode31::new(nd(hp_m) / (1.0 - e), e, i_deg.to_radians(), z)?)
            }
            Target::M43 { hp_m, e, i_deg } => {
                Box::new(Mode43::new(nd(hp_m) / (1.0 - e), e, i_deg.to_radians(), z)?)
            }
            Target::M41 { hp_m, e, i_deg, raan_deg } => {
                Box::new(Mode41::new(nd(hp_m) / (1.0 - e), e, plane_normal(i_deg, raan_deg))?)
            }
            Target::M51 { hp_m, e, i_deg, raan_deg } => Box::new(Mode51::new(
                nd(hp_m) / (1.0 - e),
                e,
                Apsis::Perigee,
                plane_normal(i_deg, raan_deg),
            )?),
            Target::M46 { h_m, v_m_s, i_deg, gamma_deg } => Box::new(Mode46::new(
                nd(h_m),
                v_m_s / (MU_M3_S2 / R0_M).sqrt(),
                i_deg.to_radians(),
                gamma_deg.to_radians(),
                z,
            )?),
        })
    }
}

/// Target plane normal 1_H = (sin Ω sin i, −cos Ω sin i, cos i) in ECI (§9.5 eq. 51).
pub fn plane_normal(i_deg: f64, raan_deg: f64) -> Vector3<f64> {
    let (i, o) = (i_deg.to_radians(), raan_deg.to_radians());
    Vector3::new(o.sin() * i.sin(), -o.cos() * i.sin(), i.cos())
}

/// One published result row (coast s, second burn s, final mass kg, true anomaly deg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportRow {
    /// Coast, s.
    pub coast_s: f64,
    /// Second burn, s.
    pub burn_s: f64,
    /// Final mass, kg.
    pub mass_kg: f64,
    /// True anomaly at insertion, deg (N/A for circular targets and Mode 46).
    pub true_anomaly_deg: Option<f64>,
}

const fn row(coast_s: f64, burn_s: f64, mass_kg: f64, true_anomaly_deg: Option<f64>) -> ReportRow {
    ReportRow { coast_s, burn_s, mass_kg, true_anomaly_deg }
}

/// A V&V case: target and the report's OTIS, AMS and AMS closed-loop rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// Report case number (1–41).
    pub id: u32,
    /// Initial-state family.
    pub family: Family,
    /// Target.
    pub target: Target,
    /// Results table number (7, 8, 10, 11 or 13).
    pub table: u32,
    /// OTIS row.
    pub otis: ReportRow,
    /// AMS (open-loop) row.
    pub ams: ReportRow,
    /// AMS closed-loop row.
    pub ams_closed_loop: ReportRow,
}

impl Case {
    /// The burn–coast–burn problem of every case (exo-test-state.md; Tables 4, 5).
    pub fn problem(&self) -> anyhow::Result<ExoProblem> {
        let (r, v) = self.family.state();
        Ok(ExoProblem::new(
            r,
            v,
            INITIAL_MASS_KG,
            vec![
                ArcSpec::Burn {
                    thrust_newton: BURN1.0,
                    mass_flow_kg_s: BURN1.1,
                    duration: BurnDuration::Fixed { duration_s: BURN1.2 },
                    jettison_before_kg: 0.0,
                },
                ArcSpec::Coast { max_duration_s: MAX_COAST_S },
                ArcSpec::Burn {
                    thrust_newton: BURN2.0,
                    mass_flow_kg_s: BURN2.1,
                    duration: BurnDuration::Free,
                    jettison_before_kg: JETTISON_KG,
                },
            ],
        )?)
    }

    /// The mission file of the case, relative to the workspace root.
    pub fn mission_path(&self) -> String {
        format!("fixtures/missions/exo/case-{:02}.ron", self.id)
    }
}

/// Targets of Tables 6, 9 and 12 by case number, with the family of exo-test-state.md. Cases
/// 17–19 and 36–38 are circular at 300/500/1000 km (report-notes.md: the tables print
/// 1000/500/500 km, contradicted by the burn times).
fn target_of(id: u32) -> Option<(Family, Target)> {
    use Family::*;
    const HP_M: [f64; 3] = [300e3, 500e3, 1000e3];
    let ecc = |k: u32| if k < 3 { 0.1 } else { 0.3 };
    Some(match id {
        1..=6 => {
            let k = id - 1;
            (I516, Target::M31 { hp_m: HP_M[(k % 3) as usize], e: ecc(k), i_deg: 51.6 })
        }
        7 | 8 => (I285, Target::M31 { hp_m: 500e3, e: ecc(3 * (id - 7)), i_deg: 28.5 }),
        9..=14 => {
            let k = id - 9;
            (I516, Target::M43 { hp_m: HP_M[(k % 3) as usize], e: ecc(k), i_deg: 51.6 })
        }
        15 | 16 => (I285, Target::M43 { hp_m: 500e3, e: ecc(3 * (id - 15)), i_deg: 28.5 }),
        17..=19 => (I516, Target::M43 { hp_m: HP_M[(id - 17) as usize], e: 0.0, i_deg: 51.6 }),
        20..=25 => {
            let k = id - 20;
            let hp_m = HP_M[(k % 3) as usize];
            (I516, Target::M41 { hp_m, e: ecc(k), i_deg: 51.6, raan_deg: 250.0 })
        }
        26 | 27 => {
            (I285, Target::M41 { hp_m: 500e3, e: ecc(3 * (id - 26)), i_deg: 28.5, raan_deg: 180.0 })
        }
        28..=33 => {
            let k = id - 28;
            let hp_m = HP_M[(k % 3) as usize];
            (I516, Target::M51 { hp_m, e: ecc(k), i_deg: 51.6, raan_deg: 250.0 })
        }
        34 | 35 => {
            (I285, Target::M51 { hp_m: 500e3, e: ecc(3 * (id - 34)), i_deg: 28.5, raan_deg: 180.0 })
        }
        36..=38 => (
            I516,
            Target::M51 { hp_m: HP_M[(id - 36) as usize], e: 0.0, i_deg: 51.6, raan_deg: 250.0 },
        ),
        39 => (I516, Target::M46 { h_m: 122e3, v_m_s: 7500.0, i_deg: 51.6, gamma_deg: -1.0 }),
        40 => (I516, Target::M46 { h_m: 122e3, v_m_s: 7500.0, i_deg: 51.6, gamma_deg: -2.0 }),
        41 => (I40, Target::M46 { h_m: 100e3, v_m_s: 7000.0, i_deg: 40.0, gamma_deg: -1.0 }),
        _ => return None,
    })
}

/// Published rows: (case, table, [OTIS, AMS, AMS closed-loop]) from report Tables 7, 8, 10, 11
/// and 13 (coast s, 2nd burn s, final mass kg, true anomaly deg).
const ROWS: [(u32, u32, [ReportRow; 3]); 41] = [
    (
        1,
        7,
        [
            row(24.6240, 334.0512, 2421.7212, Some(7.43432)),
            row(20.0371, 334.3829, 2416.8352, Some(0.00000)),
            row(26.4927, 331.7147, 2438.4000, Some(6.21815)),
        ],
    ),
    (
        2,
        7,
        [
            row(135.2167, 345.9007, 2314.5505, Some(11.41668)),
            row(126.1379, 346.8496, 2304.0113, Some(0.00000)),
            row(134.5228, 343.6698, 2329.8000, Some(11.13721)),
        ],
    ),
    (
        3,
        7,
        [
            row(293.8752, 389.6641, 1918.7385, Some(10.29114)),
            row(226.0024, 390.5117, 1908.8694, Some(0.00000)),
            row(243.9442, 388.0392, 1922.5500, Some(12.08240)),
        ],
    ),
    (
        4,
        7,
        [
            row(54.2115, 386.7927, 1944.7088, Some(2.38447)),
            row(43.9989, 386.6586, 1943.7401, Some(0.00000)),
            row(53.1648, 384.5900, 1958.7500, Some(1.29348)),
        ],
    ),
    (
        5,
        7,
        [
            row(152.4945, 395.3354, 1867.4451, Some(6.08704)),
            row(132.0432, 396.0864, 1858.4179, Some(0.00000)),
            row(142.8387, 393.3418, 1877.3000, Some(6.75834)),
        ],
    ),
    (
        6,
        7,
        [
            row(257.3082, 427.3834, 1577.5918, Some(11.21645)),
            row(207.8629, 429.6897, 1554.3082, Some(0.00000)),
            row(226.6251, 425.4743, 1587.7000, Some(12.72862)),
        ],
    ),
    (
        7,
        7,
        [
            row(129.0704, 345.5416, 2317.7982, Some(12.07388)),
            row(129.1712, 345.9306, 2312.3279, Some(0.00000)),
            row(137.6387, 342.7682, 2338.8500, Some(10.95298)),
        ],
    ),
    (
        8,
        7,
        [
            row(126.4071, 394.4810, 1875.1728, Some(8.65202)),
            row(135.5817, 395.3242, 1865.3161, Some(0.00000)),
            row(146.4793, 392.5993, 1886.3500, Some(6.55688)),
        ],
    ),
    (
        9,
        8,
        [
            row(34.1034, 334.7211, 2415.6628, Some(0.00000)),
            row(18.1730, 334.3978, 2416.6999, Some(0.00001)),
            row(26.7410, 331.8191, 2438.4000, Some(0.00688)),
        ],
    ),
    (
        10,
        8,
        [
            row(159.6698, 346.2189, 2311.6721, Some(0.00000)),
            row(120.9575, 346.9562, 2303.0468, Some(0.00000)),
            row(130.6213, 344.5979, 2320.7500, Some(0.05877)),
        ],
    ),
    (
        11,
        8,
        [
            row(307.5751, 390.7985, 1908.4785, Some(0.00000)),
            row(219.6417, 390.9169, 1905.2019, Some(0.00001)),
            row(238.4151, 390.0967, 1904.4500, Some(0.33734)),
        ],
    ),
    (
        12,
        8,
        [
            row(36.9882, 387.9814, 1933.9577, Some(0.00000)),
            row(35.0215, 386.7056, 1943.3146, Some(0.00000)),
            row(50.0246, 384.6953, 1958.7500, Some(0.01839)),
        ],
    ),
    (
        13,
        8,
        [
            row(166.2501, 396.8354, 1853.8786, Some(0.00000)),
            row(112.2931, 396.3527, 1856.0081, Some(0.00000)),
            row(126.6136, 394.5985, 1868.2500, Some(0.01075)),
        ],
    ),
    (
        14,
        8,
        [
            row(293.3618, 431.1413, 1543.6039, Some(0.00000)),
            row(187.5651, 430.6763, 1545.3795, Some(0.00000)),
            row(206.4970, 430.4641, 1542.4500, Some(0.06999)),
        ],
    ),
    (
        15,
        8,
        [
            row(170.3501, 348.4420, 2291.5658, Some(0.00000)),
            row(106.7140, 350.5581, 2270.4490, Some(0.41001)),
            row(128.8965, 346.3061, 2302.6500, Some(0.11132)),
        ],
    ),
    (
        16,
        8,
        [
            row(172.6211, 397.0370, 1852.0556, Some(0.00000)),
            row(115.9672, 395.5898, 1862.9119, Some(0.00000)),
            row(130.4734, 393.7107, 1877.3000, Some(0.08649)),
        ],
    ),
    (
        17,
        8,
        [
            row(27.7985, 302.1463, 2710.2808, None),
            row(21.4543, 301.3659, 2715.6387, None),
            row(26.5988, 298.4510, 2737.0500, None),
        ],
    ),
    (
        18,
        8,
        [
            row(174.1365, 315.1391, 2592.7694, None),
            row(132.5598, 315.9119, 2583.9970, None),
            row(139.9287, 313.4425, 2601.3000, None),
        ],
    ),
    (
        19,
        8,
        [
            row(319.0053, 366.0883, 2131.9660, None),
            row(240.3386, 365.9951, 2130.7439, None),
            row(258.0000, 365.2223, 2130.7000, None),
        ],
    ),
    (
        20,
        10,
        [
            row(259.9649, 351.9201, 2260.1084, Some(28.88764)),
            row(219.0324, 352.1562, 2255.9867, Some(20.38100)),
            row(231.6762, 349.9753, 2275.5000, Some(19.04381)),
        ],
    ),
    (
        21,
        10,
        [
            row(270.9058, 361.7805, 2170.9273, Some(11.64281)),
            row(191.2724, 363.3863, 2154.3536, Some(0.98688)),
            row(204.5619, 364.9046, 2139.7500, Some(1.61218)),
        ],
    ),
    (
        22,
        10,
        [
            row(299.9342, 398.2460, 1841.1204, Some(8.97000)),
            row(211.8645, 401.6461, 1808.1027, Some(10.88184)),
            row(227.6674, 400.0388, 1813.9500, Some(12.15001)),
        ],
    ),
    (
        23,
        10,
        [
            row(265.5381, 399.2454, 1832.0815, Some(10.57011)),
            row(210.3717, 397.9093, 1841.9211, Some(6.07592)),
            row(227.1023, 396.1889, 1850.1500, Some(5.03092)),
        ],
    ),
    (
        24,
        10,
        [
            row(222.2749, 407.0645, 1761.3633, Some(2.34400)),
            row(158.6010, 407.3729, 1756.2756, Some(3.49641)),
            row(174.9292, 404.9382, 1777.7500, Some(4.93180)),
        ],
    ),
    (
        25,
        10,
        [
            row(285.9631, 442.5412, 1440.4989, Some(11.85391)),
            row(149.9988, 438.8672, 1471.2519, Some(11.49603)),
            row(164.2296, 436.9191, 1488.1500, Some(14.74207)),
        ],
    ),
    (
        26,
        10,
        [
            row(130.6578, 345.4328, 2318.7820, Some(12.48016)),
            row(88.9099, 346.4386, 2307.7307, Some(12.04604)),
            row(94.3723, 343.9121, 2329.8000, Some(15.26107)),
        ],
    ),
    (
        27,
        10,
        [
            row(219.2165, 396.1688, 1859.9077, Some(0.00000)),
            row(15.7832, 396.0942, 1858.3475, Some(12.37148)),
            row(21.0860, 393.6329, 1877.3000, Some(16.89375)),
        ],
    ),
    (
        28,
        11,
        [
            row(188.2341, 356.1665, 2221.7026, Some(0.23231)),
            row(168.6447, 356.3202, 2218.3019, Some(0.00000)),
            row(177.0205, 354.2091, 2230.2500, Some(0.16114)),
        ],
    ),
    (
        29,
        11,
        [
            row(228.3949, 366.3698, 2129.4199, Some(0.22885)),
            row(188.8833, 363.5015, 2153.3116, Some(0.00001)),
            row(198.4591, 361.0573, 2166.9000, Some(0.01260)),
        ],
    ),
    (
        30,
        11,
        [
            row(326.8909, 398.5508, 1838.3637, Some(0.22111)),
            row(230.6249, 401.1288, 1812.7843, Some(0.00001)),
            row(248.3052, 399.9408, 1823.0000, Some(0.02116)),
        ],
    ),
    (
        31,
        11,
        [
            row(182.9739, 399.9333, 1825.8598, Some(0.19379)),
            row(170.6421, 399.4623, 1827.8661, Some(0.00000)),
            row(182.1409, 397.6953, 1841.1000, Some(0.03067)),
        ],
    ),
    (
        32,
        11,
        [
            row(235.0993, 405.9083, 1771.8204, Some(0.14380)),
            row(180.8982, 405.2135, 1761.5226, Some(0.00000)),
            row(193.6338, 404.8655, 1777.7500, Some(0.00441)),
        ],
    ),
    (
        33,
        11,
        [
            row(317.0431, 438.8030, 1474.3089, Some(0.13850)),
            row(201.6559, 437.9284, 1479.7483, Some(0.00000)),
            row(220.8111, 437.2554, 1479.1000, Some(0.09196)),
        ],
    ),
    (
        34,
        11,
        [
            row(151.4102, 347.6747, 2298.5052, Some(0.22882)),
            row(122.5030, 346.2990, 2308.9943, Some(0.00000)),
            row(132.1887, 343.9411, 2329.8000, Some(0.00545)),
        ],
    ),
    (
        35,
        11,
        [
            row(158.9689, 397.0465, 1851.9692, Some(0.14366)),
            row(114.0376, 395.8322, 1860.7183, Some(0.00000)),
            row(128.4066, 394.1371, 1868.2500, Some(0.00323)),
        ],
    ),
    (
        36,
        11,
        [
            row(200.4568, 330.3483, 2455.2113, None),
            row(171.1778, 330.8833, 2448.5065, None),
            row(178.0483, 328.7342, 2465.5500, None),
        ],
    ),
    (
        37,
        11,
        [
            row(159.8574, 339.3094, 2374.1639, None),
            row(196.6761, 337.2291, 2391.0771, None),
            row(204.6825, 334.6980, 2411.2500, None),
        ],
    ),
    (
        38,
        11,
        [
            row(337.8690, 380.0354, 2005.8236, None),
            row(248.9145, 378.2907, 2019.4688, None),
            row(265.7263, 377.1271, 2022.1000, None),
        ],
    ),
    (
        39,
        13,
        [
            row(0.9908, 272.5345, 2978.1001, None),
            row(0.0000, 267.9072, 3018.4401, None),
            row(0.1315, 265.6799, 3035.7000, None),
        ],
    ),
    (
        40,
        13,
        [
            row(0.3931, 267.7783, 3021.1169, None),
            row(0.1763, 263.2835, 3060.2844, None),
            row(0.0392, 260.8845, 3080.9500, None),
        ],
    ),
    (
        41,
        13,
        [
            row(0.9037, 226.0943, 3398.1224, None),
            row(0.0007, 222.9545, 3425.2613, None),
            row(0.0318, 221.4846, 3433.9000, None),
        ],
    ),
];

/// All 41 cases in order.
pub fn all_cases() -> Vec<Case> {
    ROWS.iter()
        .filter_map(|&(id, table, [otis, ams, ams_closed_loop])| {
            let (family, target) = target_of(id)?;
            Some(Case { id, family, target, table, otis, ams, ams_closed_loop })
        })
        .collect()
}

/// The cases with the given ids (all when `ids` is empty); unknown ids are an error.
pub fn select(ids: &[u32]) -> anyhow::Result<Vec<Case>> {
    let all = all_cases();
    if ids.is_empty() {
        return Ok(all);
    }
    ids.iter()
        .map(|id| {
            all.iter()
                .find(|c| c.id == *id)
                .copied()
                .ok_or_else(|| anyhow::anyhow!("no exo V&V case {id} (cases are 1-41)"))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_sim::config::{TargetSpec, load_mission_file};

    /// Relative tolerance on a, e, i, Ω between this table and the mission files (both typed
    /// from the same report numbers; the files store perigee altitudes in m and angles in deg).
    const TARGET_REL_TOL: f64 = 1e-12;

    #[test]
    fn forty_one_cases_with_three_rows_each_in_the_report_tables() {
        let cases = all_cases();
        assert_eq!(cases.len(), 41);
        for (k, c) in cases.iter().enumerate() {
            assert_eq!(c.id as usize, k + 1);
            let want_table = match c.target.mode_number() {
                31 => 7,
                43 => 8,
                41 => 10,
                51 => 11,
                _ => 13,
            };
            assert_eq!(c.table, want_table, "case {}", c.id);
            // Every published second burn lies in 220–445 s and every mass in 1400–3440 kg.
            for r in [c.otis, c.ams, c.ams_closed_loop] {
                assert!((220.0..445.0).contains(&r.burn_s), "case {}", c.id);
                assert!((1400.0..3440.0).contains(&r.mass_kg), "case {}", c.id);
            }
            let circular = c.target.eccentricity() == Some(0.0);
            assert_eq!(circular || c.target.mode_number() == 46, c.otis.true_anomaly_deg.is_none());
        }
    }

    #[test]
    fn targets_and_initial_states_match_the_mission_files() {
        let root = crate::vv::workspace_root();
        let close = |a: f64, b: f64| (a - b).abs() <= TARGET_REL_TOL * b.abs().max(1.0);
        for c in all_cases() {
            let m = load_mission_file(&root.join(c.mission_path())).expect("mission file loads");
            let (state, _) = m.initial_eci_state().expect("initial state");
            let (r, v) = c.family.state();
            assert!(
                (state.r_m - r).norm() < 1e-6 && (state.v_m_s - v).norm() < 1e-9,
                "case {}",
                c.id
            );
            assert!(close(m.initial_mass_kg, INITIAL_MASS_KG));
            let t = c.target;
            let (mode, a, e, i, o) = match m.target {
                TargetSpec::Mode31 { semi_major_axis_m, eccentricity, inclination_rad } => {
                    (31, semi_major_axis_m, eccentricity, inclination_rad, None)
                }
                TargetSpec::Mode43 { semi_major_axis_m, eccentricity, inclination_rad } => {
                    (43, semi_major_axis_m, eccentricity, inclination_rad, None)
                }
                TargetSpec::Mode41 {
                    semi_major_axis_m,
                    eccentricity,
                    inclination_rad,
                    raan_rad,
                } => (41, semi_major_axis_m, eccentricity, inclination_rad, Some(raan_rad)),
                TargetSpec::Mode51 {
                    semi_major_axis_m,
                    eccentricity,
                    inclination_rad,
                    raan_rad,
                } => (51, semi_major_axis_m, eccentricity, inclination_rad, Some(raan_rad)),
                TargetSpec::Mode46 {
                    radius_m,
                    speed_m_s,
                    inclination_rad,
                    flight_path_angle_rad,
                } => {
                    let Target::M46 { h_m, v_m_s, i_deg, gamma_deg } = t else {
                        panic!("case {}: the mission is Mode 46, the table is not", c.id)
                    };
                    assert!(close(radius_m, R0_M + h_m));
                    assert!(close(speed_m_s, v_m_s));
                    assert!(close(inclination_rad, i_deg.to_radians()));
                    assert!(close(flight_path_angle_rad, gamma_deg.to_radians()));
                    continue;
                }
                other => panic!("case {}: unexpected target {other:?}", c.id),
            };
            assert_eq!(mode, t.mode_number(), "case {}", c.id);
            assert!(close(a, t.semi_major_axis_m().unwrap()), "case {}", c.id);
            assert!(close(e, t.eccentricity().unwrap()), "case {}", c.id);
            assert!(close(i, t.inclination_deg().to_radians()), "case {}", c.id);
            assert_eq!(o.is_some(), t.raan_deg().is_some(), "case {}", c.id);
            if let (Some(o), Some(o_deg)) = (o, t.raan_deg()) {
                assert!(close(o, o_deg.to_radians()), "case {}", c.id);
            }
        }
    }
}
