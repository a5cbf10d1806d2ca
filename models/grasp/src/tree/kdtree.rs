//! The balanced KD-tree over the surface samples (Section IV-B): each node is
//! the set of its samples; a node splits at the median of its widest axis,
//! down to single samples.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// One node: its samples, its children and its parent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KdNode {
    /// Indices of the node's samples, ascending.
    pub members: Vec<usize>,
    /// The two children (none at a leaf).
    pub children: Option<(usize, usize)>,
    /// The parent (none at the root).
    pub parent: Option<usize>,
    /// Depth below the root.
    pub depth: usize,
}

/// A KD-tree; node 0 is the root and every parent comes before its children.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KdTree {
    /// The nodes.
    pub nodes: Vec<KdNode>,
}

impl KdTree {
    /// The tree over `points` (at least one).
    ///
    /// ```
    /// use mixcone_grasp::KdTree;
    /// use nalgebra::Point3;
    /// let pts: Vec<_> = (0..5).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    /// let tree = KdTree::build(&pts);
    /// assert_eq!(tree.nodes.len(), 9); // 2P - 1
    /// assert_eq!(tree.nodes[0].members, vec![0, 1, 2, 3, 4]);
    /// assert_eq!(tree.leaf_of(3).map(|l| tree.nodes[l].members.clone()), Some(vec![3]));
    /// ```
    pub fn build(points: &[Point3<f64>]) -> KdTree {
        let mut tree = KdTree { nodes: Vec::new() };
        if points.is_empty() {
            return tree;
        }
        tree.nodes.push(KdNode {
            members: (0..points.len()).collect(),
            children: None,
            parent: None,
            depth: 0,
        });
        let mut next = 0;
        while next < tree.nodes.len() {
            let members = tree.nodes[next].members.clone();
            if members.len() > 1 {
                let axis = widest_axis(points, &members);
                let mut sorted = members;
                sorted
                    .sort_by(|&a, &b| points[a][axis].total_cmp(&points[b][axis]).then(a.cmp(&b)));
                let half = sorted.len().div_ceil(2);
                let (mut left, mut right) = (sorted[..half].to_vec(), sorted[half..].to_vec());
                left.sort_unstable();
                right.sort_unstable();
                let depth = tree.nodes[next].depth + 1;
                let l = tree.nodes.len();
                for m in [left, right] {
                    tree.nodes.push(KdNode {
                        members: m,
                        children: None,
                        parent: Some(next),
                        depth,
                    });
                }
                tree.nodes[next].children = Some((l, l + 1));
            }
            next += 1;
        }
        tree
    }

    /// The nodes from `node` up to the root, `node` first.
    pub fn path_to_root(&self, node: usize) -> Vec<usize> {
        let mut path = vec![node];
        while let Some(p) = self.nodes[*path.last().unwrap()].parent {
            path.push(p);
        }
        path
    }

    /// The leaf holding sample `i`.
    pub fn leaf_of(&self, i: usize) -> Option<usize> {
        let mut node = 0;
        if self.nodes.first()?.members.binary_search(&i).is_err() {
            return None;
        }
        while let Some((l, r)) = self.nodes[node].children {
            node = if self.nodes[l].members.binary_search(&i).is_ok() {
                l
            } else {
                r
            };
        }
        Some(node)
    }
}

fn widest_axis(points: &[Point3<f64>], members: &[usize]) -> usize {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &m in members {
        for k in 0..3 {
            lo[k] = lo[k].min(points[m][k]);
            hi[k] = hi[k].max(points[m][k]);
        }
    }
    (0..3)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])).then(b.cmp(&a)))
        .unwrap_or(0)
}
