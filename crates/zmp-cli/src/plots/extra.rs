//! Figures beyond the paper: the joint torques, the centre of mass over the sole, and the
//! four corner cells with the injected sensor faults.

use plotters::style::{RGBAColor, RGBColor};
use serde_json::Value;
use zmp_sim::signals::SignalId;

use super::chart::{Band, Line, Marker, Panel, Plot, Shade, Stroke};
use super::{COLORS, Ctx, darker};
use crate::exit::Failure;

const HEEL: RGBColor = RGBColor(200, 30, 30);
const TOE: RGBColor = RGBColor(20, 150, 40);

/// Every joint's torque: applied by the motor (solid) and commanded (dashed, on top).
pub fn torques(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let mut lines = Vec::new();
    let mut commands = Vec::new();
    for (j, name) in ctx.s.joint_names.iter().enumerate() {
        let color = COLORS[j % COLORS.len()];
        lines.push(Line::new(
            format!("{name} applied"),
            ctx.line(SignalId::TorqueApplied, j, 1.0)?,
            color,
            Stroke::Measured,
        ));
        commands.push(Line::new(
            format!("{name} commanded"),
            ctx.line(SignalId::TorqueCommand, j, 1.0)?,
            darker(color),
            Stroke::Reference,
        ));
    }
    lines.extend(commands);
    Ok(Plot {
        title: "Joint torques, commanded and applied".into(),
        panels: vec![Panel {
            y_label: "torque [N m]".into(),
            lines,
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}

/// The true centre of mass `x` relative to the ankle between the sole's edges, and the
/// posture loop's target `x_ref` (dashed) when the loop is on.
pub fn com(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let (heel, toe) = ctx.sole()?;
    let t = ctx.t_end;
    let mut lines = vec![
        Line::new(
            "COM x (true)",
            ctx.line(SignalId::ComX, 0, 1e3)?,
            COLORS[0],
            Stroke::Measured,
        ),
        Line::level(
            format!("toe edge ({:.0} mm)", toe * 1e3),
            toe * 1e3,
            t,
            TOE,
            Stroke::Level,
        ),
        Line::level(
            format!("heel edge ({:.0} mm)", heel * 1e3),
            heel * 1e3,
            t,
            HEEL,
            Stroke::Level,
        ),
    ];
    if let Some(p) = &ctx.scenario.sim.controller.posture {
        lines.push(Line::level(
            "posture target x_ref",
            p.x_ref * 1e3,
            t,
            RGBColor(0, 0, 0),
            Stroke::Reference,
        ));
    }
    Ok(Plot {
        title: "Centre of mass over the sole".into(),
        panels: vec![Panel {
            y_label: "x relative to the ankle [mm]".into(),
            lines,
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}

/// The four corner cells as the controller sees them (calibrated, solid; a faulty reading
/// shows there) and their true forces (dashed, on top), the injected faults' windows shaded
/// and labelled.
pub fn corner_forces(ctx: &Ctx<'_>) -> Result<Plot, Failure> {
    let mut lines = Vec::new();
    let mut truth = Vec::new();
    for (k, &color) in COLORS.iter().enumerate().take(4) {
        lines.push(Line::new(
            format!("cell {k} measured"),
            ctx.line(SignalId::CornerCalibrated, k, 1.0)?,
            color,
            Stroke::Measured,
        ));
        truth.push(Line::new(
            format!("cell {k} true"),
            ctx.line(SignalId::CornerTrue, k, 1.0)?,
            darker(color),
            Stroke::Reference,
        ));
    }
    lines.extend(truth);
    let text = |v: &Value, k: &str| v.get(k).and_then(Value::as_str).unwrap_or("?").to_owned();
    let index = |v: &Value| v.get("index").and_then(Value::as_u64);
    let mut shades = Vec::new();
    let mut markers = Vec::new();
    for (t0, v) in ctx.events("fault_start") {
        let t1 = ctx
            .events("fault_end")
            .find(|(t1, w)| *t1 >= t0 && index(w) == index(v))
            .map_or(ctx.t_end, |e| e.0);
        // A fault that lasts to the end is its marker alone (its shade would cover the
        // others'); a fault with an end is shaded over its window.
        let open = t1 >= ctx.t_end;
        if !open {
            shades.push(Shade {
                band: Band::Time {
                    t0,
                    t1: t1.max(t0 + ctx.t_end * 2e-3),
                },
                color: RGBAColor(230, 110, 0, 0.25),
                label: shades.is_empty().then(|| "fault window".to_owned()),
            });
        }
        let fault = text(v, "fault");
        let kind = fault
            .trim_start_matches("cell_")
            .trim_start_matches("encoder_");
        let arrow = if open { " →" } else { "" };
        markers.push(Marker {
            t: t0,
            label: format!("{kind} {}{arrow}", text(v, "sensor")),
        });
    }
    Ok(Plot {
        title: "Corner force cells, measured and true".into(),
        panels: vec![Panel {
            y_label: "force [N]".into(),
            lines,
            shades,
            marker_legend: (!markers.is_empty())
                .then(|| "fault start (kind, sensor; → to the end)".to_owned()),
            markers,
            ..Panel::default()
        }],
        t_end: ctx.t_end,
    })
}
