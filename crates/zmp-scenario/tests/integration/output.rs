//! The output rules over many paths (issue 31, item 1): a property test over pairs of
//! (output, input) and (output, other output) paths spelled in every way a user may spell
//! one file, and concurrent writers of one target.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Barrier};

use proptest::prelude::*;
use zmp_scenario::output::{FileKind, Pending, Rules, check_file};

/// The files of the test tree: which exist, and their paths relative to the root.
const FILES: [(&str, bool); 5] = [
    ("a.toml", true),
    ("d/b.urdf", true),
    ("d/e/c.mcap", true),
    ("d/new.mcap", false),
    ("n.csv", false),
];

/// A tree with [`FILES`], a symlink `link -> d` and a hard link `h.toml` to `a.toml`.
fn tree() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (f, exists) in FILES {
        let p = dir.path().join(f);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        if exists {
            std::fs::write(&p, b"\x89MCAP0\r\nfinished\x89MCAP0\r\n").unwrap();
        }
    }
    std::os::unix::fs::symlink("d", dir.path().join("link")).unwrap();
    std::fs::hard_link(dir.path().join("a.toml"), dir.path().join("h.toml")).unwrap();
    dir
}

/// File `file` of [`FILES`] spelled the `how`-th way (all absolute: the test does not
/// change the working directory): as is, with `./`, through `d/..`, through the symlink,
/// through the hard link, with a doubled slash.
fn spell(root: &Path, file: &str, how: usize) -> PathBuf {
    let s = match how % 6 {
        0 => file.to_owned(),
        1 => format!("./{file}"),
        2 => format!("d/../{file}"),
        3 => file
            .strip_prefix("d/")
            .map_or_else(|| file.to_owned(), |rest| format!("link/{rest}")),
        4 if file == "a.toml" => "h.toml".to_owned(),
        4 => format!("d/e/../../{file}"),
        _ => file.replacen('/', "//", 1),
    };
    PathBuf::from(format!("{}/{s}", root.display()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// An output is refused as an input exactly when it names the input's file (an
    /// existing one), however either is spelled; with `--force` a finished file that is not
    /// an input is accepted.
    #[test]
    fn an_output_is_refused_exactly_when_it_is_an_input(
        out in 0..FILES.len(), input in 0..FILES.len(), how_out in 0..6usize, how_in in 0..6usize,
    ) {
        let root = tree();
        let target = spell(root.path(), FILES[out].0, how_out);
        let inputs = [("scenario file", spell(root.path(), FILES[input].0, how_in))];
        let result = check_file(&target, FileKind::Mcap, &Rules::cli(&inputs, true));
        let same = out == input && FILES[input].1;
        match result {
            Err(e) => {
                prop_assert!(same, "{} refused over {:?}: {e}", target.display(), inputs);
                prop_assert!(e.to_string().contains("is the scenario file of this run"), "{e}");
            }
            Ok(()) => prop_assert!(!same, "{} accepted over its input", target.display()),
        }
    }

    /// An output is refused beside another output of the command exactly when both name
    /// one place (one directory entry), whether the files exist or not.
    #[test]
    fn an_output_is_refused_exactly_when_it_is_another_output(
        out in 0..FILES.len(), other in 0..FILES.len(), how_out in 0..6usize, how_other in 0..6usize,
    ) {
        let root = tree();
        let target = spell(root.path(), FILES[out].0, how_out);
        let others = [("CSV", spell(root.path(), FILES[other].0, how_other))];
        let rules = Rules::cli(&[], true).with_others(&others);
        let result = check_file(&target, FileKind::Mcap, &rules);
        // The hard link is another place (a rename onto it leaves `a.toml` alone).
        let hard = |how: usize| FILES[out].0 == "a.toml" && how % 6 == 4;
        let same = out == other && hard(how_out) == hard(how_other);
        match result {
            Err(e) => {
                prop_assert!(same, "{} refused beside {:?}: {e}", target.display(), others);
                prop_assert!(e.to_string().contains("is also the CSV of this command"), "{e}");
            }
            Ok(()) => prop_assert!(!same, "{} accepted beside itself", target.display()),
        }
    }
}

/// Eight threads begin writing one target at once: exactly one gets it (the others are
/// refused with an error naming this process as the writer), and the target ends as that
/// one's whole file. Then, the lock released, the next writer gets it.
#[test]
fn concurrent_writers_of_one_target_never_splice() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("x.mcap");
    let n = 8;
    let barrier = Arc::new(Barrier::new(n));
    let handles: Vec<_> = (0..n)
        .map(|i| {
            let (target, barrier) = (target.clone(), Arc::clone(&barrier));
            std::thread::spawn(move || {
                let pending = Pending::begin(&target, FileKind::Mcap, &Rules::cli(&[], true));
                // Every thread has tried before the winner writes and releases.
                barrier.wait();
                let pending = pending.map_err(|e| e.to_string())?;
                let body = [mcap::MAGIC, format!("writer {i}").as_bytes(), mcap::MAGIC].concat();
                std::fs::write(pending.temp(), &body).unwrap();
                pending.commit().unwrap();
                Ok::<Vec<u8>, String>(body)
            })
        })
        .collect();
    let results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    let won: Vec<&Vec<u8>> = results.iter().filter_map(|r| r.as_ref().ok()).collect();
    assert_eq!(won.len(), 1, "{results:?}");
    for e in results.iter().filter_map(|r| r.as_ref().err()) {
        assert!(
            e.contains(&format!(
                "another writer (process {}) is writing it now",
                std::process::id()
            )),
            "{e}"
        );
    }
    assert_eq!(std::fs::read(&target).unwrap(), *won[0]);
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "no lock or temporary file left: {left:?}");
    let next = Pending::begin(&target, FileKind::Mcap, &Rules::cli(&[], true)).unwrap();
    drop(next);
}

/// A log's `source` is the scenario's file name or a built-in's name, never a path.
#[test]
fn the_source_is_a_file_name_or_a_built_in_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("taps.toml");
    std::fs::write(&path, zmp_scenario::assets::scenario("taps").unwrap().text).unwrap();
    let loaded = zmp_scenario::load(path.to_str().unwrap()).unwrap();
    assert_eq!(loaded.source_name(), "taps.toml");
    assert_eq!(loaded.input_files()[0].1, path);
    let builtin = zmp_scenario::load("taps").unwrap();
    assert_eq!(builtin.source_name(), "builtin:taps");
    assert!(builtin.input_files().is_empty(), "a built-in reads no file");
}
