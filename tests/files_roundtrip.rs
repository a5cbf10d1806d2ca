//! Write, read, same model: proptest round trips for MPS, CBF and JSON.

use mixcone::io::{parse, to_text, Format};
use mixcone::{Constraint, EncodingOptions, LinExpr, Model, Var, VarDef};
use proptest::prelude::*;

/// Terms as (variable position, coefficient).
type Terms = Vec<(usize, f64)>;

#[derive(Clone, Debug)]
struct Recipe {
    vars: Vec<(u8, f64, f64, u8)>,
    rows: Vec<(Terms, f64, f64, u8)>,
    sos: Vec<(bool, Vec<usize>)>,
    /// Per row: switched by the first binary (on at 1 or at 0), where the format holds it.
    switches: Vec<Option<bool>>,
    cones: Vec<(Terms, f64, bool)>,
    objective: Vec<(usize, f64)>,
    constant: f64,
    maximize: bool,
}

fn recipe() -> impl Strategy<Value = Recipe> {
    let var = (0u8..3, -50.0..50.0f64, 0.0..20.0f64, 0u8..6);
    let terms = prop::collection::vec((0usize..32, -9.0..9.0f64), 1..5);
    let row = (terms.clone(), -20.0..20.0f64, 0.0..10.0f64, 0u8..5);
    let sos = (any::<bool>(), prop::collection::vec(0usize..32, 2..5));
    let cone = (terms.clone(), -3.0..3.0f64, any::<bool>());
    (
        prop::collection::vec(var, 2..10),
        prop::collection::vec(row, 0..8),
        prop::collection::vec(sos, 0..3),
        prop::collection::vec(prop::option::of(any::<bool>()), 0..8),
        prop::collection::vec(cone, 0..3),
        terms,
        -5.0..5.0f64,
        any::<bool>(),
    )
        .prop_map(
            |(vars, rows, sos, switches, cones, objective, constant, maximize)| Recipe {
                vars,
                rows,
                sos,
                switches,
                cones,
                objective,
                constant,
                maximize,
            },
        )
}

/// A model from a recipe; `with_sos` (SOS sets and indicators) and
/// `with_cones` choose what the format can hold.
fn build(r: &Recipe, with_sos: bool, with_cones: bool) -> Model {
    let mut m = Model::new();
    let mut vs: Vec<Var> = Vec::new();
    for (i, &(kind, lo, width, shape)) in r.vars.iter().enumerate() {
        // bound shapes: [lo, lo + w], [0, inf), free, (-inf, up], fixed, [lo, inf)
        let (l, u) = match shape {
            0 => (lo, lo + width),
            1 => (0.0, f64::INFINITY),
            2 => (f64::NEG_INFINITY, f64::INFINITY),
            3 => (f64::NEG_INFINITY, lo),
            4 => (lo, lo),
            _ => (lo, f64::INFINITY),
        };
        let def = match kind {
            0 => VarDef::continuous().bounds(l, u),
            1 => VarDef::integer().bounds(l.round(), u.round().max(l.round())),
            _ => VarDef::binary(),
        };
        vs.push(m.add_var(def.named(format!("v{i}"))).unwrap());
    }
    let n = vs.len();
    let expr = |t: &[(usize, f64)]| -> LinExpr { t.iter().map(|&(i, a)| (vs[i % n], a)).collect() };
    let switch = r.vars.iter().position(|v| v.0 >= 2).map(|i| vs[i]);
    for (k, (t, rhs, w, sense)) in r.rows.iter().enumerate() {
        let e = expr(t);
        let row = match sense {
            0 => e.leq(*rhs),
            1 => e.geq(*rhs),
            2 => e.equals(*rhs),
            3 => e.between(*rhs, rhs + w),
            _ => e.between(*rhs - w, *rhs),
        };
        let c = match (with_sos, switch, r.switches.get(k).copied().flatten()) {
            (true, Some(b), Some(active)) => Constraint::indicator(b, active, row),
            _ => row.into(),
        };
        m.add_named(format!("r{k}"), c).unwrap();
    }
    if with_sos {
        for (k, (two, members)) in r.sos.iter().enumerate() {
            let mut mv: Vec<Var> = members.iter().map(|&i| vs[i % n]).collect();
            mv.sort();
            mv.dedup();
            if mv.len() < 2 {
                continue;
            }
            let w: Vec<f64> = (0..mv.len()).map(|i| i as f64 + 1.0).collect();
            let c = if *two {
                Constraint::sos2(mv, w)
            } else {
                Constraint::sos1(mv, w)
            };
            m.add_named(format!("s{k}"), c).unwrap();
        }
    }
    if with_cones {
        for (t, shift, rotated) in &r.cones {
            let e = expr(t);
            let c = if *rotated {
                Constraint::rotated_soc(
                    LinExpr::from(vs[0]) + shift.abs(),
                    LinExpr::from(vs[1 % n]),
                    [e],
                )
            } else {
                Constraint::soc(LinExpr::from(vs[0]) + *shift, [e, LinExpr::from(vs[1 % n])])
            };
            m.add(c).unwrap();
        }
    }
    let mut obj = expr(&r.objective);
    obj.add_constant(r.constant);
    if r.maximize {
        m.maximize(obj).unwrap();
    } else {
        m.minimize(obj).unwrap();
    }
    m
}

/// The same largest violation (bounds stated as rows violate by the same
/// amount) and the same objective on the points.
fn same_meaning(a: &Model, b: &Model, points: &[Vec<f64>]) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.num_vars(), b.num_vars());
    prop_assert_eq!(a.sense(), b.sense());
    for p in points {
        let p = &p[..a.num_vars()];
        let va = a.check(p, 1e-9).unwrap().max_violation();
        let vb = b.check(p, 1e-9).unwrap().max_violation();
        prop_assert!(
            (va - vb).abs() <= 1e-9 * (1.0 + va.abs()),
            "largest violation {} vs {} at {:?}",
            va,
            vb,
            p
        );
        prop_assert!(
            (a.objective_value(p) - b.objective_value(p)).abs()
                <= 1e-9 * (1.0 + a.objective_value(p).abs())
        );
    }
    Ok(())
}

/// Points near the model: integral or not, inside or outside the bounds.
fn points() -> impl Strategy<Value = Vec<Vec<f64>>> {
    prop::collection::vec(
        prop::collection::vec(
            prop_oneof![(-3i32..3).prop_map(f64::from), -60.0..60.0f64],
            10,
        ),
        12,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 120, ..ProptestConfig::default() })]

    #[test]
    fn mps_round_trip(r in recipe(), pts in points()) {
        let m = build(&r, true, false);
        let text = to_text(&m, Format::Mps, &EncodingOptions::default()).unwrap();
        let back = parse(&text, Format::Mps).unwrap();
        prop_assert_eq!(to_text(&back, Format::Mps, &EncodingOptions::default()).unwrap(), text.clone());
        prop_assert_eq!(back.stats(), m.stats());
        for v in m.vars() {
            prop_assert_eq!(m.var_def(v), back.var_def(back.var_at(v.index()).unwrap()));
        }
        for i in 0..m.num_constraints() {
            prop_assert_eq!(m.constraint_name(i), back.constraint_name(i));
        }
        for p in &pts {
            let p = &p[..m.num_vars()];
            let (a, b) = (m.check(p, 1e-9).unwrap().violations, back.check(p, 1e-9).unwrap().violations);
            prop_assert_eq!(a.len(), b.len());
            for (va, vb) in a.iter().zip(&b) {
                prop_assert_eq!(&va.place, &vb.place);
                prop_assert_eq!(va.kind, vb.kind);
                prop_assert!((va.amount - vb.amount).abs() <= 1e-9 * (1.0 + va.amount.abs()));
            }
        }
        same_meaning(&m, &back, &pts)?;
    }

    #[test]
    fn cbf_round_trip(r in recipe(), pts in points()) {
        let m = build(&r, false, true);
        let text = to_text(&m, Format::Cbf, &EncodingOptions::default()).unwrap();
        let back = parse(&text, Format::Cbf).unwrap();
        // rows on one variable come back as bounds, so the text is a fixed
        // point from its first reading on
        let again = to_text(&back, Format::Cbf, &EncodingOptions::default()).unwrap();
        let back_again = parse(&again, Format::Cbf).unwrap();
        prop_assert_eq!(to_text(&back_again, Format::Cbf, &EncodingOptions::default()).unwrap(), again);
        prop_assert_eq!(back_again.stats(), back.stats());
        prop_assert_eq!(back.stats().all_cones(), m.stats().all_cones());
        prop_assert_eq!(back.stats().integers + back.stats().binaries, m.stats().integers + m.stats().binaries);
        same_meaning(&m, &back, &pts)?;
    }

    #[test]
    fn json_file_round_trip(r in recipe(), pts in points()) {
        let m = build(&r, true, true);
        let text = to_text(&m, Format::Json, &EncodingOptions::default()).unwrap();
        let back = parse(&text, Format::Json).unwrap();
        prop_assert_eq!(back.to_json(), text);
        same_meaning(&m, &back, &pts)?;
    }
}

#[test]
fn mps_refuses_cones_and_cbf_encodes_sos() {
    let mut m = Model::new();
    let x = m.continuous(0.0, 1.0).unwrap();
    let y = m.continuous(0.0, 1.0).unwrap();
    m.add(Constraint::soc(1.0, [x.into(), y.into()])).unwrap();
    let e = to_text(&m, Format::Mps, &EncodingOptions::default()).unwrap_err();
    assert!(
        e.to_string().contains("cannot hold second-order cones"),
        "{e}"
    );

    let mut m = Model::new();
    let v: Vec<Var> = (0..5).map(|_| m.continuous(0.0, 1.0).unwrap()).collect();
    m.add(v.iter().sum::<LinExpr>().equals(1.0)).unwrap();
    m.add(Constraint::sos2(v, vec![1.0, 2.0, 3.0, 4.0, 5.0]))
        .unwrap();
    let cbf = to_text(&m, Format::Cbf, &EncodingOptions::default()).unwrap();
    let back = parse(&cbf, Format::Cbf).unwrap();
    assert_eq!(
        back.stats().integers + back.stats().binaries,
        2,
        "ceil(log2 4) binaries"
    );
    assert_eq!(back.stats().all_sos(), 0);
}

/// An INDICATORS section as Gurobi and CPLEX write it reads as indicators,
/// and a write and read keeps the optimum: pick at most the items whose
/// switches are on, each switch forcing its item's row.
#[test]
fn mps_indicators_read_as_gurobi_writes_them_and_keep_the_optimum() {
    let text = "NAME ind
ROWS
 N obj
 L cap
 G need1
 G need2
COLUMNS
    MARKER 'MARKER' 'INTORG'
    b1 obj -3
    b2 obj -2
    MARKER 'MARKER' 'INTEND'
    x1 obj 1 cap 1
    x1 need1 1
    x2 obj 1 cap 1
    x2 need2 1
RHS
    rhs cap 5 need1 3
    rhs need2 4
BOUNDS
 UP bnd b1 1
 UP bnd b2 1
 UP bnd x1 10
 UP bnd x2 10
INDICATORS
 IF need1 b1 1
 IF need2 b2 1
ENDATA
";
    let m = parse(text, Format::Mps).unwrap();
    assert_eq!(m.stats().indicators, 2);
    // both on needs x1 + x2 >= 7 > 5; b1 alone costs -3 + 3 = 0, b2 alone -2 + 4 = 2: b1
    let s = m.solve().unwrap();
    assert_eq!(s.status, mixcone::Status::Optimal);
    assert!(
        (s.objective.unwrap() - 0.0).abs() < 1e-6,
        "{:?}",
        s.objective
    );
    let written = to_text(&m, Format::Mps, &EncodingOptions::default()).unwrap();
    assert!(
        written.contains("INDICATORS\n IF need1 b1 1\n IF need2 b2 1\n"),
        "{written}"
    );
    let back = parse(&written, Format::Mps).unwrap();
    assert_eq!(back.stats(), m.stats());
    let s2 = back.solve().unwrap();
    assert!((s2.objective.unwrap() - s.objective.unwrap()).abs() < 1e-9);
}

/// CBF has no SOS sets: a set the encoding leaves native (`native`, or
/// `auto` on members without finite bounds) is refused, never dropped.
#[test]
fn cbf_refuses_sets_left_native() {
    let mut m = Model::new();
    let x = m.continuous(f64::NEG_INFINITY, f64::INFINITY).unwrap();
    let z = m.continuous(0.0, 1.0).unwrap();
    m.add(Constraint::sos1(vec![x, z], vec![1.0, 2.0])).unwrap();
    for options in [
        EncodingOptions::default(),
        EncodingOptions {
            sos: mixcone::SosEncoding::Native,
            ..Default::default()
        },
    ] {
        let e = to_text(&m, Format::Cbf, &options).unwrap_err();
        assert!(e.to_string().contains("CBF cannot hold SOS sets"), "{e}");
    }
}

/// CBF states bounds other than a variable domain's as rows on one
/// variable: the reader makes those with a coefficient of one bounds again
/// (an integer in [0, 1] is then a binary), and keeps the others as rows.
#[test]
fn cbf_rows_on_one_variable_become_bounds() {
    let text = "VER\n3\nOBJSENSE\nMIN\nVAR\n2 1\nF 2\nINT\n1\n0\n\
                CON\n4 3\nL+ 2\nL- 1\nL+ 1\n\
                ACOORD\n5\n0 0 1\n1 0 -1\n2 1 2\n3 0 1\n3 1 1\n\
                BCOORD\n3\n1 1\n2 -4\n3 -1\n";
    let m = parse(text, Format::Cbf).unwrap();
    let x0 = m.var_def(m.var_at(0).unwrap()).unwrap();
    assert_eq!((x0.lower, x0.upper), (0.0, 1.0));
    let x1 = m.var_def(m.var_at(1).unwrap()).unwrap();
    assert_eq!((x1.lower, x1.upper), (f64::NEG_INFINITY, f64::INFINITY));
    let s = m.stats();
    assert_eq!((s.binaries, s.integers, s.rows), (1, 0, 2));

    // rows that leave a variable no value stay rows, for a solver to refute
    let empty = "VER\n3\nVAR\n1 1\nF 1\nCON\n2 2\nL+ 1\nL- 1\n\
                 ACOORD\n2\n0 0 1\n1 0 1\nBCOORD\n2\n0 -2\n1 -1\n";
    let m = parse(empty, Format::Cbf).unwrap();
    let x = m.var_def(m.var_at(0).unwrap()).unwrap();
    assert_eq!((x.lower, x.upper), (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(m.stats().rows, 2);
}

#[test]
fn json_keeps_branching_priorities_and_cbf_drops_them() {
    let mut m = Model::new();
    let x = m.add_var(VarDef::binary().named("x").priority(2)).unwrap();
    let y = m.add_var(VarDef::binary().named("y")).unwrap();
    m.add((x + y).leq(1.0)).unwrap();
    let json = to_text(&m, Format::Json, &EncodingOptions::default()).unwrap();
    assert!(json.contains("\"priority\": 2"), "{json}");
    let back = parse(&json, Format::Json).unwrap();
    assert_eq!(back.lower().unwrap().form.branch_priority, vec![2, 0]);
    // CBF has no place for them: the file solves with all priorities 0
    let cbf = to_text(&m, Format::Cbf, &EncodingOptions::default()).unwrap();
    let from_cbf = parse(&cbf, Format::Cbf).unwrap();
    assert!(from_cbf.lower().unwrap().form.branch_priority.is_empty());
}
