//! # mixcone
//!
//! A mixed-integer conic modelling layer. State a problem symbolically —
//! linear rows, second-order cones (plain and rotated), SOS1/SOS2 sets,
//! indicators and big-M rows, grids of convex weights, piecewise-linear
//! functions — then lower it to a numeric [`StandardForm`] and solve it with a
//! pluggable [`Backend`]. Every backend's answer is checked against the
//! original model ([`Model::check`]) before it is reported.
//!
//! ```
//! use mixcone::{Constraint, Model, Status};
//!
//! // minimise t  subject to  ||(x - 1, y - 2)|| <= t,  x + y >= 4
//! let mut m = Model::new();
//! let x = m.continuous(f64::NEG_INFINITY, f64::INFINITY).unwrap();
//! let y = m.continuous(f64::NEG_INFINITY, f64::INFINITY).unwrap();
//! let t = m.continuous(0.0, f64::INFINITY).unwrap();
//! m.add(Constraint::soc(t, [x - 1.0, y - 2.0])).unwrap();
//! m.add((x + y).geq(4.0)).unwrap();
//! m.minimize(t).unwrap();
//! let sol = m.solve().unwrap();
//! assert_eq!(sol.status, Status::Optimal);
//! assert!((sol.objective.unwrap() - 1.0 / 2f64.sqrt()).abs() < 1e-6);
//! ```
//!
//! Layers: `mixcone-grasp` (models) -> `mixcone` (this crate: the DSL) ->
//! backends under `solvers/`, which see only [`StandardForm`].

#![warn(missing_docs)]

pub mod backends;
pub mod benchmark;
mod check;
mod constraint;
mod encode;
mod error;
mod expr;
mod grid;
pub mod io;
mod lower;
pub mod machine;
mod model;
mod registry;
pub mod schema;
mod solve;
mod start;
mod stats;
mod validate;
mod var;

pub use check::{CheckReport, Place, Violation, ViolationKind};
pub use constraint::{
    BigMRow, Constraint, GridSos2, Indicator, LinearRow, PiecewiseLinear, RotatedCone,
    SecondOrderCone, SosSet,
};
pub use encode::{bits_for, EncodeError, Encoded, EncodingOptions, SosEncoding};
pub use error::{LowerError, ModelError};
pub use expr::LinExpr;
pub use grid::Grid;
pub use lower::Lowered;
pub use model::{ConstraintId, Model};
pub use registry::Registry;
pub use solve::{ModelSolution, SolveError, CHECK_TOLERANCE};
pub use stats::ModelStats;
pub use var::{Var, VarDef, VarKind};

pub use mixcone_api::{
    Backend, BackendError, BoundSession, Capabilities, Sense, Solution, SolveOptions, StandardForm,
    Status,
};
