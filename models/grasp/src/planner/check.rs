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
//! A leaf gets the whole check (local solve, MICP, collision loop). An
//! internal BBNode only serves to cut, so unless
//! `PlanOptions::internal_collisions` it gets a refutation: the MICP without
//! collision rows (a relaxation), by branch-and-bound within
//! `PlanOptions::refute_node_limit` nodes. "Feasible" at an internal BBNode
//! therefore means "not refuted": it stops walks and is not checked again.
//!
//! A check that proves nothing ends the walk, except while the leaf itself
//! is unproven: then an infeasible BBNode further up can still prove it
//! infeasible, so the walk goes on.
//!
//! With `threads` workers, the next `threads` BBNodes of the chain are
//! checked at once, speculatively. Their answers are applied in chain order
//! as the walk one at a time would have, and a check above the first
//! feasible one is dropped unread: the memo, and so the whole search, is the
//! same for every number of threads. Every check starts its local solve from
//! the answer of the nearest ancestor known feasible (the warm start of
//! Fig. 4d).

use std::time::Instant;

use rayon::prelude::*;

use crate::ik::{FingerTarget, AUTO_BNB_MAX_CELLS};
use crate::ik_solve::{solve_node_ik, IkOutcome};
use crate::{IkAnswer, MicpAlgorithm};

use super::Search;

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
    /// first); `Err` says why it proved nothing.
    fn run_check(&self, b: usize, warm: Option<&IkAnswer>) -> Result<IkOutcome, String> {
        let targets: Vec<FingerTarget> = self.bb[b]
            .nodes
            .iter()
            .map(|&n| FingerTarget::of_node(&self.tree, &self.bounds, &self.samples, n))
            .collect();
        let mut request = self.request.clone();
        let leaf = targets.iter().all(|t| matches!(t, FingerTarget::Point(_)));
        // an internal BBNode's check only has to refute
        // (PlanOptions::internal_collisions, refute_node_limit)
        request.refute_only = !leaf && !self.internal_collisions;
        let limited = request.refute_only && self.refute_node_limit.is_some();
        if request.ik.algorithm == MicpAlgorithm::Auto && (leaf || limited) {
            // point targets are mostly infeasible in a plan, and
            // branch-and-bound proves that faster; its node limit is
            // deterministic (see PlanOptions::algorithm)
            request.ik.algorithm = MicpAlgorithm::Bnb;
        }
        if request.refute_only {
            request.ik.node_limit = self.refute_node_limit;
            if request.ik.cells <= AUTO_BNB_MAX_CELLS {
                // on a small grid the MICP settles a refutation in
                // milliseconds, a twentieth of a local solve
                request.local = None;
            }
        }
        // the plan's time limit bounds every MICP solve too
        if let Some(deadline) = self.deadline {
            let left = deadline
                .saturating_duration_since(Instant::now())
                .as_secs_f64();
            if left <= 0.0 {
                return Err("the plan's time limit".into());
            }
            request.ik.time_limit = Some(request.ik.time_limit.map_or(left, |t| t.min(left)));
        }
        solve_node_ik(self.gripper, Some(self.object), &targets, &request, warm)
            .map_err(|e| e.to_string())
    }

    /// Counts what a check did and reads what it proved.
    fn record(&mut self, outcome: Result<IkOutcome, String>) -> Checked {
        self.result_counts.checks += 1;
        let outcome = match outcome {
            Ok(o) => o,
            Err(_) => return Checked::Unproven,
        };
        self.result_counts.micp_solves += outcome.micp_solves as u64;
        if outcome.local_hit {
            self.result_counts.local_hits += 1;
        }
        self.seconds.micp += outcome.micp_seconds;
        self.seconds.local += outcome.seconds - outcome.micp_seconds;
        // only refutations get a node limit
        if outcome.node_limited {
            return Checked::NotRefuted;
        }
        match (outcome.answer, outcome.unresolved) {
            (Some(a), _) => Checked::Feasible(a),
            (None, None) => Checked::Infeasible,
            (None, Some(_)) => Checked::Unproven,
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

    /// Algorithm 2 from leaf `b`: `Some(true)` feasible, `Some(false)`
    /// infeasible (the leaf or an ancestor), `None` unproven.
    pub(super) fn bottom_up(&mut self, b: usize) -> Option<bool> {
        if self.cut_above(b) {
            self.bb[b].feasible = Some(false);
            return Some(false);
        }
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
            chain.push(c);
            at = self.bb[c].parent;
        }
        if chain.is_empty() {
            return Some(true);
        }
        let warm = top.and_then(|t| self.bb[t].answer.clone());
        let width = self.threads.max(1);
        let mut i = 0;
        while i < chain.len() {
            let batch = &chain[i..chain.len().min(i + width)];
            let outcomes: Vec<Result<IkOutcome, String>> = if batch.len() == 1 {
                vec![self.run_check(batch[0], warm.as_ref())]
            } else {
                let this = &*self;
                batch
                    .par_iter()
                    .map(|&c| this.run_check(c, warm.as_ref()))
                    .collect()
            };
            let verdicts: Vec<Checked> = outcomes.into_iter().map(|o| self.record(o)).collect();
            for (k, verdict) in verdicts.into_iter().enumerate() {
                let c = i + k;
                match verdict {
                    Checked::Feasible(a) => {
                        // Lemma 5.1: this BBNode and everything above it
                        for &d in &chain[c..] {
                            self.bb[d].feasible = Some(true);
                            self.bb[d].answer = Some(a.clone());
                        }
                        return self.bb[b].feasible;
                    }
                    Checked::NotRefuted => {
                        self.result_counts.unrefuted_at_limit += 1;
                        for &d in &chain[c..] {
                            self.bb[d].feasible = Some(true);
                        }
                        return self.bb[b].feasible;
                    }
                    Checked::Infeasible => {
                        if c > 0 {
                            self.result_counts.refuted_internal += 1;
                        }
                        self.bb[chain[c]].feasible = Some(false);
                        // an infeasible ancestor settles the leaf
                        self.bb[b].feasible = Some(false);
                    }
                    Checked::Unproven => {
                        self.unresolved += 1;
                        // passed over while the leaf has no proof: a BBNode
                        // further up may still prove it infeasible
                        if self.bb[b].feasible.is_some() {
                            return self.bb[b].feasible;
                        }
                    }
                }
            }
            i += batch.len();
            if self.deadline.is_some_and(|d| Instant::now() >= d) {
                break;
            }
        }
        self.bb[b].feasible
    }
}
