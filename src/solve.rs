//! Solving a model: lowering, backend choice, and the check of every answer
//! against the original model before it is reported.

use mixcone_api::{Backend, BackendError, SolveOptions, Status};
use thiserror::Error;

use crate::check::CheckReport;
use crate::encode::{EncodeError, EncodingOptions};
use crate::error::{LowerError, ModelError};
use crate::{LinExpr, Model, Registry, Var};

/// Why a solve could not produce an answer at all.
#[derive(Debug, Error)]
pub enum SolveError {
    /// The model could not be lowered.
    #[error(transparent)]
    Lower(#[from] LowerError),
    /// No registered backend has every capability the model needs.
    #[error("no registered backend can take this model (it needs {needs}): {refusals}")]
    NoBackend {
        /// What the model needs, e.g. `integer + soc`.
        needs: String,
        /// Each backend with the first capability it lacks, e.g. `clarabel lacks integer`.
        refusals: String,
        /// The first capability the first backend lacks.
        capability: &'static str,
    },
    /// The backend refused or failed.
    #[error(transparent)]
    Backend(#[from] BackendError),
    /// The model could not be encoded.
    #[error(transparent)]
    Encode(#[from] EncodeError),
    /// The model is invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// A backend's answer, mapped back to the model's variables and checked.
#[derive(Clone, Debug)]
pub struct ModelSolution {
    /// How the solve ended. An answer that fails [`Model::check`] is downgraded
    /// to [`Status::NumericalError`], with the violations in `violations`.
    pub status: Status,
    /// Objective value of `values`, in the model's sense.
    pub objective: Option<f64>,
    /// Best proven bound on the optimum.
    pub bound: Option<f64>,
    /// One value per model variable, by index, when a point is known.
    pub values: Option<Vec<f64>>,
    /// Branch-and-bound nodes.
    pub nodes: u64,
    /// Solver iterations.
    pub iterations: u64,
    /// The backend's estimate of its work, the same on every run
    /// ([`mixcone_api::Solution::work`]).
    pub work: u64,
    /// Wall-clock seconds of the backend.
    pub seconds: f64,
    /// Name of the backend that solved it.
    pub backend: String,
    /// The check of `values` against the original model.
    pub check: CheckReport,
}

impl ModelSolution {
    /// The value of a variable, when a point is known.
    pub fn value(&self, v: Var) -> Option<f64> {
        self.values.as_ref().and_then(|x| x.get(v.index()).copied())
    }

    /// The value of an expression, when a point is known.
    pub fn eval(&self, e: &LinExpr) -> Option<f64> {
        self.values.as_ref().map(|x| e.value(x))
    }
}

/// Tolerance, relative to the size of the values, for the check of a backend's answer.
pub const CHECK_TOLERANCE: f64 = 1e-6;

impl Model {
    /// Solves with the default registry and default options.
    pub fn solve(&self) -> Result<ModelSolution, SolveError> {
        self.solve_in(&Registry::default(), &SolveOptions::default())
    }

    /// Solves with the first backend of `registry` that can take the (encoded) model.
    pub fn solve_in(
        &self,
        registry: &Registry,
        options: &SolveOptions,
    ) -> Result<ModelSolution, SolveError> {
        self.solve_encoded(
            |form| registry.choose(form),
            options,
            &EncodingOptions::default(),
            None,
        )
    }

    /// Like [`Model::solve_in`], with the given choice of encodings.
    pub fn solve_in_with_encoding(
        &self,
        registry: &Registry,
        options: &SolveOptions,
        encoding: &EncodingOptions,
    ) -> Result<ModelSolution, SolveError> {
        self.solve_encoded(|form| registry.choose(form), options, encoding, None)
    }

    /// Solves with one given backend: swapping a backend is this one call.
    ///
    /// ```
    /// use mixcone::{Model, SolveOptions};
    /// use mixcone_clarabel::ClarabelBackend;
    /// let mut m = Model::new();
    /// let x = m.continuous(1.0, 2.0).unwrap();
    /// m.minimize(x).unwrap();
    /// let sol = m.solve_with(&ClarabelBackend::default(), &SolveOptions::default()).unwrap();
    /// assert!((sol.value(x).unwrap() - 1.0).abs() < 1e-6);
    /// ```
    pub fn solve_with(
        &self,
        backend: &dyn Backend,
        options: &SolveOptions,
    ) -> Result<ModelSolution, SolveError> {
        self.solve_with_encoding(backend, options, &EncodingOptions::default())
    }

    /// Solves with one given backend and the given choice of encodings.
    pub fn solve_with_encoding(
        &self,
        backend: &dyn Backend,
        options: &SolveOptions,
        encoding: &EncodingOptions,
    ) -> Result<ModelSolution, SolveError> {
        self.solve_encoded(|_| Ok(backend), options, encoding, None)
    }

    /// Solves starting from `start`, one value per variable of this model (by
    /// index): the point is completed to the encoding's auxiliary variables
    /// and handed to the backend as a MIP start (branch-and-bound and outer
    /// approximation take a feasible one as their first incumbent; HiGHS as
    /// its start). A start that cannot be completed (it violates the model) is
    /// dropped, never an error. `backend: None` uses the default registry.
    ///
    /// ```
    /// use mixcone::{Model, SolveOptions, Status};
    /// let mut m = Model::new();
    /// let x = m.integer(0.0, 10.0).unwrap();
    /// let y = m.integer(0.0, 10.0).unwrap();
    /// m.add((2.0 * x + 3.0 * y).leq(12.0)).unwrap();
    /// m.maximize(x + y).unwrap();
    /// let s = m.solve_from(None, &SolveOptions::default(), &[6.0, 0.0]).unwrap();
    /// assert_eq!(s.status, Status::Optimal);
    /// assert!((s.objective.unwrap() - 6.0).abs() < 1e-6);
    /// ```
    pub fn solve_from(
        &self,
        backend: Option<&dyn Backend>,
        options: &SolveOptions,
        start: &[f64],
    ) -> Result<ModelSolution, SolveError> {
        let registry;
        match backend {
            Some(b) => {
                self.solve_encoded(|_| Ok(b), options, &EncodingOptions::default(), Some(start))
            }
            None => {
                registry = Registry::default();
                self.solve_encoded(
                    |form| registry.choose(form),
                    options,
                    &EncodingOptions::default(),
                    Some(start),
                )
            }
        }
    }

    /// The general form of the solve calls above: with `backend`, or the
    /// default registry's choice when `None`; with the given encodings;
    /// from `start` when given (see [`Model::solve_from`]).
    ///
    /// ```
    /// use mixcone::{EncodingOptions, Model, SolveOptions, SosEncoding, Status};
    /// let mut m = Model::new();
    /// let w = m.add_vars(3, mixcone::VarDef::continuous().bounds(0.0, 1.0)).unwrap();
    /// m.add(w.iter().sum::<mixcone::LinExpr>().equals(1.0)).unwrap();
    /// m.add(mixcone::Constraint::sos1(w.clone(), vec![1.0, 2.0, 3.0])).unwrap();
    /// m.maximize(w[0] + 2.0 * w[1] + 3.0 * w[2]).unwrap();
    /// let zigzag = EncodingOptions { sos: SosEncoding::ZigZag, ..Default::default() };
    /// let s = m.solve_configured(None, &SolveOptions::default(), &zigzag, None).unwrap();
    /// assert_eq!(s.status, Status::Optimal);
    /// assert!((s.objective.unwrap() - 3.0).abs() < 1e-6);
    /// ```
    pub fn solve_configured(
        &self,
        backend: Option<&dyn Backend>,
        options: &SolveOptions,
        encoding: &EncodingOptions,
        start: Option<&[f64]>,
    ) -> Result<ModelSolution, SolveError> {
        match backend {
            Some(b) => self.solve_encoded(|_| Ok(b), options, encoding, start),
            None => {
                let registry = Registry::default();
                self.solve_encoded(|form| registry.choose(form), options, encoding, start)
            }
        }
    }

    /// Whether a cheap check refutes the backend's claim: `infeasible` (or
    /// `cutoff`) while the start is a feasible point (better than the
    /// cutoff), or an `optimal` answer whose bound lies beyond its own
    /// objective by more than the check's tolerance.
    fn claim_is_refuted(
        &self,
        status: Status,
        objective: Option<f64>,
        bound: Option<f64>,
        start: Option<&[f64]>,
        options: &SolveOptions,
    ) -> Result<bool, SolveError> {
        let sign = self.sense().sign();
        match status {
            Status::Infeasible | Status::Cutoff => {
                let Some(start) = start else { return Ok(false) };
                if start.len() != self.num_vars()
                    || !self.check_relative(start, CHECK_TOLERANCE)?.is_feasible()
                {
                    return Ok(false);
                }
                let value = sign * self.objective_value(start);
                Ok(
                    status == Status::Infeasible
                        || options.cutoff.is_some_and(|c| value < sign * c),
                )
            }
            Status::Optimal => Ok(match (objective, bound) {
                (Some(o), Some(b)) => sign * b > sign * o + CHECK_TOLERANCE * o.abs().max(1.0),
                _ => false,
            }),
            _ => Ok(false),
        }
    }

    /// Encodes (when the model needs it), lowers, lets `choose` pick the backend
    /// for the standard form, solves, lifts the point back and checks it
    /// against this, the original, model.
    fn solve_encoded<'b>(
        &self,
        choose: impl FnOnce(&mixcone_api::StandardForm) -> Result<&'b dyn Backend, SolveError>,
        options: &SolveOptions,
        encoding: &EncodingOptions,
        start: Option<&[f64]>,
    ) -> Result<ModelSolution, SolveError> {
        let encoded = if self.stats().needs_encoding() {
            Some(self.encode(encoding)?)
        } else {
            None
        };
        let lowered = match &encoded {
            Some(e) => e.model.lower()?,
            None => self.lower()?,
        };
        let backend = choose(&lowered.form)?;
        let columns = start.and_then(|v| self.start_columns(encoded.as_ref(), &lowered, v));
        let raw = backend.solve(&lowered.form, &crate::start::with_start(options, columns))?;
        let values = raw.x.as_ref().map(|x| {
            let v = lowered.model_values(x);
            match &encoded {
                Some(e) => e.lift(&v),
                None => v,
            }
        });
        let mut status = raw.status;
        let mut check = CheckReport::default();
        let mut objective = raw.objective;
        if let Some(v) = &values {
            check = self.check_relative(v, CHECK_TOLERANCE)?;
            objective = Some(self.objective_value(v));
            if !check.is_feasible() && status == Status::Optimal {
                status = Status::NumericalError;
            }
        }
        if self.claim_is_refuted(status, objective, raw.bound, start, options)? {
            status = Status::NumericalError;
        }
        Ok(ModelSolution {
            status,
            objective: if status == Status::Unbounded {
                None
            } else {
                objective
            },
            bound: raw.bound,
            values,
            nodes: raw.nodes,
            iterations: raw.iterations,
            work: raw.work,
            seconds: raw.seconds,
            backend: backend.name().to_string(),
            check,
        })
    }
}
