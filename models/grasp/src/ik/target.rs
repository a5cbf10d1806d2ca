//! What each finger must reach: a point with its normal at a leaf of the
//! KD-tree, the bounding spheres and normal cones of a node and its
//! ancestors above it.

use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::object::contact::Contact;
use crate::object::sampling::SurfaceSamples;
use crate::tree::bounds::{NormalCone, Sphere};
use crate::tree::kdtree::KdTree;
use crate::tree::node_bounds::NodeBounds;

/// What one finger must reach.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum FingerTarget {
    /// A leaf KD-tree node: one point with its inward normal (Eqs. 4 and 7).
    Point(Contact),
    /// An internal KD-tree node: the bounding spheres and normal cones of the
    /// node and its ancestors (Eqs. 6 and 8): the fingertip inside every
    /// sphere `||tip - R c - t||^2 <= r^2`, its normal inside every cone
    /// `||n_tip - R m||^2 <= eps'`.
    Region {
        /// Bounding spheres in object coordinates.
        spheres: Vec<Sphere>,
        /// Cones of inward normals in object coordinates, each with its
        /// widened threshold eps' as `eps`.
        cones: Vec<NormalCone>,
    },
}

impl FingerTarget {
    /// The target of KD-tree node `node`: its point at a leaf, else the
    /// spheres and cones (with eps') of the node and every ancestor.
    pub fn of_node(
        tree: &KdTree,
        bounds: &[NodeBounds],
        samples: &SurfaceSamples,
        node: usize,
    ) -> FingerTarget {
        let members = &tree.nodes[node].members;
        if members.len() == 1 {
            return FingerTarget::Point(samples.contact(members[0]));
        }
        let path = tree.path_to_root(node);
        FingerTarget::Region {
            spheres: path.iter().map(|&n| bounds[n].sphere).collect(),
            cones: path
                .iter()
                .map(|&n| NormalCone {
                    axis: bounds[n].cone.axis,
                    eps: bounds[n].eps_prime,
                })
                .collect(),
        }
    }

    /// The largest distance from the object frame's origin a fingertip on
    /// this target can be at.
    pub(crate) fn reach(&self) -> f64 {
        match self {
            FingerTarget::Point(c) => c.point.coords.norm(),
            FingerTarget::Region { spheres, .. } => spheres
                .iter()
                .map(|s| s.center.coords.norm() + s.radius2.max(0.0).sqrt())
                .fold(0.0, f64::max),
        }
    }

    /// Refuses non-finite values and negative radii, naming target `i`.
    pub(crate) fn check(&self, i: usize) -> Result<(), GraspError> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let ok = match self {
            FingerTarget::Point(t) => {
                finite(t.point.coords.as_slice()) && finite(t.inward_normal.as_slice())
            }
            FingerTarget::Region { spheres, cones } => {
                spheres.iter().all(|s| {
                    finite(s.center.coords.as_slice()) && s.radius2.is_finite() && s.radius2 >= 0.0
                }) && cones
                    .iter()
                    .all(|c| finite(c.axis.as_slice()) && c.eps.is_finite() && c.eps >= 0.0)
            }
        };
        if ok {
            Ok(())
        } else {
            Err(GraspError::input(
                "targets",
                format!("target {i} is not finite or has a negative radius"),
            ))
        }
    }
}
