//! Every relative link and every repository path named in the prose docs exists.
//!
//! The documents read here are the top-level `*.md` files, `docs/*.md` and the comments of
//! the built-in scenarios (`scenarios/*.toml`). Two kinds of reference are checked:
//!
//! - a Markdown link or image `[text](target)` whose target is not a URL: the file or
//!   directory relative to the document, and for a `#fragment` into a Markdown file, a
//!   heading of that file with that GitHub anchor;
//! - a path from the repository root, written anywhere (in backticks or not) and starting with
//!   one of [`ROOTS`]: `crates/zmp-sim/src/config/faults.rs`,
//!   `crates/zmp-cli/tests/{cli,sweep}.rs` (braces expand to each alternative). A path with a
//!   placeholder (`<name>`, `*`, `...`) is a pattern, not a file, and is skipped.
//!
//! A moved or deleted file then fails `cargo test` at the document that still names it,
//! instead of leaving a newcomer at a dead end.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The top-level directories a repository path in the docs starts with.
const ROOTS: &[&str] = &[
    "crates/",
    "docs/",
    "scripts/",
    "examples/",
    "benches/",
    "include/",
    "models/",
    "scenarios/",
    "vendor/",
    "foxglove/",
];

/// One broken reference: the document, its line and what it names.
#[derive(Debug, PartialEq)]
struct Broken {
    doc: String,
    line: usize,
    target: String,
    why: &'static str,
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ is inside the repository")
        .to_path_buf()
}

/// The documents: `*.md` at the top, `docs/*.md`, `scenarios/*.toml`.
fn documents(root: &Path) -> Vec<PathBuf> {
    let mut docs = Vec::new();
    for (dir, ext) in [("", "md"), ("docs", "md"), ("scenarios", "toml")] {
        let dir = root.join(dir);
        for entry in fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.expect("a directory entry").path();
            if path.is_file() && path.extension().is_some_and(|e| e == ext) {
                docs.push(path);
            }
        }
    }
    docs.sort();
    docs
}

/// `[text](target)` and `![alt](target)` targets of one line (a target ends at `)` or at a
/// space before a title).
fn markdown_links(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("](") {
        let after = &rest[i + 2..];
        let end = after.find(')').unwrap_or(after.len());
        let target = after[..end].split_whitespace().next().unwrap_or("");
        if !target.is_empty() {
            out.push(target.trim_matches(|c| c == '<' || c == '>').to_string());
        }
        rest = &after[end..];
    }
    out
}

/// Repository paths of one line: a token that starts with one of [`ROOTS`] (not inside a
/// longer word or path), ending at the first character no path holds, trailing punctuation
/// dropped, braces expanded.
fn repo_paths(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let bytes = line.as_bytes();
    for root in ROOTS {
        let mut from = 0;
        while let Some(i) = line[from..].find(root) {
            let start = from + i;
            from = start + root.len();
            if start > 0 {
                let prev = bytes[start - 1];
                if prev.is_ascii_alphanumeric() || matches!(prev, b'/' | b'.' | b'_' | b'-') {
                    continue;
                }
            }
            let mut depth = 0;
            let mut end = start;
            for (k, c) in line[start..].char_indices() {
                let ok = c.is_ascii_alphanumeric()
                    || matches!(c, '/' | '.' | '_' | '-' | '*' | '<' | '>')
                    || c == '{'
                    || (c == '}' && depth > 0)
                    || (c == ',' && depth > 0);
                if !ok {
                    break;
                }
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    _ => {}
                }
                end = start + k + c.len_utf8();
            }
            let token = line[start..end].trim_end_matches(['.', ',', '-']);
            if token.contains(['*', '<', '>']) || token.contains("...") || depth != 0 {
                continue;
            }
            out.extend(expand_braces(token));
        }
    }
    out
}

/// `a/{b,c}.rs` as `a/b.rs` and `a/c.rs` (nested braces too).
fn expand_braces(token: &str) -> Vec<String> {
    let Some(open) = token.find('{') else {
        return vec![token.to_string()];
    };
    let mut depth = 0;
    let mut close = open;
    let mut commas = Vec::new();
    for (k, c) in token[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    close = open + k;
                    break;
                }
            }
            ',' if depth == 1 => commas.push(open + k),
            _ => {}
        }
    }
    let (head, tail) = (&token[..open], &token[close + 1..]);
    let mut cuts = vec![open];
    cuts.extend(commas);
    cuts.push(close);
    cuts.windows(2)
        .flat_map(|w| expand_braces(&format!("{head}{}{tail}", &token[w[0] + 1..w[1]])))
        .collect()
}

/// GitHub's anchor of a heading: lower case, spaces as `-`, punctuation other than `-` and
/// `_` dropped.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn anchors(markdown: &str) -> BTreeSet<String> {
    let mut set = BTreeSet::new();
    let mut fenced = false;
    for line in markdown.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            set.insert(anchor(line.trim_start_matches('#')));
        }
    }
    set
}

fn report(doc: &str, index: usize, target: &str, why: &'static str) -> Broken {
    Broken {
        doc: doc.to_string(),
        line: index + 1,
        target: target.to_string(),
        why,
    }
}

/// The broken references of one document (`name` as reported, `dir` what its relative links
/// are relative to).
fn check(root: &Path, name: &str, dir: &Path, text: &str, markdown: bool) -> Vec<Broken> {
    let mut broken = Vec::new();
    let mut fenced = false;
    for (n, line) in text.lines().enumerate() {
        if markdown && line.trim_start().starts_with("```") {
            fenced = !fenced;
        }
        if markdown && !fenced {
            for target in markdown_links(line) {
                if target.contains("://") || target.starts_with("mailto:") {
                    continue;
                }
                let (file, fragment) = match target.split_once('#') {
                    Some((f, a)) => (f, Some(a)),
                    None => (target.as_str(), None),
                };
                let path = if file.is_empty() {
                    PathBuf::new()
                } else {
                    dir.join(file)
                };
                let (exists, md) = if file.is_empty() {
                    (true, fs::read_to_string(root.join(name)).ok())
                } else {
                    let md = path.extension().is_some_and(|e| e == "md");
                    (
                        path.exists(),
                        if md {
                            fs::read_to_string(&path).ok()
                        } else {
                            None
                        },
                    )
                };
                if !exists {
                    broken.push(report(name, n, &target, "no such file"));
                } else if let (Some(fragment), Some(md)) = (fragment, md)
                    && !anchors(&md).contains(fragment)
                {
                    broken.push(report(name, n, &target, "no heading with this anchor"));
                }
            }
        }
        for path in repo_paths(line) {
            // (A link's target already reported on this line is not reported twice.)
            let seen = broken
                .iter()
                .any(|b| b.line == n + 1 && b.doc == name && b.target == path);
            if !seen && !root.join(&path).exists() {
                broken.push(report(name, n, &path, "no such path in the repository"));
            }
        }
    }
    broken
}

#[test]
fn every_link_and_path_in_the_docs_exists() {
    let root = repo_root();
    let docs = documents(&root);
    assert!(
        docs.iter().any(|d| d.ends_with("README.md")),
        "README.md not found in {}",
        root.display()
    );
    let mut broken = Vec::new();
    for doc in &docs {
        let text = fs::read_to_string(doc).unwrap_or_else(|e| panic!("{}: {e}", doc.display()));
        let name = doc
            .strip_prefix(&root)
            .expect("under the root")
            .display()
            .to_string();
        let markdown = doc.extension().is_some_and(|e| e == "md");
        broken.extend(check(
            &root,
            &name,
            doc.parent().expect("a parent"),
            &text,
            markdown,
        ));
    }
    let listing: Vec<String> = broken
        .iter()
        .map(|b| format!("{}:{}: `{}`: {}", b.doc, b.line, b.target, b.why))
        .collect();
    assert!(
        listing.is_empty(),
        "broken references in the docs:\n{}",
        listing.join("\n")
    );
}

/// The modules a crate root declares (`mod x;`, `pub mod x;`, `pub(crate) mod x;`, at the
/// start of a line).
fn declared_modules(root_file: &str) -> Vec<String> {
    root_file
        .lines()
        .filter_map(|line| {
            let rest = line
                .strip_prefix("pub(crate) ")
                .or_else(|| line.strip_prefix("pub "))
                .unwrap_or(line);
            let name = rest.strip_prefix("mod ")?.strip_suffix(';')?;
            Some(name.trim().to_string())
        })
        .collect()
}

/// Each crate's root documentation (`//!`) names every module the crate declares: rustdoc is
/// the one module inventory (docs/ARCHITECTURE.md keeps none), so a module added without a
/// line in its crate's map fails here.
#[test]
fn every_module_is_named_in_its_crate_docs() {
    let root = repo_root();
    let mut missing = Vec::new();
    let crates = root.join("crates");
    let mut roots: Vec<PathBuf> = fs::read_dir(&crates)
        .expect("crates/")
        .filter_map(|e| {
            let dir = e.ok()?.path();
            ["src/lib.rs", "src/main.rs"]
                .iter()
                .map(|f| dir.join(f))
                .find(|f| f.is_file())
        })
        .collect();
    roots.sort();
    assert!(roots.len() >= 6, "crate roots found: {roots:?}");
    for file in roots {
        let text = fs::read_to_string(&file).expect("a crate root");
        let docs: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("//!")).collect();
        let words: BTreeSet<&str> = docs
            .iter()
            .flat_map(|l| l.split(|c: char| !(c.is_alphanumeric() || c == '_')))
            .collect();
        for module in declared_modules(&text) {
            if !words.contains(module.as_str()) {
                missing.push(format!(
                    "{}: `{module}`",
                    file.strip_prefix(&root).expect("under root").display()
                ));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "modules not named in their crate's docs:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_scanner_finds_what_it_must() {
    let root = repo_root();
    let text = "\
See [the guide](docs/no-such-guide.md) and [conventions](docs/CONVENTIONS.md#no-such-heading).
The config is in `crates/zmp-sim/src/config.rs` (gone); `crates/zmp-sim/src/{lib,nope}.rs`.
Fine: [web](https://example.com), [here](#x), `crates/zmp-sim/src/lib.rs`, `crates/<crate>/src`.
```sh
[not a link](inside/a/fence) but crates/still/checked.rs
```
";
    let broken = check(&root, "README.md", &root, text, true);
    let targets: Vec<(&str, usize)> = broken.iter().map(|b| (b.target.as_str(), b.line)).collect();
    assert_eq!(
        targets,
        [
            ("docs/no-such-guide.md", 1),
            ("docs/CONVENTIONS.md#no-such-heading", 1),
            ("crates/zmp-sim/src/config.rs", 2),
            ("crates/zmp-sim/src/nope.rs", 2),
            ("#x", 3),
            ("crates/still/checked.rs", 5),
        ],
        "{broken:#?}"
    );
    assert_eq!(
        anchor("Log encoding: JSON or protobuf"),
        "log-encoding-json-or-protobuf"
    );
    assert_eq!(
        expand_braces("a/{b,c/{d,e}}.rs"),
        ["a/b.rs", "a/c/d.rs", "a/c/e.rs"]
    );
    assert_eq!(
        declared_modules("mod a;\npub mod b;\npub(crate) mod c;\n    mod inner;\nmod d {"),
        ["a", "b", "c"]
    );
}
