//! Conservative mapping of Clarabel's termination statuses.

use clarabel::solver::SolverStatus;
use mixcone_api::Status;

/// What one Clarabel run proved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// Solved to full accuracy.
    Solved,
    /// A primal infeasibility certificate at full accuracy.
    PrimalInfeasible,
    /// A dual infeasibility certificate at full accuracy.
    DualInfeasible,
    /// Anything that is not a proof, with the status to report.
    Inaccurate(Status),
}

pub(crate) fn map_status(status: SolverStatus) -> Outcome {
    match status {
        SolverStatus::Solved => Outcome::Solved,
        SolverStatus::PrimalInfeasible => Outcome::PrimalInfeasible,
        SolverStatus::DualInfeasible => Outcome::DualInfeasible,
        SolverStatus::MaxTime => Outcome::Inaccurate(Status::TimeLimit),
        SolverStatus::MaxIterations => Outcome::Inaccurate(Status::NodeLimit),
        // AlmostSolved, Almost*Infeasible, NumericalError, InsufficientProgress,
        // CallbackTerminated, Unsolved: none of them is a proof.
        _ => Outcome::Inaccurate(Status::NumericalError),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduced_accuracy_is_never_a_proof() {
        for s in [
            SolverStatus::AlmostSolved,
            SolverStatus::AlmostPrimalInfeasible,
            SolverStatus::AlmostDualInfeasible,
            SolverStatus::InsufficientProgress,
            SolverStatus::NumericalError,
        ] {
            assert_eq!(map_status(s), Outcome::Inaccurate(Status::NumericalError));
        }
        assert_eq!(
            map_status(SolverStatus::MaxTime),
            Outcome::Inaccurate(Status::TimeLimit)
        );
    }
}
