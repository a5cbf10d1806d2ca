//! The trait every solver backend implements.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::{BoundSession, ConeKind, FormError, FreshSolves, RowSession, Solution, StandardForm};

/// What a backend can take.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Capabilities {
    /// Integer columns.
    pub integer: bool,
    /// Second-order cones.
    pub soc: bool,
    /// Rotated second-order cones.
    pub rsoc: bool,
    /// Special ordered sets, branched on natively.
    #[serde(default)]
    pub sos: bool,
}

impl Capabilities {
    /// The capabilities `form` needs.
    ///
    /// ```
    /// use mixcone_api::{Capabilities, StandardForm};
    /// assert_eq!(Capabilities::required_by(&StandardForm::default()), Capabilities::default());
    /// ```
    pub fn required_by(form: &StandardForm) -> Capabilities {
        Capabilities {
            integer: form.has_integers(),
            soc: form.has_cone(ConeKind::SecondOrder),
            rsoc: form.has_cone(ConeKind::RotatedSecondOrder),
            sos: form.has_sos(),
        }
    }

    /// The names of the capabilities that are set, joined by ` + ` (`continuous linear` when none).
    pub fn describe(&self) -> String {
        let names: Vec<&str> = [
            (self.integer, "integer"),
            (self.soc, "soc"),
            (self.rsoc, "rsoc"),
            (self.sos, "sos"),
        ]
        .into_iter()
        .filter_map(|(on, n)| on.then_some(n))
        .collect();
        if names.is_empty() {
            "continuous linear".to_string()
        } else {
            names.join(" + ")
        }
    }

    /// The first capability `form` needs that this backend lacks, by name.
    ///
    /// ```
    /// use mixcone_api::{Capabilities, StandardForm};
    /// let lp_only = Capabilities::default();
    /// assert_eq!(lp_only.missing_for(&StandardForm::default()), None);
    /// ```
    pub fn missing_for(&self, form: &StandardForm) -> Option<&'static str> {
        if form.has_integers() && !self.integer {
            return Some("integer");
        }
        if form.has_cone(ConeKind::SecondOrder) && !self.soc {
            return Some("soc");
        }
        if form.has_cone(ConeKind::RotatedSecondOrder) && !self.rsoc {
            return Some("rsoc");
        }
        if form.has_sos() && !self.sos {
            return Some("sos");
        }
        None
    }
}

/// Options common to every backend. Numbers users tune, with documented defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SolveOptions {
    /// Wall-clock limit in seconds (default: none).
    pub time_limit: Option<f64>,
    /// Absolute optimality gap for mixed-integer solves (default 1e-6).
    pub abs_gap: f64,
    /// Relative optimality gap for mixed-integer solves (default 1e-6).
    pub rel_gap: f64,
    /// Limit on branch-and-bound nodes (default: none).
    pub node_limit: Option<u64>,
    /// Print the solver's own log (default false).
    pub verbose: bool,
    /// Report progress of long searches (nodes, incumbent, bound, gap) on
    /// stderr, at most once a second (default false).
    pub progress: bool,
    /// A point to start from, one value per column (a MIP start): backends
    /// that take one check it and use it as a first incumbent when it is
    /// feasible; the others ignore it (default: none).
    pub start: Option<Vec<f64>>,
    /// Only points whose objective beats this value (lower when minimising,
    /// higher when maximising) are wanted. Mixed-integer backends that honour
    /// it prune everything else and report [`Status::Cutoff`](crate::Status::Cutoff)
    /// when nothing beats it; the others ignore it (default: none).
    pub cutoff: Option<f64>,
    /// Stop after this many improving solutions of a mixed-integer search,
    /// with [`Status::SolutionLimit`](crate::Status::SolutionLimit); an
    /// accepted start may count as the first (default: none).
    pub solution_limit: Option<u64>,
    /// Asked before every branch-and-bound node with the work done so far
    /// ([`Solution::work`](crate::Solution::work)); when it answers `false`
    /// the search stops as at its node limit. [`Race`](crate::Race) stops
    /// its losers through it.
    /// Backends without nodes ignore it; not serialised (default: none).
    #[serde(skip)]
    pub pace: Option<Pace>,
}

/// The callback of [`SolveOptions::pace`]: the work done so far in, whether
/// to go on out.
#[derive(Clone)]
pub struct Pace(pub std::sync::Arc<dyn Fn(u64) -> bool + Send + Sync>);

impl Pace {
    /// Whether a search that has done `work` so far goes on.
    pub fn go_on(&self, work: u64) -> bool {
        (self.0)(work)
    }
}

impl std::fmt::Debug for Pace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Pace(..)")
    }
}

impl PartialEq for Pace {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

impl SolveOptions {
    /// The options for a solve inside a longer one (a node relaxation, a
    /// master or subproblem) that started `elapsed` seconds ago: the time limit
    /// is what remains, and the inner solve reports no progress.
    pub fn for_inner_solve(&self, elapsed: f64) -> SolveOptions {
        let mut o = self.clone();
        o.progress = false;
        o.time_limit = self.time_limit.map(|t| (t - elapsed).max(0.0));
        o
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            time_limit: None,
            abs_gap: 1e-6,
            rel_gap: 1e-6,
            node_limit: None,
            verbose: false,
            progress: false,
            start: None,
            cutoff: None,
            solution_limit: None,
            pace: None,
        }
    }
}

/// Why a backend could not even attempt a solve.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum BackendError {
    /// The form needs a capability the backend lacks.
    #[error("backend {backend} cannot take this model: it lacks the capability `{capability}`")]
    Unsupported {
        /// The backend.
        backend: String,
        /// The missing capability.
        capability: &'static str,
    },
    /// The form is malformed.
    #[error("invalid standard form: {0}")]
    InvalidForm(#[from] FormError),
    /// The underlying solver failed to set up.
    #[error("backend {backend} failed: {message}")]
    Solver {
        /// The backend.
        backend: String,
        /// What it said.
        message: String,
    },
}

/// A solver backend: numbers in, a [`Solution`] out.
pub trait Backend {
    /// A short name (`clarabel`, `highs`, ...).
    fn name(&self) -> &str;

    /// What the backend can take.
    fn capabilities(&self) -> Capabilities;

    /// Solves `form`. Implementations validate the form, refuse what they cannot
    /// take with [`BackendError::Unsupported`], and map statuses conservatively:
    /// a status that is not a proof is never reported as one.
    fn solve(&self, form: &StandardForm, options: &SolveOptions) -> Result<Solution, BackendError>;

    /// A session for solving `form` repeatedly under changing column bounds
    /// ([`BoundSession`]). The default solves a copy of the form afresh each
    /// time; backends that can keep their set-up between solves override it.
    fn session<'a>(
        &'a self,
        form: &StandardForm,
    ) -> Result<Box<dyn BoundSession + 'a>, BackendError> {
        form.validate()?;
        self.ensure_supports(form)?;
        Ok(Box::new(FreshSolves::new(self, form)))
    }

    /// A session on the linear program `form` that also takes new rows
    /// between solves ([`RowSession`]), for outer approximations; `None`
    /// (the default) when the backend has none.
    fn row_session<'a>(
        &'a self,
        form: &StandardForm,
    ) -> Result<Option<Box<dyn RowSession + 'a>>, BackendError> {
        let _ = form;
        Ok(None)
    }

    /// Returns an error when `form` needs a capability this backend lacks.
    fn ensure_supports(&self, form: &StandardForm) -> Result<(), BackendError> {
        match self.capabilities().missing_for(form) {
            Some(capability) => Err(BackendError::Unsupported {
                backend: self.name().to_string(),
                capability,
            }),
            None => Ok(()),
        }
    }
}
