//! Solid noise: blocks of the Wang solid (`volume`) and the cube map (`cube_map`), as float32
//! arrays of shape `(z, y, x)`.

use crate::prelude::*;
use wangnoise::solid::reach3_of;
use wangnoise::solid::volume::{check_volume_memory, render_cube_map, render_volume};

/// Three integers (a sequence, or one int for all three), each in `lo..=hi`.
fn triple(o: &Opts<'_>, key: &str, default: [i64; 3], lo: i64, hi: i64) -> PyResult<[i64; 3]> {
    let Some(v) = o.take(key)? else { return Ok(default) };
    if v.is_instance_of::<PyInt>() && !v.is_instance_of::<PyBool>() {
        let n = o.int(key, &v, lo, hi)?;
        return Ok([n; 3]);
    }
    if v.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(format!("{key} must be three integers, not str")));
    }
    let items: Vec<Bound<'_, PyAny>> = v
        .try_iter()
        .and_then(|it| it.collect::<PyResult<Vec<_>>>())
        .map_err(|_| PyTypeError::new_err(format!("{key} must be three integers (x, y, z)")))?;
    if items.len() != 3 {
        return Err(value_err(format!("invalid {key} of {} items: expected three integers (x, y, z)", items.len())));
    }
    Ok([o.int(key, &items[0], lo, hi)?, o.int(key, &items[1], lo, hi)?, o.int(key, &items[2], lo, hi)?])
}

/// The cube set, the CLI's `cube-map`/`volume` defaults (2 colors, cubes of 32 voxels).
fn cube_tiling(o: &Opts<'_>) -> PyResult<TilingSpec> {
    let t = TilingSpec {
        colors: o.u32("colors", 2)?,
        tile_size: o.u32("tile_size", 32)?,
        band: o.opt_u32("band")?,
        ..TilingSpec::default()
    };
    t.layout().map_err(core_err)?;
    if t.tile_size == 0 {
        return Err(value_err("invalid tile size 0 (tile_size): accepted: at least 1 voxel"));
    }
    Ok(t)
}

fn to_array<'py>(py: Python<'py>, size: [usize; 3], data: Vec<f32>) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let arr = Array3::from_shape_vec((size[2], size[1], size[0]), data).map_err(|e| value_err(e.to_string()))?;
    Ok(arr.into_pyarray(py))
}

/// A block of `cubes` cubes from cube `origin` of the Wang solid (or unbounded, periodic, the
/// cube map): the CLI's `volume`.
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
pub(crate) fn volume<'py>(
    py: Python<'py>,
    noise: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let o = Opts::new(py, "volume", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    reach3_of(&spec.noise).map_err(core_err)?;
    let cubes = triple(&o, "cubes", [2; 3], 1, i32::MAX as i64)?;
    let origin = triple(&o, "origin", [0; 3], i32::MIN as i64, i32::MAX as i64)?;
    let text = o.string("addressing", "wang-solid")?;
    let name = Addressing3::parse_volume_name(&text).map_err(core_err)?;
    let tiling = cube_tiling(&o)?;
    let mapping = if name == AddressingName::WangPlane {
        let spec_m: MappingSpec = o.string("mapping", "pcg")?.parse().map_err(core_err)?;
        Some((spec_m, o.opt_u32("mapping_seed")?.unwrap_or(spec.seed)))
    } else {
        for key in ["mapping", "mapping_seed"] {
            if o.has(key)? {
                return Err(PyTypeError::new_err(format!("{key} applies to addressing wang-solid only, not {text}")));
            }
        }
        None
    };
    let limit = memory_limit(&o)?;
    o.finish()?;
    let t = tiling.tile_size as i64;
    for k in 0..3 {
        if origin[k] + cubes[k] - 1 > i32::MAX as i64 {
            return Err(value_err(format!(
                "invalid origin {origin:?} with cubes {cubes:?}: past the largest 32-bit cube index"
            )));
        }
    }
    let size = cubes.map(|c| c as u64 * t as u64);
    check_volume_memory("a volume", size, limit).map_err(core_err)?;
    let a3 = Addressing3::for_name(name, tiling, mapping.as_ref().map(|(s, seed)| (s, *seed))).map_err(core_err)?;
    let field = Field3::new(&spec, a3).map_err(core_err)?;
    let size = size.map(|v| v as usize);
    let data = compute(py, || render_volume(&field, origin.map(|v| v * t), size))?;
    to_array(py, size, data)
}

/// The cube map of all `K^6` cubes: (float32 array of shape `(z, y, x)`, sidecar JSON text).
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
pub(crate) fn cube_map<'py>(
    py: Python<'py>,
    noise: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyArray3<f32>>, String)> {
    let o = Opts::new(py, "cube_map", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    let reach = reach3_of(&spec.noise).map_err(core_err)?;
    let tiling = cube_tiling(&o)?;
    let limit = memory_limit(&o)?;
    o.finish()?;
    let side = tiling.map_side();
    check_volume_memory("a cube map", [side; 3], limit).map_err(core_err)?;
    let field = Field3::new(&spec, Addressing3::WangMap(tiling)).map_err(core_err)?;
    let data = compute(py, || render_cube_map(&field, &tiling))?;
    let (lo, hi) = match spec.noise {
        NoiseKind::Worley { output: wangnoise::noise::WorleyOutput::CellId, .. } => (0.0, 1.0),
        NoiseKind::Worley { .. } => (0.0, reach.min_band() as f64),
        ref n => {
            let (lo, hi) = n.nominal_range();
            (lo as f64, hi as f64)
        }
    };
    let range = ValueRange::new(lo, hi).map_err(io_err)?;
    let band = tiling.band.unwrap_or(reach.min_band());
    let mut s = wangnoise_io::CubeSidecar::new(
        noise_json(&spec),
        spec.seed,
        tiling.colors,
        tiling.tile_size,
        spec.cell_size,
        band,
        range,
    )
    .map_err(io_err)?;
    s.image = String::new();
    let json = serde_json::to_string_pretty(&s).map_err(|e| value_err(e.to_string()))?;
    to_array(py, [side as usize; 3], data).map(|a| (a, json))
}

/// Read a cube map the CLI wrote (its `.json` sidecar or its `.npy`): (float32 array of shape
/// `(z, y, x)`, sidecar JSON text), the volume checked against the sidecar (size, CRC).
#[pyfunction]
pub(crate) fn load_cube_map<'py>(
    py: Python<'py>,
    path: PathBuf,
    max_memory_mib: u64,
) -> PyResult<(Bound<'py, PyArray3<f32>>, String)> {
    let limit = max_memory_mib.saturating_mul(1 << 20);
    let (s, v) = compute(py, || wangnoise_io::read_cube_map(&path, limit))?.map_err(io_err)?;
    let json = serde_json::to_string_pretty(&s).map_err(|e| value_err(e.to_string()))?;
    to_array(py, v.size, v.data).map(|a| (a, json))
}
