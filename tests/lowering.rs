//! Lowering small models to standard forms written out by hand.

use mixcone::{Constraint, LowerError, Model, Sense, VarDef};
use mixcone_api::{ConeBlock, ConeKind, ConeRows, CscMatrix, StandardForm};

const INF: f64 = f64::INFINITY;

#[test]
fn rows_bounds_integrality_and_objective() {
    let mut m = Model::new();
    let x = m.continuous(0.0, 4.0).unwrap();
    let n = m.add_var(VarDef::integer().bounds(-2.0, 3.0)).unwrap();
    let b = m.binary().unwrap();
    m.add((x + 2.0 * n + 1.0).leq(5.0)).unwrap(); // x + 2n <= 4
    m.add((x + x - b).geq(-1.0)).unwrap(); // repeated terms merge: 2x - b >= -1
    m.add((3.0 * n).equals(b)).unwrap(); // 3n - b = 0
    m.add((x - n).between(-1.0, 1.0)).unwrap();
    m.maximize(x + 0.5 * b + 7.0).unwrap();
    let low = m.lower().unwrap();
    let expected = StandardForm {
        sense: Sense::Maximize,
        objective: vec![1.0, 0.0, 0.5],
        objective_constant: 7.0,
        col_lower: vec![0.0, -2.0, 0.0],
        col_upper: vec![4.0, 3.0, 1.0],
        integer: vec![false, true, true],
        rows: CscMatrix::from_triplets(
            4,
            3,
            &[
                (0, 0, 1.0),
                (0, 1, 2.0),
                (1, 0, 2.0),
                (1, 2, -1.0),
                (2, 1, 3.0),
                (2, 2, -1.0),
                (3, 0, 1.0),
                (3, 1, -1.0),
            ],
        )
        .unwrap(),
        row_lower: vec![-INF, -1.0, 0.0, -1.0],
        row_upper: vec![4.0, INF, 0.0, 1.0],
        cones: ConeRows {
            matrix: CscMatrix::zeros(0, 3),
            offset: vec![],
            blocks: vec![],
        },
        sos: vec![],
        branch_priority: vec![],
    };
    assert_eq!(low.form, expected);
    assert_eq!(low.row_constraint, vec![0, 1, 2, 3]);
    assert_eq!(low.var_columns, vec![0, 1, 2]);
    assert_eq!(low.model_values(&[1.0, 2.0, 3.0]), vec![1.0, 2.0, 3.0]);
    low.form.validate().unwrap();
}

#[test]
fn cones_and_rotated_cones() {
    let mut m = Model::new();
    let t = m.continuous(0.0, INF).unwrap();
    let x = m.continuous(-INF, INF).unwrap();
    let y = m.continuous(-INF, INF).unwrap();
    // ||(x - 1, 2y)|| <= t + 3
    m.add(Constraint::soc(t + 3.0, [x - 1.0, 2.0 * y])).unwrap();
    // ||x||^2 <= 2 t y
    m.add(Constraint::rotated_soc(t, y, [x.into()])).unwrap();
    m.minimize(t).unwrap();
    let low = m.lower().unwrap();
    let cones = &low.form.cones;
    assert_eq!(
        cones.blocks,
        vec![
            ConeBlock {
                kind: ConeKind::SecondOrder,
                dim: 3
            },
            ConeBlock {
                kind: ConeKind::RotatedSecondOrder,
                dim: 3
            }
        ]
    );
    let g = CscMatrix::from_triplets(
        6,
        3,
        &[
            (0, 0, 1.0),
            (1, 1, 1.0),
            (2, 2, 2.0),
            (3, 0, 1.0),
            (4, 2, 1.0),
            (5, 1, 1.0),
        ],
    )
    .unwrap();
    assert_eq!(cones.matrix, g);
    assert_eq!(cones.offset, vec![3.0, -1.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(low.cone_constraint, vec![0, 1]);
    assert_eq!(low.form.num_rows(), 0);
}

#[test]
fn explicit_big_m_rows_become_linear_rows() {
    let mut m = Model::new();
    let x = m.continuous(0.0, 10.0).unwrap();
    let b = m.binary().unwrap();
    // b = 1 => 1 <= x <= 2, relaxed by 5: x + 5b <= 7 and x - 5b >= -4
    m.add(Constraint::big_m(b, true, x.between(1.0, 2.0), 5.0))
        .unwrap();
    // b = 0 => x <= 3, relaxed by 4: x - 4b <= 3
    m.add(Constraint::big_m(b, false, x.leq(3.0), 4.0)).unwrap();
    let low = m.lower().unwrap();
    let f = &low.form;
    assert_eq!(f.num_rows(), 3);
    assert_eq!((f.rows.get(0, 0), f.rows.get(0, 1)), (1.0, 5.0));
    assert_eq!((f.row_lower[0], f.row_upper[0]), (-INF, 7.0));
    assert_eq!((f.rows.get(1, 0), f.rows.get(1, 1)), (1.0, -5.0));
    assert_eq!((f.row_lower[1], f.row_upper[1]), (-4.0, INF));
    assert_eq!((f.rows.get(2, 0), f.rows.get(2, 1)), (1.0, -4.0));
    assert_eq!((f.row_lower[2], f.row_upper[2]), (-INF, 3.0));
    assert_eq!(low.row_constraint, vec![0, 0, 1]);
}

#[test]
fn sos_sets_lower_to_native_sets_and_other_symbolic_constraints_need_encoding() {
    let mut m = Model::new();
    let v = m
        .add_vars(3, VarDef::continuous().bounds(0.0, 1.0))
        .unwrap();
    m.add(v[0].leq(1.0)).unwrap();
    // weights out of order: the form lists the columns by weight
    m.add_named("pick", Constraint::sos1(v.clone(), vec![3.0, 1.0, 2.0]))
        .unwrap();
    let low = m.lower().unwrap();
    assert_eq!(
        low.form.sos,
        vec![mixcone_api::SosSet {
            kind: mixcone_api::SosKind::One,
            columns: vec![1, 2, 0],
        }]
    );
    low.form.validate().unwrap();
    let b = m.binary().unwrap();
    m.add_named("switch", Constraint::indicator(b, true, v[0].leq(0.5)))
        .unwrap();
    match m.lower() {
        Err(LowerError::NeedsEncoding {
            index: 2,
            name,
            kind: "indicator",
        }) => assert_eq!(name, " (switch)"),
        other => panic!("unexpected {other:?}"),
    }
}
