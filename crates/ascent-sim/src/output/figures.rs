//! Ready-made figures built from [`Table`]s: the vacuum ascent grid of report Figs. 16–17
//! ([`vacuum_ascent_figure`]), the atmospheric ascent set of Figs. 7–13
//! ([`atmospheric_ascent_figures`]), Monte Carlo overlays of Figs. 30–36 and 44–47
//! ([`monte_carlo_overlay`]) and histograms of insertion errors ([`histogram`]).
//!
//! Builders only look columns up by name (defaults from [`super::names`]); a missing column is
//! an [`OutputError::MissingColumn`]. Display units: altitude in km, speed in m/s, angles in deg,
//! q in kPa, qα in Pa·rad (the report's N-rad/m², Table 3), time in s.

use super::error::OutputError;
use super::series::{Table, names};
use super::svg::{Bars, Figure, LegendPosition, LimitLine, LineStyle, Panel, Series, nice_ticks};

/// Metres to kilometres for altitude axes.
const M_TO_KM: f64 = 1e-3;
/// Pascals to kilopascals for dynamic-pressure axes.
const PA_TO_KPA: f64 = 1e-3;
/// Colour of limit lines.
const LIMIT_COLOR: &str = "#d62728";

/// Column names used by [`vacuum_ascent_figure`].
#[derive(Debug, Clone, PartialEq)]
pub struct VacuumColumns {
    /// Time, s.
    pub t_s: String,
    /// Altitude, m.
    pub alt_m: String,
    /// Inertial speed, m/s.
    pub speed_m_s: String,
    /// Pitch angle, deg.
    pub pitch_deg: String,
    /// Yaw angle, deg.
    pub yaw_deg: String,
}

impl Default for VacuumColumns {
    /// The canonical names of [`names`].
    fn default() -> Self {
        Self {
            t_s: names::T_S.into(),
            alt_m: names::ALT_M.into(),
            speed_m_s: names::SPEED_M_S.into(),
            pitch_deg: names::PITCH_DEG.into(),
            yaw_deg: names::YAW_DEG.into(),
        }
    }
}

/// Column names and path-constraint limits used by [`atmospheric_ascent_figures`].
#[derive(Debug, Clone, PartialEq)]
pub struct AtmosphericColumns {
    /// Time, s.
    pub t_s: String,
    /// Geodetic altitude, m.
    pub alt_m: String,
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
    /// Axial acceleration, m/s² (`None`: not plotted).
    pub axial_accel_m_s2: Option<String>,
    /// Pitch angle, deg.
    pub pitch_deg: String,
    /// Yaw angle, deg.
    pub yaw_deg: String,
    /// Roll angle, deg (`None`: not plotted).
    pub roll_deg: Option<String>,
    /// |qα| limit to draw, Pa·rad (report eq. (17)); `None`: no line.
    pub q_alpha_limit_pa_rad: Option<f64>,
    /// q limit to draw, Pa (report eq. (18)); `None`: no line.
    pub q_limit_pa: Option<f64>,
}

impl Default for AtmosphericColumns {
    /// The canonical names of [`names`], all optional panels on, no limit lines.
    fn default() -> Self {
        Self {
            t_s: names::T_S.into(),
            alt_m: names::ALT_M.into(),
            speed_m_s: names::SPEED_M_S.into(),
            alpha_deg: names::ALPHA_DEG.into(),
            q_pa: names::Q_PA.into(),
            q_alpha_pa_rad: names::Q_ALPHA_PA_RAD.into(),
            throttle: names::THROTTLE.into(),
            axial_accel_m_s2: Some(names::AXIAL_ACCEL_M_S2.into()),
            pitch_deg: names::PITCH_DEG.into(),
            yaw_deg: names::YAW_DEG.into(),
            roll_deg: Some(names::ROLL_DEG.into()),
            q_alpha_limit_pa_rad: None,
            q_limit_pa: None,
        }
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

/// One panel of `y` against `x` with one series per table (`labels` as legend, if given).
fn case_panel(
    tables: &[&Table],
    labels: &[&str],
    (x, x_scale): (&str, f64),
    (y, y_scale): (&str, f64),
    title: &str,
    x_label: &str,
    y_label: &str,
) -> Result<Panel, OutputError> {
    let mut panel = Panel::new(title, x_label, y_label);
    for (k, table) in tables.iter().enumerate() {
        let xs = table.values(x)?.iter().map(|v| v * x_scale).collect();
        let ys = table.values(y)?.iter().map(|v| v * y_scale).collect();
        panel.series.push(Series::new(labels.get(k).copied(), xs, ys));
    }
    Ok(panel)
}

/// Report Figs. 16–17: altitude, speed, pitch and yaw against time in a 2 × 2 grid, one line
/// per table (e.g. one per mission case), legend from `labels` (empty: no legend).
pub fn vacuum_ascent_figure(
    tables: &[&Table],
    columns: &VacuumColumns,
    labels: &[&str],
) -> Result<Figure, OutputError> {
    check_inputs("vacuum_ascent_figure", tables, labels)?;
    let t = (columns.t_s.as_str(), 1.0);
    let time = "time [s]";
    let altitude = case_panel(
        tables,
        labels,
        t,
        (&columns.alt_m, M_TO_KM),
        "Altitude",
        time,
        "altitude [km]",
    )?;
    let speed = case_panel(
        tables,
        labels,
        t,
        (&columns.speed_m_s, 1.0),
        "Inertial velocity",
        time,
        "velocity [m/s]",
    )?;
    let pitch = case_panel(
        tables,
        labels,
        t,
        (&columns.pitch_deg, 1.0),
        "Pitch angle",
        time,
        "pitch [deg]",
    )?;
    let yaw =
        case_panel(tables, labels, t, (&columns.yaw_deg, 1.0), "Yaw angle", time, "yaw [deg]")?;
    Ok(Figure::new("Vacuum ascent", vec![altitude, speed, pitch, yaw], 2))
}

/// The largest |v| over the finite values of column `name` in all tables (0 if none).
fn max_abs(tables: &[&Table], name: &str) -> Result<(f64, f64), OutputError> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for table in tables {
        for &v in table.values(name)?.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    Ok((lo, hi))
}

/// Report Figs. 7–13 for atmospheric flights, as `(file stem, figure)` pairs in this order:
/// `altitude_velocity` (Fig. 10), `alpha` (Fig. 8/12), `q_alpha` with ± limit (Fig. 9/12),
/// `q` with limit (Fig. 11), `throttle` (throttle and axial acceleration, Fig. 11), `euler`
/// (pitch, yaw, roll, Fig. 13). One line per table, legend from `labels`.
pub fn atmospheric_ascent_figures(
    tables: &[&Table],
    columns: &AtmosphericColumns,
    labels: &[&str],
) -> Result<Vec<(String, Figure)>, OutputError> {
    check_inputs("atmospheric_ascent_figures", tables, labels)?;
    let t = (columns.t_s.as_str(), 1.0);
    let time = "time [s]";
    let mut out = Vec::new();

    let alt_vel = case_panel(
        tables,
        labels,
        (&columns.speed_m_s, 1.0),
        (&columns.alt_m, M_TO_KM),
        "Altitude versus inertial velocity",
        "inertial velocity [m/s]",
        "altitude [km]",
    )?;
    out.push(("altitude_velocity".to_owned(), Figure::new("", vec![alt_vel], 1)));

    let alpha = case_panel(
        tables,
        labels,
        t,
        (&columns.alpha_deg, 1.0),
        "Angle of attack",
        time,
        "α [deg]",
    )?;
    out.push(("alpha".to_owned(), Figure::new("", vec![alpha], 1)));

    let mut q_alpha = case_panel(
        tables,
        labels,
        t,
        (&columns.q_alpha_pa_rad, 1.0),
        "Product qα",
        time,
        "qα [Pa·rad]",
    )?;
    if let Some(limit) = columns.q_alpha_limit_pa_rad {
        let (lo, _) = max_abs(tables, &columns.q_alpha_pa_rad)?;
        q_alpha.limits.push(LimitLine {
            y: limit,
            label: format!("|qα| limit {limit} Pa·rad"),
            color: LIMIT_COLOR.into(),
        });
        if lo < 0.0 {
            q_alpha.limits.push(LimitLine {
                y: -limit,
                label: format!("−{limit} Pa·rad"),
                color: LIMIT_COLOR.into(),
            });
        }
    }
    out.push(("q_alpha".to_owned(), Figure::new("", vec![q_alpha], 1)));

    let mut q = case_panel(
        tables,
        labels,
        t,
        (&columns.q_pa, PA_TO_KPA),
        "Dynamic pressure",
        time,
        "q [kPa]",
    )?;
    if let Some(limit) = columns.q_limit_pa {
        q.limits.push(LimitLine {
            y: limit * PA_TO_KPA,
            label: format!("q limit {} kPa", limit * PA_TO_KPA),
            color: LIMIT_COLOR.into(),
        });
    }
    out.push(("q".to_owned(), Figure::new("", vec![q], 1)));

    let mut throttle_panels = vec![case_panel(
        tables,
        labels,
        t,
        (&columns.throttle, 1.0),
        "Throttle",
        time,
        "throttle [-]",
    )?];
    if let Some(axial) = &columns.axial_accel_m_s2 {
        throttle_panels.push(case_panel(
            tables,
            labels,
            t,
            (axial, 1.0),
            "Axial acceleration",
            time,
            "axial acceleration [m/s²]",
        )?);
    }
    let n = throttle_panels.len();
    out.push(("throttle".to_owned(), Figure::new("", throttle_panels, n)));

    let mut euler = vec![
        case_panel(
            tables,
            labels,
            t,
            (&columns.pitch_deg, 1.0),
            "Pitch angle",
            time,
            "pitch [deg]",
        )?,
        case_panel(tables, labels, t, (&columns.yaw_deg, 1.0), "Yaw angle", time, "yaw [deg]")?,
    ];
    if let Some(roll) = &columns.roll_deg {
        euler.push(case_panel(tables, labels, t, (roll, 1.0), "Roll angle", time, "roll [deg]")?);
    }
    let n = euler.len();
    out.push(("euler".to_owned(), Figure::new("Euler angles", euler, n)));
    Ok(out)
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
    use super::super::svg::check_well_formed;
    use super::*;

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
    fn vacuum_figure_has_four_panels_and_legend() {
        let a = synthetic(300, 1.0);
        let b = synthetic(300, 0.9);
        let fig =
            vacuum_ascent_figure(&[&a, &b], &VacuumColumns::default(), &["case 9", "case 10"])
                .unwrap();
        assert_eq!(fig.panels.len(), 4);
        let svg = fig.to_svg_string();
        check_well_formed(&svg).unwrap();
        assert_eq!(svg.matches("<polyline").count(), 8);
        assert!(svg.contains(">case 10</text>"));
        assert!(svg.contains("altitude [km]"));
    }

    #[test]
    fn builders_report_missing_columns_and_bad_inputs() {
        let t = Table::new(vec![Column::new("t_s", "s", vec![0.0])]).unwrap();
        assert!(matches!(
            vacuum_ascent_figure(&[&t], &VacuumColumns::default(), &[]),
            Err(OutputError::MissingColumn { .. })
        ));
        assert!(matches!(
            vacuum_ascent_figure(&[], &VacuumColumns::default(), &[]),
            Err(OutputError::InvalidFigureInput { .. })
        ));
        assert!(matches!(
            vacuum_ascent_figure(&[&t], &VacuumColumns::default(), &["a", "b"]),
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
        let cols = AtmosphericColumns {
            q_alpha_limit_pa_rad: Some(1500.0),
            q_limit_pa: Some(40_000.0),
            ..AtmosphericColumns::default()
        };
        let figs = atmospheric_ascent_figures(&[&a], &cols, &["nominal"]).unwrap();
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
        let vac = vacuum_ascent_figure(&tables, &VacuumColumns::default(), &labels).unwrap();
        written.push(("vacuum".to_owned(), vac));
        let cols = AtmosphericColumns {
            q_alpha_limit_pa_rad: Some(1500.0),
            q_limit_pa: Some(33_000.0),
            ..AtmosphericColumns::default()
        };
        written.extend(atmospheric_ascent_figures(&tables, &cols, &labels).unwrap());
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
