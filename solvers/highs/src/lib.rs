//! HiGHS backend for mixcone: LP and MILP.
//!
//! A form with cone blocks is refused ([`BackendError::Unsupported`] naming
//! `soc` or `rsoc`). HiGHS's `UnboundedOrInfeasible` is resolved by a second
//! solve with a zero objective, so `Unbounded` and `Infeasible` are always proofs;
//! limits report the incumbent (when HiGHS has one) and the dual bound. A MILP
//! with [`SolveOptions::cutoff`] passes it as HiGHS's `objective_bound`, so an
//! infeasible answer there is [`Status::Cutoff`]; [`SolveOptions::solution_limit`]
//! is HiGHS's `mip_max_improving_sols`. A time limit is enforced twice: as
//! HiGHS's `time_limit` and by an interrupt callback at the deadline, since
//! HiGHS does not always stop a MIP at its own limit. A session on an LP
//! ([`Backend::session`]) keeps one HiGHS instance and changes only its
//! column bounds between solves, so each solve starts from the last basis;
//! a row session ([`Backend::row_session`]) also takes new rows between
//! solves (`Highs_addRows`, the basis kept), for outer approximations.
//!
//! ```
//! use mixcone_api::{Backend, CscMatrix, Sense, SolveOptions, StandardForm, Status};
//! use mixcone_highs::HighsBackend;
//!
//! // maximise x + y  subject to  2x + 2y <= 3, x, y binary  ->  1
//! let form = StandardForm {
//!     sense: Sense::Maximize,
//!     objective: vec![1.0, 1.0],
//!     col_lower: vec![0.0, 0.0],
//!     col_upper: vec![1.0, 1.0],
//!     integer: vec![true, true],
//!     rows: CscMatrix::from_triplets(1, 2, &[(0, 0, 2.0), (0, 1, 2.0)]).unwrap(),
//!     row_lower: vec![f64::NEG_INFINITY],
//!     row_upper: vec![3.0],
//!     ..Default::default()
//! };
//! let sol = HighsBackend::default().solve(&form, &SolveOptions::default()).unwrap();
//! assert_eq!(sol.status, Status::Optimal);
//! assert!((sol.objective.unwrap() - 1.0).abs() < 1e-9);
//! ```

#![warn(missing_docs)]

mod deadline;
mod session;

use std::time::Instant;

use deadline::Deadline;

use highs::{ColProblem, HighsModelStatus, HighsOptionValue, HighsSolutionStatus, Row};
use mixcone_api::work;
use mixcone_api::{
    Backend, BackendError, BoundSession, Capabilities, FreshSolves, RowSession, Sense, Solution,
    SolveOptions, StandardForm, Status,
};

/// The HiGHS solver as a mixcone backend.
#[derive(Clone, Debug, Default)]
pub struct HighsBackend {
    /// Threads HiGHS may use (default: its own choice).
    pub threads: Option<u32>,
}

/// What one HiGHS run ended with.
struct Run {
    status: HighsModelStatus,
    x: Option<Vec<f64>>,
    objective: f64,
    dual_bound: Option<f64>,
    nodes: u64,
    iterations: u64,
}

impl HighsBackend {
    fn run(
        &self,
        form: &StandardForm,
        zero_objective: bool,
        options: &SolveOptions,
    ) -> Result<Run, BackendError> {
        let mut model = self.build(form, zero_objective)?;
        self.configure(&mut model, form, zero_objective, options)?;
        let (run, _) = self.solve_model(model, form, options)?;
        Ok(run)
    }

    /// The HiGHS model of `form` (with a zero objective for a feasibility solve).
    fn build(
        &self,
        form: &StandardForm,
        zero_objective: bool,
    ) -> Result<highs::Model, BackendError> {
        let mut problem = ColProblem::default();
        let rows: Vec<Row> = (0..form.num_rows())
            .map(|i| problem.add_row(form.row_lower[i]..=form.row_upper[i]))
            .collect();
        for j in 0..form.num_cols() {
            let cost = if zero_objective {
                0.0
            } else {
                form.objective[j]
            };
            let entries = if form.rows.ncols == form.num_cols() {
                form.rows.colptr[j]..form.rows.colptr[j + 1]
            } else {
                0..0
            };
            let factors = entries.map(|k| (rows[form.rows.rowval[k]], form.rows.nzval[k]));
            problem.add_column_with_integrality(
                cost,
                form.col_lower[j]..=form.col_upper[j],
                factors,
                form.integer[j],
            );
        }
        let sense = match form.sense {
            Sense::Minimize => highs::Sense::Minimise,
            Sense::Maximize => highs::Sense::Maximise,
        };
        problem
            .try_optimise(sense)
            .map_err(|e| self.error(format!("HiGHS refused the problem: {e:?}")))
    }

    /// Sets every option a solve depends on, so that a model solved again
    /// (in a session) keeps none of an earlier solve's.
    fn configure(
        &self,
        model: &mut highs::Model,
        form: &StandardForm,
        zero_objective: bool,
        options: &SolveOptions,
    ) -> Result<(), BackendError> {
        if options.verbose {
            self.option(model, "output_flag", true)?;
            self.option(model, "log_to_console", true)?;
        } else {
            model.make_quiet();
        }
        let time_limit = options.time_limit.map_or(f64::INFINITY, |t| t.max(0.0));
        self.option(model, "time_limit", time_limit)?;
        self.option(model, "mip_rel_gap", options.rel_gap)?;
        self.option(model, "mip_abs_gap", options.abs_gap)?;
        if let Some(n) = options.node_limit {
            self.option(model, "mip_max_nodes", i32::try_from(n).unwrap_or(i32::MAX))?;
        }
        if form.has_integers() && !zero_objective {
            if let Some(cutoff) = options.cutoff {
                // HiGHS compares it with its internal, minimised objective, which has no constant
                let inner = cutoff - form.objective_constant;
                let inner = match form.sense {
                    Sense::Minimize => inner,
                    Sense::Maximize => -inner,
                };
                self.option(model, "objective_bound", inner)?;
            }
            if let Some(n) = options.solution_limit {
                let n = i32::try_from(n.max(1)).unwrap_or(i32::MAX);
                self.option(model, "mip_max_improving_sols", n)?;
            }
        }
        if let Some(t) = self.threads {
            self.option(model, "threads", i32::try_from(t.max(1)).unwrap_or(1))?;
        }
        if let Some(start) = options.start.as_ref().filter(|_| !zero_objective) {
            // a start of the wrong length or one HiGHS rejects is only a lost hint
            if start.len() == form.num_cols() && start.iter().all(|v| v.is_finite()) {
                let _ = model.try_set_solution(Some(start), None, None, None);
            }
        }
        Ok(())
    }

    /// Solves a configured model under the deadline of `options`; returns
    /// what it ended with and the model, ready to be solved again.
    fn solve_model(
        &self,
        mut model: highs::Model,
        form: &StandardForm,
        options: &SolveOptions,
    ) -> Result<(Run, highs::Model), BackendError> {
        // HiGHS's own time limit, and the interrupt callback for when it
        // does not stop there; declared before the solve so it outlives it
        let deadline = options.time_limit.and_then(Deadline::after);
        // HiGHS's clock runs on across the solves of one instance and its
        // time limit applies to the total: a session's later solves would
        // stop early, as if at the limit, without it
        // SAFETY: the model is live.
        unsafe { highs_sys::Highs_zeroAllClocks(model.as_mut_ptr()) };
        if let Some(d) = &deadline {
            // SAFETY: the model is live, and `deadline` outlives its run below.
            unsafe { d.install(model.as_mut_ptr()) }.map_err(|e| self.error(e))?;
        }
        let solved = model
            .try_solve()
            .map_err(|e| self.error(format!("HiGHS failed: {e:?}")))?;
        let status = solved.status();
        let has_point = matches!(
            solved.primal_solution_status(),
            HighsSolutionStatus::Feasible
        );
        let x = has_point.then(|| solved.get_solution().columns().to_vec());
        let mip = form.has_integers();
        let dual_bound = if mip {
            solved
                .double_info_value(c"mip_dual_bound")
                .ok()
                .filter(|b| b.is_finite())
        } else {
            None
        };
        let nodes = if mip { node_count(&solved) } else { 0 };
        let run = Run {
            status,
            x,
            objective: solved.objective_value(),
            dual_bound,
            nodes,
            iterations: solved.simplex_iteration_count().max(0) as u64,
        };
        let mut model = highs::Model::from(solved);
        if let Some(d) = &deadline {
            // SAFETY: the model is live; the callback is removed before `d` is dropped.
            unsafe { d.remove(model.as_mut_ptr()) };
        }
        Ok((run, model))
    }

    fn option<V: HighsOptionValue>(
        &self,
        model: &mut highs::Model,
        name: &str,
        value: V,
    ) -> Result<(), BackendError> {
        model
            .try_set_option(name, value)
            .map_err(|_| self.error(format!("HiGHS rejected the option {name}")))
    }

    fn error(&self, message: String) -> BackendError {
        BackendError::Solver {
            backend: self.name().to_string(),
            message,
        }
    }
}

impl Backend for HighsBackend {
    fn name(&self) -> &str {
        "highs"
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            integer: true,
            soc: false,
            rsoc: false,
            sos: false,
        }
    }

    fn solve(&self, form: &StandardForm, options: &SolveOptions) -> Result<Solution, BackendError> {
        let start = Instant::now();
        form.validate()?;
        self.ensure_supports(form)?;
        let mut solution = Solution::with_status(Status::NumericalError);
        if form.num_cols() == 0 {
            // HiGHS reports an empty model as such; the answer is the constant.
            let feasible =
                (0..form.num_rows()).all(|i| form.row_lower[i] <= 0.0 && 0.0 <= form.row_upper[i]);
            solution.status = if feasible {
                Status::Optimal
            } else {
                Status::Infeasible
            };
            if feasible {
                solution.objective = Some(form.objective_constant);
                solution.bound = solution.objective;
                solution.x = Some(Vec::new());
            }
            return Ok(solution);
        }
        let run = self.run(form, false, options)?;
        let mut solution = self.answer(form, run, options)?;
        solution.seconds = start.elapsed().as_secs_f64();
        Ok(solution)
    }

    fn session<'a>(
        &'a self,
        form: &StandardForm,
    ) -> Result<Box<dyn BoundSession + 'a>, BackendError> {
        form.validate()?;
        self.ensure_supports(form)?;
        if form.has_integers() || form.num_cols() == 0 {
            return Ok(Box::new(FreshSolves::new(self, form)));
        }
        Ok(Box::new(session::LpSession::new(self, form)))
    }

    fn row_session<'a>(
        &'a self,
        form: &StandardForm,
    ) -> Result<Option<Box<dyn RowSession + 'a>>, BackendError> {
        form.validate()?;
        self.ensure_supports(form)?;
        if form.has_integers() || form.num_cols() == 0 {
            return Ok(None);
        }
        Ok(Some(Box::new(session::LpSession::new(self, form))))
    }
}

impl HighsBackend {
    /// The solution of `form` from what its run ended with (a second,
    /// feasibility run decides `UnboundedOrInfeasible`).
    fn answer(
        &self,
        form: &StandardForm,
        run: Run,
        options: &SolveOptions,
    ) -> Result<Solution, BackendError> {
        let mut solution = Solution::with_status(Status::NumericalError);
        solution.nodes = run.nodes;
        solution.iterations = run.iterations;
        solution.work = work::simplex(run.iterations);
        let objective = run.objective + form.objective_constant;
        let bound = run.dual_bound.map(|b| b + form.objective_constant);
        match run.status {
            HighsModelStatus::Optimal => {
                solution.status = Status::Optimal;
                solution.objective = Some(objective);
                solution.bound = bound.or(Some(objective));
                solution.x = run.x;
            }
            HighsModelStatus::Infeasible if options.cutoff.is_some() && form.has_integers() => {
                solution.status = Status::Cutoff;
                solution.bound = options.cutoff;
            }
            HighsModelStatus::Infeasible => solution.status = Status::Infeasible,
            HighsModelStatus::Unbounded | HighsModelStatus::UnboundedOrInfeasible => {
                // Decide between the two with a feasibility solve.
                let feasibility = self.run(form, true, options)?;
                solution.status = match feasibility.status {
                    HighsModelStatus::Optimal => {
                        solution.x = feasibility.x;
                        Status::Unbounded
                    }
                    HighsModelStatus::Infeasible => Status::Infeasible,
                    _ => Status::NumericalError,
                };
            }
            other => {
                solution.status = match other {
                    // the only interrupt is the deadline's
                    HighsModelStatus::ReachedTimeLimit | HighsModelStatus::ReachedInterrupt => {
                        Status::TimeLimit
                    }
                    HighsModelStatus::ReachedIterationLimit => Status::NodeLimit,
                    HighsModelStatus::ReachedSolutionLimit => Status::SolutionLimit,
                    _ => Status::NumericalError,
                };
                if run.x.is_some() {
                    solution.objective = Some(objective);
                    solution.x = run.x;
                }
                solution.bound = bound;
            }
        }
        Ok(solution)
    }
}

/// HiGHS's `mip_node_count`, an int64 info value the highs crate reads only
/// as a 32-bit integer (it then reports an error and no value).
fn node_count(solved: &highs::SolvedModel) -> u64 {
    let mut value: i64 = 0;
    // SAFETY: `solved` owns a live HiGHS instance; the name is a NUL-terminated
    // C string and `value` outlives the call, which only writes one int64.
    let status = unsafe {
        highs_sys::Highs_getInt64InfoValue(solved.as_ptr(), c"mip_node_count".as_ptr(), &mut value)
    };
    if status == highs_sys::STATUS_OK {
        value.max(0) as u64
    } else {
        0
    }
}
