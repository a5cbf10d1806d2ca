//! Conic-certificate cuts of a Clarabel session: every row holds at every
//! point of the form, whatever box the solve had; the rows of an
//! infeasibility certificate, with the form's linear rows, refute its box.

use mixcone::{Backend, Constraint, LinExpr, Model, SolveOptions, StandardForm, Status};
use mixcone_api::LinearRow;
use mixcone_clarabel::ClarabelBackend;
use mixcone_highs::HighsBackend;
use proptest::prelude::*;

/// Columns in `[-2, 3]`, the linear rows `coefs . x <= rhs`, and the cones
/// `||(x_0 - 1, x_1)|| <= x_{n-1} + 2` and `||(x_1, x_2 - 1)|| <= 2 - x_0`.
fn form_of(n: usize, rows: &[(Vec<i32>, i32)]) -> StandardForm {
    let mut m = Model::new();
    let x: Vec<_> = (0..n).map(|_| m.continuous(-2.0, 3.0).unwrap()).collect();
    for (coefs, rhs) in rows {
        let e: LinExpr = coefs.iter().zip(&x).map(|(&c, &v)| f64::from(c) * v).sum();
        m.add(e.leq(f64::from(*rhs))).unwrap();
    }
    m.add(Constraint::soc(x[n - 1] + 2.0, [x[0] - 1.0, x[1].into()]))
        .unwrap();
    m.add(Constraint::soc(2.0 - x[0], [x[1].into(), x[2] - 1.0]))
        .unwrap();
    m.minimize(LinExpr::from(x[0])).unwrap();
    m.lower().unwrap().form
}

/// Points of `form` over its own box: the optima of `±x_j` for every
/// column, those Clarabel solves to within 1e-8 of the form.
fn points_of(form: &StandardForm) -> Vec<Vec<f64>> {
    let clarabel = ClarabelBackend::default();
    let mut points = Vec::new();
    for j in 0..form.num_cols() {
        for sign in [1.0, -1.0] {
            let mut f = form.clone();
            f.objective = vec![0.0; form.num_cols()];
            f.objective[j] = sign;
            let s = clarabel.solve(&f, &SolveOptions::default()).unwrap();
            if let (Status::Optimal, Some(x)) = (s.status, s.x) {
                if form.max_violation(&x) <= 1e-8 {
                    points.push(x);
                }
            }
        }
    }
    points
}

/// How far `x` is beyond `row`, relative to the row's size there.
fn excess(row: &LinearRow, x: &[f64]) -> f64 {
    let value: f64 = row.terms.iter().map(|&(j, a)| a * x[j]).sum();
    let size: f64 = row
        .terms
        .iter()
        .map(|&(j, a)| (a * x[j]).abs())
        .sum::<f64>()
        + row.upper.abs();
    (value - row.upper) / (1.0 + size)
}

/// A box inside `[-2, 3]^n` from fractions `(a, b)` per column.
fn box_of(n: usize, cuts: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
    let at = |t: f64| -2.0 + 5.0 * t;
    let lower = (0..n).map(|j| at(cuts[j].0.min(cuts[j].1))).collect();
    let upper = (0..n).map(|j| at(cuts[j].0.max(cuts[j].1))).collect();
    (lower, upper)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn every_certificate_cut_holds_at_every_point_of_the_form(
        n in 3usize..6,
        rows in prop::collection::vec((prop::collection::vec(-3i32..4, 5), -2i32..6), 0..3),
        boxes in prop::collection::vec(prop::collection::vec((0.0f64..1.0, 0.0f64..1.0), 5), 1..6),
        objective in prop::collection::vec(-3i32..4, 5),
    ) {
        let rows: Vec<(Vec<i32>, i32)> = rows.into_iter().map(|(c, r)| (c[..n].to_vec(), r)).collect();
        let mut form = form_of(n, &rows);
        form.objective = (0..form.num_cols())
            .map(|j| objective.get(j).map_or(0.0, |&c| f64::from(c)))
            .collect();
        let points = points_of(&form);
        let clarabel = ClarabelBackend::default();
        let mut session = clarabel.session(&form).unwrap();
        for b in &boxes {
            let (mut lower, mut upper) = box_of(n, b);
            lower.resize(form.num_cols(), f64::NEG_INFINITY);
            upper.resize(form.num_cols(), f64::INFINITY);
            for j in n..form.num_cols() {
                (lower[j], upper[j]) = (form.col_lower[j], form.col_upper[j]);
            }
            let s = session.solve_within(&lower, &upper, &SolveOptions::default()).unwrap();
            let cuts = session.certificate_cuts();
            if !matches!(s.status, Status::Optimal | Status::Infeasible) {
                continue;
            }
            for row in &cuts {
                prop_assert!(row.terms.iter().all(|t| t.0 < form.num_cols() && t.1.is_finite()));
                for x in &points {
                    prop_assert!(excess(row, x) <= 1e-7, "{row:?} cuts off {x:?} ({})", excess(row, x));
                }
            }
        }
    }
}

/// The form's linear rows with `cuts` added, over the box `[lower, upper]`,
/// as HiGHS solves it (the cones dropped).
fn linear_part_with(
    form: &StandardForm,
    cuts: &[LinearRow],
    lower: &[f64],
    upper: &[f64],
) -> Status {
    let mut f = form.clone();
    f.cones = Default::default();
    f.col_lower = lower.to_vec();
    f.col_upper = upper.to_vec();
    let mut triplets: Vec<(usize, usize, f64)> = form.rows.triplets().collect();
    for (k, row) in cuts.iter().enumerate() {
        let r = form.num_rows() + k;
        triplets.extend(row.terms.iter().map(|&(j, a)| (r, j, a)));
        f.row_lower.push(row.lower);
        f.row_upper.push(row.upper);
    }
    f.rows = mixcone_api::CscMatrix::from_triplets(f.row_lower.len(), form.num_cols(), &triplets)
        .unwrap();
    HighsBackend::default()
        .solve(&f, &SolveOptions::default())
        .unwrap()
        .status
}

#[test]
fn the_cuts_of_an_infeasible_box_refute_it_without_the_cones() {
    // x_0 <= -1 leaves the second cone room (2 - x_0 >= 3) but the first
    // needs x_3 + 2 >= |x_0 - 1| >= 2 while x_3 <= -0.5 gives 1.5
    let form = form_of(4, &[]);
    let (mut lower, mut upper) = (form.col_lower.clone(), form.col_upper.clone());
    upper[0] = -1.0;
    upper[3] = -0.5;
    assert_eq!(
        linear_part_with(&form, &[], &lower, &upper),
        Status::Optimal,
        "the box meets the linear rows"
    );
    let clarabel = ClarabelBackend::default();
    let mut session = clarabel.session(&form).unwrap();
    let s = session
        .solve_within(&lower, &upper, &SolveOptions::default())
        .unwrap();
    assert_eq!(s.status, Status::Infeasible);
    let cuts = session.certificate_cuts();
    assert!(!cuts.is_empty());
    assert_eq!(
        linear_part_with(&form, &cuts, &lower, &upper),
        Status::Infeasible
    );
    // the same cuts leave a feasible box feasible
    lower[0] = 0.0;
    upper[0] = 1.0;
    upper[3] = 3.0;
    assert_eq!(
        linear_part_with(&form, &cuts, &lower, &upper),
        Status::Optimal
    );
    // a second solve of the same box is refuted by the kept certificate,
    // whose row refutes it too
    lower[0] = -2.0;
    upper[0] = -1.0;
    upper[3] = -0.5;
    let again = session
        .solve_within(&lower, &upper, &SolveOptions::default())
        .unwrap();
    assert_eq!(again.status, Status::Infeasible);
    assert_eq!(again.iterations, 0, "refuted by the kept certificate");
    let kept = session.certificate_cuts();
    assert_eq!(kept.len(), 1);
    assert_eq!(
        linear_part_with(&form, &kept, &lower, &upper),
        Status::Infeasible
    );
}
