//! The planner's options in three groups: the problem (the restricted space
//! and what is optimised over it), the limits (when to stop without a
//! proof) and the search policy (how the search runs: the optimum is the
//! same for every policy). Each group validates itself.
//!
//! In JSON (a batch manifest's `options`) the groups are flat: one object
//! with any of the fields of the three groups, and no other.

use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::gripper::Gripper;
use crate::ik::model::MicpAlgorithm;

/// The restricted space and what is optimised over it; the defaults are
/// Liu et al.'s (P = 100, N = 8, S = 8, eps = 0.05, Q1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanProblem {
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
    /// Relative gap of the certified Q1 of each leaf tuple
    /// ([`crate::metric::Q1Options::tolerance`]).
    pub q1_tolerance: f64,
    /// How many best distinct grasps to return (at least 1).
    pub best: usize,
}

impl Default for PlanProblem {
    fn default() -> Self {
        PlanProblem {
            points: 100,
            seed: 0,
            cells: 8,
            directions: 8,
            eps: 0.05,
            mu: crate::metric::DEFAULT_MU,
            metric_directions: crate::metric::DEFAULT_DIRECTIONS,
            q1_tolerance: crate::metric::DEFAULT_Q1_TOLERANCE,
            best: 1,
        }
    }
}

impl PlanProblem {
    /// Refuses a space the planner cannot search with `gripper`.
    pub fn validate(&self, gripper: &Gripper) -> Result<(), GraspError> {
        check_space(
            gripper,
            self.points,
            self.metric_directions,
            self.directions,
        )?;
        if !(self.q1_tolerance.is_finite() && self.q1_tolerance >= 0.0) {
            return Err(GraspError::input(
                "q1_tolerance",
                format!("must be at least 0, got {}", self.q1_tolerance),
            ));
        }
        Ok(())
    }
}

/// When a plan stops without a proof.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanLimits {
    /// Wall-clock limit in seconds.
    pub time_limit: Option<f64>,
    /// Most BBNodes popped.
    pub node_limit: Option<u64>,
    /// Stop at the first grasp whose certified Q1 reaches this.
    pub q_threshold: Option<f64>,
    /// Seconds per MICP solve.
    pub micp_time_limit: Option<f64>,
}

impl PlanLimits {
    /// Refuses time limits that are not positive numbers of seconds.
    pub fn validate(&self) -> Result<(), GraspError> {
        for (name, limit) in [
            ("time_limit", self.time_limit),
            ("micp_time_limit", self.micp_time_limit),
        ] {
            if let Some(t) = limit.filter(|t| !(t.is_finite() && *t > 0.0)) {
                return Err(GraspError::input(
                    name,
                    format!("must be a positive number of seconds, got {t}"),
                ));
            }
        }
        Ok(())
    }
}

/// How the search runs. The optimum is the same for every policy; only
/// the search's size and speed change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SearchPolicy {
    /// Try the local exact solve before every MICP (Section V).
    pub local: bool,
    /// The mixed-integer conic algorithm of the IK. `Auto` takes
    /// branch-and-bound at every BBNode: at leaves (point targets, which in
    /// a plan are mostly infeasible) it proves that about three times faster
    /// than outer approximation at N = 8, only it honours a node limit, and
    /// at internal BBNodes it took the 3-finger gripper's plan of the prism
    /// (P = 100, N = 8) from 96 s to 87 s.
    pub algorithm: MicpAlgorithm,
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
    /// only its speed changes. The plan runs on a thread pool of this many
    /// threads of its own, not on rayon's global pool.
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
    /// Under a time limit the seed stops after a quarter of the time left.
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

impl Default for SearchPolicy {
    fn default() -> Self {
        SearchPolicy {
            local: true,
            algorithm: MicpAlgorithm::Auto,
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

impl SearchPolicy {
    /// Refuses a pairwise reach table of no cells.
    pub fn validate(&self) -> Result<(), GraspError> {
        if self.pair_reach && self.reach_cells == 0 {
            return Err(GraspError::input(
                "reach_cells",
                "the pairwise reach needs at least one cell (or pair_reach off)",
            ));
        }
        Ok(())
    }
}

/// The planner's options: what to solve, when to stop, how to search.
///
/// ```
/// use mixcone_grasp::{PlanLimits, PlanOptions, PlanProblem};
/// let options = PlanOptions {
///     problem: PlanProblem { points: 30, cells: 4, ..Default::default() },
///     limits: PlanLimits { time_limit: Some(60.0), ..Default::default() },
///     ..Default::default()
/// };
/// // in JSON the groups are one flat object
/// let json = serde_json::to_value(&options).unwrap();
/// assert_eq!(json["points"], 30);
/// let back: PlanOptions = serde_json::from_value(json).unwrap();
/// assert_eq!(back, options);
/// assert!(serde_json::from_str::<PlanOptions>(r#"{"pionts": 30}"#).is_err());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "serde_json::Map<String, serde_json::Value>")]
pub struct PlanOptions {
    /// The restricted space and the metric.
    #[serde(flatten)]
    pub problem: PlanProblem,
    /// When to stop without a proof.
    #[serde(flatten)]
    pub limits: PlanLimits,
    /// How to search.
    #[serde(flatten)]
    pub policy: SearchPolicy,
}

impl PlanOptions {
    /// Validates every group.
    pub fn validate(&self, gripper: &Gripper) -> Result<(), GraspError> {
        self.problem.validate(gripper)?;
        self.limits.validate()?;
        self.policy.validate()
    }
}

/// The field names a group serialises to.
fn fields_of<T: Serialize>(group: &T) -> Vec<String> {
    match serde_json::to_value(group) {
        Ok(serde_json::Value::Object(map)) => map.keys().cloned().collect(),
        _ => Vec::new(),
    }
}

/// The fields of `map` that belong to a group with `fields`.
fn part_of(
    map: &serde_json::Map<String, serde_json::Value>,
    fields: &[String],
) -> serde_json::Value {
    serde_json::Value::Object(
        map.iter()
            .filter(|(k, _)| fields.contains(k))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect(),
    )
}

impl TryFrom<serde_json::Map<String, serde_json::Value>> for PlanOptions {
    type Error = String;

    /// One flat object: every field belongs to one group, none is unknown.
    fn try_from(map: serde_json::Map<String, serde_json::Value>) -> Result<Self, String> {
        let problem = fields_of(&PlanProblem::default());
        let limits = fields_of(&PlanLimits::default());
        let policy = fields_of(&SearchPolicy::default());
        if let Some(unknown) = map
            .keys()
            .find(|k| !(problem.contains(k) || limits.contains(k) || policy.contains(k)))
        {
            let mut known: Vec<&String> = problem.iter().chain(&limits).chain(&policy).collect();
            known.sort();
            let known: Vec<&str> = known.iter().map(|k| k.as_str()).collect();
            return Err(format!(
                "unknown field `{unknown}`, expected one of {}",
                known.join(", ")
            ));
        }
        let text = |e: serde_json::Error| e.to_string();
        Ok(PlanOptions {
            problem: serde_json::from_value(part_of(&map, &problem)).map_err(text)?,
            limits: serde_json::from_value(part_of(&map, &limits)).map_err(text)?,
            policy: serde_json::from_value(part_of(&map, &policy)).map_err(text)?,
        })
    }
}

/// The default of [`SearchPolicy::tuple_limit`]: a million sets (P = 100,
/// K = 3 has 161,700, listed with the rest of the precompute in 0.4 s).
pub const DEFAULT_TUPLE_LIMIT: u64 = 1_000_000;

/// The default of [`SearchPolicy::refute_min_tuples`].
pub const DEFAULT_REFUTE_MIN_TUPLES: usize = 8;

/// The default of [`SearchPolicy::seed_tuples`].
pub const DEFAULT_SEED_TUPLES: usize = 1000;

/// The default of [`SearchPolicy::refute_node_limit`]: about 9 s of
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
