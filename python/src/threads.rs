//! Threads: the pool every computation runs in, with the GIL released.

use crate::prelude::*;

/// Worker threads per call; 0 means rayon's global pool (all cores, or `RAYON_NUM_THREADS`).
pub(crate) static THREADS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Each calling thread has its own pools, so calls from several Python threads run side by
    /// side instead of queueing in one small pool. The last few thread counts are kept.
    static POOLS: RefCell<Vec<(usize, Arc<rayon::ThreadPool>)>> = const { RefCell::new(Vec::new()) };
}

pub(crate) const KEPT_POOLS: usize = 4;

pub(crate) fn pool(n: usize) -> PyResult<Arc<rayon::ThreadPool>> {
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
pub(crate) fn compute<T: Send, F: FnOnce() -> T + Send>(py: Python<'_>, f: F) -> PyResult<T> {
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
pub(crate) fn set_num_threads(n: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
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
pub(crate) fn get_num_threads() -> usize {
    match THREADS.load(Ordering::Relaxed) {
        0 => rayon::current_num_threads(),
        n => n,
    }
}
