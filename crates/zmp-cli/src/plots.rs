//! The paper's figures as PNG and SVG, drawn by plotters with an embedded font (DejaVu Sans,
//! `assets/`), so no fontconfig or system font is needed.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::exit::Failure;
use zmp_scenario::log::Series;
use zmp_sim::signals::SignalId;

const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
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

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in; a failure here would be a corrupt build.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One figure: lines against time, with optional horizontal lines and vertical markers.
struct Figure<'a> {
    file: &'a str,
    title: &'a str,
    y_label: &'a str,
    /// `(legend, values, scale)`: the values are multiplied by `scale` (e.g. 1e3 for mm).
    lines: Vec<(String, &'a [f64], f64)>,
    /// `(legend, y)` horizontal lines (already scaled).
    levels: Vec<(&'a str, f64)>,
    /// Times of vertical markers, s.
    markers: Vec<f64>,
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    s: &Series,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let t_end = s.time.last().copied().unwrap_or(1.0).max(1e-3);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (_, values, k) in &fig.lines {
        for v in values.iter().map(|v| v * k).filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    for (_, y) in &fig.levels {
        lo = lo.min(*y);
        hi = hi.max(*y);
    }
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9);
    let mut chart = ChartBuilder::on(root)
        .caption(fig.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(fig.y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, (legend, values, k)) in fig.lines.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let pts = s.time.iter().zip(values.iter()).map(|(t, v)| (*t, v * k));
        chart
            .draw_series(LineSeries::new(pts, color.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(legend.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    for (legend, y) in &fig.levels {
        chart
            .draw_series(LineSeries::new(
                [(0.0, *y), (t_end, *y)],
                BLACK.stroke_width(1),
            ))
            .map_err(|e| e.to_string())?
            .label(*legend)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    }
    for t in &fig.markers {
        chart
            .draw_series(LineSeries::new(
                [(*t, lo - pad), (*t, hi + pad)],
                RGBColor(255, 127, 14).stroke_width(1),
            ))
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// Writes every figure as `<name>.png` and `<name>.svg` into `dir`; returns the PNG paths.
pub fn write_all(s: &Series, dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    register_font();
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::Runtime(format!("{}: {e}", dir.display())))?;
    let meta = |k: &str| s.metadata.get(k).and_then(|v| v.parse::<f64>().ok());
    let taps: Vec<f64> = s
        .events
        .iter()
        .filter(|e| e.1 == "disturbance_start")
        .map(|e| e.0)
        .collect();
    let mut sole = Vec::new();
    if let (Some(heel), Some(toe)) = (meta("sole_heel"), meta("sole_toe")) {
        sole = vec![("heel edge", heel * 1e3), ("toe edge", toe * 1e3)];
    }
    // Every series by its typed signal: a signal the log lacks is an error, not an empty line.
    let col = |id: SignalId, index: usize| s.col(id, index).map_err(Failure::from);
    let joints = &s.joint_names;
    let mut angles = Vec::new();
    let mut torques = Vec::new();
    for (j, name) in joints.iter().enumerate() {
        angles.push((name.clone(), col(SignalId::JointAngle, j)?, 1.0));
        if j > 0 {
            angles.push((
                format!("{name} reference"),
                col(SignalId::JointReference, j)?,
                1.0,
            ));
        }
        torques.push((
            format!("{name} applied"),
            col(SignalId::TorqueApplied, j)?,
            1.0,
        ));
    }
    let figures = [
        Figure {
            file: "fig04_zmp_tracking",
            title: "ZMP reference and measured ZMP (Fig. 4)",
            y_label: "ZMP x [mm]",
            lines: vec![
                ("commanded".into(), col(SignalId::ZmpCommand, 0)?, 1e3),
                ("measured (4 sensors)".into(), col(SignalId::CopX, 0)?, 1e3),
            ],
            levels: vec![],
            markers: vec![],
        },
        Figure {
            file: "fig09_joint_angles",
            title: "Joint angles (Fig. 9)",
            y_label: "angle [rad]",
            lines: angles,
            levels: vec![],
            markers: vec![],
        },
        Figure {
            file: "fig10_momentum",
            title: "Angular momentum about Psi (Figs. 10, 13)",
            y_label: "K [N m s]",
            lines: vec![
                ("true".into(), col(SignalId::MomentumTrue, 0)?, 1.0),
                ("estimated".into(), col(SignalId::MomentumEstimate, 0)?, 1.0),
                (
                    "reference".into(),
                    col(SignalId::MomentumReference, 0)?,
                    1.0,
                ),
            ],
            levels: vec![],
            markers: taps.clone(),
        },
        Figure {
            file: "fig11_zmp_in_sole",
            title: "Commanded and real ZMP in the sole (Fig. 11)",
            y_label: "ZMP x [mm]",
            lines: vec![
                ("commanded".into(), col(SignalId::ZmpCommand, 0)?, 1e3),
                (
                    "real (contact forces)".into(),
                    col(SignalId::CopXTrue, 0)?,
                    1e3,
                ),
            ],
            levels: sole,
            markers: taps.clone(),
        },
        Figure {
            file: "fig12_taps_torque",
            title: "Joint torques and taps (Fig. 12; taps marked)",
            y_label: "torque [N m]",
            lines: torques,
            levels: vec![],
            markers: taps,
        },
    ];
    let mut out = Vec::new();
    for fig in &figures {
        let png = dir.join(format!("{}.png", fig.file));
        let svg = dir.join(format!("{}.svg", fig.file));
        let fail = |e: String| Failure::Runtime(format!("plot {}: {e}", fig.file));
        draw(
            &BitMapBackend::new(&png, (1000, 560)).into_drawing_area(),
            fig,
            s,
        )
        .map_err(fail)?;
        draw(
            &SVGBackend::new(&svg, (1000, 560)).into_drawing_area(),
            fig,
            s,
        )
        .map_err(fail)?;
        out.push(png);
    }
    Ok(out)
}
