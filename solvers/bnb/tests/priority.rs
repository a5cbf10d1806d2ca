//! Branching priorities decide which fractional integer is branched on.

use mixcone_api::{Backend, CscMatrix, SolveOptions, StandardForm, Status};
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::ClarabelBackend;

/// Binaries `x, y1..y6` with `2x = 1` (no integral `x`) and
/// `y1 + ... + y6 = 3`: infeasible. The interior-point relaxation puts every
/// binary at 1/2, so branching on `x` proves it at once (the root and its
/// two children), while branching on the `y` first leaves `x` for the
/// leaves of a subtree over the 20 ways to pick three `y`.
fn infeasible_through_x(priority: Vec<i32>) -> StandardForm {
    let n = 7;
    let mut triplets = vec![(0, 0, 2.0)];
    triplets.extend((1..n).map(|j| (1, j, 1.0)));
    StandardForm {
        objective: vec![0.0; n],
        col_lower: vec![0.0; n],
        col_upper: vec![1.0; n],
        integer: vec![true; n],
        rows: CscMatrix::from_triplets(2, n, &triplets).unwrap(),
        row_lower: vec![1.0, 3.0],
        row_upper: vec![1.0, 3.0],
        branch_priority: priority,
        ..Default::default()
    }
}

fn nodes(priority: Vec<i32>) -> u64 {
    let mut bnb = BranchAndBound::new(Box::new(ClarabelBackend::default()));
    bnb.propagation = false; // the rows alone would prove 2x = 1 empty
    let s = bnb
        .solve(&infeasible_through_x(priority), &SolveOptions::default())
        .unwrap();
    assert_eq!(s.status, Status::Infeasible);
    s.nodes
}

#[test]
fn the_highest_priority_fractional_integer_is_branched_on_first() {
    let mut x_first = vec![0; 7];
    x_first[0] = 1;
    assert_eq!(nodes(x_first), 3);
    let mut y_first = vec![1; 7];
    y_first[0] = 0;
    assert!(nodes(y_first) > 3);
}

#[test]
fn a_priority_list_of_the_wrong_length_is_an_error() {
    let bnb = BranchAndBound::new(Box::new(ClarabelBackend::default()));
    let form = infeasible_through_x(vec![0; 3]);
    let err = bnb.solve(&form, &SolveOptions::default()).unwrap_err();
    assert!(err.to_string().contains("branch_priority"), "{err}");
}
