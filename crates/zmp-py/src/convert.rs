//! Python objects into Rust configurations: the graph is copied by zmp-scenario's
//! [`tree::convert`] (a depth limit and a cycle check, each refusal naming its path) and
//! deserialized from that copy, never straight from the objects (a dict containing itself,
//! or nested 10,000 deep, overflowed the stack in serde's buffered content: SIGSEGV). See
//! `zmp_scenario::tree` for the why; this module says only how a Python object is read.

use pyo3::prelude::*;
use pyo3::types::{
    PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyMapping, PySequence, PyString, PyTuple,
};
use zmp_scenario::tree::{self, Refused, Shape, Value};

use crate::errors::{Kind, err};

/// One Python object as a node of [`tree::convert`]'s graph.
struct Obj<'py>(Bound<'py, PyAny>);

impl<'py> tree::Node for Obj<'py> {
    fn id(&self) -> usize {
        self.0.as_ptr() as usize
    }

    /// What the object is, by its type (not by the field it is read into): None, bool
    /// (Python's and numpy's), int, float, str, a dict or other mapping, a list, tuple or
    /// other sequence (not bytes), an `os.PathLike` (its path as a str), or a number type
    /// with `__index__` (an integer) or `__float__` (numpy's scalars).
    fn shape(&self) -> Result<Shape<Self>, String> {
        let o = &self.0;
        let failed = |what: &str, e: PyErr| format!("{what} could not be read: {e}");
        if o.is_none() {
            return Ok(Shape::Null);
        }
        if let Ok(b) = o.cast::<PyBool>() {
            return Ok(Shape::Bool(b.is_true()));
        }
        if o.is_instance_of::<PyInt>() {
            return o
                .extract::<i128>()
                .map(Shape::Int)
                .map_err(|_| format!("the integer {o} is out of range"));
        }
        if let Ok(f) = o.cast::<PyFloat>() {
            return Ok(Shape::Float(f.value()));
        }
        if let Ok(s) = o.cast::<PyString>() {
            return s
                .to_str()
                .map(|s| Shape::Str(s.to_owned()))
                .map_err(|e| failed("a str", e));
        }
        if o.is_instance_of::<PyBytes>() {
            return Err("bytes, where zmp reads no bytes (a str?)".into());
        }
        let key = |k: Bound<'py, PyAny>| match k.cast::<PyString>() {
            Ok(s) => s.to_str().map(str::to_owned).map_err(|e| e.to_string()),
            Err(_) => Err(k.repr().map(|r| r.to_string()).unwrap_or_default()),
        };
        if let Ok(d) = o.cast::<PyDict>() {
            return Ok(Shape::Map(
                d.iter().map(|(k, v)| (key(k), Obj(v))).collect(),
            ));
        }
        if let Ok(l) = o.cast::<PyList>() {
            return Ok(Shape::Seq(l.iter().map(Obj).collect()));
        }
        if let Ok(t) = o.cast::<PyTuple>() {
            return Ok(Shape::Seq(t.iter().map(Obj).collect()));
        }
        if let Ok(m) = o.cast::<PyMapping>() {
            let items = m.items().map_err(|e| failed("a mapping's items", e))?;
            let mut out = Vec::new();
            for item in items.iter() {
                let (k, v): (Bound<'py, PyAny>, Bound<'py, PyAny>) =
                    item.extract().map_err(|e| failed("a mapping's item", e))?;
                out.push((key(k), Obj(v)));
            }
            return Ok(Shape::Map(out));
        }
        if let Ok(s) = o.cast::<PySequence>() {
            let mut out = Vec::new();
            for item in s.try_iter().map_err(|e| failed("a sequence", e))? {
                out.push(Obj(item.map_err(|e| failed("a sequence's item", e))?));
            }
            return Ok(Shape::Seq(out));
        }
        if o.hasattr("__fspath__").unwrap_or(false) {
            let path = o
                .call_method0("__fspath__")
                .and_then(|p| p.extract::<String>());
            return path.map(Shape::Str).map_err(|e| failed("a path", e));
        }
        // numpy's scalars: np.bool_ has a dtype of kind b; integers have `__index__`.
        let kind = o.getattr("dtype").and_then(|d| d.getattr("kind")).ok();
        if kind.is_some_and(|k| k.extract::<String>().is_ok_and(|k| k == "b")) {
            return Ok(Shape::Bool(o.is_truthy().map_err(|e| failed("a bool", e))?));
        }
        if o.hasattr("__index__").unwrap_or(false) {
            let i = o
                .call_method0("__index__")
                .and_then(|i| i.extract::<i128>());
            return i.map(Shape::Int).map_err(|e| failed("an integer", e));
        }
        if o.hasattr("__float__").unwrap_or(false) {
            return o
                .extract::<f64>()
                .map(Shape::Float)
                .map_err(|e| failed("a number", e));
        }
        let ty = o
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default();
        Err(format!("a {ty}, which zmp cannot read"))
    }
}

/// The error of `kind` for `refused`, its path below `prefix` in backticks (`` `foot.com` ``,
/// `` `links[1].mass` ``; `prefix` alone for the object itself, nothing when both are empty).
fn refusal(kind: Kind, prefix: &str, refused: &Refused) -> PyErr {
    let p = refused.path.as_str();
    let at = match p {
        "" => prefix.to_owned(),
        p if prefix.is_empty() => p.to_owned(),
        p if p.starts_with('[') => format!("{prefix}{p}"),
        p => format!("{prefix}.{p}"),
    };
    if at.is_empty() {
        err(kind, refused.message.clone())
    } else {
        err(kind, format!("`{at}`: {}", refused.message))
    }
}

/// `obj` copied into a bounded tree; a refusal is a `kind` error naming its path below
/// `prefix`.
fn value(obj: &Bound<'_, PyAny>, kind: Kind, prefix: &str) -> PyResult<Value> {
    tree::convert(&Obj(obj.clone())).map_err(|r| refusal(kind, prefix, &r))
}

/// `obj` converted into `T` (see the module); an error is a `kind` exception that names the
/// key path below `prefix` (a cycle, a nest deeper than `tree::MAX_DEPTH`, a bool where a
/// number is meant, a missing or unknown key, ...).
pub fn from_python<T: serde::de::DeserializeOwned>(
    obj: &Bound<'_, PyAny>,
    kind: Kind,
    prefix: &str,
) -> PyResult<T> {
    value(obj, kind, prefix)?
        .into_typed()
        .map_err(|r| refusal(kind, prefix, &r))
}

/// [`from_python`] refusing any NaN or infinity in `obj` (state that is restored, not
/// configured: nothing validates it after).
pub fn from_python_finite<T: serde::de::DeserializeOwned>(
    obj: &Bound<'_, PyAny>,
    kind: Kind,
    prefix: &str,
) -> PyResult<T> {
    let v = value(obj, kind, prefix)?;
    v.check_finite().map_err(|r| refusal(kind, prefix, &r))?;
    v.into_typed().map_err(|r| refusal(kind, prefix, &r))
}
