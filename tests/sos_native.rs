//! Native SOS branching on sets whose members have no bounds at all, which
//! no binary encoding can take: random SOS1 and SOS2 models solved by
//! branch-and-bound, by outer approximation and by the default `auto`
//! encoding agree with the brute force over the sets' windows (one LP per
//! window, the members outside it fixed to zero).

use mixcone::{
    Constraint, EncodeError, EncodingOptions, LinExpr, Model, SolveOptions, SosEncoding, Status,
    Var,
};
use mixcone_highs::HighsBackend;
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct Recipe {
    width: usize,
    /// Per member: its cost `c`, its target `p` and the extra price of
    /// missing the target (`q = |c| + extra`).
    members: Vec<(f64, f64, f64)>,
    /// `sum x >= floor`.
    floor: f64,
}

fn recipe() -> impl Strategy<Value = Recipe> {
    (
        1usize..=2,
        prop::collection::vec((-2.0..2.0f64, -3.0..3.0f64, 0.2..2.0f64), 2..=6),
        -4.0..4.0f64,
    )
        .prop_map(|(width, members, floor)| Recipe {
            width,
            members,
            floor,
        })
}

/// Minimise `sum c x + q y` with `y >= |x - p|`, `sum x >= floor`, the
/// members `x` free; with the SOS set when `with_set`.
fn model(r: &Recipe, with_set: bool) -> (Model, Vec<Var>) {
    let mut m = Model::new();
    let x: Vec<Var> = r
        .members
        .iter()
        .map(|_| m.continuous(f64::NEG_INFINITY, f64::INFINITY).unwrap())
        .collect();
    let mut objective = LinExpr::new();
    for (&xi, &(c, p, extra)) in x.iter().zip(&r.members) {
        let y = m.continuous(0.0, f64::INFINITY).unwrap();
        m.add((y - xi).geq(-p)).unwrap();
        m.add((y + xi).geq(p)).unwrap();
        objective = objective + c * xi + (c.abs() + extra) * y;
    }
    m.add(x.iter().sum::<LinExpr>().geq(r.floor)).unwrap();
    if with_set {
        let weights: Vec<f64> = (0..x.len()).map(|i| i as f64).collect();
        let set = if r.width == 1 {
            Constraint::sos1(x.clone(), weights)
        } else {
            Constraint::sos2(x.clone(), weights)
        };
        m.add_named("set", set).unwrap();
    }
    m.minimize(objective).unwrap();
    (m, x)
}

/// The optimum over every window of the set: members outside it at zero.
fn brute_force(r: &Recipe) -> Option<f64> {
    let (m, x) = model(r, false);
    let n = x.len();
    (0..=n.saturating_sub(r.width))
        .filter_map(|start| {
            let mut fixed = m.clone();
            for (i, &xi) in x.iter().enumerate() {
                if i < start || i >= start + r.width {
                    fixed.set_bounds(xi, 0.0, 0.0).unwrap();
                }
            }
            let s = fixed
                .solve_with(&HighsBackend::default(), &SolveOptions::default())
                .unwrap();
            (s.status == Status::Optimal).then(|| s.objective.unwrap())
        })
        .min_by(f64::total_cmp)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn unbounded_members_solve_natively_to_the_brute_force_optimum(r in recipe()) {
        let (m, _) = model(&r, true);
        let log = EncodingOptions { sos: SosEncoding::Logarithmic, ..Default::default() };
        let refused = matches!(m.encode(&log), Err(EncodeError::UnboundedSosMember { .. }));
        prop_assert!(refused, "an encoding was built for members without bounds");
        let best = brute_force(&r).expect("the window at 0 is feasible: sum x >= floor has room");
        let native = EncodingOptions { sos: SosEncoding::Native, ..Default::default() };
        for name in ["bnb", "oa"] {
            let backend = mixcone::backends::by_name(name).unwrap();
            let s = m.solve_with_encoding(backend.as_ref(), &SolveOptions::default(), &native).unwrap();
            prop_assert_eq!(s.status, Status::Optimal, "{}", name);
            let value = s.objective.unwrap();
            prop_assert!((value - best).abs() <= 1e-5 * (1.0 + best.abs()), "{}: {} vs {}", name, value, best);
            prop_assert!(s.check.is_feasible(), "{}", name);
        }
        let s = m.solve().unwrap();
        prop_assert_eq!(s.status, Status::Optimal);
        prop_assert!((s.objective.unwrap() - best).abs() <= 1e-5 * (1.0 + best.abs()));
    }
}
