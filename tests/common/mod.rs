//! Shared by the test files that read the real public data in `../shared/data`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The environment variable `.ci/run` sets to the shared data folder.
pub const SHARED_DATA_VAR: &str = "HABRISK_SHARED_DATA";

/// The shared data folder, or `None` (after saying the test was skipped) when the variable is
/// unset. When it is set the folder must exist: a missing folder fails the test.
pub fn shared_data(test: &str) -> Option<PathBuf> {
    match std::env::var_os(SHARED_DATA_VAR) {
        None => {
            eprintln!("skipped {test}: {SHARED_DATA_VAR} is not set");
            None
        }
        Some(dir) => {
            let dir = PathBuf::from(dir);
            assert!(
                dir.is_dir(),
                "{SHARED_DATA_VAR}={} is not a folder",
                dir.display()
            );
            Some(dir)
        }
    }
}

/// A file of the shared data; fails when it is missing.
pub fn data_file(dir: &std::path::Path, rel: &str) -> PathBuf {
    let p = dir.join(rel);
    assert!(p.is_file(), "shared data file {} is missing", p.display());
    p
}

/// Run the habrisk binary in `cwd`, with `RAYON_NUM_THREADS` removed so that the default thread
/// count applies unless a test sets it.
pub fn habrisk(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_habrisk"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RAYON_NUM_THREADS")
        .output()
        .expect("run habrisk")
}

/// The repository's root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The starter plan, `templates/flight.toml`.
pub fn starter() -> String {
    repo().join("templates/flight.toml").display().to_string()
}
