//! The joint reach of all fingertips in the search ([`crate::reach::joint`]):
//! a verdict per leaf tuple, memoised, computed ahead in parallel batches
//! for the leaves the best-first search reaches next.
//!
//! The test is a pure function of the tuple, so running it ahead or in any
//! order changes nothing but the time: the plan is the same for every
//! number of threads.

use rayon::prelude::*;

use crate::ik::outcome::Refutation;
use crate::ik::target::FingerTarget;
use crate::reach::joint::ContactRegion;
use crate::reach::pose::PoseVerdict;
use crate::reach::tips::TipReach;

use super::Search;

/// Leaf tuples tested at once per thread when the search reaches one not
/// yet tested.
const BATCH_PER_THREAD: usize = 8;

/// Most boxes of an internal BBNode's test: its regions are balls and
/// cones, which refute less often than points, so it gets a sixteenth of a
/// leaf's budget.
const INTERNAL_BOX_SHARE: usize = 16;

/// Most boxes of the reach at the acceptance's tolerance on a leaf before
/// its MICP. On the cylinder with the 3-finger gripper (P = 100, N = 8) the
/// pose reach refuted 82 of 89 leaves that went to the MICP within 2^17
/// boxes, in 0.1 to 1 s each, where their MICP solves took 0.6 to 6 s
/// (within 2^14 boxes it refuted none).
const LEAF_REACH_BOXES: usize = 1 << 17;

impl Search<'_> {
    /// The regions of point contacts `tuple` (finger order).
    fn point_regions(&self, tuple: &[usize]) -> Vec<ContactRegion> {
        let eps = self.request.ik.eps;
        tuple
            .iter()
            .map(|&i| ContactRegion::point(&self.contact(i), eps))
            .collect()
    }

    /// Whether the joint reach admits the targets of a check: a leaf's
    /// `tuple` (memoised) or an internal BBNode's regions.
    pub(super) fn joint_admits(&self, targets: &[FingerTarget], tuple: Option<&[usize]>) -> bool {
        let Some(reach) = &self.joint_reach else {
            return true;
        };
        match tuple {
            Some(t) => match self.joint_memo.get(t) {
                Some(&verdict) => verdict,
                None => reach.admits(&self.point_regions(t)),
            },
            None => {
                let eps = self.request.ik.eps;
                let regions: Vec<ContactRegion> =
                    targets.iter().map(|t| region_of(t, eps)).collect();
                reach.admits_within(&regions, reach.max_boxes() / INTERNAL_BOX_SHARE)
            }
        }
    }

    /// Tests `tuples` not tested yet, in parallel, and memoises the verdicts.
    pub(super) fn test_joint(&mut self, tuples: Vec<Vec<usize>>) {
        let Some(reach) = &self.joint_reach else {
            return;
        };
        let mut todo = tuples;
        todo.retain(|t| !self.joint_memo.contains_key(t));
        todo.sort_unstable();
        todo.dedup();
        let this = &*self;
        let verdicts: Vec<bool> = todo
            .par_iter()
            .map(|t| this.timed_reach(|| reach.admits(&this.point_regions(t))).0)
            .collect();
        self.joint_memo.extend(todo.into_iter().zip(verdicts));
    }

    /// Before leaf `b`'s check: when its tuple has no verdict yet, tests it
    /// with the next listed tuples above `floor` (the ones the search
    /// reaches next), `BATCH_PER_THREAD` per thread.
    pub(super) fn test_joint_ahead(&mut self, b: usize, floor: f64) {
        if self.joint_reach.is_none() {
            return;
        }
        let own = self.tuple_of(b);
        // a tuple checked ahead has its verdict in its outcome (check.rs)
        let known = |s: &Self, t: &Vec<usize>| {
            s.joint_memo.contains_key(t) || s.checked_ahead.contains_key(t)
        };
        let pair_refused = self.pair_reach.as_ref().is_some_and(|r| !r.admits(&own));
        if pair_refused || known(self, &own) {
            // the pairwise reach settles this leaf first (check.rs)
            return;
        }
        let mut batch = vec![own.clone()];
        if let Some(list) = &self.tuples {
            let want = BATCH_PER_THREAD * self.threads.max(1);
            let root = vec![0; own.len()];
            let from = self.bb[b].scan;
            'positions: for position in from..list.len() {
                if list.q1_at(position) <= floor {
                    break;
                }
                for tuple in list.assignments(position, &root, self.cyclic) {
                    if !known(self, &tuple) && self.tuple_in_reach(&tuple) {
                        batch.push(tuple);
                        if batch.len() >= want {
                            break 'positions;
                        }
                    }
                }
            }
        }
        self.test_joint(batch);
    }

    /// The joint or pose reach at the acceptance's tolerance on leaf
    /// `tuple`: the last word on a leaf whose check's answer does not
    /// polish. A refusal proves that no configuration passes the exact
    /// acceptance there; the pose reach's pass comes with a configuration
    /// near one that reaches the contacts, a start for the local solve.
    pub(super) fn reach_at_acceptance(&self, tuple: &[usize]) -> PoseVerdict {
        self.exact_reach
            .as_ref()
            .map_or(PoseVerdict::Unsettled, |reach| {
                reach.search(&self.point_regions(tuple), reach.max_boxes(), self.deadline)
            })
    }

    /// The reach at the acceptance's tolerance on leaf `tuple` before its
    /// MICP, within [`LEAF_REACH_BOXES`]: the refutation when it refuses.
    pub(super) fn refuted_before_micp(&self, tuple: &[usize]) -> Option<Refutation> {
        let reach = self.exact_reach.as_ref()?;
        let boxes = LEAF_REACH_BOXES.min(reach.max_boxes());
        match reach.search(&self.point_regions(tuple), boxes, self.deadline) {
            PoseVerdict::Refused => Some(match reach {
                TipReach::Joint(_) => Refutation::JointReach,
                TipReach::Pose(_) => Refutation::PoseReach,
            }),
            PoseVerdict::Passed(_) | PoseVerdict::Unsettled => None,
        }
    }

    /// Whether the joint reach has refused leaf `tuple` already.
    pub(super) fn joint_refused(&self, tuple: &[usize]) -> bool {
        self.joint_memo.get(tuple) == Some(&false)
    }
}

/// Where a target lets its finger's contact be, for the joint reach: the
/// point, or the smallest of a region's spheres with its narrowest cone.
fn region_of(target: &FingerTarget, eps: f64) -> ContactRegion {
    match target {
        FingerTarget::Point(c) => ContactRegion::point(c, eps),
        FingerTarget::Region { spheres, cones } => {
            let (centre, radius2) = spheres
                .iter()
                .map(|s| (s.center, s.radius2))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((nalgebra::Point3::origin(), f64::INFINITY));
            let (axis, eps_prime) = cones
                .iter()
                .map(|c| (c.axis, c.eps))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((nalgebra::Vector3::z(), 4.0));
            ContactRegion::ball(centre, radius2, axis, eps_prime)
        }
    }
}
