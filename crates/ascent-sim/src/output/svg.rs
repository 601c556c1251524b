//! A self-contained SVG plot writer with no font or plotting dependency: [`Figure`] (a grid of
//! [`Panel`]s) with line [`Series`], dashed or dotted [`LimitLine`]s, vertical event
//! [`Marker`]s and histogram [`Bars`]; "nice" 1-2-5 axis ticks ([`nice_ticks`]); min/max-
//! preserving decimation ([`decimate`]); the geometry of a panel ([`Panel::layout`]: axis ranges,
//! a minimum y span, label and legend placement so that the legend never covers data, limit
//! lines, markers or labels).
//!
//! Plain SVG 1.1 is written by hand: `<polyline>`, `<rect>`, `<line>` and `<text>` with the
//! generic `font-family="sans-serif"`, so any viewer renders it with whatever font it has
//! (plotters' text needs font files a fresh machine may lack, ecosystem.md "plotters text").
//! Text widths are estimated as 0.6 em per character for layout.
//!
//! Robustness: non-finite samples break a polyline (a gap), constant data gets a padded axis,
//! empty panels show "no data"; nothing here panics on data. Output is deterministic: the same
//! figure gives a byte-identical file (fixed number formatting, no hashing, no clock).

use std::fmt::Write as _;
use std::path::Path;

use super::error::OutputError;

mod layout;

pub use layout::{PanelLayout, Rect};

/// Default colour cycle (the Tableau-10 palette, a common plotting default).
const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];
/// Layout estimate of a character's advance width, in em (generic sans-serif fonts average
/// 0.5–0.6 em; the larger value keeps labels from overlapping).
const CHAR_WIDTH_EM: f64 = 0.6;
/// Font sizes in px.
const FIGURE_TITLE_PX: f64 = 16.0;
const PANEL_TITLE_PX: f64 = 13.0;
const AXIS_LABEL_PX: f64 = 12.0;
const TICK_LABEL_PX: f64 = 11.0;
const LEGEND_PX: f64 = 11.0;
/// Height reserved for the figure title, px.
const FIGURE_TITLE_BAND_PX: f64 = 34.0;
/// Tick mark length, px.
const TICK_LEN_PX: f64 = 5.0;
/// Pixel coordinates are clamped to ±this before printing (clipped anyway) so that far
/// out-of-range data cannot produce absurd numbers in the file.
const PX_CLAMP: f64 = 1.0e5;
/// Default decimation budget per series (points).
pub const DEFAULT_MAX_POINTS: usize = 2000;

/// How a line is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct LineStyle {
    /// SVG colour (`"#1f77b4"`, `"black"`).
    pub color: String,
    /// Stroke width, px.
    pub width_px: f64,
    /// Stroke opacity in [0, 1].
    pub opacity: f64,
    /// Dashed instead of solid.
    pub dashed: bool,
}

impl LineStyle {
    /// A solid, opaque 1.6 px line of `color`.
    pub fn solid(color: impl Into<String>) -> Self {
        Self { color: color.into(), width_px: 1.6, opacity: 1.0, dashed: false }
    }

    /// A thin (0.7 px), semi-transparent line for many overlaid trajectories (Monte Carlo).
    pub fn thin(color: impl Into<String>, opacity: f64) -> Self {
        Self { color: color.into(), width_px: 0.7, opacity, dashed: false }
    }
}

/// One line of a panel: `y` against `x`. Lengths should match; extra samples of the longer
/// vector are ignored. Non-finite samples break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; `None` keeps the series out of the legend.
    pub label: Option<String>,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Style; `None` takes the palette colour of the series' index in its panel.
    pub style: Option<LineStyle>,
}

impl Series {
    /// An unstyled series (palette colour) with an optional legend label.
    pub fn new(label: Option<&str>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self { label: label.map(str::to_owned), x, y, style: None }
    }

    /// The same series with an explicit style.
    pub fn with_style(mut self, style: LineStyle) -> Self {
        self.style = Some(style);
        self
    }
}

/// A horizontal limit line (e.g. the q or qα limit) with a label next to it: above or below
/// the line, at its left or right end, wherever it overlaps no other label and the least data.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitLine {
    /// Ordinate of the line, in the panel's data units.
    pub y: f64,
    /// Label text (e.g. `"qα limit"`).
    pub label: String,
    /// SVG colour.
    pub color: String,
    /// Drawn dotted (a reference value the plotted data is not held to) instead of dashed (a
    /// limit the data is held to).
    pub dotted: bool,
}

impl LimitLine {
    /// A dashed limit line (a limit the plotted data is held to).
    pub fn enforced(y: f64, label: impl Into<String>, color: impl Into<String>) -> Self {
        Self { y, label: label.into(), color: color.into(), dotted: false }
    }

    /// A dotted reference line (a value the plotted data is not held to).
    pub fn reference(y: f64, label: impl Into<String>, color: impl Into<String>) -> Self {
        Self { y, label: label.into(), color: color.into(), dotted: true }
    }
}

/// A vertical event marker (stage separation, ignition, cut-off, coast start or end, a guidance
/// hand-over) at abscissa `x`, with its label written upwards along the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Abscissa, in the panel's data units (outside the x range: not drawn).
    pub x: f64,
    /// Label text (markers closer than a label's height share one label, texts joined by
    /// `" / "`).
    pub label: String,
    /// SVG colour.
    pub color: String,
}

/// Histogram bars: `counts[k]` over `[edges[k], edges[k+1]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Bars {
    /// Bin edges, increasing, one more than `counts`.
    pub edges: Vec<f64>,
    /// Bar heights (counts or densities).
    pub counts: Vec<f64>,
    /// Legend text, if any.
    pub label: Option<String>,
    /// Fill colour.
    pub color: String,
}

/// Where a panel's legend goes (inside the plot area).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPosition {
    /// Upper right corner.
    TopRight,
    /// Upper left corner.
    TopLeft,
    /// Lower right corner.
    BottomRight,
    /// Lower left corner.
    BottomLeft,
    /// The first corner (top right, top left, bottom right, bottom left) whose box touches no
    /// data, limit line, marker or label; if no corner is free, right of the plot area (the plot
    /// narrows to make room).
    Auto,
    /// No legend.
    Hidden,
}

/// One plot: axes, ticks, labels, title, series, limit lines, bars and legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title above the plot area (may be empty).
    pub title: String,
    /// x-axis label including the unit (`"time [s]"`).
    pub x_label: String,
    /// y-axis label including the unit (`"altitude [km]"`).
    pub y_label: String,
    /// Line series, drawn in order.
    pub series: Vec<Series>,
    /// Horizontal limit lines.
    pub limits: Vec<LimitLine>,
    /// Vertical event markers.
    pub markers: Vec<Marker>,
    /// Histogram bars, drawn below the series.
    pub bars: Option<Bars>,
    /// Fixed x range; `None` fits the data with nice ticks.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` fits the data (and limit lines) with nice ticks.
    pub y_range: Option<(f64, f64)>,
    /// Smallest span of an auto-fitted y axis, in the panel's data units (0: none). Data that
    /// spans less (e.g. a yaw angle of 5e-6°, numerical noise) gets this span about its midpoint
    /// rounded to a tenth of the span, instead of being stretched to the full height.
    pub min_y_span: f64,
    /// Legend placement.
    pub legend: LegendPosition,
    /// Decimation budget per series, points (≥ 8; see [`decimate`]).
    pub max_points_per_series: usize,
}

impl Panel {
    /// An empty panel with the given title and axis labels, legend placed automatically.
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            title: title.to_owned(),
            x_label: x_label.to_owned(),
            y_label: y_label.to_owned(),
            series: Vec::new(),
            limits: Vec::new(),
            markers: Vec::new(),
            bars: None,
            x_range: None,
            y_range: None,
            min_y_span: 0.0,
            legend: LegendPosition::Auto,
            max_points_per_series: DEFAULT_MAX_POINTS,
        }
    }
}

/// A figure: panels laid out row by row in a grid of `n_cols` columns, with an optional title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Figure title (empty: no title band).
    pub title: String,
    /// The panels, row-major.
    pub panels: Vec<Panel>,
    /// Number of grid columns (0 is treated as 1).
    pub n_cols: usize,
    /// Width of one panel cell, px.
    pub panel_width_px: f64,
    /// Height of one panel cell, px.
    pub panel_height_px: f64,
}

impl Figure {
    /// A figure with 480 × 320 px panel cells.
    pub fn new(title: &str, panels: Vec<Panel>, n_cols: usize) -> Self {
        Self {
            title: title.to_owned(),
            panels,
            n_cols,
            panel_width_px: 480.0,
            panel_height_px: 320.0,
        }
    }

    /// Total (width, height) in px.
    pub fn size_px(&self) -> (f64, f64) {
        let n_cols = self.n_cols.max(1).min(self.panels.len().max(1));
        let n_rows = self.panels.len().div_ceil(n_cols).max(1);
        let title_band = if self.title.is_empty() { 0.0 } else { FIGURE_TITLE_BAND_PX };
        (n_cols as f64 * self.panel_width_px, title_band + n_rows as f64 * self.panel_height_px)
    }

    /// The SVG document.
    pub fn to_svg_string(&self) -> String {
        let n_cols = self.n_cols.max(1).min(self.panels.len().max(1));
        let (width, height) = self.size_px();
        let title_band = if self.title.is_empty() { 0.0 } else { FIGURE_TITLE_BAND_PX };
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\">",
            w = px(width),
            h = px(height)
        );
        let _ = writeln!(
            s,
            "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"white\"/>",
            px(width),
            px(height)
        );
        if !self.title.is_empty() {
            let _ = writeln!(
                s,
                "<text x=\"{}\" y=\"{}\" font-size=\"{}\" font-weight=\"bold\" text-anchor=\"middle\">{}</text>",
                px(width / 2.0),
                px(FIGURE_TITLE_BAND_PX * 0.7),
                px(fitted_font(&self.title, FIGURE_TITLE_PX, width - 16.0)),
                escape(&self.title)
            );
        }
        for (k, panel) in self.panels.iter().enumerate() {
            let ox = (k % n_cols) as f64 * self.panel_width_px;
            let oy = title_band + (k / n_cols) as f64 * self.panel_height_px;
            render_panel(&mut s, panel, k, ox, oy, self.panel_width_px, self.panel_height_px);
        }
        s.push_str("</svg>\n");
        s
    }
}

/// Writes `figure` as an SVG file at `path`.
pub fn write_svg(path: &Path, figure: &Figure) -> Result<(), OutputError> {
    std::fs::write(path, figure.to_svg_string())
        .map_err(|source| OutputError::Io { path: path.to_path_buf(), source })
}

/// Axis ticks from [`nice_ticks`]: `values` run from `start` to `end` in steps of `step`, and
/// `[start, end]` covers the requested range.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// Tick spacing: 1, 2 or 5 times a power of ten.
    pub step: f64,
    /// First tick (≤ requested minimum).
    pub start: f64,
    /// Last tick (≥ requested maximum).
    pub end: f64,
    /// All tick values, `start, start + step, …, end`.
    pub values: Vec<f64>,
}

/// "Nice" ticks covering `[min, max]` with about `target` intervals: the step is the value
/// 1, 2 or 5 × 10^k nearest to `(max − min) / target` (thresholds 1.5, 3, 7 on the mantissa),
/// the ends are rounded outwards to multiples of the step (Heckbert, "Nice numbers for graph
/// labels", Graphics Gems, 1990). Degenerate input
/// is handled: swapped bounds are reordered, an empty or non-finite range becomes [0, 1], and a
/// zero-width range is padded by 10 % of its magnitude (or ±1 at zero).
pub fn nice_ticks(min: f64, max: f64, target: usize) -> Ticks {
    let (mut lo, mut hi) = match (min.is_finite(), max.is_finite()) {
        (true, true) => (min.min(max), min.max(max)),
        (true, false) => (min, min),
        (false, true) => (max, max),
        (false, false) => (0.0, 1.0),
    };
    let magnitude = lo.abs().max(hi.abs());
    if hi - lo <= 1e-12 * magnitude || hi == lo {
        let pad = if magnitude > 0.0 { 0.1 * magnitude } else { 1.0 };
        lo -= pad;
        hi += pad;
    }
    let span = hi - lo;
    if !span.is_finite() {
        // Only near ±f64::MAX: nice steps would overflow; use the two ends.
        return Ticks { step: hi / 2.0 - lo / 2.0, start: lo, end: hi, values: vec![lo, hi] };
    }
    let raw = span / target.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    let fraction = raw / power;
    // Heckbert's rounding thresholds: the 1-2-5 step nearest to the raw step.
    let nice = if fraction < 1.5 {
        1.0
    } else if fraction < 3.0 {
        2.0
    } else if fraction < 7.0 {
        5.0
    } else {
        10.0
    };
    let step = nice * power;
    let start = (lo / step + 1e-9).floor() * step;
    let end = (hi / step - 1e-9).ceil() * step;
    let n = ((end - start) / step).round().max(1.0) as usize;
    let values = (0..=n)
        .map(|k| {
            let v = start + k as f64 * step;
            if v.abs() < 1e-9 * step { 0.0 } else { v }
        })
        .collect();
    Ticks { step, start, end: start + n as f64 * step, values }
}

/// Reduces the polyline `(x[k], y[k])` to at most `max_points` points (for `max_points ≥ 8`) and
/// splits it into segments at non-finite samples. Series with no more finite points than the
/// budget are kept whole. Longer ones are cut into equal index buckets, and each bucket keeps
/// the samples holding its minimum and maximum of `x` and of `y`, in order (a min/max
/// decimation, so peaks such as max q survive), plus the first and last finite sample. A gap is
/// kept wherever a non-finite sample lies between two kept points.
pub fn decimate(x: &[f64], y: &[f64], max_points: usize) -> Vec<Vec<(f64, f64)>> {
    let n = x.len().min(y.len());
    let finite = |k: usize| x[k].is_finite() && y[k].is_finite();
    // prefix_bad[k] = number of non-finite samples before index k.
    let mut prefix_bad = Vec::with_capacity(n + 1);
    prefix_bad.push(0usize);
    for k in 0..n {
        prefix_bad.push(prefix_bad[k] + usize::from(!finite(k)));
    }
    let n_finite = n - prefix_bad[n];
    let budget = max_points.max(8);
    let kept: Vec<usize> = if n_finite <= budget {
        (0..n).filter(|&k| finite(k)).collect()
    } else {
        let n_buckets = (budget - 2) / 4;
        let mut kept = Vec::with_capacity(budget);
        if let Some(first) = (0..n).find(|&k| finite(k)) {
            kept.push(first);
        }
        for b in 0..n_buckets {
            let lo = b * n / n_buckets;
            let hi = (b + 1) * n / n_buckets;
            let mut extremes: [Option<usize>; 4] = [None; 4];
            for k in (lo..hi).filter(|&k| finite(k)) {
                let better = |e: Option<usize>, v: &[f64], less: bool| match e {
                    None => true,
                    Some(j) => {
                        if less {
                            v[k] < v[j]
                        } else {
                            v[k] > v[j]
                        }
                    }
                };
                if better(extremes[0], x, true) {
                    extremes[0] = Some(k);
                }
                if better(extremes[1], x, false) {
                    extremes[1] = Some(k);
                }
                if better(extremes[2], y, true) {
                    extremes[2] = Some(k);
                }
                if better(extremes[3], y, false) {
                    extremes[3] = Some(k);
                }
            }
            let mut idx: Vec<usize> = extremes.iter().flatten().copied().collect();
            idx.sort_unstable();
            kept.extend(idx);
        }
        if let Some(last) = (0..n).rev().find(|&k| finite(k)) {
            kept.push(last);
        }
        kept.sort_unstable();
        kept.dedup();
        kept
    };
    let mut segments: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut previous: Option<usize> = None;
    for k in kept {
        let gap = previous.is_none_or(|p| prefix_bad[k] != prefix_bad[p + 1]);
        if gap {
            segments.push(Vec::new());
        }
        if let Some(seg) = segments.last_mut() {
            seg.push((x[k], y[k]));
        }
        previous = Some(k);
    }
    segments
}

/// Pixel coordinate text: two decimals, clamped, no `-0.00`.
fn px(v: f64) -> String {
    let v = if v.is_finite() { v.clamp(-PX_CLAMP, PX_CLAMP) } else { 0.0 };
    let s = format!("{v:.2}");
    let s = if s == "-0.00" { "0.00".to_owned() } else { s };
    // Trim trailing zeros for smaller files ("12.50" → "12.5", "3.00" → "3").
    let s = s.trim_end_matches('0').trim_end_matches('.').to_owned();
    if s.is_empty() || s == "-" { "0".to_owned() } else { s }
}

/// XML text/attribute escaping.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Estimated rendered width of `text` at `font_px`.
fn text_width(text: &str, font_px: f64) -> f64 {
    text.chars().count() as f64 * CHAR_WIDTH_EM * font_px
}

/// Font size ≤ `font_px` (and ≥ 8 px) at which `text` fits in `available_px`; bold text is
/// assumed about 10 % wider than the estimate.
fn fitted_font(text: &str, font_px: f64, available_px: f64) -> f64 {
    let needed = 1.1 * text_width(text, font_px);
    if needed <= available_px || needed == 0.0 {
        font_px
    } else {
        (font_px * available_px / needed).max(8.0)
    }
}

/// Tick label text for value `v` on an axis with spacing `step`.
fn tick_label(v: f64, ticks: &Ticks) -> String {
    let step = ticks.step.abs();
    let magnitude = ticks.start.abs().max(ticks.end.abs());
    if v == 0.0 {
        return "0".to_owned();
    }
    let use_exp = magnitude >= 1e7 || (step > 0.0 && step < 1e-4);
    let text = if use_exp {
        let digits = (magnitude.log10().floor() - step.log10().floor()).clamp(0.0, 15.0) as usize;
        format!("{v:.digits$e}")
    } else {
        let decimals = (-step.log10().floor()).clamp(0.0, 15.0) as usize;
        format!("{v:.decimals$}")
    };
    if text.parse::<f64>().is_ok_and(|p| p == 0.0) { "0".to_owned() } else { text }
}

/// Data extent of a panel: (x_min, x_max, y_min, y_max) over finite values, `None` if empty.
fn data_extent(panel: &Panel) -> Option<(f64, f64, f64, f64)> {
    fn add(ext: &mut Option<(f64, f64, f64, f64)>, x: f64, y: f64) {
        if x.is_finite() && y.is_finite() {
            *ext = Some(match *ext {
                None => (x, x, y, y),
                Some((a, b, c, d)) => (a.min(x), b.max(x), c.min(y), d.max(y)),
            });
        }
    }
    let mut ext: Option<(f64, f64, f64, f64)> = None;
    for s in &panel.series {
        for (&x, &y) in s.x.iter().zip(&s.y) {
            add(&mut ext, x, y);
        }
    }
    if let Some(bars) = &panel.bars {
        for (k, &c) in bars.counts.iter().enumerate() {
            if let (Some(&e0), Some(&e1)) = (bars.edges.get(k), bars.edges.get(k + 1)) {
                add(&mut ext, e0, 0.0);
                add(&mut ext, e1, c);
            }
        }
    }
    if let Some((x0, x1, _, _)) = ext {
        for limit in &panel.limits {
            add(&mut ext, x0, limit.y);
            add(&mut ext, x1, limit.y);
        }
    }
    ext
}

/// Ticks for an axis of `length_px` whose labels must not overlap: fewer ticks until the
/// widest label (plus padding) fits the spacing. `horizontal` selects label width vs height.
fn fitted_ticks(lo: f64, hi: f64, length_px: f64, horizontal: bool) -> Ticks {
    let mut target = ((length_px / 70.0).round() as usize).clamp(2, 10);
    loop {
        let ticks = nice_ticks(lo, hi, target);
        let n = ticks.values.len().max(2) - 1;
        let spacing = length_px / n as f64;
        let need = if horizontal {
            ticks
                .values
                .iter()
                .map(|&v| text_width(&tick_label(v, &ticks), TICK_LABEL_PX))
                .fold(0.0, f64::max)
                + 10.0
        } else {
            TICK_LABEL_PX * 1.6
        };
        if spacing >= need || target <= 2 {
            return ticks;
        }
        target -= 1;
    }
}

/// Which ends of an auto-fitted axis get a margin when the data touches them.
#[derive(Clone, Copy)]
struct Margins {
    low: bool,
    high: bool,
}

/// Fraction of the axis span added at an end that the data touches, so that lines lying on a
/// nice tick value (a throttle at exactly 1) are not hidden under the frame.
const TOUCH_MARGIN: f64 = 0.03;

/// Axis ticks honouring a fixed range (ticks inside it) or fitting the data; returns the ticks
/// and the axis range.
fn axis_ticks(
    fixed: Option<(f64, f64)>,
    lo: f64,
    hi: f64,
    length_px: f64,
    horizontal: bool,
    margins: Margins,
) -> (Ticks, f64, f64) {
    let inside = |mut t: Ticks, a: f64, b: f64| {
        let tol = 1e-9 * t.step;
        t.values.retain(|&v| v >= a - tol && v <= b + tol);
        (t, a, b)
    };
    match fixed {
        Some((a, b)) if a.is_finite() && b.is_finite() && a != b => {
            let (a, b) = (a.min(b), a.max(b));
            inside(fitted_ticks(a, b, length_px, horizontal), a, b)
        }
        _ => {
            let t = fitted_ticks(lo, hi, length_px, horizontal);
            let (mut a, mut b) = (t.start, t.end);
            let span = b - a;
            let touch = 1e-3 * span;
            if margins.low && (lo - a).abs() <= touch {
                a -= TOUCH_MARGIN * span;
            }
            if margins.high && (b - hi).abs() <= touch {
                b += TOUCH_MARGIN * span;
            }
            inside(t, a, b)
        }
    }
}

/// Colour of the "no data" note.
const MUTED_GREY: &str = "#888888";

/// Writes a placed label (with its white halo, if it has one).
fn write_label(s: &mut String, label: &layout::Label) {
    let anchor = if label.anchor_end { "end" } else { "start" };
    let halo = if label.halo {
        " stroke=\"white\" stroke-width=\"3\" stroke-opacity=\"0.85\" paint-order=\"stroke\""
    } else {
        ""
    };
    let transform = if label.vertical {
        format!(" transform=\"rotate(-90 {} {})\"", px(label.x), px(label.y))
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\" fill=\"{}\"{halo}{transform}>{}</text>",
        px(label.x),
        px(label.y),
        px(label.font_px),
        escape(&label.color),
        escape(&label.text)
    );
}

/// Renders one panel into `s` with its cell's top-left corner at (`ox`, `oy`).
fn render_panel(s: &mut String, panel: &Panel, index: usize, ox: f64, oy: f64, w: f64, h: f64) {
    let lay = layout::layout_at(panel, ox, oy, w, h);
    let axes = &lay.axes;
    let plot = axes.plot;
    let (left, top, plot_w, plot_h) = (plot.x, plot.y, plot.width, plot.height);
    let (x_ticks, y_ticks) = (&axes.x_ticks, &axes.y_ticks);
    let sx = |x: f64| axes.sx(x);
    let sy = |y: f64| axes.sy(y);

    let _ = writeln!(s, "<g id=\"panel{index}\">");
    let _ = writeln!(
        s,
        "<clipPath id=\"clip{index}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
        px(left),
        px(top),
        px(plot_w),
        px(plot_h)
    );
    // Grid.
    let mut grid = String::new();
    for &v in &x_ticks.values {
        let _ = write!(grid, "M{} {}V{}", px(sx(v)), px(top), px(top + plot_h));
    }
    for &v in &y_ticks.values {
        let _ = write!(grid, "M{} {}H{}", px(left), px(sy(v)), px(left + plot_w));
    }
    let _ =
        writeln!(s, "<path d=\"{grid}\" stroke=\"#dddddd\" stroke-width=\"0.8\" fill=\"none\"/>");

    // Event markers, under the data.
    for &(x, k) in &lay.marker_lines {
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"1\" stroke-dasharray=\"5 2 1 2\"/>",
            px(x),
            px(top),
            px(x),
            px(top + plot_h),
            escape(&panel.markers[k].color)
        );
    }

    let _ = writeln!(s, "<g clip-path=\"url(#clip{index})\">");
    if let Some(bars) = &panel.bars {
        for (k, &c) in bars.counts.iter().enumerate() {
            let (Some(&e0), Some(&e1)) = (bars.edges.get(k), bars.edges.get(k + 1)) else {
                continue;
            };
            if !(e0.is_finite() && e1.is_finite() && c.is_finite()) || c == 0.0 {
                continue;
            }
            let (xa, xb) = (sx(e0.min(e1)), sx(e0.max(e1)));
            let (ya, yb) = (sy(c.max(0.0)), sy(c.min(0.0)));
            let _ = writeln!(
                s,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"0.8\" stroke=\"white\" stroke-width=\"0.6\"/>",
                px(xa),
                px(ya),
                px(xb - xa),
                px(yb - ya),
                escape(&bars.color)
            );
        }
    }
    for (k, series) in panel.series.iter().enumerate() {
        let style = series_style(series, k);
        let dash = if style.dashed { " stroke-dasharray=\"6 3\"" } else { "" };
        let opacity = if style.opacity < 1.0 {
            format!(" stroke-opacity=\"{}\"", px(style.opacity.clamp(0.0, 1.0)))
        } else {
            String::new()
        };
        for segment in decimate(&series.x, &series.y, panel.max_points_per_series) {
            if segment.len() == 1 {
                let (x, y) = segment[0];
                let _ = writeln!(
                    s,
                    "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\"{}/>",
                    px(sx(x)),
                    px(sy(y)),
                    px(style.width_px.max(1.0)),
                    escape(&style.color),
                    opacity.replace("stroke-opacity", "fill-opacity")
                );
                continue;
            }
            let mut points = String::with_capacity(segment.len() * 14);
            for (j, &(x, y)) in segment.iter().enumerate() {
                if j > 0 {
                    points.push(' ');
                }
                let _ = write!(points, "{},{}", px(sx(x)), px(sy(y)));
            }
            let _ = writeln!(
                s,
                "<polyline points=\"{points}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{opacity}{dash}/>",
                escape(&style.color),
                px(style.width_px)
            );
        }
    }
    s.push_str("</g>\n");

    // Limit lines and their labels (outside the clip group so the labels stay legible).
    for (limit, placed) in panel.limits.iter().zip(&lay.limit_labels) {
        let Some((y, label)) = placed else { continue };
        let dash = if limit.dotted { "2 3" } else { "8 4" };
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"1.2\" stroke-dasharray=\"{dash}\"/>",
            px(left),
            px(*y),
            px(left + plot_w),
            px(*y),
            escape(&limit.color)
        );
        write_label(s, label);
    }
    for label in &lay.marker_labels {
        write_label(s, label);
    }

    // Frame, ticks and tick labels.
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>",
        px(left),
        px(top),
        px(plot_w),
        px(plot_h)
    );
    let mut marks = String::new();
    for &v in &x_ticks.values {
        let _ = write!(marks, "M{} {}v{}", px(sx(v)), px(top + plot_h), px(TICK_LEN_PX));
    }
    for &v in &y_ticks.values {
        let _ = write!(marks, "M{} {}h{}", px(left), px(sy(v)), px(-TICK_LEN_PX));
    }
    let _ =
        writeln!(s, "<path d=\"{marks}\" stroke=\"#333333\" stroke-width=\"1\" fill=\"none\"/>");
    let _ = write!(s, "<g font-size=\"{}\" fill=\"#222222\">", px(TICK_LABEL_PX));
    for &v in &x_ticks.values {
        let _ = write!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
            px(sx(v)),
            px(top + plot_h + TICK_LEN_PX + TICK_LABEL_PX + 1.0),
            escape(&tick_label(v, x_ticks))
        );
    }
    for &v in &y_ticks.values {
        let _ = write!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>",
            px(left - TICK_LEN_PX - 3.0),
            px(sy(v) + TICK_LABEL_PX * 0.35),
            escape(&tick_label(v, y_ticks))
        );
    }
    s.push_str("</g>\n");

    // Axis labels and title.
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"middle\">{}</text>",
        px(left + plot_w / 2.0),
        px(oy + h - 10.0),
        px(fitted_font(&panel.x_label, AXIS_LABEL_PX, plot_w)),
        escape(&panel.x_label)
    );
    let y_mid = top + plot_h / 2.0;
    let y_axis_x = ox + 8.0 + AXIS_LABEL_PX;
    let _ = writeln!(
        s,
        "<text x=\"{x}\" y=\"{y}\" font-size=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 {x} {y})\">{}</text>",
        px(fitted_font(&panel.y_label, AXIS_LABEL_PX, plot_h)),
        escape(&panel.y_label),
        x = px(y_axis_x),
        y = px(y_mid)
    );
    if !panel.title.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" font-weight=\"bold\" text-anchor=\"middle\">{}</text>",
            px(ox + w / 2.0),
            px(oy + 20.0),
            px(fitted_font(&panel.title, PANEL_TITLE_PX, w - 12.0)),
            escape(&panel.title)
        );
    }
    if !axes.has_data {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"middle\" fill=\"{MUTED_GREY}\">no data</text>",
            px(left + plot_w / 2.0),
            px(y_mid),
            px(AXIS_LABEL_PX)
        );
    }
    if let Some(rect) = lay.legend {
        render_legend(s, panel, rect);
    }
    s.push_str("</g>\n");
}

/// The style of series `k` (explicit, or the palette colour by index).
fn series_style(series: &Series, k: usize) -> LineStyle {
    series.style.clone().unwrap_or_else(|| LineStyle::solid(PALETTE[k % PALETTE.len()]))
}

/// A legend entry's swatch.
enum Swatch {
    Line(LineStyle),
    Fill(String),
}

/// The legend entries of `panel`: the bars (if labelled), then every labelled series.
fn legend_entries(panel: &Panel) -> Vec<(String, Swatch)> {
    let mut entries: Vec<(String, Swatch)> = Vec::new();
    if let Some(bars) = &panel.bars
        && let Some(label) = &bars.label
    {
        entries.push((label.clone(), Swatch::Fill(bars.color.clone())));
    }
    for (k, series) in panel.series.iter().enumerate() {
        if let Some(label) = &series.label {
            let mut style = series_style(series, k);
            // A legend swatch must be visible even for faint Monte Carlo lines.
            style.opacity = 1.0;
            style.width_px = style.width_px.max(1.5);
            entries.push((label.clone(), Swatch::Line(style)));
        }
    }
    entries
}

/// Legend box at `rect` (placed by [`layout::layout_at`]) with one swatch per entry.
fn render_legend(s: &mut String, panel: &Panel, rect: Rect) {
    let entries = legend_entries(panel);
    let row_h = LEGEND_PX + 5.0;
    let swatch_w = 20.0;
    let (bx, by) = (rect.x, rect.y);
    let _ = writeln!(
        s,
        "<g font-size=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999999\" stroke-width=\"0.8\"/>",
        px(LEGEND_PX),
        px(bx),
        px(by),
        px(rect.width),
        px(rect.height)
    );
    for (j, (label, swatch)) in entries.iter().enumerate() {
        let cy = by + 4.0 + row_h * (j as f64 + 0.5);
        match swatch {
            Swatch::Line(style) => {
                let dash = if style.dashed { " stroke-dasharray=\"6 3\"" } else { "" };
                let _ = writeln!(
                    s,
                    "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"{dash}/>",
                    px(bx + 8.0),
                    px(cy),
                    px(bx + 8.0 + swatch_w),
                    px(cy),
                    escape(&style.color),
                    px(style.width_px)
                );
            }
            Swatch::Fill(color) => {
                let _ = writeln!(
                    s,
                    "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" fill-opacity=\"0.8\"/>",
                    px(bx + 8.0),
                    px(cy - LEGEND_PX * 0.4),
                    px(swatch_w),
                    px(LEGEND_PX * 0.8),
                    escape(color)
                );
            }
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\">{}</text>",
            px(bx + 8.0 + swatch_w + 6.0),
            px(cy + LEGEND_PX * 0.35),
            escape(label)
        );
    }
    s.push_str("</g>\n");
}

/// Minimal XML well-formedness checker for the tests (test-only).
#[cfg(test)]
pub(crate) mod xml_check;
#[cfg(test)]
pub(crate) use xml_check::check_well_formed;

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative tolerance for tick arithmetic (exact multiples of the step up to rounding).
    const TICK_REL_TOL: f64 = 1e-9;

    fn is_one_two_five(step: f64) -> bool {
        let power = 10f64.powf(step.log10().floor());
        let m = step / power;
        [1.0, 2.0, 5.0, 10.0].iter().any(|&n| (m - n).abs() < 1e-9 * n)
    }

    #[test]
    fn ticks_use_one_two_five_steps_and_cover_the_range() {
        let cases = [
            (0.0, 331.2, 6),
            (-0.013, 0.021, 5),
            (6_460_149.9, 6_461_273.6, 5),
            (12.0, 12.5, 4),
            (-1500.0, 0.0, 6),
            (1e-7, 3.7e-6, 5),
            (7797.34, 7798.02, 6),
        ];
        for (lo, hi, target) in cases {
            let t = nice_ticks(lo, hi, target);
            assert!(is_one_two_five(t.step), "step {} for [{lo}, {hi}]", t.step);
            let tol = TICK_REL_TOL * t.step;
            assert!(t.start <= lo + tol && t.end >= hi - tol, "{t:?} does not cover [{lo}, {hi}]");
            assert!(t.start > lo - t.step - tol && t.end < hi + t.step + tol, "{t:?} too loose");
            let n = t.values.len() - 1;
            assert!(
                (target / 2..=2 * target + 2).contains(&n),
                "{n} intervals for target {target}"
            );
            for pair in t.values.windows(2) {
                assert!(((pair[1] - pair[0]) - t.step).abs() < 1e-6 * t.step);
            }
        }
        // Published-style example: 0..331 s with ~6 intervals → step 50 s, 0..350.
        let t = nice_ticks(0.0, 331.2, 6);
        assert_eq!((t.step, t.start, t.end), (50.0, 0.0, 350.0));
    }

    #[test]
    fn ticks_handle_degenerate_ranges() {
        let t = nice_ticks(5.0, 5.0, 5);
        assert!(t.start < 5.0 && t.end > 5.0 && t.values.len() >= 2);
        let t = nice_ticks(0.0, 0.0, 5);
        assert!(t.start <= -1.0 && t.end >= 1.0);
        let t = nice_ticks(f64::NAN, f64::NAN, 5);
        assert!(t.start <= 0.0 && t.end >= 1.0);
        let t = nice_ticks(3.0, 1.0, 5);
        assert!(t.start <= 1.0 && t.end >= 3.0);
        let t = nice_ticks(-f64::MAX, f64::MAX, 5);
        assert!(t.values.iter().all(|v| v.is_finite()));
        // Zero is printed as "0", not "-0.00".
        let t = nice_ticks(-0.3, 0.3, 6);
        assert!(t.values.contains(&0.0));
        let zero = t.values.iter().find(|&&v| v == 0.0).copied().unwrap();
        assert_eq!(tick_label(zero, &t), "0");
    }

    #[test]
    fn decimation_bounds_points_and_keeps_extremes() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let mut y: Vec<f64> = x.iter().map(|t| (t * 0.7).sin() + 0.01 * (t * 37.0).cos()).collect();
        y[12_345] = 9.0; // a one-sample spike (e.g. max q) must survive
        y[67_890] = -7.0;
        let segs = decimate(&x, &y, 2000);
        assert_eq!(segs.len(), 1);
        let pts = &segs[0];
        assert!(pts.len() <= 2000, "{} points", pts.len());
        assert!(pts.contains(&(x[12_345], 9.0)));
        assert!(pts.contains(&(x[67_890], -7.0)));
        assert_eq!(pts.first(), Some(&(x[0], y[0])));
        assert_eq!(pts.last(), Some(&(x[n - 1], y[n - 1])));
        assert!(pts.windows(2).all(|p| p[0].0 < p[1].0), "order kept");
    }

    #[test]
    fn decimation_breaks_at_nan_and_skips_empty() {
        let x = vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let y = vec![0.0, 1.0, f64::NAN, 3.0, 4.0, f64::NAN];
        let segs = decimate(&x, &y, 2000);
        assert_eq!(segs, vec![vec![(0.0, 0.0), (1.0, 1.0)], vec![(3.0, 3.0), (4.0, 4.0)]]);
        assert!(decimate(&[], &[], 2000).is_empty());
        assert!(decimate(&[f64::NAN], &[1.0], 2000).is_empty());
        // Long series with gaps: gaps survive decimation.
        let n = 50_000;
        let x: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let y: Vec<f64> = (0..n)
            .map(|k| if (20_000..20_010).contains(&k) { f64::NAN } else { (k as f64).sqrt() })
            .collect();
        let segs = decimate(&x, &y, 500);
        assert_eq!(segs.len(), 2);
        assert!(segs.iter().map(Vec::len).sum::<usize>() <= 500);
        assert!(segs[0].last().unwrap().0 < 20_000.0 && segs[1][0].0 >= 20_010.0);
    }

    fn sample_panel(series: Vec<Series>) -> Panel {
        let mut p = Panel::new("title & <stuff>", "time [s]", "q [Pa]");
        p.series = series;
        p
    }

    #[test]
    fn degenerate_series_render_well_formed_svg() {
        let panels = vec![
            sample_panel(vec![]),
            sample_panel(vec![Series::new(Some("const"), vec![0.0, 1.0, 2.0], vec![3.0; 3])]),
            sample_panel(vec![Series::new(Some("nan"), vec![f64::NAN; 4], vec![f64::NAN; 4])]),
            sample_panel(vec![Series::new(None, vec![1.0], vec![2.0])]),
            sample_panel(vec![Series::new(Some("mismatch"), vec![0.0, 1.0, 2.0], vec![1.0])]),
            sample_panel(vec![Series::new(
                Some("huge"),
                vec![0.0, 1.0],
                vec![-f64::MAX, f64::MAX],
            )]),
        ];
        let fig = Figure::new("degenerate", panels, 3);
        let svg = fig.to_svg_string();
        let n = check_well_formed(&svg).unwrap_or_else(|e| panic!("{e}\n{svg}"));
        assert!(n > 20);
        assert!(svg.contains("no data"));
        assert!(svg.contains("title &amp; &lt;stuff&gt;"));
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
    }

    #[test]
    fn svg_is_deterministic_and_has_limits_legend_and_bars() {
        let x: Vec<f64> = (0..500).map(|k| k as f64 * 0.5).collect();
        let y: Vec<f64> = x.iter().map(|t| 1500.0 * (t / 40.0).sin().abs()).collect();
        let mut p = sample_panel(vec![
            Series::new(Some("case 1"), x.clone(), y.clone()),
            Series::new(Some("case 2"), x.clone(), y.iter().map(|v| v * 0.8).collect())
                .with_style(LineStyle::thin("black", 0.3)),
        ]);
        p.limits.push(LimitLine::enforced(1600.0, "qα limit", "#d62728"));
        let mut h = Panel::new("hist", "Δa [m]", "count");
        h.bars = Some(Bars {
            edges: vec![0.0, 1.0, 2.0, 3.0],
            counts: vec![2.0, 5.0, 1.0],
            label: Some("runs".into()),
            color: "#1f77b4".into(),
        });
        let fig = Figure::new("fig", vec![p, h], 2);
        let a = fig.to_svg_string();
        let b = fig.clone().to_svg_string();
        assert_eq!(a, b);
        check_well_formed(&a).unwrap();
        assert!(a.contains("stroke-dasharray=\"8 4\""), "limit line is dashed");
        assert!(a.contains(">qα limit</text>"));
        assert!(a.contains(">case 2</text>"), "legend entry");
        assert_eq!(a.matches("<polyline").count(), 2);
        assert_eq!(a.matches("fill-opacity=\"0.8\" stroke=\"white\"").count(), 3, "3 bars");
        assert!(a.contains("font-family=\"sans-serif\""));
    }

    /// A dense scribble filling the box [x0, x1] × [y0, y1] (data units).
    fn blob(label: &str, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Series {
        let n = 60;
        let x = (0..=n).map(|k| x0 + (x1 - x0) * (k as f64 / n as f64)).collect();
        let y = (0..=n).map(|k| if k % 2 == 0 { y0 } else { y1 }).collect();
        Series::new(Some(label), x, y)
    }

    /// Cell size of the legend tests, px.
    const CELL: (f64, f64) = (480.0, 320.0);

    /// Whether any drawn segment of `panel` enters `rect` (pixel coordinates of `lay`).
    fn covers_data(panel: &Panel, lay: &PanelLayout, rect: &Rect) -> bool {
        panel.series.iter().any(|s| {
            decimate(&s.x, &s.y, panel.max_points_per_series).iter().any(|seg| {
                let px: Vec<(f64, f64)> =
                    seg.iter().map(|&(x, y)| (lay.axes.sx(x), lay.axes.sy(y))).collect();
                px.windows(2).any(|p| rect.hits_segment(p[0], p[1]))
            })
        })
    }

    /// Data in three corners: the legend lands in the fourth (bottom right), covering nothing.
    #[test]
    fn legend_goes_to_the_free_corner() {
        let mut p = Panel::new("three corners", "x", "y");
        p.series.push(blob("top left", (0.0, 3.5), (6.5, 10.0)));
        p.series.push(blob("top right", (6.5, 10.0), (6.5, 10.0)));
        p.series.push(blob("bottom left", (0.0, 3.5), (0.0, 3.5)));
        let lay = p.layout(CELL.0, CELL.1);
        let legend = lay.legend.expect("a legend");
        let plot = lay.plot;
        assert!(plot.contains(&legend), "inside the plot: {legend:?} in {plot:?}");
        assert!(legend.x > plot.x + plot.width / 2.0, "right half: {legend:?}");
        assert!(legend.y > plot.y + plot.height / 2.0, "bottom half: {legend:?}");
        assert!(!covers_data(&p, &lay, &legend), "the legend covers data");
        // The rendered legend box is that rectangle.
        let svg = Figure::new("", vec![p], 1).to_svg_string();
        check_well_formed(&svg).unwrap();
        assert!(svg.contains(&format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"white\" fill-opacity=\"0.85\"",
            px(legend.x),
            px(legend.y),
            px(legend.width),
            px(legend.height)
        )));
    }

    /// Data in all four corners: the legend goes right of the plot area, which narrows.
    #[test]
    fn legend_goes_outside_when_no_corner_is_free() {
        let mut p = Panel::new("four corners", "x", "y");
        p.series.push(blob("top left", (0.0, 3.5), (6.5, 10.0)));
        p.series.push(blob("top right", (6.5, 10.0), (6.5, 10.0)));
        p.series.push(blob("bottom left", (0.0, 3.5), (0.0, 3.5)));
        p.series.push(blob("bottom right", (6.5, 10.0), (0.0, 3.5)));
        let lay = p.layout(CELL.0, CELL.1);
        let legend = lay.legend.expect("a legend");
        assert!(legend.x >= lay.plot.right(), "outside the plot: {legend:?} vs {:?}", lay.plot);
        assert!(legend.right() <= CELL.0, "inside the cell: {legend:?}");
        let mut one_free = p.clone();
        one_free.series.pop();
        assert!(lay.plot.width < one_free.layout(CELL.0, CELL.1).plot.width, "plot narrowed");
        check_well_formed(&Figure::new("", vec![p], 1).to_svg_string()).unwrap();
    }

    /// Limit lines, event markers and their labels block corners too; a limit label avoids
    /// the marker labels.
    #[test]
    fn legend_avoids_limit_lines_and_markers() {
        let mut p = Panel::new("limits and markers", "time [s]", "q [kPa]");
        p.series.push(blob("flight", (0.0, 3.5), (0.0, 3.5)));
        p.series.push(Series::new(None, vec![10.0], vec![10.0])); // sets the ranges
        p.limits.push(LimitLine::enforced(9.6, "q limit 9.6 kPa", "#d62728"));
        let lay = p.layout(CELL.0, CELL.1);
        let legend = lay.legend.expect("a legend");
        // Top corners are crossed by the limit line: bottom right is the free corner.
        assert!(legend.y > lay.plot.y + lay.plot.height / 2.0, "{legend:?}");
        assert!(legend.x > lay.plot.x + lay.plot.width / 2.0, "{legend:?}");
        // A marker near the right edge blocks that corner as well: outside.
        p.markers.push(Marker { x: 9.5, label: "stage 0 cut-off".into(), color: "#555".into() });
        let lay = p.layout(CELL.0, CELL.1);
        assert!(lay.legend.unwrap().x >= lay.plot.right());
        // A marker at the left: its label and the limit label do not overlap.
        p.markers.push(Marker { x: 0.3, label: "guidance on".into(), color: "#555".into() });
        let lay = p.layout(CELL.0, CELL.1);
        let (_, limit_label) = lay.limit_labels[0].as_ref().unwrap();
        assert!(lay.marker_labels.iter().all(|m| !m.rect.intersects(&limit_label.rect)));
        assert!(lay.plot.contains(&limit_label.rect));
        check_well_formed(&Figure::new("", vec![p], 1).to_svg_string()).unwrap();
    }

    /// Markers at the same pixel share one label; a marker outside the x range is not drawn.
    #[test]
    fn nearby_markers_share_a_label() {
        let mut p = Panel::new("", "t", "y");
        p.series.push(Series::new(None, vec![0.0, 100.0], vec![0.0, 1.0]));
        for (x, label) in [(50.0, "stage 0 cut-off"), (50.0, "coast start"), (500.0, "late")] {
            p.markers.push(Marker { x, label: label.into(), color: "#555".into() });
        }
        let lay = p.layout(CELL.0, CELL.1);
        assert_eq!(lay.marker_lines.len(), 2);
        assert_eq!(lay.marker_labels.len(), 1);
        assert_eq!(lay.marker_labels[0].text, "stage 0 cut-off / coast start");
        let svg = Figure::new("", vec![p], 1).to_svg_string();
        check_well_formed(&svg).unwrap();
        assert!(svg.contains(">stage 0 cut-off / coast start</text>") && !svg.contains("late"));
    }

    #[test]
    fn segments_crossing_a_box_without_a_vertex_in_it_count() {
        let r = Rect { x: 10.0, y: 10.0, width: 10.0, height: 10.0 };
        assert!(r.hits_segment((0.0, 15.0), (30.0, 15.0)), "straight through");
        assert!(r.hits_segment((0.0, 0.0), (30.0, 30.0)), "diagonal");
        assert!(r.hits_segment((12.0, 12.0), (12.0, 12.0)), "a point inside");
        assert!(!r.hits_segment((0.0, 0.0), (30.0, 5.0)), "above");
        assert!(!r.hits_segment((0.0, 25.0), (5.0, 40.0)), "beside");
    }

    #[test]
    fn checker_rejects_malformed_documents() {
        assert!(check_well_formed("<svg><g></svg>").is_err());
        assert!(check_well_formed("<svg a=1/>").is_err());
        assert!(check_well_formed("<svg>a & b</svg>").is_err());
        assert!(check_well_formed("<svg/><svg/>").is_err());
        assert!(check_well_formed("<svg><text>ok &amp; fine</text></svg>").is_ok());
    }
}
