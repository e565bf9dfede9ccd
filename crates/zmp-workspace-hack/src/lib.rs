//! No code: the dependencies in Cargo.toml unify the features cargo builds the workspace's
//! dependencies with across the test command's invocations (see the comment there).
