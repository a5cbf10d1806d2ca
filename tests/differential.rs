//! Differential tests: every backend that can take a model agrees.
//! Random bounded MILPs: HiGHS, good_lp (microlp) and branch-and-bound over
//! Clarabel. Random pure-integer MISOCPs: branch-and-bound and both outer
//! approximations against enumeration.

use mixcone::{Backend, Constraint, LinExpr, Model, SolveOptions, Status, Var};
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::ClarabelBackend;
use mixcone_good_lp::GoodLpBackend;
use mixcone_highs::HighsBackend;
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct Milp {
    bounds: Vec<(i32, i32, bool)>,
    rows: Vec<(Vec<i32>, i32)>,
    objective: Vec<i32>,
    maximize: bool,
}

fn milp() -> impl Strategy<Value = Milp> {
    (2usize..5).prop_flat_map(|n| {
        (
            prop::collection::vec((-3i32..1, 0i32..4, any::<bool>()), n),
            prop::collection::vec((prop::collection::vec(-4i32..5, n), -4i32..8), 1..4),
            prop::collection::vec(-5i32..6, n),
            any::<bool>(),
        )
            .prop_map(|(bounds, rows, objective, maximize)| Milp {
                bounds,
                rows,
                objective,
                maximize,
            })
    })
}

fn build(p: &Milp) -> (Model, Vec<Var>) {
    let mut m = Model::new();
    let vars: Vec<Var> = p
        .bounds
        .iter()
        .map(|&(lo, w, int)| {
            let (l, u) = (f64::from(lo), f64::from(lo + w));
            if int {
                m.integer(l, u).unwrap()
            } else {
                m.continuous(l, u).unwrap()
            }
        })
        .collect();
    for (coefs, rhs) in &p.rows {
        let e: LinExpr = vars
            .iter()
            .zip(coefs)
            .map(|(&v, &a)| (v, f64::from(a) * 0.5))
            .collect();
        m.add(e.leq(f64::from(*rhs) * 0.7)).unwrap();
    }
    let obj: LinExpr = vars
        .iter()
        .zip(&p.objective)
        .map(|(&v, &c)| (v, f64::from(c)))
        .collect();
    if p.maximize {
        m.maximize(obj).unwrap();
    } else {
        m.minimize(obj).unwrap();
    }
    (m, vars)
}

fn bnb() -> BranchAndBound {
    BranchAndBound::new(Box::new(ClarabelBackend::default()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn milp_backends_agree(p in milp()) {
        let (m, _) = build(&p);
        let backends: Vec<Box<dyn Backend>> = vec![Box::new(HighsBackend::default()), Box::new(GoodLpBackend::default()), Box::new(bnb())];
        let answers: Vec<_> = backends.iter().map(|b| m.solve_with(b.as_ref(), &SolveOptions::default()).unwrap()).collect();
        let reference = &answers[0];
        for a in &answers[1..] {
            prop_assert_eq!(a.status, reference.status, "{} vs {}", a.backend, reference.backend);
            if reference.status == Status::Optimal {
                let (x, y) = (a.objective.unwrap(), reference.objective.unwrap());
                prop_assert!((x - y).abs() <= 1e-5 * (1.0 + y.abs()), "{}: {} vs highs: {}", a.backend, x, y);
                prop_assert!(a.check.is_feasible());
            }
        }
    }

    #[test]
    fn misocp_bnb_matches_enumeration(
        centre in prop::collection::vec(-2.0..2.0f64, 3),
        radius in 0.3..3.0f64,
        objective in prop::collection::vec(-3i32..4, 3),
        cut in (prop::collection::vec(-2i32..3, 3), -2i32..4),
    ) {
        // integers x in [-3, 3]^3 with ||x - centre|| <= radius and a'x <= b
        let mut m = Model::new();
        let x: Vec<Var> = (0..3).map(|_| m.integer(-3.0, 3.0).unwrap()).collect();
        m.add(Constraint::soc(radius, x.iter().zip(&centre).map(|(&v, &c)| v - c))).unwrap();
        let row: LinExpr = x.iter().zip(&cut.0).map(|(&v, &a)| (v, f64::from(a))).collect();
        m.add(row.leq(f64::from(cut.1))).unwrap();
        let obj: LinExpr = x.iter().zip(&objective).map(|(&v, &c)| (v, f64::from(c))).collect();
        m.minimize(obj).unwrap();
        // enumeration
        let mut best: Option<f64> = None;
        for a in -3..=3 {
            for b in -3..=3 {
                for c in -3..=3 {
                    let p = [f64::from(a), f64::from(b), f64::from(c)];
                    if m.check(&p, 1e-9).unwrap().is_feasible() {
                        let v = m.objective_value(&p);
                        best = Some(best.map_or(v, |w: f64| w.min(v)));
                    }
                }
            }
        }
        let oa = mixcone_oa::OuterApproximation::new(Box::new(HighsBackend::default()), Box::new(ClarabelBackend::default()));
        let tree = mixcone::backends::single_tree_outer_approximation();
        for backend in [&bnb() as &dyn Backend, &oa, tree.as_ref()] {
            let s = m.solve_with(backend, &SolveOptions::default()).unwrap();
            match best {
                None => prop_assert_eq!(s.status, Status::Infeasible, "{}", s.backend),
                Some(v) => {
                    prop_assert_eq!(s.status, Status::Optimal, "{}", s.backend);
                    prop_assert!((s.objective.unwrap() - v).abs() < 1e-6, "{} {:?} vs enumeration {}", s.backend, s.objective, v);
                }
            }
        }
    }
}

/// The case proptest found in CI: branch-and-bound reported a numerical
/// error on a ball whose relaxation touches the cut only at the boundary.
#[test]
fn misocp_regression_ball_and_cut() {
    let centre = [-0.9726017438807204, 1.368151525525528, -1.1265228981662578];
    let radius = 2.784900835944161;
    let mut m = Model::new();
    let x: Vec<Var> = (0..3).map(|_| m.integer(-3.0, 3.0).unwrap()).collect();
    m.add(Constraint::soc(
        radius,
        x.iter().zip(&centre).map(|(&v, &c)| v - c),
    ))
    .unwrap();
    let row: LinExpr = x
        .iter()
        .zip(&[-2.0, 0.0, 1.0])
        .map(|(&v, &a)| (v, a))
        .collect();
    m.add(row.leq(3.0)).unwrap();
    m.minimize(LinExpr::from(x[0]) * 2.0).unwrap();
    let s = m.solve_with(&bnb(), &SolveOptions::default()).unwrap();
    assert_eq!(s.status, Status::Optimal, "{s:?}");
}

/// The data of a mixed-integer SOCP: integers `z` in `[-2, 2]^2` and
/// continuous `y` in `[-3, 3]^2` with `||z + y - centre|| <= radius`,
/// `||y|| <= reach` and one row on `z`, minimising `c'z + d'y`.
#[derive(Clone, Debug)]
struct MixedSocp {
    centre: Vec<f64>,
    radius: f64,
    reach: f64,
    costs: Vec<i32>,
    row: (Vec<i32>, i32),
}

/// The model of `p`; with `fixed`, the continuous SOCP whose `z` is that point.
fn mixed_socp(p: &MixedSocp, fixed: Option<[i32; 2]>) -> Model {
    let MixedSocp {
        centre,
        radius,
        reach,
        costs,
        row,
    } = p;
    let (radius, reach) = (*radius, *reach);
    let mut m = Model::new();
    let z: Vec<Var> = (0..2)
        .map(|i| match fixed {
            Some(point) => m
                .continuous(f64::from(point[i]), f64::from(point[i]))
                .unwrap(),
            None => m.integer(-2.0, 2.0).unwrap(),
        })
        .collect();
    let y: Vec<Var> = (0..2).map(|_| m.continuous(-3.0, 3.0).unwrap()).collect();
    let shifted = (0..2).map(|i| z[i] + y[i] - centre[i]);
    m.add(Constraint::soc(radius, shifted)).unwrap();
    m.add(Constraint::soc(reach, y.iter().map(|&v| LinExpr::from(v))))
        .unwrap();
    let r: LinExpr = z
        .iter()
        .zip(&row.0)
        .map(|(&v, &a)| (v, f64::from(a)))
        .collect();
    m.add(r.leq(f64::from(row.1))).unwrap();
    let vars: Vec<Var> = z.iter().chain(&y).copied().collect();
    let obj: LinExpr = vars
        .iter()
        .zip(costs)
        .map(|(&v, &c)| (v, f64::from(c)))
        .collect();
    m.minimize(obj).unwrap();
    m
}

/// Branch-and-bound over Clarabel with a strong-branching start.
fn bnb_with_strong_branching() -> BranchAndBound {
    let mut b = bnb();
    b.strong_branching = 8;
    b
}

/// Single-tree outer approximation whose linear programs start from the
/// initial cuts alone: the tree, not the root, has to do the work.
fn single_tree_without_root_cuts() -> BranchAndBound {
    let mut cuts = mixcone_oa::TangentCuts::new(Box::new(HighsBackend::default()));
    cuts.root_rounds = 0;
    BranchAndBound::single_tree(Box::new(cuts), Box::new(ClarabelBackend::default()))
}

/// Single-tree outer approximation without the conic-certificate cuts of
/// its infeasible subproblems.
fn single_tree_without_certificate_cuts() -> BranchAndBound {
    let cuts = mixcone_oa::TangentCuts::new(Box::new(HighsBackend::default()));
    let mut tree =
        BranchAndBound::single_tree(Box::new(cuts), Box::new(ClarabelBackend::default()));
    tree.certificate_cuts = false;
    tree
}

/// The optimum of `p` by enumeration of its integers (`z` in `[-2, 2]^2`),
/// each continuous SOCP solved by Clarabel; `None` when every one is proven
/// infeasible. A solve without proof fails the test.
fn optimum_by_enumeration(p: &MixedSocp) -> Option<f64> {
    let mut best: Option<f64> = None;
    for a in -2..=2 {
        for b in -2..=2 {
            let s = mixed_socp(p, Some([a, b]))
                .solve_with(&ClarabelBackend::default(), &SolveOptions::default())
                .unwrap();
            match s.status {
                Status::Optimal => {
                    let v = s.objective.unwrap();
                    best = Some(best.map_or(v, |w: f64| w.min(v)));
                }
                Status::Infeasible => {}
                other => panic!("the subproblem at ({a}, {b}) ended {other}"),
            }
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn mixed_integer_socp_algorithms_match_enumeration(
        centre in prop::collection::vec(-2.0..2.0f64, 2),
        radius in 0.2..2.0f64,
        reach in 0.1..1.5f64,
        costs in prop::collection::vec(-3i32..4, 4),
        row in (prop::collection::vec(-2i32..3, 2), -2i32..4),
    ) {
        let p = MixedSocp { centre, radius, reach, costs, row };
        let m = mixed_socp(&p, None);
        let best = optimum_by_enumeration(&p);
        let backends: Vec<Box<dyn Backend>> = vec![
            Box::new(bnb()),
            mixcone::backends::outer_approximation(),
            mixcone::backends::single_tree_outer_approximation(),
            Box::new(single_tree_without_root_cuts()),
            Box::new(single_tree_without_certificate_cuts()),
            Box::new(bnb_with_strong_branching()),
        ];
        for backend in &backends {
            let s = m.solve_with(backend.as_ref(), &SolveOptions::default()).unwrap();
            match best {
                None => prop_assert_eq!(s.status, Status::Infeasible, "{}", s.backend),
                Some(v) => {
                    prop_assert_eq!(s.status, Status::Optimal, "{}", s.backend);
                    let found = s.objective.unwrap();
                    prop_assert!((found - v).abs() <= 1e-5 * (1.0 + v.abs()), "{}: {} vs enumeration {}", s.backend, found, v);
                    prop_assert!(s.check.is_feasible(), "{}: {:?}", s.backend, s.check.violations);
                }
            }
        }
    }
}
