//! Continuous models solved end to end with hand-derived optima.

use mixcone::{Constraint, Model, Registry, SolveError, SolveOptions, Status};

const INF: f64 = f64::INFINITY;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * (1.0 + b.abs())
}

#[test]
fn lp_optimum_with_ranged_rows_and_equalities() {
    // max 3x + 2y s.t. x + y <= 4, x + 3y <= 6, x <= 3, 1 <= x - y <= 2 (-> x = 3, y = 1, obj 11)
    let mut m = Model::new();
    let x = m.continuous(0.0, 3.0).unwrap();
    let y = m.continuous(0.0, INF).unwrap();
    m.add((x + y).leq(4.0)).unwrap();
    m.add((x + 3.0 * y).leq(6.0)).unwrap();
    m.add((x - y).between(1.0, 2.0)).unwrap();
    m.maximize(3.0 * x + 2.0 * y).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Optimal);
    assert!(close(s.objective.unwrap(), 11.0), "{:?}", s.objective);
    assert!(close(s.value(x).unwrap(), 3.0) && close(s.value(y).unwrap(), 1.0));
    assert!(s.check.is_feasible());
    assert_eq!(s.backend, "clarabel");
    // the bound of a maximisation is an upper bound at the optimum
    assert!(close(s.bound.unwrap(), 11.0));
}

#[test]
fn socp_distance_to_a_halfplane() {
    // min ||(x, y) - (3, 4)|| s.t. x + y <= 1  ->  distance (3 + 4 - 1)/sqrt2
    let mut m = Model::new();
    let x = m.continuous(-INF, INF).unwrap();
    let y = m.continuous(-INF, INF).unwrap();
    let t = m.continuous(0.0, INF).unwrap();
    m.add(Constraint::soc(t, [x - 3.0, y - 4.0])).unwrap();
    m.add((x + y).leq(1.0)).unwrap();
    m.minimize(t).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Optimal);
    assert!(close(s.objective.unwrap(), 6.0 / 2f64.sqrt()));
}

#[test]
fn rotated_cone_geometric_mean() {
    // max w s.t. w^2 <= 2 u v, u + v <= 2, u, v >= 0  ->  u = v = 1, w = sqrt2
    let mut m = Model::new();
    let u = m.continuous(0.0, INF).unwrap();
    let v = m.continuous(0.0, INF).unwrap();
    let w = m.continuous(-INF, INF).unwrap();
    m.add(Constraint::rotated_soc(u, v, [w.into()])).unwrap();
    m.add((u + v).leq(2.0)).unwrap();
    m.maximize(w).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Optimal);
    assert!(
        close(s.objective.unwrap(), 2f64.sqrt()),
        "{:?}",
        s.objective
    );
}

#[test]
fn infeasible_is_proven() {
    let mut m = Model::new();
    let x = m.continuous(0.0, 1.0).unwrap();
    let y = m.continuous(0.0, 1.0).unwrap();
    m.add((x + y).geq(3.0)).unwrap();
    m.minimize(x).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Infeasible);
    assert!(s.values.is_none() && s.objective.is_none());
}

#[test]
fn infeasible_cone_is_proven() {
    // ||(x, 1)|| <= t with t <= 0.5 is empty
    let mut m = Model::new();
    let x = m.continuous(-INF, INF).unwrap();
    let t = m.continuous(-INF, 0.5).unwrap();
    m.add(Constraint::soc(t, [x.into(), 1.0.into()])).unwrap();
    m.minimize(x).unwrap();
    assert_eq!(m.solve().unwrap().status, Status::Infeasible);
}

#[test]
fn unbounded_is_proven_and_told_apart_from_infeasible() {
    let mut m = Model::new();
    let x = m.continuous(0.0, INF).unwrap();
    let y = m.continuous(0.0, INF).unwrap();
    m.add((x - y).leq(1.0)).unwrap();
    m.maximize(x + y).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Unbounded);
    assert!(s.objective.is_none());

    // an improving ray exists but no feasible point: that is infeasible, not unbounded
    let mut m = Model::new();
    let x = m.continuous(-INF, INF).unwrap();
    let y = m.continuous(-INF, INF).unwrap();
    m.add((x + y).leq(-1.0)).unwrap();
    m.add((x + y).geq(1.0)).unwrap();
    m.minimize(x).unwrap();
    assert_eq!(m.solve().unwrap().status, Status::Infeasible);
}

#[test]
fn empty_model_and_constant_objective() {
    let mut m = Model::new();
    let x = m.continuous(2.0, 2.0).unwrap();
    m.minimize(x + 1.0).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Optimal);
    assert!(close(s.objective.unwrap(), 3.0));
}

#[test]
fn milp_goes_to_highs_and_misocp_names_what_is_missing() {
    let mut m = Model::new();
    let b = m.binary().unwrap();
    let x = m.continuous(0.0, 1.0).unwrap();
    m.add((x + b).leq(1.5)).unwrap();
    m.maximize(x + 2.0 * b).unwrap();
    let s = m.solve().unwrap();
    assert_eq!(s.status, Status::Optimal);
    assert_eq!(s.backend, "highs");
    assert!(close(s.objective.unwrap(), 2.5));

    m.add(Constraint::soc(1.0, [x.into()])).unwrap();
    let mut registry = Registry::empty();
    registry.register(Box::new(mixcone_clarabel::ClarabelBackend::default()));
    registry.register(Box::new(mixcone_highs::HighsBackend::default()));
    match m.solve_in(&registry, &SolveOptions::default()) {
        Err(SolveError::NoBackend {
            needs, refusals, ..
        }) => {
            assert_eq!(needs, "integer + soc");
            assert_eq!(refusals, "clarabel lacks integer; highs lacks soc");
        }
        other => panic!("expected NoBackend, got {other:?}"),
    }
}
