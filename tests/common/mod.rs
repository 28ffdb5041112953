//! Shared by the test files that read the real public data in `../shared/data`.
#![allow(dead_code)]

use std::path::PathBuf;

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
