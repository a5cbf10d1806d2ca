//! What a plan returns: its status, grasps, bounds, counts and times.

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::ik::model::IkAnswer;
use crate::ik::verify::GraspCheck;
use crate::metric::Q1Bracket;
use crate::object::contact::Contact;
use crate::object::sampling::SurfaceSamples;

/// How a plan ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanStatus {
    /// The best grasp in the restricted space is proven.
    Optimal,
    /// No grasp in the restricted space is kinematically feasible: no
    /// tuple in force closure (Q1 above 0) passes the kinematics check.
    Infeasible,
    /// A limit (time, nodes, Q threshold) or an unproven check stopped the proof.
    Limit,
}

impl PlanStatus {
    /// The JSON name.
    pub fn as_str(self) -> &'static str {
        match self {
            PlanStatus::Optimal => "optimal",
            PlanStatus::Infeasible => "infeasible",
            PlanStatus::Limit => "limit",
        }
    }
}

/// A grasp: contacts, metric values and the configuration that reaches them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grasp {
    /// The sample index of each finger's contact.
    pub samples: Vec<usize>,
    /// The contacts in object coordinates, finger order.
    pub contacts: Vec<Contact>,
    /// Q1 over the fixed direction set: the monotone upper bound the
    /// search's BBNodes are bounded by.
    pub q1_search: f64,
    /// The certified lower bound of Q1 ([`crate::metric::WrenchSpace::q1_certified`]):
    /// what the search maximises and ranks grasps by.
    pub q1: f64,
    /// The certified upper bound of Q1.
    pub q1_upper: f64,
    /// The gripper's configuration and the object's pose in the palm frame.
    pub ik: IkAnswer,
    /// Its residuals by exact forward kinematics and collision queries
    /// (accepted: every reported grasp passes [`GraspCheck::of`]).
    pub check: GraspCheck,
}

impl Grasp {
    /// The grasp of `samples` (empty for contacts off the samples) at a
    /// configuration that passed `check`, with its certified Q1 and the
    /// monotone value `q1_search`; the upper bound is the lesser of the two
    /// (both bound Q1 from above), the residuals those of the check.
    pub fn certified(
        samples: Vec<usize>,
        contacts: Vec<Contact>,
        bracket: Q1Bracket,
        q1_search: f64,
        ik: IkAnswer,
        check: GraspCheck,
    ) -> Grasp {
        Grasp {
            samples,
            contacts,
            q1_search,
            q1: bracket.lower,
            q1_upper: bracket.upper.min(q1_search),
            ik: IkAnswer {
                position_residual: check.position_residual,
                normal_residual: check.normal_residual,
                ..ik
            },
            check,
        }
    }

    /// The palm's pose in object coordinates: (rotation, translation).
    pub fn gripper_pose(&self) -> (Rotation3<f64>, Vector3<f64>) {
        let r = self.ik.rotation.inverse();
        (r, -(r * self.ik.translation))
    }
}

/// One line of the convergence history.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// BBNodes popped so far.
    pub nodes: u64,
    /// Seconds since the search began.
    pub seconds: f64,
    /// Best certified Q1 found (0 without one).
    pub incumbent: f64,
    /// Best bound of the open BBNodes.
    pub bound: f64,
}

/// Seconds per phase. The phases of the kinematics checks (`micp`,
/// `local`, `reach`) are summed over the threads that ran them, so with
/// several threads they can add up to more than `total`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseSeconds {
    /// Sampling, KD-tree and bounds.
    pub precompute: f64,
    /// The high-level search without the kinematics checks: what `total`
    /// leaves after the other phases.
    pub search: f64,
    /// MICP solves.
    pub micp: f64,
    /// Local solves, and the rest of the IK's checks outside its MICP
    /// solves (models, collision queries).
    pub local: f64,
    /// The reach tests of the checks (pairwise, joint and pose reach,
    /// `crate::reach`): before a check's solves, and on a leaf between its
    /// local solve and its MICP.
    #[serde(default)]
    pub reach: f64,
    /// Certified Q1 of leaf tuples ([`crate::metric::WrenchSpace::q1_certified`]).
    pub certify: f64,
    /// Everything.
    pub total: f64,
}

/// What a plan counted: the search's BBNodes, its checks and its proofs.
/// Serialised as one flat JSON object (the `mixcone-grasp plan --json`
/// keys).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlanStats {
    /// BBNodes popped.
    pub nodes: u64,
    /// BBNodes cut because their bound could not beat the incumbent.
    pub cut_by_bound: u64,
    /// BBNodes cut by the kinematics check.
    pub cut_by_kinematics: u64,
    /// BBNodes cut because they hold no canonical tuple of a cyclic gripper.
    pub cut_by_symmetry: u64,
    /// Leaf tuples whose certified Q1 is 0: in no force closure, never a
    /// grasp (of them, `uncertified` were not proved either way).
    pub not_force_closure: u64,
    /// Leaf tuples left out as not in force closure whose Q1 bracket still
    /// had a positive upper bound at the cap on its work.
    pub uncertified: u64,
    /// Leaves whose check found a configuration that failed the exact
    /// acceptance ([`GraspCheck`]) and that the joint or pose reach at the
    /// acceptance's tolerance neither refuted nor turned into a grasp: not
    /// grasps, counted as unresolved.
    pub unverified: u64,
    /// Leaves whose check's answer failed the exact acceptance and where
    /// the joint or pose reach at the acceptance's tolerance
    /// ([`crate::reach::joint::JointReachOptions::at_tolerance`],
    /// [`crate::reach::pose::PoseReachOptions::at_tolerance`]) then
    /// proved that no configuration passes it (each also in
    /// `cut_by_kinematics`).
    #[serde(default)]
    pub refuted_at_acceptance: u64,
    /// Leaves whose check's answer failed the exact acceptance and where
    /// the pose reach at the acceptance's tolerance passed with a
    /// configuration that the local solve turned into a grasp.
    #[serde(default)]
    pub found_by_reach: u64,
    /// MICP solves.
    pub micp_solves: u64,
    /// Kinematics checks settled by the local solve.
    pub local_hits: u64,
    /// Kinematics checks that ended without proof (never taken for infeasible).
    pub unresolved_checks: u64,
    /// Kinematics checks run (each a local solve, then MICP solves unless it hit).
    pub kinematics_checks: u64,
    /// Internal BBNodes proven infeasible (each cutting its subtree).
    pub refuted_internal: u64,
    /// Internal BBNodes whose refutation gave up at its node limit
    /// ([`crate::planner::SearchPolicy::refute_node_limit`]).
    pub unrefuted_at_limit: u64,
    /// Internal BBNode checks (refutations tried; `refuted_internal` of
    /// them succeeded).
    pub refutations: u64,
    /// Leaf checks the walk applied, and of them those that ran a solve
    /// (local or MICP) rather than being settled by a reach test.
    pub leaf_checks: u64,
    /// See `leaf_checks`.
    pub leaf_solves: u64,
    /// Kinematics checks the joint reach
    /// ([`crate::planner::SearchPolicy::joint_reach`]), or at a leaf
    /// before its MICP the joint or pose reach at the acceptance's
    /// tolerance, proved infeasible without an MICP (each also in
    /// `kinematics_checks`).
    pub joint_refused: u64,
    /// Local solves of the seed before the search
    /// ([`crate::planner::SearchPolicy::seed_tuples`]).
    pub seed_local_solves: u64,
    /// Leaf checks run ahead on spare threads (each also in `kinematics_checks`).
    pub checked_ahead: u64,
    /// Sets of samples the pairwise reach
    /// ([`crate::planner::SearchPolicy::pair_reach`]) left out of the tuple
    /// list: no ordering of them passes. (Without the list, the leaves it
    /// refuses count in `cut_by_kinematics`.)
    pub reach_refused: u64,
}

/// What a plan found.
#[derive(Clone, Debug)]
pub struct PlanResult {
    /// How it ended.
    pub status: PlanStatus,
    /// The best distinct grasps, best first (empty when none was found).
    pub grasps: Vec<Grasp>,
    /// An upper bound on the certified Q1 of every grasp in the restricted
    /// space: the best bound of the BBNodes not explored, and the certified
    /// upper bounds of the grasps found (the optimum is at most this).
    pub bound: f64,
    /// `(bound - q1) / q1` of the best grasp (`None` without one): no grasp
    /// in the restricted space beats it by more.
    pub gap: Option<f64>,
    /// What the search counted.
    pub stats: PlanStats,
    /// Seconds per phase.
    pub seconds: PhaseSeconds,
    /// Incumbent and bound over nodes and time.
    pub history: Vec<Progress>,
    /// The samples the search ran over.
    pub samples: SurfaceSamples,
}
