//! Differential tests: every backend that can take a model agrees.
//! Random bounded MILPs: HiGHS, good_lp (microlp) and branch-and-bound over
//! Clarabel. Random pure-integer MISOCPs: branch-and-bound and outer
//! approximation against enumeration.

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
        for backend in [&bnb() as &dyn Backend, &oa] {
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
