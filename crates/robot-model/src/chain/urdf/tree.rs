//! The links and joints of a URDF description as a tree, checked to be one
//! tree, in time linear in its size.

use crate::ModelError;
use std::collections::HashMap;
use urdf_rs::JointType;

/// The links and joints of a description as a tree: `parent[l]` is the joint
/// whose child is link `l`.
pub(super) struct Tree<'a> {
    pub robot: &'a urdf_rs::Robot,
    pub index: HashMap<&'a str, usize>,
    pub parent: Vec<Option<usize>>,
    /// `(parent link, child link)` of every joint.
    pub ends: Vec<(usize, usize)>,
    /// The root link.
    pub root: usize,
}

impl<'a> Tree<'a> {
    /// The tree of `robot`, refusing unsupported joint types, unknown link
    /// names, two parents, loops and several roots.
    pub fn new(robot: &'a urdf_rs::Robot) -> Result<Self, ModelError> {
        let mut index = HashMap::with_capacity(robot.links.len());
        for (i, link) in robot.links.iter().enumerate() {
            if index.insert(link.name.as_str(), i).is_some() {
                return Err(ModelError::Urdf {
                    why: format!("two links are named {:?}", link.name),
                });
            }
        }
        let mut parent = vec![None; robot.links.len()];
        let mut ends = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            if matches!(
                joint.joint_type,
                JointType::Floating | JointType::Planar | JointType::Spherical
            ) {
                return Err(ModelError::UnsupportedJoint {
                    name: joint.name.clone(),
                    kind: format!("{:?}", joint.joint_type).to_lowercase(),
                });
            }
            let find = |name: &str| {
                index.get(name).copied().ok_or_else(|| ModelError::Urdf {
                    why: format!("joint {:?} refers to an unknown link {name:?}", joint.name),
                })
            };
            let (p, c) = (find(&joint.parent.link)?, find(&joint.child.link)?);
            if parent[c].replace(j).is_some() {
                return Err(ModelError::NotAChain {
                    name: joint.child.link.clone(),
                    why: "the link has two parent joints (a closed loop)",
                });
            }
            ends.push((p, c));
        }
        let mut tree = Self {
            robot,
            index,
            parent,
            ends,
            root: 0,
        };
        tree.root = tree.single_root()?;
        Ok(tree)
    }

    /// The one root; every link reaches it (no loop among the parents).
    /// Each link is walked once: a walk stops at a link already known to
    /// reach the root.
    fn single_root(&self) -> Result<usize, ModelError> {
        let links = &self.robot.links;
        let mut roots = (0..links.len()).filter(|&l| self.parent[l].is_none());
        let Some(root) = roots.next() else {
            return Err(ModelError::NotAChain {
                name: self.robot.name.clone(),
                why: "every link has a parent joint (a closed loop)",
            });
        };
        if let Some(second) = roots.next() {
            return Err(ModelError::NotAChain {
                name: links[second].name.clone(),
                why: "a second root link (the description is not one tree)",
            });
        }
        #[derive(Clone, Copy, PartialEq)]
        enum Mark {
            Unseen,
            OnWalk,
            ReachesRoot,
        }
        let mut mark = vec![Mark::Unseen; links.len()];
        mark[root] = Mark::ReachesRoot;
        let mut walk = Vec::new();
        for start in 0..links.len() {
            let mut link = start;
            while mark[link] == Mark::Unseen {
                mark[link] = Mark::OnWalk;
                walk.push(link);
                // Only the root has no parent, and it is marked.
                let Some(j) = self.parent[link] else { break };
                link = self.ends[j].0;
            }
            if mark[link] == Mark::OnWalk {
                return Err(ModelError::NotAChain {
                    name: links[start].name.clone(),
                    why: "the link's ancestors form a closed loop",
                });
            }
            for l in walk.drain(..) {
                mark[l] = Mark::ReachesRoot;
            }
        }
        Ok(root)
    }

    /// The joints from the root to link `tool`, in order.
    pub fn path_to(&self, tool: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut link = tool;
        while let Some(j) = self.parent[link] {
            path.push(j);
            link = self.ends[j].0;
        }
        path.reverse();
        path
    }

    /// The joints in an order where each joint comes after the joint of its
    /// parent link (breadth first from the root).
    pub fn joints_from_root(&self) -> Vec<usize> {
        let mut children = vec![Vec::new(); self.robot.links.len()];
        for (j, &(p, _)) in self.ends.iter().enumerate() {
            children[p].push(j);
        }
        let mut order: Vec<usize> = Vec::with_capacity(self.ends.len());
        let mut next = 0;
        order.extend(&children[self.root]);
        while next < order.len() {
            let child = self.ends[order[next]].1;
            order.extend(&children[child]);
            next += 1;
        }
        order
    }
}
