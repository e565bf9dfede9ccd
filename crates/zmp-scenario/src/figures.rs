//! The figures a scenario declares: `figures = ["fig9", "fig10", ...]` in `[scenario]`.
//!
//! Each [`Figure`] is named once, in [`Figure::ALL`]'s table (its name in the TOML and in the
//! log's metadata, its file stem, what it shows). A scenario without the key gets
//! [`defaults`]: every figure of the paper it can draw. A figure the scenario cannot draw
//! (Fig. 12 without taps, Fig. 4 without a ZMP reference, Fig. 13 without a `K_ref` step)
//! is refused by [`check`] with the reason, so `zmp validate` says it before anything runs.
//! The list is recorded in the log's metadata (key [`METADATA_KEY`]) so that `zmp plot`
//! redraws the same set from the log alone. The drawing itself belongs to the front end.

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use zmp_sim::{AnkleControl, SimConfig, Waveform};

/// The metadata key of the figure list (comma-separated names) in the log.
pub const METADATA_KEY: &str = "figures";

/// One figure a scenario can ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Figure {
    /// Paper Fig. 4: the raw ZMP reference (the saw-tooth) and the ZMP measured by the four
    /// corner sensors.
    Fig4,
    /// Paper Fig. 9: the joint angles and their servo references.
    Fig9,
    /// Paper Fig. 10: the angular momentum `K` about `Psi` against `K_ref`.
    Fig10,
    /// Paper Fig. 11: the commanded and real ZMP between the sole's heel and toe edges.
    Fig11,
    /// Paper Fig. 12: `K` and the ankle torque through the taps, labelled by their points.
    Fig12,
    /// Paper Fig. 13: the `K_ref` step, `K` settling and its steady error.
    Fig13,
    /// Beyond the paper: every joint's torque, commanded and applied.
    Torques,
    /// Beyond the paper: the centre of mass `x` over the sole (the posture loop's target).
    Com,
    /// Beyond the paper: the four corner cells, measured and true, with the injected faults.
    CornerForces,
}

/// What the table says of each figure.
struct Entry {
    figure: Figure,
    name: &'static str,
    file_stem: &'static str,
    shows: &'static str,
}

/// The one table of figures: name (TOML, metadata), file stem, what it shows.
const TABLE: [Entry; 9] = [
    Entry {
        figure: Figure::Fig4,
        name: "fig4",
        file_stem: "fig04_zmp_tracking",
        shows: "raw ZMP reference (saw-tooth) and the measured 4-sensor ZMP",
    },
    Entry {
        figure: Figure::Fig9,
        name: "fig9",
        file_stem: "fig09_joint_angles",
        shows: "joint angles and their servo references",
    },
    Entry {
        figure: Figure::Fig10,
        name: "fig10",
        file_stem: "fig10_momentum",
        shows: "K about Psi against K_ref",
    },
    Entry {
        figure: Figure::Fig11,
        name: "fig11",
        file_stem: "fig11_zmp_in_sole",
        shows: "commanded and real ZMP between the heel and toe edges",
    },
    Entry {
        figure: Figure::Fig12,
        name: "fig12",
        file_stem: "fig12_taps",
        shows: "K and the ankle torque through the taps, labelled by point",
    },
    Entry {
        figure: Figure::Fig13,
        name: "fig13",
        file_stem: "fig13_momentum_step",
        shows: "the K_ref step, K settling, its steady error and averaging window",
    },
    Entry {
        figure: Figure::Torques,
        name: "torques",
        file_stem: "joint_torques",
        shows: "each joint's torque, commanded and applied",
    },
    Entry {
        figure: Figure::Com,
        name: "com",
        file_stem: "com",
        shows: "centre of mass x over the sole",
    },
    Entry {
        figure: Figure::CornerForces,
        name: "corner_forces",
        file_stem: "corner_forces",
        shows: "the four corner cells, measured and true, with injected faults",
    },
];

impl Figure {
    /// Every figure, in the table's order (the paper's first).
    pub const ALL: [Self; 9] = [
        Self::Fig4,
        Self::Fig9,
        Self::Fig10,
        Self::Fig11,
        Self::Fig12,
        Self::Fig13,
        Self::Torques,
        Self::Com,
        Self::CornerForces,
    ];

    fn entry(self) -> &'static Entry {
        // Every variant has its row; the table and the enum are in the same order.
        &TABLE[self as usize]
    }

    /// Its name in the scenario and the log's metadata (`fig4`, `torques`).
    pub fn name(self) -> &'static str {
        self.entry().name
    }

    /// The file stem of its PNG and SVG (`fig04_zmp_tracking`).
    pub fn file_stem(self) -> &'static str {
        self.entry().file_stem
    }

    /// One line: what it shows.
    pub fn shows(self) -> &'static str {
        self.entry().shows
    }

    /// The figure named `name`; `None` for an unknown name.
    pub fn from_name(name: &str) -> Option<Self> {
        TABLE.iter().find(|e| e.name == name).map(|e| e.figure)
    }

    /// Why `sim` cannot draw this figure; `None` if it can.
    pub fn cannot_draw(self, sim: &SimConfig) -> Option<String> {
        match self {
            Self::Fig4 if !matches!(sim.ankle_control, AnkleControl::Zmp(_)) => Some(
                "fig4 draws the ZMP reference of the ankle's ZMP mode, and this scenario's \
                 ankle is not in it (`[sim.ankle_control] mode = \"zmp\"`)"
                    .into(),
            ),
            Self::Fig12 if sim.disturbances.is_empty() => Some(
                "fig12 draws the taps, and this scenario has none (`[[sim.disturbances]]`)".into(),
            ),
            Self::Fig13 if !matches!(sim.k_ref, Waveform::Step { .. }) => Some(
                "fig13 draws a K_ref step, and this scenario's `sim.k_ref` is not a step \
                 (`kind = \"step\"`)"
                    .into(),
            ),
            Self::Fig13 if matches!(sim.ankle_control, AnkleControl::Zmp(_)) => {
                Some("fig13 draws K following K_ref, and the ankle's ZMP mode does not".into())
            }
            _ => None,
        }
    }
}

impl fmt::Display for Figure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Figure {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Figure {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Self::from_name(&name).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown figure `{name}`, expected one of {}",
                names(&Figure::ALL)
            ))
        })
    }
}

/// `fig4, fig9, ...`: names for messages and the metadata.
pub fn names(figures: &[Figure]) -> String {
    figures
        .iter()
        .map(|f| f.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The figures of a scenario that declares none: every figure of the paper it can draw, and
/// the joint torques. The ZMP mode (the pendulum rig) draws Fig. 4, not the momentum's.
pub fn defaults(sim: &SimConfig) -> Vec<Figure> {
    let candidates: &[Figure] = if matches!(sim.ankle_control, AnkleControl::Zmp(_)) {
        &[Figure::Fig4, Figure::Fig9, Figure::Torques]
    } else {
        &[
            Figure::Fig9,
            Figure::Fig10,
            Figure::Fig11,
            Figure::Fig12,
            Figure::Fig13,
            Figure::Torques,
        ]
    };
    candidates
        .iter()
        .copied()
        .filter(|f| f.cannot_draw(sim).is_none())
        .collect()
}

/// Checks a declared list against `sim`: `Err((index, message))` names the entry at fault
/// (an empty list has none: index 0). A figure listed twice, one the scenario cannot draw,
/// or an empty list is refused.
pub fn check(figures: &[Figure], sim: &SimConfig) -> Result<(), (usize, String)> {
    if figures.is_empty() {
        return Err((
            0,
            "no figure listed; leave the key out for the default set".into(),
        ));
    }
    for (i, f) in figures.iter().enumerate() {
        if figures[..i].contains(f) {
            return Err((i, format!("`{f}` is listed twice")));
        }
        if let Some(why) = f.cannot_draw(sim) {
            return Err((i, why));
        }
    }
    Ok(())
}

/// Parses the metadata value (`fig9,fig10`); the error names the unknown entry.
pub fn parse_list(text: &str) -> Result<Vec<Figure>, String> {
    text.split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(|n| {
            Figure::from_name(n).ok_or_else(|| {
                format!(
                    "unknown figure `{n}`, expected one of {}",
                    names(&Figure::ALL)
                )
            })
        })
        .collect()
}

/// The metadata value of a list (`fig9,fig10`), which [`parse_list`] reads back.
pub fn metadata_value(figures: &[Figure]) -> String {
    figures
        .iter()
        .map(|f| f.name())
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_and_enum_agree() {
        for (i, f) in Figure::ALL.iter().enumerate() {
            assert_eq!(TABLE[i].figure, *f);
            assert_eq!(Figure::from_name(f.name()), Some(*f));
        }
        let list = metadata_value(&Figure::ALL);
        assert_eq!(parse_list(&list).unwrap(), Figure::ALL);
        assert!(parse_list("fig9,fig99").unwrap_err().contains("`fig99`"));
    }

    #[test]
    fn defaults_follow_the_scenario() {
        let mut sim = SimConfig::default();
        assert_eq!(
            defaults(&sim),
            [Figure::Fig9, Figure::Fig10, Figure::Fig11, Figure::Torques]
        );
        assert!(
            check(&[Figure::Fig12], &sim)
                .unwrap_err()
                .1
                .contains("taps")
        );
        sim.k_ref = Waveform::Step {
            before: 0.0,
            after: 0.005,
            time: 0.5,
        };
        assert!(defaults(&sim).contains(&Figure::Fig13));
        assert_eq!(
            check(&[Figure::Fig13, Figure::Fig13], &sim).unwrap_err().0,
            1
        );
    }
}
