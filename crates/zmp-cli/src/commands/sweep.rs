//! `zmp sweep`: the combinations of `zmp_scenario::sweep::plan`, run in parallel with rayon,
//! one row each.

use std::io::Write;

use rayon::prelude::*;
use serde_json::{Map, Value};
use zmp_scenario::sweep::{self, Setting};
use zmp_scenario::{Options, output, runner::Unobserved};

use crate::cli::{Format, SweepArgs};
use crate::exit::Failure;

/// Runs the sweep and writes one row per combination.
pub fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    let base = zmp_scenario::load(&args.scenario)?;
    let settings: Vec<Setting> = args
        .set
        .iter()
        .map(|s| sweep::parse_setting(s))
        .collect::<Result<_, _>>()?;
    let combinations = sweep::plan(&base, &settings, args.max_steps)?;
    let inputs = super::inputs(&args.scenario, &base);
    if let Some(p) = &args.output {
        // Refused before anything runs.
        output::check(p, &inputs, args.force)?;
    }
    let rows: Vec<Result<Map<String, Value>, Failure>> = combinations
        .par_iter()
        .map(|c| {
            let options = Options {
                max_steps: args.max_steps,
                ..Options::default()
            };
            let o = zmp_scenario::run(&c.scenario, &options, &mut Unobserved)?;
            Ok(sweep::row(c, &o))
        })
        .collect();
    let rows: Vec<Map<String, Value>> = rows.into_iter().collect::<Result<_, _>>()?;
    let text = match args.format {
        Format::Json => serde_json::to_string_pretty(&rows).unwrap_or_default(),
        Format::Csv => {
            // The swept keys first, in the order given, then the figures.
            let swept: Vec<String> = settings.iter().map(|s| s.key.clone()).collect();
            let rest: Vec<String> = rows
                .first()
                .map(|r| r.keys().filter(|k| !swept.contains(k)).cloned().collect())
                .unwrap_or_default();
            let header: Vec<String> = swept.into_iter().chain(rest).collect();
            let mut out = header.join(",") + "\n";
            for r in &rows {
                let cells: Vec<String> = header
                    .iter()
                    .map(|k| match r.get(k) {
                        Some(Value::String(s)) => s.clone(),
                        Some(Value::Null) | None => String::new(),
                        Some(v) => v.to_string(),
                    })
                    .collect();
                out += &(cells.join(",") + "\n");
            }
            out
        }
    };
    match &args.output {
        // Through `<file>.partial`, renamed when complete; never over the scenario or model.
        Some(p) => output::write_file(p, &inputs, args.force, |f| {
            f.write_all(text.as_bytes())
                .map_err(|e| zmp_scenario::Error::io(output::partial_path(p), e))
        })?,
        None => print!("{text}"),
    }
    Ok(())
}
