//! Clarabel backend for mixcone: continuous LP and SOCP.
//!
//! Linear rows and column bounds become zero and nonnegative cone rows,
//! second-order cone blocks pass through, and rotated cones are mapped to
//! second-order cones by `(u + v)/sqrt2 >= ||((u - v)/sqrt2, w)||`.
//!
//! Statuses are mapped conservatively: reduced-accuracy answers, stalls and
//! numerical errors become
//! [`Status::NumericalError`](mixcone_api::Status::NumericalError) with whatever point
//! Clarabel had, never `Infeasible` on Clarabel's word. The dual point left by
//! such a run is checked by weak duality over the column box (the safe bounds
//! of Neumaier and Shcherbina): a dual that separates is reported as a proof
//! of infeasibility, and otherwise it gives the reported `bound`, which holds
//! for every feasible point. A dual-infeasibility certificate is
//! reported as `Unbounded` only after a feasibility solve shows the problem has a
//! feasible point; otherwise the problem is infeasible.
//!
//! Repeated solves under changing column bounds (branch-and-bound nodes,
//! subproblems with the integers fixed) go through a [`ClarabelSession`],
//! which keeps one Clarabel solver with its scaling, KKT pattern and
//! symbolic factorisation and updates only the numbers between solves; a
//! single [`Backend::solve`] is a session used once.
//!
//! Deep in a tree most columns can be fixed by the box; such a box is
//! solved by a fresh solver on its free columns alone
//! ([`ClarabelBackend::compress_share`]), whose points are expanded to the
//! full data before any proof is drawn from them.
//!
//! Clarabel's iterative refinement of the KKT solves runs only on a repeat
//! of a run that ended in numerical trouble ([`Refinement::OnTrouble`]):
//! it doubled the cost of every interior-point iteration of the grasp IK
//! relaxations without changing one answer.
//!
//! ```
//! use mixcone_api::{Backend, Sense, SolveOptions, StandardForm, Status};
//! use mixcone_clarabel::ClarabelBackend;
//!
//! // minimise x subject to x >= 2
//! let form = StandardForm {
//!     sense: Sense::Minimize,
//!     objective: vec![1.0],
//!     col_lower: vec![2.0],
//!     col_upper: vec![f64::INFINITY],
//!     integer: vec![false],
//!     ..Default::default()
//! };
//! let sol = ClarabelBackend::default().solve(&form, &SolveOptions::default()).unwrap();
//! assert_eq!(sol.status, Status::Optimal);
//! assert!((sol.objective.unwrap() - 2.0).abs() < 1e-6);
//! ```

#![warn(missing_docs)]

mod certificates;
mod compress;
mod cone_cuts;
mod conic_data;
mod safe_bound;
mod session;
mod status_map;

use mixcone_api::{
    Backend, BackendError, BoundSession, Capabilities, Solution, SolveOptions, StandardForm,
};

pub use session::ClarabelSession;

/// The Clarabel interior-point solver as a mixcone backend.
#[derive(Clone, Debug)]
pub struct ClarabelBackend {
    /// Feasibility, gap and infeasibility tolerance passed to Clarabel (default 1e-8).
    pub tolerance: f64,
    /// Interior-point iteration limit (default 200).
    pub max_iter: u32,
    /// When Clarabel refines each KKT solve iteratively (default
    /// [`Refinement::OnTrouble`]).
    pub refinement: Refinement,
    /// A session's solve whose box leaves at most this share of the columns
    /// free runs a fresh solver on the free columns alone, without the
    /// fixed ones and the rows only they bound (default 0.6; 0 never, 1
    /// always). Above it the persistent solver, whose factorisation pattern
    /// is reused, is cheaper than a fresh solver's ordering. On the grasp
    /// IK at N = 8, whose grid weights outside the open cells are fixed at
    /// most nodes, it shortens branch-and-bound by 1.2 to 2.1 times.
    pub compress_share: f64,
}

/// When Clarabel's iterative refinement of the KKT solves runs.
///
/// Refinement makes each interior-point iteration about twice as expensive
/// (on the grasp IK relaxations it was half the solve time), and a run that
/// ends `Solved` or with an infeasibility certificate has had its residuals
/// checked by Clarabel against the unregularised data either way, so it
/// only matters for runs that would otherwise end in numerical trouble.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Refinement {
    /// Every run refines (Clarabel's own default).
    Always,
    /// A run goes without; one that ends without a proof (numerical trouble,
    /// a stall, the iteration limit, but not the time limit) is repeated
    /// with refinement.
    #[default]
    OnTrouble,
    /// No run refines.
    Never,
}

impl Default for ClarabelBackend {
    fn default() -> Self {
        ClarabelBackend {
            tolerance: 1e-8,
            max_iter: 200,
            refinement: Refinement::default(),
            compress_share: compress::DEFAULT_SHARE,
        }
    }
}

impl ClarabelBackend {
    pub(crate) fn error(&self, message: String) -> BackendError {
        BackendError::Solver {
            backend: self.name().to_string(),
            message,
        }
    }
}

impl Backend for ClarabelBackend {
    fn name(&self) -> &str {
        "clarabel"
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities {
            integer: false,
            soc: true,
            rsoc: true,
            sos: false,
        }
    }

    fn solve(&self, form: &StandardForm, options: &SolveOptions) -> Result<Solution, BackendError> {
        let mut session = self.session(form)?;
        session.solve_within(&form.col_lower, &form.col_upper, options)
    }

    /// Keeps one Clarabel solver across solves: see [`ClarabelSession`].
    fn session<'a>(
        &'a self,
        form: &StandardForm,
    ) -> Result<Box<dyn BoundSession + 'a>, BackendError> {
        form.validate()?;
        self.ensure_supports(form)?;
        Ok(Box::new(ClarabelSession::new(self, form)))
    }
}
