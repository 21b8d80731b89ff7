//! Keyword arguments: taken one by one, typed, the rest refused.

use crate::prelude::*;

/// The keyword arguments of one call: taken one by one, the rest refused by [`Opts::finish`].
pub(crate) struct Opts<'py> {
    pub(crate) func: &'static str,
    pub(crate) d: Bound<'py, PyDict>,
}

impl<'py> Opts<'py> {
    pub(crate) fn new(py: Python<'py>, func: &'static str, kwargs: Option<&Bound<'py, PyDict>>) -> PyResult<Self> {
        let d = match kwargs {
            Some(k) => k.copy()?,
            None => PyDict::new(py),
        };
        Ok(Opts { func, d })
    }

    /// The value of `key` if given and not `None` (`None` means "the default").
    pub(crate) fn take(&self, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let v = self.d.get_item(key)?;
        if v.is_some() {
            self.d.del_item(key)?;
        }
        Ok(v.filter(|v| !v.is_none()))
    }

    pub(crate) fn has(&self, key: &str) -> PyResult<bool> {
        Ok(self.d.get_item(key)?.is_some_and(|v| !v.is_none()))
    }

    pub(crate) fn int(&self, key: &str, v: &Bound<'py, PyAny>, lo: i64, hi: i64) -> PyResult<i64> {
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

    pub(crate) fn u32(&self, key: &str, default: u32) -> PyResult<u32> {
        Ok(self.opt_u32(key)?.unwrap_or(default))
    }

    pub(crate) fn opt_u32(&self, key: &str) -> PyResult<Option<u32>> {
        match self.take(key)? {
            None => Ok(None),
            Some(v) => Ok(Some(self.int(key, &v, 0, u32::MAX as i64)? as u32)),
        }
    }

    pub(crate) fn u64(&self, key: &str, default: u64) -> PyResult<u64> {
        match self.take(key)? {
            None => Ok(default),
            Some(v) => Ok(self.int(key, &v, 0, i64::MAX)? as u64),
        }
    }

    pub(crate) fn float(&self, key: &str, v: &Bound<'py, PyAny>) -> PyResult<f64> {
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

    pub(crate) fn string(&self, key: &str, default: &str) -> PyResult<String> {
        match self.take(key)? {
            None => Ok(default.to_string()),
            Some(v) => v
                .extract::<String>()
                .map_err(|_| PyTypeError::new_err(format!("{key} must be a str, not {}", type_name(&v)))),
        }
    }

    /// A pair of integers `(a, b)`; a single integer `n` means `(n, n)`.
    pub(crate) fn pair(&self, key: &str, default: (i64, i64), lo: i64, hi: i64) -> PyResult<(i64, i64)> {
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

    /// Refuse what is left: an unknown keyword (noise parameters are taken by `noise_spec`,
    /// which refuses those of other noises).
    pub(crate) fn finish(&self) -> PyResult<()> {
        let Some((key, _)) = self.d.iter().next() else { return Ok(()) };
        let key: String = key.extract()?;
        Err(PyTypeError::new_err(format!("{}() got an unexpected keyword argument '{key}'", self.func)))
    }

    /// Refuse the noise and tiling parameters where a map's sidecar fixes them.
    pub(crate) fn refuse_noise_params(&self) -> PyResult<()> {
        let mut given = Vec::new();
        for (k, v) in self.d.iter() {
            let k: String = k.extract()?;
            if !v.is_none()
                && (["colors", "tile_size", "band", "tiles_kind", "variants"].contains(&k.as_str())
                    || wangnoise::params::def(&k).is_some())
            {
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
