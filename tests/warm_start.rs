//! Warm starts given in a model's own variables: completed through the
//! encoding's auxiliary variables, taken by the backend, dropped when they
//! violate the model.

use mixcone::{backends, Constraint, EncodingOptions, Model, SolveOptions, Status, VarDef};

/// A grid-and-SOS model: minimise the distance to (0.3, 0.7) of a point on a
/// piecewise-linear curve, with an integer.
fn model() -> (Model, Vec<mixcone::Var>) {
    let mut m = Model::new();
    let w = m
        .add_vars(5, VarDef::continuous().bounds(0.0, 1.0))
        .unwrap();
    let k = m.integer(0.0, 3.0).unwrap();
    m.add(
        w.iter()
            .map(|&v| mixcone::LinExpr::from(v))
            .sum::<mixcone::LinExpr>()
            .equals(1.0),
    )
    .unwrap();
    m.add(Constraint::sos2(w.clone(), vec![0.0, 1.0, 2.0, 3.0, 4.0]))
        .unwrap();
    let x: mixcone::LinExpr = w.iter().enumerate().map(|(i, &v)| (v, i as f64)).collect();
    m.add((x.clone() - k).leq(0.5)).unwrap();
    m.minimize(x).unwrap();
    let mut vars = w;
    vars.push(k);
    (m, vars)
}

#[test]
fn a_feasible_start_is_completed_and_an_infeasible_one_is_dropped() {
    let (m, _) = model();
    let e = m.encode(&EncodingOptions::default()).unwrap();
    assert!(e.model.num_vars() > m.num_vars());
    // on segment [1, 2]: completed with the segment's Gray code
    let full = e.complete(&[0.0, 0.5, 0.5, 0.0, 0.0, 2.0]).unwrap();
    assert_eq!(full.len(), e.model.num_vars());
    assert!(e.model.check(&full, 1e-9).unwrap().is_feasible());
    // two non-adjacent weights: no completion
    assert!(e.complete(&[0.5, 0.0, 0.5, 0.0, 0.0, 2.0]).is_none());
    // wrong length, out of bounds
    assert!(e.complete(&[0.0; 3]).is_none());
    assert!(e.complete(&[0.0, 0.0, 0.0, 0.0, 1.0, 9.0]).is_none());
    // the optimum is the same from either start, with every backend that takes it
    for name in ["highs", "bnb", "oa"] {
        let b = backends::by_name(name).unwrap();
        for start in [
            [0.0, 0.0, 0.0, 0.0, 1.0, 3.0],
            [0.5, 0.0, 0.5, 0.0, 0.0, 0.0],
        ] {
            let s = m
                .solve_from(Some(b.as_ref()), &SolveOptions::default(), &start)
                .unwrap();
            assert_eq!(s.status, Status::Optimal, "{name}");
            assert!(
                s.objective.unwrap().abs() < 1e-6,
                "{name}: {:?}",
                s.objective
            );
        }
    }
}
