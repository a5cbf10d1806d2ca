//! What an IK check proved, as one verdict: a configuration and how it was
//! found, a refutation and what proved it, or nothing either way and why.
//! Only [`IkVerdict::Infeasible`] is ever taken for infeasible.

use std::fmt;
use std::sync::Arc;

use crate::error::GraspError;
use crate::ik::model::IkAnswer;

/// How a configuration was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Found {
    /// The local exact solve, before any MICP.
    Local,
    /// The local solve from an MICP answer's configuration: exact.
    Polished,
    /// An MICP answer free of collisions, reconstructed from the grid:
    /// within the grid's resolution of the exact constraints.
    Micp,
    /// The first MICP answer, its collisions not looked at
    /// ([`crate::ik::pipeline::IkRequest::refute_only`]): it proves only
    /// that the MICP without collision rows, a relaxation, is feasible.
    Relaxation,
}

/// What proved the targets out of reach.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refutation {
    /// The MICP (or, with collision rows, the MICP of the collision loop)
    /// is infeasible.
    Micp,
    /// The gripper's pairwise reach refuses the samples
    /// ([`crate::reach::pair`]).
    PairReach,
    /// The joint reach of all fingertips refuses the targets
    /// ([`crate::reach::joint`]).
    JointReach,
    /// The pose reach of all fingertips refuses the targets
    /// ([`crate::reach::pose`]).
    PoseReach,
}

/// Why a check proved nothing either way.
#[derive(Clone, Debug)]
pub enum Unresolved {
    /// An MICP solve ended without proof (a time or node limit, numerical
    /// trouble, a failing backend).
    Solve(Arc<GraspError>),
    /// The call's time budget ran out before the next MICP solve.
    Budget {
        /// The budget in seconds.
        seconds: f64,
    },
    /// The plan's time limit had passed when the check was due.
    PlanTimeLimit,
    /// The collision rows left the MICP's answer where it was: its links,
    /// interpolated over the grid, are apart where the exact ones collide,
    /// and even rows asking for the depth plus the model's error there
    /// did not move it.
    Stalled,
    /// The collision loop reached its cap of MICP solves still colliding.
    CollisionCap {
        /// The cap ([`crate::ik::pipeline::IkRequest::max_solves`]).
        solves: usize,
    },
}

impl Unresolved {
    /// Whether the last MICP solve stopped at its node limit (which, unlike
    /// a time limit, ends the same way on every run).
    pub fn at_node_limit(&self) -> bool {
        matches!(self, Unresolved::Solve(e) if matches!(
            **e,
            GraspError::Limit {
                status: mixcone::Status::NodeLimit,
                ..
            }
        ))
    }
}

impl fmt::Display for Unresolved {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unresolved::Solve(e) => write!(f, "{e}"),
            Unresolved::Budget { seconds } => write!(f, "out of its {seconds} s budget"),
            Unresolved::PlanTimeLimit => write!(f, "the plan's time limit"),
            Unresolved::Stalled => write!(
                f,
                "the collision rows leave the MICP's answer unchanged \
                 (its interpolated links are apart where the exact ones collide)"
            ),
            Unresolved::CollisionCap { solves } => {
                write!(f, "still colliding after {solves} MICP solves")
            }
        }
    }
}

/// What an IK check proved.
#[derive(Clone, Debug)]
pub enum IkVerdict {
    /// A configuration that reaches the targets.
    Feasible {
        /// The configuration and its residuals.
        answer: IkAnswer,
        /// How it was found.
        by: Found,
    },
    /// No configuration reaches the targets.
    Infeasible {
        /// What proved it.
        by: Refutation,
    },
    /// Nothing either way: never taken for infeasible.
    Unresolved {
        /// Why.
        why: Unresolved,
    },
}

/// What one IK check proved, with what it did.
#[derive(Clone, Debug)]
pub struct IkOutcome {
    /// The verdict.
    pub verdict: IkVerdict,
    /// MICP solves.
    pub micp_solves: usize,
    /// Collisions turned into rows.
    pub collisions_added: usize,
    /// Binaries of the last MICP once encoded (SOS2 grids and collision SOS1s).
    pub binaries: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Of which in MICP solves.
    pub micp_seconds: f64,
    /// Of which in the first MICP solve, before any collision row: the
    /// rest of `seconds` after the local solve is the collision loop's.
    pub first_micp_seconds: f64,
    /// The bodies that collided in the last MICP answer, when the check
    /// ends without a configuration (`f1_proximal / f2_proximal`, or a link
    /// and `object part K`); empty otherwise.
    pub colliding: Vec<String>,
}

impl IkOutcome {
    /// A verdict reached before any solve (a reach test's refutation, the
    /// plan's time limit).
    pub fn without_solve(verdict: IkVerdict) -> IkOutcome {
        IkOutcome {
            verdict,
            micp_solves: 0,
            collisions_added: 0,
            binaries: 0,
            seconds: 0.0,
            micp_seconds: 0.0,
            first_micp_seconds: 0.0,
            colliding: Vec::new(),
        }
    }

    /// Feasibility as far as it is proven: `Some(true)` with an answer,
    /// `Some(false)` proven infeasible, `None` unresolved.
    pub fn feasible(&self) -> Option<bool> {
        match self.verdict {
            IkVerdict::Feasible { .. } => Some(true),
            IkVerdict::Infeasible { .. } => Some(false),
            IkVerdict::Unresolved { .. } => None,
        }
    }

    /// The configuration, when one was found.
    pub fn answer(&self) -> Option<&IkAnswer> {
        match &self.verdict {
            IkVerdict::Feasible { answer, .. } => Some(answer),
            _ => None,
        }
    }

    /// The configuration, when one was found, by value.
    pub fn into_answer(self) -> Option<IkAnswer> {
        match self.verdict {
            IkVerdict::Feasible { answer, .. } => Some(answer),
            _ => None,
        }
    }

    /// Whether the answer meets the exact constraints (found or polished by
    /// the local solve), rather than the MICP's grid reconstruction.
    pub fn exact(&self) -> bool {
        matches!(
            self.verdict,
            IkVerdict::Feasible {
                by: Found::Local | Found::Polished,
                ..
            }
        )
    }

    /// Whether the local solve settled the check before any MICP.
    pub fn local_hit(&self) -> bool {
        matches!(
            self.verdict,
            IkVerdict::Feasible {
                by: Found::Local,
                ..
            }
        )
    }

    /// Why nothing was proven, when nothing was.
    pub fn unresolved(&self) -> Option<&Unresolved> {
        match &self.verdict {
            IkVerdict::Unresolved { why } => Some(why),
            _ => None,
        }
    }

    /// Whether the joint or the pose reach of all fingertips refused the
    /// targets before any solve.
    pub fn joint_refused(&self) -> bool {
        matches!(
            self.verdict,
            IkVerdict::Infeasible {
                by: Refutation::JointReach | Refutation::PoseReach
            }
        )
    }
}
