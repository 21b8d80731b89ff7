//! Errors: core and file errors as Python exceptions, with Python's spelling of each parameter.

use crate::prelude::*;

/// Python's spelling of a parameter: its keyword (`f0`; `(f0=...)` as a value's source).
pub(crate) struct Keywords;

impl Spelling for Keywords {
    fn name(&self, d: &ParamDef) -> String {
        d.key.to_string()
    }
    fn source(&self, d: &ParamDef) -> String {
        format!("{}=...", d.key)
    }
}

/// Core errors: bad values are `ValueError`, with the core's message (the CLI's, with
/// keywords for flags); a keyword the noise cannot take is a `TypeError`, as Python's own
/// unexpected keywords are. The memory refusal says how to raise the limit here.
pub(crate) fn core_err(e: wangnoise::Error) -> PyErr {
    let msg = wangnoise::params::message(&e, &Keywords);
    match e {
        wangnoise::Error::TooLarge { .. } => PyValueError::new_err(format!("{msg} (raise it with max_memory_mib=...)")),
        wangnoise::Error::NotAccepted { why: NotAccepted::OtherNoise | NotAccepted::NeedsFractal, .. } => {
            PyTypeError::new_err(msg)
        }
        _ => PyValueError::new_err(msg),
    }
}

/// File errors: the operating system's failures as `OSError` (`FileNotFoundError`,
/// `PermissionError`), bad content and bad parameters as `ValueError`.
pub(crate) fn io_err(e: IoError) -> PyErr {
    let msg = e.to_string();
    match &e {
        IoError::TooLarge { .. } => PyValueError::new_err(format!("{msg} (raise it with max_memory_mib=...)")),
        IoError::Io { source, .. } => match source.kind() {
            std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(msg),
            std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(msg),
            _ => PyOSError::new_err(msg),
        },
        _ => PyValueError::new_err(msg),
    }
}

pub(crate) fn value_err(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

pub(crate) fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

pub(crate) fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into())
}
