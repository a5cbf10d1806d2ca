//! Helpers shared by the encoding tests.
#![allow(dead_code)]

use mixcone::{Encoded, Model, SolveOptions, Status, Var, VarKind};
use mixcone_highs::HighsBackend;

/// The binaries the encoding added, in order.
pub fn aux_binaries(enc: &Encoded) -> Vec<Var> {
    enc.model
        .vars()
        .skip(enc.original_vars)
        .filter(|&v| enc.model.var_def(v).unwrap().kind == VarKind::Binary)
        .collect()
}

/// Every 0/1 assignment of `k` binaries when there are at most 2^12, else those
/// with at most two ones.
pub fn assignments(k: usize) -> Vec<Vec<f64>> {
    let bits = |code: usize| (0..k).map(|j| (code >> j & 1) as f64).collect::<Vec<f64>>();
    if k <= 12 {
        (0..1usize << k).map(bits).collect()
    } else {
        let mut out = vec![vec![0.0; k]];
        for a in 0..k {
            for b in a..k {
                let mut v = vec![0.0; k];
                v[a] = 1.0;
                v[b] = 1.0;
                out.push(v);
            }
        }
        out
    }
}

/// A full point of the encoded model: original values, then the given binaries,
/// other auxiliaries 0.
pub fn encoded_point(
    enc: &Encoded,
    original: &[f64],
    binaries: &[Var],
    assignment: &[f64],
) -> Vec<f64> {
    let mut x = vec![0.0; enc.model.num_vars()];
    x[..original.len()].copy_from_slice(original);
    for (v, &b) in binaries.iter().zip(assignment) {
        x[v.index()] = b;
    }
    x
}

/// Does the encoded model admit this point?
pub fn admits(model: &Model, x: &[f64]) -> bool {
    model.check(x, 1e-9).unwrap().is_feasible()
}

/// The encoded model with the binaries fixed.
pub fn with_binaries_fixed(enc: &Encoded, binaries: &[Var], assignment: &[f64]) -> Model {
    let mut m = enc.model.clone();
    for (&v, &b) in binaries.iter().zip(assignment) {
        m.set_bounds(v, b, b).unwrap();
    }
    m
}

/// With a real backend: the largest value `var` can take in `model`, or `None`
/// when `model` is infeasible.
pub fn lp_max(model: &Model, var: Var) -> Option<f64> {
    let mut m = model.clone();
    m.maximize(var).unwrap();
    let s = m
        .solve_with(&HighsBackend::default(), &SolveOptions::default())
        .unwrap();
    match s.status {
        Status::Optimal => s.objective,
        Status::Infeasible => None,
        other => panic!("unexpected status {other}"),
    }
}

/// Reference optima of tests/data/instances/cblib (from its README).
pub const CBLIB_OPTIMA: &[(&str, f64)] = &[
    ("classical_20_0.cbf", -0.0822951533),
    ("classical_30_0.cbf", -0.0798144957),
    ("clay0203m.cbf", 41573.2618),
    ("estein4_A.cbf", 0.801365494),
    ("estein4_B.cbf", 1.18808604),
    ("estein5_A.cbf", 1.04537249),
    ("pp-n10-d10.cbf", 72.4812748),
    ("robust_20_0.cbf", -0.0797848593),
    ("shortfall_20_0.cbf", -1.09048946),
    ("sssd-weak-15-4.cbf", 327997.916),
    ("tls2.cbf", 5.3),
];

/// A file of tests/data/instances/`sub`.
pub fn shared_instance(sub: &str, file: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/instances")
        .join(sub)
        .join(file)
}
