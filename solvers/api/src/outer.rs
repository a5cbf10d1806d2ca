//! Polyhedral outer approximations of a conic relaxation, for LP-based
//! branch-and-bound (single-tree outer approximation: Quesada and
//! Grossmann 1992; Bonmin's B-Hyb).
//!
//! An [`OuterRelaxation`] turns a conic form (its integrality dropped) into
//! an [`OuterSession`]: a linear program over the form's rows and tangent
//! cuts of its cones, solved again and again under changing column bounds,
//! learning cuts as it goes. Every answer of the session relaxes the conic
//! relaxation over the same box, so its optimal value is a valid bound; a
//! point that also lies in the cones is the conic relaxation's optimum.
//!
//! The linear programs themselves come from a backend's [`RowSession`]
//! ([`Backend::row_session`](crate::Backend::row_session)): one instance
//! whose bounds change and whose rows grow, each solve a warm dual simplex.

use crate::{BackendError, BoundSession, Solution, SolveOptions, StandardForm};

/// A sparse linear row `lower <= terms . x <= upper`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearRow {
    /// `(column, coefficient)` pairs.
    pub terms: Vec<(usize, f64)>,
    /// The row's lower bound (may be `-inf`).
    pub lower: f64,
    /// The row's upper bound (may be `+inf`).
    pub upper: f64,
}

/// A [`BoundSession`] on a linear program that also takes new rows between
/// solves, keeping its basis (the new rows enter with basic slacks).
pub trait RowSession: BoundSession {
    /// Appends `rows` to the session's program. Their columns must be
    /// columns of the form the session was made for.
    fn add_rows(&mut self, rows: &[LinearRow]) -> Result<(), BackendError>;

    /// The rows the session's program has now.
    fn num_rows(&self) -> usize;
}

/// One solve of an [`OuterSession`].
#[derive(Clone, Debug)]
pub struct OuterSolution {
    /// The linear program's answer; its point, when there is one, has one
    /// value per column of the session's form. Its optimal value bounds the
    /// conic relaxation over the box.
    pub solution: Solution,
    /// Whether the point lies in the form's cones (within the session's
    /// tolerance), which makes it the conic relaxation's optimum there.
    pub in_cones: bool,
}

/// A polyhedral outer approximation of one conic form, solved under
/// changing column bounds.
pub trait OuterSession {
    /// Solves the linear program under the column box `[lower, upper]`,
    /// separating the cones its points violate and solving again, for a
    /// few rounds (more at the root of a search, `at_root`). Between rounds
    /// it asks `options.pace`, if any, with the work of its solves so far
    /// ([`Solution::work`](crate::Solution::work)) and stops separating
    /// when told: a bound of fewer rounds is still a bound.
    fn solve_within(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        at_root: bool,
        options: &SolveOptions,
    ) -> Result<OuterSolution, BackendError>;

    /// Adds the tangent cuts of every cone at `point` (one value per
    /// column; a point of the cones, such as a conic subproblem's optimum).
    fn cut_at(&mut self, point: &[f64]) -> Result<(), BackendError>;

    /// Adds linear rows that hold on every point of the form's cones
    /// (such as [`BoundSession::certificate_cuts`]); their columns are the
    /// form's.
    fn add_cuts(&mut self, rows: &[LinearRow]) -> Result<(), BackendError>;

    /// The cuts learnt so far.
    fn cuts(&self) -> usize;
}

/// A way to approximate a conic form by linear programs.
pub trait OuterRelaxation {
    /// A short name.
    fn name(&self) -> &str;

    /// A session on `form`, whose integrality and special ordered sets are
    /// ignored (the caller branches on them).
    fn outer_session<'a>(
        &'a self,
        form: &StandardForm,
    ) -> Result<Box<dyn OuterSession + 'a>, BackendError>;
}
