//! Golden tests: one small model per encoding, checked against the exact
//! encoded model it must produce (its auxiliary variables with their kinds
//! and bounds, and every row the SOS constraint becomes), written out by
//! hand from each formulation's definition, and against its optimum.
//!
//! The model: weights `l0..l3` summing to 1, the interpolation row
//! `l1 + 2 l2 + 3 l3 = 1.5`, and the SOS2 `s` over the weights; minimise
//! `2 l1 + 2 l2`. Only segment 1 holds 1.5, so the optimum is 2 (the LP
//! relaxation reaches 0 with `l0 = l3 = 0.5`).

use mixcone::{
    Constraint, EncodingOptions, LinExpr, Model, SolveOptions, SosEncoding, Status, Var, VarDef,
    VarKind,
};
use mixcone_highs::HighsBackend;

fn model() -> Model {
    let mut m = Model::new();
    let l = weights(&mut m, "l");
    m.add_named("sum", l.iter().sum::<LinExpr>().equals(1.0))
        .unwrap();
    let at: LinExpr = l.iter().enumerate().map(|(i, &v)| (v, i as f64)).collect();
    m.add_named("at", at.equals(1.5)).unwrap();
    m.add_named("s", Constraint::sos2(l.clone(), vec![0.0, 1.0, 2.0, 3.0]))
        .unwrap();
    m.minimize(2.0 * l[1] + 2.0 * l[2]).unwrap();
    m
}

/// Four continuous weights in [0, 1], named `{prefix}0` to `{prefix}3`.
fn weights(m: &mut Model, prefix: &str) -> Vec<Var> {
    (0..4)
        .map(|i| {
            m.add_var(
                VarDef::continuous()
                    .bounds(0.0, 1.0)
                    .named(format!("{prefix}{i}")),
            )
            .unwrap()
        })
        .collect()
}

/// The binaries of an encoded model, with their branching priorities.
fn binary_priorities(enc: &mixcone::Encoded) -> Vec<(String, i32)> {
    enc.model
        .vars()
        .filter(|&v| enc.model.var_def(v).unwrap().kind == VarKind::Binary)
        .map(|v| {
            let name = enc.model.var_name(v).to_string();
            (name, enc.model.var_def(v).unwrap().priority)
        })
        .collect()
}

/// The auxiliary variables as `name kind [lower, upper]`.
fn auxiliaries(enc: &mixcone::Encoded) -> Vec<String> {
    enc.model
        .vars()
        .skip(enc.original_vars)
        .map(|v| {
            let d = enc.model.var_def(v).unwrap();
            let kind = match d.kind {
                VarKind::Continuous => "continuous",
                VarKind::Integer => "integer",
                VarKind::Binary => "binary",
            };
            format!(
                "{} {kind} [{}, {}]",
                enc.model.var_name(v),
                d.lower,
                d.upper
            )
        })
        .collect()
}

/// The rows that come from the SOS constraint, as `terms <= b`, `terms >= b`
/// or `terms = b`, terms in variable order with the constant moved right.
fn sos_rows(enc: &mixcone::Encoded) -> Vec<String> {
    enc.model
        .constraints()
        .iter()
        .zip(&enc.origin)
        .filter(|(_, &o)| o == 2)
        .map(|(c, _)| {
            let Constraint::Linear(r) = c else {
                panic!("an encoding produces linear rows, not {}", c.kind_name())
            };
            let mut text = String::new();
            for (k, (v, a)) in r.expr.merged_terms().into_iter().enumerate() {
                let sign = if a < 0.0 { "-" } else { "+" };
                let size = if a.abs() == 1.0 {
                    String::new()
                } else {
                    format!("{}*", a.abs())
                };
                let name = enc.model.var_name(v);
                text += &match (k, sign) {
                    (0, "+") => format!("{size}{name}"),
                    (0, _) => format!("-{size}{name}"),
                    _ => format!(" {sign} {size}{name}"),
                };
            }
            let c = r.expr.constant();
            let (lo, up) = (r.lower - c, r.upper - c);
            if lo == up {
                format!("{text} = {lo}")
            } else if lo == f64::NEG_INFINITY {
                format!("{text} <= {up}")
            } else if up == f64::INFINITY {
                format!("{text} >= {lo}")
            } else {
                format!("{lo} <= {text} <= {up}")
            }
        })
        .collect()
}

fn check(encoding: SosEncoding, aux: &[&str], rows: &[&str]) {
    let m = model();
    let opts = EncodingOptions {
        sos: encoding,
        ..Default::default()
    };
    let enc = m.encode(&opts).unwrap();
    assert_eq!(auxiliaries(&enc), aux, "{encoding:?}: auxiliaries");
    assert_eq!(sos_rows(&enc), rows, "{encoding:?}: rows");
    let s = m
        .solve_with_encoding(&HighsBackend::default(), &SolveOptions::default(), &opts)
        .unwrap();
    assert_eq!(s.status, Status::Optimal, "{encoding:?}");
    assert!((s.objective.unwrap() - 2.0).abs() < 1e-9, "{encoding:?}");
}

const GRAY_BITS: [&str; 2] = ["s.y0 binary [0, 1]", "s.y1 binary [0, 1]"];

/// Gray codes 00, 01, 11 for segments 0, 1, 2: bit 0 is set in segments 1
/// and 2 (members 2, 3 need it, member 0 needs it clear); bit 1 only in
/// segment 2 (member 3 needs it, members 0, 1 need it clear).
const LOG_ROWS: [&str; 4] = [
    "l2 + l3 - s.y0 <= 0",
    "l0 + s.y0 <= 1",
    "l3 - s.y1 <= 0",
    "l0 + l1 + s.y1 <= 1",
];

#[test]
fn logarithmic() {
    check(SosEncoding::Logarithmic, &GRAY_BITS, &LOG_ROWS);
}

#[test]
fn logarithmic_independent_branching_is_the_logarithmic_formulation() {
    check(SosEncoding::LogarithmicIb, &GRAY_BITS, &LOG_ROWS);
}

const SEGMENT_BINARIES: [&str; 3] = [
    "s.z0 binary [0, 1]",
    "s.z1 binary [0, 1]",
    "s.z2 binary [0, 1]",
];

const LINEAR_ROWS: [&str; 5] = [
    "s.z0 + s.z1 + s.z2 = 1",
    "l0 - s.z0 <= 0",
    "l1 - s.z0 - s.z1 <= 0",
    "l2 - s.z1 - s.z2 <= 0",
    "l3 - s.z2 <= 0",
];

#[test]
fn linear() {
    check(SosEncoding::Linear, &SEGMENT_BINARIES, &LINEAR_ROWS);
}

#[test]
fn convex_combination_has_the_linear_rows() {
    check(
        SosEncoding::ConvexCombination,
        &SEGMENT_BINARIES,
        &LINEAR_ROWS,
    );
}

#[test]
fn multiple_choice() {
    let mut aux = SEGMENT_BINARIES.to_vec();
    let copies = [
        "s.a[0] continuous [0, 1]",
        "s.b[0] continuous [0, 1]",
        "s.a[1] continuous [0, 1]",
        "s.b[1] continuous [0, 1]",
        "s.a[2] continuous [0, 1]",
        "s.b[2] continuous [0, 1]",
    ];
    aux.extend(copies);
    check(
        SosEncoding::MultipleChoice,
        &aux,
        &[
            "s.z0 + s.z1 + s.z2 = 1",
            "-s.z0 + s.a[0] <= 0",
            "-s.z0 + s.b[0] <= 0",
            "-s.z0 + s.a[0] + s.b[0] = 0",
            "-s.z1 + s.a[1] <= 0",
            "-s.z1 + s.b[1] <= 0",
            "-s.z1 + s.a[1] + s.b[1] = 0",
            "-s.z2 + s.a[2] <= 0",
            "-s.z2 + s.b[2] <= 0",
            "-s.z2 + s.a[2] + s.b[2] = 0",
            "l0 - s.a[0] = 0",
            "l1 - s.b[0] - s.a[1] = 0",
            "l2 - s.b[1] - s.a[2] = 0",
            "l3 - s.b[2] = 0",
        ],
    );
}

#[test]
fn incremental() {
    check(
        SosEncoding::Incremental,
        &[
            "s.delta[0] continuous [0, 1]",
            "s.delta[1] continuous [0, 1]",
            "s.delta[2] continuous [0, 1]",
            "s.w0 binary [0, 1]",
            "s.w1 binary [0, 1]",
        ],
        &[
            "s.delta[1] - s.w0 <= 0",
            "-s.delta[0] + s.w0 <= 0",
            "s.delta[2] - s.w1 <= 0",
            "-s.delta[1] + s.w1 <= 0",
            "l0 + s.delta[0] = 1",
            "l1 - s.delta[0] + s.delta[1] = 0",
            "l2 - s.delta[1] + s.delta[2] = 0",
            "l3 - s.delta[2] = 0",
        ],
    );
}

#[test]
fn disaggregated_logarithmic() {
    check(
        SosEncoding::DisaggregatedLogarithmic,
        &[
            "s.a[0] continuous [0, 1]",
            "s.a[1] continuous [0, 1]",
            "s.a[2] continuous [0, 1]",
            "s.b[0] continuous [0, 1]",
            "s.b[1] continuous [0, 1]",
            "s.b[2] continuous [0, 1]",
            "s.y0 binary [0, 1]",
            "s.y1 binary [0, 1]",
        ],
        &[
            "l0 - s.a[0] = 0",
            "l1 - s.a[1] - s.b[0] = 0",
            "l2 - s.a[2] - s.b[1] = 0",
            "l3 - s.b[2] = 0",
            "s.a[0] + s.a[1] + s.a[2] + s.b[0] + s.b[1] + s.b[2] = 1",
            "s.a[1] + s.b[1] - s.y0 = 0",
            "s.a[2] + s.b[2] - s.y1 = 0",
        ],
    );
}

/// Binary zig-zag codes 00, 10, 01 (digits, least significant first) and
/// directions (1, 1), (0, 1): `b·h` is 0, 1, 1 and 0, 0, 1 on the segments.
#[test]
fn zigzag() {
    check(
        SosEncoding::ZigZag,
        &GRAY_BITS,
        &[
            "l2 + l3 - s.y0 - s.y1 <= 0",
            "l1 + l2 + l3 - s.y0 - s.y1 >= 0",
            "l3 - s.y1 <= 0",
            "l2 + l3 - s.y1 >= 0",
        ],
    );
}

/// Integer zig-zag codes (0, 0), (1, 0), (1, 1) and unit directions.
#[test]
fn zigzag_integer() {
    check(
        SosEncoding::ZigZagInteger,
        &["s.y0 integer [0, 1]", "s.y1 integer [0, 1]"],
        &[
            "l2 + l3 - s.y0 <= 0",
            "l1 + l2 + l3 - s.y0 >= 0",
            "l3 - s.y1 <= 0",
            "l2 + l3 - s.y1 >= 0",
        ],
    );
}

/// Native: no auxiliaries and no rows; the set itself stays, and
/// branch-and-bound over it finds the optimum.
#[test]
fn native() {
    let m = model();
    let opts = EncodingOptions {
        sos: SosEncoding::Native,
        ..Default::default()
    };
    let enc = m.encode(&opts).unwrap();
    assert!(auxiliaries(&enc).is_empty());
    assert_eq!(enc.model.stats().sos2, 1);
    let low = enc.model.lower().unwrap();
    assert_eq!(low.form.sos[0].columns, vec![0, 1, 2, 3]);
    let bnb = mixcone::backends::by_name("bnb").unwrap();
    let s = m
        .solve_with_encoding(bnb.as_ref(), &SolveOptions::default(), &opts)
        .unwrap();
    assert_eq!(s.status, Status::Optimal);
    assert!((s.objective.unwrap() - 2.0).abs() < 1e-6);
}

/// `log-ib` on a grid of one 2 x 2 cell: no axis binaries (one segment
/// per axis), the marginal rows, and one binary choosing the triangle on
/// either side of the diagonal from (0, 0) to (1, 1). Points in row-major
/// order: w0 = (0, 0), w1 = (0, 1), w2 = (1, 0), w3 = (1, 1).
#[test]
fn logarithmic_independent_branching_triangulates_a_grid_cell() {
    let mut m = Model::new();
    let g = m.add_grid(vec![vec![0.0, 1.0], vec![0.0, 1.0]]).unwrap();
    let opts = EncodingOptions {
        sos: SosEncoding::LogarithmicIb,
        ..Default::default()
    };
    let enc = m.encode(&opts).unwrap();
    let names: Vec<&str> = g.weights().iter().map(|&w| m.var_name(w)).collect();
    let aux = auxiliaries(&enc);
    assert_eq!(
        aux.last().map(String::as_str),
        Some(
            format!(
                "{}.t0_1 binary [0, 1]",
                m.constraint_name(0).unwrap_or("c0")
            )
            .as_str()
        )
    );
    // the last two rows: (even, odd) = w1 off unless t = 1, (odd, even) = w2 off unless t = 0
    let rows: Vec<String> = enc
        .model
        .constraints()
        .iter()
        .rev()
        .take(2)
        .map(|c| {
            let Constraint::Linear(r) = c else {
                panic!("rows only")
            };
            let terms: Vec<String> = r
                .expr
                .merged_terms()
                .into_iter()
                .map(|(v, a)| format!("{a}*{}", enc.model.var_name(v)))
                .collect();
            format!("{} <= {}", terms.join(" + "), r.upper - r.expr.constant())
        })
        .collect();
    let t = aux.last().unwrap().split(' ').next().unwrap().to_string();
    assert_eq!(
        rows,
        vec![
            format!("1*{} + 1*{t} <= 1", names[2]),
            format!("1*{} + -1*{t} <= 0", names[1]),
        ]
    );
}

#[test]
fn logarithmic_bits_are_ranked_for_branching_from_the_highest_bit() {
    for encoding in [
        SosEncoding::Logarithmic,
        SosEncoding::DisaggregatedLogarithmic,
    ] {
        let opts = EncodingOptions {
            sos: encoding,
            ..Default::default()
        };
        let enc = model().encode(&opts).unwrap();
        assert_eq!(
            binary_priorities(&enc),
            [("s.y0".to_string(), -1), ("s.y1".to_string(), 0)],
            "{encoding:?}"
        );
        let form = enc.model.lower().unwrap().form;
        let ranked: Vec<i32> = form
            .integer
            .iter()
            .enumerate()
            .filter(|(_, &int)| int)
            .map(|(j, _)| form.priority(j))
            .collect();
        assert_eq!(ranked, [-1, 0], "{encoding:?}");
    }
}

#[test]
fn logarithmic_bits_of_an_sos1_set_stay_unranked() {
    // an SOS1 set has no order, so its bits keep the priority of any integer
    let mut m = Model::new();
    let w = weights(&mut m, "w");
    m.add(w.iter().sum::<LinExpr>().equals(1.0)).unwrap();
    m.add_named("s", Constraint::sos1(w.clone(), vec![0.0, 1.0, 2.0, 3.0]))
        .unwrap();
    m.minimize(w[1] + 2.0 * w[2]).unwrap();
    for encoding in [
        SosEncoding::Logarithmic,
        SosEncoding::DisaggregatedLogarithmic,
    ] {
        let opts = EncodingOptions {
            sos: encoding,
            ..Default::default()
        };
        let enc = m.encode(&opts).unwrap();
        let priorities: Vec<i32> = binary_priorities(&enc).into_iter().map(|b| b.1).collect();
        assert_eq!(priorities, [0, 0], "{encoding:?}");
        assert!(enc.model.lower().unwrap().form.branch_priority.is_empty());
    }
}
