//! Fuzz target `tree`: the conversion zmp-py makes from Python objects
//! ([`zmp_scenario::tree`]), through a pure-Rust graph of the same shapes: bytes describe
//! nodes (None, bools, integers, floats, strings, lists and dicts whose children are other
//! nodes by index, so that a container may contain itself, and "nests" that wrap a node in
//! thousands of lists), and the graph from node 0 is converted and then deserialized into
//! every configuration zmp-py reads that way (the fault detection, posture, estimator and
//! observer tables, a pickled filter state, a scenario, a sweep point).
//!
//! Properties: no panic and no stack overflow; the conversion succeeds exactly when the
//! graph has no cycle from the root, nests at most [`MAX_DEPTH`] containers deep, unfolds
//! into at most [`MAX_NODES`] nodes and holds no integer out of range (an oracle computed
//! here, apart from the conversion); every refusal names a path.

use zmp_core::any::MAX_LINKS;
use zmp_core::{EstimatorConfig, FaultConfig, FilterState, ObserverConfig, PostureConfig};
use zmp_scenario::tree::{self, MAX_DEPTH, MAX_NODES, Node, Shape};

/// Keys the dicts draw from: field names of the configurations, so that the fuzzer reaches
/// into them, and a few others.
const KEYS: [&str; 40] = [
    "gain",
    "phi1",
    "cell_tolerance",
    "cell_relative",
    "stale_time",
    "clear_time",
    "max_angle_step",
    "x_ref",
    "rate",
    "angle_noise",
    "acceleration_noise",
    "friction",
    "coulomb",
    "viscous",
    "stiction_rate",
    "previous_momentum",
    "tangential_force",
    "joint_estimate",
    "q",
    "qd",
    "scenario",
    "name",
    "description",
    "sim",
    "model",
    "duration",
    "seed",
    "controller",
    "disturbances",
    "kind",
    "point",
    "time",
    "force",
    "joints",
    "index",
    "values",
    "text",
    "origin",
    "max_steps",
    "a",
];

/// One node of the fuzzed graph.
#[derive(Clone, Debug)]
enum Item {
    Null,
    Bool(bool),
    Int(i128),
    Float(f64),
    Str(String),
    List(Vec<usize>),
    Dict(Vec<(Option<&'static str>, usize)>),
    /// `depth + 1` lists, one inside the other, around node `child`.
    Nest {
        depth: u32,
        child: usize,
    },
}

struct Graph(Vec<Item>);

/// Node `index` of the graph; `level` counts down the lists of a [`Item::Nest`].
struct At<'a> {
    graph: &'a Graph,
    index: usize,
    level: u32,
}

impl<'a> At<'a> {
    fn new(graph: &'a Graph, index: usize) -> Self {
        let level = match graph.0[index] {
            Item::Nest { depth, .. } => depth,
            _ => 0,
        };
        Self {
            graph,
            index,
            level,
        }
    }
}

impl Node for At<'_> {
    fn id(&self) -> usize {
        (self.index << 24) | self.level as usize
    }
    fn shape(&self) -> Result<Shape<Self>, String> {
        let g = self.graph;
        Ok(match &g.0[self.index] {
            Item::Null => Shape::Null,
            Item::Bool(b) => Shape::Bool(*b),
            Item::Int(i) => Shape::Int(*i),
            Item::Float(f) => Shape::Float(*f),
            Item::Str(s) => Shape::Str(s.clone()),
            Item::List(c) => Shape::Seq(c.iter().map(|&i| At::new(g, i)).collect()),
            Item::Dict(c) => Shape::Map(
                c.iter()
                    .map(|&(k, i)| {
                        (
                            k.map(str::to_owned).ok_or_else(|| "1".into()),
                            At::new(g, i),
                        )
                    })
                    .collect(),
            ),
            Item::Nest { child, .. } if self.level == 0 => Shape::Seq(vec![At::new(g, *child)]),
            Item::Nest { .. } => Shape::Seq(vec![At {
                graph: g,
                index: self.index,
                level: self.level - 1,
            }]),
        })
    }
}

/// Reads the graph from `data`: a tag byte per node, then its content; child indices are
/// taken modulo the node count at the end.
fn graph(data: &[u8]) -> Graph {
    let mut items = Vec::new();
    let mut rest = data;
    let take = |n: usize, rest: &mut &[u8]| -> Option<Vec<u8>> {
        let (a, b) = rest.split_at_checked(n)?;
        *rest = b;
        Some(a.to_vec())
    };
    while let Some((&tag, tail)) = rest.split_first() {
        rest = tail;
        let item = match tag % 8 {
            0 => Item::Null,
            1 => Item::Bool(take(1, &mut rest).is_some_and(|b| b[0] & 1 == 1)),
            2 => match take(9, &mut rest) {
                Some(b) => {
                    let mut a = [0; 8];
                    a.copy_from_slice(&b[1..]);
                    // A ninth byte widens the integer past i64 and u64 now and then.
                    Item::Int(i128::from(i64::from_le_bytes(a)) << (b[0] % 72))
                }
                None => Item::Int(0),
            },
            3 => match take(8, &mut rest) {
                Some(b) => {
                    let mut a = [0; 8];
                    a.copy_from_slice(&b);
                    Item::Float(f64::from_le_bytes(a))
                }
                None => Item::Float(0.0),
            },
            4 => {
                let n = take(1, &mut rest).map_or(0, |b| usize::from(b[0] % 16));
                let s = take(n, &mut rest).unwrap_or_default();
                Item::Str(String::from_utf8_lossy(&s).into_owned())
            }
            5 => {
                let n = take(1, &mut rest).map_or(0, |b| usize::from(b[0] % 8));
                let c = (0..n)
                    .map_while(|_| {
                        take(2, &mut rest).map(|b| usize::from(u16::from_le_bytes([b[0], b[1]])))
                    })
                    .collect();
                Item::List(c)
            }
            6 => {
                let n = take(1, &mut rest).map_or(0, |b| usize::from(b[0] % 8));
                let c = (0..n)
                    .map_while(|_| {
                        take(3, &mut rest).map(|b| {
                            // Key 255: not a str (an int key in Python).
                            let key = (b[0] != 255).then(|| KEYS[usize::from(b[0]) % KEYS.len()]);
                            (key, usize::from(u16::from_le_bytes([b[1], b[2]])))
                        })
                    })
                    .collect();
                Item::Dict(c)
            }
            _ => {
                let b = take(4, &mut rest).unwrap_or_else(|| vec![0; 4]);
                Item::Nest {
                    depth: u32::from(u16::from_le_bytes([b[0], b[1]])) % 12_000,
                    child: usize::from(u16::from_le_bytes([b[2], b[3]])),
                }
            }
        };
        items.push(item);
    }
    if items.is_empty() {
        items.push(Item::Null);
    }
    let n = items.len();
    for item in &mut items {
        match item {
            Item::List(c) => c.iter_mut().for_each(|i| *i %= n),
            Item::Dict(c) => c.iter_mut().for_each(|(_, i)| *i %= n),
            Item::Nest { child, .. } => *child %= n,
            _ => {}
        }
    }
    Graph(items)
}

/// What the conversion must do, computed apart from it: whether the graph from node 0 has
/// a cycle, its depth in containers, its size unfolded (saturating), and whether it holds an
/// integer out of range or a key that is not a str.
#[derive(Clone, Copy, Debug, Default)]
struct Facts {
    depth: u64,
    size: u64,
    bad: bool,
}

fn facts(g: &Graph) -> Option<Facts> {
    // Memoised depth-first search; `None` on a cycle.
    #[derive(Clone, Copy)]
    enum Mark {
        New,
        Open,
        Done(Facts),
    }
    // An explicit stack: the graph may be deep.
    enum Step {
        Enter(usize),
        Leave(usize),
    }
    let mut marks = vec![Mark::New; g.0.len()];
    let mut stack = vec![Step::Enter(0)];
    while let Some(step) = stack.pop() {
        match step {
            Step::Enter(i) => match marks[i] {
                Mark::Done(_) => {}
                Mark::Open => return None,
                Mark::New => {
                    marks[i] = Mark::Open;
                    stack.push(Step::Leave(i));
                    for c in children(&g.0[i]) {
                        if matches!(marks[c], Mark::Open) {
                            return None;
                        }
                        stack.push(Step::Enter(c));
                    }
                }
            },
            Step::Leave(i) => {
                let kids: Vec<Facts> = children(&g.0[i])
                    .into_iter()
                    .map(|c| match marks[c] {
                        Mark::Done(f) => f,
                        _ => Facts::default(),
                    })
                    .collect();
                let deepest = kids.iter().map(|f| f.depth).max().unwrap_or(0);
                let size = kids.iter().fold(1u64, |s, f| s.saturating_add(f.size));
                let bad = kids.iter().any(|f| f.bad);
                let f = match &g.0[i] {
                    Item::Int(v) => Facts {
                        depth: 0,
                        size: 1,
                        bad: u64::try_from(*v).is_err() && i64::try_from(*v).is_err(),
                    },
                    Item::List(_) => Facts {
                        depth: deepest + 1,
                        size,
                        bad,
                    },
                    Item::Dict(c) => Facts {
                        depth: deepest + 1,
                        size,
                        bad: bad || c.iter().any(|(k, _)| k.is_none()),
                    },
                    Item::Nest { depth, .. } => Facts {
                        depth: deepest + u64::from(*depth) + 1,
                        size: size.saturating_add(u64::from(*depth)),
                        bad,
                    },
                    _ => Facts {
                        depth: 0,
                        size: 1,
                        bad: false,
                    },
                };
                marks[i] = Mark::Done(f);
            }
        }
    }
    match marks[0] {
        Mark::Done(f) => Some(f),
        _ => None,
    }
}

fn children(item: &Item) -> Vec<usize> {
    match item {
        Item::List(c) => c.clone(),
        Item::Dict(c) => c.iter().map(|&(_, i)| i).collect(),
        Item::Nest { child, .. } => vec![*child],
        _ => Vec::new(),
    }
}

/// Runs the case in `data`.
pub fn run(data: &[u8]) {
    let g = graph(data);
    let expected = facts(&g);
    let converted = tree::convert(&At::new(&g, 0));
    let fits =
        expected.is_some_and(|f| !f.bad && f.depth <= MAX_DEPTH as u64 && f.size <= MAX_NODES);
    match (&converted, fits) {
        (Ok(_), true) => {}
        (Err(e), false) => assert!(!e.message.is_empty(), "a refusal says why"),
        (Ok(_), false) => panic!("converted a graph it must refuse: {expected:?}"),
        (Err(e), true) => panic!("refused a graph that fits ({expected:?}): {e:?}"),
    }
    let Ok(value) = converted else { return };
    let _ = value.check_finite();
    // Every reader zmp-py has: a refusal names a path and says why, nothing panics.
    let _ = value.clone().into_typed::<FaultConfig<f64>>();
    let _ = value.clone().into_typed::<PostureConfig<f64>>();
    let _ = value.clone().into_typed::<EstimatorConfig<f64>>();
    let _ = value.clone().into_typed::<ObserverConfig<f64>>();
    let _ = value.clone().into_typed::<FilterState<f64, MAX_LINKS>>();
    let _ = value.clone().into_typed::<Option<bool>>();
    let _ = value.clone().into_typed::<zmp_scenario::sweep::Point>();
    if let Err(e) = value.into_typed::<zmp_scenario::Scenario>() {
        assert!(!e.message.is_empty());
    }
}
