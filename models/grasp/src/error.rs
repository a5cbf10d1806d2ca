//! Typed errors of the grasp planner, each naming the file or input at fault.

use thiserror::Error;

/// What went wrong, and where.
#[derive(Debug, Error)]
pub enum GraspError {
    /// A file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A mesh file could not be parsed.
    #[error("{path}: {message}")]
    Mesh {
        /// The file.
        path: String,
        /// What is wrong with it.
        message: String,
    },
    /// A gripper file is malformed or inconsistent.
    #[error("gripper {name}: {message}")]
    Gripper {
        /// The gripper's name or file.
        name: String,
        /// What is wrong with it.
        message: String,
    },
    /// A URDF hand or its fingertip file is malformed or inconsistent.
    #[error("{path}: {element}: {message}")]
    Urdf {
        /// The file.
        path: String,
        /// The element at fault (a link, joint, collision or fingertip).
        element: String,
        /// What is wrong with it.
        message: String,
    },
    /// An argument or input value is out of range or inconsistent.
    #[error("{what}: {message}")]
    Input {
        /// Which input.
        what: String,
        /// What is wrong with it.
        message: String,
    },
    /// A solve stopped by one of its own limits (time, nodes) without proof
    /// either way.
    #[error("{what}: ended {} without proof", status.as_str())]
    Limit {
        /// Which problem.
        what: String,
        /// The limit's status.
        status: mixcone::Status,
    },
    /// An optimisation model could not be built on the DSL.
    #[error("{what}: {source}")]
    Model {
        /// Which model.
        what: String,
        /// The DSL's error.
        #[source]
        source: mixcone::ModelError,
    },
    /// An optimisation model could not be encoded for its backend.
    #[error("{what}: {source}")]
    Encode {
        /// Which model.
        what: String,
        /// The encoder's error.
        #[source]
        source: mixcone::EncodeError,
    },
    /// The solver failed on an optimisation model.
    #[error("{what}: {source}")]
    Solve {
        /// Which model.
        what: String,
        /// The solve's error.
        #[source]
        source: mixcone::SolveError,
    },
    /// A solve ended with a status that proves nothing and is no limit
    /// (numerical trouble, an answer that fails the model's check).
    #[error("{what}: ended {} without proof", status.as_str())]
    Unproven {
        /// Which model.
        what: String,
        /// The solve's status.
        status: mixcone::Status,
    },
}

impl GraspError {
    /// The error of building model `what`, for `map_err`.
    pub(crate) fn model(what: &str) -> impl Fn(mixcone::ModelError) -> GraspError + Copy + '_ {
        move |source| GraspError::Model {
            what: what.to_string(),
            source,
        }
    }

    /// The error of solving model `what`, for `map_err`.
    pub(crate) fn solve(what: &str) -> impl Fn(mixcone::SolveError) -> GraspError + Copy + '_ {
        move |source| GraspError::Solve {
            what: what.to_string(),
            source,
        }
    }

    /// Whether the error is a solve that ended without proof either way
    /// (a limit, numerical trouble, a failing backend), rather than bad
    /// input or a malformed model: such a check proves nothing, and the
    /// planner never takes it for infeasible.
    pub fn is_unproven_solve(&self) -> bool {
        matches!(
            self,
            GraspError::Limit { .. } | GraspError::Solve { .. } | GraspError::Unproven { .. }
        )
    }

    pub(crate) fn input(what: impl Into<String>, message: impl Into<String>) -> Self {
        GraspError::Input {
            what: what.into(),
            message: message.into(),
        }
    }
}
