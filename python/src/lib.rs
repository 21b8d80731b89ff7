//! `wangnoise._wangnoise`: the Rust half of the `wangnoise` Python package. A thin layer over
//! the `wangnoise` core and the `wangnoise-io` file formats; the Python half (`__init__.py`)
//! adds docstrings, numpy broadcasting and `dict` sidecars.
//!
//! Every function takes its parameters as keyword arguments with the CLI's names
//! (`cell_size`, `tile_size`, `colors`, `mapping`, ...; noise parameters by their keys in the
//! core's parameter table, `wangnoise::params::PARAMS`), applies the CLI's defaults to the ones
//! not given, and refuses unknown or inapplicable ones with a `TypeError`. Bad values raise `ValueError` with the
//! core's messages, the same text the CLI prints. All computation runs with the GIL released.

mod arrays;
mod chunks;
mod errors;
mod kwargs;
mod maps;
mod params;
mod points;
mod threads;
mod volumes;

/// What every module uses: the crates' items and each module's own.
mod prelude {
    pub(crate) use std::cell::RefCell;
    pub(crate) use std::path::PathBuf;
    pub(crate) use std::sync::atomic::{AtomicUsize, Ordering};
    pub(crate) use std::sync::Arc;

    pub(crate) use numpy::ndarray::{Array2, Array3, ArrayD, IxDyn};
    pub(crate) use numpy::{IntoPyArray, PyArray2, PyArray3, PyArrayDyn, PyReadonlyArrayDyn};
    pub(crate) use numpy::{PyArrayMethods, PyUntypedArrayMethods};
    pub(crate) use pyo3::exceptions::{
        PyFileNotFoundError, PyOSError, PyPermissionError, PyRuntimeError, PyTypeError, PyValueError,
    };
    pub(crate) use pyo3::prelude::*;
    pub(crate) use pyo3::types::{PyBool, PyDict, PyInt, PyString, PyTuple};
    pub(crate) use rayon::prelude::*;
    pub(crate) use serde_json::{Map, Value};

    pub(crate) use crate::arrays::*;
    pub(crate) use crate::chunks::*;
    pub(crate) use crate::errors::*;
    pub(crate) use crate::kwargs::*;
    pub(crate) use crate::maps::*;
    pub(crate) use crate::params::*;
    pub(crate) use crate::points::*;
    pub(crate) use crate::threads::*;
    pub(crate) use crate::volumes::*;
    pub(crate) use wangnoise::error::NotAccepted;
    pub(crate) use wangnoise::field::{
        Addressing, AddressingName, Field, NoiseKind, NoiseSpec, RenderPath, TilingSpec,
    };
    pub(crate) use wangnoise::params::{Given, ParamDef, ParamDefault, ParamType, ParamValue, Spelling, PARAMS};
    pub(crate) use wangnoise::raster::{check_memory, check_region, render_map, render_region, WangSampler};
    pub(crate) use wangnoise::solid::{Addressing3, Field3};
    pub(crate) use wangnoise::tiling::{MappingSpec, TileMapping};
    pub(crate) use wangnoise_io::{
        noise_json, Format, IoError, MapImage, PlaneRecord, Sidecar, ValueRange, FORMAT_NAMES,
    };
}

use prelude::*;

/// The `wangnoise` core, compiled. Use the `wangnoise` package, not this module.
#[pymodule]
fn _wangnoise(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    m.add_function(wrap_pyfunction!(render, m)?)?;
    m.add_function(wrap_pyfunction!(plane, m)?)?;
    m.add_function(wrap_pyfunction!(plane_from_map, m)?)?;
    m.add_function(wrap_pyfunction!(tile_edges, m)?)?;
    m.add_function(wrap_pyfunction!(sample, m)?)?;
    m.add_function(wrap_pyfunction!(volume, m)?)?;
    m.add_function(wrap_pyfunction!(cube_map, m)?)?;
    m.add_function(wrap_pyfunction!(load_cube_map, m)?)?;
    m.add_function(wrap_pyfunction!(load_map, m)?)?;
    m.add_function(wrap_pyfunction!(save_map, m)?)?;
    m.add_function(wrap_pyfunction!(noise_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(param_table, m)?)?;
    m.add_function(wrap_pyfunction!(check_sidecar, m)?)?;
    m.add_function(wrap_pyfunction!(region_attrs, m)?)?;
    m.add_function(wrap_pyfunction!(map_region, m)?)?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(get_num_threads, m)?)?;
    m.add("NOISES", PyTuple::new(m.py(), NoiseKind::NAMES)?)?;
    m.add("FORMATS", PyTuple::new(m.py(), Format::ALL.map(|f| f.name()))?)?;
    m.add("FORMAT_NAMES", FORMAT_NAMES)?;
    m.add("MAPPING_HELP", wangnoise::tiling::MAPPING_HELP)?;
    m.add("ADDRESSING_HELP", AddressingName::HELP)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
