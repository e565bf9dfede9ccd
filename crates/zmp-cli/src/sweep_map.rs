//! The robustness map of `zmp sweep --plot`: one figure of the sweep over its first two swept
//! keys, each cell the mean over seeds (and over any further swept keys) of one column,
//! coloured on a viridis scale with the value written in it, and a colour bar. PNG or SVG by
//! the file's extension.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde_json::Value;
use zmp_scenario::sweep::{Grid, Row, row};

use crate::exit::Failure;
use crate::plots::register_font;

/// Size of the figure, px.
const SIZE: (u32, u32) = (1000, 760);

/// Viridis at 0, 1/4, 1/2, 3/4 and 1 (matplotlib's), interpolated linearly between.
const VIRIDIS: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];

/// The colour of `x` in `0..=1` (clamped).
fn viridis(x: f64) -> RGBColor {
    let x = x.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// What the map shows, checked before the sweep runs.
pub struct Map {
    /// The swept keys of the x and y axes, and their values as cells.
    axes: [(String, Vec<Value>); 2],
    /// The column averaged in each cell.
    figure: String,
}

impl Map {
    /// The map of `figure` (a column of `header` that is not an index, seed or swept key)
    /// over the first two keys of `grid`, to be written to `path` (`.png` or `.svg`).
    pub fn new(path: &Path, grid: &Grid, header: &[String], figure: &str) -> Result<Self, Failure> {
        extension(path)?;
        let [x, y, ..] = grid.settings.as_slice() else {
            return Err(Failure::Config(
                "--plot: a map needs two swept keys (two --set keys)".into(),
            ));
        };
        let keys = grid.keys();
        let figures: Vec<&String> = header
            .iter()
            .skip(2)
            .filter(|h| !keys.contains(h))
            .collect();
        if !figures.iter().any(|f| f.as_str() == figure) {
            let names: Vec<&str> = figures.iter().map(|f| f.as_str()).collect();
            return Err(Failure::Config(format!(
                "--plot-figure {figure}: not a column of the rows; one of: {}",
                names.join(", ")
            )));
        }
        let axis = |s: &zmp_scenario::sweep::Setting| {
            let values = s
                .values
                .iter()
                .map(|v| serde_json::to_value(v).unwrap_or(Value::Null))
                .collect();
            (s.key.clone(), values)
        };
        Ok(Self {
            axes: [axis(x), axis(y)],
            figure: figure.to_owned(),
        })
    }

    /// The mean of the figure in each cell, `[x][y]`, over `rows` (a `null` figure, no data,
    /// is left out; `true`/`false` count as 1/0).
    fn means(&self, rows: &[Row]) -> Vec<Vec<Option<f64>>> {
        let [(kx, vx), (ky, vy)] = &self.axes;
        let mut sums = vec![vec![(0.0, 0u32); vy.len()]; vx.len()];
        for r in rows {
            let at = |k: &str, vs: &[Value]| r.get(k).and_then(|v| vs.iter().position(|w| w == v));
            let value = match r.get(&self.figure) {
                Some(Value::Bool(b)) => Some(f64::from(u8::from(*b))),
                Some(v) => v.as_f64(),
                None => None,
            };
            if let (Some(i), Some(j), Some(v)) = (at(kx, vx), at(ky, vy), value) {
                sums[i][j].0 += v;
                sums[i][j].1 += 1;
            }
        }
        sums.into_iter()
            .map(|col| {
                col.into_iter()
                    .map(|(s, n)| (n > 0).then(|| s / f64::from(n)))
                    .collect()
            })
            .collect()
    }

    /// Draws the map of `rows` into the file `path` (the temporary file of the map's
    /// [`zmp_scenario::output::Pending`], renamed by the caller once drawn), the format by
    /// its extension.
    pub fn write(&self, path: &Path, rows: &[Row]) -> Result<(), Failure> {
        register_font();
        let ext = extension(path)?;
        let means = self.means(rows);
        let drawn = if ext == "svg" {
            let root = SVGBackend::new(path, SIZE).into_drawing_area();
            self.draw(&root, &means)
        } else {
            let root = BitMapBackend::new(path, SIZE).into_drawing_area();
            self.draw(&root, &means)
        };
        drawn.map_err(|e| Failure::Runtime(format!("{}: {e}", path.display())))
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        means: &[Vec<Option<f64>>],
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(plot_error)?;
        let [(kx, vx), (ky, vy)] = &self.axes;
        let (lo, hi) = means
            .iter()
            .flatten()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let span = if hi > lo { hi - lo } else { 1.0 };
        let (map, bar) = root.split_horizontally(SIZE.0 - 170);
        let label = |vs: &[Value]| {
            let vs = vs.to_vec();
            move |v: &f64| {
                let i = v.round();
                if (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < vs.len() {
                    row::cell(&vs[i as usize])
                } else {
                    String::new()
                }
            }
        };
        let (nx, ny) = (vx.len(), vy.len());
        let mut chart = ChartBuilder::on(&map)
            .caption(
                format!("{}: mean over seeds", self.figure),
                ("sans-serif", 22),
            )
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(nx)
            .y_labels(ny)
            .x_label_formatter(&label(vx))
            .y_label_formatter(&label(vy))
            .x_desc(kx.as_str())
            .y_desc(ky.as_str())
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(plot_error)?;
        let centre = Pos::new(HPos::Center, VPos::Center);
        for (i, col) in means.iter().enumerate() {
            for (j, m) in col.iter().enumerate() {
                let (x, y) = (i as f64, j as f64);
                let (fill, text) = match m {
                    Some(v) => (viridis((v - lo) / span), format!("{v:.3e}")),
                    None => (RGBColor(200, 200, 200), "no data".to_owned()),
                };
                chart
                    .draw_series([Rectangle::new(
                        [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                        fill.filled(),
                    )])
                    .map_err(plot_error)?;
                let ink = if m.is_some_and(|v| (v - lo) / span > 0.6) {
                    BLACK
                } else {
                    WHITE
                };
                let style = TextStyle::from(("sans-serif", 14).into_font())
                    .pos(centre)
                    .color(&ink);
                chart
                    .draw_series([Text::new(text, (x, y), style)])
                    .map_err(plot_error)?;
            }
        }
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(50)
            .margin_bottom(64)
            .margin_right(10)
            .y_label_area_size(100)
            .build_cartesian_2d(0.0..1.0, lo..lo + span)
            .map_err(plot_error)?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(6)
            .y_label_formatter(&|v| format!("{v:.2e}"))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        let steps = 64;
        scale
            .draw_series((0..steps).map(|k| {
                let a = lo + span * f64::from(k) / f64::from(steps);
                let b = lo + span * f64::from(k + 1) / f64::from(steps);
                Rectangle::new([(0.0, a), (1.0, b)], viridis((a - lo) / span).filled())
            }))
            .map_err(plot_error)?;
        root.present().map_err(plot_error)
    }
}

/// `png` or `svg`, from the map's file name.
fn extension(path: &Path) -> Result<&'static str, Failure> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok("svg"),
        Some(e) if e.eq_ignore_ascii_case("png") => Ok("png"),
        _ => Err(Failure::Config(format!(
            "--plot {}: the map is a .png or .svg file",
            path.display()
        ))),
    }
}

/// An error of plotters as text.
fn plot_error(e: impl std::fmt::Display) -> String {
    e.to_string()
}
