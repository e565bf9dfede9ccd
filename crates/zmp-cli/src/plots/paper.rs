//! The paper's figures: Fig. 4 (ZMP reference on the pendulum rig), Fig. 9 (joint angles),
//! Fig. 10 (`K` for a zero reference), Fig. 11 (commanded and real ZMP in the sole),
//! Fig. 12 (the taps at A, B, C) and Fig. 13 (the `K_ref` step and its steady error).

use plotters::style::{Color, RGBColor};
use serde_json::Value;
use zmp_scenario::figures::Figure;
use zmp_sim::signals::SignalId;
use zmp_sim::{AnkleControl, Waveform};

use super::chart::{Band, Line, Marker, Panel, Plot, Shade, Stroke};
use super::{COLORS, Ctx, darker};
use crate::exit::Failure;

const BLACK: RGBColor = RGBColor(0, 0, 0);
const GREY: RGBColor = RGBColor(120, 120, 120);
/// `K` is drawn in mN m s (the paper's `K_ref` of 0.005 N m s is 5).
const K_SCALE: f64 = 1e3;
const K_LABEL: &str = "K [mN m s]";
const HEEL: RGBColor = RGBColor(200, 30, 30);
const TOE: RGBColor = RGBColor(20, 150, 40);

/// The refusal of a figure the scenario cannot draw (zmp-scenario's reason).
fn cannot(figure: Figure, ctx: &Ctx<'_>) -> Failure {
    Failure::Config(
        figure
            .cannot_draw(&ctx.scenario.sim)
            .unwrap_or_else(|| format!("{figure}: not drawable for this scenario")),
    )
}

/// Fig. 4: the raw ZMP reference of the ZMP mode (the saw-tooth, evaluated from the
/// scenario at each tick's time) against the ZMP the four corner sensors measure, and the
/// commanded ZMP (the reference plus the lean terms that keep the pendulum up).
pub fn fig4(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let AnkleControl::Zmp(z) = &ctx.scenario.sim.ankle_control else {
        return Err(cannot(Figure::Fig4, ctx));
    };
    let reference = ctx.times().map(|t| (t, z.reference.at(t) * 1e3)).collect();
    let mut lines = vec![
        Line::new(
            "measured ZMP (4 sensors)",
            ctx.line(SignalId::CopX, 0, 1e3)?,
            COLORS[0],
            Stroke::Measured,
        ),
        Line::new(
            "COM x (true)",
            ctx.line(SignalId::ComX, 0, 1e3)?,
            COLORS[2],
            Stroke::Measured,
        ),
    ];
    if z.lean_gain != 0.0 || z.lean_rate_gain != 0.0 {
        lines.push(Line::new(
            "commanded (+ lean terms)",
            ctx.line(SignalId::ZmpCommand, 0, 1e3)?,
            RGBColor(214, 39, 40),
            Stroke::Reference,
        ));
    }
    lines.push(Line::new(
        "ZMP reference (saw-tooth)",
        reference,
        BLACK,
        Stroke::Reference,
    ));
    Ok(Plot {
        title: "Fig. 4: reference and actual ZMP position".into(),
        panels: vec![Panel {
            y_label: "ZMP x [mm]".into(),
            lines,
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}

/// Fig. 9: every joint's encoder angle; the servo references dashed on top (the ankle's
/// only when it is a position servo).
pub fn fig9(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let stiff = matches!(ctx.scenario.sim.ankle_control, AnkleControl::Stiff(_));
    let mut lines = Vec::new();
    let mut references = Vec::new();
    for (j, name) in ctx.s.joint_names.iter().enumerate() {
        let color = COLORS[j % COLORS.len()];
        lines.push(Line::new(
            name.clone(),
            ctx.line(SignalId::JointAngle, j, 1.0)?,
            color,
            Stroke::Measured,
        ));
        if j > 0 || stiff {
            references.push(Line::new(
                format!("{name} reference"),
                ctx.line(SignalId::JointReference, j, 1.0)?,
                darker(color),
                Stroke::Reference,
            ));
        }
    }
    lines.extend(references);
    Ok(Plot {
        title: "Fig. 9: joint angle trajectories".into(),
        panels: vec![Panel {
            y_label: "angle [rad]".into(),
            lines,
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}

/// The momentum lines: true `K`, the controller's estimate, and `K_ref` dashed on top (and
/// the posture loop's reference when it differs).
fn momentum_lines(ctx: &Ctx<'_>) -> Result<Vec<Line>, Failure> {
    let mut lines = vec![
        Line::new(
            "K (true)",
            ctx.line(SignalId::MomentumTrue, 0, K_SCALE)?,
            COLORS[0],
            Stroke::Measured,
        ),
        Line::new(
            "K (controller's estimate)",
            ctx.line(SignalId::MomentumEstimate, 0, K_SCALE)?,
            COLORS[4],
            Stroke::Faint,
        ),
    ];
    let reference = ctx.line(SignalId::MomentumReference, 0, K_SCALE)?;
    let law = ctx.line(SignalId::MomentumLawReference, 0, K_SCALE)?;
    if law
        .iter()
        .zip(&reference)
        .any(|(a, b)| (a.1 - b.1).abs() > 1e-12)
    {
        lines.push(Line::new("K_ref + posture term", law, GREY, Stroke::Dotted));
    }
    lines.push(Line::new("K_ref", reference, BLACK, Stroke::Reference));
    Ok(lines)
}

/// Fig. 10: `K` about `Psi` against `K_ref`.
pub fn fig10(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    Ok(Plot {
        title: "Fig. 10: angular momentum about Psi against its reference".into(),
        panels: vec![Panel {
            y_label: K_LABEL.into(),
            lines: momentum_lines(ctx)?,
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}

/// Fig. 11: the commanded ZMP (dashed, on top) and the real one (the contact forces'
/// centre of pressure) between the heel edge (red) and the toe edge (green), the
/// controller's clamp margins dotted, outside the sole shaded.
pub fn fig11(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let (heel, toe) = ctx.sole()?;
    let margin = ctx.scenario.sim.controller.sole_margin;
    let (heel, toe) = (heel * 1e3, toe * 1e3);
    let margin = margin * 1e3;
    let room = 0.12 * (toe - heel);
    let t = ctx.t_end;
    let outside = plotters::style::RGBAColor(120, 120, 120, 0.18);
    Ok(Plot {
        title: "Fig. 11: commanded and real ZMP positions in the sole".into(),
        panels: vec![Panel {
            y_label: "ZMP x [mm]".into(),
            lines: vec![
                Line::new(
                    "real ZMP (contact forces)",
                    ctx.line(SignalId::CopXTrue, 0, 1e3)?,
                    COLORS[0],
                    Stroke::Measured,
                ),
                Line::level(
                    format!("toe edge ({toe:.0} mm)"),
                    toe,
                    t,
                    TOE,
                    Stroke::Level,
                ),
                Line::level(
                    format!("heel edge ({heel:.0} mm)"),
                    heel,
                    t,
                    HEEL,
                    Stroke::Level,
                ),
                Line::level(
                    format!("toe edge less the clamp margin ({margin:.0} mm)"),
                    toe - margin,
                    t,
                    TOE,
                    Stroke::Dotted,
                ),
                Line::level(
                    "heel edge plus the clamp margin",
                    heel + margin,
                    t,
                    HEEL,
                    Stroke::Dotted,
                ),
                Line::new(
                    "commanded ZMP",
                    ctx.line(SignalId::ZmpCommand, 0, 1e3)?,
                    BLACK,
                    Stroke::Reference,
                ),
            ],
            shades: vec![
                Shade {
                    band: Band::Values {
                        lo: toe,
                        hi: f64::INFINITY,
                    },
                    color: outside,
                    label: Some("outside the sole".into()),
                },
                Shade {
                    band: Band::Values {
                        lo: f64::NEG_INFINITY,
                        hi: heel,
                    },
                    color: outside,
                    label: None,
                },
            ],
            include: vec![heel - room, toe + room],
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}

/// The taps: `(start, end, point)` from the `disturbance_start`/`_end` events.
fn taps(ctx: &Ctx<'_>) -> Vec<(f64, f64, String)> {
    let point = |v: &Value| {
        v.get("point")
            .and_then(Value::as_str)
            .unwrap_or("?")
            .to_owned()
    };
    let index = |v: &Value| v.get("index").and_then(Value::as_u64);
    ctx.events("disturbance_start")
        .map(|(t0, v)| {
            let t1 = ctx
                .events("disturbance_end")
                .find(|(t1, w)| *t1 >= t0 && index(w) == index(v))
                .map_or(ctx.t_end, |e| e.0);
            (t0, t1, point(v))
        })
        .collect()
}

/// Fig. 12: `K` against `K_ref` (top) and the ankle torque (bottom) through the taps, each
/// marked and labelled by the point it hit (A, B, C), its duration shaded.
pub fn fig12(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let taps = taps(ctx);
    if taps.is_empty() && ctx.scenario.sim.disturbances.is_empty() {
        return Err(cannot(Figure::Fig12, ctx));
    }
    let markers = || {
        taps.iter()
            .map(|(t, _, p)| Marker {
                t: *t,
                label: p.clone(),
            })
            .collect()
    };
    let shades = || {
        taps.iter()
            .map(|(t0, t1, _)| Shade {
                band: Band::Time {
                    t0: *t0,
                    t1: t1.max(*t0 + ctx.t_end * 2e-3),
                },
                color: super::chart::MARKER.mix(0.25),
                label: None,
            })
            .collect()
    };
    let ankle = ctx.s.joint_names.first().cloned().unwrap_or_default();
    let mut torque = vec![Line::new(
        format!("{ankle} torque applied"),
        ctx.line(SignalId::TorqueApplied, 0, 1.0)?,
        COLORS[0],
        Stroke::Measured,
    )];
    if let Some(knee) = ctx.s.joint_names.get(1) {
        torque.push(Line::new(
            format!("{knee} torque applied"),
            ctx.line(SignalId::TorqueApplied, 1, 1.0)?,
            COLORS[1],
            Stroke::Measured,
        ));
    }
    let legend = Some("tap at its point (A, B, C)".to_owned());
    Ok(Plot {
        title: "Fig. 12: taps at points A, B, C of the upper link".into(),
        panels: vec![
            Panel {
                y_label: K_LABEL.into(),
                lines: momentum_lines(ctx)?,
                markers: markers(),
                marker_legend: legend.clone(),
                shades: shades(),
                ..Panel::default()
            },
            Panel {
                y_label: "torque [N m]".into(),
                lines: torque,
                markers: markers(),
                marker_legend: legend,
                shades: shades(),
                ..Panel::default()
            },
        ],
        t_end: ctx.t_end,
    })
}

/// Fig. 13: `K` following the `K_ref` step, the settled level (the mean of `K` over the
/// last fifth of the run, the window of the summary's steady error, shaded) and the steady
/// error it leaves.
pub fn fig13(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let Waveform::Step {
        time,
        before,
        after,
    } = ctx.scenario.sim.k_ref
    else {
        return Err(cannot(Figure::Fig13, ctx));
    };
    let (planned, dt) = (ctx.scenario.sim.duration, ctx.scenario.sim.dt);
    let window = zmp_scenario::summary::steady_window_start(planned, dt);
    let k = ctx.line(SignalId::MomentumTrue, 0, K_SCALE)?;
    let reference = ctx.line(SignalId::MomentumReference, 0, K_SCALE)?;
    let errors: Vec<f64> = k
        .iter()
        .zip(&reference)
        .filter(|(p, _)| p.0 >= window - dt / 2.0)
        .map(|(p, r)| p.1 - r.1)
        .collect();
    let mut lines = vec![Line::new("K (true)", k, COLORS[0], Stroke::Measured)];
    let mut notes = vec![format!(
        "K_ref steps to {:.3} mN m s at {time} s",
        after * K_SCALE
    )];
    if !errors.is_empty() {
        let e_ss = errors.iter().sum::<f64>() / errors.len() as f64 / K_SCALE;
        lines.push(Line::level(
            "settled K (mean over the window)",
            (after + e_ss) * K_SCALE,
            ctx.t_end,
            COLORS[3],
            Stroke::Dotted,
        ));
        let mid = 0.5 * (window + planned.min(ctx.t_end));
        lines.push(Line::new(
            "steady error e_ss",
            vec![(mid, after * K_SCALE), (mid, (after + e_ss) * K_SCALE)],
            COLORS[3],
            Stroke::Level,
        ));
        notes.push(format!("steady error e_ss = {:+.3} mN m s", e_ss * K_SCALE));
        if after != before {
            notes.push(format!(
                "({:+.1} % of the step)",
                1e2 * e_ss / (after - before)
            ));
        }
    }
    lines.push(Line::new(
        "K_ref (step)",
        reference,
        BLACK,
        Stroke::Reference,
    ));
    Ok(Plot {
        title: "Fig. 13: angular momentum response to a K_ref step".into(),
        panels: vec![Panel {
            y_label: K_LABEL.into(),
            lines,
            shades: vec![Shade {
                band: Band::Time {
                    t0: window - dt / 2.0,
                    t1: planned,
                },
                color: plotters::style::RGBAColor(148, 103, 189, 0.15),
                label: Some("averaging window (last fifth)".into()),
            }],
            notes,
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}
