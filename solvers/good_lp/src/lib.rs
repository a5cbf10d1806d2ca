//! good_lp backend for mixcone: MILP through any solver good_lp offers.
//!
//! microlp (pure Rust) is built by default; HiGHS, CBC, lp_solve and SCIP come
//! with the features `highs`, `coin_cbc`, `lpsolve` and `scip`. good_lp reports
//! neither a dual bound nor node counts, so the bound of an optimal answer is its
//! objective and `nodes` is 0. Cones are refused.
//!
//! An `Unbounded` answer is confirmed by a feasibility solve (zero objective)
//! before it is reported, since some solvers say unbounded for an infeasible
//! problem with an unbounded relaxation.
//!
//! ```
//! use mixcone_api::{Backend, CscMatrix, Sense, SolveOptions, StandardForm, Status};
//! use mixcone_good_lp::GoodLpBackend;
//!
//! // maximise 3x + 2y s.t. x + y <= 4.5, x, y integer in [0, 3] -> x = 3, y = 1: 11
//! let form = StandardForm {
//!     sense: Sense::Maximize,
//!     objective: vec![3.0, 2.0],
//!     col_lower: vec![0.0, 0.0],
//!     col_upper: vec![3.0, 3.0],
//!     integer: vec![true, true],
//!     rows: CscMatrix::from_triplets(1, 2, &[(0, 0, 1.0), (0, 1, 1.0)]).unwrap(),
//!     row_lower: vec![f64::NEG_INFINITY],
//!     row_upper: vec![4.5],
//!     ..Default::default()
//! };
//! let sol = GoodLpBackend::default().solve(&form, &SolveOptions::default()).unwrap();
//! assert_eq!(sol.status, Status::Optimal);
//! assert!((sol.objective.unwrap() - 11.0).abs() < 1e-6);
//! ```

#![warn(missing_docs)]

use std::time::Instant;

use good_lp::solvers::{ResolutionError, Solution as _, Solver, SolverModel};
use good_lp::{variable, Constraint, Expression, ProblemVariables, Variable};
use mixcone_api::{
    Backend, BackendError, Capabilities, Sense, Solution, SolveOptions, StandardForm, Status,
};

/// Which good_lp solver runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GoodLpSolver {
    /// microlp, pure Rust (always built).
    #[default]
    Microlp,
    /// HiGHS through good_lp (feature `highs`).
    #[cfg(feature = "highs")]
    Highs,
    /// COIN-OR CBC (feature `coin_cbc`).
    #[cfg(feature = "coin_cbc")]
    CoinCbc,
    /// lp_solve (feature `lpsolve`).
    #[cfg(feature = "lpsolve")]
    LpSolve,
    /// SCIP (feature `scip`).
    #[cfg(feature = "scip")]
    Scip,
}

/// good_lp as a mixcone backend.
#[derive(Clone, Debug, Default)]
pub struct GoodLpBackend {
    /// The solver good_lp hands the problem to.
    pub solver: GoodLpSolver,
}

/// One good_lp run: the point, or why there is none.
type Run = Result<Vec<f64>, ResolutionError>;

/// The problem in good_lp's terms.
struct Problem {
    vars: ProblemVariables,
    columns: Vec<Variable>,
    constraints: Vec<Constraint>,
}

fn build(form: &StandardForm) -> Problem {
    let mut vars = ProblemVariables::new();
    let columns: Vec<Variable> = (0..form.num_cols())
        .map(|j| {
            let mut def = variable();
            if form.col_lower[j].is_finite() {
                def = def.min(form.col_lower[j]);
            }
            if form.col_upper[j].is_finite() {
                def = def.max(form.col_upper[j]);
            }
            if form.integer[j] {
                def = def.integer();
            }
            vars.add(def)
        })
        .collect();
    let by_row = form.rows.transpose();
    let mut constraints = Vec::new();
    for i in 0..form.num_rows() {
        let mut e = Expression::from(0.0);
        if by_row.ncols > i {
            for k in by_row.colptr[i]..by_row.colptr[i + 1] {
                e += by_row.nzval[k] * columns[by_row.rowval[k]];
            }
        }
        let (lo, up) = (form.row_lower[i], form.row_upper[i]);
        if lo == up {
            constraints.push(e.eq(up));
            continue;
        }
        if up.is_finite() {
            constraints.push(e.clone().leq(up));
        }
        if lo.is_finite() {
            constraints.push(e.geq(lo));
        }
    }
    Problem {
        vars,
        columns,
        constraints,
    }
}

fn run<S: Solver>(solver: S, form: &StandardForm, zero_objective: bool) -> Run
where
    ResolutionError: From<<S::Model as SolverModel>::Error>,
{
    let p = build(form);
    let mut objective = Expression::from(0.0);
    if !zero_objective {
        for (j, &c) in form.objective.iter().enumerate() {
            if c != 0.0 {
                objective += c * p.columns[j];
            }
        }
    }
    let unsolved = match form.sense {
        Sense::Minimize => p.vars.minimise(objective),
        Sense::Maximize => p.vars.maximise(objective),
    };
    let mut model = unsolved.using(solver);
    for c in p.constraints {
        model = model.with(c);
    }
    let sol = model.solve()?;
    Ok(p.columns.iter().map(|&v| sol.value(v)).collect())
}

impl GoodLpBackend {
    fn run(&self, form: &StandardForm, zero_objective: bool) -> Run {
        match self.solver {
            GoodLpSolver::Microlp => run(good_lp::microlp, form, zero_objective),
            #[cfg(feature = "highs")]
            GoodLpSolver::Highs => run(good_lp::highs, form, zero_objective),
            #[cfg(feature = "coin_cbc")]
            GoodLpSolver::CoinCbc => run(good_lp::coin_cbc, form, zero_objective),
            #[cfg(feature = "lpsolve")]
            GoodLpSolver::LpSolve => run(good_lp::lp_solve, form, zero_objective),
            #[cfg(feature = "scip")]
            GoodLpSolver::Scip => run(good_lp::scip, form, zero_objective),
        }
    }
}

impl Backend for GoodLpBackend {
    fn name(&self) -> &str {
        "good_lp"
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            integer: true,
            soc: false,
            rsoc: false,
            sos: false,
        }
    }

    fn solve(
        &self,
        form: &StandardForm,
        _options: &SolveOptions,
    ) -> Result<Solution, BackendError> {
        let start = Instant::now();
        form.validate()?;
        self.ensure_supports(form)?;
        let mut solution = Solution::with_status(Status::NumericalError);
        match self.run(form, false) {
            Ok(x) => {
                let objective = form.objective_value(&x);
                solution.status = Status::Optimal;
                solution.objective = Some(objective);
                solution.bound = Some(objective);
                solution.x = Some(x);
            }
            Err(ResolutionError::Infeasible) => solution.status = Status::Infeasible,
            Err(ResolutionError::Unbounded) => {
                solution.status = match self.run(form, true) {
                    Ok(x) => {
                        solution.x = Some(x);
                        Status::Unbounded
                    }
                    Err(ResolutionError::Infeasible) => Status::Infeasible,
                    Err(_) => Status::NumericalError,
                };
            }
            Err(e) => {
                return Err(BackendError::Solver {
                    backend: self.name().to_string(),
                    message: e.to_string(),
                })
            }
        }
        solution.seconds = start.elapsed().as_secs_f64();
        Ok(solution)
    }
}
