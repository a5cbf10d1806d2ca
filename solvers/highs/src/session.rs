//! A bound session on an LP: one HiGHS instance whose column bounds change
//! between solves, so that each solve is a dual simplex from the last
//! basis instead of a cold start (the node relaxations of branch-and-bound
//! over HiGHS differ from their parent's by a few bounds).

use std::os::raw::c_int;
use std::time::Instant;

use mixcone_api::{
    empty_box, BackendError, BoundSession, Solution, SolveOptions, StandardForm, Status,
};

use crate::HighsBackend;

pub(crate) struct LpSession<'a> {
    backend: &'a HighsBackend,
    form: StandardForm,
    /// The instance, built at the first solve, with the bounds of `form`'s columns.
    model: Option<highs::Model>,
}

impl<'a> LpSession<'a> {
    pub(crate) fn new(backend: &'a HighsBackend, form: &StandardForm) -> Self {
        LpSession {
            backend,
            form: form.clone(),
            model: None,
        }
    }

    /// Moves the instance's column bounds to `[lower, upper]`, changing only
    /// the columns that differ.
    fn set_bounds(
        &mut self,
        model: &mut highs::Model,
        lower: &[f64],
        upper: &[f64],
    ) -> Result<(), BackendError> {
        for j in 0..self.form.num_cols() {
            if lower[j] == self.form.col_lower[j] && upper[j] == self.form.col_upper[j] {
                continue;
            }
            let col = c_int::try_from(j)
                .map_err(|_| self.backend.error("column index beyond HiGHS's".into()))?;
            // SAFETY: `model` owns a live HiGHS instance with `num_cols` columns.
            let status = unsafe {
                highs_sys::Highs_changeColBounds(model.as_mut_ptr(), col, lower[j], upper[j])
            };
            if status == highs_sys::STATUS_ERROR {
                return Err(self
                    .backend
                    .error("HiGHS refused a column bound change".into()));
            }
            self.form.col_lower[j] = lower[j];
            self.form.col_upper[j] = upper[j];
        }
        Ok(())
    }
}

impl LpSession<'_> {
    /// Solves `model` (at the session's bounds) and keeps it for the next
    /// solve.
    fn solve_instance(
        &mut self,
        mut model: highs::Model,
        options: &SolveOptions,
    ) -> Result<Solution, BackendError> {
        self.backend
            .configure(&mut model, &self.form, false, options)?;
        let (run, model) = self.backend.solve_model(model, &self.form, options)?;
        self.model = Some(model);
        self.backend.answer(&self.form, run, options)
    }
}

impl BoundSession for LpSession<'_> {
    fn solve_within(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        options: &SolveOptions,
    ) -> Result<Solution, BackendError> {
        let start = Instant::now();
        if let Some(empty) = empty_box(self.form.num_cols(), lower, upper)? {
            return Ok(empty);
        }
        let mut model = match self.model.take() {
            Some(m) => m,
            None => {
                self.form.col_lower.copy_from_slice(lower);
                self.form.col_upper.copy_from_slice(upper);
                self.backend.build(&self.form, false)?
            }
        };
        self.set_bounds(&mut model, lower, upper)?;
        let mut solution = self.solve_instance(model, options)?;
        let left = options
            .time_limit
            .map(|t| t - start.elapsed().as_secs_f64());
        if solution.status == Status::NumericalError && left.is_none_or(|t| t > 0.0) {
            // the dual simplex from the last basis can end without a
            // verdict where a cold start decides (an unbounded box after a
            // bounded one): solve once more from a new instance, within
            // what is left of the time limit
            let cold = self.backend.build(&self.form, false)?;
            let rest = SolveOptions {
                time_limit: left,
                ..options.clone()
            };
            solution = self.solve_instance(cold, &rest)?;
        }
        solution.seconds = start.elapsed().as_secs_f64();
        Ok(solution)
    }
}
