//! A model survives the JSON round trip unchanged (proptest on random models).

use mixcone::{Constraint, LinExpr, Model, Var, VarDef};
use proptest::prelude::*;

/// One constraint of a recipe: kind, terms, constant, width, named.
type ConstraintRecipe = (u8, Vec<(usize, f64)>, f64, f64, bool);

/// A recipe for a random model, turned into a model by `build`.
#[derive(Clone, Debug)]
struct Recipe {
    vars: Vec<(u8, f64, f64, bool)>,
    constraints: Vec<ConstraintRecipe>,
    objective: Vec<(usize, f64)>,
    maximize: bool,
}

fn bound() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NEG_INFINITY),
        Just(f64::INFINITY),
        -100.0..100.0f64
    ]
}

fn recipe() -> impl Strategy<Value = Recipe> {
    let var = (0u8..3, bound(), bound(), any::<bool>());
    let terms = prop::collection::vec((0usize..64, -10.0..10.0f64), 1..6);
    let constraint = (
        0u8..9,
        terms.clone(),
        -5.0..5.0f64,
        0.0..5.0f64,
        any::<bool>(),
    );
    (
        prop::collection::vec(var, 3..12),
        prop::collection::vec(constraint, 0..12),
        terms,
        any::<bool>(),
    )
        .prop_map(|(vars, constraints, objective, maximize)| Recipe {
            vars,
            constraints,
            objective,
            maximize,
        })
}

fn build(r: &Recipe) -> Model {
    let mut m = Model::new();
    let mut handles: Vec<Var> = Vec::new();
    for (i, &(kind, a, b, named)) in r.vars.iter().enumerate() {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        let mut def = match kind {
            0 => VarDef::continuous().bounds(lo, hi),
            1 => VarDef::integer().bounds(lo, hi),
            _ => VarDef::binary(),
        };
        if named {
            def = def.named(format!("v{i}"));
        }
        if let Ok(v) = m.add_var(def) {
            handles.push(v);
        }
    }
    if handles.is_empty() {
        // every drawn variable was refused (e.g. an integer with both bounds
        // infinite): the constraints still need one to refer to
        handles.push(m.continuous(0.0, 1.0).unwrap());
    }
    let n = handles.len();
    let expr = |terms: &[(usize, f64)], c: f64| -> LinExpr {
        let mut e: LinExpr = terms.iter().map(|&(i, k)| (handles[i % n], k)).collect();
        e.add_constant(c);
        e
    };
    let binaries: Vec<Var> = m
        .vars()
        .filter(|&v| m.var_def(v).unwrap().kind == mixcone::VarKind::Binary)
        .collect();
    for (j, (kind, terms, c, width, named)) in r.constraints.iter().enumerate() {
        let e = expr(terms, *c);
        let distinct: Vec<Var> = {
            let mut vs: Vec<Var> = terms.iter().map(|&(i, _)| handles[i % n]).collect();
            vs.sort();
            vs.dedup();
            vs
        };
        let weights: Vec<f64> = (0..distinct.len()).map(|k| k as f64 * 1.5 - 2.0).collect();
        let c: Constraint = match kind {
            0 => e.leq(*width).into(),
            1 => e.between(-*width, *width).into(),
            2 => Constraint::soc(
                e.clone() + *width,
                [e.clone() * 0.5, LinExpr::from(handles[0])],
            ),
            3 => Constraint::rotated_soc(e.clone(), LinExpr::from(handles[1 % n]), [e * 2.0]),
            4 => Constraint::sos1(distinct, weights),
            5 => Constraint::sos2(distinct, weights),
            6 if !binaries.is_empty() => {
                Constraint::indicator(binaries[j % binaries.len()], *named, e.geq(*c))
            }
            7 if !binaries.is_empty() => {
                Constraint::big_m(binaries[j % binaries.len()], !*named, e.leq(0.0), *width)
            }
            _ => e.equals(*c).into(),
        };
        let _ = if *named {
            m.add_named(format!("c{j}"), c)
        } else {
            m.add(c)
        };
    }
    if r.constraints.len() % 3 == 1 {
        let _ = m.add_grid(vec![vec![0.0, 1.0, 2.5], vec![-1.0, 1.0]]);
    }
    if r.constraints.len() % 4 == 2 {
        let _ = m.add_piecewise_linear(handles[0], &[0.0, 1.0, 2.0], &[1.0, -1.0, 3.0]);
    }
    let obj = expr(&r.objective, 1.25);
    if r.maximize {
        m.maximize(obj).unwrap();
    } else {
        m.minimize(obj).unwrap();
    }
    m
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn json_round_trip_preserves_the_model(r in recipe(), point in prop::collection::vec(-3.0..3.0f64, 64)) {
        let m = build(&r);
        let text = m.to_json();
        let back = Model::from_json(&text).unwrap();
        // the same document again
        prop_assert_eq!(back.to_json(), text);
        // the same parts
        prop_assert_eq!(back.num_vars(), m.num_vars());
        for (a, b) in m.constraints().iter().zip(back.constraints()) {
            prop_assert_eq!(a.kind_name(), b.kind_name());
            let ia: Vec<usize> = a.vars().iter().map(|v| v.index()).collect();
            let ib: Vec<usize> = b.vars().iter().map(|v| v.index()).collect();
            prop_assert_eq!(ia, ib);
        }
        prop_assert_eq!(back.num_constraints(), m.num_constraints());
        prop_assert_eq!(back.stats(), m.stats());
        prop_assert_eq!(back.sense(), m.sense());
        for (a, b) in m.vars().zip(back.vars()) {
            prop_assert_eq!(m.var_def(a), back.var_def(b));
        }
        for i in 0..m.num_constraints() {
            prop_assert_eq!(m.constraint_name(i), back.constraint_name(i));
        }
        // the same meaning
        let values = &point[..m.num_vars()];
        prop_assert_eq!(m.check(values, 1e-9).unwrap(), back.check(values, 1e-9).unwrap());
        prop_assert_eq!(m.objective_value(values), back.objective_value(values));
        match (m.lower(), back.lower()) {
            (Ok(a), Ok(b)) => prop_assert_eq!(a, b),
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            (a, b) => prop_assert!(false, "lowering differs: {:?} vs {:?}", a.is_ok(), b.is_ok()),
        }
    }
}
