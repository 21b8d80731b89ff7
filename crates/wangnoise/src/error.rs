//! The one error type of the library. Every message names the offending value and what is accepted.
//!
//! The library never spells a parameter the way a face does (a CLI flag, a Python keyword):
//! a refused user parameter carries its [`Param`], and each face maps every `Param` to its own
//! spelling with an exhaustive `match`, so a new parameter cannot go unnamed in any face.

use std::fmt;

/// A user-facing parameter the library validates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Param {
    /// The first octave's lattice spacing or grid cell, in pixels.
    CellSize,
    /// The number of octaves of a fractal.
    Octaves,
    /// The frequency ratio between successive octaves.
    Lacunarity,
    /// The amplitude ratio between successive octaves.
    Gain,
    /// Gabor's kernel magnitude `K`.
    GaborMagnitude,
    /// Gabor's kernel bandwidth `a`, per pixel (fixes the kernel radius).
    GaborBandwidth,
    /// Gabor's kernel frequency `f0`, in cycles per pixel.
    GaborFrequency,
    /// Gabor's kernel orientation `omega0`, in radians.
    GaborOrientation,
    /// Gabor's mean number of impulses per kernel area.
    GaborImpulses,
    /// Worley's number of feature points per cell.
    WorleyPoints,
    /// The modulus `M` of Olano's hash `t^2 mod M` (its period in lattice points).
    OlanoModulus,
}

impl Param {
    /// Every parameter, for tables and tests.
    pub const ALL: [Param; 11] = [
        Param::CellSize,
        Param::Octaves,
        Param::Lacunarity,
        Param::Gain,
        Param::GaborMagnitude,
        Param::GaborBandwidth,
        Param::GaborFrequency,
        Param::GaborOrientation,
        Param::GaborImpulses,
        Param::WorleyPoints,
        Param::OlanoModulus,
    ];

    /// Its key in the parameter table ([`crate::params::PARAMS`]), through which each face
    /// finds its own spelling.
    pub fn key(self) -> &'static str {
        match self {
            Param::CellSize => "cell_size",
            Param::Octaves => "octaves",
            Param::Lacunarity => "lacunarity",
            Param::Gain => "gain",
            Param::GaborMagnitude => "magnitude",
            Param::GaborBandwidth => "a",
            Param::GaborFrequency => "f0",
            Param::GaborOrientation => "omega0",
            Param::GaborImpulses => "impulses",
            Param::WorleyPoints => "points",
            Param::OlanoModulus => "modulus",
        }
    }

    /// The parameter in words, as messages name it ("gabor frequency f0").
    pub fn describe(self) -> &'static str {
        match self {
            Param::CellSize => "cell size",
            Param::Octaves => "octave count",
            Param::Lacunarity => "lacunarity",
            Param::Gain => "gain",
            Param::GaborMagnitude => "gabor magnitude",
            Param::GaborBandwidth => "gabor bandwidth a",
            Param::GaborFrequency => "gabor frequency f0",
            Param::GaborOrientation => "gabor orientation omega0",
            Param::GaborImpulses => "gabor impulses per kernel",
            Param::WorleyPoints => "worley points per cell",
            Param::OlanoModulus => "olano modulus",
        }
    }
}

/// Why a parameter given by name is refused before its value is looked at.
#[derive(Debug, Clone, PartialEq)]
pub enum NotAccepted {
    /// No parameter has this name.
    Unknown(String),
    /// The noise does not have it.
    OtherNoise,
    /// It shapes octaves, and no fractal is chosen.
    NeedsFractal,
    /// The value is not of the parameter's type (or not one of its names).
    WrongType {
        /// The value given, as the face wrote it.
        value: String,
        /// What the parameter's type accepts, in words.
        accepted: String,
    },
}

/// Everything the library refuses: a parameter out of range, a request too large, parameters a noise
/// cannot take.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter outside its accepted range or set: `param` when it is one a user sets
    /// directly, `name` (its description) always.
    InvalidParameter {
        /// What the value is, in words ([`Param::describe`] for a user parameter).
        name: &'static str,
        /// The user parameter, if it is one.
        param: Option<Param>,
        /// The value refused, as text.
        value: String,
        /// What is accepted instead, in words.
        accepted: String,
    },
    /// A request whose estimated memory exceeds the configured limit (each face says how to
    /// raise its limit).
    TooLarge {
        /// What was asked for, in words ("a map of 512x512 pixels").
        what: String,
        /// Its estimated size, in bytes.
        bytes: u64,
        /// The limit it exceeds, in bytes.
        limit: u64,
    },
    /// Parameters given by name that the noise cannot take, by their table keys (each face
    /// spells them with [`crate::params::message`]).
    NotAccepted {
        /// The parameters refused, by their table keys.
        keys: Vec<&'static str>,
        /// The noise's name.
        noise: String,
        /// Why they are refused.
        why: NotAccepted,
    },
}

impl Error {
    /// A value refused that is derived or internal (no user parameter of its own).
    pub fn invalid(name: &'static str, value: impl fmt::Display, accepted: impl Into<String>) -> Self {
        Error::InvalidParameter { name, param: None, value: value.to_string(), accepted: accepted.into() }
    }

    /// A user parameter's value refused.
    pub fn param(param: Param, value: impl fmt::Display, accepted: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name: param.describe(),
            param: Some(param),
            value: value.to_string(),
            accepted: accepted.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidParameter { name, value, accepted, .. } => {
                write!(f, "invalid {name} {value}: {accepted}")
            }
            Error::TooLarge { what, bytes, limit } => write!(
                f,
                "{what} needs about {:.1} MiB, more than the limit of {:.1} MiB",
                *bytes as f64 / 1048576.0,
                *limit as f64 / 1048576.0
            ),
            Error::NotAccepted { .. } => f.write_str(&crate::params::message(self, &crate::params::Keys)),
        }
    }
}

impl std::error::Error for Error {}

/// The library's result: a value or an [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_no_face_spelling() {
        let too_large = Error::TooLarge { what: "a map".into(), bytes: 3 << 20, limit: 1 << 20 }.to_string();
        assert!(too_large.contains("3.0 MiB") && !too_large.contains("--"), "{too_large}");
        let e = Error::param(Param::GaborFrequency, 2, "accepted: 0 to 0.5");
        assert_eq!(e.to_string(), "invalid gabor frequency f0 2: accepted: 0 to 0.5");
        assert!(matches!(e, Error::InvalidParameter { param: Some(Param::GaborFrequency), .. }));
    }
}
