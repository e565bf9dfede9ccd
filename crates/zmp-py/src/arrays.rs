//! numpy in and out: one state or a trajectory, copied into contiguous rows, computed in Rust
//! with the interpreter released for large batches.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyList, PyTuple};

use crate::errors;

/// Batches of at least this many samples are computed with the interpreter released
/// (`Python::detach`), so other Python threads run meanwhile.
pub const DETACH_THRESHOLD: usize = 1024;

/// What one argument holds per sample.
#[derive(Clone, Copy, Debug)]
pub enum Width {
    /// A vector of `n` numbers: `(n,)` for one sample, `(T, n)` for a trajectory. A scalar is
    /// accepted for `n = 1`.
    Vector(usize),
    /// One number: a scalar for one sample, `(T,)` for a trajectory.
    Scalar,
}

/// An argument, copied: `batch` is `None` for one sample, `Some(T)` for `T` samples.
#[derive(Clone, Debug)]
pub struct Rows {
    data: Vec<f64>,
    width: usize,
    /// `None` for one sample, `Some(T)` for a trajectory.
    pub batch: Option<usize>,
    name: &'static str,
}

impl Rows {
    /// All zeros, one sample of `width` numbers.
    pub fn zeros(width: usize, name: &'static str) -> Self {
        Self {
            data: vec![0.0; width],
            width,
            batch: None,
            name,
        }
    }

    /// One sample from a slice.
    pub fn single(values: &[f64], name: &'static str) -> Self {
        Self {
            data: values.to_vec(),
            width: values.len(),
            batch: None,
            name,
        }
    }

    /// Sample `i` (sample 0 for a single sample, which broadcasts).
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        let i = if self.batch.is_some() { i } else { 0 };
        let start = i * self.width;
        self.data.get(start..start + self.width).unwrap_or(&[])
    }

    /// Sample `i` as an array of `N` (missing entries are 0).
    #[inline]
    pub fn arr<const N: usize>(&self, i: usize) -> [f64; N] {
        let row = self.row(i);
        core::array::from_fn(|j| row.get(j).copied().unwrap_or(0.0))
    }

    /// Sample `i`'s first number.
    #[inline]
    pub fn scalar(&self, i: usize) -> f64 {
        self.row(i).first().copied().unwrap_or(f64::NAN)
    }

    /// Raises `zmp.InputError` if a value is NaN or infinite.
    pub fn require_finite(self) -> PyResult<Self> {
        if let Some(k) = self.data.iter().position(|v| !v.is_finite()) {
            let (sample, col) = (k / self.width.max(1), k % self.width.max(1));
            let at = match self.batch {
                Some(_) => format!("[{sample}, {col}]"),
                None => format!("[{col}]"),
            };
            return Err(errors::input(format!(
                "{}{at} is {}: {} must be finite",
                self.name, self.data[k], self.name
            )));
        }
        Ok(self)
    }
}

fn shape_text(shape: &[usize]) -> String {
    let parts: Vec<String> = shape.iter().map(std::string::ToString::to_string).collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

/// Reads argument `name` as `width` numbers per sample (see [`Width`]).
pub fn rows(obj: &Bound<'_, PyAny>, width: Width, name: &'static str) -> PyResult<Rows> {
    // Fast paths for one state given as Python numbers (no numpy conversion).
    if obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>() {
        if let Ok(v) = obj.extract::<f64>() {
            return shaped(vec![v], &[], width, name);
        }
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        if let Ok(v) = obj.extract::<Vec<f64>>() {
            let len = v.len();
            return shaped(v, &[len], width, name);
        }
    }
    let array = obj
        .extract::<PyArrayLikeDyn<'_, f64, AllowTypeChange>>()
        .map_err(|e| {
            errors::input(format!(
                "{name} must be a number or an array of numbers (got {}): {e}",
                obj.get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default()
            ))
        })?;
    let shape = array.shape().to_vec();
    let data: Vec<f64> = match array.as_slice() {
        Ok(slice) => slice.to_vec(),
        Err(_) => array.as_array().iter().copied().collect(),
    };
    shaped(data, &shape, width, name)
}

/// Checks the shape of `data` against `width`.
fn shaped(data: Vec<f64>, shape: &[usize], width: Width, name: &'static str) -> PyResult<Rows> {
    let (w, batch) = match (width, shape) {
        (Width::Scalar | Width::Vector(1), []) => (1, None),
        (Width::Scalar, [t]) => (1, Some(*t)),
        (Width::Vector(n), [k]) if *k == n => (n, None),
        (Width::Vector(n), [t, k]) if *k == n => (n, Some(*t)),
        (Width::Scalar, s) => {
            return Err(errors::input(format!(
                "{name} must be a number or a 1-D array of shape (T,); got shape {}",
                shape_text(s)
            )));
        }
        (Width::Vector(n), s) => {
            return Err(errors::input(format!(
                "{name} must have shape ({n},) for one state or (T, {n}) for a trajectory; got {}",
                if s.is_empty() {
                    "a scalar".to_string()
                } else {
                    format!("shape {}", shape_text(s))
                }
            )));
        }
    };
    Ok(Rows {
        data,
        width: w,
        batch,
        name,
    })
}

/// The common batch size of arguments: single samples broadcast; two trajectories of
/// different lengths raise `zmp.InputError`.
pub fn broadcast(args: &[&Rows]) -> PyResult<Option<usize>> {
    let mut found: Option<(usize, &'static str)> = None;
    for a in args {
        if let Some(t) = a.batch {
            match found {
                Some((t0, n0)) if t0 != t => {
                    return Err(errors::input(format!(
                        "{n0} has {t0} samples but {} has {t}: trajectories must have the same length",
                        a.name
                    )));
                }
                None => found = Some((t, a.name)),
                _ => {}
            }
        }
    }
    Ok(found.map(|(t, _)| t))
}

/// Computes `k` numbers per sample for `batch` samples with `f(i, out)`, releasing the
/// interpreter for large batches.
pub fn compute<F>(py: Python<'_>, batch: Option<usize>, k: usize, f: F) -> Vec<f64>
where
    F: Fn(usize, &mut [f64]) + Send + Sync,
{
    let t = batch.unwrap_or(1);
    let run = || {
        let mut out = vec![0.0; t * k];
        if k > 0 {
            for (i, chunk) in out.chunks_exact_mut(k).enumerate() {
                f(i, chunk);
            }
        }
        out
    };
    if t >= DETACH_THRESHOLD {
        py.detach(run)
    } else {
        run()
    }
}

/// The output of `k` numbers per sample, shaped `inner` per sample: a float for one sample
/// of one number, else an array of shape `inner` or `(T, *inner)`.
pub fn output(
    py: Python<'_>,
    batch: Option<usize>,
    inner: &[usize],
    data: Vec<f64>,
) -> PyResult<Py<PyAny>> {
    if batch.is_none() && inner.is_empty() {
        let v = data.first().copied().unwrap_or(f64::NAN);
        return Ok(v.into_pyobject(py)?.into_any().unbind());
    }
    let mut shape: Vec<usize> = batch.into_iter().collect();
    shape.extend_from_slice(inner);
    let array = ArrayD::from_shape_vec(IxDyn(&shape), data)
        .map_err(|e| errors::input(format!("internal shape error: {e}")))?;
    Ok(array.into_pyarray(py).into_any().unbind())
}
