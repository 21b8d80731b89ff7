//! Maps and planes: generate, render, plane, tile edges, files.

use crate::prelude::*;
use wangnoise::tiling::{CornerLayout, Placement, Tile, TileKind};

/// Generate a Wang map: (float32 array, sidecar JSON text).
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
pub(crate) fn generate<'py>(
    py: Python<'py>,
    noise: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyArray2<f32>>, String)> {
    let o = Opts::new(py, "generate", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    let tiling = tiling(&o)?;
    let format = format_named(&o.string("format", "npy")?)?;
    let range_arg = o.string("range", "nominal")?;
    if range_arg != "nominal" && range_arg != "measured" {
        return Err(value_err(format!("invalid range '{range_arg}': accepted: nominal, measured")));
    }
    let path = render_path(&o)?;
    let limit = memory_limit(&o)?;
    o.finish()?;

    let (side, width) = (tiling.map_side(), tiling.map_width());
    check_memory("a Wang map", width, side, 1, limit).map_err(core_err)?;
    let field = Field::new(&spec, &Addressing::WangMap(tiling)).map_err(core_err)?;
    let band = tiling.band.unwrap_or(spec.noise.reach().min_band());
    let data = compute(py, || render_map(&field, &tiling, path, None))?;
    let range = if range_arg == "nominal" {
        let (lo, hi) = spec.noise.nominal_range();
        ValueRange::new(lo as f64, hi as f64)
    } else {
        ValueRange::measure(&data)
    }
    .map_err(io_err)?;
    let side = side as u32;
    let mut sidecar = Sidecar::new(
        noise_json(&spec),
        spec.seed,
        tiling.colors,
        tiling.tile_size,
        spec.cell_size,
        band,
        side,
        side,
        format,
        range,
    )
    .and_then(|s| s.with_tile_kind(tiling.kind))
    .and_then(|s| s.with_variants(tiling.variants))
    .map_err(io_err)?;
    sidecar.extra.insert("channels".into(), Value::from(1u32));
    let json = sidecar.to_json_string().map_err(io_err)?;
    let arr = Array2::from_shape_vec((side as usize, width as usize), data).map_err(|e| value_err(e.to_string()))?;
    Ok((arr.into_pyarray(py), json))
}

/// Render a `(width, height)` region of pixels whose top-left pixel is `origin`, under any
/// addressing.
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
pub(crate) fn render<'py>(
    py: Python<'py>,
    noise: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let o = Opts::new(py, "render", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    if !o.has("size")? {
        return Err(PyTypeError::new_err("render() needs size=(width, height) in pixels"));
    }
    let (w, h) = o.pair("size", (0, 0), 0, u32::MAX as i64)?;
    let (x0, y0) = o.pair("origin", (0, 0), i32::MIN as i64 * 4096, i32::MAX as i64 * 4096)?;
    let (addr, _, _) = addressing(&o, &spec)?;
    let path = render_path(&o)?;
    let limit = memory_limit(&o)?;
    o.finish()?;
    check_memory("a region", w as u64, h as u64, 1, limit).map_err(core_err)?;
    let field = Field::new(&spec, &addr).map_err(core_err)?;
    let (w, h) = (w as usize, h as usize);
    let data = compute(py, || render_region(&field, x0, y0, w, h, path, None))?;
    Ok(Array2::from_shape_vec((h, w), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py))
}

pub(crate) fn tiles_and_origin(o: &Opts<'_>) -> PyResult<((u32, u32), (i32, i32))> {
    let (tw, th) = o.pair("tiles", (8, 8), 0, u32::MAX as i64)?;
    if tw == 0 || th == 0 {
        return Err(value_err(format!("invalid tiles ({tw}, {th}): width and height must be at least 1")));
    }
    let (ox, oy) = o.pair("origin", (0, 0), i32::MIN as i64, i32::MAX as i64)?;
    Ok(((tw as u32, th as u32), (ox as i32, oy as i32)))
}

/// A region of the infinite plane, evaluated directly with Wang-plane addressing.
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
pub(crate) fn plane<'py>(
    py: Python<'py>,
    noise: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let o = Opts::new(py, "plane", kwargs)?;
    let ((tw, th), (ox, oy)) = tiles_and_origin(&o)?;
    let spec = noise_spec(noise, &o)?;
    let tiling = tiling(&o)?;
    let (w, h) = (tw as u64 * tiling.tile_size as u64, th as u64 * tiling.tile_size as u64);
    let limit = memory_limit(&o)?;
    check_memory("a plane", w, h, 1, limit).map_err(core_err)?;
    let mapping = mapping(&o, tiling.colors, spec.seed)?;
    o.finish()?;
    let field = Field::new(&spec, &Addressing::WangPlane(tiling, mapping)).map_err(core_err)?;
    let t = tiling.tile_size as i64;
    let (w, h) = (w as usize, h as usize);
    let data = compute(py, || render_region(&field, ox as i64 * t, oy as i64 * t, w, h, RenderPath::Optimized, None))?;
    Ok(Array2::from_shape_vec((h, w), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py))
}

/// A sidecar from JSON text, checked.
/// A map's sidecar from its JSON text, checked against the map array's shape; and the map's
/// channel count.
pub(crate) fn map_and_sidecar(shape: &[usize], meta: &str) -> PyResult<(Sidecar, usize)> {
    let s = sidecar_from(meta)?;
    let (mw, mh, ch) = image_shape(shape, "map")?;
    if (mw, mh) != (s.width as usize, s.height as usize) {
        return Err(value_err(format!(
            "map of shape {} does not match its sidecar, which says {}x{} pixels (width x height)",
            py_shape(shape),
            s.width,
            s.height
        )));
    }
    Ok((s, ch))
}

pub(crate) fn sidecar_from(meta: &str) -> PyResult<Sidecar> {
    let s = Sidecar::from_json_str(meta).map_err(io_err)?;
    s.validate().map_err(io_err)?;
    Ok(s)
}

/// A region of the infinite plane read from a map through a tile mapping.
#[pyfunction]
#[pyo3(signature = (map, meta, **kwargs))]
pub(crate) fn plane_from_map<'py>(
    py: Python<'py>,
    map: PyReadonlyArrayDyn<'py, f32>,
    meta: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts::new(py, "plane", kwargs)?;
    o.refuse_noise_params()?;
    let ((tw, th), (ox, oy)) = tiles_and_origin(&o)?;
    let (s, ch) = map_and_sidecar(map.shape(), meta)?;
    let tiling = s.tiling();
    let (w, h) = (tw as u64 * s.tile_size as u64, th as u64 * s.tile_size as u64);
    let limit = memory_limit(&o)?;
    check_memory("a plane", w, h, ch as u64, limit).map_err(core_err)?;
    let mapping = mapping(&o, s.colors, s.seed)?;
    o.finish()?;
    let data = map.as_slice()?;
    let sampler = WangSampler::new(data, ch, &tiling, &mapping).map_err(core_err)?;
    let t = s.tile_size as i64;
    let (w, h) = (w as usize, h as usize);
    let out = compute(py, || sampler.region(ox as i64 * t, oy as i64 * t, w, h))?;
    grey_or_rgb(py, out, w, h, ch)
}

/// The edge colors of a region of tiles: shape (th, tw, 4), columns W, E, N, S.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
pub(crate) fn tile_edges<'py>(
    py: Python<'py>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray3<u32>>> {
    let o = Opts::new(py, "tile_edges", kwargs)?;
    let ((tw, th), (ox, oy)) = tiles_and_origin(&o)?;
    let colors = o.u32("colors", TilingSpec::default().colors)?;
    let seed = o.u32("seed", 0)?;
    let mapping = mapping(&o, colors, seed)?;
    let kind: TileKind = o.string("tiles_kind", TileKind::Edge.name())?.parse().map_err(core_err)?;
    if kind == TileKind::Corner {
        CornerLayout::new(colors).map_err(core_err)?;
    }
    o.finish()?;
    let (tw, th) = (tw as usize, th as usize);
    if (tw as u64) * (th as u64) > 1 << 26 {
        return Err(value_err(format!("invalid tiles ({tw}, {th}): at most 2^26 tiles at once")));
    }
    let mut out = Vec::with_capacity(tw * th * 4);
    for y in 0..th {
        for x in 0..tw {
            let (tx, ty) = (ox.wrapping_add(x as i32), oy.wrapping_add(y as i32));
            // Corner tiles: each edge is the pair of its corners, as the sidecar's entries.
            let t = match kind {
                TileKind::Edge => mapping.tile(tx, ty),
                TileKind::Corner => {
                    let c = Placement::corner_tile(&mapping, tx, ty);
                    Tile {
                        w: c.nw * colors + c.sw,
                        e: c.ne * colors + c.se,
                        n: c.nw * colors + c.ne,
                        s: c.sw * colors + c.se,
                    }
                }
            };
            out.extend_from_slice(&[t.w, t.e, t.n, t.s]);
        }
    }
    Ok(Array3::from_shape_vec((th, tw, 4), out).map_err(|e| value_err(e.to_string()))?.into_pyarray(py))
}

/// Read a map and its sidecar: (float32 array, sidecar JSON text).
#[pyfunction]
pub(crate) fn load_map<'py>(
    py: Python<'py>,
    path: PathBuf,
    max_memory_mib: u64,
) -> PyResult<(Bound<'py, PyAny>, String)> {
    let limit = max_memory_mib.saturating_mul(1 << 20);
    let map = compute(py, || wangnoise_io::read_map_within(&path, limit))?.map_err(io_err)?;
    let json = map.sidecar.to_json_string().map_err(io_err)?;
    let img = map.image;
    Ok((grey_or_rgb(py, img.data, img.width, img.height, img.channels)?, json))
}

/// Write a map and its sidecar; the format comes from `format` or the path's extension and
/// sets the sidecar's `value.encoding`. Returns the sidecar's path.
#[pyfunction]
#[pyo3(signature = (path, map, meta, format=None))]
pub(crate) fn save_map<'py>(
    py: Python<'py>,
    path: PathBuf,
    map: PyReadonlyArrayDyn<'py, f32>,
    meta: &str,
    format: Option<&str>,
) -> PyResult<String> {
    let format = match format {
        Some(f) => {
            let f = format_named(f)?;
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            if !ext.eq_ignore_ascii_case(f.extension()) {
                return Err(value_err(format!(
                    "path {} does not end in .{} as format {} writes",
                    path.display(),
                    f.extension(),
                    f.name()
                )));
            }
            f
        }
        None => Format::from_path(&path).map_err(io_err)?,
    };
    let mut s = Sidecar::from_json_str(meta).map_err(io_err)?;
    let (w, h, ch) = image_shape(map.shape(), "map")?;
    // Facts of the file being written, as the CLI records them.
    s.value.encoding = format.encoding().to_string();
    s.image = None;
    s.extra.insert("channels".into(), Value::from(ch as u64));
    let img = MapImage::new(w, h, ch, map.as_slice()?.to_vec()).map_err(io_err)?;
    compute(py, || wangnoise_io::write_map(&path, &img, &s, format))?.map_err(io_err)?;
    Ok(wangnoise_io::sidecar_path_for(&path).to_string_lossy().into_owned())
}

/// The default parameters of a noise as JSON text (its sidecar `noise` object without
/// `kind` and `fractal`).
#[pyfunction]
pub(crate) fn noise_defaults(noise: &str) -> PyResult<String> {
    NoiseKind::by_name(noise).map_err(core_err)?;
    let mut m = default_object(noise).expect("known noise");
    m.remove("kind");
    Ok(Value::Object(m).to_string())
}

/// The core's parameter table as JSON text: a list of entries with `key`, `type` (`bool`,
/// `int`, `float`, `optional-float`, `choice`), `min`/`max` or `choices`, `default` (`null`
/// where derived), `noises` (empty: every noise), `needs_fractal` and `doc`.
#[pyfunction]
pub(crate) fn param_table() -> String {
    let entries: Vec<Value> = PARAMS
        .iter()
        .map(|d| {
            let mut e = serde_json::json!({
                "key": d.key,
                "default": match d.default {
                    ParamDefault::Bool(b) => Value::from(b),
                    ParamDefault::Int(n) => Value::from(n),
                    ParamDefault::Float(x) => Value::from(x),
                    ParamDefault::Text(s) => Value::from(s),
                    ParamDefault::Derived => Value::Null,
                },
                "noises": d.noises,
                "needs_fractal": d.needs_fractal,
                "doc": d.doc,
            });
            let (ty, extra) = match d.ty {
                ParamType::Bool => ("bool", None),
                ParamType::Int { min, max } => ("int", Some(serde_json::json!({"min": min, "max": max}))),
                ParamType::Float => ("float", None),
                ParamType::OptionalFloat => ("optional-float", None),
                ParamType::Choice(names) => ("choice", Some(serde_json::json!({ "choices": names }))),
            };
            e["type"] = Value::from(ty);
            if let Some(Value::Object(m)) = extra {
                e.as_object_mut().expect("an object").extend(m);
            }
            e
        })
        .collect();
    Value::Array(entries).to_string()
}

/// Checks a sidecar (JSON text) and returns the noise spec it describes as JSON text.
#[pyfunction]
pub(crate) fn check_sidecar(meta: &str) -> PyResult<String> {
    let s = sidecar_from(meta)?;
    let spec = wangnoise_io::spec_from_sidecar(&s).map_err(io_err)?;
    Ok(serde_json::to_string(&spec).expect("specs serialise"))
}
