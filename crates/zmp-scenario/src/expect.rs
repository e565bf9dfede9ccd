//! Expectations a scenario declares in `[expect]`, checked against the run's [`Summary`].

use serde::{Deserialize, Serialize};

use crate::summary::Summary;

/// Expectations checked at the end of a run; each absent one is not checked.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectations {
    /// Whether the leg falls.
    pub fell: Option<bool>,
    /// Upper bound of `max |K - K_ref|` over the run, N m s.
    pub max_abs_k_error: Option<f64>,
    /// Upper bound of `|steady-state K - K_ref|`, N m s.
    pub max_steady_state_error: Option<f64>,
    /// Upper bound of the RMS of commanded minus true ZMP, m.
    pub max_rms_zmp_error: Option<f64>,
    /// Lower bound of the true ZMP's distance to the sole edge, m.
    pub min_edge_distance: Option<f64>,
    /// Upper bound of `|fitted rate / k - 1|` after the last `K_ref` step.
    pub max_rate_error: Option<f64>,
    /// Lower bound of the number of taps survived.
    pub min_taps_survived: Option<usize>,
}

/// One expectation's verdict.
#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    /// The expectation's key in `[expect]`.
    pub key: &'static str,
    /// Whether it held.
    pub ok: bool,
    /// `measured <op> bound`, human readable.
    pub detail: String,
}

impl Summary {
    /// Checks the scenario's expectations against this summary. An expectation on a figure
    /// with no data fails, and every expectation fails on a run of no tick (nothing was
    /// shown, so nothing holds).
    pub fn check(&self, e: &Expectations) -> Vec<Verdict> {
        let ran = self.ticks > 0;
        let mut out = Vec::new();
        let mut push = |key, ok: Option<bool>, detail: String| {
            out.push(match ok {
                Some(ok) if ran => Verdict { key, ok, detail },
                _ => Verdict {
                    key,
                    ok: false,
                    detail: if ran {
                        detail
                    } else {
                        "no data: the run has no tick".into()
                    },
                },
            });
        };
        let mut max = |key, value: Option<f64>, bound: Option<f64>, none: &str| {
            if let Some(b) = bound {
                match value {
                    Some(v) => push(key, Some(v <= b), format!("{v:.4e} <= {b:.4e}")),
                    None => push(key, None, format!("no data: {none}")),
                }
            }
        };
        max(
            "max_abs_k_error",
            Some(self.max_abs_k_error),
            e.max_abs_k_error,
            "",
        );
        max(
            "max_steady_state_error",
            self.steady_state_error.map(f64::abs),
            e.max_steady_state_error,
            "no tick in the last fifth of the run",
        );
        max(
            "max_rms_zmp_error",
            self.rms_zmp_error,
            e.max_rms_zmp_error,
            "no loaded tick",
        );
        if let Some(b) = e.max_rate_error {
            let rel = self.fitted_rate.map(|r| (r / self.gain - 1.0).abs());
            push(
                "max_rate_error",
                rel.map(|r| r <= b),
                rel.map_or("no K_ref step to fit".into(), |r| {
                    format!("{r:.4} <= {b:.4}")
                }),
            );
        }
        if let Some(b) = e.min_edge_distance {
            match self.min_edge_distance {
                Some(v) => push(
                    "min_edge_distance",
                    Some(v >= b),
                    format!("{v:.4e} >= {b:.4e}"),
                ),
                None => push("min_edge_distance", None, "no data: no loaded tick".into()),
            }
        }
        if let Some(b) = e.min_taps_survived {
            let v = self.taps_survived;
            push("min_taps_survived", Some(v >= b), format!("{v} >= {b}"));
        }
        if let Some(b) = e.fell {
            push(
                "fell",
                Some(self.fell == b),
                format!("{} == {b}", self.fell),
            );
        }
        out
    }
}
