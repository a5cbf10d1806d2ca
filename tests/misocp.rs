//! Mixed-integer conic models: small ones with hand-derived answers, and the
//! CBLIB instances of tests/data/instances/cblib against their reference optima.

mod common;

use std::path::PathBuf;

use common::{shared_instance, CBLIB_OPTIMA};
use mixcone::io::read_model;
use mixcone::{Constraint, Model, SolveOptions, Status};
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::ClarabelBackend;

fn bnb() -> BranchAndBound {
    BranchAndBound::new(Box::new(ClarabelBackend::default()))
}

/// `auto`'s algorithm for a MISOCP with an objective: the race of
/// branch-and-bound and the single tree on two cores or more, else the
/// single tree.
fn auto_for_misocp() -> &'static str {
    match std::thread::available_parallelism().map_or(1, |n| n.get()) {
        1 => "oa_tree",
        _ => "race",
    }
}

/// `auto` keeps branch-and-bound for MISOCP feasibility problems and the
/// race (or the single tree) for the others; MILP stays with HiGHS either
/// way.
#[test]
fn auto_takes_branch_and_bound_for_a_misocp_without_objective() {
    let disc = |objective: bool, cone: bool| {
        let mut m = Model::new();
        let x = m.integer(-10.0, 10.0).unwrap();
        let y = m.integer(-10.0, 10.0).unwrap();
        if cone {
            m.add(Constraint::soc(3.2, [x.into(), y.into()])).unwrap();
        }
        m.add((x + y).geq(3.5)).unwrap();
        if objective {
            m.maximize(3.0 * x + 2.0 * y).unwrap();
        }
        m.solve().unwrap()
    };
    let feasibility = disc(false, true);
    assert_eq!(feasibility.status, Status::Optimal);
    assert_eq!(feasibility.backend, "bnb");
    let (x, y) = (
        feasibility.values.as_ref().unwrap()[0],
        feasibility.values.unwrap()[1],
    );
    assert!(x.hypot(y) <= 3.2 + 1e-6 && x + y >= 3.5 - 1e-6);
    assert_eq!(disc(true, true).backend, auto_for_misocp());
    assert_eq!(disc(false, false).backend, "highs");
    let registry = mixcone::Registry::default();
    assert!(registry
        .entries()
        .contains(&("bnb", Some("feasibility problems: a zero objective"))));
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
    assert_eq!(s.backend, auto_for_misocp());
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
fn a_start_in_the_options_is_the_first_incumbent_of_both_algorithms() {
    let mut m = Model::new();
    let x = m.integer(0.0, 10.0).unwrap();
    m.add(Constraint::soc(4.5, [x.into()])).unwrap();
    m.maximize(x).unwrap();
    let low = m.lower().unwrap();
    let backends: [Box<dyn mixcone::Backend>; 2] = [Box::new(bnb()), Box::new(oa())];
    for b in &backends {
        // stopped at once: what it knows is the start (x = 3), not the infeasible x = 7
        for (start, incumbent) in [(3.0, Some(3.0)), (7.0, None)] {
            let opts = SolveOptions {
                time_limit: Some(0.0),
                start: Some(vec![start]),
                ..Default::default()
            };
            let s = b.solve(&low.form, &opts).unwrap();
            assert_eq!(s.status, Status::TimeLimit, "{}", b.name());
            assert_eq!(s.objective, incumbent, "{} from {start}", b.name());
        }
        // and the solve from a start ends at the optimum
        let opts = SolveOptions {
            start: Some(vec![3.0]),
            ..Default::default()
        };
        let s = b.solve(&low.form, &opts).unwrap();
        assert_eq!(s.status, Status::Optimal, "{}", b.name());
        assert!((s.objective.unwrap() - 4.0).abs() < 1e-6, "{}", b.name());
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
    shared_instance("cblib", file)
}

/// Solves every CBLIB instance with `backend`: proven optimal, within 1e-4
/// relative of the reference, the bound below the objective, the point
/// checked against the original model.
fn solves_every_cblib_instance(backend: &dyn mixcone::Backend) {
    solves_cblib_instances(backend, |_| true);
}

/// As [`solves_every_cblib_instance`], for the instances `take` keeps.
fn solves_cblib_instances(backend: &dyn mixcone::Backend, take: impl Fn(&str) -> bool) {
    for &(file, optimum) in CBLIB_OPTIMA.iter().filter(|(f, _)| take(f)) {
        let m = read_model(instance(file)).unwrap();
        let s = m.solve_with(backend, &SolveOptions::default()).unwrap();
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

/// All 11 instances, sssd-weak-15-4 included (about a minute of the CI run).
#[test]
fn cblib_instances_solve_to_their_reference_optima_by_branch_and_bound() {
    solves_every_cblib_instance(&bnb());
}

#[test]
fn sssd_under_a_node_limit_brackets_the_reference() {
    // stopped by a node limit, the bound and incumbent must still bracket
    // the reference optimum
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

/// Configured as `mixcone::backends::outer_approximation` is (refined subproblems).
fn oa() -> mixcone_oa::OuterApproximation {
    mixcone_oa::OuterApproximation::new(
        Box::new(mixcone_highs::HighsBackend::default()),
        Box::new(ClarabelBackend {
            refinement: mixcone_clarabel::Refinement::Always,
            ..ClarabelBackend::default()
        }),
    )
}

/// All 11 instances (about 30 s of the CI run, most of it sssd-weak-15-4).
#[test]
fn cblib_instances_solve_to_their_reference_optima_by_outer_approximation() {
    solves_every_cblib_instance(&oa());
}

/// Ten of the instances by single-tree outer approximation; sssd-weak-15-4,
/// which it does not solve within a minute, under a node limit below.
#[test]
fn cblib_instances_solve_to_their_reference_optima_by_single_tree_outer_approximation() {
    let tree = mixcone::backends::single_tree_outer_approximation();
    solves_cblib_instances(tree.as_ref(), |f| !f.starts_with("sssd"));
}

#[test]
fn sssd_under_a_node_limit_brackets_the_reference_in_the_single_tree() {
    let m = read_model(instance("sssd-weak-15-4.cbf")).unwrap();
    let opts = SolveOptions {
        node_limit: Some(2000),
        ..Default::default()
    };
    let tree = mixcone::backends::single_tree_outer_approximation();
    let s = m.solve_with(tree.as_ref(), &opts).unwrap();
    assert_eq!(s.status, Status::NodeLimit);
    let reference = 327997.916;
    assert!(s.bound.unwrap() <= reference * (1.0 + 1e-6));
    let obj = s.objective.expect("an incumbent within 2000 nodes");
    assert!(obj >= reference * (1.0 - 1e-6));
    assert!(s.check.is_feasible(), "{:?}", s.check.violations);
}

/// Ten of the instances by the race of branch-and-bound and the single tree.
#[test]
fn cblib_instances_solve_to_their_reference_optima_by_the_race() {
    let race = mixcone::backends::race();
    solves_cblib_instances(race.as_ref(), |f| !f.starts_with("sssd"));
}

/// The race returns what the racer whose proof takes the least work
/// (its iterations weighted by the sizes of the systems they solved)
/// returns alone, node for node, whatever the threads' timing.
#[test]
fn the_race_returns_the_proof_of_least_work() {
    for file in [
        "classical_20_0.cbf",
        "estein5_A.cbf",
        "tls2.cbf",
        "robust_20_0.cbf",
    ] {
        let m = read_model(instance(file)).unwrap();
        let o = SolveOptions::default();
        let alone = [
            m.solve_with(mixcone::backends::branch_and_bound().as_ref(), &o)
                .unwrap(),
            m.solve_with(
                mixcone::backends::single_tree_outer_approximation().as_ref(),
                &o,
            )
            .unwrap(),
        ];
        assert!(alone.iter().all(|s| s.work > 0), "{file}");
        let expected = alone.iter().min_by_key(|s| s.work).unwrap();
        for _ in 0..2 {
            let raced = m
                .solve_with(mixcone::backends::race().as_ref(), &o)
                .unwrap();
            assert_eq!(raced.status, Status::Optimal, "{file}");
            assert_eq!(raced.nodes, expected.nodes, "{file}");
            assert_eq!(raced.work, expected.work, "{file}");
            assert_eq!(raced.values, expected.values, "{file}");
            assert_eq!(raced.backend, "race");
        }
    }
}

#[test]
fn the_race_proves_infeasibility_and_brackets_under_a_node_limit() {
    let race = mixcone::backends::race();
    let s = no_integer_in_interval()
        .solve_with(race.as_ref(), &SolveOptions::default())
        .unwrap();
    assert_eq!(s.status, Status::Infeasible);

    // neither racer proves anything in 300 nodes: the best incumbent and
    // the tightest bound of the two, both still bracketing the optimum
    let m = read_model(instance("sssd-weak-15-4.cbf")).unwrap();
    let opts = SolveOptions {
        node_limit: Some(300),
        ..Default::default()
    };
    let s = m.solve_with(race.as_ref(), &opts).unwrap();
    assert_eq!(s.status, Status::NodeLimit);
    let reference = 327997.916;
    assert!(s.bound.unwrap() <= reference * (1.0 + 1e-6));
    if let Some(obj) = s.objective {
        assert!(obj >= reference * (1.0 - 1e-6));
        assert!(s.check.is_feasible(), "{:?}", s.check.violations);
    }
}

/// A model whose linear outer approximation is unbounded until the cones
/// are cut, though the model itself is bounded: `t >= ||(y1, y2, y3)||`
/// makes `1.45 t - y2 - y3 >= 0`, but the initial cuts of the disaggregated
/// cone only give `|y2| + |y3| <= 1.5 t` as `t` grows. With `y1` in {1, 2}
/// every node of the single tree has an unbounded linear program, which
/// proves nothing; the node's conic relaxation answers it. The optimum is
/// at `y1 = 1`: `min 1.45 ||(1, y2, y3)|| - y2 - y3 = sqrt(1.45^2 - 2)`.
#[test]
fn a_bounded_model_with_an_unbounded_outer_approximation_is_solved() {
    let mut m = Model::new();
    let y1 = m.integer(1.0, 2.0).unwrap();
    let y2 = m.continuous(f64::NEG_INFINITY, f64::INFINITY).unwrap();
    let y3 = m.continuous(f64::NEG_INFINITY, f64::INFINITY).unwrap();
    let t = m.continuous(0.0, f64::INFINITY).unwrap();
    m.add(Constraint::soc(t, [y1.into(), y2.into(), y3.into()]))
        .unwrap();
    m.minimize(1.45 * t - y2 - y3).unwrap();
    let optimum = (1.45f64 * 1.45 - 2.0).sqrt();
    // the single tree's linear programs from the initial cuts alone
    let mut cuts = mixcone_oa::TangentCuts::new(Box::new(mixcone_highs::HighsBackend::default()));
    cuts.root_rounds = 0;
    let bare_tree =
        BranchAndBound::single_tree(Box::new(cuts), Box::new(ClarabelBackend::default()));
    let mut backends: Vec<(&str, Box<dyn mixcone::Backend>)> = ["bnb", "oa", "oa_tree", "race"]
        .into_iter()
        .map(|n| (n, mixcone::backends::by_name(n).unwrap()))
        .collect();
    backends.push(("oa_tree without root cuts", Box::new(bare_tree)));
    for (name, backend) in &backends {
        let s = m
            .solve_with(backend.as_ref(), &SolveOptions::default())
            .unwrap();
        assert_eq!(s.status, Status::Optimal, "{name}");
        assert!(s.check.is_feasible(), "{name}: {:?}", s.check.violations);
        assert!(
            (s.objective.unwrap() - optimum).abs() <= 1e-6,
            "{name}: {:?}",
            s.values
        );
    }
}
