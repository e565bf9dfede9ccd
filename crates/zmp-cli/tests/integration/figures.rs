//! The figures each scenario declares (`[scenario] figures`): the real binary writes exactly
//! those, `zmp plot` on the log writes the same names, the default set when the key is
//! absent, and a bad entry is an error naming its line and key.

use crate::common;

use std::collections::BTreeSet;
use std::path::Path;

use common::{scenario, stderr, zmp};
use zmp_scenario::figures::Figure;

/// The PNG and SVG file names of `figures`.
fn files_of(figures: &[Figure]) -> BTreeSet<String> {
    figures
        .iter()
        .flat_map(|f| ["png", "svg"].map(|ext| format!("{}.{ext}", f.file_stem())))
        .collect()
}

/// The file names in `dir`, each checked to be a non-trivial file (but the marker of a
/// directory zmp made, which must be there).
fn files_in(dir: &Path) -> BTreeSet<String> {
    assert!(dir.join(zmp_scenario::output::MARKER).is_file());
    std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter(|e| {
            e.as_ref()
                .is_ok_and(|e| e.file_name() != zmp_scenario::output::MARKER)
        })
        .map(|e| {
            let e = e.unwrap();
            let len = e.metadata().unwrap().len();
            let name = e.file_name().to_string_lossy().into_owned();
            assert!(len > 2000, "{name}: {len} bytes");
            name
        })
        .collect()
}

/// The `figures` record of the log's metadata.
fn logged_figures(log: &Path) -> String {
    let bytes = std::fs::read(log).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("indexed");
    let index = &summary.metadata_indexes[0];
    let meta = mcap::read::metadata(&bytes, index).unwrap();
    meta.metadata["figures"].clone()
}

#[test]
fn each_builtin_writes_its_declared_figures_and_plot_redraws_them() {
    let dir = tempfile::tempdir().unwrap();
    let builtin = Path::new(env!("CARGO_MANIFEST_DIR")).join("../zmp-scenario/builtin/scenarios");
    let mut seen = 0;
    for entry in std::fs::read_dir(&builtin).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut doc: toml::Table = toml::from_str(&text).unwrap();
        let name = doc["scenario"]["name"].as_str().unwrap().to_owned();
        let declared: Vec<Figure> = doc["scenario"]["figures"]
            .as_array()
            .unwrap_or_else(|| panic!("{name} declares its figures"))
            .iter()
            .map(|v| Figure::from_name(v.as_str().unwrap()).unwrap())
            .collect();
        // Shortened to 0.7 s (the debug binary): the figures are the scenario's still.
        doc["sim"]
            .as_table_mut()
            .unwrap()
            .insert("duration".into(), toml::Value::Float(0.7));
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, toml::to_string(&doc).unwrap()).unwrap();
        let log = format!("{name}.mcap");
        let plots = format!("{name}-plots");
        let o = zmp(
            &["run", file.to_str().unwrap(), "-o", &log, "--plots", &plots],
            dir.path(),
        );
        assert!(
            matches!(o.status.code(), Some(0 | 3)),
            "{name}: {}",
            stderr(&o)
        );
        assert_eq!(
            files_in(&dir.path().join(&plots)),
            files_of(&declared),
            "{name}: exactly the declared figures"
        );
        let names: Vec<&str> = declared.iter().map(|f| f.name()).collect();
        assert_eq!(logged_figures(&dir.path().join(&log)), names.join(","));
        let replot = format!("{name}-replot");
        let o = zmp(&["plot", &log, "-o", &replot], dir.path());
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        assert_eq!(
            files_in(&dir.path().join(&replot)),
            files_of(&declared),
            "{name}: `zmp plot` draws the same set"
        );
        seen += 1;
    }
    assert_eq!(seen, 8, "every built-in scenario");
}

#[test]
fn the_default_set_is_what_the_scenario_can_draw() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario(dir.path(), "s.toml", "plain", 0.2);
    let o = zmp(
        &[
            "run",
            path.to_str().unwrap(),
            "-o",
            "s.mcap",
            "--plots",
            "p",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // No taps, no K_ref step, the momentum law: Figs. 9-11 and the torques, not 4, 12, 13.
    let want = [Figure::Fig9, Figure::Fig10, Figure::Fig11, Figure::Torques];
    assert_eq!(files_in(&dir.path().join("p")), files_of(&want));
    assert_eq!(
        logged_figures(&dir.path().join("s.mcap")),
        "fig9,fig10,fig11,torques"
    );
}

/// The plain test scenario with `figures = <list>` in `[scenario]` (line 5).
fn with_figures(dir: &Path, list: &str) -> String {
    let path = scenario(dir, "f.toml", "f", 0.2);
    let text = std::fs::read_to_string(&path).unwrap().replacen(
        "description = \"a leg run for the CLI tests\"\n",
        &format!("description = \"a leg run for the CLI tests\"\nfigures = {list}\n"),
        1,
    );
    assert_eq!(
        text.lines().nth(4),
        Some(format!("figures = {list}").as_str())
    );
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

#[test]
fn a_bad_figures_entry_is_an_error_naming_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    for (list, key, why) in [
        // An unknown name: the TOML parser's span is the array's, the message names it.
        (
            r#"["fig9", "fig99"]"#,
            "`scenario.figures`",
            "unknown figure `fig99`",
        ),
        (r#"["fig9", 3]"#, "`scenario.figures.1`", "invalid type"),
        // A figure the scenario cannot draw is named by its index.
        (
            r#"["fig12"]"#,
            "`scenario.figures.0`",
            "fig12 draws the taps",
        ),
        (
            r#"["fig10", "fig4"]"#,
            "`scenario.figures.1`",
            "fig4 draws the ZMP reference",
        ),
        (r#"["fig13"]"#, "`scenario.figures.0`", "not a step"),
        (
            r#"["fig9", "fig9"]"#,
            "`scenario.figures.1`",
            "listed twice",
        ),
        ("[]", "`scenario.figures`", "no figure listed"),
    ] {
        let path = with_figures(dir.path(), list);
        for args in [vec!["validate", &path], vec!["run", &path, "-o", "x.mcap"]] {
            let o = zmp(&args, dir.path());
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{list}: {err}");
            assert!(err.contains("f.toml:5:"), "{list}: the line: {err}");
            assert!(err.contains(key), "{list}: the key {key}: {err}");
            assert!(err.contains(why), "{list}: {why}: {err}");
            assert!(!dir.path().join("x.mcap").exists(), "{list}: nothing ran");
        }
    }
}
