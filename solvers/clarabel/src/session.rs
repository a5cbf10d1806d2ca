//! One Clarabel solver kept alive across solves that change column bounds.
//!
//! Column bounds are rows of Clarabel's `A x + s = b` (see [`ConicData`]),
//! so a new box changes only `b` as long as each bound keeps its row. A
//! column fixed by its bounds (`l_j = u_j = v`, every fixed binary of a
//! branch-and-bound node) is substituted out: its entries in the other rows
//! move into `b` and become explicit zeros, its cost moves into a constant,
//! and its own rows hold the dummy box `[v - 1, v + 1]`, which keeps an
//! interior where a pair of rows `v <= x_j <= v` would have none. The
//! sparsity pattern of `A` never changes, so Clarabel's data updates
//! (`update_A`, `update_b`, `update_q`, presolve off) reuse the scaling, the
//! KKT pattern and its symbolic factorisation. The layout is rebuilt, with a
//! fresh solver, only when a bound becomes finite or infinite. A box that
//! leaves few columns free goes instead to a fresh solver on those columns
//! alone (module `compress`).

use std::time::Instant;

use clarabel::algebra::CscMatrix as ClarabelCsc;
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver};
use mixcone_api::{
    empty_box, work, BackendError, BoundSession, LinearRow, Solution, SolveOptions, StandardForm,
    Status,
};

use crate::certificates::CertificatePool;
use crate::compress::Compressed;
use crate::cone_cuts::cone_cuts;
use crate::conic_data::{ColumnLayout, ConicData};
use crate::safe_bound;
use crate::status_map::{map_status, Outcome};
use crate::{ClarabelBackend, Refinement};

/// A [`BoundSession`] over one Clarabel solver.
pub struct ClarabelSession<'a> {
    backend: &'a ClarabelBackend,
    form: StandardForm,
    /// `sense * objective`: Clarabel minimises.
    q: Vec<f64>,
    /// The form's data under the current layout, unchanged by solves.
    base: ConicData,
    /// `base` with the bounds and substitutions of the last solve.
    node: ConicData,
    layout: ColumnLayout,
    solver: Option<DefaultSolver<f64>>,
    /// Infeasibility certificates of earlier boxes, tried before each solve.
    certificates: CertificatePool,
    /// What the last solve's dual certifies, for [`BoundSession::certificate_cuts`].
    last_dual: LastDual,
    /// The columns the last box fixes (substituted out of `node`).
    fixed: Vec<bool>,
}

/// The dual evidence of the last solve.
enum LastDual {
    /// No dual worth a cut (an empty box, an unfinished run).
    None,
    /// A dual optimum or an infeasibility certificate on the rows of `base`.
    Run(Vec<f64>),
    /// The kept certificate that refuted the box, at the front of the pool.
    Kept,
}

/// What one Clarabel run returned.
struct Run {
    outcome: Outcome,
    x: Vec<f64>,
    z: Vec<f64>,
    primal: f64,
    dual: f64,
    iterations: u64,
}

impl<'a> ClarabelSession<'a> {
    /// The work of `iterations` interior-point iterations on the current
    /// node's data (`mixcone_api::work`).
    fn work_of(&self, iterations: u64) -> u64 {
        work::interior_point(
            iterations,
            self.node.b.len(),
            self.node.n,
            self.node.a.nzval.len(),
        )
    }

    /// A session for `form`, which must be valid and within the backend's
    /// capabilities (checked by the caller).
    pub(crate) fn new(backend: &'a ClarabelBackend, form: &StandardForm) -> Self {
        let layout = ColumnLayout::for_bounds(&form.col_lower, &form.col_upper);
        let base = ConicData::with_layout(form, &layout);
        let sign = form.sense.sign();
        ClarabelSession {
            backend,
            form: form.clone(),
            q: form.objective.iter().map(|c| sign * c).collect(),
            node: base.clone(),
            base,
            layout,
            solver: None,
            certificates: CertificatePool::default(),
            last_dual: LastDual::None,
            fixed: vec![false; form.num_cols()],
        }
    }

    fn settings(
        &self,
        options: &SolveOptions,
        refine: bool,
    ) -> Result<DefaultSettings<f64>, BackendError> {
        let tol = self.backend.tolerance;
        DefaultSettingsBuilder::default()
            .iterative_refinement_enable(refine)
            .verbose(options.verbose)
            .max_iter(self.backend.max_iter)
            .time_limit(options.time_limit.unwrap_or(f64::INFINITY))
            .tol_feas(tol)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_infeas_abs(tol)
            .tol_infeas_rel(tol)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .build()
            .map_err(|e| self.backend.error(e.to_string()))
    }

    /// Brings `node` to the box `[lower, upper]` (rebuilding the layout if
    /// needed) and returns the cost vector and constant of that box, with
    /// the box the column rows hold.
    fn prepare(&mut self, lower: &[f64], upper: &[f64]) -> (Vec<f64>, f64, Vec<f64>, Vec<f64>) {
        let layout = ColumnLayout::for_bounds(lower, upper);
        if layout != self.layout {
            self.base = ConicData::with_layout(&self.form, &layout);
            self.layout = layout;
            self.solver = None;
        }
        self.node.clone_from(&self.base);
        let mut q = self.q.clone();
        let mut constant = 0.0;
        let (mut box_lower, mut box_upper) = (lower.to_vec(), upper.to_vec());
        for j in 0..lower.len() {
            self.fixed[j] = lower[j] == upper[j];
            if self.fixed[j] {
                let v = lower[j];
                self.node.fix_column(j, v);
                constant += q[j] * v;
                q[j] = 0.0;
                (box_lower[j], box_upper[j]) = (v - 1.0, v + 1.0);
            }
        }
        self.node.set_bounds(&box_lower, &box_upper);
        (q, constant, box_lower, box_upper)
    }

    /// [`ClarabelSession::run_once`] under the backend's [`Refinement`] policy.
    fn run(&mut self, q: &[f64], options: &SolveOptions) -> Result<Run, BackendError> {
        let policy = self.backend.refinement;
        let clock = Instant::now();
        let first = self.run_once(q, options, policy == Refinement::Always)?;
        let trouble = matches!(
            first.outcome,
            Outcome::Inaccurate(status) if status != Status::TimeLimit
        );
        if policy == Refinement::OnTrouble && trouble {
            // the retry gets what is left of the time limit
            let spent = clock.elapsed().as_secs_f64();
            let rest = SolveOptions {
                time_limit: options.time_limit.map(|t| (t - spent).max(0.0)),
                ..options.clone()
            };
            let mut again = self.run_once(q, &rest, true)?;
            again.iterations += first.iterations;
            return Ok(again);
        }
        Ok(first)
    }

    /// Runs Clarabel on `node` with cost `q`, building the solver on first
    /// use and otherwise updating its data in place.
    fn run_once(
        &mut self,
        q: &[f64],
        options: &SolveOptions,
        refine: bool,
    ) -> Result<Run, BackendError> {
        let settings = self.settings(options, refine)?;
        let error = |e: String| self.backend.error(e);
        if let Some(compressed) =
            Compressed::of(&self.node, q, &self.fixed, self.backend.compress_share)
        {
            return self.run_compressed(&compressed, settings);
        }
        let solver = match &mut self.solver {
            Some(solver) => {
                solver
                    .update_settings(settings)
                    .map_err(|e| error(e.to_string()))?;
                solver
                    .update_A(&self.node.a.nzval)
                    .and_then(|()| solver.update_b(&self.node.b))
                    .and_then(|()| solver.update_q(&q.to_vec()))
                    .map_err(|e| error(e.to_string()))?;
                solver
            }
            None => {
                let n = self.node.n;
                let p = ClarabelCsc::<f64>::zeros((n, n));
                // Built on the form's own coefficients, so that Clarabel's
                // scaling fits every later box, then brought to this one.
                let solver = DefaultSolver::new(
                    &p,
                    q,
                    &self.base.a,
                    &self.node.b,
                    &self.node.cones,
                    settings,
                )
                .map_err(|e| error(e.to_string()))?;
                let solver = self.solver.insert(solver);
                solver
                    .update_A(&self.node.a.nzval)
                    .map_err(|e| error(e.to_string()))?;
                solver
            }
        };
        solver.solve();
        let s = &solver.solution;
        Ok(Run {
            outcome: map_status(s.status),
            x: s.x.clone(),
            z: s.z.clone(),
            primal: s.obj_val,
            dual: s.obj_val_dual,
            iterations: u64::from(s.iterations),
        })
    }

    /// Runs a fresh Clarabel solver on the node without its fixed columns
    /// (module `compress`), and expands its points to the node's full data.
    fn run_compressed(
        &self,
        compressed: &Compressed,
        settings: DefaultSettings<f64>,
    ) -> Result<Run, BackendError> {
        let n = compressed.q.len();
        let p = ClarabelCsc::<f64>::zeros((n, n));
        let mut solver = DefaultSolver::new(
            &p,
            &compressed.q,
            &compressed.a,
            &compressed.b,
            &compressed.cones,
            settings,
        )
        .map_err(|e| self.backend.error(e.to_string()))?;
        solver.solve();
        let s = &solver.solution;
        Ok(Run {
            outcome: map_status(s.status),
            x: compressed.expand_x(&s.x, self.node.n),
            z: compressed.expand_z(&s.z, self.node.b.len()),
            primal: s.obj_val,
            dual: s.obj_val_dual,
            iterations: u64::from(s.iterations),
        })
    }
}

impl BoundSession for ClarabelSession<'_> {
    fn solve_within(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        options: &SolveOptions,
    ) -> Result<Solution, BackendError> {
        let start = Instant::now();
        self.last_dual = LastDual::None;
        if let Some(empty) = empty_box(self.form.num_cols(), lower, upper)? {
            return Ok(empty);
        }
        if self.certificates.refutes(lower, upper) {
            self.last_dual = LastDual::Kept;
            let mut refuted = Solution::with_status(Status::Infeasible);
            refuted.seconds = start.elapsed().as_secs_f64();
            return Ok(refuted);
        }
        let (q, constant, box_lower, box_upper) = self.prepare(lower, upper);
        let Run {
            outcome,
            mut x,
            z,
            primal,
            dual,
            iterations,
        } = self.run(&q, options)?;
        restore_fixed(&mut x, lower, upper);
        let sign = self.form.sense.sign();
        let offset = self.form.objective_constant;
        let to_user = |v: f64| sign * (v + constant) + offset;
        let mut solution = Solution::with_status(Status::NumericalError);
        solution.iterations = iterations;
        solution.work = self.work_of(iterations);
        match outcome {
            Outcome::Solved => {
                self.last_dual = LastDual::Run(z);
                solution.status = Status::Optimal;
                solution.objective = Some(to_user(primal));
                solution.bound = Some(to_user(dual));
                solution.x = Some(x);
            }
            Outcome::Inaccurate(_)
                if safe_bound::proves_infeasible(&self.node, &z, &box_lower, &box_upper) =>
            {
                solution.status = Status::Infeasible;
                self.certificates.keep(&self.base, &z, lower, upper);
                self.last_dual = LastDual::Run(z);
            }
            Outcome::Inaccurate(status) => {
                solution.status = status;
                if x.iter().all(|v| v.is_finite()) && primal.is_finite() {
                    solution.objective = Some(to_user(primal));
                    solution.x = Some(x);
                }
                solution.bound =
                    safe_bound::lower_bound(&self.node, &q, &z, &box_lower, &box_upper)
                        .map(to_user);
            }
            Outcome::PrimalInfeasible
                if safe_bound::proves_infeasible(&self.node, &z, &box_lower, &box_upper) =>
            {
                solution.status = Status::Infeasible;
                self.certificates.keep(&self.base, &z, lower, upper);
                self.last_dual = LastDual::Run(z);
            }
            Outcome::PrimalInfeasible => {
                // Clarabel's certificate does not check out against the data:
                // no proof, and nothing to prune on
                solution.status = Status::NumericalError;
            }
            Outcome::DualInfeasible => {
                // The certificate says: infeasible or unbounded. Decide with a feasibility solve.
                let zero = vec![0.0; q.len()];
                let feasibility = self.run(&zero, options)?;
                solution.iterations += feasibility.iterations;
                solution.work = solution
                    .work
                    .saturating_add(self.work_of(feasibility.iterations));
                solution.status = match feasibility.outcome {
                    Outcome::Solved => {
                        let mut x = feasibility.x;
                        restore_fixed(&mut x, lower, upper);
                        solution.x = Some(x);
                        Status::Unbounded
                    }
                    Outcome::PrimalInfeasible
                        if safe_bound::proves_infeasible(
                            &self.node,
                            &feasibility.z,
                            &box_lower,
                            &box_upper,
                        ) =>
                    {
                        Status::Infeasible
                    }
                    _ => Status::NumericalError,
                };
            }
        }
        solution.seconds = start.elapsed().as_secs_f64();
        Ok(solution)
    }

    /// Conic-certificate cuts of the last solve (module `cone_cuts`):
    /// a row per second-order cone from its dual optimum or infeasibility
    /// certificate, or the kept certificate that refuted its box.
    fn certificate_cuts(&self) -> Vec<LinearRow> {
        match &self.last_dual {
            LastDual::None => Vec::new(),
            LastDual::Run(z) => {
                cone_cuts(&self.base, z, &self.form.col_lower, &self.form.col_upper)
            }
            LastDual::Kept => self.certificates.front_row().into_iter().collect(),
        }
    }
}

/// Puts the substituted columns of the box `[lower, upper]` back at their values.
fn restore_fixed(x: &mut [f64], lower: &[f64], upper: &[f64]) {
    for ((xj, l), u) in x.iter_mut().zip(lower).zip(upper) {
        if l == u {
            *xj = *l;
        }
    }
}
