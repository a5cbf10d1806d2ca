//! # mixcone-grasp
//!
//! The globally optimal grasp planner of "New Formulation of Mixed-Integer
//! Conic Programming for Globally Optimal Grasp Planning", written as models on
//! the mixcone DSL.
//!
//! - Part 1: objects ([`Object`]: mesh, volume centroid, `r_max`, convex
//!   parts), Poisson-disk surface samples ([`sample_surface`]), the KD-tree
//!   ([`KdTree`]) with per-node bounding spheres and normal cones
//!   ([`NodeBounds`]), the Q1 and Q_VEW metrics ([`WrenchSpace`]) and
//!   grippers as data files with forward kinematics ([`Gripper`]).
//! - Part 2: the IK as an MICP ([`IkModel`], and Dai et al.'s [`DaiModel`]),
//!   lazy collision rows ([`collision`]), the local exact solve
//!   ([`solve_local`]) and both together ([`solve_node_ik`]).
//! - Part 3: the two-level branch-and-bound ([`plan`]) and the annealing
//!   baseline it is compared with ([`anneal()`]).
//!
//! Every optimisation problem is stated in the DSL and solved by its
//! default registry or a chosen algorithm.
//!
//! ```
//! use mixcone_grasp::{Gripper, KdTree, NodeBounds, Object, SampleOptions, sample_surface};
//! let object = Object::load(mixcone_grasp::objects::path("cylinder.obj"), 1.0).unwrap();
//! let samples = sample_surface(&object, &SampleOptions { points: 16, ..Default::default() }).unwrap();
//! let tree = KdTree::build(&samples.points);
//! let bounds = NodeBounds::compute(&tree, &samples, 0.05).unwrap();
//! assert_eq!(bounds.len(), tree.nodes.len());
//! let hand = Gripper::builtin("barrett").unwrap();
//! assert_eq!(hand.dofs.len(), 4);
//! ```

#![warn(missing_docs)]

pub mod anneal;
pub mod bounds;
pub mod collision;
pub mod dai;
pub mod directions;
mod error;
pub mod gripper;
pub mod ik;
pub mod ik_solve;
pub mod joint_reach;
pub mod kdtree;
pub mod local;
pub mod mesh;
pub mod metric;
pub mod object;
pub mod objects;
pub mod planner;
pub mod plots;
pub mod progress;
pub mod reach;
pub mod rng;
pub mod rotation;
pub mod sampling;
pub mod scene;
pub mod surface;
mod symmetry;
pub mod tree_bounds;
pub mod urdf;
pub mod verify;

pub use anneal::{
    anneal, anneal_observed, AnnealContacts, AnnealObserver, AnnealOptions, AnnealPoint,
    AnnealResult,
};
pub use bounds::{bounding_sphere, eps_prime, normal_cone, NormalCone, Sphere};
pub use dai::{solve_dai_ik, DaiModel};
pub use error::GraspError;
pub use gripper::{Fingertip, Gripper, JointKind, Kinematics};
pub use ik::{node_feasible, solve_ik, FingerTarget, IkAnswer, IkModel, IkOptions, MicpAlgorithm};
pub use ik_solve::{solve_grasp_ik, solve_node_ik, IkOutcome, IkRequest};
pub use joint_reach::{ContactRegion, JointReach, JointReachOptions};
pub use kdtree::{KdNode, KdTree};
pub use local::{solve_local, LocalOptions, LocalStart};
pub use mesh::Mesh;
pub use metric::{Contact, Q1Bracket, Q1Options, WrenchSpace, DEFAULT_DIRECTIONS, DEFAULT_MU};
pub use mixcone;
pub use object::{ConvexPart, Object, PartSource};
pub use planner::{plan, Grasp, PlanObserver, PlanOptions, PlanResult, PlanStatus};
pub use reach::{PairReach, ReachOptions, SampleReach};
pub use sampling::{sample_surface, SampleOptions, SurfaceSamples};
pub use tree_bounds::NodeBounds;
pub use urdf::{load_urdf, FingertipFile, PackagePath};
pub use verify::{Acceptance, GraspCheck};
