//! `SolveOptions::cutoff` and `SolveOptions::solution_limit` on every
//! mixed-integer backend that honours them: HiGHS, branch-and-bound and
//! outer approximation, minimising and maximising.

use mixcone::{Backend, Constraint, LinExpr, Model, Sense, SolveOptions, Status, Var};
use mixcone_bnb::BranchAndBound;
use mixcone_clarabel::ClarabelBackend;
use mixcone_highs::HighsBackend;
use mixcone_oa::OuterApproximation;

fn bnb() -> BranchAndBound {
    BranchAndBound::new(Box::new(ClarabelBackend::default()))
}

fn oa() -> OuterApproximation {
    OuterApproximation::new(
        Box::new(HighsBackend::default()),
        Box::new(ClarabelBackend::default()),
    )
}

/// Integers x, y in [-5, 5] with x + 2y <= 7 and 3x - y <= 8 (a MILP), or
/// inside the disc of radius 3.2 about the origin (a MISOCP); the objective
/// x + y + 10 is maximised or minimised.
fn model(conic: bool, maximise: bool) -> (Model, Vec<Var>) {
    let mut m = Model::new();
    let x: Vec<Var> = (0..2).map(|_| m.integer(-5.0, 5.0).unwrap()).collect();
    if conic {
        m.add(Constraint::soc(3.2, x.iter().map(|&v| LinExpr::from(v))))
            .unwrap();
    } else {
        m.add((LinExpr::from(x[0]) + LinExpr::from(x[1]) * 2.0).leq(7.0))
            .unwrap();
        m.add((LinExpr::from(x[0]) * 3.0 - LinExpr::from(x[1])).leq(8.0))
            .unwrap();
    }
    let objective = LinExpr::from(x[0]) + LinExpr::from(x[1]) + 10.0;
    if maximise {
        m.maximize(objective).unwrap();
    } else {
        m.minimize(objective).unwrap();
    }
    (m, x)
}

/// The optimum by enumeration of the 121 integer points.
fn enumerated(m: &Model) -> f64 {
    let mut best: Option<f64> = None;
    for a in -5..=5 {
        for b in -5..=5 {
            let p = [f64::from(a), f64::from(b)];
            if m.check(&p, 1e-9).unwrap().is_feasible() {
                let v = m.objective_value(&p);
                best = Some(match best {
                    None => v,
                    Some(w) if m.sense() == Sense::Maximize => w.max(v),
                    Some(w) => w.min(v),
                });
            }
        }
    }
    best.expect("every test model has integer points")
}

fn backends(conic: bool) -> Vec<Box<dyn Backend>> {
    let mut list: Vec<Box<dyn Backend>> = vec![Box::new(bnb()), Box::new(oa())];
    if !conic {
        list.push(Box::new(HighsBackend::default()));
    }
    list
}

#[test]
fn a_cutoff_beyond_the_optimum_is_proven_and_one_short_of_it_changes_nothing() {
    for conic in [false, true] {
        for maximise in [false, true] {
            let (m, _) = model(conic, maximise);
            let best = enumerated(&m);
            let towards = if maximise { 1.0 } else { -1.0 };
            for backend in backends(conic) {
                let name = format!("{} conic={conic} max={maximise}", backend.name());
                // nothing beats a cutoff half a unit beyond the optimum
                let beyond = SolveOptions {
                    cutoff: Some(best + 0.5 * towards),
                    ..SolveOptions::default()
                };
                let s = m.solve_with(backend.as_ref(), &beyond).unwrap();
                assert_eq!(s.status, Status::Cutoff, "{name}: {s:?}");
                assert!(s.values.is_none(), "{name}: a point was returned");
                // a cutoff the optimum beats leaves the answer alone
                let short = SolveOptions {
                    cutoff: Some(best - 0.5 * towards),
                    ..SolveOptions::default()
                };
                let s = m.solve_with(backend.as_ref(), &short).unwrap();
                assert_eq!(s.status, Status::Optimal, "{name}: {s:?}");
                assert!((s.objective.unwrap() - best).abs() < 1e-6, "{name}: {s:?}");
            }
        }
    }
}

#[test]
fn a_solution_limit_stops_at_a_feasible_point_with_a_valid_bound() {
    for conic in [false, true] {
        let (m, _) = model(conic, true);
        let best = enumerated(&m);
        for backend in backends(conic) {
            let options = SolveOptions {
                solution_limit: Some(1),
                ..SolveOptions::default()
            };
            let s = m.solve_with(backend.as_ref(), &options).unwrap();
            let name = backend.name().to_string();
            assert!(
                matches!(s.status, Status::SolutionLimit | Status::Optimal),
                "{name}: {s:?}"
            );
            let value = s.objective.expect("a point is returned");
            assert!(s.check.is_feasible(), "{name}: {s:?}");
            assert!(
                value <= best + 1e-6,
                "{name}: {value} beats the optimum {best}"
            );
            if let Some(bound) = s.bound {
                assert!(
                    bound >= best - 1e-6,
                    "{name}: bound {bound} below the optimum {best}"
                );
            }
        }
    }
}
