//! Every kind of bad input gets its typed error, and nothing is added when it does.

use mixcone::{Constraint, LinExpr, Model, ModelError, VarDef};

fn model3() -> (Model, [mixcone::Var; 3]) {
    let mut m = Model::new();
    let x = m.continuous(0.0, 1.0).unwrap();
    let y = m.continuous(0.0, 1.0).unwrap();
    let b = m.binary().unwrap();
    (m, [x, y, b])
}

#[test]
fn nan_and_infinite_coefficients_are_refused() {
    let (mut m, [x, y, _]) = model3();
    let e = m
        .add((LinExpr::from(x) * f64::NAN + y).leq(1.0))
        .unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    let e = m.add((f64::INFINITY * x).leq(1.0)).unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    let e = m.add((x + f64::NEG_INFINITY).leq(1.0)).unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    let e = m.add(x.leq(f64::NAN)).unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    let e = m.minimize(x * f64::NAN).unwrap_err();
    assert!(
        matches!(e, ModelError::NonFinite { ref place, .. } if place == "objective"),
        "{e}"
    );
    let e = m.continuous(f64::NAN, 1.0).unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    assert_eq!(m.num_constraints(), 0);
    assert_eq!(m.num_vars(), 3);
}

#[test]
fn infinite_row_bounds_are_allowed_but_must_be_ordered() {
    let (mut m, [x, _, _]) = model3();
    m.add(LinExpr::from(x).between(f64::NEG_INFINITY, f64::INFINITY))
        .unwrap();
    let e = m.add(LinExpr::from(x).between(2.0, 1.0)).unwrap_err();
    assert!(matches!(e, ModelError::InvalidBounds { .. }), "{e}");
    let e = m
        .add(LinExpr::from(x).between(f64::INFINITY, f64::INFINITY))
        .unwrap_err();
    assert!(matches!(e, ModelError::InvalidBounds { .. }), "{e}");
}

#[test]
fn bad_variable_bounds() {
    let mut m = Model::new();
    let e = m.continuous(2.0, 1.0).unwrap_err();
    assert!(
        matches!(e, ModelError::InvalidBounds { lower, upper, .. } if lower == 2.0 && upper == 1.0)
    );
    let e = m.continuous(f64::INFINITY, f64::INFINITY).unwrap_err();
    assert!(matches!(e, ModelError::InvalidBounds { .. }));
    let e = m.add_var(VarDef::binary().bounds(0.0, 2.0)).unwrap_err();
    assert!(matches!(e, ModelError::BinaryBounds { .. }), "{e}");
    let e = m.add_var(VarDef::binary().bounds(-1.0, 1.0)).unwrap_err();
    assert!(matches!(e, ModelError::BinaryBounds { .. }), "{e}");
    // a binary fixed at 1 is fine
    m.add_var(VarDef::binary().bounds(1.0, 1.0)).unwrap();
    let x = m.continuous(0.0, 1.0).unwrap();
    let e = m.set_bounds(x, 3.0, 2.0).unwrap_err();
    assert!(matches!(e, ModelError::InvalidBounds { .. }));
    assert_eq!(
        m.var_def(x).unwrap().upper,
        1.0,
        "a refused change leaves the bounds alone"
    );
    assert_eq!(m.num_vars(), 2);
}

#[test]
fn sos_sets_need_two_distinct_members_with_distinct_weights() {
    let (mut m, [x, y, _]) = model3();
    let e = m.add(Constraint::sos2(vec![x], vec![1.0])).unwrap_err();
    assert!(
        matches!(e, ModelError::SosTooSmall { members: 1, .. }),
        "{e}"
    );
    let e = m
        .add(Constraint::sos1(vec![x, x], vec![1.0, 2.0]))
        .unwrap_err();
    assert!(
        matches!(e, ModelError::SosRepeatedMember { ref var, .. } if var == "x0"),
        "{e}"
    );
    let e = m
        .add(Constraint::sos2(vec![x, y], vec![1.0, 1.0]))
        .unwrap_err();
    assert!(
        matches!(e, ModelError::SosRepeatedWeight { weight, .. } if weight == 1.0),
        "{e}"
    );
    let e = m.add(Constraint::sos2(vec![x, y], vec![1.0])).unwrap_err();
    assert!(matches!(e, ModelError::DimensionMismatch { .. }), "{e}");
    let e = m
        .add(Constraint::sos2(vec![x, y], vec![1.0, f64::NAN]))
        .unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    assert_eq!(m.num_constraints(), 0);
}

#[test]
fn cones_need_arguments_of_matching_sizes() {
    let (mut m, [x, y, _]) = model3();
    let e = m.add(Constraint::soc(x, Vec::new())).unwrap_err();
    assert!(matches!(e, ModelError::Empty { .. }), "{e}");
    let e = m
        .add(Constraint::rotated_soc(x, y, Vec::new()))
        .unwrap_err();
    assert!(matches!(e, ModelError::Empty { .. }), "{e}");
    let e = Constraint::soc_affine(&[vec![1.0, 0.0]], &[0.0, 1.0], &[1.0, 0.0], 0.0, &[x, y])
        .unwrap_err();
    assert!(matches!(e, ModelError::DimensionMismatch { .. }), "{e}");
    let e = Constraint::soc_affine(&[vec![1.0]], &[0.0], &[1.0, 0.0], 0.0, &[x, y]).unwrap_err();
    assert!(matches!(e, ModelError::DimensionMismatch { .. }), "{e}");
    let e = Constraint::soc_affine(&[vec![1.0, 0.0]], &[0.0], &[1.0], 0.0, &[x, y]).unwrap_err();
    assert!(matches!(e, ModelError::DimensionMismatch { .. }), "{e}");
    let ok = Constraint::soc_affine(&[vec![1.0, 0.0]], &[0.0], &[0.0, 1.0], 1.0, &[x, y]).unwrap();
    m.add(ok).unwrap();
}

#[test]
fn indicators_need_a_binary() {
    let (mut m, [x, y, b]) = model3();
    let e = m
        .add(Constraint::indicator(x, true, y.leq(0.5)))
        .unwrap_err();
    assert!(
        matches!(e, ModelError::IndicatorNotBinary { ref var, .. } if var == "x0"),
        "{e}"
    );
    let e = m
        .add(Constraint::big_m(y, true, x.leq(0.5), 2.0))
        .unwrap_err();
    assert!(matches!(e, ModelError::IndicatorNotBinary { .. }), "{e}");
    let e = m
        .add(Constraint::big_m(b, true, x.leq(0.5), -1.0))
        .unwrap_err();
    assert!(matches!(e, ModelError::InvalidBigM { .. }), "{e}");
    let e = m
        .add(Constraint::big_m(b, true, x.leq(0.5), f64::INFINITY))
        .unwrap_err();
    assert!(matches!(e, ModelError::InvalidBigM { .. }), "{e}");
    m.add(Constraint::indicator(b, false, y.leq(0.5))).unwrap();
}

#[test]
fn foreign_handles_are_refused_everywhere() {
    let (mut m, [x, _, b]) = model3();
    let mut other = Model::new();
    let z = other.continuous(0.0, 1.0).unwrap();
    let zb = other.binary().unwrap();
    let cases: Vec<Constraint> = vec![
        (x + z).leq(1.0).into(),
        Constraint::soc(x, [z.into()]),
        Constraint::rotated_soc(z, x, [x.into()]),
        Constraint::sos1(vec![x, z], vec![1.0, 2.0]),
        Constraint::indicator(zb, true, x.leq(1.0)),
        Constraint::indicator(b, true, z.leq(1.0)),
        Constraint::big_m(zb, true, x.leq(1.0), 1.0),
    ];
    for c in cases {
        let e = m.add(c).unwrap_err();
        assert!(matches!(e, ModelError::ForeignVar { .. }), "{e}");
    }
    assert!(matches!(m.minimize(z), Err(ModelError::ForeignVar { .. })));
    assert!(matches!(
        m.set_bounds(z, 0.0, 1.0),
        Err(ModelError::ForeignVar { .. })
    ));
    assert!(matches!(
        m.add_piecewise_linear(z, &[0.0, 1.0], &[0.0, 1.0]),
        Err(ModelError::ForeignVar { .. })
    ));
    assert_eq!(m.num_constraints(), 0);
    assert_eq!(
        m.num_vars(),
        3,
        "a refused piecewise-linear function adds no variable"
    );
    assert_eq!(m.var_name(z), "<foreign>");
}

#[test]
fn names_are_unique_and_generated_when_absent() {
    let mut m = Model::new();
    let a = m.add_var(VarDef::continuous().named("x1")).unwrap();
    let b = m.continuous(0.0, 1.0).unwrap(); // index 1: "x1" is taken
    assert_eq!(m.var_name(a), "x1");
    assert_eq!(m.var_name(b), "x1_1");
    let e = m.add_var(VarDef::continuous().named("x1")).unwrap_err();
    assert_eq!(e, ModelError::DuplicateName("x1".into()));
    m.add_named("cap", a.leq(1.0)).unwrap();
    let e = m.add_named("cap", b.leq(1.0)).unwrap_err();
    assert_eq!(e, ModelError::DuplicateName("cap".into()));
    assert_eq!(m.var_by_name("x1_1"), Some(b));
    assert_eq!(m.constraint_by_name("cap").map(|c| c.index()), Some(0));
    assert_eq!(m.num_constraints(), 1);
}

#[test]
fn grids_and_piecewise_functions_need_increasing_breakpoints() {
    let (mut m, [x, _, _]) = model3();
    let e = m.add_grid(vec![]).unwrap_err();
    assert!(matches!(e, ModelError::Empty { .. }), "{e}");
    let e = m
        .add_grid(vec![vec![0.0, 1.0], vec![1.0, 1.0]])
        .unwrap_err();
    assert!(
        matches!(e, ModelError::NotIncreasing { index: 1, .. }),
        "{e}"
    );
    let e = m.add_grid(vec![vec![0.0]]).unwrap_err();
    assert!(matches!(e, ModelError::SosTooSmall { .. }), "{e}");
    let e = m.add_piecewise_linear(x, &[0.0, 1.0], &[0.0]).unwrap_err();
    assert!(matches!(e, ModelError::DimensionMismatch { .. }), "{e}");
    let e = m
        .add_piecewise_linear(x, &[0.0, 2.0, 1.0], &[0.0, 1.0, 2.0])
        .unwrap_err();
    assert!(
        matches!(e, ModelError::NotIncreasing { index: 2, .. }),
        "{e}"
    );
    let e = m
        .add_piecewise_linear(x, &[0.0, 1.0], &[0.0, f64::INFINITY])
        .unwrap_err();
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e}");
    assert_eq!(m.num_vars(), 3);
    assert_eq!(m.num_constraints(), 0);
}

#[test]
fn check_refuses_a_value_vector_of_the_wrong_length() {
    let (m, _) = model3();
    assert_eq!(
        m.check(&[0.0, 0.0], 1e-9).unwrap_err(),
        ModelError::ValueCount {
            expected: 3,
            found: 2
        }
    );
}

#[test]
fn malformed_json_names_the_line() {
    let e = Model::from_json("{\n  \"schema\": \"mixcone-model\",\n  \"version\": 1,\n  oops\n}")
        .unwrap_err();
    assert!(matches!(e, ModelError::Json { line: 4, .. }), "{e}");
    let e = Model::from_json(r#"{"schema": "mixcone-model", "version": 99}"#).unwrap_err();
    assert!(
        matches!(e, ModelError::SchemaVersion { version: 99, .. }),
        "{e}"
    );
    let e = Model::from_json(r#"{"schema": "other", "version": 1}"#).unwrap_err();
    assert!(matches!(e, ModelError::SchemaVersion { .. }), "{e}");
}

#[test]
fn json_with_bad_content_gets_the_api_errors() {
    let var = r#"{"kind": "continuous", "lower": 0.0, "upper": 1.0, "name": "x"}"#;
    let bad_index = format!(
        r#"{{"schema": "mixcone-model", "version": 1, "variables": [{var}],
            "constraints": [{{"constraint": {{"type": "linear", "expr": {{"terms": [[5, 1.0]], "constant": 0.0}}, "lower": "-inf", "upper": 1.0}}}}]}}"#
    );
    let e = Model::from_json(&bad_index).unwrap_err();
    assert!(matches!(e, ModelError::ForeignVar { index: 5, .. }), "{e}");
    let bad_bounds = r#"{"schema": "mixcone-model", "version": 1,
        "variables": [{"kind": "binary", "lower": 0.0, "upper": 3.0, "name": "b"}]}"#;
    assert!(matches!(
        Model::from_json(bad_bounds),
        Err(ModelError::BinaryBounds { .. })
    ));
    let bad_inf = r#"{"schema": "mixcone-model", "version": 1,
        "variables": [{"kind": "continuous", "lower": "minus lots", "upper": 3.0, "name": "b"}]}"#;
    assert!(matches!(
        Model::from_json(bad_inf),
        Err(ModelError::Json { .. })
    ));
    let dup =
        format!(r#"{{"schema": "mixcone-model", "version": 1, "variables": [{var}, {var}]}}"#);
    assert_eq!(
        Model::from_json(&dup).unwrap_err(),
        ModelError::DuplicateName("x".into())
    );
}

/// A grid whose axis lengths multiply past what a model can hold (64 axes
/// of 2 points: 2^64, which wraps to 0 in unchecked arithmetic) is refused
/// with its place, from the DSL and from a JSON file alike.
#[test]
fn a_grid_with_too_many_points_is_refused() {
    let mut m = mixcone::Model::new();
    let axes = vec![vec![0.0, 1.0]; 64];
    let e = m.add_grid(axes.clone()).unwrap_err();
    assert!(
        matches!(e, mixcone::ModelError::GridTooLarge { axes: 64, .. }),
        "{e}"
    );
    let mut small = mixcone::Model::new();
    small.add_grid(vec![vec![0.0, 1.0]; 3]).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&small.to_json()).unwrap();
    fn widen(v: &mut serde_json::Value, axes: &[Vec<f64>]) -> bool {
        match v {
            serde_json::Value::Object(map) => {
                if let Some(a) = map.get_mut("axes") {
                    *a = serde_json::to_value(axes).unwrap();
                    return true;
                }
                map.values_mut().any(|x| widen(x, axes))
            }
            serde_json::Value::Array(list) => list.iter_mut().any(|x| widen(x, axes)),
            _ => false,
        }
    }
    assert!(widen(&mut json, &axes), "the grid's axes in {json}");
    let e = mixcone::Model::from_json(&json.to_string()).unwrap_err();
    assert!(e.to_string().contains("too many points"), "{e}");
}
