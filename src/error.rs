//! The library's one error type. Every failure a user can cause is `Error::Input` (exit code 2)
//! and names the file (or "command line"), the place inside it and what is wrong; `Internal`
//! (exit code 1) is reserved for bugs and invariants that input cannot break.

use std::fmt::Display;

/// habrisk's error. `main` maps it to one line on stderr and an exit code.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: `file` is a path or "command line", `place` a key, line, feature id or GRIB
    /// message number, `reason` what is wrong in words a balloon operator understands.
    #[error("{file}: {place}: {reason}")]
    Input {
        file: String,
        place: String,
        reason: String,
    },
    /// An input or output file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    /// A bug: an invariant the code relies on was broken.
    #[error("internal error: {0}")]
    Internal(String),
}

/// Result with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Bad input at `place` in `file`.
    pub fn input(file: impl Display, place: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::Input {
            file: file.to_string(),
            place: place.into(),
            reason: reason.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Display, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_string(),
            source,
        }
    }

    /// The process exit code of the design's contract: 2 bad input, 1 internal.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input { .. } | Error::Io { .. } => 2,
            Error::Internal(_) => 1,
        }
    }
}
