//! The inverse kinematics of a grasp: the MICP of Liu et al. (Eqs. 1-8,
//! [`model`]) and of Dai et al. ([`dai`]), the targets fingers must reach
//! ([`target`]), the lazy collision rows of Eqs. 9-10 ([`collision_rows`]),
//! the exact local solve ([`local`]), the pipeline that runs them
//! ([`pipeline`]) with its verdicts ([`outcome`]) and the acceptance rule of every reported configuration
//! ([`verify`]).

pub mod collision_rows;
pub mod dai;
pub mod local;
pub mod model;
pub mod outcome;
pub mod pipeline;
mod rows;
pub mod target;
pub mod verify;
