//! What a backend returns.

use serde::{Deserialize, Serialize};

/// How a solve ended. Only `Optimal`, `Infeasible`, `Unbounded` and
/// `Cutoff` are proofs; the others say what stopped the solver, and the
/// [`Solution`] carries whatever incumbent and bound were known at that point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A solution within the requested gap was found and proven.
    Optimal,
    /// The problem was proven to have no feasible point.
    Infeasible,
    /// The objective was proven unbounded (a feasible ray improves it without limit).
    Unbounded,
    /// The time limit was reached.
    TimeLimit,
    /// The node or iteration limit was reached.
    NodeLimit,
    /// The solver stopped on numerical trouble or lack of progress: no proof of anything.
    NumericalError,
    /// Proven: no feasible point beats [`SolveOptions::cutoff`](crate::SolveOptions::cutoff)
    /// (the problem may be infeasible as well).
    Cutoff,
    /// [`SolveOptions::solution_limit`](crate::SolveOptions::solution_limit)
    /// improving solutions were found; the best is returned.
    SolutionLimit,
}

impl Status {
    /// True for statuses that are proofs (optimal, infeasible, unbounded, cutoff).
    pub fn is_definitive(self) -> bool {
        matches!(
            self,
            Status::Optimal | Status::Infeasible | Status::Unbounded | Status::Cutoff
        )
    }

    /// The snake-case name used in JSON output.
    ///
    /// ```
    /// assert_eq!(mixcone_api::Status::TimeLimit.as_str(), "time_limit");
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Optimal => "optimal",
            Status::Infeasible => "infeasible",
            Status::Unbounded => "unbounded",
            Status::TimeLimit => "time_limit",
            Status::NodeLimit => "node_limit",
            Status::NumericalError => "error",
            Status::Cutoff => "cutoff",
            Status::SolutionLimit => "solution_limit",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The result of one solve of a [`crate::StandardForm`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// How the solve ended.
    pub status: Status,
    /// Objective of the returned point, in the form's sense, when there is one.
    pub objective: Option<f64>,
    /// Best proven bound on the optimum (a lower bound when minimising), when known.
    pub bound: Option<f64>,
    /// The best point found, one value per column, when there is one.
    pub x: Option<Vec<f64>>,
    /// Branch-and-bound nodes (0 for continuous solvers).
    pub nodes: u64,
    /// Solver iterations (interior-point or simplex).
    pub iterations: u64,
    /// The solve's work, estimated from its iterations and the sizes of the
    /// systems they solved ([`crate::work`]): a count that is the same on
    /// every run and machine, about a microsecond each on the machine the
    /// estimates were measured on. Searches sum their inner solves'.
    #[serde(default)]
    pub work: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
}

impl Solution {
    /// A solution with the given status and nothing else known.
    pub fn with_status(status: Status) -> Self {
        Solution {
            status,
            objective: None,
            bound: None,
            x: None,
            nodes: 0,
            iterations: 0,
            work: 0,
            seconds: 0.0,
        }
    }
}
