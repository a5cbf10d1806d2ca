//! The two-level branch-and-bound of Liu et al. (Algorithms 2 and 3).
//!
//! A BBNode is one KD-tree node `X^i` per finger. Its upper bound is the
//! monotone metric on the union of the nodes' samples, `Q(X^1 u ... u X^K)`
//! (Q1 over a fixed direction set: exactly monotone, so no grasp below a
//! BBNode beats it), and, when the sets of K samples are few enough to list,
//! the Q1 of the best tuple the BBNode holds, which is exact and never
//! higher (`tuples.rs`). BBNodes are explored best-first on that bound; a
//! non-leaf BBNode is split on its largest `X^i`. With the list, the local
//! solve first tries the best tuples, so the search starts with an
//! incumbent (`seed.rs`). A leaf (one sample per
//! finger) is accepted when the bottom-up kinematics check passes:
//! memoised feasibility per BBNode (true, false, unknown), a leaf below an
//! infeasible BBNode cut at once, ancestors marked feasible from a feasible
//! descendant (Lemma 5.1), and an infeasible leaf sending the check to its
//! parent BBNode (spheres and cones of Eqs. 6 and 8), each check warm-started
//! from the nearest feasible ancestor's answer (`check.rs`); an ancestor
//! holding few tuples above the incumbent is passed over, and spare threads
//! check the next leaves. Before any of that, a BBNode two of whose
//! fingers' bounding spheres lie further apart than those fingertips can
//! ever be is cut (the triangle inequality over the finger chains, exact).
//! With a cyclically symmetric gripper, a BBNode that holds no tuple whose
//! first finger has the smallest sample index is cut too: every tuple has
//! exactly one such cyclic shift, and the shifts are one grasp turned with
//! the hand (`symmetry.rs`). When the queue empties, the incumbent is
//! optimal in the restricted space (the samples); with no incumbent, no
//! feasible grasp exists there.
//!
//! A check that ends without proof (time limit, numerical trouble), or a
//! leaf whose answer fails the exact acceptance, is never taken for
//! infeasible: the BBNode counts as unproven and the plan's status becomes
//! `limit` unless its bound is at most the incumbent's certified Q1 or
//! within the certified Q1's tolerance of it (`gap` then covers it).

mod check;
mod joint;
mod seed;
mod tuples;

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::sync::Arc;
use std::time::Instant;

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::gripper::Gripper;
use crate::ik::local::LocalOptions;
use crate::ik::model::{IkAnswer, IkOptions, MicpAlgorithm};
use crate::ik::pipeline::{IkOutcome, IkRequest};
use crate::ik::verify::{Acceptance, GraspCheck};
use crate::metric::{search_directions, Q1Bracket, Q1Options, WrenchSpace};
use crate::object::contact::Contact;
use crate::object::sampling::{sample_surface, SampleOptions, SurfaceSamples};
use crate::object::Object;
use crate::reach::joint::{JointReach, JointReachOptions};
use crate::reach::pair::{PairReach, SampleReach};
use crate::tree::kdtree::KdTree;
use crate::tree::node_bounds::NodeBounds;

/// The planner's options; the defaults are the paper's (P = 100, N = 8, S = 8, eps = 0.05, Q1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanOptions {
    /// Surface samples, P.
    pub points: usize,
    /// Seed of the sampling (the plan is deterministic for a seed).
    pub seed: u64,
    /// Grid cells per axis of the IK MICP, N.
    pub cells: usize,
    /// Separating directions per colliding pair, S.
    pub directions: usize,
    /// Normal threshold eps (squared chord).
    pub eps: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Size of the fixed direction set of the monotone Q1.
    pub metric_directions: usize,
    /// Wall-clock limit in seconds.
    pub time_limit: Option<f64>,
    /// Most BBNodes popped.
    pub node_limit: Option<u64>,
    /// Stop at the first grasp whose certified Q1 reaches this.
    pub q_threshold: Option<f64>,
    /// Relative gap of the certified Q1 of each leaf tuple
    /// ([`Q1Options::tolerance`]).
    pub q1_tolerance: f64,
    /// How many best distinct grasps to return (at least 1).
    pub best: usize,
    /// Try the local exact solve before every MICP (Section V).
    pub local: bool,
    /// The mixed-integer conic algorithm of the IK. `Auto` takes
    /// branch-and-bound at leaf BBNodes (point targets, which in a plan are
    /// mostly infeasible: at N = 8 it proves that about three times faster
    /// than outer approximation) and for refutations with a node limit
    /// (which only branch-and-bound honours); the IK's own choice otherwise.
    pub algorithm: MicpAlgorithm,
    /// Seconds per MICP solve.
    pub micp_time_limit: Option<f64>,
    /// Run the collision loop at internal BBNodes too (Liu et al.'s
    /// Algorithm 4 everywhere). Off by default: an internal BBNode's check
    /// only serves to cut its subtree, and the MICP without collision rows,
    /// a relaxation, proves that as validly, in one solve, while the loop
    /// can take many. Leaves always get the whole check.
    pub internal_collisions: bool,
    /// Branch-and-bound nodes an internal BBNode's refutation may take
    /// (without `internal_collisions`; `None`: no limit; outer approximation,
    /// if asked for, has no node limit). Past it the BBNode
    /// counts as not refuted: like a feasible one, it is not checked again
    /// and its subtree stays. Only pruning is lost, never a grasp, and the
    /// limit, unlike a time limit, gives the same search on every run.
    pub refute_node_limit: Option<u64>,
    /// With a cyclically symmetric gripper ([`Gripper::is_cyclic`]), search
    /// one tuple of samples of each cyclic shift class only: those whose
    /// first finger's sample has the smallest index (a shifted tuple is the
    /// same grasp with the hand turned by `2 pi / K`).
    pub symmetry: bool,
    /// Kinematics checks run at once, speculatively up a leaf's chain of
    /// ancestors (0: one per core). The plan is the same for every value;
    /// only its speed changes.
    pub threads: usize,
    /// Most sets of K distinct samples listed for exact BBNode bounds (0:
    /// none). With C(P, K) at most this, every set's Q1 is computed before
    /// the search, and a BBNode's bound is the Q1 of the best tuple it
    /// holds instead of the monotone bound on its union, which is never
    /// lower (`tuples.rs`); the optimum is the same, the search smaller.
    pub tuple_limit: u64,
    /// Leaf tuples tried by the local solve, best first, before the search
    /// (with the tuple list; 0: none). The first that passes is the
    /// incumbent from the start; the others go straight to the MICP when
    /// the search reaches them (`seed.rs`). When none of them passes, the
    /// leaves' checks skip the local solve as well and go straight to the
    /// MICP (whose answers are still polished by it): every leaf check is
    /// then the same whenever it runs, so spare threads check leaves ahead.
    /// The optimum is the same.
    pub seed_tuples: usize,
    /// With the tuple list, an internal BBNode is refuted only when it
    /// holds at least this many tuples with Q1 above the incumbent, divided
    /// by the share of the plan's refutations so far that succeeded (one
    /// half before any; 0: every one, as in Liu et al.'s Algorithm 2).
    /// A refutation costs several leaf checks and may fail; fewer tuples
    /// are cheaper to check as leaves. The share is counted over the walk's
    /// applied checks, so the plan is the same for every thread count.
    pub refute_min_tuples: usize,
    /// Test every leaf tuple against the gripper's pairwise reach first
    /// ([`crate::reach::pair`]): a necessary condition of the exact kinematics on
    /// each pair of contacts (their distance and the angles of their
    /// normals), which refuses a tuple without an MICP. With the tuple list,
    /// BBNode bounds count refused tuples out. It refuses no exact grasp,
    /// only relaxation answers of the MICP that no configuration realises.
    /// Pairs of fingers over more than four joints are not tabled (the
    /// 3-finger gripper's), so there it changes nothing.
    pub pair_reach: bool,
    /// Joint grid cells per pair of fingers of the pairwise reach
    /// ([`crate::reach::pair::ReachOptions::cells`]); fewer build faster and refuse less.
    pub reach_cells: usize,
    /// Test every BBNode's contact regions (points at leaves, bounding
    /// spheres and normal cones above) against the joint reach of all
    /// fingertips first ([`crate::reach::joint`]): every pair's distance and
    /// normal angles at the same joint values, by bisection of the joint
    /// box. A necessary condition of the exact kinematics; a BBNode it
    /// refuses is infeasible without an MICP.
    pub joint_reach: bool,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            points: 100,
            seed: 0,
            cells: 8,
            directions: 8,
            eps: 0.05,
            mu: crate::metric::DEFAULT_MU,
            metric_directions: crate::metric::DEFAULT_DIRECTIONS,
            time_limit: None,
            node_limit: None,
            q_threshold: None,
            q1_tolerance: crate::metric::DEFAULT_Q1_TOLERANCE,
            best: 1,
            local: true,
            algorithm: MicpAlgorithm::Auto,
            micp_time_limit: None,
            internal_collisions: false,
            refute_node_limit: Some(DEFAULT_REFUTE_NODES),
            symmetry: true,
            threads: 0,
            tuple_limit: DEFAULT_TUPLE_LIMIT,
            seed_tuples: DEFAULT_SEED_TUPLES,
            refute_min_tuples: DEFAULT_REFUTE_MIN_TUPLES,
            pair_reach: true,
            reach_cells: crate::reach::pair::DEFAULT_REACH_CELLS,
            joint_reach: true,
        }
    }
}

/// The default of [`PlanOptions::tuple_limit`]: a million sets (P = 100,
/// K = 3 has 161,700, listed with the rest of the precompute in 0.4 s).
pub const DEFAULT_TUPLE_LIMIT: u64 = 1_000_000;

/// The default of [`PlanOptions::refute_min_tuples`].
pub const DEFAULT_REFUTE_MIN_TUPLES: usize = 8;

/// The default of [`PlanOptions::seed_tuples`].
pub const DEFAULT_SEED_TUPLES: usize = 1000;

/// The default of [`PlanOptions::refute_node_limit`]: about 9 s of
/// branch-and-bound on the internal BBNodes of the prism at N = 8, where the
/// refutations that succeed took 0.7 to 7 s.
pub const DEFAULT_REFUTE_NODES: u64 = 400;

/// Checks the settings of a restricted space shared by the planner and the
/// annealing baseline: a sample per finger at least, a metric direction and
/// a separating direction.
pub(crate) fn check_space(
    gripper: &Gripper,
    points: usize,
    metric_directions: usize,
    directions: usize,
) -> Result<(), GraspError> {
    if points < gripper.fingertips.len() {
        return Err(GraspError::input(
            "points",
            format!(
                "need at least one sample per finger ({}), got {points}",
                gripper.fingertips.len()
            ),
        ));
    }
    if metric_directions == 0 {
        return Err(GraspError::input(
            "metric_directions",
            "needs at least one direction",
        ));
    }
    if directions == 0 {
        return Err(GraspError::input(
            "directions",
            "needs at least one separating direction per colliding pair",
        ));
    }
    Ok(())
}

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
    /// The certified lower bound of Q1 ([`WrenchSpace::q1_certified`]):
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

/// Seconds per phase.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseSeconds {
    /// Sampling, KD-tree and bounds.
    pub precompute: f64,
    /// The high-level search without the IK.
    pub search: f64,
    /// MICP solves.
    pub micp: f64,
    /// Local solves.
    pub local: f64,
    /// Certified Q1 of leaf tuples ([`WrenchSpace::q1_certified`]).
    pub certify: f64,
    /// Everything.
    pub total: f64,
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
    /// Leaf tuples whose certified Q1 is 0: in no force closure, never a
    /// grasp (of them, `uncertified` were not proved either way).
    pub not_force_closure: u64,
    /// Leaf tuples left out as not in force closure whose Q1 bracket still
    /// had a positive upper bound at the cap on its work.
    pub uncertified: u64,
    /// Leaves whose check found a configuration that failed the exact
    /// acceptance ([`GraspCheck`]): not grasps, counted as unresolved.
    pub unverified: u64,
    /// BBNodes popped.
    pub nodes: u64,
    /// BBNodes cut because their bound could not beat the incumbent.
    pub cut_by_bound: u64,
    /// BBNodes cut by the kinematics check.
    pub cut_by_kinematics: u64,
    /// BBNodes cut because they hold no canonical tuple of a cyclic gripper.
    pub cut_by_symmetry: u64,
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
    /// Internal BBNodes whose refutation gave up at `refute_node_limit`.
    pub unrefuted_at_limit: u64,
    /// Internal BBNode checks (refutations tried; `refuted_internal` of
    /// them succeeded).
    pub refutations: u64,
    /// Kinematics checks the joint reach ([`PlanOptions::joint_reach`])
    /// proved infeasible without an MICP (each also in `kinematics_checks`).
    pub joint_refused: u64,
    /// Local solves of the seed before the search ([`PlanOptions::seed_tuples`]).
    pub seed_local_solves: u64,
    /// Leaf checks run ahead on spare threads (each also in `kinematics_checks`).
    pub checked_ahead: u64,
    /// Sets of samples the pairwise reach ([`PlanOptions::pair_reach`])
    /// left out of the tuple list: no ordering of them passes. (Without the
    /// list, the leaves it refuses count in `cut_by_kinematics`.)
    pub reach_refused: u64,
    /// Seconds per phase.
    pub seconds: PhaseSeconds,
    /// Incumbent and bound over nodes and time.
    pub history: Vec<Progress>,
    /// The samples the search ran over.
    pub samples: SurfaceSamples,
}

struct BbNode {
    nodes: Vec<usize>,
    parent: Option<usize>,
    /// Memoised kinematic feasibility (None: unknown).
    feasible: Option<bool>,
    /// The answer that proved it feasible, for warm starts.
    answer: Option<IkAnswer>,
    /// Where its children's scans of the tuple list start.
    scan: usize,
    /// A leaf's certified Q1, once it has been popped.
    bracket: Option<Q1Bracket>,
}

#[derive(PartialEq)]
struct Open(f64, usize);

impl Eq for Open {}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Open {
    /// Larger bound first; among equal bounds the older BBNode.
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0).then(other.1.cmp(&self.1))
    }
}

/// Progress reports while planning (for a progress bar).
pub trait PlanObserver {
    /// Called after every BBNode with the counts so far.
    fn update(&mut self, _nodes: u64, _incumbent: f64, _bound: f64, _micp_solves: u64) {}
}

impl PlanObserver for () {}

struct Search<'a> {
    gripper: &'a Gripper,
    object: &'a Object,
    tree: KdTree,
    bounds: Vec<NodeBounds>,
    samples: SurfaceSamples,
    space: WrenchSpace,
    /// The supports of every sample over the metric's fixed directions.
    table: tuples::SupportTable,
    /// Every set of K samples by Q1, for exact bounds (`tuple_limit`).
    tuples: Option<tuples::TupleList>,
    /// The gripper's pairwise reach on the samples (`pair_reach`).
    pair_reach: Option<Arc<SampleReach>>,
    /// Sets the pairwise reach left out of the list.
    reach_refused: u64,
    /// The joint reach of all fingertips (`joint_reach`; `None` where it
    /// refuses nothing), and its verdicts on leaf tuples (`joint.rs`).
    joint_reach: Option<JointReach>,
    joint_memo: HashMap<Vec<usize>, bool>,
    /// Leaf tuples whose local solve failed in the seed.
    local_failed: HashSet<Vec<usize>>,
    /// Leaf checks start with the local solve (off once the seed spent
    /// its whole budget without a hit: `seed.rs`).
    leaf_local: bool,
    /// Leaf checks run ahead on spare threads, by tuple, until the search
    /// reaches their leaf (`check.rs`).
    checked_ahead: HashMap<Vec<usize>, Result<IkOutcome, String>>,
    /// Leaf tuples the search has checked (not to be run ahead again).
    leaves_checked: HashSet<Vec<usize>>,
    /// Internal BBNodes are refuted only when they hold this many tuples above the incumbent.
    refute_min_tuples: usize,
    request: IkRequest,
    /// Per finger: how far its contact can be from the palm origin.
    reach: Vec<f64>,
    /// When the plan's time limit runs out.
    deadline: Option<Instant>,
    /// Kinematics checks run at once.
    threads: usize,
    /// Search canonical tuples only (a cyclic gripper, `symmetry` on).
    cyclic: bool,
    /// The collision loop at internal BBNodes too.
    internal_collisions: bool,
    /// Nodes of an internal BBNode's refutation.
    refute_node_limit: Option<u64>,
    bb: Vec<BbNode>,
    /// Kinematics checks that ended without proof.
    unresolved: u64,
    /// Certified Q1 of the sets of samples met so far (sorted sample indices).
    certified: HashMap<Vec<usize>, Q1Bracket>,
    /// How the certified Q1 is refined.
    q1_options: Q1Options,
    /// The acceptance of a reported grasp.
    acceptance: Acceptance,
    result_counts: Counts,
    seconds: PhaseSeconds,
}

#[derive(Default)]
struct Counts {
    checks: u64,
    refuted_internal: u64,
    /// Internal BBNode checks applied by the walk (refuted or not).
    refutations: u64,
    /// Leaf checks applied by the walk, and how many of them ran a solve
    /// (local or MICP) rather than being settled by a reach test.
    leaf_checks: u64,
    leaf_solves: u64,
    /// BBNode checks the joint reach settled (infeasible, no MICP).
    joint_refused: u64,
    unrefuted_at_limit: u64,
    micp_solves: u64,
    local_hits: u64,
    cut_by_kinematics: u64,
    seed_local_solves: u64,
    checked_ahead: u64,
}

impl Search<'_> {
    fn contact(&self, i: usize) -> Contact {
        self.samples.contact(i)
    }

    /// `Q(X^1 u ... u X^K)` over the fixed direction set.
    fn bound(&self, nodes: &[usize]) -> f64 {
        let mut members: Vec<usize> = nodes
            .iter()
            .flat_map(|&n| self.tree.nodes[n].members.iter().copied())
            .collect();
        members.sort_unstable();
        members.dedup();
        self.table.q1(&members)
    }

    /// A bound on every tuple BBNode `nodes` holds, with where its
    /// children's scans start: the monotone bound, capped by `parent` and,
    /// with the tuple list, the best tuple held (scanning from `from`; no
    /// deeper than needed to see it is at most `floor`). `None`: it holds no
    /// tuple of distinct (and, with symmetry, canonical) samples.
    fn bound_of(
        &self,
        nodes: &[usize],
        parent: f64,
        from: usize,
        floor: f64,
    ) -> Option<(f64, usize)> {
        let union = self.bound(nodes).min(parent);
        match &self.tuples {
            None => Some((union, from)),
            Some(list) => list
                .best_in(nodes, from, self.cyclic, floor)
                .map(|scan| (union.min(scan.bound), scan.next)),
        }
    }

    /// The reach test: two fingers whose nodes' bounding spheres lie further
    /// apart than the two fingertips can ever be (exact: [`Gripper::tip_reach`]).
    fn out_of_reach(&self, nodes: &[usize]) -> bool {
        let sphere = |n: usize| {
            let s = &self.bounds[n].sphere;
            (s.center, s.radius2.max(0.0).sqrt())
        };
        for i in 0..nodes.len() {
            for j in i + 1..nodes.len() {
                let ((ci, ri), (cj, rj)) = (sphere(nodes[i]), sphere(nodes[j]));
                let gap = (ci - cj).norm() - ri - rj;
                if gap > (self.reach[i] + self.reach[j]) * (1.0 + 1e-9) {
                    return true;
                }
            }
        }
        false
    }

    /// The certified Q1 of a set of samples (memoised over orderings).
    pub(super) fn certify(&mut self, tuple: &[usize]) -> Q1Bracket {
        let mut key = tuple.to_vec();
        key.sort_unstable();
        if let Some(q) = self.certified.get(&key) {
            return *q;
        }
        let contacts: Vec<Contact> = key.iter().map(|&i| self.contact(i)).collect();
        let clock = Instant::now();
        let q = self.space.q1_certified(&contacts, &self.q1_options);
        self.seconds.certify += clock.elapsed().as_secs_f64();
        self.certified.insert(key, q);
        q
    }

    /// The grasp of a leaf tuple at `answer`, when the exact acceptance
    /// passes ([`GraspCheck::of`]).
    pub(super) fn grasp_at(
        &mut self,
        tuple: &[usize],
        q1_search: f64,
        answer: IkAnswer,
    ) -> Result<Option<Grasp>, GraspError> {
        let bracket = self.certify(tuple);
        if !bracket.in_force_closure() {
            return Ok(None);
        }
        let contacts: Vec<Contact> = tuple.iter().map(|&i| self.contact(i)).collect();
        let check = GraspCheck::of(
            self.gripper,
            Some(self.object),
            &contacts,
            &answer,
            &self.acceptance,
        )?;
        let (answer, check) = if check.accepted {
            (answer, check)
        } else {
            // an answer within the grid's resolution (the MICP's): one more
            // local solve from it, with every start of the default options
            match self.polish(&contacts, &answer)? {
                Some(found) => found,
                None => return Ok(None),
            }
        };
        Ok(Some(Grasp::certified(
            tuple.to_vec(),
            contacts,
            bracket,
            q1_search,
            answer,
            check,
        )))
    }

    /// The local exact solve at `contacts` from `answer`, with the default
    /// starts; the configuration and its check when one passes.
    fn polish(
        &self,
        contacts: &[Contact],
        answer: &IkAnswer,
    ) -> Result<Option<(IkAnswer, GraspCheck)>, GraspError> {
        let targets: Vec<crate::ik::target::FingerTarget> = contacts
            .iter()
            .map(|&c| crate::ik::target::FingerTarget::Point(c))
            .collect();
        let start = crate::hand::configuration::Configuration {
            joints: answer.joints.clone(),
            rotation: answer.rotation,
            translation: answer.translation,
        };
        let options = LocalOptions {
            eps: self.acceptance.eps,
            ..LocalOptions::default()
        };
        let Some(found) = crate::ik::local::solve_local(
            self.gripper,
            &targets,
            Some(self.object),
            Some(&start),
            &options,
        )?
        else {
            return Ok(None);
        };
        let check = GraspCheck::of(
            self.gripper,
            Some(self.object),
            contacts,
            &found,
            &self.acceptance,
        )?;
        Ok(check.accepted.then_some((found, check)))
    }

    /// The targets of a leaf tuple (one sample per finger).
    fn point_targets(&self, tuple: &[usize]) -> Vec<crate::ik::target::FingerTarget> {
        tuple
            .iter()
            .map(|&i| crate::ik::target::FingerTarget::Point(self.contact(i)))
            .collect()
    }

    /// The reach test of [`Search::out_of_reach`] at a leaf tuple: whether it may pass.
    fn tuple_in_reach(&self, tuple: &[usize]) -> bool {
        let leaves: Option<Vec<usize>> = tuple.iter().map(|&i| self.tree.leaf_of(i)).collect();
        leaves.is_some_and(|l| !self.out_of_reach(&l))
    }

    /// Whether a BBNode may hold a canonical tuple: one whose first finger's
    /// sample is below every other finger's (always true without symmetry).
    fn may_be_canonical(&self, nodes: &[usize]) -> bool {
        if !self.cyclic {
            return true;
        }
        // members are ascending: the first is a node's smallest, the last its largest
        let smallest = |n: usize| self.tree.nodes[n].members.first().copied();
        let largest = |n: usize| self.tree.nodes[n].members.last().copied();
        let first = smallest(nodes[0]);
        nodes[1..].iter().all(|&n| largest(n) > first)
    }

    fn is_leaf(&self, b: usize) -> bool {
        self.bb[b]
            .nodes
            .iter()
            .all(|&n| self.tree.nodes[n].members.len() == 1)
    }
}

/// Whether a BBNode of bound `bound` may hold a grasp: one in force
/// closure, of positive Q1. The search's Q1 is an upper bound on the exact
/// one ([`WrenchSpace::q1_on`]), so a tuple it puts at 0 has wrenches in a
/// half-space and no force closure: it is no grasp, whatever the
/// kinematics.
fn holds_force_closure(bound: f64) -> bool {
    bound > 0.0
}

/// Plans the best grasp of `object` with `gripper`.
///
/// ```no_run
/// use mixcone_grasp::{plan, Gripper, Object, PlanOptions};
/// let object = Object::load(mixcone_grasp::object::catalogue::path("cylinder.obj"), 0.05).unwrap();
/// let hand = Gripper::builtin("three-finger").unwrap();
/// let options = PlanOptions { points: 12, cells: 2, ..Default::default() };
/// let result = plan(&object, &hand, &options, &mut ()).unwrap();
/// println!("{} with {} grasps", result.status.as_str(), result.grasps.len());
/// ```
pub fn plan(
    object: &Object,
    gripper: &Gripper,
    options: &PlanOptions,
    observer: &mut dyn PlanObserver,
) -> Result<PlanResult, GraspError> {
    let clock = Instant::now();
    check_space(
        gripper,
        options.points,
        options.metric_directions,
        options.directions,
    )?;
    for (name, limit) in [
        ("time_limit", options.time_limit),
        ("micp_time_limit", options.micp_time_limit),
    ] {
        if let Some(t) = limit.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(GraspError::input(
                name,
                format!("must be a positive number of seconds, got {t}"),
            ));
        }
    }
    if !(options.q1_tolerance.is_finite() && options.q1_tolerance >= 0.0) {
        return Err(GraspError::input(
            "q1_tolerance",
            format!("must be at least 0, got {}", options.q1_tolerance),
        ));
    }
    let samples = sample_surface(
        object,
        &SampleOptions {
            points: options.points,
            seed: options.seed,
            ..Default::default()
        },
    )?;
    let tree = KdTree::build(&samples.points);
    let bounds = NodeBounds::compute(&tree, &samples, options.eps)?;
    let space = WrenchSpace::new(object.centroid, object.r_max, options.mu)?;
    let k = gripper.fingertips.len();
    let dirs = search_directions(options.metric_directions);
    let table = tuples::SupportTable::new(&space, &samples.contacts(), &dirs);
    let pair_reach = if options.pair_reach {
        let reach = PairReach::shared(gripper, options.eps, options.reach_cells)?;
        reach
            .refuses_anything()
            .then(|| Arc::new(reach.over(&samples.contacts())))
    } else {
        None
    };
    let contacts = samples.contacts();
    let list = tuples::TupleList::build(
        &table,
        &tree,
        samples.points.len(),
        k,
        options.tuple_limit,
        pair_reach.clone(),
        Some(&tuples::Tightening {
            space: &space,
            contacts: &contacts,
        }),
    );
    let mut s = Search {
        gripper,
        object,
        tree,
        bounds,
        samples,
        space,
        table,
        reach_refused: list.as_ref().map_or(0, |l| l.refused_sets()),
        tuples: list,
        pair_reach,
        local_failed: HashSet::new(),
        joint_reach: options
            .joint_reach
            .then(|| JointReach::new(gripper, &JointReachOptions::default()))
            .transpose()?
            .filter(JointReach::refuses_anything),
        joint_memo: HashMap::new(),
        leaf_local: options.local,
        checked_ahead: HashMap::new(),
        leaves_checked: HashSet::new(),
        refute_min_tuples: options.refute_min_tuples,
        request: IkRequest {
            ik: IkOptions {
                cells: options.cells,
                eps: options.eps,
                algorithm: options.algorithm,
                time_limit: options.micp_time_limit,
                node_limit: None,
                progress: false,
                ..Default::default()
            },
            local: options.local.then(LocalOptions::default),
            directions: options.directions,
            ..Default::default()
        },
        reach: (0..k).map(|f| gripper.tip_reach(f)).collect(),
        deadline: options
            .time_limit
            .and_then(|t| std::time::Duration::try_from_secs_f64(t.max(0.0)).ok())
            .and_then(|d| clock.checked_add(d)),
        threads: match options.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        },
        cyclic: options.symmetry && gripper.is_cyclic(),
        internal_collisions: options.internal_collisions,
        refute_node_limit: options.refute_node_limit,
        bb: Vec::new(),
        unresolved: 0,
        certified: HashMap::new(),
        q1_options: Q1Options {
            tolerance: options.q1_tolerance,
            ..Q1Options::default()
        },
        acceptance: Acceptance {
            eps: options.eps,
            tolerance: LocalOptions::default().tolerance,
        },
        result_counts: Counts::default(),
        seconds: PhaseSeconds::default(),
    };
    s.seconds.precompute = clock.elapsed().as_secs_f64();
    let search_clock = Instant::now();
    let root = 0; // the KD-tree's root is node 0
    let root_nodes = vec![root; k];
    let best = options.best.max(1);
    let mut grasps: Vec<Grasp> = match s.tuples.take() {
        Some(list) if options.seed_tuples > 0 => {
            let seeded = s.seed(&list, options.seed_tuples, best);
            s.tuples = Some(list);
            seeded?
        }
        list => {
            s.tuples = list;
            Vec::new()
        }
    };
    let root = s.bound_of(&root_nodes, f64::INFINITY, 0, f64::NEG_INFINITY);
    s.bb.push(BbNode {
        nodes: root_nodes,
        parent: None,
        feasible: None,
        answer: None,
        scan: root.map_or(0, |r| r.1),
        bracket: None,
    });
    let mut queue = BinaryHeap::new();
    if let Some((root_bound, _)) = root.filter(|r| holds_force_closure(r.0)) {
        queue.push(Open(root_bound, 0));
    }
    let threshold = |g: &[Grasp]| g.len() >= best;
    // the certified Q1 of the best-th grasp: a BBNode whose bound is at
    // most this holds nothing better
    let incumbent = |g: &[Grasp]| {
        if threshold(g) {
            g[best - 1].q1
        } else {
            0.0
        }
    };
    // the largest certified upper bound of a grasp found (the optimum may
    // be up to it, even when its lower bound ranks it below another)
    let mut found_upper = grasps.iter().map(|g| g.q1_upper).fold(0.0, f64::max);
    let mut nodes = 0u64;
    let mut cut_by_bound = 0u64;
    let mut cut_by_symmetry = 0u64;
    let mut not_force_closure = 0u64;
    let mut uncertified = 0u64;
    let mut unverified = 0u64;
    let mut unproven: f64 = 0.0;
    let mut history = Vec::new();
    let mut stopped = false;
    while let Some(Open(bound, b)) = queue.pop() {
        let inc = incumbent(&grasps);
        if (threshold(&grasps) && bound <= inc) || !holds_force_closure(bound) {
            cut_by_bound += 1 + queue.len() as u64;
            queue.clear();
            break;
        }
        let over_time = options
            .time_limit
            .is_some_and(|t| clock.elapsed().as_secs_f64() >= t);
        let over_nodes = options.node_limit.is_some_and(|n| nodes >= n);
        let reached = options
            .q_threshold
            .is_some_and(|q| grasps.first().is_some_and(|g| g.q1 >= q));
        if over_time || over_nodes || reached {
            queue.push(Open(bound, b));
            stopped = true;
            break;
        }
        if s.is_leaf(b) && s.bb[b].bracket.is_none() {
            // a leaf's first pop: its certified Q1 replaces the monotone
            // bound, and it goes back in line at its certified upper bound
            let tuple = s.tuple_of(b);
            let bracket = s.certify(&tuple);
            s.bb[b].bracket = Some(bracket);
            if !bracket.in_force_closure() {
                not_force_closure += 1;
                if bracket.upper > 0.0 {
                    uncertified += 1;
                }
                continue;
            }
            queue.push(Open(bound.min(bracket.upper), b));
            continue;
        }
        nodes += 1;
        if s.is_leaf(b) {
            let members = s.tuple_of(b);
            let mut distinct = members.clone();
            distinct.sort_unstable();
            distinct.dedup();
            if grasps.iter().any(|g| g.samples == members) {
                // the seed's grasp, already counted
                s.bb[b].feasible = Some(true);
            } else if distinct.len() < members.len() {
                // two fingertips on one sample: their links would overlap
                s.bb[b].feasible = Some(false);
                s.result_counts.cut_by_kinematics += 1;
            } else {
                let floor = if threshold(&grasps) {
                    incumbent(&grasps)
                } else {
                    f64::NEG_INFINITY
                };
                match s.bottom_up(b, floor) {
                    Some(true) => {
                        let answer = s.bb[b]
                            .answer
                            .clone()
                            .expect("a feasible leaf has its answer");
                        let q1_search = s.table.q1(&distinct);
                        match s.grasp_at(&members, q1_search, answer)? {
                            Some(g) => {
                                found_upper = found_upper.max(g.q1_upper);
                                grasps.push(g);
                                rank(&mut grasps);
                                grasps.truncate(best);
                            }
                            None => {
                                // not an exact configuration: no grasp,
                                // and no proof that none exists
                                unverified += 1;
                                unproven = unproven.max(bound);
                            }
                        }
                    }
                    Some(false) => s.result_counts.cut_by_kinematics += 1,
                    None => unproven = unproven.max(bound),
                }
            }
        } else if !s.cut_above(b) {
            s.branch(
                b,
                bound,
                &grasps,
                best,
                &mut queue,
                &mut cut_by_bound,
                &mut cut_by_symmetry,
            );
        } else {
            s.result_counts.cut_by_kinematics += 1;
        }
        let open_bound = queue.peek().map_or(0.0, |o| o.0);
        let inc = grasps.first().map_or(0.0, |g| g.q1);
        if history.last().is_none_or(|h: &Progress| h.incumbent != inc) || nodes % 64 == 0 {
            history.push(Progress {
                nodes,
                seconds: search_clock.elapsed().as_secs_f64(),
                incumbent: inc,
                bound: open_bound.max(inc),
            });
        }
        observer.update(nodes, inc, open_bound.max(inc), s.result_counts.micp_solves);
    }
    let open_bound = queue.peek().map_or(0.0, |o| o.0).max(unproven);
    let inc = grasps.first().map_or(0.0, |g| g.q1);
    // a leaf left unproven (its check ended without proof, or its answer
    // failed the exact acceptance) leaves the proof whole only when its
    // bound is within the certified Q1's own tolerance of the incumbent
    // (for instance another finger order of the incumbent's own samples)
    let within = |b: f64| {
        let k = incumbent(&grasps);
        b <= k
            || (k > 0.0
                && b - k <= k * options.q1_tolerance / (1.0 - options.q1_tolerance).max(1e-12))
    };
    let status = if stopped || (unproven > 0.0 && !within(unproven)) {
        PlanStatus::Limit
    } else if grasps.is_empty() {
        PlanStatus::Infeasible
    } else {
        PlanStatus::Optimal
    };
    let bound = if status == PlanStatus::Limit {
        open_bound.max(found_upper)
    } else {
        found_upper.max(unproven)
    };
    let gap = (inc > 0.0).then(|| ((bound - inc) / inc).max(0.0));
    history.push(Progress {
        nodes,
        seconds: search_clock.elapsed().as_secs_f64(),
        incumbent: inc,
        bound,
    });
    let total = clock.elapsed().as_secs_f64();
    s.seconds.total = total;
    s.seconds.search =
        (total - s.seconds.precompute - s.seconds.micp - s.seconds.local - s.seconds.certify)
            .max(0.0);
    Ok(PlanResult {
        status,
        grasps,
        bound,
        gap,
        not_force_closure,
        uncertified,
        unverified,
        nodes,
        cut_by_bound,
        cut_by_kinematics: s.result_counts.cut_by_kinematics,
        cut_by_symmetry,
        micp_solves: s.result_counts.micp_solves,
        local_hits: s.result_counts.local_hits,
        unresolved_checks: s.unresolved,
        kinematics_checks: s.result_counts.checks,
        refuted_internal: s.result_counts.refuted_internal,
        unrefuted_at_limit: s.result_counts.unrefuted_at_limit,
        refutations: s.result_counts.refutations,
        joint_refused: s.result_counts.joint_refused,
        seed_local_solves: s.result_counts.seed_local_solves,
        checked_ahead: s.result_counts.checked_ahead,
        reach_refused: s.reach_refused,
        seconds: s.seconds,
        history,
        samples: s.samples,
    })
}

/// Orders grasps best first: by certified Q1, then by sample indices (so
/// ties break the same way on every run).
pub(super) fn rank(grasps: &mut [Grasp]) {
    grasps.sort_by(|a, b| {
        b.q1.total_cmp(&a.q1)
            .then_with(|| a.samples.cmp(&b.samples))
    });
}

impl Search<'_> {
    /// Splits BBNode `b` on its largest `X^i` and queues the children that
    /// may beat the incumbent.
    #[allow(clippy::too_many_arguments)]
    fn branch(
        &mut self,
        b: usize,
        bound: f64,
        grasps: &[Grasp],
        best: usize,
        queue: &mut BinaryHeap<Open>,
        cut_by_bound: &mut u64,
        cut_by_symmetry: &mut u64,
    ) {
        let (i, &n) = self.bb[b]
            .nodes
            .iter()
            .enumerate()
            .max_by_key(|(i, &n)| (self.tree.nodes[n].members.len(), std::cmp::Reverse(*i)))
            .expect("a finger");
        let (l, r) = self.tree.nodes[n]
            .children
            .expect("a non-leaf node has children");
        let incumbent = (grasps.len() >= best).then(|| grasps[best - 1].q1);
        for child in [l, r] {
            let mut nodes_i = self.bb[b].nodes.clone();
            nodes_i[i] = child;
            let floor = incumbent.unwrap_or(f64::NEG_INFINITY);
            let canonical = self.may_be_canonical(&nodes_i);
            let scanned = if canonical {
                self.bound_of(&nodes_i, bound, self.bb[b].scan, floor)
            } else {
                None
            };
            let (child_bound, scan) = scanned.unwrap_or((0.0, 0));
            let id = self.bb.len();
            self.bb.push(BbNode {
                nodes: nodes_i,
                parent: Some(b),
                feasible: None,
                answer: None,
                scan,
                bracket: None,
            });
            if !canonical {
                *cut_by_symmetry += 1;
            } else if scanned.is_none()
                || incumbent.is_some_and(|q| child_bound <= q)
                || !holds_force_closure(child_bound)
            {
                *cut_by_bound += 1;
            } else if self.out_of_reach(&self.bb[id].nodes) {
                self.bb[id].feasible = Some(false);
                self.result_counts.cut_by_kinematics += 1;
            } else {
                queue.push(Open(child_bound, id));
            }
        }
    }
}
