//! The drawing of one figure, whatever it shows: a title, panels of lines against time
//! stacked over one time axis, each with its legend in a column beside the data (never over
//! it), and a caption line (scenario · seed · version) at the bottom.
//!
//! Order of drawing in a panel: shaded bands, measured lines, levels, references (dashed,
//! so on top of the noisy measurements they are compared with), markers with their labels.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Width of the legend column, px.
const LEGEND_WIDTH: u32 = 300;
/// Height of the title strip and of the caption strip, px.
const TITLE_HEIGHT: u32 = 34;
const CAPTION_HEIGHT: u32 = 26;

/// How a line is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// A noisy secondary quantity (an estimate beside the truth): lighter, drawn first.
    Faint,
    /// A measured or simulated quantity: solid, drawn first.
    Measured,
    /// A reference or command: dashed, thicker, drawn on top of the measured lines.
    Reference,
    /// A level such as a sole edge: solid, drawn between the two.
    Level,
    /// A margin or derived level: dotted.
    Dotted,
}

impl Stroke {
    /// The order of drawing (lowest first): faint, measured, levels, dotted, references.
    fn layer(self) -> u8 {
        match self {
            Self::Faint => 0,
            Self::Measured => 1,
            Self::Level => 2,
            Self::Dotted => 3,
            Self::Reference => 4,
        }
    }
}

/// One line of a panel, in the panel's units.
pub struct Line {
    /// Its legend entry (empty: none).
    pub label: String,
    /// `(time in s, value in the panel's unit)`.
    pub points: Vec<(f64, f64)>,
    /// Its colour.
    pub color: RGBColor,
    /// How it is stroked, and so when it is drawn.
    pub stroke: Stroke,
}

impl Line {
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        stroke: Stroke,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            stroke,
        }
    }

    /// A horizontal line at `y` over `0..t_end`.
    pub fn level(
        label: impl Into<String>,
        y: f64,
        t_end: f64,
        color: RGBColor,
        stroke: Stroke,
    ) -> Self {
        Self::new(label, vec![(0.0, y), (t_end, y)], color, stroke)
    }
}

/// A shaded region: a time window (`Band::Time`) or a range of values (`Band::Values`).
pub enum Band {
    /// From `t0` to `t1` (s), over the whole panel height.
    Time { t0: f64, t1: f64 },
    /// From `lo` to `hi` in the panel's units, over the whole time axis (infinite ends are
    /// clipped to the panel).
    Values { lo: f64, hi: f64 },
}

/// A shaded region with its colour and legend (`None`: no legend entry).
pub struct Shade {
    /// What is shaded.
    pub band: Band,
    /// Its colour, translucent.
    pub color: RGBAColor,
    /// Its legend entry.
    pub label: Option<String>,
}

/// A vertical marker at `t` (s) labelled at the top of the panel.
pub struct Marker {
    /// Its time, s.
    pub t: f64,
    /// The text at the top of the panel (a tap's point, a fault's kind and sensor).
    pub label: String,
}

/// One panel: lines against time with a y label.
#[derive(Default)]
pub struct Panel {
    /// The y axis' label, with its unit.
    pub y_label: String,
    /// The lines (drawn in the order of their strokes' layers).
    pub lines: Vec<Line>,
    /// Shaded bands, under the lines.
    pub shades: Vec<Shade>,
    /// Vertical markers, over the lines.
    pub markers: Vec<Marker>,
    /// The legend entry of the markers (`None`: none).
    pub marker_legend: Option<String>,
    /// Values the y range must include besides the lines' (e.g. room outside the sole).
    pub include: Vec<f64>,
    /// Extra legend lines of text (numbers the figure reports).
    pub notes: Vec<String>,
}

/// A figure: a title and its panels, sharing the time axis `0..t_end` (s).
pub struct Plot {
    /// The title (the paper's figure number and caption for its figures).
    pub title: String,
    /// The panels, top to bottom; the last one has the time axis' label.
    pub panels: Vec<Panel>,
    /// The end of the time axis, s.
    pub t_end: f64,
}

/// The colour of a marker (taps, fault starts).
pub const MARKER: RGBColor = RGBColor(230, 110, 0);

/// The style of `line`: 2 px wide, but 1 px for a jagged line (more than 5% of its points
/// are local extrema: noise), whose sharp reversals the bitmap backend would draw with
/// miter spikes far outside the data; a faint line is lighter.
fn style(line: &Line) -> ShapeStyle {
    let turns = line
        .points
        .windows(3)
        .filter(|w| (w[1].1 - w[0].1) * (w[2].1 - w[1].1) < 0.0)
        .count();
    let jagged = turns * 20 > line.points.len();
    let width = if jagged || line.stroke == Stroke::Faint {
        1
    } else {
        2
    };
    let color = if line.stroke == Stroke::Faint {
        line.color.mix(0.4)
    } else {
        line.color.to_rgba()
    };
    color.stroke_width(width)
}

/// Dash and gap lengths of a stroke, px (`None`: solid).
fn dashes(stroke: Stroke) -> Option<(u32, u32)> {
    match stroke {
        Stroke::Reference => Some((9, 6)),
        Stroke::Dotted => Some((2, 5)),
        Stroke::Faint | Stroke::Measured | Stroke::Level => None,
    }
}

fn y_range(panel: &Panel) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let values = panel
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1))
        .chain(panel.include.iter().copied());
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08)
        .max(hi.abs().max(lo.abs()) * 0.05)
        .max(1e-9);
    (lo - pad, hi + pad)
}

type Err = String;

fn e<E: std::fmt::Display>(x: E) -> Err {
    x.to_string()
}

/// Draws `plot` on `root` with `caption` at the bottom.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &Plot,
    caption: &str,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(e)?;
    let (width, height) = root.dim_in_pixel();
    let (title, rest) = root.split_vertically(TITLE_HEIGHT);
    let (body, foot) = rest.split_vertically(height - TITLE_HEIGHT - CAPTION_HEIGHT);
    title
        .draw(&Text::new(
            plot.title.clone(),
            (i32::try_from(width / 2).unwrap_or(0), 8),
            ("sans-serif", 21)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(e)?;
    foot.draw(&Text::new(
        caption.to_owned(),
        (12, 5),
        ("sans-serif", 14).into_font().color(&RGBColor(90, 90, 90)),
    ))
    .map_err(e)?;
    let (data, legend) = body.split_horizontally(width - LEGEND_WIDTH);
    let n = plot.panels.len().max(1);
    let data_areas = data.split_evenly((n, 1));
    let legend_areas = legend.split_evenly((n, 1));
    for (i, (panel, (area, legend))) in plot
        .panels
        .iter()
        .zip(data_areas.iter().zip(&legend_areas))
        .enumerate()
    {
        let last = i + 1 == n;
        draw_panel(area, panel, plot.t_end, last)?;
        draw_legend(legend, panel)?;
    }
    root.present().map_err(e)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    t_end: f64,
    last: bool,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = y_range(panel);
    let mut chart = ChartBuilder::on(area)
        .margin_left(8)
        .margin_right(12)
        .margin_top(6)
        .margin_bottom(4)
        .x_label_area_size(if last { 40 } else { 22 })
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..t_end, lo..hi)
        .map_err(e)?;
    let decimals = y_decimals(hi - lo);
    let y_format = move |v: &f64| tick_label(*v, decimals);
    let t_decimals = y_decimals(t_end);
    let x_format = move |v: &f64| tick_label(*v, t_decimals);
    let mut mesh = chart.configure_mesh();
    mesh.y_desc(panel.y_label.as_str())
        .y_label_formatter(&y_format)
        .x_label_formatter(&x_format)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215));
    if last {
        mesh.x_desc("time [s]");
    }
    mesh.draw().map_err(e)?;
    for shade in &panel.shades {
        let rect = match shade.band {
            Band::Time { t0, t1 } => [(t0.max(0.0), lo), (t1.min(t_end), hi)],
            Band::Values { lo: a, hi: b } => [(0.0, a.max(lo)), (t_end, b.min(hi))],
        };
        if rect[0].0 < rect[1].0 && rect[0].1 < rect[1].1 {
            chart
                .draw_series(std::iter::once(Rectangle::new(rect, shade.color.filled())))
                .map_err(e)?;
        }
    }
    let mut lines: Vec<&Line> = panel.lines.iter().collect();
    lines.sort_by_key(|l| l.stroke.layer());
    // Time per pixel of the plotting area, for dashes measured along the time axis.
    let px = t_end / f64::from(chart.plotting_area().dim_in_pixel().0.max(1));
    {
        for line in lines {
            let pts: Vec<(f64, f64)> = line
                .points
                .iter()
                .copied()
                .filter(|p| p.1.is_finite())
                .collect();
            let s = style(line);
            match dashes(line.stroke) {
                None => chart.draw_series(LineSeries::new(pts, s)).map(drop),
                // A vertical line (a marker-like level) is dashed along its length.
                Some((dash, gap)) if pts.len() == 2 && pts[0].0 == pts[1].0 => chart
                    .draw_series(DashedLineSeries::new(pts, dash, gap, s))
                    .map(drop),
                Some((dash, gap)) => {
                    let on = f64::from(dash) * px;
                    let period = f64::from(dash + gap) * px;
                    chart
                        .draw_series(
                            dash_by_time(&pts, on, period)
                                .into_iter()
                                .map(|seg| PathElement::new(seg, s)),
                        )
                        .map(drop)
                }
            }
            .map_err(e)?;
        }
    }
    for (k, m) in panel.markers.iter().enumerate() {
        if !(0.0..=t_end).contains(&m.t) {
            continue;
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(m.t, lo), (m.t, hi)],
                MARKER.mix(0.8).stroke_width(1),
            )))
            .map_err(e)?;
        let (x, y) = chart.backend_coord(&(m.t, hi));
        // Labels alternate between two rows when they would crowd each other.
        let row = i32::from(crowded(&panel.markers, k, t_end) && k % 2 == 1);
        area.draw(&Text::new(
            m.label.clone(),
            (x + 3 - area_x(area), y + 3 + 16 * row - area_y(area)),
            ("sans-serif", 16).into_font().color(&MARKER),
        ))
        .map_err(e)?;
    }
    Ok(())
}

/// The pieces of the line through `pts` where `t mod period < on` (s): dashes measured
/// along the time axis, so that a noisy reference still shows its gaps (dashes measured
/// along the path would shrink to nothing where the line zig-zags).
fn dash_by_time(pts: &[(f64, f64)], on: f64, period: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let is_on = |t: f64| t.rem_euclid(period) < on;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if cur.is_empty() && is_on(a.0) {
            cur.push(a);
        }
        // The phase boundaries strictly between a and b, in time order.
        let mut t = (a.0 / period).floor() * period;
        while t < b.0 {
            for edge in [t + on, t + period] {
                if edge > a.0 && edge < b.0 {
                    let y = a.1 + (b.1 - a.1) * (edge - a.0) / (b.0 - a.0);
                    if cur.is_empty() {
                        cur.push((edge, y));
                    } else {
                        cur.push((edge, y));
                        out.push(std::mem::take(&mut cur));
                    }
                }
            }
            t += period;
        }
        if !cur.is_empty() {
            cur.push(b);
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Decimals of the tick labels for a range of `span`: one more than the tick step needs.
fn y_decimals(span: f64) -> usize {
    let d = 1.0 - span.abs().max(1e-12).log10().floor();
    // Clamped to 0..=6, so the cast is exact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let d = d.clamp(0.0, 6.0) as usize;
    d
}

/// `v` with at most `decimals` decimals (trailing zeros dropped), never `-0`.
fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    };
    if s == "-0" { "0".to_owned() } else { s }
}

/// Whether marker `k`'s label is within 5% of the time axis of its neighbour's.
fn crowded(markers: &[Marker], k: usize, t_end: f64) -> bool {
    let near = |j: usize| (markers[j].t - markers[k].t).abs() < 0.05 * t_end;
    (k > 0 && near(k - 1)) || (k + 1 < markers.len() && near(k + 1))
}

fn area_x<DB: DrawingBackend>(a: &DrawingArea<DB, Shift>) -> i32 {
    a.get_base_pixel().0
}

fn area_y<DB: DrawingBackend>(a: &DrawingArea<DB, Shift>) -> i32 {
    a.get_base_pixel().1
}

fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let font = ("sans-serif", 14).into_font().color(&BLACK);
    let mut y = 10;
    let row = 20;
    for line in panel.lines.iter().filter(|l| !l.label.is_empty()) {
        let s = style(line).stroke_width(2);
        let pts = vec![(6, y + 7), (40, y + 7)];
        match dashes(line.stroke) {
            None => area.draw(&PathElement::new(pts, s)),
            Some((dash, gap)) => area.draw(&DashedPathElement::new(pts, dash, gap, s)),
        }
        .map_err(e)?;
        area.draw(&Text::new(line.label.clone(), (48, y), font.clone()))
            .map_err(e)?;
        y += row;
    }
    for shade in &panel.shades {
        if let Some(label) = &shade.label {
            area.draw(&Rectangle::new(
                [(6, y + 1), (40, y + 13)],
                shade.color.filled(),
            ))
            .map_err(e)?;
            area.draw(&Text::new(label.clone(), (48, y), font.clone()))
                .map_err(e)?;
            y += row;
        }
    }
    if let (false, Some(label)) = (panel.markers.is_empty(), &panel.marker_legend) {
        area.draw(&PathElement::new(
            vec![(23, y), (23, y + 14)],
            MARKER.stroke_width(2),
        ))
        .map_err(e)?;
        area.draw(&Text::new(label.clone(), (48, y), font.clone()))
            .map_err(e)?;
        y += row;
    }
    for note in &panel.notes {
        area.draw(&Text::new(
            note.clone(),
            (6, y),
            font.clone().color(&RGBColor(60, 60, 60)),
        ))
        .map_err(e)?;
        y += row - 2;
    }
    Ok(())
}
