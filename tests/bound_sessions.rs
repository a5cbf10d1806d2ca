//! Bound sessions: one Clarabel solver re-solved under changing column
//! boxes (fixed columns substituted out, bounds turning infinite) gives the
//! answers of fresh solves, and on LPs the answers of HiGHS, whatever the
//! session's policy for iterative refinement and whether it drops the
//! fixed columns (`compress_share`); one HiGHS instance re-solved
//! under changing boxes gives the answers of fresh HiGHS solves.

use mixcone::{Backend, Constraint, LinExpr, Model, SolveOptions, StandardForm, Status};
use mixcone_clarabel::{ClarabelBackend, Refinement};
use mixcone_highs::HighsBackend;
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct Problem {
    n: usize,
    rows: Vec<(Vec<i32>, i32)>,
    objective: Vec<i32>,
    /// `||(x_0 - 1, x_1)|| <= x_{n-1} + 2`, when set.
    cone: bool,
}

/// How one column's box changes: kept, tightened, fixed, or opened below.
#[derive(Clone, Copy, Debug)]
enum Change {
    Keep,
    Tighten(f64, f64),
    Fix(f64),
    OpenBelow,
}

fn problem() -> impl Strategy<Value = Problem> {
    (3usize..6).prop_flat_map(|n| {
        (
            prop::collection::vec((prop::collection::vec(-3i32..4, n), -2i32..6), 1..4),
            prop::collection::vec(-4i32..5, n),
            any::<bool>(),
        )
            .prop_map(move |(rows, objective, cone)| Problem {
                n,
                rows,
                objective,
                cone,
            })
    })
}

fn change() -> impl Strategy<Value = Change> {
    prop_oneof![
        2 => Just(Change::Keep),
        2 => (0.0f64..1.0, 0.0f64..1.0).prop_map(|(a, b)| Change::Tighten(a.min(b), a.max(b))),
        3 => (0.0f64..1.0).prop_map(Change::Fix),
        1 => Just(Change::OpenBelow),
    ]
}

fn form_of(p: &Problem) -> StandardForm {
    let mut m = Model::new();
    let x: Vec<_> = (0..p.n).map(|_| m.continuous(-2.0, 3.0).unwrap()).collect();
    for (coefs, rhs) in &p.rows {
        let e: LinExpr = coefs.iter().zip(&x).map(|(&c, &v)| f64::from(c) * v).sum();
        m.add(e.leq(f64::from(*rhs))).unwrap();
    }
    if p.cone {
        m.add(Constraint::soc(x[p.n - 1] + 2.0, [x[0] - 1.0, x[1].into()]))
            .unwrap();
    }
    let e: LinExpr = p
        .objective
        .iter()
        .zip(&x)
        .map(|(&c, &v)| f64::from(c) * v)
        .sum();
    m.minimize(e).unwrap();
    m.lower().unwrap().form
}

/// The box of `changes` applied to the form's own bounds.
fn box_of(form: &StandardForm, changes: &[Change]) -> (Vec<f64>, Vec<f64>) {
    let (mut lower, mut upper) = (form.col_lower.clone(), form.col_upper.clone());
    for (j, c) in changes.iter().enumerate() {
        let (l, u) = (form.col_lower[j], form.col_upper[j]);
        let at = |t: f64| l + t * (u - l);
        match *c {
            Change::Keep => {}
            Change::Tighten(a, b) => (lower[j], upper[j]) = (at(a), at(b)),
            Change::Fix(t) => (lower[j], upper[j]) = (at(t), at(t)),
            Change::OpenBelow => lower[j] = f64::NEG_INFINITY,
        }
    }
    (lower, upper)
}

/// `form` with its column box replaced by `[lower, upper]`.
fn within(form: &StandardForm, lower: &[f64], upper: &[f64]) -> StandardForm {
    let mut f = form.clone();
    f.col_lower = lower.to_vec();
    f.col_upper = upper.to_vec();
    f
}

fn close(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= 1e-5 * (1.0 + a.abs().max(b.abs())),
        _ => false,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_reused_session_answers_as_fresh_solves_do(
        p in problem(),
        boxes in prop::collection::vec(prop::collection::vec(change(), 5), 1..6),
        refinement in prop_oneof![
            Just(Refinement::Always),
            Just(Refinement::OnTrouble),
            Just(Refinement::Never),
        ],
        compress_share in prop_oneof![Just(0.0), Just(0.6), Just(1.0)],
    ) {
        let form = form_of(&p);
        // the fresh solves refine every KKT solve and keep every column,
        // the session refines and drops fixed columns as drawn
        let clarabel = ClarabelBackend {
            refinement: Refinement::Always,
            compress_share: 0.0,
            ..Default::default()
        };
        let in_session = ClarabelBackend { refinement, compress_share, ..Default::default() };
        let options = SolveOptions::default();
        let mut session = in_session.session(&form).unwrap();
        for changes in &boxes {
            let (lower, upper) = box_of(&form, &changes[..form.num_cols()]);
            let reused = session.solve_within(&lower, &upper, &options).unwrap();
            let fresh_form = within(&form, &lower, &upper);
            let fresh = clarabel.solve(&fresh_form, &options).unwrap();
            let both_proven = reused.status.is_definitive() && fresh.status.is_definitive();
            if both_proven || compress_share == 0.0 {
                prop_assert_eq!(reused.status, fresh.status, "{:?} {:?}", lower, upper);
            }
            // else a compressed box, whose interior-point run differs, may
            // prove what the full one leaves in numerical trouble or the
            // other way round (an infeasibility certificate's residual on a
            // column without bounds): never two different proofs
            if reused.status == Status::Optimal {
                prop_assert!(close(reused.objective, fresh.objective), "{:?} vs {:?}", reused.objective, fresh.objective);
                let x = reused.x.as_ref().unwrap();
                for j in 0..x.len() {
                    if lower[j] == upper[j] {
                        prop_assert_eq!(x[j], lower[j], "a fixed column keeps its value");
                    }
                }
                prop_assert!(fresh_form.max_violation(x) <= 1e-6, "violation {}", fresh_form.max_violation(x));
                prop_assert!(close(Some(fresh_form.objective_value(x)), reused.objective));
            }
            if !p.cone {
                let highs = HighsBackend::default().solve(&fresh_form, &options).unwrap();
                if reused.status.is_definitive() && highs.status.is_definitive() {
                    prop_assert_eq!(reused.status, highs.status);
                    if highs.status == Status::Optimal {
                        prop_assert!(close(reused.objective, highs.objective), "{:?} vs HiGHS {:?}", reused.objective, highs.objective);
                    }
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_reused_highs_session_answers_as_fresh_highs_solves_do(
        p in problem(),
        boxes in prop::collection::vec(prop::collection::vec(change(), 5), 1..8),
    ) {
        let p = Problem { cone: false, ..p };
        let form = form_of(&p);
        let highs = HighsBackend::default();
        let options = SolveOptions::default();
        let mut session = highs.session(&form).unwrap();
        for changes in &boxes {
            let (lower, upper) = box_of(&form, &changes[..form.num_cols()]);
            let reused = session.solve_within(&lower, &upper, &options).unwrap();
            let fresh_form = within(&form, &lower, &upper);
            let fresh = highs.solve(&fresh_form, &options).unwrap();
            prop_assert_eq!(reused.status, fresh.status, "{:?} {:?}", lower, upper);
            if reused.status == Status::Optimal {
                prop_assert!(close(reused.objective, fresh.objective), "{:?} vs {:?}", reused.objective, fresh.objective);
                let x = reused.x.as_ref().unwrap();
                prop_assert!(fresh_form.max_violation(x) <= 1e-6, "violation {}", fresh_form.max_violation(x));
            }
        }
    }
}

#[test]
fn an_empty_box_is_infeasible_and_a_wrong_length_an_error() {
    let p = Problem {
        n: 3,
        rows: vec![(vec![1, 1, 1], 2)],
        objective: vec![1, -1, 0],
        cone: true,
    };
    let form = form_of(&p);
    let clarabel = ClarabelBackend::default();
    let mut session = clarabel.session(&form).unwrap();
    let options = SolveOptions::default();
    let (mut lower, upper) = (form.col_lower.clone(), form.col_upper.clone());
    lower[1] = upper[1] + 1.0;
    let s = session.solve_within(&lower, &upper, &options).unwrap();
    assert_eq!(s.status, Status::Infeasible);
    assert!(session.solve_within(&lower[..2], &upper, &options).is_err());
    lower[1] = f64::NAN;
    assert!(session.solve_within(&lower, &upper, &options).is_err());
    // and the session still answers a good box afterwards
    let s = session
        .solve_within(&form.col_lower, &form.col_upper, &options)
        .unwrap();
    assert_eq!(s.status, Status::Optimal);
}

/// A box Clarabel proved infeasible leaves its certificate in the session:
/// a smaller box of the same conflict is refuted without a run, and a box
/// outside it is still solved.
#[test]
fn a_kept_certificate_refutes_a_later_box_without_a_run() {
    // x0 + x1 <= 1 with ||(x0 - 1, x1)|| <= x2 + 2 over [-2, 3]^3
    let p = Problem {
        n: 3,
        rows: vec![(vec![1, 1, 0], 1)],
        objective: vec![0, 0, 1],
        cone: true,
    };
    let form = form_of(&p);
    let clarabel = ClarabelBackend::default();
    let mut session = clarabel.session(&form).unwrap();
    let options = SolveOptions::default();
    let (mut lower, mut upper) = (form.col_lower.clone(), form.col_upper.clone());
    // x0 >= 2 and x1 >= 0 break the row
    (lower[0], lower[1]) = (2.0, 0.0);
    let first = session.solve_within(&lower, &upper, &options).unwrap();
    assert_eq!(first.status, Status::Infeasible);
    assert!(first.iterations > 0);
    (lower[0], upper[2]) = (2.5, 1.0);
    let second = session.solve_within(&lower, &upper, &options).unwrap();
    assert_eq!(second.status, Status::Infeasible);
    assert_eq!(second.iterations, 0, "refuted by the kept certificate");
    (lower[0], lower[1]) = (0.5, 0.0);
    let third = session.solve_within(&lower, &upper, &options).unwrap();
    assert_eq!(third.status, Status::Optimal);
    assert!(third.iterations > 0);
}

/// A case the property found: after a box with one column fixed and
/// another open below, HiGHS's dual simplex from the kept basis ended
/// without a verdict on the next, unbounded box, where a cold solve proves
/// it unbounded. The session solves such a box once more from a new
/// instance.
#[test]
fn a_highs_session_decides_an_unbounded_box_after_a_warm_start() {
    let p = Problem {
        n: 4,
        rows: vec![(vec![-1, 1, 2, 0], 0), (vec![3, 1, -2, 0], 5)],
        objective: vec![0, 1, -2, 0],
        cone: false,
    };
    let boxes = [
        [
            Change::Keep,
            Change::Fix(0.966_694_176_974_297_8),
            Change::OpenBelow,
            Change::Keep,
        ],
        [Change::Keep, Change::OpenBelow, Change::Keep, Change::Keep],
    ];
    let form = form_of(&p);
    let highs = HighsBackend::default();
    let options = SolveOptions::default();
    let mut session = highs.session(&form).unwrap();
    for changes in &boxes {
        let (lower, upper) = box_of(&form, changes);
        let reused = session.solve_within(&lower, &upper, &options).unwrap();
        let fresh = highs
            .solve(&within(&form, &lower, &upper), &options)
            .unwrap();
        assert_eq!(reused.status, fresh.status, "{lower:?} {upper:?}");
    }
}

/// A chain LP of `n` columns: minimise the sum subject to
/// `x_j + x_{j+1} >= 1`, `x` in `[0, 2]`.
fn chain(n: usize) -> StandardForm {
    let mut triplets = Vec::new();
    for j in 0..n - 1 {
        triplets.push((j, j, 1.0));
        triplets.push((j, j + 1, 1.0));
    }
    StandardForm {
        objective: vec![1.0; n],
        col_lower: vec![0.0; n],
        col_upper: vec![2.0; n],
        integer: vec![false; n],
        rows: mixcone_api::CscMatrix::from_triplets(n - 1, n, &triplets).unwrap(),
        row_lower: vec![1.0; n - 1],
        row_upper: vec![f64::INFINITY; n - 1],
        ..Default::default()
    }
}

#[test]
fn a_highs_session_gives_each_solve_the_whole_time_limit() {
    // HiGHS's clock runs on across the solves of one instance: without a
    // reset, the solves after the first few milliseconds would all end at
    // the limit
    let form = chain(400);
    let highs = HighsBackend::default();
    let options = SolveOptions {
        time_limit: Some(0.05),
        ..Default::default()
    };
    let mut session = highs.session(&form).unwrap();
    let start = std::time::Instant::now();
    let mut solves = 0;
    while start.elapsed().as_secs_f64() < 0.5 || solves < 20 {
        let (lower, mut upper) = (form.col_lower.clone(), form.col_upper.clone());
        upper[solves % 400] = 0.0;
        let s = session.solve_within(&lower, &upper, &options).unwrap();
        assert_eq!(s.status, Status::Optimal, "solve {solves}");
        solves += 1;
    }
}

#[test]
fn a_highs_row_session_answers_as_a_fresh_solve_with_the_rows() {
    let form = chain(6);
    let highs = HighsBackend::default();
    let mut session = highs.row_session(&form).unwrap().unwrap();
    let options = SolveOptions::default();
    let (lower, upper) = (form.col_lower.clone(), form.col_upper.clone());
    let before = session.solve_within(&lower, &upper, &options).unwrap();
    assert!((before.objective.unwrap() - 3.0).abs() < 1e-9);
    // sum x >= 4 and x_1 <= 0.2 raise the optimum to 4
    let rows = [
        mixcone_api::LinearRow {
            terms: (0..6).map(|j| (j, 1.0)).collect(),
            lower: 4.0,
            upper: f64::INFINITY,
        },
        mixcone_api::LinearRow {
            terms: vec![(1, 1.0)],
            lower: f64::NEG_INFINITY,
            upper: 0.2,
        },
    ];
    session.add_rows(&rows).unwrap();
    assert_eq!(session.num_rows(), 7);
    let mut with_rows = form.clone();
    let mut triplets: Vec<(usize, usize, f64)> = form.rows.triplets().collect();
    for (k, row) in rows.iter().enumerate() {
        triplets.extend(row.terms.iter().map(|&(j, a)| (5 + k, j, a)));
        with_rows.row_lower.push(row.lower);
        with_rows.row_upper.push(row.upper);
    }
    with_rows.rows = mixcone_api::CscMatrix::from_triplets(7, 6, &triplets).unwrap();
    let fresh = highs.solve(&with_rows, &options).unwrap();
    for (lo, up) in [
        (lower.clone(), upper.clone()),
        (lower.clone(), vec![1.0; 6]),
    ] {
        let reused = session.solve_within(&lo, &up, &options).unwrap();
        let fresh = highs
            .solve(&within(&with_rows, &lo, &up), &options)
            .unwrap();
        assert_eq!(reused.status, fresh.status);
        assert!(
            close(reused.objective, fresh.objective),
            "{reused:?} vs {fresh:?}"
        );
    }
    assert!(fresh.objective.unwrap() > before.objective.unwrap() + 0.1);
    // a row naming a column beyond the program's is refused, and kept out
    let bad = mixcone_api::LinearRow {
        terms: vec![(6, 1.0)],
        lower: 0.0,
        upper: 1.0,
    };
    assert!(session.add_rows(&[bad]).is_err());
    assert_eq!(session.num_rows(), 7);
}
