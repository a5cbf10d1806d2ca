//! Repeated solves of one form under changing column bounds.

use crate::{
    Backend, BackendError, FormError, LinearRow, Solution, SolveOptions, StandardForm, Status,
};

/// One standard form solved again and again with different column bounds:
/// the node relaxations of a branch-and-bound, or the subproblems of outer
/// approximation with the integers fixed. A backend that can keep its set-up
/// between such solves (Clarabel keeps its scaling, the sparsity pattern of
/// its KKT system and the symbolic factorisation) returns its own session
/// from [`Backend::session`]; the others get [`FreshSolves`].
///
/// ```
/// use mixcone_api::{Backend, BoundSession, Capabilities, Sense, Solution, SolveOptions,
///     StandardForm, Status, BackendError};
///
/// /// Minimises over the column box only (a toy backend for forms without rows).
/// struct BoxOnly;
/// impl Backend for BoxOnly {
///     fn name(&self) -> &str { "box-only" }
///     fn capabilities(&self) -> Capabilities { Capabilities::default() }
///     fn solve(&self, f: &StandardForm, _: &SolveOptions) -> Result<Solution, BackendError> {
///         let x: Vec<f64> = f.objective.iter().zip(f.col_lower.iter().zip(&f.col_upper))
///             .map(|(c, (l, u))| if *c >= 0.0 { *l } else { *u }).collect();
///         let mut s = Solution::with_status(Status::Optimal);
///         s.objective = Some(f.objective_value(&x));
///         s.x = Some(x);
///         Ok(s)
///     }
/// }
///
/// let form = StandardForm {
///     sense: Sense::Minimize,
///     objective: vec![1.0],
///     col_lower: vec![0.0],
///     col_upper: vec![4.0],
///     integer: vec![false],
///     ..Default::default()
/// };
/// let backend = BoxOnly;
/// let mut session = backend.session(&form)?;
/// let s = session.solve_within(&[2.0], &[3.0], &SolveOptions::default())?;
/// assert_eq!(s.objective, Some(2.0));
/// let empty = session.solve_within(&[3.0], &[2.0], &SolveOptions::default())?;
/// assert_eq!(empty.status, Status::Infeasible); // an empty box is a proof
/// # Ok::<(), BackendError>(())
/// ```
pub trait BoundSession {
    /// Solves the session's form with its column bounds replaced by `lower`
    /// and `upper` (one entry per column). A box with a lower bound above
    /// its upper bound is reported [`Status::Infeasible`] without a solve.
    fn solve_within(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        options: &SolveOptions,
    ) -> Result<Solution, BackendError>;

    /// Linear rows that every point of the form's rows and cones satisfies,
    /// read from the dual evidence of the last solve: conic-certificate
    /// cuts (Coey, Lubin and Vielma 2020), which a linear outer
    /// approximation of the form can take as they are. A dual optimum gives
    /// rows that, with the form's linear rows, bound the linear program by
    /// the solve's value under the same box; an infeasibility certificate
    /// gives rows that refute that box. Columns are the form's. The default
    /// has none.
    fn certificate_cuts(&self) -> Vec<LinearRow> {
        Vec::new()
    }
}

/// The session of a backend that keeps nothing between solves: each solve
/// is [`Backend::solve`] on a copy of the form with the new bounds.
pub struct FreshSolves<'a, B: Backend + ?Sized> {
    backend: &'a B,
    form: StandardForm,
}

impl<'a, B: Backend + ?Sized> FreshSolves<'a, B> {
    /// A session that solves `form` with `backend` afresh each time.
    pub fn new(backend: &'a B, form: &StandardForm) -> Self {
        FreshSolves {
            backend,
            form: form.clone(),
        }
    }
}

impl<B: Backend + ?Sized> BoundSession for FreshSolves<'_, B> {
    fn solve_within(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        options: &SolveOptions,
    ) -> Result<Solution, BackendError> {
        if let Some(empty) = empty_box(self.form.num_cols(), lower, upper)? {
            return Ok(empty);
        }
        self.form.col_lower.copy_from_slice(lower);
        self.form.col_upper.copy_from_slice(upper);
        self.backend.solve(&self.form, options)
    }
}

/// Checks a session's bounds: one per column and never NaN. Returns the
/// infeasible solution of an empty box, `None` when the box is not empty.
pub fn empty_box(
    columns: usize,
    lower: &[f64],
    upper: &[f64],
) -> Result<Option<Solution>, BackendError> {
    for (what, bounds) in [
        ("column lower bounds", lower),
        ("column upper bounds", upper),
    ] {
        if bounds.len() != columns {
            return Err(FormError::Dimension {
                what,
                found: bounds.len(),
                expected: columns,
            }
            .into());
        }
        if let Some(index) = bounds.iter().position(|v| v.is_nan()) {
            return Err(FormError::NonFinite { what, index }.into());
        }
    }
    Ok(lower
        .iter()
        .zip(upper)
        .any(|(l, u)| l > u)
        .then(|| Solution::with_status(Status::Infeasible)))
}
