//! An incumbent before the search: the local exact solve on the best leaf
//! tuples, in the order of the tuple list.
//!
//! A leaf's kinematics check starts with this same local solve and accepts
//! the leaf when it succeeds (`check.rs`), so a tuple it accepts here is a
//! grasp of the restricted space, and the first one found is the best such
//! grasp among the tuples tried. The search is best-first on exact bounds
//! (`tuples.rs`), so it would run the same local solves on these leaves
//! before reaching any lower one; doing them first only brings the
//! incumbent forward, which bounds the search from its start and gives a
//! stopped plan its grasp. A tuple whose local solve failed here goes
//! straight to the MICP when the search reaches it.
//!
//! When the whole budget passes without a hit, the leaves' checks skip the
//! local solve too: on such an object it would fail as often, and without
//! it a leaf's check no longer depends on a warm start, so spare threads
//! check leaves ahead (`check.rs`).
//!
//! Tuples are tried `threads` at a time; results are read in list order
//! and stop at the `best`-th grasp, the rest of the batch unread, so the
//! outcome is the same for every number of threads.
//!
//! Under a time limit the seed takes at most [`SEED_TIME_SHARE`] of the
//! time left: on an object where the local solves fail, a thousand of them
//! with the 3-finger gripper's fifteen dofs would take the whole limit
//! before the first BBNode (the torus at 300 s).

use std::time::Instant;

use rayon::prelude::*;

use crate::error::GraspError;
use crate::ik::local::solve_local;
use crate::ik::model::IkAnswer;

use super::result::Grasp;
use super::search::Search;
use super::tuples::TupleList;

/// The share of the plan's time left that the seed may take.
const SEED_TIME_SHARE: f64 = 0.25;

impl Search<'_> {
    /// The seed's grasps, best first, with `budget` tuples at most (none
    /// without the tuple list).
    pub(super) fn seed_incumbent(
        &mut self,
        budget: usize,
        best: usize,
    ) -> Result<Vec<Grasp>, GraspError> {
        match self.tuples.take() {
            Some(list) if budget > 0 => {
                let seeded = self.seed(&list, budget, best);
                self.tuples = Some(list);
                seeded
            }
            list => {
                self.tuples = list;
                Ok(Vec::new())
            }
        }
    }

    /// Tries the local solve on up to `budget` leaf tuples, best first,
    /// until `best` of them pass; returns the grasps found, best first.
    pub(super) fn seed(
        &mut self,
        list: &TupleList,
        budget: usize,
        best: usize,
    ) -> Result<Vec<Grasp>, GraspError> {
        let Some(local) = self.request.local.clone() else {
            return Ok(Vec::new());
        };
        let local = crate::ik::local::LocalOptions {
            eps: self.request.ik.eps,
            ..local
        };
        let clock = Instant::now();
        let certify_before = self.seconds.certify;
        let k = self.gripper.fingertips.len();
        let root = vec![0; k];
        let mut tuples: Vec<(f64, Vec<usize>)> = Vec::new();
        for position in 0..list.len() {
            // a set of Q1 0 is in no force closure: no grasp (mod.rs)
            if tuples.len() >= budget || list.q1_at(position) <= 0.0 {
                break;
            }
            let members = list.assignments(position, &root, self.cyclic);
            // a set not certified in force closure is no grasp (mod.rs)
            if members
                .first()
                .is_some_and(|t| !self.certify(t).in_force_closure())
            {
                continue;
            }
            for tuple in members {
                if self.tuple_in_reach(&tuple) {
                    tuples.push((list.q1_at(position), tuple));
                }
            }
        }
        tuples.truncate(budget);
        // best certified Q1 first, so that the first hit is the best seed
        // (the listed order is the monotone bound's)
        let mut certified: Vec<(f64, f64, Vec<usize>)> = tuples
            .into_iter()
            .map(|(q1, t)| (self.certify(&t).lower, q1, t))
            .collect();
        certified.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.2.cmp(&b.2)));
        let mut tuples: Vec<(f64, Vec<usize>)> =
            certified.into_iter().map(|(_, q1, t)| (q1, t)).collect();
        let considered = tuples.len();
        // the joint reach first: a tuple it refuses needs no local solve,
        // and its verdict is kept for the search (joint.rs)
        self.test_joint(tuples.iter().map(|(_, t)| t.clone()).collect());
        tuples.retain(|(_, t)| !self.joint_refused(t));
        let width = self.threads.max(1);
        let mut grasps = Vec::new();
        let stop = self.deadline.map(|d| {
            let now = Instant::now();
            now + d.saturating_duration_since(now).mul_f64(SEED_TIME_SHARE)
        });
        'batches: for batch in tuples.chunks(width) {
            if stop.is_some_and(|d| Instant::now() >= d) {
                break;
            }
            let this = &*self;
            let answers: Vec<Result<Option<IkAnswer>, GraspError>> = batch
                .par_iter()
                .map(|(_, tuple)| {
                    let targets = this.point_targets(tuple);
                    solve_local(this.gripper, &targets, Some(this.object), None, &local)
                })
                .collect();
            for ((_, tuple), answer) in batch.iter().zip(answers) {
                self.stats.seed_local_solves += 1;
                match answer? {
                    None => {
                        self.local_failed.insert(tuple.clone());
                    }
                    Some(ik) => {
                        self.stats.local_hits += 1;
                        // the grasp's search value is the fixed-direction Q1 (the
                        // list's value may be tightened below it)
                        let mut distinct = tuple.clone();
                        distinct.sort_unstable();
                        let q1_search = self.table.q1(&distinct);
                        match self.grasp_at(tuple, q1_search, ik)? {
                            Some(g) => grasps.push(g),
                            // not an exact grasp after all: the search checks it again
                            None => {
                                self.local_failed.insert(tuple.clone());
                            }
                        }
                        if grasps.len() >= best {
                            break 'batches;
                        }
                    }
                }
            }
        }
        super::walk::rank(&mut grasps);
        let certifying = self.seconds.certify - certify_before;
        self.seconds.local += (clock.elapsed().as_secs_f64() - certifying).max(0.0);
        if grasps.is_empty() && considered >= budget {
            // not one hit in the whole budget: the leaves' local solves
            // would fail as these did (PlanOptions::seed_tuples)
            self.leaf_local = false;
        }
        Ok(grasps)
    }
}
