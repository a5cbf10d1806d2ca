//! # mixcone-grasp
//!
//! The globally optimal grasp planner of "New Formulation of Mixed-Integer
//! Conic Programming for Globally Optimal Grasp Planning", written as models on
//! the mixcone DSL.
//!
//! The modules are layers; each uses only those listed before it:
//!
//! | layer | what it holds |
//! |---|---|
//! | [`math`] | the random generator, rotations, direction sets |
//! | [`object`] | meshes, objects ([`Object`]), contacts, surface samples ([`sample_surface`]) |
//! | [`tree`] | the KD-tree ([`KdTree`]) and its nodes' bounding volumes ([`NodeBounds`]) |
//! | [`metric`] | Q1 and Q_VEW ([`WrenchSpace`]), certified brackets |
//! | [`hand`] | grippers with forward kinematics ([`Gripper`]), URDF hands, collision shapes |
//! | [`reach`] | necessary conditions of reach ([`PairReach`], [`JointReach`], [`PoseReach`]) |
//! | [`ik`] | the IK MICP ([`IkModel`], Dai et al.'s [`DaiModel`]), collision rows, the local solve, the pipeline ([`solve_node_ik`]), the acceptance rule ([`GraspCheck`]) |
//! | [`planner`] | the two-level branch-and-bound ([`plan`]) |
//! | [`mod@anneal`] | the annealing baseline ([`anneal()`]) |
//! | [`report`] | progress, figures and scenes |
//!
//! The names re-exported here are for users; inside the crate every
//! import names its module.
//!
//! Every optimisation problem is stated in the DSL and solved by its
//! default registry or a chosen algorithm.
//!
//! ```
//! use mixcone_grasp::{Gripper, KdTree, NodeBounds, Object, SampleOptions, sample_surface};
//! let object = Object::load(mixcone_grasp::object::catalogue::path("cylinder.obj"), 1.0).unwrap();
//! let samples = sample_surface(&object, &SampleOptions { points: 16, ..Default::default() }).unwrap();
//! let tree = KdTree::build(&samples.points);
//! let bounds = NodeBounds::compute(&tree, &samples, 0.05).unwrap();
//! assert_eq!(bounds.len(), tree.nodes.len());
//! let hand = Gripper::builtin("barrett").unwrap();
//! assert_eq!(hand.dofs.len(), 4);
//! ```

#![warn(missing_docs)]

pub mod anneal;
mod error;
pub mod hand;
pub mod ik;
pub mod math;
pub mod metric;
pub mod object;
pub mod planner;
pub mod reach;
pub mod report;
pub mod tree;

pub use anneal::{
    anneal, anneal_observed, AnnealContacts, AnnealObserver, AnnealOptions, AnnealPoint,
    AnnealResult,
};
pub use error::GraspError;
pub use hand::configuration::Configuration;
pub use hand::gripper::{Fingertip, Gripper, JointKind, Kinematics};
pub use hand::urdf::{load_urdf, FingertipFile, PackagePath};
pub use ik::dai::{solve_dai_ik, DaiModel};
pub use ik::local::{solve_local, LocalOptions};
pub use ik::model::{node_feasible, solve_ik, IkAnswer, IkModel, IkOptions, MicpAlgorithm};
pub use ik::outcome::{Found, IkOutcome, IkVerdict, Refutation, Unresolved};
pub use ik::pipeline::{
    solve_grasp_ik, solve_node_ik, solve_node_local, solve_node_micp, IkRequest,
};
pub use ik::target::FingerTarget;
pub use ik::verify::{Acceptance, GraspCheck};
pub use metric::{Q1Bracket, Q1Options, WrenchSpace, DEFAULT_DIRECTIONS, DEFAULT_MU};
pub use mixcone;
pub use object::catalogue as objects;
pub use object::contact::Contact;
pub use object::mesh::Mesh;
pub use object::sampling::{sample_surface, SampleOptions, SurfaceSamples};
pub use object::{ConvexPart, Object, PartSource};
pub use planner::{
    plan, Grasp, PlanLimits, PlanObserver, PlanOptions, PlanProblem, PlanResult, PlanStats,
    PlanStatus, SearchPolicy,
};
pub use reach::joint::{ContactRegion, JointReach, JointReachOptions};
pub use reach::pair::{PairReach, ReachOptions, SampleReach};
pub use reach::pose::{PoseReach, PoseReachOptions, PoseVerdict, PoseWitness};
pub use reach::tips::TipReach;
pub use tree::bounds::{bounding_sphere, eps_prime, normal_cone, NormalCone, Sphere};
pub use tree::kdtree::{KdNode, KdTree};
pub use tree::node_bounds::NodeBounds;
