//! The search's state: the precomputed space (samples, KD-tree, bounding
//! volumes, support table, tuple list, reach tables), the BBNodes, the
//! memo of checks and the counts, with the bounds and tests a BBNode gets.

use std::cmp::Ordering;
use std::collections::{HashMap, HashSet};
use std::sync::atomic::AtomicU64;
use std::sync::Arc;
use std::time::Instant;

use crate::error::GraspError;
use crate::hand::configuration::Configuration;
use crate::hand::gripper::Gripper;
use crate::ik::local::{solve_local, LocalOptions};
use crate::ik::model::{IkAnswer, IkOptions};
use crate::ik::outcome::IkOutcome;
use crate::ik::pipeline::IkRequest;
use crate::ik::target::FingerTarget;
use crate::ik::verify::{Acceptance, GraspCheck};
use crate::metric::{search_directions, Q1Bracket, Q1Options, WrenchSpace};
use crate::object::contact::Contact;
use crate::object::sampling::{sample_surface, SampleOptions, SurfaceSamples};
use crate::object::Object;
use crate::reach::joint::{JointReach, JointReachOptions};
use crate::reach::pair::{PairReach, SampleReach};
use crate::reach::pose::PoseReachOptions;
use crate::reach::tips::TipReach;
use crate::tree::kdtree::KdTree;
use crate::tree::node_bounds::NodeBounds;

use super::options::PlanOptions;
use super::result::{Grasp, PhaseSeconds, PlanStats};
use super::tuples;

pub(super) struct BbNode {
    pub(super) nodes: Vec<usize>,
    pub(super) parent: Option<usize>,
    /// Memoised kinematic feasibility (None: unknown).
    pub(super) feasible: Option<bool>,
    /// The answer that proved it feasible, for warm starts.
    pub(super) answer: Option<IkAnswer>,
    /// Where its children's scans of the tuple list start.
    pub(super) scan: usize,
    /// A leaf's certified Q1, once it has been popped.
    pub(super) bracket: Option<Q1Bracket>,
}

#[derive(PartialEq)]
pub(super) struct Open(pub(super) f64, pub(super) usize);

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

pub(super) struct Search<'a> {
    pub(super) gripper: &'a Gripper,
    pub(super) object: &'a Object,
    pub(super) tree: KdTree,
    pub(super) bounds: Vec<NodeBounds>,
    pub(super) samples: SurfaceSamples,
    pub(super) space: WrenchSpace,
    /// The supports of every sample over the metric's fixed directions.
    pub(super) table: tuples::SupportTable,
    /// Every set of K samples by Q1, for exact bounds (`tuple_limit`).
    pub(super) tuples: Option<tuples::TupleList>,
    /// The gripper's pairwise reach on the samples (`pair_reach`).
    pub(super) pair_reach: Option<Arc<SampleReach>>,
    /// The joint reach of all fingertips (`joint_reach`; `None` where it
    /// cannot refuse anything), and its verdicts on leaf tuples
    /// (`joint.rs`).
    pub(super) joint_reach: Option<JointReach>,
    pub(super) joint_memo: HashMap<Vec<usize>, bool>,
    /// The joint reach, or where it cannot refuse anything the pose reach,
    /// at the acceptance's tolerance: the last word on a leaf whose answer
    /// does not polish (`joint.rs`).
    pub(super) exact_reach: Option<TipReach>,
    /// Leaf tuples whose local solve failed in the seed.
    pub(super) local_failed: HashSet<Vec<usize>>,
    /// Leaf checks start with the local solve (off once the seed spent
    /// its whole budget without a hit: `seed.rs`).
    pub(super) leaf_local: bool,
    /// Leaf checks run ahead on spare threads, by tuple, until the search
    /// reaches their leaf (`check.rs`).
    pub(super) checked_ahead: HashMap<Vec<usize>, IkOutcome>,
    /// Leaf tuples the search has checked (not to be run ahead again).
    pub(super) leaves_checked: HashSet<Vec<usize>>,
    /// Internal BBNodes are refuted only when they hold this many tuples above the incumbent.
    pub(super) refute_min_tuples: usize,
    pub(super) request: IkRequest,
    /// Per finger: how far its contact can be from the palm origin.
    pub(super) reach: Vec<f64>,
    /// When the plan's time limit runs out.
    pub(super) deadline: Option<Instant>,
    /// Kinematics checks run at once.
    pub(super) threads: usize,
    /// Search canonical tuples only (a cyclic gripper, `symmetry` on).
    pub(super) cyclic: bool,
    /// The collision loop at internal BBNodes too.
    pub(super) internal_collisions: bool,
    /// Nodes of an internal BBNode's refutation.
    pub(super) refute_node_limit: Option<u64>,
    pub(super) bb: Vec<BbNode>,
    /// Certified Q1 of the sets of samples met so far (sorted sample indices).
    pub(super) certified: HashMap<Vec<usize>, Q1Bracket>,
    /// How the certified Q1 is refined.
    pub(super) q1_options: Q1Options,
    /// The acceptance of a reported grasp.
    pub(super) acceptance: Acceptance,
    pub(super) stats: PlanStats,
    pub(super) seconds: PhaseSeconds,
    /// Nanoseconds in the reach tests of leaves before their MICP, summed
    /// over threads (the checks run in parallel on a shared search).
    pub(super) reach_nanos: AtomicU64,
}

impl<'a> Search<'a> {
    /// The precompute of Algorithm 1 of Liu et al. (lines 1-4): the
    /// surface samples, the KD-tree and its nodes' bounding volumes, the
    /// supports of every sample, the tuple list with its exact bounds, and
    /// the reach tables.
    pub(super) fn prepare(
        object: &'a Object,
        gripper: &'a Gripper,
        options: &PlanOptions,
        clock: Instant,
    ) -> Result<Search<'a>, GraspError> {
        let (problem, limits, policy) = (&options.problem, &options.limits, &options.policy);
        let samples = sample_surface(
            object,
            &SampleOptions {
                points: problem.points,
                seed: problem.seed,
                ..Default::default()
            },
        )?;
        let tree = KdTree::build(&samples.points);
        let bounds = NodeBounds::compute(&tree, &samples, problem.eps)?;
        let space = WrenchSpace::new(object.centroid, object.r_max, problem.mu)?;
        let k = gripper.fingertips.len();
        let dirs = search_directions(problem.metric_directions);
        let table = tuples::SupportTable::new(&space, &samples.contacts(), &dirs);
        let pair_reach = if policy.pair_reach {
            let reach = PairReach::shared(gripper, problem.eps, policy.reach_cells)?;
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
            policy.tuple_limit,
            pair_reach.clone(),
            Some(&tuples::Tightening {
                space: &space,
                contacts: &contacts,
            }),
        );
        let stats = PlanStats {
            reach_refused: list.as_ref().map_or(0, |l| l.refused_sets()),
            ..PlanStats::default()
        };
        let acceptance = Acceptance {
            eps: problem.eps,
            tolerance: LocalOptions::default().tolerance,
        };
        // the pose reach only at the acceptance: in the search its coarse
        // test costs more than the MICP solves it saves
        let joint_reach = match policy.joint_reach {
            true => Some(JointReach::new(gripper, &JointReachOptions::default())?)
                .filter(JointReach::refuses_anything),
            false => None,
        };
        let exact_reach = match policy.joint_reach {
            true => TipReach::of(
                gripper,
                &JointReachOptions::at_tolerance(acceptance.tolerance),
                &PoseReachOptions::at_tolerance(acceptance.tolerance),
            )?,
            false => None,
        };
        Ok(Search {
            gripper,
            object,
            tree,
            bounds,
            samples,
            space,
            table,
            tuples: list,
            pair_reach,
            local_failed: HashSet::new(),
            joint_reach,
            joint_memo: HashMap::new(),
            exact_reach,
            leaf_local: policy.local,
            checked_ahead: HashMap::new(),
            leaves_checked: HashSet::new(),
            refute_min_tuples: policy.refute_min_tuples,
            request: IkRequest {
                ik: IkOptions {
                    cells: problem.cells,
                    eps: problem.eps,
                    algorithm: policy.algorithm,
                    time_limit: limits.micp_time_limit,
                    node_limit: None,
                    progress: false,
                    ..Default::default()
                },
                local: policy.local.then(LocalOptions::default),
                directions: problem.directions,
                ..Default::default()
            },
            reach: (0..k).map(|f| gripper.tip_reach(f)).collect(),
            deadline: limits
                .time_limit
                .and_then(|t| std::time::Duration::try_from_secs_f64(t.max(0.0)).ok())
                .and_then(|d| clock.checked_add(d)),
            threads: super::resolved_threads(policy.threads),
            cyclic: policy.symmetry && gripper.is_cyclic(),
            internal_collisions: policy.internal_collisions,
            refute_node_limit: policy.refute_node_limit,
            bb: Vec::new(),
            certified: HashMap::new(),
            q1_options: Q1Options {
                tolerance: problem.q1_tolerance,
                ..Q1Options::default()
            },
            acceptance,
            stats,
            seconds: PhaseSeconds {
                precompute: clock.elapsed().as_secs_f64(),
                ..PhaseSeconds::default()
            },
            reach_nanos: AtomicU64::new(0),
        })
    }
}

impl Search<'_> {
    pub(super) fn contact(&self, i: usize) -> Contact {
        self.samples.contact(i)
    }

    /// `Q(X^1 u ... u X^K)` over the fixed direction set.
    pub(super) fn bound(&self, nodes: &[usize]) -> f64 {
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
    pub(super) fn bound_of(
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
    pub(super) fn out_of_reach(&self, nodes: &[usize]) -> bool {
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
    pub(super) fn polish(
        &self,
        contacts: &[Contact],
        answer: &IkAnswer,
    ) -> Result<Option<(IkAnswer, GraspCheck)>, GraspError> {
        let targets: Vec<FingerTarget> = contacts.iter().map(|&c| FingerTarget::Point(c)).collect();
        let start = Configuration {
            joints: answer.joints.clone(),
            rotation: answer.rotation,
            translation: answer.translation,
        };
        let options = LocalOptions {
            eps: self.acceptance.eps,
            ..LocalOptions::default()
        };
        let Some(found) = solve_local(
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
    pub(super) fn point_targets(&self, tuple: &[usize]) -> Vec<FingerTarget> {
        tuple
            .iter()
            .map(|&i| FingerTarget::Point(self.contact(i)))
            .collect()
    }

    /// The reach test of [`Search::out_of_reach`] at a leaf tuple: whether it may pass.
    pub(super) fn tuple_in_reach(&self, tuple: &[usize]) -> bool {
        let leaves: Option<Vec<usize>> = tuple.iter().map(|&i| self.tree.leaf_of(i)).collect();
        leaves.is_some_and(|l| !self.out_of_reach(&l))
    }

    /// Whether a BBNode may hold a canonical tuple: one whose first finger's
    /// sample is below every other finger's (always true without symmetry).
    pub(super) fn may_be_canonical(&self, nodes: &[usize]) -> bool {
        if !self.cyclic {
            return true;
        }
        // members are ascending: the first is a node's smallest, the last its largest
        let smallest = |n: usize| self.tree.nodes[n].members.first().copied();
        let largest = |n: usize| self.tree.nodes[n].members.last().copied();
        let first = smallest(nodes[0]);
        nodes[1..].iter().all(|&n| largest(n) > first)
    }

    pub(super) fn is_leaf(&self, b: usize) -> bool {
        self.bb[b]
            .nodes
            .iter()
            .all(|&n| self.tree.nodes[n].members.len() == 1)
    }
}
