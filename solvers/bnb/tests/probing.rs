//! Probing at the root: what it proves is a proof, and it changes no answer.

use mixcone_api::{Backend, CscMatrix, SolveOptions, StandardForm, Status};
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::ClarabelBackend;

/// `y + z = 1` and `y = z` over binaries: bound propagation alone fixes
/// nothing, while each value of `z` empties the box, which probing sees
/// before any relaxation.
fn empty_both_ways() -> StandardForm {
    StandardForm {
        objective: vec![1.0, 0.0],
        col_lower: vec![0.0, 0.0],
        col_upper: vec![1.0, 1.0],
        integer: vec![true, true],
        rows: CscMatrix::from_triplets(
            2,
            2,
            &[(0, 0, 1.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, -1.0)],
        )
        .unwrap(),
        row_lower: vec![1.0, 0.0],
        row_upper: vec![1.0, 0.0],
        ..Default::default()
    }
}

#[test]
fn a_binary_empty_both_ways_proves_infeasibility_without_a_node() {
    let bnb = BranchAndBound::new(Box::new(ClarabelBackend::default()));
    let s = bnb
        .solve(&empty_both_ways(), &SolveOptions::default())
        .unwrap();
    assert_eq!(s.status, Status::Infeasible);
    assert_eq!(s.nodes, 0);
}

#[test]
fn without_probing_the_tree_proves_it() {
    let mut bnb = BranchAndBound::new(Box::new(ClarabelBackend::default()));
    bnb.probing = false;
    let s = bnb
        .solve(&empty_both_ways(), &SolveOptions::default())
        .unwrap();
    assert_eq!(s.status, Status::Infeasible);
    assert!(s.nodes > 0);
}

/// A knapsack with indicator links: `min -sum v_i x_i` with
/// `sum w_i x_i <= 10`, `x_i <= z_i`, `z_1 + z_2 <= 1`, z binary, x in
/// `[0, 1]`: with item 2 rather than 1 the greedy fill by `v/w` takes items
/// 3, 2 and 4 whole, -13 (item 1 instead gives -12.8).
fn linked_knapsack() -> StandardForm {
    let (v, w) = ([5.0, 4.0, 3.0, 6.0], [4.0, 3.0, 2.0, 5.0]);
    let mut triplets: Vec<(usize, usize, f64)> = (0..4).map(|i| (0, i, w[i])).collect();
    for i in 0..4 {
        triplets.extend([(1 + i, i, 1.0), (1 + i, 4 + i, -1.0)]);
    }
    triplets.extend([(5, 4, 1.0), (5, 5, 1.0)]);
    let mut objective: Vec<f64> = v.iter().map(|v| -v).collect();
    objective.extend([0.0; 4]);
    StandardForm {
        objective,
        col_lower: vec![0.0; 8],
        col_upper: vec![1.0; 8],
        integer: (0..8).map(|j| j >= 4).collect(),
        rows: CscMatrix::from_triplets(6, 8, &triplets).unwrap(),
        row_lower: vec![f64::NEG_INFINITY; 6],
        row_upper: vec![10.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        ..Default::default()
    }
}

#[test]
fn probing_changes_no_optimum() {
    let form = linked_knapsack();
    let mut values = Vec::new();
    for probing in [true, false] {
        let mut bnb = BranchAndBound::new(Box::new(ClarabelBackend::default()));
        bnb.probing = probing;
        let s = bnb.solve(&form, &SolveOptions::default()).unwrap();
        assert_eq!(s.status, Status::Optimal);
        values.push(s.objective.unwrap());
    }
    assert!(values.iter().all(|v| (v + 13.0).abs() < 1e-6), "{values:?}");
}
