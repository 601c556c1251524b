//! Ready-made figures built from [`Table`]s: the vacuum ascent grid of report Figs. 16–17
//! ([`vacuum_ascent_figure`]), the atmospheric ascent set of Figs. 7–13
//! ([`atmospheric_ascent_figures`]), Monte Carlo overlays of Figs. 30–36 and 44–47
//! ([`monte_carlo_overlay`]) and histograms of insertion errors ([`histogram`]).
//!
//! Builders only look columns up by name (defaults from [`super::names`]); a missing column is
//! an [`OutputError::MissingColumn`]. Display units: altitude in km, speed in m/s, angles in deg,
//! q in kPa, qα in Pa·rad (the report's N-rad/m², Table 3), acceleration in g (g₀ =
//! [`G0_M_S2`], the unit of the mission files' `G0(x)` limits), time in s.
//!
//! What a run figure states beyond its data comes in [`FigureOptions`]: the title (the run and
//! its outcome), event markers (stage ignition, cut-off and separation, coast start and end,
//! guidance hand-overs) drawn as vertical lines on every time axis, and the path limits with
//! whether the run enforced them ([`Enforcement`]): an enforced limit is a dashed red line, a
//! limit only the closed loop enforces (the q ≤ q_max throttle feedback, in a `plan`) a dotted
//! grey line labelled "closed loop only". Axis labels name the altitude reference
//! ([`AltitudeReference`]) and the Euler convention (pitch θ, yaw ψ, roll φ: the 2-3-1 Euler
//! angles of the body axis in the launch plumbline frame, report §3.5 eq. (8); the NED pitch
//! and yaw panels: the 3-2-1 yaw ψ and pitch θ w.r.t. the geodetic launch-site NED frame, the
//! angles of the report's Figs. 33–34, 42 and 46–47). Axes that
//! would autoscale onto numerical noise get a minimum span (`*_MIN_SPAN_*`), and the roll angle
//! is not drawn where it is undefined (|α| < [`ROLL_MASK_ALPHA_DEG`]).

use super::error::OutputError;
use super::series::{Table, names};
use super::svg::{
    Bars, Figure, LegendPosition, LimitLine, LineStyle, Marker, Panel, Series, nice_ticks,
};

/// Metres to kilometres for altitude axes.
const M_TO_KM: f64 = 1e-3;
/// Pascals to kilopascals for dynamic-pressure axes.
const PA_TO_KPA: f64 = 1e-3;
/// Colour of enforced limit lines.
const LIMIT_COLOR: &str = "#d62728";
/// Colour of limits the plotted run does not enforce.
const REFERENCE_LIMIT_COLOR: &str = "#7f7f7f";

/// Standard gravity g₀, m/s²: acceleration axes are in g = g₀ (every shipped vehicle's g₀, the
/// unit of the mission files' `axial_acceleration_max: G0(x)`, §6.2 eq. (17)).
pub const G0_M_S2: f64 = 9.80665;
/// Smallest y span of an angle axis (pitch, yaw, roll, α), deg.
pub const ANGLE_MIN_SPAN_DEG: f64 = 0.1;
/// Smallest y span of an altitude axis, km.
pub const ALTITUDE_MIN_SPAN_KM: f64 = 1.0;
/// Smallest y span of a speed axis, m/s.
pub const SPEED_MIN_SPAN_M_S: f64 = 10.0;
/// Smallest y span of a dynamic-pressure axis, kPa.
pub const Q_MIN_SPAN_KPA: f64 = 0.1;
/// Smallest y span of a qα axis, Pa·rad.
pub const Q_ALPHA_MIN_SPAN_PA_RAD: f64 = 10.0;
/// Smallest y span of a throttle axis.
pub const THROTTLE_MIN_SPAN: f64 = 0.1;
/// Smallest y span of an acceleration axis, g.
pub const ACCEL_MIN_SPAN_G: f64 = 0.1;
/// Roll samples with |α| below this, deg, are not drawn (a gap). The roll of the zero-sideslip
/// body frame is the direction of the relative wind about the body axis: undefined at α = 0
/// (the vertical rise) and dominated by the tiny cross-wind component near it (the x33-i51.6
/// flight: roll 42° at α = −0.29°, −140° at α = +0.29°, −63° at α = 0.07°).
pub const ROLL_MASK_ALPHA_DEG: f64 = 0.5;
/// Axis label of the pitch angle (the Euler convention of §3.5 eq. (8)).
pub const PITCH_LABEL: &str = "pitch θ, plumbline 2-3-1 Euler [deg]";
/// Axis label of the yaw angle.
pub const YAW_LABEL: &str = "yaw ψ, plumbline 2-3-1 Euler [deg]";
/// Axis label of the roll angle.
pub const ROLL_LABEL: &str = "roll φ, plumbline 2-3-1 Euler [deg]";
/// Axis label of the NED pitch angle (3-2-1 w.r.t. the launch-site NED frame, §12.2.1).
pub const NED_PITCH_LABEL: &str = "pitch θ, launch NED 3-2-1 Euler [deg]";
/// Axis label of the NED yaw angle (heading from north towards east).
pub const NED_YAW_LABEL: &str = "yaw ψ, launch NED 3-2-1 Euler [deg]";

/// What an altitude column measures from (named on the axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AltitudeReference {
    /// |r| − R₀ above the sphere of the equatorial radius R₀ = 6378.137 km (the reference of
    /// the mission files' target and initial-state altitudes and of the report, §4.4).
    AboveR0,
    /// Height above the WGS-84 ellipsoid (geodetic altitude).
    Geodetic,
}

impl AltitudeReference {
    /// The y-axis label, km.
    pub fn axis_label(self) -> &'static str {
        match self {
            Self::AboveR0 => "altitude |r| − R₀ [km]",
            Self::Geodetic => "geodetic altitude (WGS-84) [km]",
        }
    }

    /// The reference in words (for panel titles).
    pub fn description(self) -> &'static str {
        match self {
            Self::AboveR0 => "above R₀ = 6378.137 km",
            Self::Geodetic => "above the WGS-84 ellipsoid",
        }
    }
}

/// Which acceleration an acceleration column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccelQuantity {
    /// The sensed axial acceleration (T − A)/m along the body axis (a flight, §6.3 Fig. 11).
    Axial,
    /// The thrust acceleration T/m (an open-loop plan's nodes).
    Thrust,
}

/// Column names used by [`vacuum_ascent_figure`].
#[derive(Debug, Clone, PartialEq)]
pub struct VacuumColumns {
    /// Time, s.
    pub t_s: String,
    /// Altitude, m.
    pub alt_m: String,
    /// What `alt_m` measures from.
    pub altitude: AltitudeReference,
    /// Inertial speed, m/s.
    pub speed_m_s: String,
    /// Pitch angle, deg.
    pub pitch_deg: String,
    /// Yaw angle, deg.
    pub yaw_deg: String,
    /// NED 3-2-1 pitch and yaw, deg (`None`: no NED panels).
    pub ned_pitch_yaw_deg: Option<(String, String)>,
}

/// The canonical NED pitch and yaw columns of [`names`].
fn ned_columns() -> Option<(String, String)> {
    Some((names::NED_PITCH_DEG.into(), names::NED_YAW_DEG.into()))
}

impl Default for VacuumColumns {
    /// The canonical names of [`names`] (`alt_m`: above R₀; the NED panels on).
    fn default() -> Self {
        Self {
            t_s: names::T_S.into(),
            alt_m: names::ALT_M.into(),
            altitude: AltitudeReference::AboveR0,
            speed_m_s: names::SPEED_M_S.into(),
            pitch_deg: names::PITCH_DEG.into(),
            yaw_deg: names::YAW_DEG.into(),
            ned_pitch_yaw_deg: ned_columns(),
        }
    }
}

/// Column names used by [`atmospheric_ascent_figures`].
#[derive(Debug, Clone, PartialEq)]
pub struct AtmosphericColumns {
    /// Time, s.
    pub t_s: String,
    /// Altitude, m.
    pub alt_m: String,
    /// What `alt_m` measures from.
    pub altitude: AltitudeReference,
    /// Inertial speed, m/s.
    pub speed_m_s: String,
    /// Angle of attack, deg.
    pub alpha_deg: String,
    /// Dynamic pressure, Pa.
    pub q_pa: String,
    /// q·α, Pa·rad.
    pub q_alpha_pa_rad: String,
    /// Throttle, dimensionless.
    pub throttle: String,
    /// Acceleration, m/s² (`None`: not plotted).
    pub axial_accel_m_s2: Option<String>,
    /// What `axial_accel_m_s2` holds.
    pub accel: AccelQuantity,
    /// Pitch angle, deg.
    pub pitch_deg: String,
    /// Yaw angle, deg.
    pub yaw_deg: String,
    /// Roll angle, deg (`None`: not plotted); masked where |α| < [`ROLL_MASK_ALPHA_DEG`].
    pub roll_deg: Option<String>,
    /// NED 3-2-1 pitch and yaw, deg (`None`: no NED panels).
    pub ned_pitch_yaw_deg: Option<(String, String)>,
}

impl Default for AtmosphericColumns {
    /// The canonical names of [`names`] (`alt_m`: above R₀; the sensed axial acceleration), all
    /// optional panels on.
    fn default() -> Self {
        Self {
            t_s: names::T_S.into(),
            alt_m: names::ALT_M.into(),
            altitude: AltitudeReference::AboveR0,
            speed_m_s: names::SPEED_M_S.into(),
            alpha_deg: names::ALPHA_DEG.into(),
            q_pa: names::Q_PA.into(),
            q_alpha_pa_rad: names::Q_ALPHA_PA_RAD.into(),
            throttle: names::THROTTLE.into(),
            axial_accel_m_s2: Some(names::AXIAL_ACCEL_M_S2.into()),
            accel: AccelQuantity::Axial,
            pitch_deg: names::PITCH_DEG.into(),
            yaw_deg: names::YAW_DEG.into(),
            roll_deg: Some(names::ROLL_DEG.into()),
            ned_pitch_yaw_deg: ned_columns(),
        }
    }
}

/// Whether the run that produced a figure's data held it to a limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Enforcement {
    /// The run enforced the limit: a dashed red line.
    Enforced,
    /// Only the closed loop enforces it (the q ≤ q_max throttle feedback of §4.7, which the
    /// open-loop plan does not have): a dotted grey line labelled "(closed loop only)".
    ClosedLoopOnly,
}

/// A path limit in SI units and whether the run enforced it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// The limit, SI (Pa, Pa·rad, m/s²).
    pub value: f64,
    /// Whether the plotted run enforced it.
    pub enforcement: Enforcement,
}

impl Limit {
    /// A limit the run enforced.
    pub fn enforced(value: f64) -> Self {
        Self { value, enforcement: Enforcement::Enforced }
    }

    /// A limit only the closed loop enforces.
    pub fn closed_loop_only(value: f64) -> Self {
        Self { value, enforcement: Enforcement::ClosedLoopOnly }
    }
}

/// The path limits drawn on the atmospheric figures (`None`: no line).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LimitLines {
    /// |qα| limit, Pa·rad (report eqs. (16), (19)); drawn at ± the limit when qα changes sign.
    pub q_alpha_pa_rad: Option<Limit>,
    /// q limit, Pa (report eq. (18)).
    pub q_pa: Option<Limit>,
    /// Thrust-acceleration limit, m/s² (report eq. (17)); drawn in g.
    pub axial_accel_m_s2: Option<Limit>,
}

/// What kind of event a marker shows (its colour).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    /// Stage ignition, cut-off or burnout, separation, booster or jettison events.
    Stage,
    /// Coast start or end.
    Coast,
    /// A guidance hand-over (end of the vertical rise, endo → exo).
    HandOver,
}

impl MarkerKind {
    fn color(self) -> &'static str {
        match self {
            Self::Stage => "#555555",
            Self::Coast => "#17becf",
            Self::HandOver => "#9467bd",
        }
    }
}

/// An event drawn as a vertical marker line on every time axis.
#[derive(Debug, Clone, PartialEq)]
pub struct EventMarker {
    /// Event time, s (the tables' time column).
    pub t_s: f64,
    /// Label (e.g. `"stage 0 cut-off"`).
    pub label: String,
    /// Kind (colour).
    pub kind: MarkerKind,
}

impl EventMarker {
    /// A marker from its parts.
    pub fn new(t_s: f64, label: impl Into<String>, kind: MarkerKind) -> Self {
        Self { t_s, label: label.into(), kind }
    }
}

/// What a run's figures state beyond their data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FigureOptions {
    /// Figure title: the run and its outcome (e.g. `"x33-i51.6 — fly (closed loop): inserted
    /// at t = 345.8 s"`); empty: the builder's generic title.
    pub title: String,
    /// Events marked on every time axis.
    pub events: Vec<EventMarker>,
    /// Path limits with their enforcement (atmospheric figures).
    pub limits: LimitLines,
}

impl FigureOptions {
    /// The event markers of a time axis.
    fn markers(&self) -> Vec<Marker> {
        self.events
            .iter()
            .map(|e| Marker { x: e.t_s, label: e.label.clone(), color: e.kind.color().into() })
            .collect()
    }

    /// The title, or `generic` when none is set.
    fn title_or(&self, generic: &str) -> String {
        if self.title.is_empty() { generic.to_owned() } else { self.title.clone() }
    }
}

/// Options of [`monte_carlo_overlay`].
#[derive(Debug, Clone, PartialEq)]
pub struct OverlayOptions {
    /// Panel title (e.g. `"Geodetic altitude, 200 dispersed trajectories"`).
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Factor applied to the x column before plotting (e.g. 1 for s).
    pub x_scale: f64,
    /// Factor applied to the y column before plotting (e.g. 1e-3 for m → km).
    pub y_scale: f64,
    /// Colour of the dispersed runs.
    pub color: String,
    /// Stroke opacity of the dispersed runs, in (0, 1].
    pub opacity: f64,
    /// Index of a run to draw on top in black with a legend entry (the nominal), if any.
    pub nominal: Option<usize>,
    /// Horizontal limit line (in plotted units), if any.
    pub limit: Option<LimitLine>,
    /// Decimation budget per run, points (keeps files of hundreds of runs small).
    pub max_points_per_series: usize,
}

impl OverlayOptions {
    /// Defaults: unit scales, blue runs at opacity 0.25, no nominal, no limit, 300 points/run.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            x_scale: 1.0,
            y_scale: 1.0,
            color: "#1f77b4".to_owned(),
            opacity: 0.25,
            nominal: None,
            limit: None,
            max_points_per_series: 300,
        }
    }
}

/// Options of [`histogram`].
#[derive(Debug, Clone, PartialEq)]
pub struct HistogramOptions {
    /// Panel title; the sample count, mean and standard deviation are appended.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// Number of bins (`None`: Sturges' rule ⌈log₂ n⌉ + 1, at least 5).
    pub n_bins: Option<usize>,
    /// Factor applied to the values before binning.
    pub scale: f64,
    /// Bar colour.
    pub color: String,
}

impl HistogramOptions {
    /// Defaults: automatic bins, unit scale, blue bars.
    pub fn new(title: &str, x_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            n_bins: None,
            scale: 1.0,
            color: "#1f77b4".to_owned(),
        }
    }
}

/// Checks that `labels` is empty or matches `tables` one to one.
fn check_inputs(
    figure: &'static str,
    tables: &[&Table],
    labels: &[&str],
) -> Result<(), OutputError> {
    if tables.is_empty() {
        return Err(OutputError::InvalidFigureInput { figure, reason: "no tables".into() });
    }
    if !labels.is_empty() && labels.len() != tables.len() {
        return Err(OutputError::InvalidFigureInput {
            figure,
            reason: format!("{} labels for {} tables", labels.len(), tables.len()),
        });
    }
    Ok(())
}

/// The text of an axis: title, label and the smallest span of an auto-fitted y axis.
struct Axis<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    min_y_span: f64,
}

/// One panel of `y` against `x` with one series per table (`labels` as legend, if given).
fn case_panel(
    tables: &[&Table],
    labels: &[&str],
    (x, x_scale): (&str, f64),
    (y, y_scale): (&str, f64),
    axis: &Axis,
) -> Result<Panel, OutputError> {
    let mut panel = Panel::new(axis.title, axis.x_label, axis.y_label);
    panel.min_y_span = axis.min_y_span;
    for (k, table) in tables.iter().enumerate() {
        let xs = table.values(x)?.iter().map(|v| v * x_scale).collect();
        let ys = table.values(y)?.iter().map(|v| v * y_scale).collect();
        panel.series.push(Series::new(labels.get(k).copied(), xs, ys));
    }
    Ok(panel)
}

/// The Euler-angle panels of the body axis: pitch and yaw in the plumbline frame (2-3-1,
/// §3.5 eq. (8)), and, with `ned`, pitch and yaw w.r.t. the launch-site NED frame (3-2-1,
/// §12.2.1), as (plumbline panels, NED panels).
fn euler_panels(
    tables: &[&Table],
    labels: &[&str],
    t: &str,
    (pitch, yaw): (&str, &str),
    ned: Option<&(String, String)>,
    time: &str,
    options: &FigureOptions,
) -> Result<(Vec<Panel>, Vec<Panel>), OutputError> {
    let angle = |column: &str, title: &str, y_label: &str| {
        time_panel(
            tables,
            labels,
            t,
            (column, 1.0),
            &Axis { title, x_label: time, y_label, min_y_span: ANGLE_MIN_SPAN_DEG },
            options,
        )
    };
    let plumbline = vec![
        angle(pitch, "Pitch of the body axis (§3.5 eq. (8))", PITCH_LABEL)?,
        angle(yaw, "Yaw of the body axis (§3.5 eq. (8))", YAW_LABEL)?,
    ];
    let ned = match ned {
        Some((pitch, yaw)) => vec![
            angle(pitch, "Pitch w.r.t. the launch NED frame (3-2-1)", NED_PITCH_LABEL)?,
            angle(yaw, "Yaw w.r.t. the launch NED frame (3-2-1)", NED_YAW_LABEL)?,
        ],
        None => Vec::new(),
    };
    Ok((plumbline, ned))
}

/// A panel against time with the event markers of `options`.
fn time_panel(
    tables: &[&Table],
    labels: &[&str],
    t: &str,
    (y, y_scale): (&str, f64),
    axis: &Axis,
    options: &FigureOptions,
) -> Result<Panel, OutputError> {
    let mut panel = case_panel(tables, labels, (t, 1.0), (y, y_scale), axis)?;
    panel.markers = options.markers();
    Ok(panel)
}

/// `v` to 6 significant digits, trailing zeros dropped (`626.74` → `"626.74"`, `18.1944` →
/// `"18.1944"`, `4.0` → `"4"`): a limit as the mission file writes it.
fn limit_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor();
    let decimals = (5.0 - e).clamp(0.0, 12.0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

/// The line of `limit` at `y` (plotted units) labelled `text` (with the enforcement when the
/// run does not enforce it).
fn limit_line(y: f64, text: &str, enforcement: Enforcement) -> LimitLine {
    match enforcement {
        Enforcement::Enforced => LimitLine::enforced(y, text, LIMIT_COLOR),
        Enforcement::ClosedLoopOnly => {
            LimitLine::reference(y, format!("{text} (closed loop only)"), REFERENCE_LIMIT_COLOR)
        }
    }
}

/// Report Figs. 16–17: altitude, speed, pitch and yaw against time in a 2 × 2 grid, then the
/// NED pitch and yaw (Figs. 33–34, 47) as a third row when `columns` names them; one line per
/// table (e.g. one per mission case), legend from `labels` (empty: no legend), title and event
/// markers from `options`.
pub fn vacuum_ascent_figure(
    tables: &[&Table],
    columns: &VacuumColumns,
    labels: &[&str],
    options: &FigureOptions,
) -> Result<Figure, OutputError> {
    check_inputs("vacuum_ascent_figure", tables, labels)?;
    let t = columns.t_s.as_str();
    let time = "time [s]";
    let altitude_title = format!("Altitude {}", columns.altitude.description());
    let mut panels = vec![
        time_panel(
            tables,
            labels,
            t,
            (&columns.alt_m, M_TO_KM),
            &Axis {
                title: &altitude_title,
                x_label: time,
                y_label: columns.altitude.axis_label(),
                min_y_span: ALTITUDE_MIN_SPAN_KM,
            },
            options,
        )?,
        time_panel(
            tables,
            labels,
            t,
            (&columns.speed_m_s, 1.0),
            &Axis {
                title: "Inertial velocity",
                x_label: time,
                y_label: "velocity [m/s]",
                min_y_span: SPEED_MIN_SPAN_M_S,
            },
            options,
        )?,
    ];
    let (plumbline, ned) = euler_panels(
        tables,
        labels,
        t,
        (&columns.pitch_deg, &columns.yaw_deg),
        columns.ned_pitch_yaw_deg.as_ref(),
        time,
        options,
    )?;
    panels.extend(plumbline);
    panels.extend(ned);
    Ok(Figure::new(&options.title_or("Vacuum ascent"), panels, 2))
}

/// The smallest finite value of column `name` over all tables (+∞ if none).
fn min_finite(tables: &[&Table], name: &str) -> Result<f64, OutputError> {
    let mut lo = f64::INFINITY;
    for table in tables {
        for &v in table.values(name)?.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
        }
    }
    Ok(lo)
}

/// Report Figs. 7–13 for atmospheric flights, as `(file stem, figure)` pairs in this order:
/// `altitude_velocity` (Fig. 10), `alpha` (Fig. 8/12), `q_alpha` with ± limit (Fig. 9/12),
/// `q` with limit (Fig. 11), `throttle` (throttle and acceleration in g with its limit, Fig.
/// 11), `euler` (pitch, yaw, roll, Fig. 13; roll masked where |α| < [`ROLL_MASK_ALPHA_DEG`];
/// with the NED columns a second row of NED pitch and yaw, Figs. 42 and 46).
/// One line per table, legend from `labels`; title, event markers (on the time axes) and limit
/// lines from `options`.
pub fn atmospheric_ascent_figures(
    tables: &[&Table],
    columns: &AtmosphericColumns,
    labels: &[&str],
    options: &FigureOptions,
) -> Result<Vec<(String, Figure)>, OutputError> {
    check_inputs("atmospheric_ascent_figures", tables, labels)?;
    let t = columns.t_s.as_str();
    let time = "time [s]";
    let title = options.title_or("");
    let figure = |panels: Vec<Panel>| {
        let n = panels.len();
        Figure::new(&title, panels, n)
    };
    let mut out = Vec::new();

    let altitude_title =
        format!("Altitude {} versus inertial velocity", columns.altitude.description());
    let alt_vel = case_panel(
        tables,
        labels,
        (&columns.speed_m_s, 1.0),
        (&columns.alt_m, M_TO_KM),
        &Axis {
            title: &altitude_title,
            x_label: "inertial velocity [m/s]",
            y_label: columns.altitude.axis_label(),
            min_y_span: ALTITUDE_MIN_SPAN_KM,
        },
    )?;
    out.push(("altitude_velocity".to_owned(), figure(vec![alt_vel])));

    let alpha = time_panel(
        tables,
        labels,
        t,
        (&columns.alpha_deg, 1.0),
        &Axis {
            title: "Angle of attack",
            x_label: time,
            y_label: "α [deg]",
            min_y_span: ANGLE_MIN_SPAN_DEG,
        },
        options,
    )?;
    out.push(("alpha".to_owned(), figure(vec![alpha])));

    let mut q_alpha = time_panel(
        tables,
        labels,
        t,
        (&columns.q_alpha_pa_rad, 1.0),
        &Axis {
            title: "Product qα",
            x_label: time,
            y_label: "qα [Pa·rad]",
            min_y_span: Q_ALPHA_MIN_SPAN_PA_RAD,
        },
        options,
    )?;
    if let Some(limit) = options.limits.q_alpha_pa_rad {
        let v = limit.value;
        let text = format!("|qα| limit {} Pa·rad", limit_number(v));
        q_alpha.limits.push(limit_line(v, &text, limit.enforcement));
        if min_finite(tables, &columns.q_alpha_pa_rad)? < 0.0 {
            let text = format!("−{} Pa·rad", limit_number(v));
            q_alpha.limits.push(limit_line(-v, &text, limit.enforcement));
        }
    }
    out.push(("q_alpha".to_owned(), figure(vec![q_alpha])));

    let mut q = time_panel(
        tables,
        labels,
        t,
        (&columns.q_pa, PA_TO_KPA),
        &Axis {
            title: "Dynamic pressure",
            x_label: time,
            y_label: "q [kPa]",
            min_y_span: Q_MIN_SPAN_KPA,
        },
        options,
    )?;
    if let Some(limit) = options.limits.q_pa {
        let v = limit.value * PA_TO_KPA;
        let text = format!("q limit {} kPa", limit_number(v));
        q.limits.push(limit_line(v, &text, limit.enforcement));
    }
    out.push(("q".to_owned(), figure(vec![q])));

    let mut throttle_panels = vec![time_panel(
        tables,
        labels,
        t,
        (&columns.throttle, 1.0),
        &Axis {
            title: "Throttle",
            x_label: time,
            y_label: "throttle [-]",
            min_y_span: THROTTLE_MIN_SPAN,
        },
        options,
    )?];
    if let Some(accel) = &columns.axial_accel_m_s2 {
        let (title, y_label) = match columns.accel {
            AccelQuantity::Axial => {
                ("Axial acceleration (T − A)/m along the body axis", "(T − A)/m [g]")
            }
            AccelQuantity::Thrust => ("Thrust acceleration T/m", "T/m [g]"),
        };
        let mut panel = time_panel(
            tables,
            labels,
            t,
            (accel, 1.0 / G0_M_S2),
            &Axis { title, x_label: time, y_label, min_y_span: ACCEL_MIN_SPAN_G },
            options,
        )?;
        if let Some(limit) = options.limits.axial_accel_m_s2 {
            let v = limit.value / G0_M_S2;
            let text = format!("T/m limit {} g (eq. 17)", limit_number(v));
            panel.limits.push(limit_line(v, &text, limit.enforcement));
        }
        throttle_panels.push(panel);
    }
    out.push(("throttle".to_owned(), figure(throttle_panels)));

    let (mut euler, ned) = euler_panels(
        tables,
        labels,
        t,
        (&columns.pitch_deg, &columns.yaw_deg),
        columns.ned_pitch_yaw_deg.as_ref(),
        time,
        options,
    )?;
    if let Some(roll) = &columns.roll_deg {
        let roll_title = format!("Roll (not drawn where |α| < {ROLL_MASK_ALPHA_DEG}°: undefined)");
        let mut panel = time_panel(
            tables,
            labels,
            t,
            (roll, 1.0),
            &Axis {
                title: &roll_title,
                x_label: time,
                y_label: ROLL_LABEL,
                min_y_span: ANGLE_MIN_SPAN_DEG,
            },
            options,
        )?;
        for (series, table) in panel.series.iter_mut().zip(tables) {
            let (x, y) = masked_roll(&series.x, &series.y, table.values(&columns.alpha_deg)?);
            (series.x, series.y) = (x, y);
        }
        euler.push(panel);
    }
    let euler_title = options.title_or("Euler angles");
    // One row of plumbline angles; the NED angles below them.
    let n = euler.len();
    euler.extend(ned);
    out.push(("euler".to_owned(), Figure::new(&euler_title, euler, n)));
    Ok(out)
}

/// The roll line `(t, roll)` with gaps where it is undefined: a sample with |α| <
/// [`ROLL_MASK_ALPHA_DEG`] (or α not finite) becomes NaN, and a NaN point is put between two
/// samples whose α has opposite signs (α went through zero between them, where the roll
/// jumps by about 180°).
fn masked_roll(t: &[f64], roll_deg: &[f64], alpha_deg: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = t.len().min(roll_deg.len());
    let alpha = |k: usize| alpha_deg.get(k).copied().unwrap_or(f64::NAN);
    let mut x = Vec::with_capacity(n + 8);
    let mut y = Vec::with_capacity(n + 8);
    for k in 0..n {
        if k > 0 && alpha(k - 1) * alpha(k) < 0.0 {
            x.push(0.5 * (t[k - 1] + t[k]));
            y.push(f64::NAN);
        }
        let a = alpha(k);
        x.push(t[k]);
        y.push(if a.is_nan() || a.abs() < ROLL_MASK_ALPHA_DEG { f64::NAN } else { roll_deg[k] });
    }
    (x, y)
}

/// Report Figs. 30–36 and 44–47: column `y_column` against `x_column` of every table overlaid
/// as thin transparent lines, the optional nominal run on top in black.
pub fn monte_carlo_overlay(
    tables: &[&Table],
    x_column: &str,
    y_column: &str,
    options: &OverlayOptions,
) -> Result<Figure, OutputError> {
    check_inputs("monte_carlo_overlay", tables, &[])?;
    if let Some(k) = options.nominal
        && k >= tables.len()
    {
        return Err(OutputError::InvalidFigureInput {
            figure: "monte_carlo_overlay",
            reason: format!("nominal run {k} out of {} tables", tables.len()),
        });
    }
    let mut panel = Panel::new(&options.title, &options.x_label, &options.y_label);
    panel.max_points_per_series = options.max_points_per_series;
    let series = |table: &Table| -> Result<(Vec<f64>, Vec<f64>), OutputError> {
        Ok((
            table.values(x_column)?.iter().map(|v| v * options.x_scale).collect(),
            table.values(y_column)?.iter().map(|v| v * options.y_scale).collect(),
        ))
    };
    for (k, table) in tables.iter().enumerate() {
        if Some(k) == options.nominal {
            continue;
        }
        let (x, y) = series(table)?;
        let label = (panel.series.is_empty()).then(|| format!("dispersed ({} runs)", tables.len()));
        panel.series.push(
            Series::new(label.as_deref(), x, y)
                .with_style(LineStyle::thin(options.color.clone(), options.opacity)),
        );
    }
    if let Some(k) = options.nominal {
        let (x, y) = series(tables[k])?;
        panel.series.push(Series::new(Some("nominal"), x, y).with_style(LineStyle {
            color: "black".into(),
            width_px: 1.4,
            opacity: 1.0,
            dashed: false,
        }));
    }
    panel.limits.extend(options.limit.clone());
    Ok(Figure::new("", vec![panel], 1))
}

/// Histogram bins of the finite `values`: `(edges, counts)` with one more edge than counts,
/// edges on "nice" numbers covering the data (see [`nice_ticks`]). `n_bins` defaults to
/// Sturges' rule ⌈log₂ n⌉ + 1 (at least 5). No finite values: both vectors empty.
pub fn histogram_bins(values: &[f64], n_bins: Option<usize>) -> (Vec<f64>, Vec<f64>) {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let target = n_bins
        .unwrap_or_else(|| ((finite.len() as f64).log2().ceil() as usize + 1).max(5))
        .clamp(1, 1000);
    let ticks = nice_ticks(lo, hi, target);
    let edges = ticks.values;
    let n = edges.len().saturating_sub(1).max(1);
    let mut counts = vec![0.0; n];
    let width = (ticks.end - ticks.start) / n as f64;
    for v in finite {
        let k = if width > 0.0 && width.is_finite() {
            (((v - ticks.start) / width).floor().max(0.0) as usize).min(n - 1)
        } else {
            0
        };
        counts[k] += 1.0;
    }
    (edges, counts)
}

/// A histogram figure of `values` (e.g. the insertion errors Δa of all Monte Carlo runs); the
/// title gets the sample count, mean and standard deviation (non-finite values are ignored).
pub fn histogram(values: &[f64], options: &HistogramOptions) -> Figure {
    let scaled: Vec<f64> =
        values.iter().map(|v| v * options.scale).filter(|v| v.is_finite()).collect();
    let (edges, counts) = histogram_bins(&scaled, options.n_bins);
    let n = scaled.len();
    let title = if n == 0 {
        options.title.clone()
    } else {
        let mean = scaled.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            scaled.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        format!(
            "{} (n = {n}, mean = {}, σ = {})",
            options.title,
            significant(mean),
            significant(var.sqrt())
        )
    };
    let mut panel = Panel::new(&title, &options.x_label, "count");
    panel.legend = LegendPosition::Hidden;
    if !counts.is_empty() {
        panel.bars = Some(Bars { edges, counts, label: None, color: options.color.clone() });
    }
    Figure::new("", vec![panel], 1)
}

/// `x` with 4 significant digits, in exponent form when very large or small.
fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor();
    if !(-3.0..6.0).contains(&e) {
        format!("{x:.3e}")
    } else {
        let decimals = (3.0 - e).max(0.0) as usize;
        format!("{x:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::super::series::Column;
    use super::super::svg::{check_well_formed, decimate};
    use super::*;

    fn opts() -> FigureOptions {
        FigureOptions::default()
    }

    /// A synthetic ascent table: a smooth, physically shaped profile (not a real flight).
    fn synthetic(n: usize, scale: f64) -> Table {
        let t: Vec<f64> = (0..n).map(|k| 400.0 * k as f64 / (n - 1) as f64).collect();
        let col = |name: &str, unit: &str, f: &dyn Fn(f64) -> f64| {
            Column::new(name, unit, t.iter().map(|&x| f(x)).collect())
        };
        Table::new(vec![
            Column::new(names::T_S, "s", t.clone()),
            col(names::ALT_M, "m", &|x| scale * 120_000.0 * (1.0 - (-x / 150.0).exp())),
            col(names::SPEED_M_S, "m/s", &|x| scale * 7800.0 * (x / 400.0).powf(1.3)),
            col(names::PITCH_DEG, "deg", &|x| 90.0 - 80.0 * (x / 400.0).sqrt()),
            col(names::YAW_DEG, "deg", &|x| 0.3 * scale * (x / 60.0).sin()),
            col(names::NED_PITCH_DEG, "deg", &|x| 80.0 * (1.0 - (x / 400.0).sqrt()) + 0.2),
            col(names::NED_YAW_DEG, "deg", &|x| 45.0 + 0.3 * scale * (x / 60.0).sin()),
            col(names::ROLL_DEG, "deg", &|x| if x < 100.0 { 2.0 * x / 100.0 } else { 2.0 }),
            col(names::ALPHA_DEG, "deg", &|x| 3.0 * scale * (-(x - 60.0).powi(2) / 400.0).exp()),
            col(names::Q_PA, "Pa", &|x| 35_000.0 * scale * (-(x - 70.0).powi(2) / 900.0).exp()),
            col(names::Q_ALPHA_PA_RAD, "Pa·rad", &|x| {
                1400.0 * scale * (-(x - 65.0).powi(2) / 500.0).exp() * (x / 20.0).cos()
            }),
            col(names::THROTTLE, "-", &|x| if (50.0..90.0).contains(&x) { 0.7 } else { 1.0 }),
            col(names::AXIAL_ACCEL_M_S2, "m/s²", &|x| 12.0 + 20.0 * x / 400.0),
        ])
        .unwrap()
    }

    #[test]
    fn vacuum_figure_has_six_panels_and_legend() {
        let a = synthetic(300, 1.0);
        let b = synthetic(300, 0.9);
        let fig = vacuum_ascent_figure(
            &[&a, &b],
            &VacuumColumns::default(),
            &["case 9", "case 10"],
            &opts(),
        )
        .unwrap();
        assert_eq!(fig.panels.len(), 6);
        let svg = fig.to_svg_string();
        check_well_formed(&svg).unwrap();
        assert_eq!(svg.matches("<polyline").count(), 12);
        assert!(svg.contains(">case 10</text>"));
        assert!(svg.contains("altitude |r| − R₀ [km]"), "the altitude reference is on the axis");
        assert!(svg.contains(PITCH_LABEL) && svg.contains(YAW_LABEL), "the Euler convention too");
        assert!(svg.contains(NED_PITCH_LABEL) && svg.contains(NED_YAW_LABEL), "and the NED one");
        // The NED panels plot the NED columns (the yaw about 45°).
        assert_eq!(fig.panels[5].series[0].y, a.values(names::NED_YAW_DEG).unwrap());
        // Without NED columns: the 2 × 2 grid of Figs. 16–17, and a missing NED column is an
        // error when they are asked for.
        let plain = VacuumColumns { ned_pitch_yaw_deg: None, ..VacuumColumns::default() };
        assert_eq!(vacuum_ascent_figure(&[&a], &plain, &[], &opts()).unwrap().panels.len(), 4);
        let mut cols = a.clone().into_columns();
        cols.retain(|c| c.name != names::NED_YAW_DEG);
        let without = Table::new(cols).unwrap();
        match vacuum_ascent_figure(&[&without], &VacuumColumns::default(), &[], &opts()) {
            Err(OutputError::MissingColumn { name, .. }) => assert_eq!(name, names::NED_YAW_DEG),
            other => panic!("expected a missing NED column, got {other:?}"),
        }
    }

    #[test]
    fn builders_report_missing_columns_and_bad_inputs() {
        let t = Table::new(vec![Column::new("t_s", "s", vec![0.0])]).unwrap();
        assert!(matches!(
            vacuum_ascent_figure(&[&t], &VacuumColumns::default(), &[], &opts()),
            Err(OutputError::MissingColumn { .. })
        ));
        assert!(matches!(
            vacuum_ascent_figure(&[], &VacuumColumns::default(), &[], &opts()),
            Err(OutputError::InvalidFigureInput { .. })
        ));
        assert!(matches!(
            vacuum_ascent_figure(&[&t], &VacuumColumns::default(), &["a", "b"], &opts()),
            Err(OutputError::InvalidFigureInput { .. })
        ));
        let mut o = OverlayOptions::new("x", "t", "y");
        o.nominal = Some(3);
        assert!(matches!(
            monte_carlo_overlay(&[&t], "t_s", "t_s", &o),
            Err(OutputError::InvalidFigureInput { .. })
        ));
    }

    #[test]
    fn atmospheric_figures_draw_limits() {
        let a = synthetic(400, 1.0);
        let options = FigureOptions {
            limits: LimitLines {
                q_alpha_pa_rad: Some(Limit::enforced(1500.0)),
                q_pa: Some(Limit::enforced(40_000.0)),
                axial_accel_m_s2: None,
            },
            ..opts()
        };
        let cols = AtmosphericColumns::default();
        let figs = atmospheric_ascent_figures(&[&a], &cols, &["nominal"], &options).unwrap();
        let stems: Vec<&str> = figs.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(stems, ["altitude_velocity", "alpha", "q_alpha", "q", "throttle", "euler"]);
        for (stem, fig) in &figs {
            let svg = fig.to_svg_string();
            check_well_formed(&svg).unwrap_or_else(|e| panic!("{stem}: {e}"));
        }
        let q_alpha = figs[2].1.to_svg_string();
        // Signed qα data → both +limit and −limit lines.
        assert_eq!(q_alpha.matches("stroke-dasharray=\"8 4\"").count(), 2);
        assert!(figs[3].1.to_svg_string().contains("q limit 40 kPa"));
    }

    /// The span of panel `panel`'s y axis as drawn in a 480 × 320 px cell.
    fn y_span(panel: &Panel) -> f64 {
        let (a, b) = panel.layout(480.0, 320.0).y_range;
        (b - a).abs()
    }

    /// A yaw of 5e-6° amplitude (numerical noise of a planar ascent) and a constant altitude get
    /// at least the stated minimum spans instead of being stretched to the full panel height.
    #[test]
    fn noise_gets_a_minimum_axis_span() {
        let n = 200;
        let t: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let noise: Vec<f64> = t.iter().map(|x| 5e-6 * (x / 7.0).sin()).collect();
        let table = Table::new(vec![
            Column::new(names::T_S, "s", t.clone()),
            Column::new(names::ALT_M, "m", vec![300_000.0; n]),
            Column::new(names::SPEED_M_S, "m/s", t.iter().map(|x| 7000.0 + 1e-9 * x).collect()),
            Column::new(names::PITCH_DEG, "deg", noise.iter().map(|v| v - 80.0).collect()),
            Column::new(names::YAW_DEG, "deg", noise.clone()),
        ])
        .unwrap();
        let plain = VacuumColumns { ned_pitch_yaw_deg: None, ..VacuumColumns::default() };
        let fig = vacuum_ascent_figure(&[&table], &plain, &[], &opts()).unwrap();
        let minima =
            [ALTITUDE_MIN_SPAN_KM, SPEED_MIN_SPAN_M_S, ANGLE_MIN_SPAN_DEG, ANGLE_MIN_SPAN_DEG];
        for (panel, min) in fig.panels.iter().zip(minima) {
            let span = y_span(panel);
            assert!(span >= min, "{}: y span {span} < {min}", panel.title);
            // Still a tight axis, not an arbitrary one: at most a few times the minimum.
            assert!(span <= 3.0 * min, "{}: y span {span}", panel.title);
        }
        let (lo, hi) = fig.panels[3].layout(480.0, 320.0).y_range;
        assert!(lo < -5e-6 && hi > 5e-6, "the noise lies inside the yaw axis [{lo}, {hi}]");
        // A real signal keeps its own, larger span.
        let a = synthetic(300, 1.0);
        let fig = vacuum_ascent_figure(&[&a], &VacuumColumns::default(), &[], &opts()).unwrap();
        assert!(y_span(&fig.panels[2]) >= 80.0);
    }

    /// Roll samples where |α| < ROLL_MASK_ALPHA_DEG (the vertical rise at α = 0 and a zero
    /// crossing of α) are gaps in the roll line, not drawn values.
    #[test]
    fn roll_is_masked_where_alpha_is_small() {
        let n = 401;
        let t: Vec<f64> = (0..n).map(|k| k as f64).collect();
        // α = 0 during a 10 s vertical rise, then 3° cos(πt/400): through zero at t = 200 s.
        let alpha: Vec<f64> = t
            .iter()
            .map(|&x| if x < 10.0 { 0.0 } else { 3.0 * (std::f64::consts::PI * x / 400.0).cos() })
            .collect();
        let roll: Vec<f64> = alpha.iter().map(|a| 2.0 / a).collect(); // blows up near α = 0
        let mut table = synthetic(n, 1.0);
        let mut columns: Vec<Column> = table
            .into_columns()
            .into_iter()
            .filter(|c| c.name != names::ALPHA_DEG && c.name != names::ROLL_DEG)
            .collect();
        columns.push(Column::new(names::ALPHA_DEG, "deg", alpha.clone()));
        columns.push(Column::new(names::ROLL_DEG, "deg", roll.clone()));
        table = Table::new(columns).unwrap();
        let figs = atmospheric_ascent_figures(
            &[&table],
            &AtmosphericColumns::default(),
            &["case"],
            &opts(),
        )
        .unwrap();
        let (_, euler) = figs.iter().find(|(stem, _)| stem == "euler").unwrap();
        let drawn = &euler.panels[2].series[0];
        for k in 0..n {
            let at_t: Vec<f64> = drawn
                .x
                .iter()
                .zip(&drawn.y)
                .filter(|(x, _)| **x == t[k])
                .map(|(_, y)| *y)
                .collect();
            assert_eq!(at_t.len(), 1, "one point at t = {} s", t[k]);
            if alpha[k].abs() < ROLL_MASK_ALPHA_DEG {
                assert!(at_t[0].is_nan(), "t = {} s, α = {}°: roll drawn", t[k], alpha[k]);
            } else {
                assert_eq!(at_t[0], roll[k], "t = {} s: roll kept", t[k]);
            }
        }
        assert!(drawn.y.iter().filter(|v| v.is_nan()).count() > 10 + 30);
        // Two pieces in the SVG (before and after the zero crossing), nothing in the rise.
        let svg = euler.to_svg_string();
        let roll_group = &svg[svg.find("<g id=\"panel2\">").unwrap()..];
        let roll_group = &roll_group[..roll_group.find("<g id=\"panel3\">").unwrap()];
        assert_eq!(roll_group.matches("<polyline").count(), 2);
        // The axis is fitted to the drawn samples: |roll| ≤ 2/0.5 = 4°.
        let (lo, hi) = euler.panels[2].layout(480.0, 320.0).y_range;
        assert!(lo >= -10.0 && hi <= 10.0, "roll axis [{lo}, {hi}]");
    }

    /// A change of sign of α between two samples (α went through zero between them) breaks
    /// the roll line even when both samples are above the mask threshold.
    #[test]
    fn roll_line_breaks_where_alpha_changes_sign() {
        let (x, y) =
            masked_roll(&[0.0, 1.0, 2.0, 3.0], &[1.0, 2.0, 3.0, 4.0], &[2.0, 1.0, -1.0, -2.0]);
        assert_eq!(x, [0.0, 1.0, 1.5, 2.0, 3.0]);
        assert_eq!(y[..2], [1.0, 2.0]);
        assert!(y[2].is_nan());
        assert_eq!(y[3..], [3.0, 4.0]);
        assert_eq!(decimate(&x, &y, 100).len(), 2, "two pieces");
    }

    /// A limit only the closed loop enforces (the q limit in a plan) is a dotted line labelled
    /// "closed loop only"; an enforced one a dashed line without that note.
    #[test]
    fn plan_q_limit_is_marked_closed_loop_only() {
        let a = synthetic(400, 1.0);
        let cols = AtmosphericColumns::default();
        let q_panel = |enforcement| {
            let options = FigureOptions {
                limits: LimitLines {
                    q_pa: Some(Limit { value: 18_194.4, enforcement }),
                    ..LimitLines::default()
                },
                ..opts()
            };
            let figs = atmospheric_ascent_figures(&[&a], &cols, &[], &options).unwrap();
            figs.into_iter().find(|(stem, _)| stem == "q").unwrap().1
        };
        let plan = q_panel(Enforcement::ClosedLoopOnly);
        let line = &plan.panels[0].limits[0];
        assert!(line.dotted && line.label.contains("closed loop only"), "{line:?}");
        assert!((line.y - 18.1944).abs() < 1e-9, "in kPa: {}", line.y);
        let svg = plan.to_svg_string();
        assert!(
            svg.contains("stroke-dasharray=\"2 3\"") && !svg.contains("stroke-dasharray=\"8 4\"")
        );
        assert!(svg.contains("q limit 18.1944 kPa (closed loop only)"));
        let fly = q_panel(Enforcement::Enforced);
        let line = &fly.panels[0].limits[0];
        assert!(!line.dotted && !line.label.contains("closed loop"), "{line:?}");
        assert!(fly.to_svg_string().contains("stroke-dasharray=\"8 4\""));
    }

    /// The acceleration panel is in g, its limit line at the mission's limit in g (4 g).
    #[test]
    fn axial_acceleration_is_in_g_with_the_mission_limit() {
        let a = synthetic(400, 1.0);
        let options = FigureOptions {
            limits: LimitLines {
                axial_accel_m_s2: Some(Limit::enforced(4.0 * G0_M_S2)),
                ..LimitLines::default()
            },
            ..opts()
        };
        let figs = atmospheric_ascent_figures(&[&a], &AtmosphericColumns::default(), &[], &options)
            .unwrap();
        let (_, throttle) = figs.iter().find(|(stem, _)| stem == "throttle").unwrap();
        let accel = &throttle.panels[1];
        assert!(accel.y_label.ends_with("[g]"), "{}", accel.y_label);
        assert_eq!(accel.limits.len(), 1);
        assert!((accel.limits[0].y - 4.0).abs() < 1e-12, "limit at {} g", accel.limits[0].y);
        assert!(accel.limits[0].label.contains("4 g"), "{}", accel.limits[0].label);
        let peak = accel.series[0].y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!((peak - 32.0 / G0_M_S2).abs() < 1e-9, "data in g: peak {peak}");
        // The plan's column is the thrust acceleration, and says so.
        let cols =
            AtmosphericColumns { accel: AccelQuantity::Thrust, ..AtmosphericColumns::default() };
        let figs = atmospheric_ascent_figures(&[&a], &cols, &[], &options).unwrap();
        let (_, throttle) = figs.iter().find(|(stem, _)| stem == "throttle").unwrap();
        assert_eq!(throttle.panels[1].y_label, "T/m [g]");
    }

    /// The options' title is every figure's title; event markers are on every time axis and
    /// not on the altitude-velocity one.
    #[test]
    fn title_and_event_markers_reach_every_time_axis() {
        let a = synthetic(400, 1.0);
        let options = FigureOptions {
            title: "case — fly (closed loop): NOT inserted: propellant depleted at t = 312.0 s"
                .into(),
            events: vec![
                EventMarker::new(120.0, "stage 0 cut-off", MarkerKind::Stage),
                EventMarker::new(140.0, "coast end", MarkerKind::Coast),
            ],
            ..opts()
        };
        let figs = atmospheric_ascent_figures(&[&a], &AtmosphericColumns::default(), &[], &options)
            .unwrap();
        for (stem, fig) in &figs {
            assert_eq!(fig.title, options.title, "{stem}");
            for panel in &fig.panels {
                let expected = if stem == "altitude_velocity" { 0 } else { 2 };
                assert_eq!(panel.markers.len(), expected, "{stem}: {}", panel.title);
            }
        }
        let svg = figs[1].1.to_svg_string();
        assert!(svg.contains(">stage 0 cut-off</text>") && svg.contains(">coast end</text>"));
        assert!(svg.contains("NOT inserted: propellant depleted at t = 312.0 s"));
        let vac = vacuum_ascent_figure(&[&a], &VacuumColumns::default(), &[], &options).unwrap();
        assert!(vac.panels.iter().all(|p| p.markers.len() == 2));
    }

    #[test]
    fn histogram_bins_count_every_finite_value() {
        let values: Vec<f64> = (0..500).map(|k| ((k * 37) % 101) as f64 * 0.013 - 0.4).collect();
        let (edges, counts) = histogram_bins(&values, None);
        assert_eq!(edges.len(), counts.len() + 1);
        assert_eq!(counts.iter().sum::<f64>(), 500.0);
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(edges[0] <= lo && *edges.last().unwrap() >= hi);
        // Degenerate inputs.
        assert_eq!(histogram_bins(&[], None), (vec![], vec![]));
        assert_eq!(histogram_bins(&[f64::NAN], None), (vec![], vec![]));
        let (e, c) = histogram_bins(&[2.5; 7], Some(4));
        assert_eq!(c.iter().sum::<f64>(), 7.0);
        assert!(e[0] <= 2.5 && *e.last().unwrap() >= 2.5);
        for fig in [
            histogram(&[], &HistogramOptions::new("empty", "Δa [m]")),
            histogram(&[1.0; 3], &HistogramOptions::new("const", "Δa [m]")),
            histogram(&values, &HistogramOptions::new("Δa", "Δa [m]")),
        ] {
            check_well_formed(&fig.to_svg_string()).unwrap();
        }
    }

    #[test]
    fn overlay_draws_every_run() {
        let runs: Vec<Table> = (0..20).map(|k| synthetic(1000, 0.9 + 0.01 * k as f64)).collect();
        let refs: Vec<&Table> = runs.iter().collect();
        let mut o = OverlayOptions::new("Altitude, 20 runs", "time [s]", "altitude [km]");
        o.y_scale = 1e-3;
        o.nominal = Some(0);
        let svg = monte_carlo_overlay(&refs, names::T_S, names::ALT_M, &o).unwrap().to_svg_string();
        check_well_formed(&svg).unwrap();
        assert_eq!(svg.matches("<polyline").count(), 20);
        assert!(svg.contains(">nominal</text>") && svg.contains(">dispersed (20 runs)</text>"));
        assert!(svg.len() < 200_000, "decimated overlay stays small: {} bytes", svg.len());
    }

    #[test]
    fn render_example_figures_to_temp_dir() {
        use super::super::svg::write_svg;
        let dir = std::env::temp_dir().join("ascent-output-examples");
        std::fs::create_dir_all(&dir).unwrap();
        let a = synthetic(2000, 1.0);
        let b = synthetic(2000, 0.93);
        let c = synthetic(2000, 1.05);
        let tables = [&a, &b, &c];
        let labels = ["case 9", "case 10", "case 11"];
        let mut written = Vec::new();
        let options = FigureOptions {
            title: "synthetic — fly (closed loop): inserted at t = 400.0 s".into(),
            events: vec![
                EventMarker::new(5.0, "guidance on", MarkerKind::HandOver),
                EventMarker::new(150.0, "stage 0 cut-off", MarkerKind::Stage),
                EventMarker::new(150.0, "coast start", MarkerKind::Coast),
                EventMarker::new(180.0, "coast end / stage 1 ignition", MarkerKind::Coast),
            ],
            limits: LimitLines {
                q_alpha_pa_rad: Some(Limit::enforced(1500.0)),
                q_pa: Some(Limit::closed_loop_only(33_000.0)),
                axial_accel_m_s2: Some(Limit::enforced(4.0 * G0_M_S2)),
            },
        };
        let vac =
            vacuum_ascent_figure(&tables, &VacuumColumns::default(), &labels, &options).unwrap();
        written.push(("vacuum".to_owned(), vac));
        let cols = AtmosphericColumns::default();
        written.extend(atmospheric_ascent_figures(&tables, &cols, &labels, &options).unwrap());
        let runs: Vec<Table> = (0..200).map(|k| synthetic(800, 0.9 + 0.001 * k as f64)).collect();
        let refs: Vec<&Table> = runs.iter().collect();
        let mut o = OverlayOptions::new(
            "Geodetic altitude, 200 dispersed trajectories",
            "time [s]",
            "altitude [km]",
        );
        o.y_scale = 1e-3;
        o.nominal = Some(100);
        written.push((
            "mc_altitude".to_owned(),
            monte_carlo_overlay(&refs, names::T_S, names::ALT_M, &o).unwrap(),
        ));
        let da: Vec<f64> = (0..500)
            .map(|k| 300.0 * (((k * 7919) % 1000) as f64 / 1000.0 - 0.5) + 0.1 * k as f64)
            .collect();
        written.push((
            "hist_da".to_owned(),
            histogram(&da, &HistogramOptions::new("Semi-major axis error Δa", "Δa [m]")),
        ));
        for (stem, fig) in &written {
            let path = dir.join(format!("{stem}.svg"));
            write_svg(&path, fig).unwrap();
            let text = std::fs::read_to_string(&path).unwrap();
            check_well_formed(&text).unwrap_or_else(|e| panic!("{stem}: {e}"));
        }
    }
}
