//! A strong-branching start for the pseudo-costs (reliability branching:
//! Achterberg, Koch and Martin, "Branching rules revisited", Oper. Res.
//! Lett. 2005): while a fractional candidate's pseudo-costs rest on no
//! observation in some direction, both of its children are solved at the
//! node and their gains recorded, so that the first branchings already
//! choose by measured gains.

use mixcone_api::{BackendError, Solution, Status};

use super::Search;
use crate::branching::{DOWN, UP};

impl Search<'_> {
    /// Solves both children of up to [`crate::BranchAndBound::strong_branching`]
    /// unreliable candidates (most fractional first) in the node box
    /// `[lower, upper]` whose bound is `bound`, and records their gains or
    /// cutoffs. When both children of a candidate are proven infeasible or
    /// cut off, so is the node: the least of their bounds is returned.
    pub(super) fn strong_branching(
        &mut self,
        bound: f64,
        fractional: &[(usize, f64)],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<Option<f64>, BackendError> {
        let mut candidates: Vec<(usize, f64)> = fractional
            .iter()
            .copied()
            .filter(|&(col, _)| !self.pseudo.reliable(col))
            .collect();
        let distance_to_integer = |v: f64| (v - v.round()).abs();
        candidates.sort_by(|a, b| distance_to_integer(b.1).total_cmp(&distance_to_integer(a.1)));
        candidates.truncate(self.bnb.strong_branching);
        for (col, v) in candidates {
            let mut cut_off = f64::INFINITY;
            let mut both = true;
            for dir in [DOWN, UP] {
                let (mut lo, mut up) = (lower.to_vec(), upper.to_vec());
                let distance = if dir == DOWN {
                    up[col] = v.floor();
                    v - v.floor()
                } else {
                    lo[col] = v.ceil();
                    v.ceil() - v
                };
                let (s, _) = self.node_relaxation(&lo, &up, false)?;
                self.strong_solves += 1;
                match self.child_bound(&s) {
                    Some(b) if b >= self.cutoff() => {
                        self.pseudo.record_cutoff(col, dir);
                        cut_off = cut_off.min(b);
                    }
                    Some(b) => {
                        self.pseudo.record(col, dir, distance, b - bound);
                        both = false;
                    }
                    None => both = false,
                }
            }
            if both {
                return Ok(Some(cut_off));
            }
        }
        Ok(None)
    }

    /// The proven bound of a child's relaxation: infinite when it is
    /// infeasible, none without a proof.
    fn child_bound(&self, s: &Solution) -> Option<f64> {
        match s.status {
            Status::Infeasible => Some(f64::INFINITY),
            Status::Optimal if s.objective.is_some() => Some(self.proven_bound(s)),
            _ => None,
        }
    }
}
