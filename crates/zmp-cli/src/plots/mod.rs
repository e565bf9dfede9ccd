//! The figures a scenario declares (`[scenario] figures`, zmp-scenario's `figures`), as PNG
//! and SVG, drawn by plotters with an embedded font (DejaVu Sans, `assets/`), so no
//! fontconfig or system font is needed. `zmp run --plots` draws them from the run's samples
//! in memory and `zmp plot` from the log (the list from its metadata, the scenario from its
//! attachment): the same figures from the same ticks.
//!
//! `chart` draws any figure (panels, legends beside the data, the caption); `paper` builds
//! the paper's Figs. 4 and 9–13, `extra` the figures beyond it.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use serde_json::Value;
use zmp_scenario::Scenario;
use zmp_scenario::figures::Figure;
use zmp_scenario::log::Series;
use zmp_sim::signals::SignalId;

use crate::exit::Failure;

mod chart;
mod extra;
mod paper;

use chart::Plot;

/// The most points of a line: a figure is under 1000 px wide, so 8192 points draw every
/// pixel column several times. `zmp run` keeps this many samples; a log read back is
/// thinned to the same ticks (every `ceil(ticks / MAX_POINTS)`-th from the first).
pub const MAX_POINTS: usize = 8192;

/// Size of every figure, px.
const SIZE: (u32, u32) = (1100, 600);
/// Size of a figure of two panels, px.
const SIZE_TWO: (u32, u32) = (1100, 780);

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The tab10 palette: enough distinct colours for the 2 × 6 lines of a 6-joint leg's angle
/// figure before one repeats (2 × 6 > 10: the last two share with the first two).
const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A darker shade of `c` for its reference line (dashed, on top of the measured one).
fn darker(c: RGBColor) -> RGBColor {
    let d = |v: u8| (f64::from(v) * 0.55) as u8;
    RGBColor(d(c.0), d(c.1), d(c.2))
}

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in; a failure here would be a corrupt build.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// What the figures are drawn from.
pub struct Input<'a> {
    /// The run's series (from memory or the log).
    pub series: &'a Series,
    /// The scenario that ran (its references, taps, faults, settings).
    pub scenario: &'a Scenario,
    /// The figures to draw.
    pub figures: &'a [Figure],
}

/// The series thinned to at most [`MAX_POINTS`] ticks, with what every figure needs.
struct Ctx<'a> {
    s: &'a Series,
    scenario: &'a Scenario,
    /// Indices of the ticks drawn.
    ticks: Vec<usize>,
    t_end: f64,
}

impl<'a> Ctx<'a> {
    fn new(s: &'a Series, scenario: &'a Scenario) -> Self {
        let n = s.time.len();
        let stride = n.div_ceil(MAX_POINTS).max(1);
        Self {
            s,
            scenario,
            ticks: (0..n).step_by(stride).collect(),
            t_end: s.time.last().copied().unwrap_or(1.0).max(1e-3),
        }
    }

    /// The drawn times, s.
    fn times(&self) -> impl Iterator<Item = f64> + '_ {
        self.ticks.iter().map(|&i| self.s.time[i])
    }

    /// Signal `id` (joint or corner `index`) times `scale` against time; an error names a
    /// signal the series lacks.
    fn line(&self, id: SignalId, index: usize, scale: f64) -> Result<Vec<(f64, f64)>, Failure> {
        let col = self.s.col(id, index).map_err(Failure::from)?;
        Ok(self
            .ticks
            .iter()
            .filter(|&&i| i < col.len())
            .map(|&i| (self.s.time[i], col[i] * scale))
            .collect())
    }

    /// A metadata value as a number.
    fn meta(&self, key: &str) -> Option<f64> {
        self.s.metadata.get(key).and_then(|v| v.parse().ok())
    }

    /// The sole's heel and toe edges, m (the model's, from the metadata).
    fn sole(&self) -> Result<(f64, f64), Failure> {
        match (self.meta("sole_heel"), self.meta("sole_toe")) {
            (Some(h), Some(t)) => Ok((h, t)),
            _ => Err(Failure::Runtime(
                "the run's metadata has no sole edges (`sole_heel`, `sole_toe`)".into(),
            )),
        }
    }

    /// The events of kind `kind`, as `(time, message)`.
    fn events(&self, kind: &str) -> impl Iterator<Item = (f64, &Value)> + '_ {
        let kind = kind.to_owned();
        self.s
            .events
            .iter()
            .filter(move |(_, v)| v.get("kind").and_then(Value::as_str) == Some(kind.as_str()))
            .map(|(t, v)| (*t, v))
    }

    /// `scenario · seed · zmp version` for the caption.
    fn caption(&self) -> String {
        let m = |k: &str| self.s.metadata.get(k).map_or("?", String::as_str);
        let mut c = format!(
            "{} · seed {} · zmp {}",
            m("scenario"),
            m("seed"),
            m("zmp_version")
        );
        if let Some(rev) = self.s.metadata.get("git_revision") {
            c.push_str(&format!(" ({})", &rev[..rev.len().min(12)]));
        }
        if self.s.truncated.is_some() {
            c.push_str(" · log truncated");
        }
        let lost = self.s.losses.caption();
        if !lost.is_empty() {
            c.push_str(&format!(" · log damaged: {lost}"));
        }
        c
    }
}

/// The plot of `figure`.
fn build(figure: Figure, ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    match figure {
        Figure::Fig4 => paper::fig4(ctx),
        Figure::Fig9 => paper::fig9(ctx),
        Figure::Fig10 => paper::fig10(ctx),
        Figure::Fig11 => paper::fig11(ctx),
        Figure::Fig12 => paper::fig12(ctx),
        Figure::Fig13 => paper::fig13(ctx),
        Figure::Torques => extra::torques(ctx),
        Figure::Com => extra::com(ctx),
        Figure::CornerForces => extra::corner_forces(ctx),
    }
}

/// Writes each figure of `input` as `<stem>.png` and `<stem>.svg` into `dir` (the stems
/// are zmp-scenario's [`Figure::file_stem`]); returns the PNG paths.
pub fn write_all(input: &Input<'_>, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    register_font();
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::Runtime(format!("{}: {e}", dir.display())))?;
    let ctx = Ctx::new(input.series, input.scenario);
    let caption = ctx.caption();
    let mut out = Vec::new();
    for &figure in input.figures {
        let plot = build(figure, &ctx)?;
        let size = if plot.panels.len() > 1 {
            SIZE_TWO
        } else {
            SIZE
        };
        let stem = figure.file_stem();
        let png = dir.join(format!("{stem}.png"));
        let svg = dir.join(format!("{stem}.svg"));
        let fail = |e: String| Failure::Runtime(format!("plot {stem}: {e}"));
        chart::draw(
            &BitMapBackend::new(&png, size).into_drawing_area(),
            &plot,
            &caption,
        )
        .map_err(fail)?;
        chart::draw(
            &SVGBackend::new(&svg, size).into_drawing_area(),
            &plot,
            &caption,
        )
        .map_err(fail)?;
        out.push(png);
    }
    Ok(out)
}
