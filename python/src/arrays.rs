//! Arrays: images to numpy, and coordinate arrays read in place.

use crate::prelude::*;

pub(crate) fn grey_or_rgb<'py>(
    py: Python<'py>,
    data: Vec<f32>,
    w: usize,
    h: usize,
    ch: usize,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(if ch == 1 {
        Array2::from_shape_vec((h, w), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py).into_any()
    } else {
        Array3::from_shape_vec((h, w, ch), data).map_err(|e| value_err(e.to_string()))?.into_pyarray(py).into_any()
    })
}

/// A shape as Python prints it: `(3, 4)`, `(5,)`.
pub(crate) fn py_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// Width, height and channels of a map array of shape (h, w) or (h, w, c).
pub(crate) fn image_shape(shape: &[usize], what: &str) -> PyResult<(usize, usize, usize)> {
    match *shape {
        [h, w] => Ok((w, h, 1)),
        [h, w, c] if c == 1 || c == 3 => Ok((w, h, c)),
        _ => {
            let shape = py_shape(shape);
            Err(value_err(format!("invalid {what} of shape {shape}: expected (height, width) or (height, width, 3)")))
        }
    }
}

/// One coordinate array, read in place: float32 or float64, any strides (0 where numpy
/// broadcast it), any alignment.
pub(crate) struct Coord<'py> {
    pub(crate) _keep: CoordArray<'py>,
    pub(crate) ptr: *const u8,
    /// Byte strides, one per axis.
    pub(crate) strides: Vec<isize>,
    pub(crate) f32: bool,
}

#[allow(dead_code)] // held for the borrow, not read
pub(crate) enum CoordArray<'py> {
    F64(PyReadonlyArrayDyn<'py, f64>),
    F32(PyReadonlyArrayDyn<'py, f32>),
}

impl<'py> Coord<'py> {
    pub(crate) fn new(v: &Bound<'py, PyAny>, name: &str) -> PyResult<(Self, Vec<usize>)> {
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
pub(crate) struct Reader {
    pub(crate) ptr: [*const u8; 3],
    pub(crate) strides: [Vec<isize>; 3],
    pub(crate) f32: [bool; 3],
    pub(crate) dims: usize,
}

// Safety: the pointers address numpy buffers that the caller keeps borrowed (readonly) for as
// long as the Reader is used; they are only read.
unsafe impl Send for Reader {}
unsafe impl Sync for Reader {}

impl Reader {
    /// Coordinate `a` at byte offset `off` (an offset the strides and shape give).
    #[inline]
    pub(crate) fn get(&self, a: usize, off: isize) -> f64 {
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
pub(crate) fn py_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// The C-order multi-index of flat index `k`, as Python prints it.
pub(crate) fn py_index(mut k: usize, shape: &[usize]) -> String {
    let mut idx = vec![0usize; shape.len()];
    for d in (0..shape.len()).rev() {
        idx[d] = k % shape[d];
        k /= shape[d];
    }
    py_shape(&idx)
}
