//! Errors: core and file errors as Python exceptions, with Python's spelling of each parameter.

use crate::prelude::*;

/// Core errors are bad parameters: `ValueError`, with the core's message. The memory refusal
/// names the Python argument instead of the CLI flag.
pub(crate) fn core_err(e: wangnoise::Error) -> PyErr {
    match e {
        e @ wangnoise::Error::TooLarge { .. } => {
            PyValueError::new_err(format!("{e} (raise it with max_memory_mib=...)"))
        }
        e => PyValueError::new_err(e.to_string()),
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

/// The keyword that sets each parameter the core names (exhaustive: a new one must be named).
pub(crate) fn keyword_of(p: wangnoise::Param) -> &'static str {
    use wangnoise::Param::*;
    match p {
        GaborMagnitude => "magnitude",
        GaborBandwidth => "a",
        GaborFrequency => "f0",
        GaborOrientation => "omega0",
        GaborImpulses => "impulses",
        WorleyPoints => "points",
        OlanoModulus => "modulus",
        Octaves => "octaves",
        Lacunarity => "lacunarity",
        Gain => "gain",
        CellSize => "cell_size",
    }
}

/// A core error, with the keyword that set the offending value where there is one (the CLI
/// names the flag the same way: `(--f0)` there, `(f0=...)` here).
pub(crate) fn param_err(e: wangnoise::Error) -> PyErr {
    match &e {
        wangnoise::Error::InvalidParameter { name, param: Some(p), value, accepted } => {
            value_err(format!("invalid {name} {value} ({}=...): {accepted}", keyword_of(*p)))
        }
        _ => core_err(e),
    }
}
