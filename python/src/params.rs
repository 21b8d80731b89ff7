//! Parameters, as the CLI reads them: keyword arguments to the core's specs.

use crate::prelude::*;

/// The default parameters of a noise, as its sidecar object (with `kind`).
pub(crate) fn default_object(noise: &str) -> Option<Map<String, Value>> {
    let kind = NoiseKind::by_name(noise).ok()?;
    match serde_json::to_value(&kind).expect("noise kinds serialise") {
        Value::Object(m) => Some(m),
        _ => None,
    }
}

/// The parameter names of a noise: the serde field names of its `NoiseKind` variant.
pub(crate) fn noise_fields(noise: &str) -> Vec<String> {
    default_object(noise).map(|m| m.keys().filter(|k| *k != "kind").cloned().collect()).unwrap_or_default()
}

/// A Python value for a noise parameter as JSON, typed like the parameter's default.
pub(crate) fn param_json(o: &Opts<'_>, key: &str, v: &Bound<'_, PyAny>, default: &Value) -> PyResult<Value> {
    Ok(match default {
        Value::Bool(_) => {
            if !v.is_instance_of::<PyBool>() {
                return Err(PyTypeError::new_err(format!("{key} must be a bool, not {}", type_name(v))));
            }
            Value::Bool(v.extract()?)
        }
        Value::Number(n) if n.is_u64() || n.is_i64() => Value::from(o.int(key, v, 0, u32::MAX as i64)?),
        Value::Number(_) | Value::Null => Value::from(o.float(key, v)?),
        Value::String(_) => Value::String(
            v.extract::<String>()
                .map_err(|_| PyTypeError::new_err(format!("{key} must be a str, not {}", type_name(v))))?,
        ),
        _ => return Err(PyTypeError::new_err(format!("parameter {key} cannot be set from Python"))),
    })
}

/// The noise kind with the parameters given, by patching its default sidecar object: every
/// parameter the core has is settable by its serde name, with no list kept here.
pub(crate) fn noise_kind(noise: &str, o: &Opts<'_>) -> PyResult<NoiseKind> {
    let kind = NoiseKind::by_name(noise).map_err(core_err)?;
    let mut obj = default_object(noise).expect("known noise");
    let gradients_given = o.has("gradients")?;
    for key in noise_fields(noise) {
        let Some(v) = o.take(&key)? else { continue };
        let value = param_json(o, &key, &v, &obj[&key])?;
        if let (NoiseKind::Worley { .. }, Value::String(s)) = (&kind, &value) {
            // The core's own parsers, for the CLI's messages.
            match key.as_str() {
                "metric" => drop(WorleyMetric::by_name(s).map_err(core_err)?),
                "output" => drop(WorleyOutput::by_name(s).map_err(core_err)?),
                _ => {}
            }
        }
        let mut trial = obj.clone();
        trial.insert(key.clone(), value);
        if let Err(e) = serde_json::from_value::<NoiseKind>(Value::Object(trial.clone())) {
            return Err(value_err(format!("invalid {noise} parameter {key} {}: {e}", repr(&v))));
        }
        obj = trial;
    }
    let mut kind: NoiseKind = serde_json::from_value(Value::Object(obj))
        .map_err(|e| value_err(format!("invalid {noise} parameters: {e}")))?;
    // As the CLI: Perlin's own table brings his own gradients unless others are named.
    if let NoiseKind::Perlin { table, gradients } = &mut kind {
        if !gradients_given {
            *gradients = table.default_gradients();
        }
    }
    Ok(kind)
}

/// The CLI's `NoiseArgs::spec`: noise, cell size, seed and fractal settings.
pub(crate) fn noise_spec(noise: &str, o: &Opts<'_>) -> PyResult<NoiseSpec> {
    let kind = noise_kind(noise, o)?;
    let cell_size = o.u32("cell_size", 16)?;
    let seed = o.u32("seed", 0)?;
    let mode = match o.string("fractal", "none")?.as_str() {
        "none" => FractalMode::None,
        "fbm" => FractalMode::Fbm,
        "turbulence" => FractalMode::Turbulence,
        s => return Err(value_err(format!("invalid fractal '{s}': accepted: none, fbm, turbulence"))),
    };
    let octaves = o.u32("octaves", 4)?;
    let lacunarity = o.u32("lacunarity", 2)?;
    let gain = o.f32("gain", 0.5)?;
    let mut spec = NoiseSpec::new(kind, cell_size, seed);
    spec.fractal = Fractal { mode, octaves: if mode == FractalMode::None { 1 } else { octaves }, lacunarity, gain };
    // As the CLI: build the noise once without tiling (cheap), so bad parameter values are
    // reported, with their keyword, before any tiling checks or work.
    Field::new(&spec, &Addressing::Unbounded).map_err(param_err)?;
    Ok(spec)
}

/// The CLI's `TilingArgs::spec`.
pub(crate) fn tiling(o: &Opts<'_>) -> PyResult<TilingSpec> {
    let t = TilingSpec { colours: o.u32("colors", 2)?, tile_size: o.u32("tile_size", 128)?, band: o.opt_u32("band")? };
    t.layout().map_err(core_err)?;
    Ok(t)
}

/// The CLI's `MappingArgs::build`.
pub(crate) fn mapping(o: &Opts<'_>, colours: u32, default_seed: u32) -> PyResult<TileMapping> {
    let spec: MappingSpec = o.string("mapping", "pcg")?.parse().map_err(core_err)?;
    let seed = o.opt_u32("mapping_seed")?.unwrap_or(default_seed);
    TileMapping::new(&spec, colours, seed).map_err(core_err)
}

pub(crate) fn render_path(o: &Opts<'_>) -> PyResult<RenderPath> {
    match o.string("path", "optimized")?.as_str() {
        "optimized" => Ok(RenderPath::Optimized),
        "default" => Ok(RenderPath::Default),
        s => Err(value_err(format!("invalid path '{s}': accepted: optimized, default"))),
    }
}

pub(crate) fn memory_limit(o: &Opts<'_>) -> PyResult<u64> {
    Ok(o.u64("max_memory_mib", 4096)?.saturating_mul(1 << 20))
}

pub(crate) const ADDRESSING_HELP: &str = "accepted: unbounded, periodic:P (P a period in pixels), wang-map, wang-plane";

/// The CLI's `--addressing`; tiling and mapping parameters only where they apply.
pub(crate) fn addressing(o: &Opts<'_>, spec: &NoiseSpec) -> PyResult<(Addressing, Option<Addressing3>, String)> {
    let name = o.string("addressing", "unbounded")?;
    let wang = name == "wang-map" || name == "wang-plane";
    for key in ["colors", "tile_size", "band"] {
        if !wang && o.has(key)? {
            return Err(PyTypeError::new_err(format!(
                "{key} applies to addressing wang-map and wang-plane only, not {name}"
            )));
        }
    }
    for key in ["mapping", "mapping_seed"] {
        if name != "wang-plane" && o.has(key)? {
            return Err(PyTypeError::new_err(format!("{key} applies to addressing wang-plane only, not {name}")));
        }
    }
    let pair = match name.as_str() {
        "unbounded" => (Addressing::Unbounded, Some(Addressing3::Unbounded)),
        "wang-map" => (Addressing::WangMap(tiling(o)?), None),
        "wang-plane" => {
            let t = tiling(o)?;
            let m = mapping(o, t.colours, spec.seed)?;
            (Addressing::WangPlane(t, m), None)
        }
        s => match s.strip_prefix("periodic:").map(str::parse::<u32>) {
            Some(Ok(p)) => (Addressing::Periodic { period: p }, Some(Addressing3::Periodic { period: p })),
            _ => return Err(value_err(format!("invalid addressing '{s}': {ADDRESSING_HELP}"))),
        },
    };
    Ok((pair.0, pair.1, name))
}

pub(crate) fn format_named(name: &str) -> PyResult<Format> {
    name.parse::<Format>().map_err(io_err)
}
