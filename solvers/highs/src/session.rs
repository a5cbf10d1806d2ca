//! A bound session on an LP: one HiGHS instance whose column bounds change
//! and whose rows grow between solves, so that each solve is a dual simplex
//! from the last basis instead of a cold start (the node relaxations of
//! branch-and-bound over HiGHS differ from their parent's by a few bounds;
//! an outer approximation adds its cuts as rows).

use std::os::raw::c_int;
use std::time::Instant;

use mixcone_api::{
    empty_box, BackendError, BoundSession, LinearRow, RowSession, Solution, SolveOptions,
    StandardForm, Status,
};

use crate::HighsBackend;

pub(crate) struct LpSession<'a> {
    backend: &'a HighsBackend,
    form: StandardForm,
    /// The instance, built at the first solve, with the bounds of `form`'s
    /// columns and the rows of `form` and `added`.
    model: Option<highs::Model>,
    /// The rows added after `form`'s, in order.
    added: Vec<LinearRow>,
}

impl<'a> LpSession<'a> {
    pub(crate) fn new(backend: &'a HighsBackend, form: &StandardForm) -> Self {
        LpSession {
            backend,
            form: form.clone(),
            model: None,
            added: Vec::new(),
        }
    }

    /// A new instance of the session's program: `form`'s rows, the added
    /// rows, and the current column bounds.
    fn build(&self) -> Result<highs::Model, BackendError> {
        if self.added.is_empty() {
            return self.backend.build(&self.form, false);
        }
        let full = self.form.with_rows(&self.added).map_err(|e| {
            self.backend
                .error(format!("an added row is malformed: {e}"))
        })?;
        self.backend.build(&full, false)
    }

    /// Appends `rows` to the live instance.
    fn add_to_instance(
        &self,
        model: &mut highs::Model,
        rows: &[LinearRow],
    ) -> Result<(), BackendError> {
        let index = |v: usize| {
            c_int::try_from(v).map_err(|_| self.backend.error("a row beyond HiGHS's size".into()))
        };
        let (mut starts, mut columns, mut values) = (Vec::new(), Vec::new(), Vec::new());
        let (mut lower, mut upper) = (Vec::new(), Vec::new());
        for row in rows {
            starts.push(index(columns.len())?);
            for &(j, a) in &row.terms {
                columns.push(index(j)?);
                values.push(a);
            }
            lower.push(row.lower);
            upper.push(row.upper);
        }
        // SAFETY: `model` owns a live HiGHS instance; every array outlives
        // the call and has the length HiGHS reads (`rows.len()` bounds and
        // starts, `columns.len()` entries).
        let status = unsafe {
            highs_sys::Highs_addRows(
                model.as_mut_ptr(),
                index(rows.len())?,
                lower.as_ptr(),
                upper.as_ptr(),
                index(columns.len())?,
                starts.as_ptr(),
                columns.as_ptr(),
                values.as_ptr(),
            )
        };
        if status == highs_sys::STATUS_ERROR {
            return Err(self.backend.error("HiGHS refused the added rows".into()));
        }
        Ok(())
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
                self.build()?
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
            let cold = self.build()?;
            let rest = SolveOptions {
                time_limit: left,
                ..options.clone()
            };
            let first = solution;
            solution = self.solve_instance(cold, &rest)?;
            // both runs' effort
            solution.iterations += first.iterations;
            solution.work = solution.work.saturating_add(first.work);
        }
        solution.seconds = start.elapsed().as_secs_f64();
        Ok(solution)
    }
}

impl RowSession for LpSession<'_> {
    fn add_rows(&mut self, rows: &[LinearRow]) -> Result<(), BackendError> {
        let n = self.form.num_cols();
        for (k, row) in rows.iter().enumerate() {
            if let Some(&(j, _)) = row.terms.iter().find(|&&(j, _)| j >= n) {
                return Err(self.backend.error(format!(
                    "added row {k} names column {j} of a program with {n} columns"
                )));
            }
            let finite = row.terms.iter().all(|t| t.1.is_finite());
            if !finite || row.lower.is_nan() || row.upper.is_nan() {
                return Err(self
                    .backend
                    .error(format!("added row {k} has a NaN or infinite coefficient")));
            }
        }
        if let Some(mut model) = self.model.take() {
            let added = self.add_to_instance(&mut model, rows);
            self.model = Some(model);
            added?;
        }
        self.added.extend_from_slice(rows);
        Ok(())
    }

    fn num_rows(&self) -> usize {
        self.form.num_rows() + self.added.len()
    }
}
