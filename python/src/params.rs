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

/// A Python value for a parameter, typed by its table entry (a wrong type is a `TypeError`;
/// the value itself is the core's to check).
fn param_value(o: &Opts<'_>, d: &ParamDef, v: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    let key = d.key;
    Ok(match d.ty {
        ParamType::Bool => {
            if !v.is_instance_of::<PyBool>() {
                return Err(PyTypeError::new_err(format!("{key} must be a bool, not {}", type_name(v))));
            }
            ParamValue::Bool(v.extract()?)
        }
        ParamType::Int { .. } => ParamValue::Int(o.int(key, v, i64::MIN, i64::MAX)?),
        ParamType::Float | ParamType::OptionalFloat => ParamValue::Float(o.float(key, v)?),
        ParamType::Choice(_) => ParamValue::Text(
            v.extract::<String>()
                .map_err(|_| PyTypeError::new_err(format!("{key} must be a str, not {}", type_name(v))))?,
        ),
    })
}

/// The noise spec with the keywords given: every parameter of the core's table is a keyword
/// of the same name, taken here; the core checks them as it does the CLI's flags.
pub(crate) fn noise_spec(noise: &str, o: &Opts<'_>) -> PyResult<NoiseSpec> {
    NoiseKind::by_name(noise).map_err(core_err)?;
    let mut given = Given::new();
    for d in PARAMS {
        if let Some(v) = o.take(d.key)? {
            given.insert(d.key.to_string(), param_value(o, d, &v)?);
        }
    }
    wangnoise::params::noise_spec(noise, &given).map_err(core_err)
}

/// The CLI's `TilingArgs::spec`.
pub(crate) fn tiling(o: &Opts<'_>) -> PyResult<TilingSpec> {
    let d = TilingSpec::default();
    let t = TilingSpec {
        colors: o.u32("colors", d.colors)?,
        tile_size: o.u32("tile_size", d.tile_size)?,
        band: o.opt_u32("band")?,
        kind: o.string("tiles_kind", d.kind.name())?.parse().map_err(core_err)?,
        variants: o.u32("variants", d.variants)?,
    };
    t.layout().map_err(core_err)?;
    Ok(t)
}

/// The CLI's `MappingArgs::build`.
pub(crate) fn mapping(o: &Opts<'_>, colors: u32, default_seed: u32) -> PyResult<TileMapping> {
    Ok(mapping_with_spec(o, colors, default_seed)?.2)
}

/// [`mapping`] with the spec and seed it was built from (a cube mapping is built from them).
pub(crate) fn mapping_with_spec(
    o: &Opts<'_>,
    colors: u32,
    default_seed: u32,
) -> PyResult<(MappingSpec, u32, TileMapping)> {
    let spec: MappingSpec = o.string("mapping", &MappingSpec::default().to_string())?.parse().map_err(core_err)?;
    let seed = o.opt_u32("mapping_seed")?.unwrap_or(default_seed);
    let m = TileMapping::new(&spec, colors, seed).map_err(core_err)?;
    Ok((spec, seed, m))
}

pub(crate) fn render_path(o: &Opts<'_>) -> PyResult<RenderPath> {
    match o.string("path", "optimized")?.as_str() {
        "optimized" => Ok(RenderPath::Optimized),
        "default" => Ok(RenderPath::Default),
        s => Err(value_err(format!("invalid path '{s}': accepted: optimized, default"))),
    }
}

pub(crate) fn memory_limit(o: &Opts<'_>) -> PyResult<u64> {
    Ok(o.u64("max_memory_mib", wangnoise::raster::DEFAULT_MEMORY_LIMIT >> 20)?.saturating_mul(1 << 20))
}

/// The 3D addressing of the same name, or why there is none (a mapping without a 3D form):
/// refused only when 3D points come.
pub(crate) type Addressing3Or = std::result::Result<Addressing3, wangnoise::Error>;

/// The CLI's `--addressing`; tiling and mapping parameters only where they apply. With
/// wang-map the 3D addressing is the cube map, with wang-plane the Wang solid.
pub(crate) fn addressing(o: &Opts<'_>, spec: &NoiseSpec) -> PyResult<(Addressing, Addressing3Or, String)> {
    let text = o.string("addressing", "unbounded")?;
    let name: AddressingName = text.parse().map_err(core_err)?;
    let tiled = if name.has_tiles() { None } else { Some("wang-map and wang-plane") };
    let mapped = if name.has_mapping() { None } else { Some("wang-plane") };
    for (keys, applies) in [
        (&["colors", "tile_size", "band", "tiles_kind", "variants"][..], tiled),
        (&["mapping", "mapping_seed"][..], mapped),
    ] {
        for key in keys {
            if let (Some(only), true) = (applies, o.has(key)?) {
                return Err(PyTypeError::new_err(format!("{key} applies to addressing {only} only, not {text}")));
            }
        }
    }
    let t = if name.has_tiles() { tiling(o)? } else { TilingSpec::default() };
    let m = if name.has_mapping() { Some(mapping_with_spec(o, t.colors, spec.seed)?) } else { None };
    let a3 = Addressing3::for_name(name, t, m.as_ref().map(|(s, seed, _)| (s, *seed)));
    let (a2, _) = name.build(t, m.map(|m| m.2)).map_err(core_err)?;
    Ok((a2, a3, text))
}

pub(crate) fn format_named(name: &str) -> PyResult<Format> {
    name.parse::<Format>().map_err(io_err)
}
