//! The best-first walk over BBNodes (Algorithm 3 of Liu et al.), as named
//! steps: stopping, a leaf's first pop (its certified Q1), leaf expansion
//! (the kinematics check and the grasp), branching, and the record of the
//! convergence history; then the verdict.

use std::collections::BinaryHeap;
use std::sync::atomic::Ordering as AtomicOrdering;
use std::time::Instant;

use crate::error::GraspError;
use crate::ik::model::IkAnswer;
use crate::metric::FORCE_CLOSURE_FLOOR;
use crate::reach::pose::{PoseVerdict, PoseWitness};

use super::options::PlanOptions;
use super::result::{Grasp, PlanResult, PlanStatus, Progress};
use super::search::{BbNode, Open, Search};

/// Progress reports while planning (for a progress bar). It is called on
/// one of the plan's own threads, hence `Send`.
pub trait PlanObserver: Send {
    /// Called after every BBNode with the counts so far.
    fn update(&mut self, _nodes: u64, _incumbent: f64, _bound: f64, _micp_solves: u64) {}
}

impl PlanObserver for () {}

/// Whether a BBNode of bound `bound` may hold a grasp: one whose certified
/// Q1 can pass [`FORCE_CLOSURE_FLOOR`]. The search's Q1 is an upper bound
/// on the exact one ([`crate::metric::WrenchSpace::q1_on`]) up to its
/// rounding (`SURROGATE_ROUNDING`), so a tuple it puts at least that far
/// below the floor has a certified Q1 of 0: it is no grasp, whatever the
/// kinematics.
pub(super) fn holds_force_closure(bound: f64) -> bool {
    bound > FORCE_CLOSURE_FLOOR - SURROGATE_ROUNDING
}

/// How far the search's Q1 (a minimum over directions of maxima of dot
/// products of unit directions and wrenches of norm of order 1) can fall
/// below its exact value by rounding: a thousand times the double
/// precision's error of such sums.
const SURROGATE_ROUNDING: f64 = 1e-12;

/// Orders grasps best first: by certified Q1, then by sample indices (so
/// ties break the same way on every run).
pub(super) fn rank(grasps: &mut [Grasp]) {
    grasps.sort_by(|a, b| {
        b.q1.total_cmp(&a.q1)
            .then_with(|| a.samples.cmp(&b.samples))
    });
}

/// Why the walk ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ending {
    /// No open BBNode can beat the incumbent (or hold force closure).
    Exhausted,
    /// A limit (time, nodes, Q threshold) stopped it with BBNodes open.
    Stopped,
}

/// The walk's state: the open BBNodes by bound, the best grasps, and what
/// is left unproven.
pub(super) struct Walk {
    queue: BinaryHeap<Open>,
    grasps: Vec<Grasp>,
    /// How many grasps are wanted.
    best: usize,
    /// The largest certified upper bound of a grasp found (the optimum may
    /// be up to it, even when its lower bound ranks it below another).
    found_upper: f64,
    /// The largest bound of a leaf left without proof.
    unproven: f64,
    history: Vec<Progress>,
    /// When the search began (after the precompute, before the seed).
    clock: Instant,
}

impl Walk {
    /// The walk from the root BBNode (the KD-tree's root for every finger)
    /// with the seed's grasps.
    pub(super) fn start(
        search: &mut Search<'_>,
        grasps: Vec<Grasp>,
        best: usize,
        clock: Instant,
    ) -> Walk {
        let root_nodes = vec![0; search.gripper.fingertips.len()];
        let root = search.bound_of(&root_nodes, f64::INFINITY, 0, f64::NEG_INFINITY);
        search.bb.push(BbNode {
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
        Walk {
            queue,
            found_upper: grasps.iter().map(|g| g.q1_upper).fold(0.0, f64::max),
            grasps,
            best,
            unproven: 0.0,
            history: Vec::new(),
            clock,
        }
    }

    /// Whether `best` grasps are known.
    fn full(&self) -> bool {
        self.grasps.len() >= self.best
    }

    /// The certified Q1 of the best-th grasp: a BBNode whose bound is at
    /// most this holds nothing better (0 before `best` grasps are known).
    fn incumbent(&self) -> f64 {
        if self.full() {
            self.grasps[self.best - 1].q1
        } else {
            0.0
        }
    }

    /// Pops BBNodes best first until none can beat the incumbent or a
    /// limit stops the walk.
    fn run(
        &mut self,
        search: &mut Search<'_>,
        options: &PlanOptions,
        plan_clock: Instant,
        observer: &mut dyn PlanObserver,
    ) -> Result<Ending, GraspError> {
        while let Some(Open(bound, b)) = self.queue.pop() {
            if self.nothing_better_left(bound) {
                search.stats.cut_by_bound += 1 + self.queue.len() as u64;
                self.queue.clear();
                return Ok(Ending::Exhausted);
            }
            if self.full() && self.within_tolerance(bound, options) {
                // no open BBNode can beat the incumbent by more than the
                // certified Q1's tolerance: optimal within it, the bound
                // (and so the gap) covering them
                self.unproven = self.unproven.max(bound);
                search.stats.cut_by_bound += 1 + self.queue.len() as u64;
                self.queue.clear();
                return Ok(Ending::Exhausted);
            }
            if self.limit_reached(search, options, plan_clock) {
                self.queue.push(Open(bound, b));
                return Ok(Ending::Stopped);
            }
            if search.is_leaf(b) && search.bb[b].bracket.is_none() {
                self.first_pop_of_leaf(search, bound, b);
                continue;
            }
            search.stats.nodes += 1;
            if search.is_leaf(b) {
                self.expand_leaf(search, bound, b)?;
            } else if !search.cut_above(b) {
                self.branch(search, b, bound);
            } else {
                search.stats.cut_by_kinematics += 1;
            }
            self.record(search, observer);
        }
        Ok(Ending::Exhausted)
    }

    /// The best open bound cannot beat the incumbent, or holds no force
    /// closure: every open BBNode is cut.
    fn nothing_better_left(&self, bound: f64) -> bool {
        (self.full() && bound <= self.incumbent()) || !holds_force_closure(bound)
    }

    /// The time limit, the node limit or the Q threshold.
    fn limit_reached(
        &self,
        search: &Search<'_>,
        options: &PlanOptions,
        plan_clock: Instant,
    ) -> bool {
        let limits = &options.limits;
        let over_time = limits
            .time_limit
            .is_some_and(|t| plan_clock.elapsed().as_secs_f64() >= t);
        let over_nodes = limits.node_limit.is_some_and(|n| search.stats.nodes >= n);
        let reached = limits
            .q_threshold
            .is_some_and(|q| self.grasps.first().is_some_and(|g| g.q1 >= q));
        over_time || over_nodes || reached
    }

    /// A leaf's first pop: its certified Q1 replaces the monotone bound,
    /// and it goes back in line at its certified upper bound (or out, when
    /// it is in no force closure).
    fn first_pop_of_leaf(&mut self, search: &mut Search<'_>, bound: f64, b: usize) {
        let tuple = search.tuple_of(b);
        let bracket = search.certify(&tuple);
        search.bb[b].bracket = Some(bracket);
        if !bracket.in_force_closure() {
            search.stats.not_force_closure += 1;
            if bracket.upper > 0.0 {
                search.stats.uncertified += 1;
            }
            return;
        }
        self.queue.push(Open(bound.min(bracket.upper), b));
    }

    /// A leaf's kinematics check (Algorithm 2, bottom-up), and its grasp
    /// when the check passes and the exact acceptance holds.
    fn expand_leaf(
        &mut self,
        search: &mut Search<'_>,
        bound: f64,
        b: usize,
    ) -> Result<(), GraspError> {
        let members = search.tuple_of(b);
        let mut distinct = members.clone();
        distinct.sort_unstable();
        distinct.dedup();
        if self.grasps.iter().any(|g| g.samples == members) {
            // the seed's grasp, already counted
            search.bb[b].feasible = Some(true);
            return Ok(());
        }
        if distinct.len() < members.len() {
            // two fingertips on one sample: their links would overlap
            search.bb[b].feasible = Some(false);
            search.stats.cut_by_kinematics += 1;
            return Ok(());
        }
        let floor = if self.full() {
            self.incumbent()
        } else {
            f64::NEG_INFINITY
        };
        match search.bottom_up(b, floor)? {
            Some(true) => {
                let answer = search.bb[b]
                    .answer
                    .clone()
                    .expect("a feasible leaf has its answer");
                let q1_search = search.table.q1(&distinct);
                if let Some(g) = search.grasp_at(&members, q1_search, answer)? {
                    self.accept(g);
                    return Ok(());
                }
                let found = match search.reach_at_acceptance(&members) {
                    PoseVerdict::Refused => {
                        // no configuration passes the acceptance here
                        search.bb[b].feasible = Some(false);
                        search.stats.cut_by_kinematics += 1;
                        search.stats.refuted_at_acceptance += 1;
                        return Ok(());
                    }
                    // the reach's configuration, polished
                    PoseVerdict::Passed(near) => {
                        search.grasp_at(&members, q1_search, answer_at(near))?
                    }
                    PoseVerdict::Unsettled => None,
                };
                match found {
                    Some(g) => {
                        search.stats.found_by_reach += 1;
                        self.accept(g);
                    }
                    None => {
                        // not an exact configuration: no grasp, and no
                        // proof that none exists
                        search.stats.unverified += 1;
                        self.unproven = self.unproven.max(bound);
                    }
                }
            }
            Some(false) => search.stats.cut_by_kinematics += 1,
            None => self.unproven = self.unproven.max(bound),
        }
        Ok(())
    }

    /// A new grasp among the best.
    fn accept(&mut self, grasp: Grasp) {
        self.found_upper = self.found_upper.max(grasp.q1_upper);
        self.grasps.push(grasp);
        rank(&mut self.grasps);
        self.grasps.truncate(self.best);
    }

    /// Splits BBNode `b` on its largest `X^i` and queues the children that
    /// may beat the incumbent; the others are cut by symmetry, by bound or
    /// by reach.
    fn branch(&mut self, search: &mut Search<'_>, b: usize, bound: f64) {
        let (i, &n) = search.bb[b]
            .nodes
            .iter()
            .enumerate()
            .max_by_key(|(i, &n)| (search.tree.nodes[n].members.len(), std::cmp::Reverse(*i)))
            .expect("a finger");
        let (l, r) = search.tree.nodes[n]
            .children
            .expect("a non-leaf node has children");
        let incumbent = self.full().then(|| self.incumbent());
        for child in [l, r] {
            let mut nodes_i = search.bb[b].nodes.clone();
            nodes_i[i] = child;
            let floor = incumbent.unwrap_or(f64::NEG_INFINITY);
            let canonical = search.may_be_canonical(&nodes_i);
            let scanned = if canonical {
                search.bound_of(&nodes_i, bound, search.bb[b].scan, floor)
            } else {
                None
            };
            let (child_bound, scan) = scanned.unwrap_or((0.0, 0));
            let id = search.bb.len();
            search.bb.push(BbNode {
                nodes: nodes_i,
                parent: Some(b),
                feasible: None,
                answer: None,
                scan,
                bracket: None,
            });
            if !canonical {
                search.stats.cut_by_symmetry += 1;
            } else if scanned.is_none()
                || incumbent.is_some_and(|q| child_bound <= q)
                || !holds_force_closure(child_bound)
            {
                search.stats.cut_by_bound += 1;
            } else if search.out_of_reach(&search.bb[id].nodes) {
                search.bb[id].feasible = Some(false);
                search.stats.cut_by_kinematics += 1;
            } else {
                self.queue.push(Open(child_bound, id));
            }
        }
    }

    /// The convergence history (on every new incumbent and every 64
    /// BBNodes) and the observer.
    fn record(&mut self, search: &Search<'_>, observer: &mut dyn PlanObserver) {
        let nodes = search.stats.nodes;
        let open_bound = self.queue.peek().map_or(0.0, |o| o.0);
        let inc = self.grasps.first().map_or(0.0, |g| g.q1);
        if self
            .history
            .last()
            .is_none_or(|h: &Progress| h.incumbent != inc)
            || nodes % 64 == 0
        {
            self.history.push(Progress {
                nodes,
                seconds: self.clock.elapsed().as_secs_f64(),
                incumbent: inc,
                bound: open_bound.max(inc),
            });
        }
        observer.update(nodes, inc, open_bound.max(inc), search.stats.micp_solves);
    }

    /// The verdict: optimal when nothing open or unproven can beat the
    /// incumbent, infeasible when that holds without one, else limit; with
    /// the bound and gap, and the phases' seconds.
    fn finish(
        mut self,
        mut search: Search<'_>,
        ending: Ending,
        options: &PlanOptions,
        plan_clock: Instant,
    ) -> PlanResult {
        let open_bound = self.queue.peek().map_or(0.0, |o| o.0).max(self.unproven);
        let inc = self.grasps.first().map_or(0.0, |g| g.q1);
        let status = if ending == Ending::Stopped
            || (self.unproven > 0.0 && !self.within_tolerance(self.unproven, options))
        {
            PlanStatus::Limit
        } else if self.grasps.is_empty() {
            PlanStatus::Infeasible
        } else {
            PlanStatus::Optimal
        };
        let bound = if status == PlanStatus::Limit {
            open_bound.max(self.found_upper)
        } else {
            self.found_upper.max(self.unproven)
        };
        let gap = (inc > 0.0).then(|| ((bound - inc) / inc).max(0.0));
        self.history.push(Progress {
            nodes: search.stats.nodes,
            seconds: self.clock.elapsed().as_secs_f64(),
            incumbent: inc,
            bound,
        });
        let seconds = &mut search.seconds;
        seconds.total = plan_clock.elapsed().as_secs_f64();
        seconds.reach = search.reach_nanos.load(AtomicOrdering::Relaxed) as f64 * 1e-9;
        let phases =
            seconds.precompute + seconds.micp + seconds.local + seconds.reach + seconds.certify;
        seconds.search = (seconds.total - phases).max(0.0);
        PlanResult {
            status,
            grasps: self.grasps,
            bound,
            gap,
            stats: search.stats,
            seconds: search.seconds,
            history: self.history,
            samples: search.samples,
        }
    }

    /// A leaf left unproven (its check ended without proof, or its answer
    /// failed the exact acceptance) leaves the proof whole only when its
    /// bound is within the certified Q1's own tolerance of the incumbent
    /// (for instance another finger order of the incumbent's own samples).
    fn within_tolerance(&self, bound: f64, options: &PlanOptions) -> bool {
        let k = self.incumbent();
        let tolerance = options.problem.q1_tolerance;
        bound <= k || (k > 0.0 && bound - k <= k * tolerance / (1.0 - tolerance).max(1e-12))
    }
}

/// Algorithm 3 of Liu et al. over a prepared search: the seed's grasps,
/// the walk, the verdict.
pub(super) fn search_best_first(
    mut search: Search<'_>,
    options: &PlanOptions,
    plan_clock: Instant,
    observer: &mut dyn PlanObserver,
) -> Result<PlanResult, GraspError> {
    let search_clock = Instant::now();
    let best = options.problem.best.max(1);
    let grasps = search.seed_incumbent(options.policy.seed_tuples, best)?;
    let mut walk = Walk::start(&mut search, grasps, best, search_clock);
    let ending = walk.run(&mut search, options, plan_clock, observer)?;
    Ok(walk.finish(search, ending, options, plan_clock))
}

/// The pose reach's configuration as an IK answer, its residuals not yet
/// measured (infinite).
fn answer_at(near: PoseWitness) -> IkAnswer {
    IkAnswer {
        joints: near.joints,
        rotation: near.rotation,
        translation: near.translation,
        position_residual: f64::INFINITY,
        normal_residual: f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_bounds_that_can_pass_the_force_closure_floor_hold_a_grasp() {
        // rounding leaves a flat tuple's search Q1 at about 1e-16
        for flat in [0.0, 8.5e-16, 1e-12, 0.5 * FORCE_CLOSURE_FLOOR] {
            assert!(!holds_force_closure(flat), "{flat}");
        }
        // a bound at the floor may still hold a tuple certified just above it
        for open in [FORCE_CLOSURE_FLOOR, 1e-6, 0.2] {
            assert!(holds_force_closure(open), "{open}");
        }
    }
}
