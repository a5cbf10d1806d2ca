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
    /// An optimisation problem built on the DSL failed or ended without proof.
    #[error("{what}: {message}")]
    Solve {
        /// Which problem.
        what: String,
        /// What the solver reported.
        message: String,
    },
}

impl GraspError {
    pub(crate) fn input(what: impl Into<String>, message: impl Into<String>) -> Self {
        GraspError::Input {
            what: what.into(),
            message: message.into(),
        }
    }
}
