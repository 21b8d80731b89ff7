//! Points: `sample` at arbitrary 2D and 3D coordinates.

use crate::prelude::*;

/// Values at points given as coordinate arrays of one shape (numpy broadcasts them first).
#[pyfunction]
#[pyo3(signature = (noise, x, y, z=None, **kwargs))]
pub(crate) fn sample<'py>(
    py: Python<'py>,
    noise: &str,
    x: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
    z: Option<&Bound<'py, PyAny>>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArrayDyn<f32>>> {
    let o = Opts::new(py, "sample", kwargs)?;
    let spec = noise_spec(noise, &o)?;
    let (addr, addr3, _) = addressing(&o, &spec)?;
    o.finish()?;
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
        Some(_) => Some(Field3::new(&spec, addr3.map_err(core_err)?).map_err(core_err)?),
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
    pub(crate) const CHUNK: usize = 4096;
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
