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
    /// Checks the scenario's expectations against this summary.
    pub fn check(&self, e: &Expectations) -> Vec<Verdict> {
        let mut out = Vec::new();
        let mut max = |key, value: f64, bound: Option<f64>| {
            if let Some(b) = bound {
                out.push(Verdict {
                    key,
                    ok: value <= b,
                    detail: format!("{value:.4e} <= {b:.4e}"),
                });
            }
        };
        max("max_abs_k_error", self.max_abs_k_error, e.max_abs_k_error);
        max(
            "max_steady_state_error",
            self.steady_state_error.abs(),
            e.max_steady_state_error,
        );
        max("max_rms_zmp_error", self.rms_zmp_error, e.max_rms_zmp_error);
        if let Some(b) = e.max_rate_error {
            let rel = self.fitted_rate.map(|r| (r / self.gain - 1.0).abs());
            out.push(Verdict {
                key: "max_rate_error",
                ok: rel.is_some_and(|r| r <= b),
                detail: rel.map_or("no K_ref step to fit".into(), |r| {
                    format!("{r:.4} <= {b:.4}")
                }),
            });
        }
        if let Some(b) = e.min_edge_distance {
            let v = self.min_edge_distance;
            out.push(Verdict {
                key: "min_edge_distance",
                ok: v >= b,
                detail: format!("{v:.4e} >= {b:.4e}"),
            });
        }
        if let Some(b) = e.min_taps_survived {
            let v = self.taps_survived;
            out.push(Verdict {
                key: "min_taps_survived",
                ok: v >= b,
                detail: format!("{v} >= {b}"),
            });
        }
        if let Some(b) = e.fell {
            out.push(Verdict {
                key: "fell",
                ok: self.fell == b,
                detail: format!("{} == {b}", self.fell),
            });
        }
        out
    }
}
