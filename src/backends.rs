//! The backends this crate ships, by name, each in its default configuration.

use mixcone_api::Backend;
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::ClarabelBackend;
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

/// Branch-and-bound over Clarabel relaxations (MISOCP).
pub fn branch_and_bound() -> Box<dyn Backend> {
    Box::new(BranchAndBound::new(clarabel()))
}

/// Outer approximation: a HiGHS master and Clarabel subproblems (MISOCP).
pub fn outer_approximation() -> Box<dyn Backend> {
    Box::new(OuterApproximation::new(highs(), clarabel()))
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
