//! Parameter sweeps: the cartesian product of swept keys' values over a scenario, times a
//! list of seeds, as self-contained [`Point`]s made one at a time by a [`Plan`] (validated
//! before anything runs), and one [`Row`] per finished run. Front ends run the points
//! (threads, processes, a cluster) and write the rows; both `zmp sweep` and `zmp.sweep` use
//! this module's plan, points and rows, and its limits ([`MAX_SEEDS`], [`MAX_KEYS`],
//! [`MAX_POINTS`]).
//!
//! - [`grid`]: `--set key=V1,V2,...` (TOML values split on the commas outside brackets and
//!   quotes; a repeated key appends), `--seeds 1,2,3` / `1..100`, and the limits.
//! - [`plan`](mod@plan): the lazy product; memory independent of the number of points.
//! - [`point`]: one run, shippable (the scenario text with its values, the seed, the model
//!   directory).
//! - [`row`]: `index`, `seed`, the swept keys, the summary's figures, `expectations_ok`.

pub mod grid;
pub mod plan;
pub mod point;
pub mod row;

pub use grid::{
    Grid, MAX_KEYS, MAX_POINTS, MAX_SEEDS, SEED_KEY, Seeds, Setting, parse_seeds, parse_values,
};
pub use plan::Plan;
pub use point::Point;
pub use row::Row;

use crate::error::Result;
use crate::scenario::Loaded;

/// The [`Plan`] of `grid` over `base` (see [`Plan::new`]).
pub fn plan(base: &Loaded, grid: &Grid, max_steps: u64) -> Result<Plan> {
    Plan::new(base, grid, max_steps)
}
