//! The kinematic tree of a URDF, checked before the chain is walked.
//!
//! A URDF describes a tree: links are nodes, each joint an edge from its parent link to its
//! child link. [`Tree::new`] refuses everything else, naming the element: a link or joint
//! name used twice, a joint whose parent or child link does not exist, a joint from a link to
//! itself, a link that is the child of two joints, no root or more than one root link, and a
//! cycle (links no path from the root reaches). What it returns is then a tree by
//! construction, so a walk from the root visits each link once and ends.

use std::collections::{HashMap, HashSet};

/// The checked tree: the root link and the joints leaving each link, in file order.
pub(crate) struct Tree<'a> {
    /// The root link (a chain's foot, a biped's pelvis).
    pub root: &'a urdf_rs::Link,
    /// Each link by name.
    links: HashMap<&'a str, &'a urdf_rs::Link>,
    /// The joints whose parent is the link of that name, in file order.
    children: HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
}

impl<'a> Tree<'a> {
    /// Checks the structure of `robot` (see the module documentation).
    pub fn new(robot: &'a urdf_rs::Robot) -> Result<Self, String> {
        let mut links = HashMap::with_capacity(robot.links.len());
        for link in &robot.links {
            if links.insert(link.name.as_str(), link).is_some() {
                return Err(format!("link `{}` is defined twice", link.name));
            }
        }
        let mut joint_names = HashSet::with_capacity(robot.joints.len());
        // The joint carrying each link.
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        for joint in &robot.joints {
            let (parent, child) = (joint.parent.link.as_str(), joint.child.link.as_str());
            if !joint_names.insert(joint.name.as_str()) {
                return Err(format!("joint `{}` is defined twice", joint.name));
            }
            for (role, link) in [("parent", parent), ("child", child)] {
                if !links.contains_key(link) {
                    return Err(format!(
                        "joint `{}`: its {role} link `{link}` does not exist",
                        joint.name
                    ));
                }
            }
            if parent == child {
                return Err(format!(
                    "joint `{}` connects link `{parent}` to itself",
                    joint.name
                ));
            }
            if let Some(first) = parent_joint.insert(child, joint) {
                return Err(format!(
                    "link `{child}` is the child of two joints, `{}` and `{}` (a URDF is a tree)",
                    first.name, joint.name
                ));
            }
            children.entry(parent).or_default().push(joint);
        }
        let roots: Vec<&urdf_rs::Link> = robot
            .links
            .iter()
            .filter(|l| !parent_joint.contains_key(l.name.as_str()))
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => {
                return Err(
                    "no root link: every link is the child of a joint (the joints form a cycle)"
                        .into(),
                );
            }
            many => {
                return Err(format!(
                    "{} root links ({}): exactly one link (a chain's foot, a biped's \
                     pelvis) may be no joint's child",
                    many.len(),
                    names(many.iter().map(|l| l.name.as_str()))
                ));
            }
        };
        // Every link has at most one parent, so a link the root does not reach lies on (or
        // hangs from) a cycle of joints: follow the parents from it until a link repeats.
        let mut reached = HashSet::from([root.name.as_str()]);
        let mut stack = vec![root.name.as_str()];
        while let Some(link) = stack.pop() {
            for joint in children.get(link).into_iter().flatten() {
                if reached.insert(joint.child.link.as_str()) {
                    stack.push(joint.child.link.as_str());
                }
            }
        }
        if let Some(lost) = robot
            .links
            .iter()
            .find(|l| !reached.contains(l.name.as_str()))
        {
            let mut seen: Vec<&str> = Vec::new();
            let mut link = lost.name.as_str();
            while !seen.contains(&link) {
                seen.push(link);
                link = parent_joint[link].parent.link.as_str();
            }
            let start = seen.iter().position(|l| *l == link).unwrap_or(0);
            let cycle = names(
                seen[start..]
                    .iter()
                    .rev()
                    .map(|l| parent_joint[l].name.as_str()),
            );
            return Err(format!(
                "the joints {cycle} form a cycle (link `{}` is not reached from the root `{}`)",
                lost.name, root.name
            ));
        }
        Ok(Self {
            root,
            links,
            children,
        })
    }

    /// The joints whose parent is link `name`, in file order.
    pub fn joints_from(&self, name: &str) -> &[&'a urdf_rs::Joint] {
        self.children.get(name).map_or(&[], Vec::as_slice)
    }

    /// The child link of `joint` (it exists: [`Tree::new`] checked it).
    pub fn child(&self, joint: &urdf_rs::Joint) -> &'a urdf_rs::Link {
        self.links[joint.child.link.as_str()]
    }
}

/// `` `a`, `b`, `c` ``: the first [`LISTED`] names, then how many more.
fn names<'n>(names: impl Iterator<Item = &'n str>) -> String {
    let all: Vec<&str> = names.collect();
    let mut text = all
        .iter()
        .take(LISTED)
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    if all.len() > LISTED {
        text += &format!(" and {} more", all.len() - LISTED);
    }
    text
}

/// How many names an error lists.
const LISTED: usize = 6;
