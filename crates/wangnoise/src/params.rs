//! The parameter table: every parameter a user sets on a noise, written once.
//!
//! Each entry gives a parameter's key, type, default, range and doc. Every face is generated
//! from [`PARAMS`]:
//! - the CLI's flags and their help;
//! - recipe keys;
//! - Python keywords and the `.pyi` stub;
//! - the docs' parameter table.
//!
//! All of them collect what the user gave as [`Given`] (table keys to [`ParamValue`]s), and
//! [`noise_spec`] turns that into a [`NoiseSpec`]. A sidecar's `noise` object uses the same
//! keys (it is `NoiseKind` as serde writes it); a test checks the table and serde agree on
//! every key and default.
//!
//! A face spells a parameter its own way (`--cell-size`, `cell_size=`). The core's errors name
//! the table key, and [`message`] renders them in the face's spelling.

use crate::error::{Error, NotAccepted, Param, Result};
use crate::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, MAX_OCTAVES};
use crate::noise::{Gradients2, PerlinTable, WorleyMetric, WorleyOutput};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A value a user gave, before the table checks it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A flag (`true`, `false`).
    Bool(bool),
    /// A whole number.
    Int(i64),
    /// A number with a fraction.
    Float(f64),
    /// A name (a choice, such as `fbm`).
    Text(String),
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::Int(n) => write!(f, "{n}"),
            ParamValue::Float(x) => write!(f, "{x}"),
            ParamValue::Text(s) => write!(f, "'{s}'"),
        }
    }
}

/// What a parameter accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamType {
    /// `true` or `false`.
    Bool,
    /// A whole number from `min` to `max`.
    Int {
        /// The smallest accepted.
        min: i64,
        /// The largest accepted.
        max: i64,
    },
    /// A finite number (the noise checks its own bounds, with a [`Param`]).
    Float,
    /// A finite number, or left out for a value derived from other parameters.
    OptionalFloat,
    /// One of these names.
    Choice(&'static [&'static str]),
}

impl ParamType {
    /// What the type accepts, in words.
    pub fn accepted(&self) -> String {
        match self {
            ParamType::Bool => "true or false".into(),
            ParamType::Int { min, max } => format!("a whole number from {min} to {max}"),
            ParamType::Float | ParamType::OptionalFloat => "a finite number".into(),
            ParamType::Choice(names) => format!("one of {}", names.join(", ")),
        }
    }
}

/// A parameter's default, as a constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamDefault {
    /// A flag's default.
    Bool(bool),
    /// A whole number's default.
    Int(i64),
    /// A number's default.
    Float(f64),
    /// A choice's default name.
    Text(&'static str),
    /// Derived from other parameters (see the doc).
    Derived,
}

impl std::fmt::Display for ParamDefault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamDefault::Bool(b) => write!(f, "{b}"),
            ParamDefault::Int(n) => write!(f, "{n}"),
            ParamDefault::Float(x) => write!(f, "{x}"),
            ParamDefault::Text(s) => write!(f, "{s}"),
            ParamDefault::Derived => write!(f, "derived"),
        }
    }
}

/// One parameter.
#[derive(Debug, Clone, Copy)]
pub struct ParamDef {
    /// The name in recipes, sidecars and Python (`cell_size`, `f0`).
    pub key: &'static str,
    /// The CLI's long flag, without dashes. It differs from the key only where the key would
    /// clash with another flag (Worley's `output`: `-o/--output` names the output file).
    pub flag: &'static str,
    /// The placeholder in help texts (`N`, `F0`).
    pub value_name: &'static str,
    /// What it accepts.
    pub ty: ParamType,
    /// Its value when not given.
    pub default: ParamDefault,
    /// The noises that have it; empty for a parameter of every noise.
    pub noises: &'static [&'static str],
    /// Only with `fractal` fbm or turbulence.
    pub needs_fractal: bool,
    /// One line, as help texts show it (without the default).
    pub doc: &'static str,
}

impl ParamDef {
    /// Whether the noise named has this parameter.
    pub fn applies_to(&self, noise: &str) -> bool {
        self.noises.is_empty() || self.noises.contains(&noise)
    }

    /// The default in words, as help texts and docs show it.
    pub fn default_text(&self) -> String {
        match (self.key, self.default) {
            ("gradients", _) => "isotropic (cube with table reference)".into(),
            ("a", _) => "derived from the cell size".into(),
            ("omega0", ParamDefault::Float(x)) => format!("pi/4 = {x}"),
            ("octaves", d) => format!("{d} (1 without a fractal)"),
            (_, d) => d.to_string(),
        }
    }
}

const GABORS: &[&str] = &["gabor", "gabor-isotropic"];
const PERLIN_FAMILY: &[&str] = &["perlin", "perlin-xor", "olano"];
const FRACTALS: &[&str] = &["none", "fbm", "turbulence"];
const U32_MAX: i64 = u32::MAX as i64;

/// Every parameter of a noise spec: first those of every noise, then each noise's own.
pub const PARAMS: &[ParamDef] = &[
    ParamDef {
        key: "cell_size",
        flag: "cell-size",
        value_name: "PIXELS",
        ty: ParamType::Int { min: 1, max: U32_MAX },
        default: ParamDefault::Int(16),
        noises: &[],
        needs_fractal: false,
        doc: "Lattice spacing / grid cell of the first octave, in pixels (gabor: the kernel radius; \
              worley: the cell that holds its feature points)",
    },
    ParamDef {
        key: "seed",
        flag: "seed",
        value_name: "SEED",
        ty: ParamType::Int { min: 0, max: U32_MAX },
        default: ParamDefault::Int(0),
        noises: &[],
        needs_fractal: false,
        doc: "Seed of the noise (u32)",
    },
    ParamDef {
        key: "fractal",
        flag: "fractal",
        value_name: "MODE",
        ty: ParamType::Choice(FRACTALS),
        default: ParamDefault::Text("none"),
        noises: &[],
        needs_fractal: false,
        doc: "How octaves combine: none, fbm (fractional Brownian motion) or turbulence (sum of |octaves|)",
    },
    ParamDef {
        key: "octaves",
        flag: "octaves",
        value_name: "N",
        ty: ParamType::Int { min: 1, max: MAX_OCTAVES as i64 },
        default: ParamDefault::Int(4),
        noises: &[],
        needs_fractal: true,
        doc: "Number of octaves",
    },
    ParamDef {
        key: "lacunarity",
        flag: "lacunarity",
        value_name: "N",
        ty: ParamType::Int { min: 2, max: 16 },
        default: ParamDefault::Int(2),
        noises: &[],
        needs_fractal: true,
        doc: "Cell-size ratio between octaves",
    },
    ParamDef {
        key: "gain",
        flag: "gain",
        value_name: "GAIN",
        ty: ParamType::Float,
        default: ParamDefault::Float(0.5),
        noises: &[],
        needs_fractal: true,
        doc: "Amplitude ratio between octaves, greater than 0, at most 4",
    },
    ParamDef {
        key: "table",
        flag: "table",
        value_name: "TABLE",
        ty: ParamType::Choice(&["seeded", "reference"]),
        default: ParamDefault::Text("seeded"),
        noises: &["perlin"],
        needs_fractal: false,
        doc: "Permutation table: seeded (drawn from the seed, as large as the key range needs) or \
              reference (Perlin's own 256 entries: reproduces his reference implementation; period 256)",
    },
    ParamDef {
        key: "gradients",
        flag: "gradients",
        value_name: "SET",
        ty: ParamType::Choice(&["isotropic", "cube"]),
        default: ParamDefault::Text("isotropic"),
        noises: PERLIN_FAMILY,
        needs_fractal: false,
        doc: "The 2D gradient set: isotropic (256 directions evenly spread, in a seeded order) or cube \
              (the z = 0 slice of Perlin's 12 cube-edge directions, so 2D reference noise is the slice \
              of his 3D noise); 3D points always use the cube set",
    },
    ParamDef {
        key: "modulus",
        flag: "modulus",
        value_name: "M",
        ty: ParamType::Int { min: 2, max: 65535 },
        default: ParamDefault::Int(crate::noise::OLANO_MODULUS as i64),
        noises: &["olano"],
        needs_fractal: false,
        doc: "Modulus M of the Blum Blum Shub hash x^2 mod M, at least the key range (default 251 * 239)",
    },
    ParamDef {
        key: "magnitude",
        flag: "magnitude",
        value_name: "K",
        ty: ParamType::Float,
        default: ParamDefault::Float(1.0),
        noises: GABORS,
        needs_fractal: false,
        doc: "Kernel magnitude K, 1e-100 to 1e100 (values are normalised to unit variance, so K cancels out of them)",
    },
    ParamDef {
        key: "a",
        flag: "a",
        value_name: "A",
        ty: ParamType::OptionalFloat,
        default: ParamDefault::Derived,
        noises: GABORS,
        needs_fractal: false,
        doc: "Bandwidth a per pixel; the derived a = sqrt(-ln 0.05 / pi) / cell size makes the kernel \
              radius the cell size, and an explicit a must give that radius (e.g. 0.0488 for cell size 20)",
    },
    ParamDef {
        key: "f0",
        flag: "f0",
        value_name: "F0",
        ty: ParamType::Float,
        default: ParamDefault::Float(0.0625),
        noises: GABORS,
        needs_fractal: false,
        doc: "Frequency F0 in cycles per pixel, 0 to 0.5 (the Nyquist frequency)",
    },
    ParamDef {
        key: "omega0",
        flag: "omega0",
        value_name: "RADIANS",
        ty: ParamType::Float,
        default: ParamDefault::Float(std::f64::consts::FRAC_PI_4),
        noises: &["gabor"],
        needs_fractal: false,
        doc: "Orientation omega0 in radians, any finite angle",
    },
    ParamDef {
        key: "impulses",
        flag: "impulses",
        value_name: "N",
        ty: ParamType::Float,
        default: ParamDefault::Float(64.0),
        noises: GABORS,
        needs_fractal: false,
        doc: "Mean number of impulses per kernel area pi r^2, 1e-12 to 1000",
    },
    ParamDef {
        key: "points",
        flag: "points",
        value_name: "N",
        ty: ParamType::Float,
        default: ParamDefault::Float(2.0),
        noises: &["worley"],
        needs_fractal: false,
        doc: "Feature points per cell, 0.01 to 64: the Poisson mean, or the exact (whole) count with poisson false",
    },
    ParamDef {
        key: "poisson",
        flag: "poisson",
        value_name: "BOOL",
        ty: ParamType::Bool,
        default: ParamDefault::Bool(true),
        noises: &["worley"],
        needs_fractal: false,
        doc: "Poisson-distributed point counts (true) or exactly `points` per cell (false)",
    },
    ParamDef {
        key: "metric",
        flag: "metric",
        value_name: "METRIC",
        ty: ParamType::Choice(WorleyMetric::NAMES),
        default: ParamDefault::Text("euclidean"),
        noises: &["worley"],
        needs_fractal: false,
        doc: "Distance metric",
    },
    ParamDef {
        key: "output",
        flag: "worley-output",
        value_name: "OUTPUT",
        ty: ParamType::Choice(WorleyOutput::NAMES),
        default: ParamDefault::Text("f1"),
        noises: &["worley"],
        needs_fractal: false,
        doc: "What the noise returns: f1..f4 (distance to the n-th nearest feature point, in cell units), \
              f2-f1, or cell-id (a hash of the nearest point in [0, 1))",
    },
];

/// The parameter with this key.
pub fn def(key: &str) -> Option<&'static ParamDef> {
    PARAMS.iter().find(|d| d.key == key)
}

/// The parameter a core error names.
pub fn def_of(p: Param) -> &'static ParamDef {
    def(p.key()).expect("every Param is in the table (tested)")
}

/// The parameters of one noise's own (not those of every noise).
pub fn own_params(noise: &str) -> impl Iterator<Item = &'static ParamDef> + '_ {
    PARAMS.iter().filter(move |d| !d.noises.is_empty() && d.applies_to(noise))
}

/// The default of an integer parameter.
pub fn int_default(key: &str) -> i64 {
    match def(key).map(|d| d.default) {
        Some(ParamDefault::Int(n)) => n,
        _ => unreachable!("{key} is an integer parameter of the table"),
    }
}

/// Parameters given by key, as a face collected them.
pub type Given = BTreeMap<String, ParamValue>;

fn not_accepted(key: &'static str, noise: &str, why: NotAccepted) -> Error {
    Error::NotAccepted { keys: vec![key], noise: noise.to_string(), why }
}

fn wrong_type(d: &'static ParamDef, noise: &str, v: &ParamValue) -> Error {
    not_accepted(d.key, noise, NotAccepted::WrongType { value: v.to_string(), accepted: d.ty.accepted() })
}

fn as_int(d: &'static ParamDef, noise: &str, v: &ParamValue) -> Result<i64> {
    let ParamType::Int { min, max } = d.ty else { unreachable!("{} is not an integer parameter", d.key) };
    match v {
        ParamValue::Int(n) if (min..=max).contains(n) => Ok(*n),
        ParamValue::Int(n) => match param_of(d.key) {
            Some(p) => Err(Error::param(p, n, format!("accepted: {}", d.ty.accepted()))),
            None => Err(wrong_type(d, noise, v)),
        },
        _ => Err(wrong_type(d, noise, v)),
    }
}

fn as_float(d: &'static ParamDef, noise: &str, v: &ParamValue) -> Result<f64> {
    match v {
        ParamValue::Float(x) if x.is_finite() => Ok(*x),
        ParamValue::Int(n) => Ok(*n as f64),
        _ => Err(wrong_type(d, noise, v)),
    }
}

fn as_bool(d: &'static ParamDef, noise: &str, v: &ParamValue) -> Result<bool> {
    match v {
        ParamValue::Bool(b) => Ok(*b),
        _ => Err(wrong_type(d, noise, v)),
    }
}

fn as_choice<'v>(d: &'static ParamDef, noise: &str, v: &'v ParamValue) -> Result<&'v str> {
    let ParamType::Choice(names) = d.ty else { unreachable!("{} is not a choice", d.key) };
    match v {
        ParamValue::Text(s) if names.contains(&s.as_str()) => Ok(s),
        _ => Err(wrong_type(d, noise, v)),
    }
}

/// The [`Param`] whose value checks live in the noise (or the fractal), by key.
fn param_of(key: &str) -> Option<Param> {
    Param::ALL.iter().copied().find(|p| p.key() == key)
}

/// The noise spec of `noise` with the parameters given (the rest at their defaults), checked:
/// every key is the noise's, of its type and range, and the noise builds with those values.
/// A parameter that needs a fractal is refused without one, after the values' own checks.
pub fn noise_spec(noise: &str, given: &Given) -> Result<NoiseSpec> {
    let mut kind = NoiseKind::by_name(noise)?;
    let mut cell_size = int_default("cell_size") as u32;
    let mut seed = int_default("seed") as u32;
    let mut fractal = Fractal::default();
    let mut octaves = int_default("octaves") as u32;
    let mut gradients_given = false;
    for (key, v) in given {
        let Some(d) = def(key) else {
            return Err(Error::NotAccepted {
                keys: vec![],
                noise: noise.into(),
                why: NotAccepted::Unknown(key.clone()),
            });
        };
        if !d.applies_to(noise) {
            return Err(not_accepted(d.key, noise, NotAccepted::OtherNoise));
        }
        match d.key {
            "cell_size" => cell_size = as_int(d, noise, v)? as u32,
            "seed" => seed = as_int(d, noise, v)? as u32,
            "fractal" => {
                fractal.mode = match as_choice(d, noise, v)? {
                    "fbm" => FractalMode::Fbm,
                    "turbulence" => FractalMode::Turbulence,
                    _ => FractalMode::None,
                }
            }
            "octaves" => octaves = as_int(d, noise, v)? as u32,
            "lacunarity" => fractal.lacunarity = as_int(d, noise, v)? as u32,
            "gain" => fractal.gain = as_float(d, noise, v)? as f32,
            _ => set_own(&mut kind, d, v)?,
        }
        gradients_given |= d.key == "gradients";
    }
    // Perlin's own table brings his own gradients unless others are named.
    if let NoiseKind::Perlin { table, gradients } = &mut kind {
        if !gradients_given {
            *gradients = table.default_gradients();
        }
    }
    fractal.octaves = if fractal.mode == FractalMode::None { 1 } else { octaves };
    let mut spec = NoiseSpec::new(kind, cell_size, seed);
    spec.fractal = fractal;
    // Builds the noise once without tiling (cheap), so bad values are refused before any
    // tiling checks or work.
    Field::new(&spec, &Addressing::Unbounded)?;
    if spec.fractal.mode == FractalMode::None {
        let keys: Vec<&'static str> =
            PARAMS.iter().filter(|d| d.needs_fractal && given.contains_key(d.key)).map(|d| d.key).collect();
        if !keys.is_empty() {
            return Err(Error::NotAccepted { keys, noise: noise.into(), why: NotAccepted::NeedsFractal });
        }
    }
    Ok(spec)
}

/// Set one of the noise's own parameters (the key is the noise's: checked by the caller).
fn set_own(kind: &mut NoiseKind, d: &'static ParamDef, v: &ParamValue) -> Result<()> {
    let noise = kind.name();
    match (kind, d.key) {
        (NoiseKind::Perlin { table, .. }, "table") => {
            *table = if as_choice(d, noise, v)? == "reference" { PerlinTable::Reference } else { PerlinTable::Seeded }
        }
        (
            NoiseKind::Perlin { gradients, .. }
            | NoiseKind::PerlinXor { gradients }
            | NoiseKind::Olano { gradients, .. },
            "gradients",
        ) => *gradients = if as_choice(d, noise, v)? == "cube" { Gradients2::Cube } else { Gradients2::Isotropic },
        (NoiseKind::Olano { modulus, .. }, "modulus") => *modulus = as_int(d, noise, v)? as u32,
        (NoiseKind::Gabor { magnitude, .. } | NoiseKind::GaborIsotropic { magnitude, .. }, "magnitude") => {
            *magnitude = as_float(d, noise, v)?
        }
        (NoiseKind::Gabor { a, .. } | NoiseKind::GaborIsotropic { a, .. }, "a") => *a = Some(as_float(d, noise, v)?),
        (NoiseKind::Gabor { f0, .. } | NoiseKind::GaborIsotropic { f0, .. }, "f0") => *f0 = as_float(d, noise, v)?,
        (NoiseKind::Gabor { omega0, .. }, "omega0") => *omega0 = as_float(d, noise, v)?,
        (NoiseKind::Gabor { impulses, .. } | NoiseKind::GaborIsotropic { impulses, .. }, "impulses") => {
            *impulses = as_float(d, noise, v)?
        }
        (NoiseKind::Worley { points, .. }, "points") => *points = as_float(d, noise, v)?,
        (NoiseKind::Worley { poisson, .. }, "poisson") => *poisson = as_bool(d, noise, v)?,
        (NoiseKind::Worley { metric, .. }, "metric") => *metric = WorleyMetric::by_name(as_choice(d, noise, v)?)?,
        (NoiseKind::Worley { output, .. }, "output") => *output = WorleyOutput::by_name(as_choice(d, noise, v)?)?,
        (_, key) => unreachable!("parameter {key} of {noise} is in the table but not set here (tested)"),
    }
    Ok(())
}

/// How a face spells parameters.
pub trait Spelling {
    /// The parameter's name as the user writes it (`--f0`, `f0`).
    fn name(&self, d: &ParamDef) -> String;
    /// The parameter as the source of a value, in a message's parentheses (`--f0`, `f0=...`).
    fn source(&self, d: &ParamDef) -> String {
        self.name(d)
    }
}

/// The table's own spelling: keys.
pub struct Keys;

impl Spelling for Keys {
    fn name(&self, d: &ParamDef) -> String {
        d.key.to_string()
    }
}

fn list(spell: &dyn Spelling, keys: impl Iterator<Item = &'static ParamDef>) -> String {
    keys.map(|d| spell.name(d)).collect::<Vec<_>>().join(", ")
}

/// A core error as a face shows it: parameters in the face's spelling. Every message of the
/// table's refusals is written here, once, for every face.
pub fn message(e: &Error, spell: &dyn Spelling) -> String {
    match e {
        Error::InvalidParameter { name, param: Some(p), value, accepted } => {
            format!("invalid {name} {value} ({}): {accepted}", spell.source(def_of(*p)))
        }
        Error::NotAccepted { keys, noise, why } => {
            let named: Vec<&'static ParamDef> = keys.iter().filter_map(|k| def(k)).collect();
            let names = list(spell, named.iter().copied());
            match why {
                NotAccepted::Unknown(key) => {
                    let all = list(spell, PARAMS.iter().filter(|d| d.applies_to(noise)));
                    format!("unknown parameter {key}; parameters of {noise}: {all}")
                }
                NotAccepted::OtherNoise => {
                    let d = named[0];
                    let owners = if d.noises.is_empty() { "every noise".into() } else { d.noises.join(", ") };
                    let own = list(spell, own_params(noise));
                    let own = if own.is_empty() {
                        let common = list(spell, PARAMS.iter().filter(|d| d.noises.is_empty()));
                        format!("none besides {common}")
                    } else {
                        own
                    };
                    format!("{names} is a parameter of {owners}, not of {noise}; parameters of {noise}: {own}")
                }
                NotAccepted::NeedsFractal => {
                    let fractal = spell.name(def("fractal").expect("fractal is in the table"));
                    let (verb, it) = if named.len() == 1 { ("has", "it") } else { ("have", "them") };
                    format!("{names} {verb} no effect without {fractal} fbm or {fractal} turbulence; leave {it} out")
                }
                NotAccepted::WrongType { value, accepted } => match named.first() {
                    Some(d) if !d.noises.is_empty() => format!("invalid {noise} {names} {value}: accepted: {accepted}"),
                    _ => format!("invalid {names} {value}: accepted: {accepted}"),
                },
            }
        }
        _ => e.to_string(),
    }
}

/// The table as Markdown, for the docs (`docs/noises.md` holds it; a test keeps it current).
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| key (recipes, Python, sidecar) | CLI flag | noises | accepted | default | what |\n|---|---|---|---|---|---|\n",
    );
    for d in PARAMS {
        let noises = if d.noises.is_empty() { "all".to_string() } else { d.noises.join(", ") };
        let accepted = match d.ty {
            ParamType::OptionalFloat => "a finite number, or none (derived)".to_string(),
            t => t.accepted(),
        };
        let fractal = if d.needs_fractal { " (with a fractal)" } else { "" };
        out.push_str(&format!(
            "| `{}` | `--{}` | {noises} | {accepted} | {} | {}{fractal} |\n",
            d.key,
            d.flag,
            d.default_text(),
            d.doc.replace('|', "\\|")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn given(pairs: &[(&str, ParamValue)]) -> Given {
        pairs.iter().map(|(k, v)| (k.to_string(), v.clone())).collect()
    }

    /// The table and the sidecar (serde of `NoiseKind`) name the same parameters, with the same
    /// defaults, for every noise.
    #[test]
    fn the_table_is_the_sidecar() {
        for noise in NoiseKind::NAMES {
            let object = serde_json::to_value(NoiseKind::by_name(noise).unwrap()).unwrap();
            let object = object.as_object().unwrap();
            let keys: Vec<&str> = object.keys().map(String::as_str).filter(|k| *k != "kind").collect();
            let mut own: Vec<&str> = own_params(noise).map(|d| d.key).collect();
            let mut keys = keys;
            keys.sort();
            own.sort();
            assert_eq!(keys, own, "{noise}");
            for d in own_params(noise) {
                let expected = match d.default {
                    ParamDefault::Bool(b) => serde_json::json!(b),
                    ParamDefault::Int(n) => serde_json::json!(n),
                    ParamDefault::Float(x) => serde_json::json!(x),
                    ParamDefault::Text(s) => serde_json::json!(s),
                    ParamDefault::Derived => serde_json::Value::Null,
                };
                assert_eq!(object[d.key], expected, "{noise} {}", d.key);
            }
        }
        let fractal = Fractal::default();
        assert_eq!(int_default("lacunarity"), fractal.lacunarity as i64);
        assert_eq!(def("gain").unwrap().default, ParamDefault::Float(fractal.gain as f64));
    }

    #[test]
    fn every_param_has_an_entry_and_a_setter() {
        for p in Param::ALL {
            assert!(def(p.key()).is_some(), "{p:?}");
        }
        for noise in NoiseKind::NAMES {
            for d in own_params(noise) {
                let v = match (d.ty, d.default) {
                    (ParamType::Choice(names), _) => ParamValue::Text(names[names.len() - 1].into()),
                    (_, ParamDefault::Int(n)) => ParamValue::Int(n),
                    (_, ParamDefault::Bool(b)) => ParamValue::Bool(!b),
                    (_, ParamDefault::Float(x)) => ParamValue::Float(x),
                    _ => continue,
                };
                let mut kind = NoiseKind::by_name(noise).unwrap();
                set_own(&mut kind, d, &v).unwrap();
            }
        }
    }

    #[test]
    fn refusals_name_the_parameter_in_the_faces_spelling() {
        struct Flags;
        impl Spelling for Flags {
            fn name(&self, d: &ParamDef) -> String {
                format!("--{}", d.flag)
            }
        }
        let e = noise_spec("perlin", &given(&[("points", ParamValue::Float(3.0))])).unwrap_err();
        assert_eq!(
            message(&e, &Flags),
            "--points is a parameter of worley, not of perlin; parameters of perlin: --table, --gradients"
        );
        let e = noise_spec("worley", &given(&[("output", ParamValue::Text("f9".into()))])).unwrap_err();
        assert!(message(&e, &Flags).starts_with("invalid worley --worley-output 'f9': accepted: one of f1, f2"), "{e}");
        let e = noise_spec("perlin", &given(&[("gain", ParamValue::Float(0.7)), ("octaves", ParamValue::Int(3))]))
            .unwrap_err();
        assert_eq!(
            message(&e, &Flags),
            "--octaves, --gain have no effect without --fractal fbm or --fractal turbulence; leave them out"
        );
        let e = noise_spec("gabor", &given(&[("f0", ParamValue::Float(-1.0))])).unwrap_err();
        assert!(message(&e, &Flags).starts_with("invalid gabor frequency f0 -1 (--f0): "), "{}", message(&e, &Flags));
        let e = noise_spec("olano", &given(&[("modulus", ParamValue::Int(70000))])).unwrap_err();
        assert!(message(&e, &Keys).starts_with("invalid olano modulus 70000 (modulus): "), "{}", message(&e, &Keys));
    }

    #[test]
    fn defaults_given_explicitly_change_nothing() {
        for noise in NoiseKind::NAMES {
            let mut all = Given::new();
            for d in PARAMS.iter().filter(|d| d.applies_to(noise) && !d.needs_fractal) {
                let v = match d.default {
                    ParamDefault::Bool(b) => ParamValue::Bool(b),
                    ParamDefault::Int(n) => ParamValue::Int(n),
                    ParamDefault::Float(x) => ParamValue::Float(x),
                    ParamDefault::Text(s) => ParamValue::Text(s.into()),
                    ParamDefault::Derived => continue,
                };
                all.insert(d.key.into(), v);
            }
            assert_eq!(noise_spec(noise, &all).unwrap(), noise_spec(noise, &Given::new()).unwrap(), "{noise}");
        }
    }
}
