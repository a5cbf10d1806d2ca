//! The bottom-up kinematics check of a leaf BBNode (Algorithm 2 of the seed
//! paper), run on several cores.
//!
//! Feasibility is monotone along a BBNode's ancestry (Lemma 5.1: a child's
//! MICP is its parent's with more constraints). Algorithm 2 walks the chain
//! from a leaf up to its nearest ancestor already known feasible (or the
//! root) one MICP at a time, stopping at the first feasible BBNode, whose
//! ancestors are then feasible too; every infeasible BBNode on the way cuts
//! its subtree.
//!
//! Every check first tests the reach tests, which prove infeasibility
//! without a solve: a leaf's tuple against the pairwise reach
//! (`crate::reach::pair`), and any BBNode's targets against the joint reach of
//! all fingertips (`joint.rs`, `crate::reach::joint`).
//!
//! A leaf gets the whole check: the local solve, then the joint or pose
//! reach at the acceptance's tolerance (`Search::refuted_before_micp`),
//! then the MICP and its collision loop. An
//! internal BBNode only serves to cut, so unless
//! `PlanOptions::internal_collisions` it gets a refutation: the MICP without
//! collision rows (a relaxation), by branch-and-bound within
//! `PlanOptions::refute_node_limit` nodes. "Feasible" at an internal BBNode
//! therefore means "not refuted": it stops walks and is not checked again.
//!
//! With the tuple list (`tuples.rs`), an internal BBNode holding fewer than
//! `PlanOptions::refute_min_tuples` tuples above the incumbent, divided by
//! the share of refutations that succeeded so far, is passed over and stays
//! unknown: checking those tuples as leaves costs less than a refutation,
//! which may fail. The walk goes on to its parent, which holds more. On the
//! prism at P = 100, N = 8, refutations of the parents of leaves (two
//! tuples each) took 2.9 s on average against 0.8 s per leaf check; on the
//! torus with the Barrett hand, 2 of 48 refutations succeeded, at 1.3 to
//! 3 s each against 0.1 to 0.4 s per leaf.
//!
//! A check that proves nothing ends the walk, except while the leaf itself
//! is unproven: then an infeasible BBNode further up can still prove it
//! infeasible, so the walk goes on.
//!
//! With `threads` workers, the next `threads` BBNodes of the chain are
//! checked at once, speculatively. Their answers are applied in chain order
//! as the walk one at a time would have, and a check above the first
//! feasible one is dropped unread: the memo, and so the whole search, is the
//! same for every number of threads. Threads the chain leaves idle check
//! the leaves listed next after this one, the ones the best-first search
//! reaches next, but only those whose check does not depend on when it runs
//! (the seed already ran their local solve, the only part with a warm
//! start); their outcomes wait for the search to reach their leaf, and the
//! ones it never reaches (cut by an incumbent or an infeasible ancestor)
//! are dropped. Every check starts its local solve from
//! the answer of the nearest ancestor known feasible (the warm start of
//! Fig. 4d).

use std::sync::atomic::Ordering as AtomicOrdering;
use std::sync::Arc;
use std::time::Instant;

use rayon::prelude::*;

use crate::error::GraspError;
use crate::ik::model::IkAnswer;
use crate::ik::outcome::{IkOutcome, IkVerdict, Refutation, Unresolved};
use crate::ik::pipeline::{solve_node_ik, solve_node_local, solve_node_micp};
use crate::ik::target::FingerTarget;

use super::Search;

/// Grids up to this many cells per axis count as small: an internal
/// BBNode's refutation on them skips the local solve, and a leaf's check
/// the reach before its MICP.
const SMALL_GRID_CELLS: usize = 4;

/// What one check proved.
enum Checked {
    Feasible(IkAnswer),
    Infeasible,
    /// An internal BBNode's refutation gave up at its node limit: treated
    /// as feasible by the walk, without an answer.
    NotRefuted,
    /// Nothing either way (a limit, numerical trouble, a stalled collision loop).
    Unproven,
}

impl Search<'_> {
    /// The kinematics check of one BBNode (Algorithm 4 with the local solve
    /// first).
    fn run_check(&self, b: usize, warm: Option<&IkAnswer>) -> Result<IkOutcome, GraspError> {
        let targets: Vec<FingerTarget> = self.bb[b]
            .nodes
            .iter()
            .map(|&n| FingerTarget::of_node(&self.tree, &self.bounds, &self.samples, n))
            .collect();
        let leaf = self.is_leaf(b).then(|| self.tuple_of(b));
        self.check_targets(&targets, leaf.as_deref(), warm)
    }

    /// The check of the leaf whose samples are `tuple` (finger order),
    /// without a warm start.
    fn check_tuple(&self, tuple: &[usize]) -> Result<IkOutcome, GraspError> {
        self.check_targets(&self.point_targets(tuple), Some(tuple), None)
    }

    /// The samples of leaf BBNode `b`, finger order.
    pub(super) fn tuple_of(&self, b: usize) -> Vec<usize> {
        self.bb[b]
            .nodes
            .iter()
            .map(|&n| self.tree.nodes[n].members[0])
            .collect()
    }

    /// The check of `targets`: a leaf's (`tuple`: its samples) or an
    /// internal BBNode's. A solve that ends without proof is an unresolved
    /// outcome; an error is bad input or a broken model.
    fn check_targets(
        &self,
        targets: &[FingerTarget],
        tuple: Option<&[usize]>,
        warm: Option<&IkAnswer>,
    ) -> Result<IkOutcome, GraspError> {
        if let (Some(t), Some(reach)) = (tuple, &self.pair_reach) {
            if !self.timed_reach(|| reach.admits(t)).0 {
                // no exact configuration reaches these samples (reach.rs)
                return Ok(IkOutcome::without_solve(IkVerdict::Infeasible {
                    by: Refutation::PairReach,
                }));
            }
        }
        if !self.timed_reach(|| self.joint_admits(targets, tuple)).0 {
            // nor do any joint values reach these targets together
            // (joint.rs)
            return Ok(IkOutcome::without_solve(IkVerdict::Infeasible {
                by: Refutation::JointReach,
            }));
        }
        let mut request = self.request.clone();
        let leaf = tuple.is_some();
        // an internal BBNode's check only has to refute
        // (PlanOptions::internal_collisions, refute_node_limit)
        request.refute_only = !leaf && !self.internal_collisions;
        if tuple.is_some_and(|t| !self.leaf_local || self.local_failed.contains(t)) {
            // the seed ran this local solve already, or found the local
            // solves of leaves hopeless (seed.rs)
            request.local = None;
        }
        if request.refute_only {
            request.ik.node_limit = self.refute_node_limit;
            if request.ik.cells <= SMALL_GRID_CELLS {
                // on a small grid the MICP settles a refutation in
                // milliseconds, a twentieth of a local solve
                request.local = None;
            }
        }
        let clock = Instant::now();
        // the IK's seconds: the check's, less its reach tests'
        let mut reach_seconds = 0.0;
        if let Some(t) = tuple {
            // a leaf: the local solve, then the reach at the acceptance's
            // tolerance, which refutes in a fraction of the MICP's time,
            // then the MICP
            if let Some(found) =
                solve_node_local(self.gripper, Some(self.object), targets, &request, warm)?
            {
                return Ok(found);
            }
            // on a small grid the MICP is the cheaper test
            let refuted = match request.ik.cells <= SMALL_GRID_CELLS {
                true => None,
                false => {
                    let (refuted, seconds) = self.timed_reach(|| self.refuted_before_micp(t));
                    reach_seconds = seconds;
                    refuted
                }
            };
            if let Some(by) = refuted {
                let mut outcome = IkOutcome::without_solve(IkVerdict::Infeasible { by });
                outcome.seconds = clock.elapsed().as_secs_f64() - reach_seconds;
                return Ok(outcome);
            }
        }
        // the plan's time limit bounds every MICP solve too
        if let Some(deadline) = self.deadline {
            let left = deadline
                .saturating_duration_since(Instant::now())
                .as_secs_f64();
            if left <= 0.0 {
                return Ok(IkOutcome::without_solve(IkVerdict::Unresolved {
                    why: Unresolved::PlanTimeLimit,
                }));
            }
            // each MICP solve, and the collision loop's solves together
            request.ik.time_limit = Some(request.ik.time_limit.map_or(left, |t| t.min(left)));
            request.time_budget = Some(request.time_budget.map_or(left, |t| t.min(left)));
        }
        let solved = match tuple {
            // the leaf's local solve ran above
            Some(_) => solve_node_micp(self.gripper, Some(self.object), targets, &request),
            None => solve_node_ik(self.gripper, Some(self.object), targets, &request, warm),
        };
        let mut outcome = match solved {
            Err(e) if e.is_unproven_solve() => IkOutcome::without_solve(IkVerdict::Unresolved {
                why: Unresolved::Solve(Arc::new(e)),
            }),
            other => other?,
        };
        // with the local solve before it
        outcome.seconds = clock.elapsed().as_secs_f64() - reach_seconds;
        Ok(outcome)
    }

    /// `reach()` and its seconds, which are booked as the reach's
    /// (`PhaseSeconds::reach`).
    pub(super) fn timed_reach<T>(&self, reach: impl FnOnce() -> T) -> (T, f64) {
        let clock = Instant::now();
        let verdict = reach();
        let elapsed = clock.elapsed();
        let nanos = u64::try_from(elapsed.as_nanos()).unwrap_or(u64::MAX);
        self.reach_nanos.fetch_add(nanos, AtomicOrdering::Relaxed);
        (verdict, elapsed.as_secs_f64())
    }

    /// Counts what a check did.
    fn tally(&mut self, outcome: &IkOutcome) {
        self.stats.kinematics_checks += 1;
        self.stats.micp_solves += outcome.micp_solves as u64;
        if outcome.joint_refused() {
            self.stats.joint_refused += 1;
        }
        if outcome.local_hit() {
            self.stats.local_hits += 1;
        }
        self.seconds.micp += outcome.micp_seconds;
        self.seconds.local += outcome.seconds - outcome.micp_seconds;
    }

    /// What a check proved.
    fn verdict(outcome: IkOutcome) -> Checked {
        match outcome.verdict {
            // only refutations get a node limit
            IkVerdict::Unresolved { why } if why.at_node_limit() => Checked::NotRefuted,
            IkVerdict::Unresolved { .. } => Checked::Unproven,
            IkVerdict::Feasible { answer, .. } => Checked::Feasible(answer),
            IkVerdict::Infeasible { .. } => Checked::Infeasible,
        }
    }

    /// Whether `b` or one of its ancestors is known infeasible.
    pub(super) fn cut_above(&self, b: usize) -> bool {
        let mut at = Some(b);
        while let Some(c) = at {
            if self.bb[c].feasible == Some(false) {
                return true;
            }
            at = self.bb[c].parent;
        }
        false
    }

    /// Whether refuting internal BBNode `c` may pay: it holds at least
    /// `refute_min_tuples / (p * s)` tuples above `floor` (the incumbent),
    /// with `p` the share of refutations so far that succeeded (see
    /// [`refutation_share`]) and `s` the share of leaf checks that needed
    /// a solve (see [`leaf_solve_share`]). Fewer cost less to check one by
    /// one as leaves than a refutation that succeeds that rarely, the more
    /// so where the reach tests settle most leaves without a solve.
    fn worth_refuting(&self, c: usize, floor: f64) -> bool {
        let Some(list) = &self.tuples else {
            return true;
        };
        if self.refute_min_tuples == 0 {
            return true;
        }
        let share = refutation_share(self.stats.refuted_internal, self.stats.refutations)
            * leaf_solve_share(self.stats.leaf_solves, self.stats.leaf_checks);
        let most = (self.refute_min_tuples as f64 / share)
            .ceil()
            .min(usize::MAX as f64) as usize;
        // at most one tuple per choice of a sample in each node
        let capacity = self.bb[c]
            .nodes
            .iter()
            .map(|&n| self.tree.nodes[n].members.len())
            .try_fold(1usize, |p, m| p.checked_mul(m))
            .unwrap_or(usize::MAX);
        capacity >= most
            && list.count_above(&self.bb[c].nodes, self.bb[c].scan, self.cyclic, floor, most)
                >= most
    }

    /// Up to `count` leaf tuples listed after leaf `b`'s, with Q1 above
    /// `floor`, that the search is likely to reach next and whose check
    /// does not depend on when it runs (no local solve left to warm-start),
    /// for the spare threads of `b`'s check.
    fn leaves_ahead(&self, b: usize, count: usize, floor: f64) -> Vec<Vec<usize>> {
        let Some(list) = &self.tuples else {
            return Vec::new();
        };
        let own = self.tuple_of(b);
        let root = vec![0; own.len()];
        let mut ahead = Vec::new();
        let from = self.bb[b].scan;
        for position in from..list.len().min(from + LOOK_AHEAD) {
            if count == 0 || list.q1_at(position) <= floor {
                break;
            }
            for tuple in list.assignments(position, &root, self.cyclic) {
                let timeless = self.request.local.is_none()
                    || !self.leaf_local
                    || self.local_failed.contains(&tuple);
                if self.joint_refused(&tuple) {
                    // settled without a solve when the search gets there
                    continue;
                }
                let done =
                    self.checked_ahead.contains_key(&tuple) || self.leaves_checked.contains(&tuple);
                if tuple == own || !timeless || done {
                    continue;
                }
                if self.tuple_in_reach(&tuple) {
                    ahead.push(tuple);
                    if ahead.len() == count {
                        return ahead;
                    }
                }
            }
        }
        ahead
    }

    /// Algorithm 2 from leaf `b`: `Some(true)` feasible, `Some(false)`
    /// infeasible (the leaf or an ancestor), `None` unproven. Internal
    /// BBNodes holding fewer than `refute_min_tuples` tuples above `floor`
    /// are passed over (they stay unknown).
    pub(super) fn bottom_up(&mut self, b: usize, floor: f64) -> Result<Option<bool>, GraspError> {
        if self.cut_above(b) {
            self.bb[b].feasible = Some(false);
            return Ok(Some(false));
        }
        self.test_joint_ahead(b, floor);
        // the BBNodes of unknown feasibility from the leaf up, below the
        // nearest ancestor known feasible (`top`)
        let mut chain = Vec::new();
        let mut top = None;
        let mut at = Some(b);
        while let Some(c) = at {
            if self.bb[c].feasible == Some(true) {
                top = Some(c);
                break;
            }
            if c == b || self.worth_refuting(c, floor) {
                chain.push(c);
            }
            at = self.bb[c].parent;
        }
        if chain.is_empty() {
            return Ok(Some(true));
        }
        let warm = top.and_then(|t| self.bb[t].answer.clone());
        let width = self.threads.max(1);
        let mut i = 0;
        while i < chain.len() {
            let batch = &chain[i..chain.len().min(i + width)];
            // the leaf's check may have run ahead already
            let known = if i == 0 {
                let own = self.tuple_of(b);
                let known = self.checked_ahead.remove(&own);
                self.leaves_checked.insert(own);
                known
            } else {
                None
            };
            let run: &[usize] = if known.is_some() { &batch[1..] } else { batch };
            let spare = if i == 0 { width - run.len() } else { 0 };
            let ahead = self.leaves_ahead(b, spare, floor);
            let jobs: Vec<Job> = run
                .iter()
                .map(|&c| Job::BbNode(c))
                .chain(ahead.iter().map(|t| Job::Leaf(t)))
                .collect();
            let this = &*self;
            let work = |job: &Job| match *job {
                Job::BbNode(c) => this.run_check(c, warm.as_ref()),
                Job::Leaf(tuple) => this.check_tuple(tuple),
            };
            let results: Vec<IkOutcome> = if jobs.len() <= 1 {
                jobs.iter().map(work).collect::<Result<_, _>>()?
            } else {
                jobs.par_iter().map(work).collect::<Result<_, _>>()?
            };
            for result in &results {
                self.tally(result);
            }
            let mut results = results.into_iter();
            let mut outcomes: Vec<IkOutcome> = known.into_iter().collect();
            outcomes.extend(results.by_ref().take(run.len()));
            for (tuple, outcome) in ahead.into_iter().zip(results) {
                self.stats.checked_ahead += 1;
                self.checked_ahead.insert(tuple, outcome);
            }
            for (k, outcome) in outcomes.into_iter().enumerate() {
                let c = i + k;
                if c > 0 {
                    self.stats.refutations += 1;
                } else {
                    self.stats.leaf_checks += 1;
                    let solved = outcome.micp_solves > 0
                        || outcome.local_hit()
                        || outcome.unresolved().is_some();
                    self.stats.leaf_solves += u64::from(solved);
                }
                match Self::verdict(outcome) {
                    Checked::Feasible(a) => {
                        // Lemma 5.1: this BBNode and everything above it
                        for &d in &chain[c..] {
                            self.bb[d].feasible = Some(true);
                            self.bb[d].answer = Some(a.clone());
                        }
                        return Ok(self.bb[b].feasible);
                    }
                    Checked::NotRefuted => {
                        self.stats.unrefuted_at_limit += 1;
                        for &d in &chain[c..] {
                            self.bb[d].feasible = Some(true);
                        }
                        return Ok(self.bb[b].feasible);
                    }
                    Checked::Infeasible => {
                        if c > 0 {
                            self.stats.refuted_internal += 1;
                        }
                        self.bb[chain[c]].feasible = Some(false);
                        // an infeasible ancestor settles the leaf
                        self.bb[b].feasible = Some(false);
                    }
                    Checked::Unproven => {
                        self.stats.unresolved_checks += 1;
                        // passed over while the leaf has no proof: a BBNode
                        // further up may still prove it infeasible
                        if self.bb[b].feasible.is_some() {
                            return Ok(self.bb[b].feasible);
                        }
                    }
                }
            }
            i += batch.len();
            if self.deadline.is_some_and(|d| Instant::now() >= d) {
                break;
            }
        }
        Ok(self.bb[b].feasible)
    }
}

/// The share of internal BBNode checks that proved their BBNode
/// infeasible, `refuted` of `tried`, as the rule of succession estimates
/// it: `(refuted + 1) / (tried + 2)`, one half before any. It counts only
/// checks the walk applied, so it is the same for every number of threads.
fn refutation_share(refuted: u64, tried: u64) -> f64 {
    (refuted as f64 + 1.0) / (tried as f64 + 2.0)
}

/// The share of leaf checks that cost a solve, `solved` of `checked`, the
/// others settled by the reach tests in milliseconds: `(solved + 1) /
/// (checked + 1)`, so one (every leaf costs a solve, as a refutation does)
/// until a leaf is settled without one. Like [`refutation_share`] it counts
/// only applied checks.
fn leaf_solve_share(solved: u64, checked: u64) -> f64 {
    (solved as f64 + 1.0) / (checked as f64 + 1.0)
}

/// One check of a batch: a BBNode of the chain, or a leaf ahead by its tuple.
enum Job<'t> {
    BbNode(usize),
    Leaf(&'t [usize]),
}

/// Listed sets after a leaf's that [`Search::leaves_ahead`] looks at.
const LOOK_AHEAD: usize = 64;

#[cfg(test)]
mod tests {
    use super::*;

    /// While every leaf costs a solve the refutation rule is the one of
    /// the refutation share alone (the 3-finger gripper, with no reach
    /// table, always); leaves the reach tests settle make refutations rarer.
    #[test]
    fn leaves_settled_without_a_solve_make_refutations_rarer() {
        for n in [0, 1, 10, 1000] {
            assert_eq!(leaf_solve_share(n, n), 1.0);
        }
        assert!(leaf_solve_share(1, 100) < leaf_solve_share(10, 100));
        assert!(leaf_solve_share(10, 1000) < 0.02);
        assert_eq!(refutation_share(0, 0), 0.5);
        assert!(refutation_share(1, 50) < refutation_share(10, 50));
    }
}
