//! The backends this crate ships, by name, each in its default
//! configuration. Each needs its Cargo feature: `clarabel` (Clarabel, and
//! branch-and-bound over it), `highs` (HiGHS; outer approximation when
//! `clarabel` is on too), `good_lp`; all are on by default.

use mixcone_api::Backend;
#[cfg(all(feature = "highs", feature = "clarabel"))]
use mixcone_api::{Race, Racer};
#[cfg(feature = "clarabel")]
use mixcone_bnb::BranchAndBound;
#[cfg(feature = "clarabel")]
use mixcone_clarabel::ClarabelBackend;
#[cfg(all(feature = "highs", feature = "clarabel"))]
use mixcone_clarabel::Refinement;
#[cfg(feature = "good_lp")]
use mixcone_good_lp::GoodLpBackend;
#[cfg(feature = "highs")]
use mixcone_highs::HighsBackend;
#[cfg(all(feature = "highs", feature = "clarabel"))]
use mixcone_oa::{OuterApproximation, TangentCuts};

/// The names [`by_name`] knows in this build (all seven with the default
/// features).
pub const NAMES: &[&str] = &[
    #[cfg(feature = "clarabel")]
    "clarabel",
    #[cfg(feature = "highs")]
    "highs",
    #[cfg(feature = "good_lp")]
    "good_lp",
    #[cfg(feature = "clarabel")]
    "bnb",
    #[cfg(all(feature = "highs", feature = "clarabel"))]
    "oa",
    #[cfg(all(feature = "highs", feature = "clarabel"))]
    "oa_tree",
    #[cfg(all(feature = "highs", feature = "clarabel"))]
    "race",
];

/// Clarabel for LP and SOCP.
#[cfg(feature = "clarabel")]
pub fn clarabel() -> Box<dyn Backend> {
    Box::new(ClarabelBackend::default())
}

/// HiGHS for LP and MILP.
#[cfg(feature = "highs")]
pub fn highs() -> Box<dyn Backend> {
    Box::new(HighsBackend::default())
}
/// Branch-and-bound over Clarabel relaxations (MISOCP), refined only on
/// numerical trouble ([`mixcone_clarabel::Refinement::OnTrouble`],
/// Clarabel's default here).
#[cfg(feature = "clarabel")]
pub fn branch_and_bound() -> Box<dyn Backend> {
    Box::new(BranchAndBound::new(clarabel()))
}

/// Outer approximation: a HiGHS master and Clarabel subproblems (MISOCP);
/// forms with special ordered sets get branch-and-bound over HiGHS as
/// their master, which branches on the sets natively.
///
/// The subproblems refine every KKT solve ([`Refinement::Always`]): the
/// cuts are taken at their optima, and on sssd-weak-15-4 the cuts from
/// unrefined optima led the master through 33,000 nodes in 14 s against
/// 18,600 in 9 s.
#[cfg(all(feature = "highs", feature = "clarabel"))]
pub fn outer_approximation() -> Box<dyn Backend> {
    let subproblems = ClarabelBackend {
        refinement: Refinement::Always,
        ..ClarabelBackend::default()
    };
    let sos_master = BranchAndBound::new(highs());
    Box::new(
        OuterApproximation::new(highs(), Box::new(subproblems))
            .with_sos_master(Box::new(sos_master)),
    )
}

/// Single-tree outer approximation: one branch-and-bound tree over HiGHS
/// linear programs (warm dual simplex; tangent cuts of the disaggregated
/// cones added as rows at every node) with Clarabel's conic subproblems at
/// the integral points outside the cones
/// ([`BranchAndBound::single_tree`]).
#[cfg(all(feature = "highs", feature = "clarabel"))]
pub fn single_tree_outer_approximation() -> Box<dyn Backend> {
    Box::new(BranchAndBound::single_tree(
        Box::new(TangentCuts::new(highs())),
        clarabel(),
    ))
}

/// Branch-and-bound over Clarabel and the single tree over HiGHS, raced on
/// two threads ([`mixcone_api::Race`]): the proof that takes the less work
/// wins, work being each solver's iterations weighted by the sizes of the
/// systems they solve (`mixcone_api::work`), so the answer is the same on
/// every run and machine. The two are heavy-tailed on different models.
#[cfg(all(feature = "highs", feature = "clarabel"))]
pub fn race() -> Box<dyn Backend> {
    Box::new(Race::new(
        "race",
        vec![
            Racer {
                make: branch_and_bound,
            },
            Racer {
                make: single_tree_outer_approximation,
            },
        ],
    ))
}

/// A backend by name (one of [`NAMES`]).
///
/// ```
/// # #[cfg(all(feature = "highs", feature = "clarabel"))] {
/// let oa = mixcone::backends::by_name("oa").unwrap();
/// assert_eq!(oa.name(), "oa");
/// assert!(mixcone::backends::by_name("cplex").is_none());
/// # }
/// ```
// a build without backend features has only the `_` arm
#[allow(unreachable_code)]
pub fn by_name(name: &str) -> Option<Box<dyn Backend>> {
    Some(match name {
        #[cfg(feature = "clarabel")]
        "clarabel" => clarabel(),
        #[cfg(feature = "highs")]
        "highs" => highs(),
        #[cfg(feature = "good_lp")]
        "good_lp" => Box::new(GoodLpBackend::default()),
        #[cfg(feature = "clarabel")]
        "bnb" => branch_and_bound(),
        #[cfg(all(feature = "highs", feature = "clarabel"))]
        "oa" => outer_approximation(),
        #[cfg(all(feature = "highs", feature = "clarabel"))]
        "oa_tree" => single_tree_outer_approximation(),
        #[cfg(all(feature = "highs", feature = "clarabel"))]
        "race" => race(),
        _ => return None,
    })
}

/// The backend for the linear programs of bound tightening: HiGHS, else
/// Clarabel; `None` in a build with neither.
pub(crate) fn linear_programs() -> Option<Box<dyn Backend>> {
    #[cfg(feature = "highs")]
    return Some(highs());
    #[cfg(all(not(feature = "highs"), feature = "clarabel"))]
    return Some(clarabel());
    #[cfg(not(any(feature = "highs", feature = "clarabel")))]
    return None;
}
