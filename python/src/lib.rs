//! `wangnoise._wangnoise`: the Rust half of the `wangnoise` Python package. A thin layer over
//! the `wangnoise` core and the `wangnoise-io` file formats; the Python half (`__init__.py`)
//! adds docstrings, numpy broadcasting and `dict` sidecars.
//!
//! Every function takes its parameters as keyword arguments with the CLI's names
//! (`cell_size`, `tile_size`, `colors`, `mapping`, ...; noise parameters by the serde field
//! names of `NoiseKind`), applies the CLI's defaults to the ones not given, and refuses
//! unknown or inapplicable ones with a `TypeError`. Bad values raise `ValueError` with the
//! core's messages, the same text the CLI prints. All computation runs with the GIL released.

use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use numpy::ndarray::{Array2, Array3, ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArray2, PyArray3, PyArrayDyn, PyReadonlyArrayDyn};
use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyInt, PyString, PyTuple};
use rayon::prelude::*;
use serde_json::{Map, Value};

use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::noise::{WorleyMetric, WorleyOutput};
use wangnoise::raster::{check_memory, check_region, render_map, render_region, WangSampler};
use wangnoise::solid::{Addressing3, Field3};
use wangnoise::tiling::{MappingSpec, TileMapping};
use wangnoise_io::{noise_json, Format, IoError, MapImage, PlaneRecord, Sidecar, ValueRange, FORMAT_NAMES};

// ---------------------------------------------------------------------------------------------
// Errors

/// Core errors are bad parameters: `ValueError`, with the core's message. The memory refusal
/// names the Python argument instead of the CLI flag.
fn core_err(e: wangnoise::Error) -> PyErr {
    match e {
        e @ wangnoise::Error::TooLarge { .. } => PyValueError::new_err(format!("{e} (raise it with max_memory_mib=...)")),
        e => PyValueError::new_err(e.to_string()),
    }
}

/// File errors: the operating system's failures as `OSError` (`FileNotFoundError`,
/// `PermissionError`), bad content and bad parameters as `ValueError`.
fn io_err(e: IoError) -> PyErr {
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

fn value_err(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into())
}

// ---------------------------------------------------------------------------------------------
// Keyword arguments

/// The keyword arguments of one call: taken one by one, the rest refused by [`Opts::finish`].
struct Opts<'py> {
    func: &'static str,
    d: Bound<'py, PyDict>,
}

impl<'py> Opts<'py> {
    fn new(py: Python<'py>, func: &'static str, kwargs: Option<&Bound<'py, PyDict>>) -> PyResult<Self> {
        let d = match kwargs {
            Some(k) => k.copy()?,
            None => PyDict::new(py),
        };
        Ok(Opts { func, d })
    }

    /// The value of `key` if given and not `None` (`None` means "the default").
    fn take(&self, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let v = self.d.get_item(key)?;
        if v.is_some() {
            self.d.del_item(key)?;
        }
        Ok(v.filter(|v| !v.is_none()))
    }

    fn has(&self, key: &str) -> PyResult<bool> {
        Ok(self.d.get_item(key)?.is_some_and(|v| !v.is_none()))
    }

    fn int(&self, key: &str, v: &Bound<'py, PyAny>, lo: i64, hi: i64) -> PyResult<i64> {
        if v.is_instance_of::<PyBool>() {
            return Err(PyTypeError::new_err(format!("{key} must be an integer, not bool")));
        }
        match v.extract::<i64>() {
            Ok(n) if (lo..=hi).contains(&n) => Ok(n),
            Ok(n) => Err(value_err(format!("invalid {key} {n}: accepted: a whole number from {lo} to {hi}"))),
            Err(_) if v.is_instance_of::<PyInt>() => {
                Err(value_err(format!("invalid {key} {}: accepted: a whole number from {lo} to {hi}", repr(v))))
            }
            Err(_) => Err(PyTypeError::new_err(format!("{key} must be an integer, not {}", type_name(v)))),
        }
    }

    fn u32(&self, key: &str, default: u32) -> PyResult<u32> {
        Ok(self.opt_u32(key)?.unwrap_or(default))
    }

    fn opt_u32(&self, key: &str) -> PyResult<Option<u32>> {
        match self.take(key)? {
            None => Ok(None),
            Some(v) => Ok(Some(self.int(key, &v, 0, u32::MAX as i64)? as u32)),
        }
    }

    fn u64(&self, key: &str, default: u64) -> PyResult<u64> {
        match self.take(key)? {
            None => Ok(default),
            Some(v) => Ok(self.int(key, &v, 0, i64::MAX)? as u64),
        }
    }

    fn float(&self, key: &str, v: &Bound<'py, PyAny>) -> PyResult<f64> {
        if v.is_instance_of::<PyBool>() || v.is_instance_of::<PyString>() {
            return Err(PyTypeError::new_err(format!("{key} must be a number, not {}", type_name(v))));
        }
        let x: f64 =
            v.extract().map_err(|_| PyTypeError::new_err(format!("{key} must be a number, not {}", type_name(v))))?;
        if !x.is_finite() {
            return Err(value_err(format!("invalid {key} {x}: accepted: a finite number")));
        }
        Ok(x)
    }

    fn f32(&self, key: &str, default: f32) -> PyResult<f32> {
        match self.take(key)? {
            None => Ok(default),
            Some(v) => Ok(self.float(key, &v)? as f32),
        }
    }

    fn string(&self, key: &str, default: &str) -> PyResult<String> {
        match self.take(key)? {
            None => Ok(default.to_string()),
            Some(v) => v
                .extract::<String>()
                .map_err(|_| PyTypeError::new_err(format!("{key} must be a str, not {}", type_name(&v)))),
        }
    }

    /// A pair of integers `(a, b)`; a single integer `n` means `(n, n)`.
    fn pair(&self, key: &str, default: (i64, i64), lo: i64, hi: i64) -> PyResult<(i64, i64)> {
        let Some(v) = self.take(key)? else { return Ok(default) };
        if v.is_instance_of::<PyInt>() && !v.is_instance_of::<PyBool>() {
            let n = self.int(key, &v, lo, hi)?;
            return Ok((n, n));
        }
        if v.is_instance_of::<PyString>() {
            return Err(PyTypeError::new_err(format!("{key} must be a pair of integers, not str")));
        }
        let items: Vec<Bound<'py, PyAny>> = v
            .try_iter()
            .and_then(|it| it.collect::<PyResult<Vec<_>>>())
            .map_err(|_| PyTypeError::new_err(format!("{key} must be a pair of integers, not {}", type_name(&v))))?;
        if items.len() != 2 {
            return Err(value_err(format!("invalid {key} {}: expected a pair of integers", repr(&v))));
        }
        Ok((self.int(key, &items[0], lo, hi)?, self.int(key, &items[1], lo, hi)?))
    }

    /// Refuse what is left: a parameter of another noise, or an unknown keyword.
    fn finish(&self, noise: Option<&str>) -> PyResult<()> {
        let Some((key, _)) = self.d.iter().next() else { return Ok(()) };
        let key: String = key.extract()?;
        let owners = noises_with(&key);
        if let (Some(noise), false) = (noise, owners.is_empty()) {
            return Err(PyTypeError::new_err(format!(
                "{key} is a parameter of {}, not of {noise}; parameters of {noise}: {}",
                owners.join(", "),
                params_of(noise)
            )));
        }
        Err(PyTypeError::new_err(format!("{}() got an unexpected keyword argument '{key}'", self.func)))
    }

    /// Refuse the noise and tiling parameters where a map's sidecar fixes them.
    fn refuse_noise_params(&self) -> PyResult<()> {
        let fixed = ["cell_size", "seed", "fractal", "octaves", "lacunarity", "gain", "colors", "tile_size", "band"];
        let mut given = Vec::new();
        for (k, v) in self.d.iter() {
            let k: String = k.extract()?;
            if !v.is_none() && (fixed.contains(&k.as_str()) || !noises_with(&k).is_empty()) {
                given.push(k);
            }
        }
        if given.is_empty() {
            return Ok(());
        }
        Err(PyTypeError::new_err(format!(
            "{} cannot be used with a map: the map's sidecar fixes the noise and its parameters",
            given.join(", ")
        )))
    }
}

/// The noises that have a parameter of this name.
fn noises_with(key: &str) -> Vec<&'static str> {
    NoiseKind::NAMES.iter().copied().filter(|n| noise_fields(n).iter().any(|f| f == key)).collect()
}

/// The parameters of a noise, for messages.
fn params_of(noise: &str) -> String {
    let own = noise_fields(noise);
    if own.is_empty() {
        "none besides cell_size, seed and the fractal settings".into()
    } else {
        own.join(", ")
    }
}

// ---------------------------------------------------------------------------------------------
// Parameters, as the CLI reads them

/// The default parameters of a noise, as its sidecar object (with `kind`).
fn default_object(noise: &str) -> Option<Map<String, Value>> {
    let kind = NoiseKind::by_name(noise).ok()?;
    match serde_json::to_value(&kind).expect("noise kinds serialise") {
        Value::Object(m) => Some(m),
        _ => None,
    }
}

/// The parameter names of a noise: the serde field names of its `NoiseKind` variant.
fn noise_fields(noise: &str) -> Vec<String> {
    default_object(noise).map(|m| m.keys().filter(|k| *k != "kind").cloned().collect()).unwrap_or_default()
}

/// A Python value for a noise parameter as JSON, typed like the parameter's default.
fn param_json(o: &Opts<'_>, key: &str, v: &Bound<'_, PyAny>, default: &Value) -> PyResult<Value> {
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
fn noise_kind(noise: &str, o: &Opts<'_>) -> PyResult<NoiseKind> {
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
    let mut kind: NoiseKind =
        serde_json::from_value(Value::Object(obj)).map_err(|e| value_err(format!("invalid {noise} parameters: {e}")))?;
    // As the CLI: Perlin's own table brings his own gradients unless others are named.
    if let NoiseKind::Perlin { table, gradients } = &mut kind {
        if !gradients_given {
            *gradients = table.default_gradients();
        }
    }
    Ok(kind)
}

/// The CLI's `NoiseArgs::spec`: noise, cell size, seed and fractal settings.
fn noise_spec(noise: &str, o: &Opts<'_>) -> PyResult<NoiseSpec> {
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

/// The keyword that sets each parameter the core names (exhaustive: a new one must be named).
fn keyword_of(p: wangnoise::Param) -> &'static str {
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
fn param_err(e: wangnoise::Error) -> PyErr {
    match &e {
        wangnoise::Error::InvalidParameter { name, param: Some(p), value, accepted } => {
            value_err(format!("invalid {name} {value} ({}=...): {accepted}", keyword_of(*p)))
        }
        _ => core_err(e),
    }
}

/// The CLI's `TilingArgs::spec`.
fn tiling(o: &Opts<'_>) -> PyResult<TilingSpec> {
    let t = TilingSpec { colours: o.u32("colors", 2)?, tile_size: o.u32("tile_size", 128)?, band: o.opt_u32("band")? };
    t.layout().map_err(core_err)?;
    Ok(t)
}

/// The CLI's `MappingArgs::build`.
fn mapping(o: &Opts<'_>, colours: u32, default_seed: u32) -> PyResult<TileMapping> {
    let spec: MappingSpec = o.string("mapping", "pcg")?.parse().map_err(core_err)?;
    let seed = o.opt_u32("mapping_seed")?.unwrap_or(default_seed);
    TileMapping::new(&spec, colours, seed).map_err(core_err)
}

fn render_path(o: &Opts<'_>) -> PyResult<RenderPath> {
    match o.string("path", "optimized")?.as_str() {
        "optimized" => Ok(RenderPath::Optimized),
        "default" => Ok(RenderPath::Default),
        s => Err(value_err(format!("invalid path '{s}': accepted: optimized, default"))),
    }
}

fn memory_limit(o: &Opts<'_>) -> PyResult<u64> {
    Ok(o.u64("max_memory_mib", 4096)?.saturating_mul(1 << 20))
}

const ADDRESSING_HELP: &str = "accepted: unbounded, periodic:P (P a period in pixels), wang-map, wang-plane";

/// The CLI's `--addressing`; tiling and mapping parameters only where they apply.
fn addressing(o: &Opts<'_>, spec: &NoiseSpec) -> PyResult<(Addressing, Option<Addressing3>, String)> {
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

fn format_named(name: &str) -> PyResult<Format> {
    name.parse::<Format>().map_err(io_err)
}

// ---------------------------------------------------------------------------------------------
// Threads

/// Worker threads per call; 0 means rayon's global pool (all cores, or `RAYON_NUM_THREADS`).
static THREADS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Each calling thread has its own pools, so calls from several Python threads run side by
    /// side instead of queueing in one small pool. The last few thread counts are kept.
    static POOLS: RefCell<Vec<(usize, Arc<rayon::ThreadPool>)>> = const { RefCell::new(Vec::new()) };
}

const KEPT_POOLS: usize = 4;

fn pool(n: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    POOLS.with(|p| {
        let mut pools = p.borrow_mut();
        if let Some((_, pool)) = pools.iter().find(|(m, _)| *m == n) {
            return Ok(pool.clone());
        }
        let pool = Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .thread_name(|i| format!("wangnoise-{i}"))
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("cannot start {n} worker threads: {e}")))?,
        );
        if pools.len() == KEPT_POOLS {
            pools.remove(0);
        }
        pools.push((n, pool.clone()));
        Ok(pool)
    })
}

/// Run `f` with the GIL released, on the configured number of threads.
fn compute<T: Send, F: FnOnce() -> T + Send>(py: Python<'_>, f: F) -> PyResult<T> {
    let n = THREADS.load(Ordering::Relaxed);
    let pool = if n == 0 { None } else { Some(pool(n)?) };
    Ok(py.detach(move || match pool {
        Some(p) => p.install(f),
        None => f(),
    }))
}

/// Set the number of worker threads each call uses (`None`: all cores).
#[pyfunction]
#[pyo3(signature = (n=None))]
fn set_num_threads(n: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
    let n = match n.filter(|v| !v.is_none()) {
        None => 0,
        Some(v) => {
            if v.is_instance_of::<PyBool>() {
                return Err(PyTypeError::new_err("n must be an integer or None, not bool"));
            }
            let k: i64 = v
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("n must be an integer or None, not {}", type_name(v))))?;
            if !(1..=1024).contains(&k) {
                return Err(value_err(format!("invalid thread count {k}: accepted: 1 to 1024, or None for all cores")));
            }
            k as usize
        }
    };
    THREADS.store(n, Ordering::Relaxed);
    Ok(())
}

/// The number of worker threads each call uses.
#[pyfunction]
fn get_num_threads() -> usize {
    match THREADS.load(Ordering::Relaxed) {
        0 => rayon::current_num_threads(),
        n => n,
    }
}

// ---------------------------------------------------------------------------------------------
// Arrays

fn grey_or_rgb<'py>(py: Python<'py>, data: Vec<f32>, w: usize, h: usize, ch: usize) -> PyResult<Bound<'py, PyAny>> {
    Ok(if ch == 1 {
        Array2::from_shape_vec((h, w), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py).into_any()
    } else {
        Array3::from_shape_vec((h, w, ch), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py).into_any()
    })
}

/// A shape as Python prints it: `(3, 4)`, `(5,)`.
fn py_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// Width, height and channels of a map array of shape (h, w) or (h, w, c).
fn image_shape(shape: &[usize], what: &str) -> PyResult<(usize, usize, usize)> {
    match *shape {
        [h, w] => Ok((w, h, 1)),
        [h, w, c] if c == 1 || c == 3 => Ok((w, h, c)),
        _ => {
            let shape = py_shape(shape);
            Err(value_err(format!("invalid {what} of shape {shape}: expected (height, width) or (height, width, 3)")))
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The functions

/// Generate a Wang map: (float32 array, sidecar JSON text).
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
fn generate<'py>(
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
    o.finish(Some(noise))?;

    let side = tiling.map_side();
    check_memory("a Wang map", side, side, 1, limit).map_err(core_err)?;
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
        tiling.colours,
        tiling.tile_size,
        spec.cell_size,
        band,
        side,
        side,
        format,
        range,
    )
    .map_err(io_err)?;
    sidecar.extra.insert("channels".into(), Value::from(1u32));
    let json = sidecar.to_json_string().map_err(io_err)?;
    let arr = Array2::from_shape_vec((side as usize, side as usize), data).map_err(|e| value_err(e.to_string()))?;
    Ok((arr.into_pyarray(py), json))
}

/// Render a `(width, height)` region of pixels whose top-left pixel is `origin`, under any
/// addressing.
#[pyfunction]
#[pyo3(signature = (noise, **kwargs))]
fn render<'py>(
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
    o.finish(Some(noise))?;
    check_memory("a region", w as u64, h as u64, 1, limit).map_err(core_err)?;
    let field = Field::new(&spec, &addr).map_err(core_err)?;
    let (w, h) = (w as usize, h as usize);
    let data = compute(py, || render_region(&field, x0, y0, w, h, path, None))?;
    Ok(Array2::from_shape_vec((h, w), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py))
}

fn tiles_and_origin(o: &Opts<'_>) -> PyResult<((u32, u32), (i32, i32))> {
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
fn plane<'py>(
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
    let mapping = mapping(&o, tiling.colours, spec.seed)?;
    o.finish(Some(noise))?;
    let field = Field::new(&spec, &Addressing::WangPlane(tiling, mapping)).map_err(core_err)?;
    let t = tiling.tile_size as i64;
    let (w, h) = (w as usize, h as usize);
    let data = compute(py, || render_region(&field, ox as i64 * t, oy as i64 * t, w, h, RenderPath::Optimized, None))?;
    Ok(Array2::from_shape_vec((h, w), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py))
}

/// A sidecar from JSON text, checked.
fn sidecar_from(meta: &str) -> PyResult<Sidecar> {
    let s = Sidecar::from_json_str(meta).map_err(io_err)?;
    s.validate().map_err(io_err)?;
    Ok(s)
}

/// A region of the infinite plane read from a map through a tile mapping.
#[pyfunction]
#[pyo3(signature = (map, meta, **kwargs))]
fn plane_from_map<'py>(
    py: Python<'py>,
    map: PyReadonlyArrayDyn<'py, f32>,
    meta: &str,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = Opts::new(py, "plane", kwargs)?;
    o.refuse_noise_params()?;
    let ((tw, th), (ox, oy)) = tiles_and_origin(&o)?;
    let s = sidecar_from(meta)?;
    let (mw, mh, ch) = image_shape(map.shape(), "map")?;
    if (mw, mh) != (s.width as usize, s.height as usize) {
        return Err(value_err(format!(
            "map of shape {} does not match its sidecar, which says {}x{} pixels (width x height)",
            py_shape(map.shape()),
            s.width,
            s.height
        )));
    }
    let tiling = TilingSpec { colours: s.colors, tile_size: s.tile_size, band: Some(s.band) };
    let (w, h) = (tw as u64 * s.tile_size as u64, th as u64 * s.tile_size as u64);
    let limit = memory_limit(&o)?;
    check_memory("a plane", w, h, ch as u64, limit).map_err(core_err)?;
    let mapping = mapping(&o, s.colors, s.seed)?;
    o.finish(None)?;
    let data = map.as_slice()?;
    let sampler = WangSampler::new(data, ch, &tiling, &mapping).map_err(core_err)?;
    let t = s.tile_size as i64;
    let (w, h) = (w as usize, h as usize);
    let out = compute(py, || sampler.region(ox as i64 * t, oy as i64 * t, w, h))?;
    grey_or_rgb(py, out, w, h, ch)
}

/// The edge colours of a region of tiles: shape (th, tw, 4), columns W, E, N, S.
#[pyfunction]
#[pyo3(signature = (**kwargs))]
fn tile_edges<'py>(py: Python<'py>, kwargs: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyArray3<u32>>> {
    let o = Opts::new(py, "tile_edges", kwargs)?;
    let ((tw, th), (ox, oy)) = tiles_and_origin(&o)?;
    let colours = o.u32("colors", 2)?;
    let seed = o.u32("seed", 0)?;
    let mapping = mapping(&o, colours, seed)?;
    o.finish(None)?;
    let (tw, th) = (tw as usize, th as usize);
    if (tw as u64) * (th as u64) > 1 << 26 {
        return Err(value_err(format!("invalid tiles ({tw}, {th}): at most 2^26 tiles at once")));
    }
    let mut out = Vec::with_capacity(tw * th * 4);
    for y in 0..th {
        for x in 0..tw {
            let t = mapping.tile(ox.wrapping_add(x as i32), oy.wrapping_add(y as i32));
            out.extend_from_slice(&[t.w, t.e, t.n, t.s]);
        }
    }
    Ok(Array3::from_shape_vec((th, tw, 4), out).map_err(|e| value_err(e.to_string()))?.into_pyarray(py))
}

/// One coordinate array, read in place: float32 or float64, any strides (0 where numpy
/// broadcast it), any alignment.
struct Coord<'py> {
    _keep: CoordArray<'py>,
    ptr: *const u8,
    /// Byte strides, one per axis.
    strides: Vec<isize>,
    f32: bool,
}

#[allow(dead_code)] // held for the borrow, not read
enum CoordArray<'py> {
    F64(PyReadonlyArrayDyn<'py, f64>),
    F32(PyReadonlyArrayDyn<'py, f32>),
}

impl<'py> Coord<'py> {
    fn new(v: &Bound<'py, PyAny>, name: &str) -> PyResult<(Self, Vec<usize>)> {
        let wrong = || PyTypeError::new_err(format!("{name} must be a numpy array of float32 or float64"));
        let (keep, ptr, strides, shape, f32) = if let Ok(a) = v.cast::<PyArrayDyn<f64>>() {
            let r = a.try_readonly().map_err(|e| value_err(format!("{name}: {e}")))?;
            let (ptr, strides, shape) = (r.data() as *const u8, r.strides().to_vec(), r.shape().to_vec());
            (CoordArray::F64(r), ptr, strides, shape, false)
        } else if let Ok(a) = v.cast::<PyArrayDyn<f32>>() {
            let r = a.try_readonly().map_err(|e| value_err(format!("{name}: {e}")))?;
            let (ptr, strides, shape) = (r.data() as *const u8, r.strides().to_vec(), r.shape().to_vec());
            (CoordArray::F32(r), ptr, strides, shape, true)
        } else {
            return Err(wrong());
        };
        Ok((Coord { _keep: keep, ptr, strides, f32 }, shape))
    }
}

/// The coordinate arrays' pointers and strides, for the worker threads.
struct Reader {
    ptr: [*const u8; 3],
    strides: [Vec<isize>; 3],
    f32: [bool; 3],
    dims: usize,
}

// Safety: the pointers address numpy buffers that the caller keeps borrowed (readonly) for as
// long as the Reader is used; they are only read.
unsafe impl Send for Reader {}
unsafe impl Sync for Reader {}

impl Reader {
    /// Coordinate `a` at byte offset `off` (an offset the strides and shape give).
    #[inline]
    fn get(&self, a: usize, off: isize) -> f64 {
        // Safety: `off` is a sum of index * stride with every index below its axis length.
        unsafe {
            let p = self.ptr[a].offset(off);
            if self.f32[a] {
                (p as *const f32).read_unaligned() as f64
            } else {
                (p as *const f64).read_unaligned()
            }
        }
    }
}

/// A float as Python's `repr` prints it.
fn py_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// The C-order multi-index of flat index `k`, as Python prints it.
fn py_index(mut k: usize, shape: &[usize]) -> String {
    let mut idx = vec![0usize; shape.len()];
    for d in (0..shape.len()).rev() {
        idx[d] = k % shape[d];
        k /= shape[d];
    }
    py_shape(&idx)
}

/// Values at points given as coordinate arrays of one shape (numpy broadcasts them first).
#[pyfunction]
#[pyo3(signature = (noise, x, y, z=None, **kwargs))]
fn sample<'py>(
    py: Python<'py>,
    noise: &str,
    x: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
    z: Option<&Bound<'py, PyAny>>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
    let o = Opts::new(py, "sample", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    let (addr, addr3, name) = addressing(&o, &spec)?;
    o.finish(Some(noise))?;
    let (cx, shape) = Coord::new(x, "x")?;
    let (cy, shape_y) = Coord::new(y, "y")?;
    let cz = match z {
        Some(z) => Some(Coord::new(z, "z")?),
        None => None,
    };
    if shape_y != shape || cz.as_ref().is_some_and(|(_, s)| *s != shape) {
        return Err(value_err("x, y and z must have the same shape (broadcast them first)"));
    }
    let cz = cz.map(|(c, _)| c);
    let field = Field::new(&spec, &addr).map_err(core_err)?;
    let field3 = match cz {
        None => None,
        Some(_) => {
            let a3 = addr3
                .ok_or_else(|| value_err(format!("3D points need unbounded or periodic addressing, not {name}")))?;
            Some(Field3::new(&spec, a3).map_err(core_err)?)
        }
    };
    let dims = if cz.is_some() { 3 } else { 2 };
    let reader = {
        let third = cz.as_ref().unwrap_or(&cx);
        Reader {
            ptr: [cx.ptr, cy.ptr, third.ptr],
            strides: [cx.strides.clone(), cy.strides.clone(), third.strides.clone()],
            f32: [cx.f32, cy.f32, third.f32],
            dims,
        }
    };
    let n: usize = shape.iter().product();
    let nd = shape.len();
    let mut out = vec![0.0f32; n];
    const CHUNK: usize = 4096;
    let first_bad = compute(py, || {
        let (reader, shape) = (&reader, &shape);
        out.par_chunks_mut(CHUNK)
            .enumerate()
            .filter_map(|(c, chunk)| {
                // Walk the chunk's points in C order like an odometer: one unravel per chunk.
                let k0 = c * CHUNK;
                let mut idx = vec![0usize; nd];
                let mut r = k0;
                for d in (0..nd).rev() {
                    idx[d] = r % shape[d];
                    r /= shape[d];
                }
                let mut off = [0isize; 3];
                for (a, o) in off.iter_mut().enumerate().take(reader.dims) {
                    *o = (0..nd).map(|d| idx[d] as isize * reader.strides[a][d]).sum();
                }
                // 2D points are gathered and evaluated as one batch (Field::sample_many).
                let (mut xs, mut ys) = (Vec::with_capacity(chunk.len()), Vec::with_capacity(chunk.len()));
                for (i, v) in chunk.iter_mut().enumerate() {
                    let (px, py_) = (reader.get(0, off[0]), reader.get(1, off[1]));
                    *v = match &field3 {
                        Some(f3) => {
                            let pz = reader.get(2, off[2]);
                            if !(px.is_finite() && py_.is_finite() && pz.is_finite()) {
                                return Some(k0 + i);
                            }
                            f3.sample(px, py_, pz)
                        }
                        None => {
                            if !(px.is_finite() && py_.is_finite()) {
                                return Some(k0 + i);
                            }
                            xs.push(px);
                            ys.push(py_);
                            0.0
                        }
                    };
                    // Next index (the last step of the last point may run off the end: unused).
                    let mut d = nd;
                    while d > 0 {
                        d -= 1;
                        idx[d] += 1;
                        for (a, o) in off.iter_mut().enumerate().take(reader.dims) {
                            *o += reader.strides[a][d];
                        }
                        if idx[d] < shape[d] {
                            break;
                        }
                        for (a, o) in off.iter_mut().enumerate().take(reader.dims) {
                            *o -= reader.strides[a][d] * shape[d] as isize;
                        }
                        idx[d] = 0;
                    }
                }
                if field3.is_none() {
                    field.sample_many(&xs, &ys, chunk).expect("one coordinate pair per output");
                }
                None
            })
            .min()
    })?;
    if let Some(k) = first_bad {
        let p: Vec<String> = (0..dims)
            .map(|a| {
                let mut off = 0isize;
                let mut r = k;
                for d in (0..nd).rev() {
                    off += (r % shape[d]) as isize * reader.strides[a][d];
                    r /= shape[d];
                }
                py_float(reader.get(a, off))
            })
            .collect();
        return Err(value_err(format!(
            "invalid point ({}) at index {}: expected x,y or x,y,z with finite numbers",
            p.join(", "),
            py_index(k, &shape)
        )));
    }
    Ok(ArrayD::from_shape_vec(IxDyn(&shape), out).map_err(|e| value_err(e.to_string()))?.into_pyarray(py))
}

// ---------------------------------------------------------------------------------------------
// Planes in chunks (wangnoise.dask)

/// The `(width, height)` and `(x, y)` of a region that may be larger than one array (a whole
/// plane that is rendered in chunks): 64-bit sizes and origins.
fn big_region(o: &Opts<'_>) -> PyResult<((u64, u64), (i64, i64))> {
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
fn region_attrs<'py>(py: Python<'py>, noise: &str, kwargs: Option<&Bound<'py, PyDict>>) -> PyResult<String> {
    let o = Opts::new(py, "plane", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    let ((w, h), (x0, y0)) = big_region(&o)?;
    // The names as given, before `addressing` takes and checks them.
    let peek = |k: &str| -> PyResult<Option<Bound<'py, PyAny>>> { Ok(o.d.get_item(k)?.filter(|v| !v.is_none())) };
    let mapping_name = match peek("mapping")? {
        Some(v) => v.extract::<String>().unwrap_or_default(),
        None => "pcg".into(),
    };
    let mapping_seed = match peek("mapping_seed")? {
        Some(v) => v.extract::<u32>().ok(),
        None => None,
    };
    let (addr, _, name) = addressing(&o, &spec)?;
    render_path(&o)?;
    memory_limit(&o)?;
    o.finish(Some(noise))?;
    let field = Field::new(&spec, &addr).map_err(core_err)?;
    check_region(&field, x0, y0, w.min(i64::MAX as u64) as usize, h.min(i64::MAX as u64) as usize)
        .map_err(core_err)?;
    let band = |t: &TilingSpec| t.band.unwrap_or(spec.noise.reach().min_band());
    let (tiling, mapping) = match &addr {
        Addressing::WangMap(t) => (Some((t.colours, t.tile_size, band(t))), None),
        Addressing::WangPlane(t, _) => {
            let m: MappingSpec = mapping_name.parse().map_err(core_err)?;
            (Some((t.colours, t.tile_size, band(t))), Some((m.to_string(), mapping_seed.unwrap_or(spec.seed))))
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
fn map_region<'py>(
    py: Python<'py>,
    map: PyReadonlyArrayDyn<'py, f32>,
    meta: &str,
    attrs_only: bool,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Option<Bound<'py, PyAny>>, String)> {
    let o = Opts::new(py, "plane", kwargs)?;
    o.refuse_noise_params()?;
    let ((w, h), (x0, y0)) = big_region(&o)?;
    let s = sidecar_from(meta)?;
    let (mw, mh, ch) = image_shape(map.shape(), "map")?;
    if (mw, mh) != (s.width as usize, s.height as usize) {
        return Err(value_err(format!(
            "map of shape {} does not match its sidecar, which says {}x{} pixels (width x height)",
            py_shape(map.shape()),
            s.width,
            s.height
        )));
    }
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
    o.finish(None)?;
    let spec = wangnoise_io::spec_from_sidecar(&s).map_err(io_err)?;
    let record = PlaneRecord {
        spec,
        addressing: "wang-plane".into(),
        tiling: Some((s.colors, s.tile_size, s.band)),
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
    let tiling = TilingSpec { colours: s.colors, tile_size: s.tile_size, band: Some(s.band) };
    let data = map.as_slice()?;
    let sampler = WangSampler::new(data, ch, &tiling, &mapping).map_err(core_err)?;
    let (w, h) = (w as usize, h as usize);
    let out = compute(py, || sampler.region(x0, y0, w, h))?;
    Ok((Some(grey_or_rgb(py, out, w, h, ch)?), attrs))
}

/// Read a map and its sidecar: (float32 array, sidecar JSON text).
#[pyfunction]
fn load_map<'py>(py: Python<'py>, path: PathBuf, max_memory_mib: u64) -> PyResult<(Bound<'py, PyAny>, String)> {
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
fn save_map<'py>(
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
fn noise_defaults(noise: &str) -> PyResult<String> {
    NoiseKind::by_name(noise).map_err(core_err)?;
    let mut m = default_object(noise).expect("known noise");
    m.remove("kind");
    Ok(Value::Object(m).to_string())
}

/// Checks a sidecar (JSON text) and returns the noise spec it describes as JSON text.
#[pyfunction]
fn check_sidecar(meta: &str) -> PyResult<String> {
    let s = sidecar_from(meta)?;
    let spec = wangnoise_io::spec_from_sidecar(&s).map_err(io_err)?;
    Ok(serde_json::to_string(&spec).expect("specs serialise"))
}

/// The `wangnoise` core, compiled. Use the `wangnoise` package, not this module.
#[pymodule]
fn _wangnoise(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(plane, m)?)?;
    m.add_function(wrap_pyfunction!(plane_from_map, m)?)?;
    m.add_function(wrap_pyfunction!(tile_edges, m)?)?;
    m.add_function(wrap_pyfunction!(sample, m)?)?;
    m.add_function(wrap_pyfunction!(load_map, m)?)?;
    m.add_function(wrap_pyfunction!(save_map, m)?)?;
    m.add_function(wrap_pyfunction!(noise_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(check_sidecar, m)?)?;
    m.add_function(wrap_pyfunction!(region_attrs, m)?)?;
    m.add_function(wrap_pyfunction!(map_region, m)?)?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(get_num_threads, m)?)?;
    m.add("NOISES", PyTuple::new(m.py(), NoiseKind::NAMES)?)?;
    m.add("FORMATS", PyTuple::new(m.py(), Format::ALL.map(|f| f.name()))?)?;
    m.add("FORMAT_NAMES", FORMAT_NAMES)?;
    m.add("MAPPING_HELP", wangnoise::tiling::MAPPING_HELP)?;
    m.add("ADDRESSING_HELP", ADDRESSING_HELP)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
