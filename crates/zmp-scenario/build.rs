//! Records the git revision of the checkout being built, when there is one, as
//! `ZMP_GIT_REVISION` (the runner writes it into each log's metadata). A build from a
//! package, with no git, records nothing.
//!
//! Compiles the vendored official Foxglove `.proto` files (`schemas/proto`) with `protox`
//! (pure Rust, no `protoc`) into one `FileDescriptorSet`, `$OUT_DIR/foxglove.fds`, with the
//! files they import (the protobuf log's schemas, see `src/log/proto`).

use std::process::Command;

use prost::Message as _;

/// The messages of the log's well-known channels; the set holds their files and imports.
const FOXGLOVE_FILES: [&str; 4] = [
    "foxglove/FrameTransforms.proto",
    "foxglove/JointStates.proto",
    "foxglove/Log.proto",
    "foxglove/SceneUpdate.proto",
];

fn foxglove_descriptors() {
    let include = "schemas/proto";
    println!("cargo:rerun-if-changed={include}");
    let failed =
        |e: protox::Error| -> ! { panic!("compiling the vendored Foxglove .proto files: {e:?}") };
    let mut compiler = protox::Compiler::new([include]).unwrap_or_else(|e| failed(e));
    // With every import, without source info (the comments: the schema records stay small).
    compiler.include_imports(true).include_source_info(false);
    if let Err(e) = compiler.open_files(FOXGLOVE_FILES) {
        failed(e);
    }
    let set = compiler.file_descriptor_set();
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"))
        .join("foxglove.fds");
    std::fs::write(&out, set.encode_to_vec())
        .unwrap_or_else(|e| panic!("writing {}: {e}", out.display()));
}

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
        .filter(|s| !s.is_empty())
}

fn main() {
    foxglove_descriptors();
    git_revision();
}

fn git_revision() {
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
