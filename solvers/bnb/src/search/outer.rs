//! The parts of the search that single-tree outer approximation adds: node
//! relaxations from the outer session, and the conic subproblem at an
//! integral point outside the cones.

use std::sync::Arc;

use mixcone_api::{BackendError, Pace, Solution, Status};

use super::{Node, Open, Search};

/// How often a node's linear program is solved again, over the cuts of its
/// conic subproblem, before the node is split instead.
const RETRIES: u8 = 3;

impl Search<'_> {
    /// The relaxation of the node box `[lower, upper]`, and whether its
    /// point lies in the cones: the conic relaxation's answer (always), or
    /// the outer approximation's after its separation rounds (the conic
    /// relaxation's where the linear program is unbounded).
    pub(super) fn node_relaxation(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        at_root: bool,
    ) -> Result<(Solution, bool), BackendError> {
        let Some(outer) = self.outer.as_mut() else {
            return Ok((self.relaxation_solve(lower, upper)?, true));
        };
        // (fields, not `self.elapsed()`: `outer` holds `self.outer`)
        let mut options = self
            .options
            .for_inner_solve(self.start.elapsed().as_secs_f64());
        if let Some(pace) = options.pace.take() {
            // asked between separation rounds with the rounds' own work,
            // after the search's so far
            let before = self.work;
            options.pace = Some(Pace(Arc::new(move |work: u64| {
                pace.go_on(before.saturating_add(work))
            })));
        }
        let s = outer.solve_within(lower, upper, at_root, &options)?;
        self.iterations += s.solution.iterations;
        self.work = self.work.saturating_add(s.solution.work);
        if s.solution.status == Status::Unbounded {
            // the cuts do not bound the linear program yet, which proves
            // nothing of the cones: the node's conic relaxation answers
            return Ok((self.relaxation_solve(lower, upper)?, true));
        }
        Ok((s.solution, s.in_cones))
    }

    /// An integral point of the outer approximation that violates the
    /// cones. Its conic subproblem (the node's box with the point's
    /// integers fixed) gives an incumbent and tangent cuts at its optimum,
    /// or conic-certificate cuts that refute those integers.
    /// When the node's integers were all fixed already, that decides the
    /// node; otherwise the node is solved again over the new cuts, or after
    /// [`RETRIES`] such rounds split on an integer.
    pub(super) fn outside_the_cones(
        &mut self,
        node: &Node,
        bound: f64,
        x: &[f64],
        lower: &[f64],
        upper: &[f64],
        open: &mut Open,
    ) -> Result<(), BackendError> {
        let every_integer_fixed = self.form.sos.is_empty()
            && (0..lower.len()).all(|j| !self.form.integer[j] || lower[j] == upper[j]);
        self.subproblems += 1;
        let decided = match self.polish_within(x, lower, upper, true)? {
            (Status::Optimal, Some(y)) => self.accept(y) && every_integer_fixed,
            (Status::Infeasible, _) => every_integer_fixed,
            _ => false,
        };
        if decided {
            return Ok(());
        }
        if node.retries < RETRIES {
            open.dive = Some(Node {
                bound,
                depth: node.depth,
                changes: node.changes.clone(),
                origin: None,
                retries: node.retries + 1,
            });
        } else {
            self.split_widest(node, bound, lower, upper, &mut open.heap);
        }
        Ok(())
    }
}
