//! A node is pruned only on a proof: relaxation answers that the form
//! refutes never end a branch.

use mixcone_api::{
    Backend, BackendError, Capabilities, CscMatrix, Sense, Solution, SolveOptions, StandardForm,
    Status,
};
use mixcone_bnb::BranchAndBound;

/// Minimises `x` over the box with the row `x >= 2`, exactly, except on
/// the root box `[0, 3]`, where it claims the integral point `x = 0`
/// (which breaks the row).
struct WrongAtTheRoot;

impl Backend for WrongAtTheRoot {
    fn name(&self) -> &str {
        "wrong-at-the-root"
    }

    fn capabilities(&self) -> Capabilities {
        Capabilities::default()
    }

    fn solve(&self, form: &StandardForm, _: &SolveOptions) -> Result<Solution, BackendError> {
        let (lower, upper) = (form.col_lower[0], form.col_upper[0]);
        let x = if (lower, upper) == (0.0, 3.0) {
            0.0
        } else if upper < 2.0 || lower > upper {
            return Ok(Solution::with_status(Status::Infeasible));
        } else {
            lower.max(2.0)
        };
        let mut s = Solution::with_status(Status::Optimal);
        s.objective = Some(x);
        s.x = Some(vec![x]);
        Ok(s)
    }
}

fn at_least_two() -> StandardForm {
    StandardForm {
        sense: Sense::Minimize,
        objective: vec![1.0],
        col_lower: vec![0.0],
        col_upper: vec![3.0],
        integer: vec![true],
        rows: CscMatrix::from_triplets(1, 1, &[(0, 0, 1.0)]).unwrap(),
        row_lower: vec![2.0],
        row_upper: vec![f64::INFINITY],
        ..Default::default()
    }
}

/// The root's integral point fails the form's check and its polish (the
/// box with `x = 0` is infeasible); the search must go on below it, not
/// drop it and answer `infeasible`.
#[test]
fn a_refuted_integral_point_is_branched_on() {
    let mut bnb = BranchAndBound::new(Box::new(WrongAtTheRoot));
    bnb.propagation = false; // the rows alone would fix x >= 2 at the root
    let s = bnb
        .solve(&at_least_two(), &SolveOptions::default())
        .unwrap();
    assert_eq!(s.status, Status::Optimal, "{s:?}");
    assert_eq!(s.objective, Some(2.0));
}

/// With every integer fixed and the point refuted, the node stays
/// unresolved: the answer is no proof of anything.
#[test]
fn a_refuted_point_with_every_integer_fixed_is_no_proof() {
    let mut form = at_least_two();
    form.col_upper[0] = 0.0;
    form.col_lower[0] = 0.0;
    // the wrong answer now comes for the box [0, 0]
    struct WrongEverywhere;
    impl Backend for WrongEverywhere {
        fn name(&self) -> &str {
            "wrong-everywhere"
        }
        fn capabilities(&self) -> Capabilities {
            Capabilities::default()
        }
        fn solve(&self, _: &StandardForm, _: &SolveOptions) -> Result<Solution, BackendError> {
            let mut s = Solution::with_status(Status::Optimal);
            s.objective = Some(0.0);
            s.x = Some(vec![0.0]);
            Ok(s)
        }
    }
    let mut bnb = BranchAndBound::new(Box::new(WrongEverywhere));
    bnb.propagation = false;
    let s = bnb.solve(&form, &SolveOptions::default()).unwrap();
    assert_ne!(s.status, Status::Infeasible, "{s:?}");
    assert_ne!(s.status, Status::Optimal, "{s:?}");
}
