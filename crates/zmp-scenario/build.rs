//! Records the git revision of the checkout being built, when there is one, as
//! `ZMP_GIT_REVISION` (the runner writes it into each log's metadata). A build from a
//! package, with no git, records nothing.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
        .filter(|s| !s.is_empty())
}

fn main() {
    println!("cargo:rerun-if-env-changed=ZMP_GIT_REVISION");
    if let Ok(rev) = std::env::var("ZMP_GIT_REVISION") {
        println!("cargo:rustc-env=ZMP_GIT_REVISION={rev}");
        return;
    }
    let Some(rev) = git(&["rev-parse", "HEAD"]) else {
        return;
    };
    // Rebuild when HEAD moves: HEAD itself, the branch it points to, and packed refs.
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        println!("cargo:rerun-if-changed={dir}/HEAD");
        println!("cargo:rerun-if-changed={dir}/packed-refs");
        if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo:rerun-if-changed={dir}/{branch}");
        }
    }
    // The commit only: whether the tree had edits cannot be kept true (editing a file does not
    // rerun this script), so it is not claimed.
    println!("cargo:rustc-env=ZMP_GIT_REVISION={rev}");
}
