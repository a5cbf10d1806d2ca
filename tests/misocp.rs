//! Mixed-integer conic models: small ones with hand-derived answers, and the
//! CBLIB instances of ../shared/instances/cblib against their reference optima.

use std::path::PathBuf;

use mixcone::io::read_model;
use mixcone::{Constraint, Model, SolveOptions, Status};
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::ClarabelBackend;

fn bnb() -> BranchAndBound {
    BranchAndBound::new(Box::new(ClarabelBackend::default()))
}

#[test]
fn integer_point_in_a_disc() {
    // max 3x + 2y, x, y integer, ||(x, y)|| <= 3.2 -> (3, 1): 11 (||.|| = 3.16)
    let mut m = Model::new();
    let x = m.integer(-10.0, 10.0).unwrap();
    let y = m.integer(-10.0, 10.0).unwrap();
    m.add(Constraint::soc(3.2, [x.into(), y.into()])).unwrap();
    m.maximize(3.0 * x + 2.0 * y).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Optimal);
    assert_eq!(s.backend, "bnb");
    assert!(
        (s.objective.unwrap() - 11.0).abs() < 1e-6,
        "{:?}",
        s.objective
    );
    assert_eq!(
        (s.value(x).unwrap().round(), s.value(y).unwrap().round()),
        (3.0, 1.0)
    );
    assert!(s.bound.unwrap() >= s.objective.unwrap() - 1e-6);
}

/// An integer strictly inside (0.2, 0.8): a cone-bounded interval with no integer.
fn no_integer_in_interval() -> Model {
    let mut m = Model::new();
    let x = m.integer(-5.0, 5.0).unwrap();
    let t = m.continuous(0.0, 10.0).unwrap();
    m.add(Constraint::soc(t, [x - 0.5])).unwrap();
    m.add(t.leq(0.3)).unwrap();
    m.minimize(x).unwrap();
    m
}

#[test]
fn infeasible_misocp_is_proven_by_both_algorithms() {
    let m = no_integer_in_interval();
    assert_eq!(m.solve().unwrap().status, Status::Infeasible);
    assert_eq!(
        m.solve_with(&oa(), &SolveOptions::default())
            .unwrap()
            .status,
        Status::Infeasible
    );
}

#[test]
fn node_limit_reports_incumbent_and_bound() {
    let m = read_model(instance("estein5_A.cbf")).unwrap();
    let opts = SolveOptions {
        node_limit: Some(5),
        ..Default::default()
    };
    let s = m.solve_with(&bnb(), &opts).unwrap();
    assert_eq!(s.status, Status::NodeLimit);
    assert!(s.nodes <= 5);
    let bound = s.bound.expect("a bound at any stop");
    assert!(bound <= 1.04537249 + 1e-6);
    if let Some(obj) = s.objective {
        assert!(obj >= 1.04537249 - 1e-6 && s.check.is_feasible());
    }
}

#[test]
fn warm_start_is_verified_and_used() {
    let mut m = Model::new();
    let x = m.integer(0.0, 10.0).unwrap();
    m.add(Constraint::soc(4.5, [x.into()])).unwrap();
    m.maximize(x).unwrap();
    let low = m.lower().unwrap();
    // a feasible warm start (x = 3) and an infeasible one (x = 7) are both harmless
    for start in [3.0, 7.0] {
        let s = mixcone::Backend::solve(
            &bnb().with_warm_start(vec![start]),
            &low.form,
            &SolveOptions::default(),
        )
        .unwrap();
        assert_eq!(s.status, Status::Optimal);
        assert!((s.objective.unwrap() - 4.0).abs() < 1e-6);
    }
}

fn instance(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/instances/cblib")
        .join(file)
}

/// Reference optima from the instances README.
const CBLIB: &[(&str, f64)] = &[
    ("classical_20_0.cbf", -0.0822951533),
    ("classical_30_0.cbf", -0.0798144957),
    ("clay0203m.cbf", 41573.2618),
    ("estein4_A.cbf", 0.801365494),
    ("estein4_B.cbf", 1.18808604),
    ("estein5_A.cbf", 1.04537249),
    ("pp-n10-d10.cbf", 72.4812748),
    ("robust_20_0.cbf", -0.0797848593),
    ("shortfall_20_0.cbf", -1.09048946),
    ("tls2.cbf", 5.3),
];

#[test]
fn cblib_instances_solve_to_their_reference_optima_by_branch_and_bound() {
    for &(file, optimum) in CBLIB {
        let m = read_model(instance(file)).unwrap();
        let s = m.solve_with(&bnb(), &SolveOptions::default()).unwrap();
        assert_eq!(s.status, Status::Optimal, "{file}");
        let obj = s.objective.unwrap();
        assert!(
            (obj - optimum).abs() <= 1e-4 * optimum.abs().max(1e-9),
            "{file}: {obj} vs {optimum}"
        );
        assert!(s.check.is_feasible(), "{file}: {:?}", s.check.violations);
    }
}

#[test]
fn sssd_under_a_node_limit_brackets_the_reference() {
    // sssd-weak-15-4 takes branch-and-bound over interior-point relaxations far
    // longer than a test may run; under a node limit the bound and incumbent
    // must still bracket the reference optimum.
    let m = read_model(instance("sssd-weak-15-4.cbf")).unwrap();
    let opts = SolveOptions {
        node_limit: Some(300),
        ..Default::default()
    };
    let s = m.solve_with(&bnb(), &opts).unwrap();
    assert_eq!(s.status, Status::NodeLimit);
    let reference = 327997.916;
    assert!(s.bound.unwrap() <= reference * (1.0 + 1e-6));
    if let Some(obj) = s.objective {
        assert!(obj >= reference * (1.0 - 1e-6));
    }
}

fn oa() -> mixcone_oa::OuterApproximation {
    mixcone_oa::OuterApproximation::new(
        Box::new(mixcone_highs::HighsBackend::default()),
        Box::new(ClarabelBackend::default()),
    )
}

/// The instances outer approximation closes in a few seconds; the others
/// (classical_*, estein5_A, sssd) take it 5 to 21 s and are in docs/results/cblib.md.
#[test]
fn cblib_instances_solve_to_their_reference_optima_by_outer_approximation() {
    let fast = [
        "estein4_A.cbf",
        "estein4_B.cbf",
        "pp-n10-d10.cbf",
        "tls2.cbf",
        "clay0203m.cbf",
        "robust_20_0.cbf",
        "shortfall_20_0.cbf",
    ];
    for &(file, optimum) in CBLIB.iter().filter(|(f, _)| fast.contains(f)) {
        let m = read_model(instance(file)).unwrap();
        let s = m.solve_with(&oa(), &SolveOptions::default()).unwrap();
        assert_eq!(s.status, Status::Optimal, "{file}");
        let obj = s.objective.unwrap();
        assert!(
            (obj - optimum).abs() <= 1e-4 * optimum.abs().max(1e-9),
            "{file}: {obj} vs {optimum}"
        );
        assert!(
            s.bound.unwrap() <= obj + 1e-6 * obj.abs().max(1.0),
            "{file}"
        );
        assert!(s.check.is_feasible(), "{file}: {:?}", s.check.violations);
    }
}
