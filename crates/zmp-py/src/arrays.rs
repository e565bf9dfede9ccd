//! numpy in and out: one state or a trajectory, copied into contiguous rows in their logical
//! order (or, for [`arg`], read in place when numpy already holds them so), computed in Rust
//! with the interpreter released for large batches and Ctrl-C checked between chunks.
//!
//! An argument read in place is read while the interpreter is released, as numpy's own
//! functions read theirs: another Python thread writing into the array meanwhile changes what
//! is read (a copy would have been taken before), so such a caller must not do that.

use std::ops::Range;

use numpy::ndarray::{ArrayD, ArrayView, Dimension, Ix1, Ix2, IxDyn, ShapeError};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArrayDescr, PyArrayDescrMethods, PyArrayLikeDyn,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt, PyList, PyTuple};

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

    /// The numbers as a [`View`].
    #[inline]
    pub fn view(&self) -> View<'_> {
        View {
            data: &self.data,
            width: self.width,
            batch: self.batch,
            name: self.name,
        }
    }

    /// Sample `i` (sample 0 for a single sample, which broadcasts).
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        self.view().row(i)
    }

    /// Sample `i` as an array of `N` (missing entries are 0).
    #[inline]
    pub fn arr<const N: usize>(&self, i: usize) -> [f64; N] {
        self.view().arr(i)
    }

    /// Sample `i`'s first number.
    #[inline]
    pub fn scalar(&self, i: usize) -> f64 {
        self.view().scalar(i)
    }

    /// Raises `zmp.InputError` if a value is NaN or infinite.
    pub fn require_finite(self) -> PyResult<Self> {
        self.view().require_finite()?;
        Ok(self)
    }
}

/// An argument's numbers in their logical (row-major) order, wherever they are: in a
/// [`Rows`] copy or in place in numpy's buffer ([`Arg`]). `Send` and `Sync`, for the
/// computation with the interpreter released.
#[derive(Clone, Copy, Debug)]
pub struct View<'a> {
    data: &'a [f64],
    width: usize,
    /// `None` for one sample, `Some(T)` for a trajectory.
    pub batch: Option<usize>,
    name: &'static str,
}

impl<'a> View<'a> {
    /// Sample `i` (sample 0 for a single sample, which broadcasts).
    #[inline]
    pub fn row(&self, i: usize) -> &'a [f64] {
        let i = if self.batch.is_some() { i } else { 0 };
        let start = i * self.width;
        self.data.get(start..start + self.width).unwrap_or(&[])
    }

    /// Sample `i` as an array of `N` (missing entries are 0).
    #[inline]
    pub fn arr<const N: usize>(&self, i: usize) -> [f64; N] {
        let row = self.row(i);
        // One length check and a copy when the row has `N` numbers (every caller's case),
        // not a check per element.
        match <[f64; N]>::try_from(row) {
            Ok(a) => a,
            Err(_) => padded(row),
        }
    }

    /// Sample `i`'s first number.
    #[inline]
    pub fn scalar(&self, i: usize) -> f64 {
        self.row(i).first().copied().unwrap_or(f64::NAN)
    }

    /// Raises `zmp.InputError` if a value is NaN or infinite.
    pub fn require_finite(self) -> PyResult<Self> {
        // A branch-free pass first (it vectorises); the position only when one is not finite.
        if self.data.iter().fold(true, |all, v| all & v.is_finite()) {
            return Ok(self);
        }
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

/// An argument as [`arg`] read it: float64 rows in C order stay in numpy's buffer (borrowed
/// read-only for the call), anything else is copied into [`Rows`].
pub enum Arg<'py> {
    /// In numpy's buffer, row-major.
    InPlace {
        /// The array, borrowed read-only (numpy's borrow flags) for the call.
        array: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        /// Numbers per sample.
        width: usize,
        /// `None` for one sample, `Some(T)` for a trajectory.
        batch: Option<usize>,
        /// The argument's name, for errors.
        name: &'static str,
    },
    /// Copied.
    Copied(Rows),
}

impl Arg<'_> {
    /// The numbers as a [`View`].
    #[inline]
    pub fn view(&self) -> View<'_> {
        match self {
            Self::InPlace {
                array,
                width,
                batch,
                name,
            } => View {
                // `arg` made `InPlace` only for an array whose slice it could take.
                data: array.as_slice().unwrap_or_default(),
                width: *width,
                batch: *batch,
                name,
            },
            Self::Copied(rows) => rows.view(),
        }
    }

    /// The numbers copied into [`Rows`].
    fn into_rows(self) -> Rows {
        match self {
            Self::Copied(rows) => rows,
            in_place => {
                let View {
                    data,
                    width,
                    batch,
                    name,
                } = in_place.view();
                Rows {
                    data: data.to_vec(),
                    width,
                    batch,
                    name,
                }
            }
        }
    }
}

/// `row` as an array of `N`, missing entries 0 (the rare case of [`Rows::arr`]).
#[cold]
fn padded<const N: usize>(row: &[f64]) -> [f64; N] {
    core::array::from_fn(|j| row.get(j).copied().unwrap_or(0.0))
}

fn shape_text(shape: &[usize]) -> String {
    let parts: Vec<String> = shape.iter().map(std::string::ToString::to_string).collect();
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

/// Reads argument `name` as `width` numbers per sample (see [`Width`]), row by row whatever
/// the memory layout (C or Fortran order, strided, reversed, either byte order), into a
/// copy: [`arg`], copied.
pub fn rows(obj: &Bound<'_, PyAny>, width: Width, name: &'static str) -> PyResult<Rows> {
    Ok(arg(obj, width, name)?.into_rows())
}

/// Reads argument `name` as `width` numbers per sample (see [`Width`]), row by row whatever
/// the memory layout (C or Fortran order, strided, reversed, either byte order). A C-ordered
/// float64 array in native byte order is read in place, not copied (at 100,000 samples the
/// copies and the page faults of their fresh memory took about a third of a batch of
/// `Leg.momentum_and_zmp`). Real numbers only: a bool, a complex number, a string or an
/// object array is `zmp.InputError`, not silently converted (numpy would turn `True` into
/// 1.0 and drop an imaginary part).
pub fn arg<'py>(obj: &Bound<'py, PyAny>, width: Width, name: &'static str) -> PyResult<Arg<'py>> {
    if obj.is_instance_of::<PyBool>() {
        return Err(not_real(name, "a bool"));
    }
    // Fast paths for one state given as Python numbers (no numpy conversion).
    if (obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>())
        && let Ok(v) = obj.extract::<f64>()
    {
        return shaped(vec![v], &[], width, name).map(Arg::Copied);
    }
    if let Ok(seq) = obj.cast::<PyList>()
        && let Some(v) = flat(seq.iter(), name)?
    {
        return shaped(v, &[seq.len()], width, name).map(Arg::Copied);
    }
    if let Ok(seq) = obj.cast::<PyTuple>()
        && let Some(v) = flat(seq.iter(), name)?
    {
        return shaped(v, &[seq.len()], width, name).map(Arg::Copied);
    }
    let array = match obj.cast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => numpy_asarray(obj, name)?,
    };
    let dtype = array.dtype();
    // numpy's kinds: f float, i signed, u unsigned; b bool, c complex, O object, U/S text ...
    if !matches!(dtype.kind(), b'f' | b'i' | b'u') {
        let text = dtype.str().map(|s| s.to_string()).unwrap_or_default();
        return Err(not_real(name, &format!("an array of dtype {text}")));
    }
    let array = array
        .extract::<PyArrayLikeDyn<'_, f64, AllowTypeChange>>()
        .map_err(|e| errors::input(format!("{name} could not be read as float64: {e}")))?;
    let shape = array.shape().to_vec();
    // C order: memory order is the logical order (numpy's `as_slice` also takes a
    // Fortran-ordered array, in memory order: columns for rows).
    if array.is_c_contiguous() && array.as_slice().is_ok() {
        let (width, batch) = shape_of(&shape, width, name)?;
        return Ok(Arg::InPlace {
            array,
            width,
            batch,
            name,
        });
    }
    // `as_array` is a view in the logical (row-major) order whatever the strides.
    let view = array.as_array();
    // A fixed dimension: iterating an `IxDyn` view costs ~100 ns an element.
    let data: Vec<f64> = match shape.len() {
        1 => to_vec(view.into_dimensionality::<Ix1>()),
        2 => to_vec(view.into_dimensionality::<Ix2>()),
        _ => Vec::new(), // refused by `shaped`, without copying
    };
    shaped(data, &shape, width, name).map(Arg::Copied)
}

/// The elements of a view in logical order (`[]` if it failed to take its dimension).
fn to_vec<D: Dimension>(view: Result<ArrayView<'_, f64, D>, ShapeError>) -> Vec<f64> {
    view.map(|v| v.iter().copied().collect())
        .unwrap_or_default()
}

/// A list or tuple of Python floats and ints as numbers; `None` if it holds anything else
/// (nested sequences, numpy scalars: numpy converts those), `zmp.InputError` for a bool
/// (which numpy would silently promote to 1.0 next to a float).
fn flat<'py>(
    items: impl ExactSizeIterator<Item = Bound<'py, PyAny>>,
    name: &str,
) -> PyResult<Option<Vec<f64>>> {
    let mut out = Vec::with_capacity(items.len());
    let mut numbers = true;
    for item in items {
        let number = item.is_instance_of::<PyFloat>() || item.is_instance_of::<PyInt>();
        if item.is_instance_of::<PyBool>() || (!number && numpy_bool(&item)) {
            return Err(not_real(name, "a bool in a sequence"));
        }
        if numbers && number {
            match item.extract::<f64>() {
                Ok(v) => out.push(v),
                Err(_) => numbers = false,
            }
        } else {
            numbers = false;
        }
    }
    Ok(numbers.then_some(out))
}

/// `true` for a numpy bool scalar (`np.bool_`), which is no Python bool.
fn numpy_bool(item: &Bound<'_, PyAny>) -> bool {
    item.getattr("dtype")
        .ok()
        .and_then(|d| d.cast_into::<PyArrayDescr>().ok())
        .is_some_and(|d| d.kind() == b'b')
}

/// `numpy.asarray(obj)` (no dtype forced, so that its kind can be checked).
fn numpy_asarray<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    let ty = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    let refused = |e: &dyn std::fmt::Display| {
        errors::input(format!(
            "{name} must be a number or an array of numbers (got {ty}): {e}"
        ))
    };
    let array = numpy::get_array_module(obj.py())?
        .call_method1("asarray", (obj,))
        .map_err(|e| refused(&e))?;
    array.cast_into::<PyUntypedArray>().map_err(|e| refused(&e))
}

/// `zmp.InputError`: `name` holds `what` where real numbers are wanted.
fn not_real(name: &str, what: &str) -> PyErr {
    errors::input(format!(
        "{name} must hold real numbers (float or int); got {what}"
    ))
}

/// Checks the shape of `data` against `width`.
fn shaped(data: Vec<f64>, shape: &[usize], width: Width, name: &'static str) -> PyResult<Rows> {
    let (width, batch) = shape_of(shape, width, name)?;
    Ok(Rows {
        data,
        width,
        batch,
        name,
    })
}

/// `(numbers per sample, batch)` of an argument of `shape`, checked against `width`.
fn shape_of(shape: &[usize], width: Width, name: &str) -> PyResult<(usize, Option<usize>)> {
    Ok(match (width, shape) {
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
    })
}

/// The common batch size of arguments: single samples broadcast; two trajectories of
/// different lengths raise `zmp.InputError`.
pub fn broadcast(args: &[View]) -> PyResult<Option<usize>> {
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

/// Rows between two checks for signals (Ctrl-C) in a long batch: about 1 to 5 ms of the
/// slowest per-row work (a 6-link forward dynamics), well inside 0.1 s.
pub const ROWS_PER_CHECK: usize = 4096;

/// Calls `f` on consecutive ranges covering `0..t`. A batch of at least
/// [`DETACH_THRESHOLD`] rows runs with the interpreter released, [`ROWS_PER_CHECK`] rows at a
/// time, with Python's signal handlers run in between (`Python::check_signals`): Ctrl-C
/// raises `KeyboardInterrupt` within milliseconds, and `f` is not called again.
pub fn chunked<F>(py: Python<'_>, t: usize, mut f: F) -> PyResult<()>
where
    F: FnMut(Range<usize>) + Send,
{
    if t < DETACH_THRESHOLD {
        f(0..t);
        return Ok(());
    }
    for start in (0..t).step_by(ROWS_PER_CHECK) {
        let range = start..(start + ROWS_PER_CHECK).min(t);
        py.detach(|| f(range));
        py.check_signals()?;
    }
    Ok(())
}

/// Computes `k` numbers per sample for `batch` samples with `f(i, out)`, in [`chunked`]
/// ranges (the interpreter released, Ctrl-C honoured, for large batches).
pub fn compute<F>(py: Python<'_>, batch: Option<usize>, k: usize, f: F) -> PyResult<Vec<f64>>
where
    F: Fn(usize, &mut [f64]) + Send + Sync,
{
    let t = batch.unwrap_or(1);
    let mut out = vec![0.0; t * k];
    if k > 0 {
        chunked(py, t, |range| {
            let rows = out
                .get_mut(range.start * k..range.end * k)
                .unwrap_or_default();
            for (i, chunk) in range.zip(rows.chunks_exact_mut(k)) {
                f(i, chunk);
            }
        })?;
    }
    Ok(out)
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

/// Computes `K` numbers per sample for `batch` samples, `L` samples a call: `f(rows)` gives
/// the `K` numbers of each of the `L` rows `rows` (lane `l` for row `rows[l]`), each number
/// into its own column (`K` vectors of `T`, each an output array as it stands: no
/// interleaved buffer to split), in [`chunked`] ranges like [`compute`]. A range's last call
/// repeats its last row in the lanes past its end (their results are dropped).
pub fn compute_columns<const K: usize, const L: usize, F>(
    py: Python<'_>,
    batch: Option<usize>,
    f: F,
) -> PyResult<[Vec<f64>; K]>
where
    F: Fn([usize; L]) -> [[f64; L]; K] + Send + Sync,
{
    let t = batch.unwrap_or(1);
    let mut out: [Vec<f64>; K] = core::array::from_fn(|_| Vec::with_capacity(t));
    chunked(py, t, |range| {
        for start in range.clone().step_by(L) {
            let rows = core::array::from_fn(|l| (start + l).min(range.end - 1));
            let used = (range.end - start).min(L);
            for (column, v) in out.iter_mut().zip(f(rows)) {
                column.extend_from_slice(v.get(..used).unwrap_or_default());
            }
        }
    })?;
    Ok(out)
}
