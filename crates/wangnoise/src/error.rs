//! The one error type of the library. Every message names the offending value and what is accepted.

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter outside its accepted range or set.
    InvalidParameter { name: &'static str, value: String, accepted: String },
    /// A request whose estimated memory exceeds the configured limit.
    TooLarge { what: String, bytes: u64, limit: u64 },
}

impl Error {
    pub fn invalid(name: &'static str, value: impl fmt::Display, accepted: impl Into<String>) -> Self {
        Error::InvalidParameter { name, value: value.to_string(), accepted: accepted.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter { name, value, accepted } => {
                write!(f, "invalid {name} {value}: {accepted}")
            }
            Error::TooLarge { what, bytes, limit } => write!(
                f,
                "{what} needs about {:.1} MiB, more than the limit of {:.1} MiB (raise it with --max-memory-mib)",
                *bytes as f64 / 1048576.0,
                *limit as f64 / 1048576.0
            ),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;
