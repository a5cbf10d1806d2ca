//! The numeric interface between mixcone's symbolic layer and its solver backends.
//!
//! Backends see only numbers: a [`StandardForm`] (sparse rows with lower and upper
//! bounds, cone blocks of affine rows, column bounds, integrality and a linear
//! objective) goes in, a [`Solution`] comes out. Nothing here knows about
//! variables' names or symbolic constraints.
//!
//! ```
//! use mixcone_api::{CscMatrix, StandardForm, Sense};
//!
//! // minimise x0 + x1 subject to x0 + 2 x1 >= 1, x >= 0
//! let a = CscMatrix::from_triplets(1, 2, &[(0, 0, 1.0), (0, 1, 2.0)]).unwrap();
//! let form = StandardForm {
//!     sense: Sense::Minimize,
//!     objective: vec![1.0, 1.0],
//!     objective_constant: 0.0,
//!     col_lower: vec![0.0, 0.0],
//!     col_upper: vec![f64::INFINITY; 2],
//!     integer: vec![false, false],
//!     rows: a,
//!     row_lower: vec![1.0],
//!     row_upper: vec![f64::INFINITY],
//!     cones: Default::default(),
//!     sos: Vec::new(),
//!     branch_priority: Vec::new(),
//! };
//! assert!(form.validate().is_ok());
//! assert_eq!(form.num_cols(), 2);
//! ```

#![warn(missing_docs)]

mod backend;
mod cones;
mod csc;
mod form;
mod outer;
mod progress;
mod propagate;
mod race;
mod session;
mod solution;
mod sos;
pub mod work;

pub use backend::{Backend, BackendError, Capabilities, Pace, SolveOptions};
pub use cones::{ConeBlock, ConeKind, ConeRows};
pub use csc::{CscError, CscMatrix};
pub use form::{FormError, Sense, StandardForm};
pub use outer::{LinearRow, OuterRelaxation, OuterSession, OuterSolution, RowSession};
pub use progress::progress_line;
pub use propagate::BoundPropagator;
pub use race::{Race, Racer};
pub use session::{empty_box, BoundSession, FreshSolves};
pub use solution::{Solution, Status};
pub use sos::{window_excess, SosKind, SosSet, SosSplit};
