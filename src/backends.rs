//! The backends this crate ships, by name, each in its default configuration.

use mixcone_api::Backend;
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::{ClarabelBackend, Refinement};
use mixcone_good_lp::GoodLpBackend;
use mixcone_highs::HighsBackend;
use mixcone_oa::OuterApproximation;

/// The names [`by_name`] knows.
pub const NAMES: [&str; 5] = ["clarabel", "highs", "good_lp", "bnb", "oa"];

/// Clarabel for LP and SOCP.
pub fn clarabel() -> Box<dyn Backend> {
    Box::new(ClarabelBackend::default())
}

/// HiGHS for LP and MILP.
pub fn highs() -> Box<dyn Backend> {
    Box::new(HighsBackend::default())
}

/// Branch-and-bound over Clarabel relaxations (MISOCP), refined only on
/// numerical trouble ([`Refinement::OnTrouble`], Clarabel's default here).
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

/// A backend by name (one of [`NAMES`]).
///
/// ```
/// let oa = mixcone::backends::by_name("oa").unwrap();
/// assert_eq!(oa.name(), "oa");
/// assert!(mixcone::backends::by_name("cplex").is_none());
/// ```
pub fn by_name(name: &str) -> Option<Box<dyn Backend>> {
    Some(match name {
        "clarabel" => clarabel(),
        "highs" => highs(),
        "good_lp" => Box::new(GoodLpBackend::default()),
        "bnb" => branch_and_bound(),
        "oa" => outer_approximation(),
        _ => return None,
    })
}
