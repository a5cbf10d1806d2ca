//! Every binary encoding of SOS1 and SOS2 sets, proved against the original
//! set by a MILP solver (HiGHS), for random sizes and member bounds:
//! - every point of the original set has a completion in the encoded
//!   model, and the completion lifts back to the point;
//! - a point that breaks the set (two members too far apart, or three
//!   nonzero) has none: the projection of the encoded model is the set;
//! - optimising over an interpolation row gives the brute-force optimum
//!   over the segments, for every encoding and for native branching.

mod common;

use mixcone::{
    Constraint, EncodeError, EncodingOptions, LinExpr, Model, SolveOptions, SosEncoding, Status,
    Var,
};
use mixcone_highs::HighsBackend;
use proptest::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Members {
    /// In [0, 1], summing to 1.
    Convex,
    /// In [0, 1 + i].
    Nonnegative,
    /// In [-1 - i, 1 + i].
    Signed,
}

fn members() -> impl Strategy<Value = Members> {
    prop_oneof![
        Just(Members::Convex),
        Just(Members::Nonnegative),
        Just(Members::Signed)
    ]
}

fn upper(kind: Members, i: usize) -> f64 {
    if kind == Members::Convex {
        1.0
    } else {
        1.0 + i as f64
    }
}

/// An SOS1 (`width` 1) or SOS2 (`width` 2) over `n` members in weight order.
fn sos_model(width: usize, n: usize, kind: Members) -> (Model, Vec<Var>) {
    let mut m = Model::new();
    let vars: Vec<Var> = (0..n)
        .map(|i| {
            let up = upper(kind, i);
            let lo = if kind == Members::Signed { -up } else { 0.0 };
            m.continuous(lo, up).unwrap()
        })
        .collect();
    if kind == Members::Convex {
        m.add(vars.iter().sum::<LinExpr>().equals(1.0)).unwrap();
    }
    let weights: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let c = if width == 1 {
        Constraint::sos1(vars.clone(), weights)
    } else {
        Constraint::sos2(vars.clone(), weights)
    };
    m.add(c).unwrap();
    (m, vars)
}

/// Whether the encoded model has a point whose original part is `p`; the
/// completion found lifts back to `p`.
fn completes(enc: &mixcone::Encoded, p: &[f64]) -> bool {
    let mut fixed = enc.model.clone();
    for (i, &v) in p.iter().enumerate() {
        let var = fixed.var_at(i).unwrap();
        fixed.set_bounds(var, v, v).unwrap();
    }
    let s = fixed
        .solve_with(&HighsBackend::default(), &SolveOptions::default())
        .unwrap();
    match s.status {
        Status::Optimal => {
            let lifted = enc.lift(s.values.as_ref().unwrap());
            assert!(lifted.iter().zip(p).all(|(a, b)| (a - b).abs() < 1e-9));
            true
        }
        Status::Infeasible => false,
        other => panic!("unexpected status {other}"),
    }
}

/// A point of the set: the window at `start` carrying `t` and `1 - t` (of
/// the members' tops, or as weights).
fn inside(width: usize, n: usize, kind: Members, start: usize, t: f64) -> Vec<f64> {
    let mut p = vec![0.0; n];
    let share = if width == 1 {
        vec![1.0]
    } else {
        vec![t, 1.0 - t]
    };
    for (k, s) in share.into_iter().enumerate() {
        let i = start + k;
        p[i] = if kind == Members::Convex {
            s
        } else {
            let sign = if kind == Members::Signed && i % 2 == 1 {
                -1.0
            } else {
                1.0
            };
            sign * s.max(0.25) * upper(kind, i)
        };
    }
    p
}

/// A point outside the set: members `i` and `j` nonzero with `j - i >= width`.
fn outside(n: usize, kind: Members, i: usize, j: usize) -> Vec<f64> {
    let mut p = vec![0.0; n];
    for k in [i, j] {
        p[k] = if kind == Members::Convex {
            0.5
        } else {
            0.5 * upper(kind, k)
        };
    }
    p
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn every_encoding_projects_onto_the_set(
        width in 1usize..=2,
        n in 2usize..=11,
        kind in members(),
        start in any::<prop::sample::Index>(),
        pair in any::<(prop::sample::Index, prop::sample::Index)>(),
        t in 0.0..1.0f64,
    ) {
        let (m, _) = sos_model(width, n, kind);
        for encoding in SosEncoding::BINARY {
            let opts = EncodingOptions { sos: encoding, ..Default::default() };
            let enc = match m.encode(&opts) {
                Err(EncodeError::NeedsConvexWeights { encoding: name, .. }) => {
                    prop_assert!(kind != Members::Convex && encoding.needs_convex_weights());
                    prop_assert_eq!(name, encoding.name());
                    continue;
                }
                other => other.unwrap(),
            };
            prop_assert!(enc.model.lower().is_ok());
            let s = start.index(n + 1 - width);
            let p = inside(width, n, kind, s, t);
            prop_assert!(m.check(&p, 1e-9).unwrap().is_feasible());
            prop_assert!(completes(&enc, &p), "{:?}: {:?} has no completion", encoding, p);
            if n > width {
                let i = pair.0.index(n - width);
                let j = i + width + pair.1.index(n - width - i);
                let q = outside(n, kind, i, j);
                prop_assert!(!m.check(&q, 1e-9).unwrap().is_feasible());
                prop_assert!(!completes(&enc, &q), "{:?}: {:?} completes", encoding, q);
            }
            if width == 2 && n >= 3 {
                // three consecutive members nonzero
                let i = pair.0.index(n - 2);
                let mut q = vec![0.0; n];
                let value = if kind == Members::Convex { 1.0 / 3.0 } else { 0.5 };
                q[i..i + 3].fill(value);
                prop_assert!(!completes(&enc, &q), "{:?}: {:?} completes", encoding, q);
            }
        }
    }

    #[test]
    fn interpolation_optima_agree_with_the_segments(
        n in 3usize..=9,
        steps in prop::collection::vec(0.2..2.0f64, 8),
        costs in prop::collection::vec(-3.0..3.0f64, 9),
        t in 0.01..0.99f64,
    ) {
        let mut xs = vec![0.0];
        for s in &steps[..n - 1] {
            xs.push(xs.last().unwrap() + s);
        }
        let target = t * xs[n - 1];
        let (mut m, lambda) = sos_model(2, n, Members::Convex);
        let at: LinExpr = lambda.iter().zip(&xs).map(|(&l, &x)| (l, x)).collect();
        m.add(at.equals(target)).unwrap();
        let cost: LinExpr = lambda.iter().zip(&costs).map(|(&l, &c)| (l, c)).collect();
        m.minimize(cost).unwrap();
        // brute force: the segment holding the target fixes the weights
        let best = (0..n - 1)
            .filter(|&s| xs[s] <= target && target <= xs[s + 1])
            .map(|s| {
                let u = (target - xs[s]) / (xs[s + 1] - xs[s]);
                (1.0 - u) * costs[s] + u * costs[s + 1]
            })
            .fold(f64::INFINITY, f64::min);
        for encoding in SosEncoding::BINARY {
            let opts = EncodingOptions { sos: encoding, ..Default::default() };
            let s = m.solve_with_encoding(&HighsBackend::default(), &SolveOptions::default(), &opts).unwrap();
            prop_assert_eq!(s.status, Status::Optimal, "{:?}", encoding);
            // HiGHS's feasibility tolerances (1e-6 on an integer, 1e-7 on a
            // row) let its optimum sit a little below, by up to about
            // 1e-5 here (a weight leaking across a segment of slope up to
            // 30); never above: a point the encoding wrongly excludes
            // would raise it, one it wrongly admits lowers it by far more
            let objective = s.objective.unwrap();
            let scale = 1.0 + best.abs();
            prop_assert!(objective <= best + 1e-6 * scale, "{:?}: {} above {}", encoding, objective, best);
            prop_assert!(objective >= best - 1e-4 * scale, "{:?}: {} below {}", encoding, objective, best);
        }
        let native = EncodingOptions { sos: SosEncoding::Native, ..Default::default() };
        for name in ["bnb", "oa"] {
            let backend = mixcone::backends::by_name(name).unwrap();
            let s = m.solve_with_encoding(backend.as_ref(), &SolveOptions::default(), &native).unwrap();
            prop_assert_eq!(s.status, Status::Optimal, "native {}", name);
            prop_assert!((s.objective.unwrap() - best).abs() < 1e-5, "native {}: {} vs {}", name, s.objective.unwrap(), best);
        }
    }
}
