//! `Model::check` on satisfied and violated points of every constraint kind.

use mixcone::{Constraint, Model, Place, ViolationKind};

const TOL: f64 = 1e-9;

/// The single violation of `values`, as (kind, amount).
fn only_violation(m: &Model, values: &[f64]) -> (ViolationKind, f64) {
    let report = m.check(values, TOL).unwrap();
    assert_eq!(report.violations.len(), 1, "{:?}", report.violations);
    (report.violations[0].kind, report.violations[0].amount)
}

fn feasible(m: &Model, values: &[f64]) -> bool {
    m.check(values, TOL).unwrap().is_feasible()
}

#[test]
fn bounds_integrality_and_non_finite_values() {
    let mut m = Model::new();
    let _x = m.continuous(-1.0, 2.0).unwrap();
    let _n = m.integer(0.0, 10.0).unwrap();
    assert!(feasible(&m, &[2.0, 3.0]));
    assert_eq!(
        only_violation(&m, &[-1.5, 3.0]),
        (ViolationKind::LowerBound, 0.5)
    );
    assert_eq!(
        only_violation(&m, &[2.25, 3.0]),
        (ViolationKind::UpperBound, 0.25)
    );
    assert_eq!(
        only_violation(&m, &[0.0, 3.5]),
        (ViolationKind::Integrality, 0.5)
    );
    assert_eq!(
        only_violation(&m, &[f64::NAN, 3.0]).0,
        ViolationKind::NonFinite
    );
    let report = m.check(&[0.0, 3.5], TOL).unwrap();
    assert_eq!(
        report.violations[0].place,
        Place::Variable {
            index: 1,
            name: "x1".into()
        }
    );
}

#[test]
fn linear_rows_of_every_sense() {
    let mut m = Model::new();
    let x = m.continuous(-10.0, 10.0).unwrap();
    let y = m.continuous(-10.0, 10.0).unwrap();
    m.add_named("le", (x + y).leq(4.0)).unwrap();
    m.add_named("ge", (x - y).geq(-1.0)).unwrap();
    m.add_named("eq", (2.0 * x).equals(y + 1.0)).unwrap();
    m.add_named("range", (x + 2.0).between(0.0, 5.0)).unwrap();
    assert!(feasible(&m, &[1.0, 1.0]));
    // x = 3, y = 5: le by 4, eq by 0 (6 = 6), ge fine (-2 < -1 violated by 1), range 5 ok
    let report = m.check(&[3.0, 5.0], TOL).unwrap();
    let got: Vec<(Option<&str>, f64)> = report
        .violations
        .iter()
        .map(|v| match &v.place {
            Place::Constraint { name, .. } => (name.as_deref(), v.amount),
            _ => (None, v.amount),
        })
        .collect();
    assert_eq!(got, vec![(Some("le"), 4.0), (Some("ge"), 1.0)]);
    // range: x + 2 in [0, 5]; x = -3 gives -1
    let report = m.check(&[-3.0, -5.0], TOL).unwrap();
    assert!(report.violations.iter().any(|v| v.amount == 1.0
        && matches!(&v.place, Place::Constraint { name: Some(n), .. } if n == "range")));
}

#[test]
fn second_order_cone() {
    let mut m = Model::new();
    let t = m.continuous(0.0, 10.0).unwrap();
    let x = m.continuous(-10.0, 10.0).unwrap();
    let y = m.continuous(-10.0, 10.0).unwrap();
    // ||(x - 1, y)|| <= t + 1
    m.add(Constraint::soc(t + 1.0, [x - 1.0, y.into()]))
        .unwrap();
    assert!(feasible(&m, &[4.0, 4.0, 4.0])); // ||(3, 4)|| = 5 <= 5
    let (kind, amount) = only_violation(&m, &[3.0, 4.0, 4.0]);
    assert_eq!(kind, ViolationKind::Cone);
    assert!((amount - 1.0).abs() < 1e-12);
}

#[test]
fn rotated_cone() {
    let mut m = Model::new();
    let u = m.continuous(-10.0, 10.0).unwrap();
    let v = m.continuous(-10.0, 10.0).unwrap();
    let w = m.continuous(-10.0, 10.0).unwrap();
    m.add(Constraint::rotated_soc(u, v, [w.into()])).unwrap();
    assert!(feasible(&m, &[2.0, 1.0, 2.0])); // 4 <= 4
    assert!(feasible(&m, &[0.0, 3.0, 0.0]));
    assert_eq!(only_violation(&m, &[1.0, 1.0, 2.0]).0, ViolationKind::Cone);
    // both factors negative: w^2 <= 2uv holds numerically but u, v >= 0 does not
    assert_eq!(
        only_violation(&m, &[-1.0, -1.0, 0.0]).0,
        ViolationKind::Cone
    );
}

#[test]
fn sos1_and_sos2_follow_the_weight_order() {
    let mut m = Model::new();
    let v = m
        .add_vars(4, mixcone::VarDef::continuous().bounds(0.0, 1.0))
        .unwrap();
    // weight order: v2, v0, v3, v1
    m.add(Constraint::sos2(v.clone(), vec![2.0, 4.0, 1.0, 3.0]))
        .unwrap();
    assert!(feasible(&m, &[0.5, 0.0, 0.5, 0.0])); // v2, v0 adjacent
    assert!(feasible(&m, &[0.5, 0.0, 0.0, 0.5])); // v0, v3 adjacent
    let (kind, amount) = only_violation(&m, &[0.5, 0.5, 0.0, 0.0]); // v0, v1 not adjacent
    assert_eq!(kind, ViolationKind::Sos);
    assert!((amount - 0.5).abs() < 1e-12);

    let mut m1 = Model::new();
    let w = m1
        .add_vars(3, mixcone::VarDef::continuous().bounds(-1.0, 1.0))
        .unwrap();
    m1.add(Constraint::sos1(w, vec![1.0, 2.0, 3.0])).unwrap();
    assert!(feasible(&m1, &[0.0, -0.7, 0.0]));
    let (kind, amount) = only_violation(&m1, &[0.2, -0.7, 0.0]);
    assert_eq!(kind, ViolationKind::Sos);
    assert!((amount - 0.2).abs() < 1e-12);
}

#[test]
fn indicators_bind_only_when_on() {
    let mut m = Model::new();
    let x = m.continuous(0.0, 10.0).unwrap();
    let b = m.binary().unwrap();
    let c = m.binary().unwrap();
    m.add(Constraint::indicator(b, true, x.leq(2.0))).unwrap();
    m.add(Constraint::indicator(c, false, x.geq(5.0))).unwrap();
    assert!(feasible(&m, &[6.0, 0.0, 0.0])); // b off, c = 0 => x >= 5 holds
    assert!(feasible(&m, &[1.0, 1.0, 1.0])); // b on => x <= 2 holds, c = 1 => free
    assert_eq!(
        only_violation(&m, &[3.0, 1.0, 1.0]),
        (ViolationKind::Indicator, 1.0)
    );
    assert_eq!(
        only_violation(&m, &[1.0, 1.0, 0.0]),
        (ViolationKind::Indicator, 4.0)
    );
}

#[test]
fn explicit_big_m_rows() {
    let mut m = Model::new();
    let x = m.continuous(0.0, 10.0).unwrap();
    let b = m.binary().unwrap();
    // b = 1 => x <= 2, relaxed by M = 5 otherwise (x <= 7)
    m.add(Constraint::big_m(b, true, x.leq(2.0), 5.0)).unwrap();
    assert!(feasible(&m, &[2.0, 1.0]));
    assert!(feasible(&m, &[7.0, 0.0]));
    assert_eq!(only_violation(&m, &[8.0, 0.0]), (ViolationKind::Row, 1.0));
    assert_eq!(only_violation(&m, &[3.0, 1.0]), (ViolationKind::Row, 1.0));
}

#[test]
fn grids_of_convex_weights() {
    let mut m = Model::new();
    let g = m
        .add_grid(vec![vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 2.0]])
        .unwrap();
    let n = m.num_vars();
    let point = |entries: &[([usize; 2], f64)]| {
        let mut v = vec![0.0; n];
        for (idx, w) in entries {
            v[g.weight(idx).unwrap().index()] = *w;
        }
        v
    };
    // the four corners of one cell
    let cell = point(&[
        ([1, 1], 0.25),
        ([1, 2], 0.25),
        ([2, 1], 0.25),
        ([2, 2], 0.25),
    ]);
    assert!(feasible(&m, &cell));
    // weights on two non-adjacent rows of axis 0
    let spread = point(&[([0, 0], 0.5), ([2, 0], 0.5)]);
    let (kind, amount) = only_violation(&m, &spread);
    assert_eq!(kind, ViolationKind::Grid);
    assert!((amount - 0.5).abs() < 1e-12);
    // not summing to one
    let short = point(&[([0, 0], 0.5)]);
    assert_eq!(only_violation(&m, &short), (ViolationKind::Grid, 0.5));
    // interpolation over the cell centre
    let x = g.interpolate(|p| p[0]);
    assert!((x.value(&cell) - 1.5).abs() < 1e-12);
}

#[test]
fn piecewise_linear_functions() {
    let mut m = Model::new();
    let x = m.continuous(-5.0, 5.0).unwrap();
    let y = m
        .add_piecewise_linear(x, &[0.0, 1.0, 3.0], &[0.0, 2.0, 0.0])
        .unwrap();
    assert_eq!(m.var_def(y).unwrap().lower, 0.0);
    assert_eq!(m.var_def(y).unwrap().upper, 2.0);
    assert!(feasible(&m, &[0.5, 1.0]));
    assert!(feasible(&m, &[2.0, 1.0]));
    let (kind, amount) = only_violation(&m, &[2.0, 1.5]);
    assert_eq!(kind, ViolationKind::PiecewiseLinear);
    assert!((amount - 0.5).abs() < 1e-12);
    // outside the breakpoints
    assert_eq!(
        only_violation(&m, &[4.0, 0.0]),
        (ViolationKind::PiecewiseLinear, 1.0)
    );
}
