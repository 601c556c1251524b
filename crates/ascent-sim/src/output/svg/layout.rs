//! Panel geometry ([`PanelLayout`], from [`Panel::layout`]): the axes and their ranges, where
//! the labels of limit lines and event markers go, and where the legend goes.
//!
//! Placement rules (all in pixels of the panel's cell):
//! - **Axes.** The y axis fits the data and the limit lines; an axis whose data spans less than
//!   [`Panel::min_y_span`] gets that span about the data's midpoint (rounded to a tenth of the
//!   span), so that numerical noise is not stretched to the full height.
//! - **Event markers.** A vertical line per [`super::Marker`] inside the x range; markers
//!   closer than a label's height share one label (texts joined by " / "), written upwards
//!   along the first line of the group: at the top or the bottom of the plot area, left or
//!   right of the line, the first of those places that overlaps no other marker label and the
//!   fewest data segments.
//! - **Halos.** A label gets a white halo (legible over the grid) only where it covers no data,
//!   so that a label never hides data.
//! - **Limit labels.** Above or below their line, at its left or right end or beside a marker
//!   label: the first of those places that stays in the plot area, overlaps no marker label and
//!   no other limit label, and covers the fewest data segments.
//! - **Legend** ([`LegendPosition::Auto`]): the first corner (top right, top left, bottom right,
//!   bottom left) whose box, with a small clearance, touches no data segment, bar, limit line,
//!   marker line or label; when no corner is free, outside the plot area on the right (the plot
//!   narrows to make room).

use super::{
    AXIS_LABEL_PX, Margins, Panel, TICK_LABEL_PX, TICK_LEN_PX, Ticks, axis_ticks, data_extent,
    decimate, legend_entries, text_width, tick_label,
};
use super::{LEGEND_PX, LegendPosition};

/// Font size of event-marker labels, px (shrunk to [`MIN_LABEL_PX`] to fit the plot height).
const MARKER_LABEL_PX: f64 = 10.0;
/// Smallest font a marker label is shrunk to before it is truncated, px.
const MIN_LABEL_PX: f64 = 8.0;
/// Gap between the plot frame and a legend box, px.
const LEGEND_MARGIN_PX: f64 = 6.0;
/// Clearance around a legend box that data must not enter, px.
const LEGEND_CLEARANCE_PX: f64 = 2.0;
/// Largest share of the cell width an outside legend may take.
const MAX_OUTSIDE_LEGEND_SHARE: f64 = 0.45;
/// Right margin of the plot area without an outside legend, px.
const RIGHT_MARGIN_PX: f64 = 24.0;

/// An axis-aligned pixel rectangle (SVG coordinates: y grows downwards).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge, px.
    pub x: f64,
    /// Top edge, px.
    pub y: f64,
    /// Width, px.
    pub width: f64,
    /// Height, px.
    pub height: f64,
}

impl Rect {
    /// Right edge, px.
    pub fn right(&self) -> f64 {
        self.x + self.width
    }

    /// Bottom edge, px.
    pub fn bottom(&self) -> f64 {
        self.y + self.height
    }

    /// Whether the two rectangles share interior points.
    pub fn intersects(&self, other: &Rect) -> bool {
        self.x < other.right()
            && other.x < self.right()
            && self.y < other.bottom()
            && other.y < self.bottom()
    }

    /// Whether `other` lies inside this rectangle (edges included).
    pub fn contains(&self, other: &Rect) -> bool {
        other.x >= self.x
            && other.right() <= self.right()
            && other.y >= self.y
            && other.bottom() <= self.bottom()
    }

    /// The rectangle grown by `pad` on every side.
    fn padded(&self, pad: f64) -> Rect {
        Rect {
            x: self.x - pad,
            y: self.y - pad,
            width: self.width + 2.0 * pad,
            height: self.height + 2.0 * pad,
        }
    }

    /// Whether the segment a–b touches this rectangle (Liang–Barsky clipping).
    pub fn hits_segment(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for (p, q) in [
            (-dx, a.0 - self.x),
            (dx, self.right() - a.0),
            (-dy, a.1 - self.y),
            (dy, self.bottom() - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    if r > t1 {
                        return false;
                    }
                    t0 = t0.max(r);
                } else {
                    if r < t0 {
                        return false;
                    }
                    t1 = t1.min(r);
                }
            }
        }
        true
    }
}

/// The axes of a panel: plot area, ticks and the data → pixel maps.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Axes {
    /// Plot area.
    pub(super) plot: Rect,
    /// x ticks and range.
    pub(super) x_ticks: Ticks,
    pub(super) x0: f64,
    pub(super) x1: f64,
    /// y ticks and range.
    pub(super) y_ticks: Ticks,
    pub(super) y0: f64,
    pub(super) y1: f64,
    /// Whether the panel has any finite data.
    pub(super) has_data: bool,
}

impl Axes {
    /// Pixel abscissa of data `x`.
    pub(super) fn sx(&self, x: f64) -> f64 {
        self.plot.x + (x - self.x0) / (self.x1 - self.x0) * self.plot.width
    }

    /// Pixel ordinate of data `y`.
    pub(super) fn sy(&self, y: f64) -> f64 {
        self.plot.bottom() - (y - self.y0) / (self.y1 - self.y0) * self.plot.height
    }

    /// Whether data `y` lies within the y range.
    pub(super) fn y_in_range(&self, y: f64) -> bool {
        y.is_finite() && y >= self.y0.min(self.y1) && y <= self.y0.max(self.y1)
    }

    /// Whether data `x` lies within the x range.
    fn x_in_range(&self, x: f64) -> bool {
        x.is_finite() && x >= self.x0.min(self.x1) && x <= self.x0.max(self.x1)
    }
}

/// A placed text: SVG anchor point, size, orientation and the box it covers.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Label {
    /// Text.
    pub(super) text: String,
    /// Anchor point, px.
    pub(super) x: f64,
    pub(super) y: f64,
    /// Font size, px.
    pub(super) font_px: f64,
    /// `text-anchor="end"` instead of `start`.
    pub(super) anchor_end: bool,
    /// Written upwards (rotated −90° about the anchor).
    pub(super) vertical: bool,
    /// Drawn with a white halo (only where it covers no data, which the halo would hide).
    pub(super) halo: bool,
    /// SVG colour.
    pub(super) color: String,
    /// The box the text covers (estimated glyph extents).
    pub(super) rect: Rect,
}

/// Where a panel's parts go in its cell ([`Panel::layout`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PanelLayout {
    /// The plot area inside the axes frame, px.
    pub plot: Rect,
    /// The x axis range, data units.
    pub x_range: (f64, f64),
    /// The y axis range, data units.
    pub y_range: (f64, f64),
    /// The legend box (`None`: no legend); inside `plot` in a corner, or right of it.
    pub legend: Option<Rect>,
    pub(super) axes: Axes,
    /// Pixel abscissa and marker index of every marker line drawn.
    pub(super) marker_lines: Vec<(f64, usize)>,
    /// One label per group of nearby markers.
    pub(super) marker_labels: Vec<Label>,
    /// Per limit line: its pixel ordinate and label (`None`: outside the y range).
    pub(super) limit_labels: Vec<Option<(f64, Label)>>,
}

impl Panel {
    /// The panel's geometry in a cell of `width_px` × `height_px` whose top-left corner is at
    /// the origin (what [`super::Figure::to_svg_string`] draws, shifted to the cell).
    pub fn layout(&self, width_px: f64, height_px: f64) -> PanelLayout {
        layout_at(self, 0.0, 0.0, width_px, height_px)
    }
}

/// The axes of `panel` in the cell at (`ox`, `oy`) of `w` × `h`, leaving `reserve_right` px
/// free right of the plot area.
fn axes(panel: &Panel, ox: f64, oy: f64, w: f64, h: f64, reserve_right: f64) -> Axes {
    let extent = data_extent(panel);
    let (x_lo, x_hi, mut y_lo, mut y_hi) = extent.unwrap_or((0.0, 1.0, 0.0, 1.0));
    let min_span = panel.min_y_span;
    if extent.is_some() && min_span.is_finite() && min_span > 0.0 && y_hi - y_lo < min_span {
        // Centred on the data's midpoint rounded to a tenth of the span, so that noise about a
        // round value (a yaw of 1e-5° about 0) gets a symmetric axis about that value.
        let quantum = 0.1 * min_span;
        let mid = (0.5 * (y_lo + y_hi) / quantum).round() * quantum;
        y_lo = y_lo.min(mid - 0.5 * min_span);
        y_hi = y_hi.max(mid + 0.5 * min_span);
    }
    // Vertical layout first (fixed), so the y ticks can be fitted to the plot height.
    let top = oy + if panel.title.is_empty() { 12.0 } else { 30.0 };
    let bottom = oy + h - (TICK_LEN_PX + TICK_LABEL_PX + 8.0 + AXIS_LABEL_PX + 10.0);
    let plot_h = (bottom - top).max(10.0);
    // Bars stand on y = 0: no margin below them.
    let y_margins = Margins { low: panel.bars.is_none(), high: true };
    let (y_ticks, y0, y1) = axis_ticks(panel.y_range, y_lo, y_hi, plot_h, false, y_margins);
    let y_label_w = y_ticks
        .values
        .iter()
        .map(|&v| text_width(&tick_label(v, &y_ticks), TICK_LABEL_PX))
        .fold(0.0, f64::max);
    let left = ox + 8.0 + AXIS_LABEL_PX + 8.0 + y_label_w + TICK_LEN_PX + 4.0;
    let right = ox + w - RIGHT_MARGIN_PX.max(reserve_right);
    let plot_w = (right - left).max(10.0);
    let no_margin = Margins { low: false, high: false };
    let (x_ticks, x0, x1) = axis_ticks(panel.x_range, x_lo, x_hi, plot_w, true, no_margin);
    Axes {
        plot: Rect { x: left, y: top, width: plot_w, height: plot_h },
        x_ticks,
        x0,
        x1,
        y_ticks,
        y0,
        y1,
        has_data: extent.is_some(),
    }
}

/// The data as pixel polylines (decimated as drawn; one point: a dot).
fn pixel_polylines(panel: &Panel, axes: &Axes) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    for series in &panel.series {
        for segment in decimate(&series.x, &series.y, panel.max_points_per_series) {
            out.push(segment.iter().map(|&(x, y)| (axes.sx(x), axes.sy(y))).collect());
        }
    }
    out
}

/// Whether `rect` touches any of the pixel polylines.
fn hits_polylines(rect: &Rect, polylines: &[Vec<(f64, f64)>]) -> bool {
    count_hits(rect, polylines) > 0
}

/// Number of polyline segments (or lone points) touching `rect`.
fn count_hits(rect: &Rect, polylines: &[Vec<(f64, f64)>]) -> usize {
    let mut n = 0;
    for line in polylines {
        if line.len() == 1 {
            n += usize::from(rect.hits_segment(line[0], line[0]));
        }
        n += line.windows(2).filter(|p| rect.hits_segment(p[0], p[1])).count();
    }
    n
}

/// The box of a horizontal text with baseline at `y` starting (or ending) at `x`.
fn text_rect(text: &str, x: f64, y: f64, font_px: f64, anchor_end: bool) -> Rect {
    let width = text_width(text, font_px);
    let x0 = if anchor_end { x - width } else { x };
    Rect { x: x0, y: y - 0.8 * font_px, width, height: 1.05 * font_px }
}

/// Marker lines inside the x range and one label per group of nearby markers (module doc).
fn place_markers(
    panel: &Panel,
    axes: &Axes,
    polylines: &[Vec<(f64, f64)>],
) -> (Vec<(f64, usize)>, Vec<Label>) {
    let mut lines: Vec<(f64, usize)> = panel
        .markers
        .iter()
        .enumerate()
        .filter(|(_, m)| axes.x_in_range(m.x))
        .map(|(k, m)| (axes.sx(m.x), k))
        .collect();
    lines.sort_by(|a, b| a.0.total_cmp(&b.0));
    let plot = axes.plot;
    let max_len = (plot.height - 8.0).max(10.0);
    let mut labels: Vec<Label> = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        let first = lines[k].0;
        let mut texts: Vec<&str> = Vec::new();
        let mut j = k;
        while j < lines.len() && lines[j].0 - first < MARKER_LABEL_PX + 3.0 {
            let text = panel.markers[lines[j].1].label.as_str();
            if !text.is_empty() && !texts.contains(&text) {
                texts.push(text);
            }
            j += 1;
        }
        if !texts.is_empty() {
            let joined = texts.join(" / ");
            let natural = text_width(&joined, MARKER_LABEL_PX);
            let font = if natural <= max_len {
                MARKER_LABEL_PX
            } else {
                (MARKER_LABEL_PX * max_len / natural).max(MIN_LABEL_PX)
            };
            let text = truncate_to(&joined, font, max_len);
            let len = text_width(&text, font);
            // Glyphs lie left of the baseline (the text runs upwards): left of the line the
            // baseline is 4 px from it, right of the line 4 px plus the glyph height.
            let sides = [first - 4.0, first + 4.0 + 0.8 * font];
            let mut best: Option<(usize, Label)> = None;
            for (at_top, base_x) in
                [(true, sides[0]), (true, sides[1]), (false, sides[0]), (false, sides[1])]
            {
                let y0 = if at_top { plot.y + 4.0 } else { plot.bottom() - 4.0 - len };
                let rect = Rect { x: base_x - 0.8 * font, y: y0, width: 1.05 * font, height: len };
                let blocked =
                    !plot.contains(&rect) || labels.iter().any(|l| l.rect.intersects(&rect));
                let hits = count_hits(&rect, polylines);
                let score = usize::from(blocked) * 1_000_000 + hits;
                if best.as_ref().is_none_or(|(s, _)| score < *s) {
                    let label = Label {
                        text: text.clone(),
                        x: base_x,
                        // From the top the text ends at the anchor, from the bottom it starts there.
                        y: if at_top { plot.y + 4.0 } else { plot.bottom() - 4.0 },
                        font_px: font,
                        anchor_end: at_top,
                        vertical: true,
                        halo: hits == 0,
                        color: panel.markers[lines[k].1].color.clone(),
                        rect,
                    };
                    best = Some((score, label));
                }
            }
            labels.extend(best.map(|(_, l)| l));
        }
        k = j;
    }
    (lines, labels)
}

/// `text` cut (with "…") so that it is at most `max_px` long at `font_px`.
fn truncate_to(text: &str, font_px: f64, max_px: f64) -> String {
    if text_width(text, font_px) <= max_px {
        return text.to_owned();
    }
    let n = ((max_px / text_width("x", font_px)).floor() as usize).saturating_sub(1).max(1);
    let mut out: String = text.chars().take(n).collect();
    out.push('…');
    out
}

/// Labels of the limit lines (module doc), avoiding the marker labels and each other.
fn place_limit_labels(
    panel: &Panel,
    axes: &Axes,
    polylines: &[Vec<(f64, f64)>],
    marker_labels: &[Label],
) -> Vec<Option<(f64, Label)>> {
    let plot = axes.plot;
    let mut placed: Vec<Option<(f64, Label)>> = Vec::new();
    for limit in &panel.limits {
        if !axes.y_in_range(limit.y) {
            placed.push(None);
            continue;
        }
        let y = axes.sy(limit.y);
        let room = (plot.width - 12.0).max(10.0);
        let natural = text_width(&limit.label, TICK_LABEL_PX);
        let font = if natural <= room {
            TICK_LABEL_PX
        } else {
            (TICK_LABEL_PX * room / natural).max(MIN_LABEL_PX)
        };
        let above = y - 4.0;
        let below = y + font + 2.0;
        // The ends of the line first, then beside each marker label.
        let mut ends = vec![(plot.x + 6.0, false), (plot.right() - 6.0, true)];
        for m in marker_labels {
            ends.push((m.rect.right() + 4.0, false));
            ends.push((m.rect.x - 4.0, true));
        }
        let candidates: Vec<(f64, f64, bool)> = [above, below]
            .into_iter()
            .flat_map(|baseline| ends.iter().map(move |&(x, end)| (x, baseline, end)))
            .collect();
        let mut best: Option<(usize, Label)> = None;
        for (x, baseline, anchor_end) in candidates {
            let rect = text_rect(&limit.label, x, baseline, font, anchor_end);
            let blocked = !plot.contains(&rect)
                || marker_labels.iter().any(|m| m.rect.intersects(&rect))
                || placed.iter().flatten().any(|(_, l)| l.rect.intersects(&rect));
            let hits = count_hits(&rect, polylines);
            let score = usize::from(blocked) * 1_000_000 + hits;
            if best.as_ref().is_none_or(|(s, _)| score < *s) {
                let label = Label {
                    text: limit.label.clone(),
                    x,
                    y: baseline,
                    font_px: font,
                    anchor_end,
                    vertical: false,
                    halo: hits == 0,
                    color: limit.color.clone(),
                    rect,
                };
                best = Some((score, label));
            }
        }
        placed.push(best.map(|(_, l)| (y, l)));
    }
    placed
}

/// Size of the legend box of `panel` (`None`: no legend).
fn legend_size(panel: &Panel) -> Option<(f64, f64)> {
    if panel.legend == LegendPosition::Hidden {
        return None;
    }
    let entries = legend_entries(panel);
    if entries.is_empty() {
        return None;
    }
    let row_h = LEGEND_PX + 5.0;
    let text_w = entries.iter().map(|(l, _)| text_width(l, LEGEND_PX)).fold(0.0, f64::max);
    Some((8.0 + 20.0 + 6.0 + text_w + 8.0, 6.0 + row_h * entries.len() as f64 + 2.0))
}

/// The layout of `panel` in the cell at (`ox`, `oy`) of `w` × `h` (module doc).
pub(super) fn layout_at(panel: &Panel, ox: f64, oy: f64, w: f64, h: f64) -> PanelLayout {
    let build = |reserve_right: f64| {
        let axes = axes(panel, ox, oy, w, h, reserve_right);
        let polylines = pixel_polylines(panel, &axes);
        let (marker_lines, marker_labels) = place_markers(panel, &axes, &polylines);
        let limit_labels = place_limit_labels(panel, &axes, &polylines, &marker_labels);
        (axes, polylines, marker_lines, marker_labels, limit_labels)
    };
    let (mut axes, polylines, mut marker_lines, mut marker_labels, mut limit_labels) = build(0.0);
    let mut legend = None;
    if let Some((box_w, box_h)) = legend_size(panel) {
        let plot = axes.plot;
        let m = LEGEND_MARGIN_PX;
        let corner = |right: bool, bottom: bool| Rect {
            x: if right { plot.right() - m - box_w } else { plot.x + m },
            y: if bottom { plot.bottom() - m - box_h } else { plot.y + m },
            width: box_w,
            height: box_h,
        };
        let top_right = corner(true, false);
        let top_left = corner(false, false);
        let bottom_right = corner(true, true);
        let bottom_left = corner(false, true);
        match panel.legend {
            LegendPosition::TopRight | LegendPosition::Hidden => legend = Some(top_right),
            LegendPosition::TopLeft => legend = Some(top_left),
            LegendPosition::BottomRight => legend = Some(bottom_right),
            LegendPosition::BottomLeft => legend = Some(bottom_left),
            LegendPosition::Auto => {
                let free = |r: &Rect| {
                    let probe = r.padded(LEGEND_CLEARANCE_PX);
                    plot.contains(r)
                        && !hits_polylines(&probe, &polylines)
                        && !occupied_by_bars(panel, &axes, &probe)
                        && !marker_lines
                            .iter()
                            .any(|&(x, _)| probe.hits_segment((x, plot.y), (x, plot.bottom())))
                        && !marker_labels.iter().any(|l| l.rect.intersects(&probe))
                        && !limit_labels.iter().flatten().any(|(y, l)| {
                            l.rect.intersects(&probe)
                                || probe.hits_segment((plot.x, *y), (plot.right(), *y))
                        })
                };
                legend = [top_right, top_left, bottom_right, bottom_left].into_iter().find(free);
                if legend.is_none() {
                    let reserve = (box_w + 2.0 * m).min(MAX_OUTSIDE_LEGEND_SHARE * w);
                    (axes, _, marker_lines, marker_labels, limit_labels) = build(reserve);
                    legend = Some(Rect {
                        x: axes.plot.right() + m,
                        y: axes.plot.y,
                        width: box_w.min(reserve - m),
                        height: box_h,
                    });
                }
            }
        }
    }
    PanelLayout {
        plot: axes.plot,
        x_range: (axes.x0, axes.x1),
        y_range: (axes.y0, axes.y1),
        legend,
        axes,
        marker_lines,
        marker_labels,
        limit_labels,
    }
}

/// Whether a histogram bar of `panel` touches `rect`.
fn occupied_by_bars(panel: &Panel, axes: &Axes, rect: &Rect) -> bool {
    let Some(bars) = &panel.bars else { return false };
    bars.counts.iter().enumerate().any(|(k, &c)| {
        let (Some(&e0), Some(&e1)) = (bars.edges.get(k), bars.edges.get(k + 1)) else {
            return false;
        };
        if !(e0.is_finite() && e1.is_finite() && c.is_finite()) || c == 0.0 {
            return false;
        }
        let (xa, xb) = (axes.sx(e0.min(e1)), axes.sx(e0.max(e1)));
        let (ya, yb) = (axes.sy(c.max(0.0)), axes.sy(c.min(0.0)));
        Rect { x: xa, y: ya, width: xb - xa, height: yb - ya }.intersects(rect)
    })
}
