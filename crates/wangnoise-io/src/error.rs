//! The one error type of this crate. Every message names the file or value at fault and what
//! was expected, so a user can fix the input without reading the source.

use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Debug)]
pub enum IoError {
    /// An operating-system call on a file failed (missing file, missing directory, no space...).
    Io {
        path: PathBuf,
        /// What we were doing, as a verb phrase: "read", "create a temporary file for"...
        action: &'static str,
        source: std::io::Error,
    },
    /// A file exists but its content is not what its name or its sidecar promises.
    BadFile { path: PathBuf, problem: String },
    /// A parameter outside its accepted set (format name, image shape, value range...).
    Invalid { name: String, value: String, accepted: String },
    /// A sidecar field with a wrong value; `path` is the sidecar file when there is one.
    Field { path: Option<PathBuf>, field: String, value: String, expected: String },
    /// Reading a file would need more memory than the caller allows (checked before decoding).
    TooLarge { path: PathBuf, what: String, bytes: u64, limit: u64 },
}

impl IoError {
    pub fn io(path: &Path, action: &'static str, source: std::io::Error) -> Self {
        IoError::Io { path: path.to_path_buf(), action, source }
    }

    pub fn bad_file(path: &Path, problem: impl Into<String>) -> Self {
        IoError::BadFile { path: path.to_path_buf(), problem: problem.into() }
    }

    pub fn invalid(name: impl Into<String>, value: impl fmt::Display, accepted: impl Into<String>) -> Self {
        IoError::Invalid { name: name.into(), value: value.to_string(), accepted: accepted.into() }
    }

    pub fn field(field: impl Into<String>, value: impl fmt::Display, expected: impl Into<String>) -> Self {
        IoError::Field { path: None, field: field.into(), value: value.to_string(), expected: expected.into() }
    }

    /// Attach the sidecar file a field error came from (other errors already name their file).
    pub fn in_file(self, file: &Path) -> Self {
        match self {
            IoError::Field { path: None, field, value, expected } => {
                IoError::Field { path: Some(file.to_path_buf()), field, value, expected }
            }
            other => other,
        }
    }
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IoError::Io { path, action, source } => write!(f, "cannot {action} {}: {source}", path.display()),
            IoError::BadFile { path, problem } => write!(f, "{}: {problem}", path.display()),
            IoError::Invalid { name, value, accepted } => write!(f, "invalid {name} {value}: {accepted}"),
            IoError::Field { path, field, value, expected } => {
                if let Some(p) = path {
                    write!(f, "{}: ", p.display())?;
                }
                write!(f, "sidecar field `{field}` is {value}, expected {expected}")
            }
            IoError::TooLarge { path, what, bytes, limit } => write!(
                f,
                "{}: reading {what} needs about {:.1} MiB, more than the limit of {:.1} MiB",
                path.display(),
                *bytes as f64 / 1048576.0,
                *limit as f64 / 1048576.0
            ),
        }
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            IoError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

pub type Result<T> = std::result::Result<T, IoError>;
