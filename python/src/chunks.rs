//! Planes in chunks (`wangnoise.dask`): region attributes and one chunk's render.

use crate::prelude::*;

/// The `(width, height)` and `(x, y)` of a region that may be larger than one array (a whole
/// plane that is rendered in chunks): 64-bit sizes and origins.
pub(crate) fn big_region(o: &Opts<'_>) -> PyResult<((u64, u64), (i64, i64))> {
    if !o.has("size")? {
        return Err(PyTypeError::new_err("needs size=(width, height) in pixels"));
    }
    let (w, h) = o.pair("size", (0, 0), 0, i64::MAX)?;
    let (x0, y0) = o.pair("origin", (0, 0), i64::MIN / 2, i64::MAX / 2)?;
    Ok(((w as u64, h as u64), (x0, y0)))
}

/// The `wangnoise` attributes of a Zarr store of a region rendered by `render` with these
/// arguments (JSON text), after checking them and that the region lies where coordinates are
/// exact. Takes `render`'s keywords, with a 64-bit `size`.
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
pub(crate) fn region_attrs<'py>(py: Python<'py>, noise: &str, kwargs: Option<&Bound<'py, PyDict>>) -> PyResult<String> {
    let o = Opts::new(py, "plane", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    let ((w, h), (x0, y0)) = big_region(&o)?;
    // The names as given, before `addressing` takes and checks them.
    let peek = |k: &str| -> PyResult<Option<Bound<'py, PyAny>>> { Ok(o.d.get_item(k)?.filter(|v| !v.is_none())) };
    let mapping_name = match peek("mapping")? {
        Some(v) => v.extract::<String>().unwrap_or_default(),
        None => MappingSpec::default().to_string(),
    };
    let mapping_seed = match peek("mapping_seed")? {
        Some(v) => v.extract::<u32>().ok(),
        None => None,
    };
    let (addr, _, name) = addressing(&o, &spec)?;
    render_path(&o)?;
    memory_limit(&o)?;
    o.finish()?;
    let field = Field::new(&spec, &addr).map_err(core_err)?;
    check_region(&field, x0, y0, w.min(i64::MAX as u64) as usize, h.min(i64::MAX as u64) as usize).map_err(core_err)?;
    let band = |t: &TilingSpec| TilingSpec { band: Some(t.band.unwrap_or(spec.noise.reach().min_band())), ..*t };
    let (tiling, mapping) = match &addr {
        Addressing::WangMap(t) => (Some(band(t)), None),
        Addressing::WangPlane(t, _) => {
            let m: MappingSpec = mapping_name.parse().map_err(core_err)?;
            (Some(band(t)), Some((m.to_string(), mapping_seed.unwrap_or(spec.seed))))
        }
        _ => (None, None),
    };
    let (lo, hi) = spec.noise.nominal_range();
    let record = PlaneRecord {
        spec,
        addressing: name,
        tiling,
        mapping,
        origin: (x0, y0),
        value: (lo as f64, hi as f64, "nominal"),
        map: None,
    };
    Ok(record.attributes().to_string())
}

/// A `(width, height)` region with top-left plane pixel `origin`, read from a map through a
/// tile mapping (nearest), and the `wangnoise` attributes of a store of the region that
/// starts at `plane_origin` (JSON text). With `attrs_only`, the region is not read.
#[pyfunction]
#[pyo3(signature = (map, meta, attrs_only=false, **kwargs))]
pub(crate) fn map_region<'py>(
    py: Python<'py>,
    map: PyReadonlyArrayDyn<'py, f32>,
    meta: &str,
    attrs_only: bool,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Option<Bound<'py, PyAny>>, String)> {
    let o = Opts::new(py, "plane", kwargs)?;
    o.refuse_noise_params()?;
    let ((w, h), (x0, y0)) = big_region(&o)?;
    let (s, ch) = map_and_sidecar(map.shape(), meta)?;
    let given_name = o.d.get_item("mapping")?.filter(|v| !v.is_none());
    let given_seed = o.d.get_item("mapping_seed")?.filter(|v| !v.is_none());
    // Checks both (types and values) before they are read again for the record.
    let mapping = mapping(&o, s.colors, s.seed)?;
    let mapping_name: MappingSpec = match given_name {
        Some(v) => v.extract::<String>()?.parse().map_err(core_err)?,
        None => MappingSpec::default(),
    };
    let seed = match given_seed {
        Some(v) => v.extract::<u32>()?,
        None => s.seed,
    };
    let limit = memory_limit(&o)?;
    o.finish()?;
    let spec = wangnoise_io::spec_from_sidecar(&s).map_err(io_err)?;
    let record = PlaneRecord {
        spec,
        addressing: "wang-plane".into(),
        tiling: Some(s.tiling()),
        mapping: Some((mapping_name.to_string(), seed)),
        origin: (x0, y0),
        value: (s.value.min, s.value.max, "map"),
        map: Some(serde_json::json!({
            "image": s.image,
            "encoding": s.value.encoding,
            "min": s.value.min,
            "max": s.value.max,
        })),
    };
    let attrs = record.attributes().to_string();
    if attrs_only {
        return Ok((None, attrs));
    }
    check_memory("a plane", w, h, ch as u64, limit).map_err(core_err)?;
    let tiling = s.tiling();
    let data = map.as_slice()?;
    let sampler = WangSampler::new(data, ch, &tiling, &mapping).map_err(core_err)?;
    let (w, h) = (w as usize, h as usize);
    let out = compute(py, || sampler.region(x0, y0, w, h))?;
    Ok((Some(grey_or_rgb(py, out, w, h, ch)?), attrs))
}
