//! Branch-and-bound for mixed-integer conic programs over any continuous backend.
//!
//! - Node relaxations are solved by the given continuous backend (Clarabel for
//!   SOCP) with the integer columns relaxed and their bounds tightened by
//!   branching, all in one [`BoundSession`](mixcone_api::BoundSession) of it.
//! - Before its relaxation, each node's box goes through bound propagation
//!   over the linear rows: a row that cannot be met proves the node
//!   infeasible, and integers the rows force are fixed
//!   ([`BranchAndBound::propagation`]).
//! - Best-bound node selection, with a depth-first dive after every branching
//!   (into the child the relaxation leans to) for early incumbents.
//! - Branching on pseudo-costs (product rule) once both directions of a
//!   variable have been observed, most-fractional before, weighted up for
//!   variables whose children were cut off (what decides a feasibility
//!   problem, whose objective gives no gains), among the fractional
//!   integers of the highest branching priority
//!   ([`StandardForm::branch_priority`]).
//! - Incumbents are verified against the form (bounds, integrality, rows, cones)
//!   before they are accepted; an integral relaxation point that fails is
//!   polished by a solve with the integers fixed.
//! - A node is pruned only on a proof: an optimal relaxation whose bound cannot
//!   beat the incumbent by the gap, or proven infeasibility. A relaxation that
//!   ends on numerical trouble prunes only by the verified bound its backend
//!   reports with it (Clarabel's safe dual bound); otherwise it is branched on
//!   anyway, a node whose every column is fixed is decided by evaluating its
//!   one point, and any other leaf that stays unresolved keeps its bound and
//!   makes the answer no proof.
//! - Special ordered sets ([`StandardForm::sos`]) are branched on natively,
//!   with no bounds needed on their members: once the integers of a
//!   relaxation point are integral, a set it violates is split where the
//!   cumulative `|x|` of its nonzero members passes half, one child fixing
//!   the members after the split to zero and the other those before it.
//!   Node boxes also go through SOS propagation.
//! - With [`BranchAndBound::single_tree`] the node relaxations are linear
//!   programs over tangent cuts of the cones (single-tree outer
//!   approximation), and conic subproblems are solved only at integral
//!   points outside the cones.
//! - [`SolveOptions::cutoff`] prunes from the start: with nothing better found
//!   the answer is [`mixcone_api::Status::Cutoff`].
//!   [`SolveOptions::solution_limit`] stops after that many improving incumbents.
//!
//! ```
//! use mixcone_api::{Backend, ConeBlock, ConeKind, ConeRows, CscMatrix, Sense, SolveOptions, StandardForm, Status};
//! use mixcone_bnb::BranchAndBound;
//! use mixcone_clarabel::ClarabelBackend;
//!
//! // maximise x + y over integers with x^2 + y^2 <= 2.5^2: (2, 1) or (1, 2) -> 3
//! let form = StandardForm {
//!     sense: Sense::Maximize,
//!     objective: vec![1.0, 1.0],
//!     col_lower: vec![-5.0, -5.0],
//!     col_upper: vec![5.0, 5.0],
//!     integer: vec![true, true],
//!     cones: ConeRows {
//!         matrix: CscMatrix::from_triplets(3, 2, &[(1, 0, 1.0), (2, 1, 1.0)]).unwrap(),
//!         offset: vec![2.5, 0.0, 0.0],
//!         blocks: vec![ConeBlock { kind: ConeKind::SecondOrder, dim: 3 }],
//!     },
//!     ..Default::default()
//! };
//! let bnb = BranchAndBound::new(Box::new(ClarabelBackend::default()));
//! let sol = bnb.solve(&form, &SolveOptions::default()).unwrap();
//! assert_eq!(sol.status, Status::Optimal);
//! assert!((sol.objective.unwrap() - 3.0).abs() < 1e-6);
//! ```

#![warn(missing_docs)]

mod branching;
mod search;

use mixcone_api::{
    Backend, BackendError, Capabilities, OuterRelaxation, Solution, SolveOptions, StandardForm,
};

/// Branch-and-bound over a continuous backend.
pub struct BranchAndBound {
    /// The conic relaxations: of every node, or with [`Self::outer`] of the
    /// conic subproblems at integral nodes and of the polishes.
    relaxation: Box<dyn Backend>,
    /// Single-tree outer approximation: the linear programs that relax the
    /// node relaxations.
    outer: Option<Box<dyn OuterRelaxation>>,
    /// A value within this of an integer counts as integral (default 1e-6).
    pub integrality_tolerance: f64,
    /// Largest violation, relative to the size of the point, an incumbent may have (default 1e-6).
    pub feasibility_tolerance: f64,
    /// A known feasible point to start from (verified before use), tried
    /// with `SolveOptions::start` when both are given.
    pub warm_start: Option<Vec<f64>>,
    /// Bound propagation over the linear rows at every node before its
    /// relaxation (default true): proves some nodes infeasible without a
    /// solve and fixes the integers the rows force.
    pub propagation: bool,
    /// Probing at the root (default true): each binary is fixed both ways
    /// and propagated; a side proven empty fixes it the other way, and in a
    /// feasibility problem (zero objective) whose form states no branching
    /// priorities, the number of columns a binary's probes fix becomes its
    /// priority (which finds again the ranking of the logarithmic
    /// encodings' bits in a CBF or MPS file).
    pub probing: bool,
    /// Strong branching at a node solves both children of up to this many
    /// fractional candidates whose pseudo-costs have not yet seen both
    /// directions (default 0, off; 8 in [`BranchAndBound::single_tree`],
    /// whose warm linear programs make it cheap).
    pub strong_branching: usize,
    /// In single-tree outer approximation, the infeasibility certificate of
    /// each infeasible conic subproblem enters the linear programs as
    /// conic-certificate cuts (Coey, Lubin and Vielma 2020; default true):
    /// a row per cone that, with the form's linear rows, refutes the
    /// subproblem's integers in every later node
    /// ([`mixcone_api::BoundSession::certificate_cuts`]). Without them the
    /// linear program may return to that assignment until tangent cuts at
    /// its points close it.
    pub certificate_cuts: bool,
}

impl BranchAndBound {
    /// Branch-and-bound whose node relaxations `relaxation` solves.
    pub fn new(relaxation: Box<dyn Backend>) -> Self {
        BranchAndBound {
            relaxation,
            outer: None,
            integrality_tolerance: 1e-6,
            feasibility_tolerance: 1e-6,
            warm_start: None,
            propagation: true,
            probing: true,
            strong_branching: 0,
            certificate_cuts: true,
        }
    }

    /// Single-tree outer approximation (LP/NLP-based branch-and-bound,
    /// Quesada and Grossmann 1992; Bonmin's B-Hyb without its NLP nodes):
    /// one tree whose node relaxations are the linear programs of `outer`
    /// (tangent cuts of the cones, separated at every node and kept), with
    /// the conic subproblem of `conic` solved only at nodes whose point is
    /// integral but outside the cones. Its optimum gives tangent cuts and
    /// an incumbent; the node is then solved again over the new cuts (or
    /// split, after a few such rounds). A node whose integers are all
    /// fixed is decided by its conic subproblem. Strong branching starts
    /// the pseudo-costs ([`BranchAndBound::strong_branching`] 8): on the
    /// CBLIB set it took sssd-weak-15-4 from over 30 s to 25 s and changed
    /// the others by little.
    ///
    /// ```
    /// use mixcone_api::{Backend, ConeBlock, ConeKind, ConeRows, CscMatrix, Sense, SolveOptions,
    ///     StandardForm, Status};
    /// use mixcone_bnb::BranchAndBound;
    /// use mixcone_clarabel::ClarabelBackend;
    /// use mixcone_highs::HighsBackend;
    /// use mixcone_oa::TangentCuts;
    ///
    /// // maximise x + y over integers with x^2 + y^2 <= 2.5^2 -> 3
    /// let form = StandardForm {
    ///     sense: Sense::Maximize,
    ///     objective: vec![1.0, 1.0],
    ///     col_lower: vec![-5.0, -5.0],
    ///     col_upper: vec![5.0, 5.0],
    ///     integer: vec![true, true],
    ///     cones: ConeRows {
    ///         matrix: CscMatrix::from_triplets(3, 2, &[(1, 0, 1.0), (2, 1, 1.0)]).unwrap(),
    ///         offset: vec![2.5, 0.0, 0.0],
    ///         blocks: vec![ConeBlock { kind: ConeKind::SecondOrder, dim: 3 }],
    ///     },
    ///     ..Default::default()
    /// };
    /// let tree = BranchAndBound::single_tree(
    ///     Box::new(TangentCuts::new(Box::new(HighsBackend::default()))),
    ///     Box::new(ClarabelBackend::default()),
    /// );
    /// assert_eq!(tree.name(), "oa_tree");
    /// let sol = tree.solve(&form, &SolveOptions::default()).unwrap();
    /// assert_eq!(sol.status, Status::Optimal);
    /// assert!((sol.objective.unwrap() - 3.0).abs() < 1e-6);
    /// ```
    pub fn single_tree(outer: Box<dyn OuterRelaxation>, conic: Box<dyn Backend>) -> Self {
        BranchAndBound {
            outer: Some(outer),
            strong_branching: 8,
            ..BranchAndBound::new(conic)
        }
    }

    /// Sets the warm-start incumbent.
    pub fn with_warm_start(mut self, x: Vec<f64>) -> Self {
        self.warm_start = Some(x);
        self
    }
}

impl Backend for BranchAndBound {
    fn name(&self) -> &str {
        if self.outer.is_some() {
            "oa_tree"
        } else {
            "bnb"
        }
    }

    fn capabilities(&self) -> Capabilities {
        let inner = self.relaxation.capabilities();
        Capabilities {
            integer: true,
            soc: inner.soc,
            rsoc: inner.rsoc,
            sos: true,
        }
    }

    fn solve(&self, form: &StandardForm, options: &SolveOptions) -> Result<Solution, BackendError> {
        form.validate()?;
        self.ensure_supports(form)?;
        search::Search::new(self, form, options)?.run()
    }
}
