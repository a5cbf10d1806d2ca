//! The precomputation of Algorithm 1, line 3-4: per KD-tree node, its
//! bounding sphere, its normal cone (of the inward normals) and eps'.

use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::object::sampling::SurfaceSamples;
use crate::tree::bounds::{bounding_sphere, eps_prime, normal_cone, NormalCone, Sphere};
use crate::tree::kdtree::KdTree;

/// The bounding volumes of one KD-tree node.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NodeBounds {
    /// The minimal bounding sphere of the node's points.
    pub sphere: Sphere,
    /// The minimal cone of the node's inward normals.
    pub cone: NormalCone,
    /// eps'(X): the cone widened by the user's threshold.
    pub eps_prime: f64,
}

impl NodeBounds {
    /// The bounds of every node of `tree` over `samples`, with user threshold `eps`.
    pub fn compute(
        tree: &KdTree,
        samples: &SurfaceSamples,
        eps: f64,
    ) -> Result<Vec<NodeBounds>, GraspError> {
        if !(eps.is_finite() && (0.0..=4.0).contains(&eps)) {
            return Err(GraspError::input(
                "eps",
                format!("must lie in [0, 4], got {eps}"),
            ));
        }
        let inward = samples.inward_normals();
        tree.nodes
            .iter()
            .map(|node| {
                let points: Vec<_> = node.members.iter().map(|&i| samples.points[i]).collect();
                let normals: Vec<_> = node.members.iter().map(|&i| inward[i]).collect();
                let sphere = bounding_sphere(&points)?;
                let cone = normal_cone(&normals)?;
                Ok(NodeBounds {
                    sphere,
                    cone,
                    eps_prime: eps_prime(cone.eps, eps),
                })
            })
            .collect()
    }
}
