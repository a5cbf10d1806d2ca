//! Clarabel backend for mixcone: continuous LP and SOCP.
//!
//! Linear rows and column bounds become zero and nonnegative cone rows,
//! second-order cone blocks pass through, and rotated cones are mapped to
//! second-order cones by `(u + v)/sqrt2 >= ||((u - v)/sqrt2, w)||`.
//!
//! Statuses are mapped conservatively: reduced-accuracy answers, stalls and
//! numerical errors become [`Status::NumericalError`] with whatever point
//! Clarabel had, never `Infeasible` on Clarabel's word. The dual point left by
//! such a run is checked by weak duality over the column box (the safe bounds
//! of Neumaier and Shcherbina): a dual that separates is reported as a proof
//! of infeasibility, and otherwise it gives the reported `bound`, which holds
//! for every feasible point. A dual-infeasibility certificate is
//! reported as `Unbounded` only after a feasibility solve shows the problem has a
//! feasible point; otherwise the problem is infeasible.
//!
//! ```
//! use mixcone_api::{Backend, Sense, SolveOptions, StandardForm, Status};
//! use mixcone_clarabel::ClarabelBackend;
//!
//! // minimise x subject to x >= 2
//! let form = StandardForm {
//!     sense: Sense::Minimize,
//!     objective: vec![1.0],
//!     col_lower: vec![2.0],
//!     col_upper: vec![f64::INFINITY],
//!     integer: vec![false],
//!     ..Default::default()
//! };
//! let sol = ClarabelBackend::default().solve(&form, &SolveOptions::default()).unwrap();
//! assert_eq!(sol.status, Status::Optimal);
//! assert!((sol.objective.unwrap() - 2.0).abs() < 1e-6);
//! ```

#![warn(missing_docs)]

mod conic_data;
mod safe_bound;
mod status_map;

use std::time::Instant;

use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver};
use mixcone_api::{
    Backend, BackendError, Capabilities, Solution, SolveOptions, StandardForm, Status,
};

use conic_data::ConicData;
use status_map::{map_status, Outcome};

/// The Clarabel interior-point solver as a mixcone backend.
#[derive(Clone, Debug)]
pub struct ClarabelBackend {
    /// Feasibility, gap and infeasibility tolerance passed to Clarabel (default 1e-8).
    pub tolerance: f64,
    /// Interior-point iteration limit (default 200).
    pub max_iter: u32,
}

impl Default for ClarabelBackend {
    fn default() -> Self {
        ClarabelBackend {
            tolerance: 1e-8,
            max_iter: 200,
        }
    }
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

impl ClarabelBackend {
    fn run(
        &self,
        data: &ConicData,
        q: &[f64],
        options: &SolveOptions,
    ) -> Result<Run, BackendError> {
        let settings = DefaultSettingsBuilder::default()
            .verbose(options.verbose)
            .max_iter(self.max_iter)
            .time_limit(options.time_limit.unwrap_or(f64::INFINITY))
            .tol_feas(self.tolerance)
            .tol_gap_abs(self.tolerance)
            .tol_gap_rel(self.tolerance)
            .tol_infeas_abs(self.tolerance)
            .tol_infeas_rel(self.tolerance)
            .presolve_enable(false)
            .build()
            .map_err(|e| self.error(e.to_string()))?;
        let p = clarabel::algebra::CscMatrix::<f64>::zeros((data.n, data.n));
        let mut solver = DefaultSolver::new(&p, q, &data.a, &data.b, &data.cones, settings)
            .map_err(|e| self.error(e.to_string()))?;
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

    fn error(&self, message: String) -> BackendError {
        BackendError::Solver {
            backend: self.name().to_string(),
            message,
        }
    }
}

impl Backend for ClarabelBackend {
    fn name(&self) -> &str {
        "clarabel"
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            integer: false,
            soc: true,
            rsoc: true,
        }
    }

    fn solve(&self, form: &StandardForm, options: &SolveOptions) -> Result<Solution, BackendError> {
        let start = Instant::now();
        form.validate()?;
        self.ensure_supports(form)?;
        let data = ConicData::from_form(form);
        let sign = form.sense.sign();
        let q: Vec<f64> = form.objective.iter().map(|c| sign * c).collect();
        let Run {
            outcome,
            x,
            z,
            primal,
            dual,
            iterations,
        } = self.run(&data, &q, options)?;
        let to_user = |v: f64| sign * v + form.objective_constant;
        let mut solution = Solution::with_status(Status::NumericalError);
        solution.iterations = iterations;
        match outcome {
            Outcome::Solved => {
                solution.status = Status::Optimal;
                solution.objective = Some(to_user(primal));
                solution.bound = Some(to_user(dual));
                solution.x = Some(x);
            }
            Outcome::Inaccurate(_)
                if safe_bound::proves_infeasible(&data, &z, &form.col_lower, &form.col_upper) =>
            {
                solution.status = Status::Infeasible;
            }
            Outcome::Inaccurate(status) => {
                solution.status = status;
                if x.iter().all(|v| v.is_finite()) && primal.is_finite() {
                    solution.objective = Some(to_user(primal));
                    solution.x = Some(x);
                }
                solution.bound =
                    safe_bound::lower_bound(&data, &q, &z, &form.col_lower, &form.col_upper)
                        .map(to_user);
            }
            Outcome::PrimalInfeasible => solution.status = Status::Infeasible,
            Outcome::DualInfeasible => {
                // The certificate says: infeasible or unbounded. Decide with a feasibility solve.
                let zero = vec![0.0; data.n];
                let feasibility = self.run(&data, &zero, options)?;
                solution.iterations += feasibility.iterations;
                solution.status = match feasibility.outcome {
                    Outcome::Solved => {
                        solution.x = Some(feasibility.x);
                        Status::Unbounded
                    }
                    Outcome::PrimalInfeasible => Status::Infeasible,
                    _ => Status::NumericalError,
                };
            }
        }
        solution.seconds = start.elapsed().as_secs_f64();
        Ok(solution)
    }
}
