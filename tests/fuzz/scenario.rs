//! Fuzz target `scenario`: scenario TOML text through what `zmp validate` does — parse,
//! resolve the model, build the simulation — without running it.
//!
//! Properties: no panic; every error displays; a configuration error
//! ([`zmp_scenario::Kind::Config`]) names its place in the text, a line and column that
//! exist. Relative model paths resolve against nothing (only `builtin:` models are found),
//! and an absolute model path ends the case, so the target never reads the file system.

use zmp_scenario::{Error, parse};

/// The origin the scenario text is given in errors.
const ORIGIN: &str = "fuzz.toml";

/// Runs the case in `data` (UTF-8 scenario text; other bytes end the case).
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let loaded = match parse(text, ORIGIN, None) {
        Ok(loaded) => loaded,
        Err(e) => return check_error(&e, text),
    };
    if loaded.scenario.sim.model.is_absolute() {
        return;
    }
    let model = match loaded.model() {
        Ok(model) => model,
        Err(e) => return check_error(&e, text),
    };
    if let Err(e) = loaded.simulation(&model, zmp_sim::DEFAULT_MAX_STEPS) {
        check_error(&e, text);
    }
}

/// A configuration error names a line and column of `text`.
fn check_error(e: &Error, text: &str) {
    let message = e.to_string();
    if let Error::Config { at, .. } = e {
        let Some(at) = at else {
            panic!("a configuration error without a place in the text: {message}");
        };
        let lines = text.split('\n').count();
        assert!(
            (1..=lines).contains(&at.line),
            "line {} of a {lines}-line text: {message}",
            at.line
        );
        let width = text
            .split('\n')
            .nth(at.line - 1)
            .map_or(0, |l| l.chars().count());
        assert!(
            (1..=width + 1).contains(&at.column),
            "column {} of a line of {width} characters: {message}",
            at.column
        );
    }
}
