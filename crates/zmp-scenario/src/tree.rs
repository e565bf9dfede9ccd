//! A foreign object graph (Python's dicts, lists and numbers) as a bounded serde value: the
//! one conversion zmp-py makes from Python objects into configurations, scenarios, sweep
//! points and pickled state, here in pure Rust so that the fuzz target `tree` runs the same
//! code without an interpreter.
//!
//! **Why a copy first.** Deserializing straight from the objects (pythonize's
//! `Depythonizer`) recurses once per level, and serde buffers the content of an untagged or
//! internally tagged enum recursively with no depth limit: a dict that contains itself, or
//! one nested 10,000 deep, overflowed the stack (SIGSEGV, which no `except` catches). Here the
//! graph is walked once ([`convert`]) with a depth limit ([`MAX_DEPTH`]) and a cycle check
//! (the containers on the path from the root), each refusal naming its path, into a
//! [`Value`] tree that is at most [`MAX_DEPTH`] deep; serde then deserializes from that tree
//! ([`Value`] is a [`serde::Deserializer`]), and its own recursion is bounded by the same
//! depth.
//!
//! **Numbers.** A bool is a [`Value::Bool`], never a number: a field of type `f64` or `u32`
//! refuses `True` (serde's number visitors take no bool), where Python's own conversion
//! would read it as 1. Floats are kept as they are (NaN and infinities too: each
//! configuration's validation decides what it accepts); [`Value::check_finite`] refuses
//! them where nothing non-finite may pass (a pickled filter state).

use std::fmt;

use serde::de::value::{MapAccessDeserializer, MapDeserializer, SeqDeserializer};
use serde::de::{self, IntoDeserializer, Visitor};

/// How deep a graph may nest, counting the root as level 1. zmp's deepest configuration (a
/// scenario's disturbance profile, or a fault's schedule) is 6 levels; 64 bounds the stack
/// serde's buffered content uses to a few tens of kilobytes.
pub const MAX_DEPTH: usize = 64;

/// The most nodes one conversion visits. A graph that shares one object in many places is
/// no cycle but may unfold into a huge tree (`[y, y]` with `y = [z, z]`, ..., 64 levels: 2^64
/// leaves); the count bounds the time and memory of a conversion. A sweep of the most points
/// it may have (a million values of one key) is a quarter of it.
pub const MAX_NODES: u64 = 1 << 22;

/// One node of a foreign graph, as [`convert`] reads it.
pub trait Node: Sized {
    /// An identity that two references to the same container share (Python's `id()`), for
    /// the cycle check.
    fn id(&self) -> usize;
    /// What the node is; an error says why it cannot be converted (its type).
    fn shape(&self) -> Result<Shape<Self>, String>;
}

/// What a [`Node`] holds: a scalar, or the children of a container.
pub enum Shape<N> {
    /// Python's `None`.
    Null,
    /// A bool (never read as a number).
    Bool(bool),
    /// An integer (out of `i64` and `u64`'s ranges: refused with its path).
    Int(i128),
    /// A float.
    Float(f64),
    /// A string.
    Str(String),
    /// A list or tuple, in order.
    Seq(Vec<N>),
    /// A dict: `(key, value)` in order; a key that is not a string is `Err` with its repr.
    Map(Vec<(Result<String, String>, N)>),
}

/// A converted graph: a tree at most [`MAX_DEPTH`] deep.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `None`.
    Null,
    /// A bool.
    Bool(bool),
    /// An integer below zero.
    I64(i64),
    /// An integer from zero.
    U64(u64),
    /// A float.
    F64(f64),
    /// A string.
    Str(String),
    /// A list.
    Seq(Vec<Value>),
    /// A dict, in order.
    Map(Vec<(String, Value)>),
}

/// A refusal of [`convert`] or a failed deserialization: the path of the node (`a.b[2]`,
/// empty for the root) and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refused {
    /// The dotted path from the root (keys, and `[i]` for list items).
    pub path: String,
    /// Why.
    pub message: String,
}

/// One step of a path.
enum Step {
    Key(String),
    Index(usize),
}

fn path_text(steps: &[Step]) -> String {
    let mut out = String::new();
    for s in steps {
        match s {
            Step::Key(k) if out.is_empty() => out.push_str(k),
            Step::Key(k) => {
                out.push('.');
                out.push_str(k);
            }
            Step::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// Converts the graph from `root` into a [`Value`]: refused when it nests deeper than
/// [`MAX_DEPTH`], when a container contains itself (a cycle: the same container twice on
/// one path from the root; the same object in two places is no cycle), when it unfolds into
/// more than [`MAX_NODES`] nodes, or when a node cannot be converted; each refusal names its
/// path.
pub fn convert<N: Node>(root: &N) -> Result<Value, Refused> {
    let mut walk = Walk {
        steps: Vec::new(),
        open: Vec::new(),
        visited: 0,
    };
    walk.node(root)
}

/// The state of a conversion: the path from the root, the containers open on it, and the
/// nodes visited.
struct Walk {
    steps: Vec<Step>,
    open: Vec<usize>,
    visited: u64,
}

impl Walk {
    fn node<N: Node>(&mut self, node: &N) -> Result<Value, Refused> {
        let refuse = |steps: &[Step], message: String| Refused {
            path: path_text(steps),
            message,
        };
        self.visited += 1;
        if self.visited > MAX_NODES {
            return Err(refuse(
                &self.steps,
                format!("more than {MAX_NODES} objects in all (an object shared in many places?)"),
            ));
        }
        let shape = node.shape().map_err(|m| refuse(&self.steps, m))?;
        let container = matches!(shape, Shape::Seq(_) | Shape::Map(_));
        if container {
            let id = node.id();
            if self.open.contains(&id) {
                return Err(refuse(
                &self.steps,
                "a cycle: this container holds itself (an object that contains itself cannot be \
                 converted)"
                    .into(),
            ));
            }
            if self.open.len() + 1 > MAX_DEPTH {
                return Err(refuse(
                    &self.steps,
                    format!("nested more than {MAX_DEPTH} levels deep (no zmp configuration is)"),
                ));
            }
            self.open.push(id);
        }
        let value = match shape {
            Shape::Null => Value::Null,
            Shape::Bool(b) => Value::Bool(b),
            Shape::Int(i) => match (u64::try_from(i), i64::try_from(i)) {
                (Ok(u), _) => Value::U64(u),
                (_, Ok(s)) => Value::I64(s),
                _ => {
                    return Err(refuse(
                        &self.steps,
                        format!("the integer {i} is out of range"),
                    ));
                }
            },
            Shape::Float(f) => Value::F64(f),
            Shape::Str(s) => Value::Str(s),
            Shape::Seq(items) => {
                let mut out = Vec::with_capacity(items.len());
                for (i, item) in items.iter().enumerate() {
                    self.steps.push(Step::Index(i));
                    let v = self.node(item);
                    self.steps.pop();
                    out.push(v?);
                }
                Value::Seq(out)
            }
            Shape::Map(entries) => {
                let mut out = Vec::with_capacity(entries.len());
                for (key, item) in &entries {
                    let key = key
                        .clone()
                        .map_err(|k| refuse(&self.steps, format!("the key {k} is not a str")))?;
                    self.steps.push(Step::Key(key.clone()));
                    let v = self.node(item);
                    self.steps.pop();
                    out.push((key, v?));
                }
                Value::Map(out)
            }
        };
        if container {
            self.open.pop();
        }
        Ok(value)
    }
}

impl Value {
    /// Refuses a NaN or an infinity anywhere in the tree, naming its path.
    pub fn check_finite(&self) -> Result<(), Refused> {
        fn go(v: &Value, steps: &mut Vec<Step>) -> Result<(), Refused> {
            match v {
                Value::F64(f) if !f.is_finite() => Err(Refused {
                    path: path_text(steps),
                    message: format!("{f} is not a finite number"),
                }),
                Value::Seq(items) => items.iter().enumerate().try_for_each(|(i, item)| {
                    steps.push(Step::Index(i));
                    let r = go(item, steps);
                    steps.pop();
                    r
                }),
                Value::Map(entries) => entries.iter().try_for_each(|(k, item)| {
                    steps.push(Step::Key(k.clone()));
                    let r = go(item, steps);
                    steps.pop();
                    r
                }),
                _ => Ok(()),
            }
        }
        go(self, &mut Vec::new())
    }

    /// The tree deserialized as `T`; an error names the path serde was at.
    pub fn into_typed<T: de::DeserializeOwned>(self) -> Result<T, Refused> {
        serde_path_to_error::deserialize(self).map_err(|e| {
            let path = e.path().to_string();
            Refused {
                path: if path == "." { String::new() } else { path },
                message: e.into_inner().0,
            }
        })
    }
}

/// A deserialization error (serde's message).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeError(pub String);

impl fmt::Display for DeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DeError {}

impl de::Error for DeError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Self(msg.to_string())
    }
}

impl IntoDeserializer<'_, DeError> for Value {
    type Deserializer = Self;
    fn into_deserializer(self) -> Self {
        self
    }
}

impl Value {
    fn unexpected(&self) -> de::Unexpected<'_> {
        match self {
            Self::Null => de::Unexpected::Unit,
            Self::Bool(b) => de::Unexpected::Bool(*b),
            Self::I64(i) => de::Unexpected::Signed(*i),
            Self::U64(u) => de::Unexpected::Unsigned(*u),
            Self::F64(f) => de::Unexpected::Float(*f),
            Self::Str(s) => de::Unexpected::Str(s),
            Self::Seq(_) => de::Unexpected::Seq,
            Self::Map(_) => de::Unexpected::Map,
        }
    }
}

impl<'de> de::Deserializer<'de> for Value {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self {
            Self::Null => visitor.visit_unit(),
            Self::Bool(b) => visitor.visit_bool(b),
            Self::I64(i) => visitor.visit_i64(i),
            Self::U64(u) => visitor.visit_u64(u),
            Self::F64(f) => visitor.visit_f64(f),
            Self::Str(s) => visitor.visit_string(s),
            Self::Seq(items) => {
                let mut seq = SeqDeserializer::new(items.into_iter());
                let v = visitor.visit_seq(&mut seq)?;
                seq.end()?;
                Ok(v)
            }
            Self::Map(entries) => {
                let mut map = MapDeserializer::new(entries.into_iter());
                let v = visitor.visit_map(&mut map)?;
                map.end()?;
                Ok(v)
            }
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self {
            Self::Null => visitor.visit_none(),
            other => visitor.visit_some(other),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, DeError> {
        visitor.visit_newtype_struct(self)
    }

    /// An enum: its variant's name (a unit variant) or a dict of one entry, the variant's
    /// name and its content (serde's external tagging).
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        match self {
            Self::Str(s) => visitor.visit_enum(s.into_deserializer()),
            Self::Map(entries) if entries.len() == 1 => visitor.visit_enum(
                MapAccessDeserializer::new(MapDeserializer::new(entries.into_iter())),
            ),
            other => Err(de::Error::invalid_type(
                other.unexpected(),
                &"a variant name, or a dict of one entry (the variant and its content)",
            )),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf unit unit_struct seq tuple tuple_struct map struct
        identifier ignored_any
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A graph of nodes by index: a node's children are indices, so cycles can be built.
    enum Test {
        Leaf(f64),
        Flag(bool),
        List(Vec<usize>),
        Dict(Vec<(&'static str, usize)>),
    }
    struct Graph(Vec<Test>);
    struct At<'a>(&'a Graph, usize);

    impl Node for At<'_> {
        fn id(&self) -> usize {
            self.1
        }
        fn shape(&self) -> Result<Shape<Self>, String> {
            let g = self.0;
            Ok(match &g.0[self.1] {
                Test::Leaf(f) => Shape::Float(*f),
                Test::Flag(b) => Shape::Bool(*b),
                Test::List(c) => Shape::Seq(c.iter().map(|&i| At(g, i)).collect()),
                Test::Dict(c) => Shape::Map(
                    c.iter()
                        .map(|&(k, i)| (Ok(k.to_owned()), At(g, i)))
                        .collect(),
                ),
            })
        }
    }

    #[test]
    fn a_cycle_and_a_deep_nest_are_refused_with_their_path() {
        // x = {"a": {"b": x}}
        let g = Graph(vec![Test::Dict(vec![("a", 1)]), Test::Dict(vec![("b", 0)])]);
        let e = convert(&At(&g, 0)).unwrap_err();
        assert_eq!(e.path, "a.b");
        assert!(e.message.contains("cycle"), "{e:?}");
        // 10,000 nested lists.
        let mut nodes: Vec<Test> = (1..10_000).map(|i| Test::List(vec![i])).collect();
        nodes.push(Test::Leaf(1.0));
        let e = convert(&At(&Graph(nodes), 0)).unwrap_err();
        assert_eq!(e.path, "[0]".repeat(MAX_DEPTH));
        assert!(e.message.contains("64 levels"), "{e:?}");
    }

    #[test]
    fn a_shared_object_is_no_cycle() {
        // [y, y] with y = [1.0]: the same list twice, side by side.
        let g = Graph(vec![
            Test::List(vec![1, 1]),
            Test::List(vec![2]),
            Test::Leaf(1.0),
        ]);
        let v = convert(&At(&g, 0)).unwrap();
        let back: Vec<Vec<f64>> = v.into_typed().unwrap();
        assert_eq!(back, [[1.0], [1.0]]);
    }

    #[test]
    fn a_bool_is_no_number_and_errors_name_their_path() {
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct Gains {
            gain: f64,
        }
        let g = Graph(vec![Test::Dict(vec![("gain", 1)]), Test::Flag(true)]);
        let e = convert(&At(&g, 0))
            .unwrap()
            .into_typed::<Gains>()
            .unwrap_err();
        assert_eq!(e.path, "gain");
        assert!(e.message.contains("boolean"), "{e:?}");
        let nan = Graph(vec![Test::List(vec![1]), Test::Leaf(f64::NAN)]);
        let e = convert(&At(&nan, 0)).unwrap().check_finite().unwrap_err();
        assert_eq!(e.path, "[0]");
    }
}
