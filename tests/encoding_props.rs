//! Property tests of the SOS1 / SOS2 / grid / piecewise-linear / indicator encodings.
//!
//! For random sizes (up to 40) and random weight orders:
//! - binary counts equal the formulas;
//! - for every binary assignment the encoded rows leave free exactly the two
//!   members of one segment (SOS2), one member (SOS1), or none; every segment
//!   (member) is reached by some assignment; the whole segment is then admitted;
//! - every feasible point of the original set has a binary assignment that the
//!   encoded rows admit, and the lifted point passes `Model::check`.
//!
//! Checked structurally (evaluating the rows) and, on smaller sizes, by LPs
//! with the binaries fixed solved by HiGHS.

mod common;

use common::*;
use mixcone::{bits_for, Constraint, EncodingOptions, LinExpr, Model, SosEncoding, Var, VarDef};
use proptest::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Sos1,
    Sos2,
}

/// `n` members in [0, 1] summing to one (convex weights), or general members
/// with the given bounds; the weights are a random permutation.
fn sos_model(kind: Kind, n: usize, perm: &[usize], convex: bool) -> (Model, Vec<Var>) {
    let mut m = Model::new();
    let upper = |i: usize| if convex { 1.0 } else { 1.0 + i as f64 };
    let vars: Vec<Var> = (0..n)
        .map(|i| m.continuous(0.0, upper(i)).unwrap())
        .collect();
    if convex {
        m.add(vars.iter().sum::<LinExpr>().equals(1.0)).unwrap();
    }
    let weights: Vec<f64> = perm.iter().map(|&p| p as f64 * 0.5 - 3.0).collect();
    let c = match kind {
        Kind::Sos1 => Constraint::sos1(vars.clone(), weights),
        Kind::Sos2 => Constraint::sos2(vars.clone(), weights),
    };
    m.add(c).unwrap();
    // members in weight order
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| perm[i]);
    let ordered = order.into_iter().map(|i| vars[i]).collect();
    (m, ordered)
}

fn expected_binaries(kind: Kind, enc: SosEncoding, n: usize) -> usize {
    match (kind, enc) {
        (Kind::Sos1, SosEncoding::Logarithmic) => bits_for(n),
        (Kind::Sos1, SosEncoding::Linear) => n,
        (Kind::Sos2, SosEncoding::Logarithmic) => bits_for(n - 1),
        (Kind::Sos2, SosEncoding::Linear) => n - 1,
        (_, other) => unreachable!("{other:?} is not among the encodings of this suite"),
    }
}

fn permutation(max: usize) -> impl Strategy<Value = (usize, Vec<usize>)> {
    (2..=max).prop_flat_map(|n| (Just(n), Just((0..n).collect::<Vec<_>>()).prop_shuffle()))
}

fn encoding() -> impl Strategy<Value = SosEncoding> {
    prop_oneof![Just(SosEncoding::Logarithmic), Just(SosEncoding::Linear)]
}

fn kind() -> impl Strategy<Value = Kind> {
    prop_oneof![Just(Kind::Sos1), Just(Kind::Sos2)]
}

/// The value a member takes when it alone is nonzero at its largest.
fn top(m: &Model, v: Var) -> f64 {
    m.var_def(v).unwrap().upper
}

/// The structural free set of an assignment: members `i` whose point "only
/// `i` at its top value" (plus the rest of the set at 0 for general members)
/// the encoded rows admit.
fn free_members(
    orig: &Model,
    enc: &mixcone::Encoded,
    members: &[Var],
    bins: &[Var],
    a: &[f64],
) -> Vec<usize> {
    (0..members.len())
        .filter(|&i| {
            let mut p = vec![0.0; orig.num_vars()];
            p[members[i].index()] = top(orig, members[i]);
            admits(&enc.model, &encoded_point(enc, &p, bins, a))
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn counts_and_exact_admitted_sets((n, perm) in permutation(40), kind in kind(), enc_kind in encoding(), convex in any::<bool>()) {
        let (m, members) = sos_model(kind, n, &perm, convex);
        let opts = EncodingOptions { sos: enc_kind, ..Default::default() };
        let enc = m.encode(&opts).unwrap();
        let bins = aux_binaries(&enc);
        prop_assert_eq!(bins.len(), expected_binaries(kind, enc_kind, n));
        prop_assert_eq!(enc.model.stats().binaries, bins.len());
        prop_assert!(enc.model.lower().is_ok());
        let width = if kind == Kind::Sos1 { 1 } else { 2 };
        let mut reached = vec![false; n + 1 - width];
        for a in assignments(bins.len()) {
            let free = free_members(&m, &enc, &members, &bins, &a);
            if free.is_empty() {
                continue;
            }
            prop_assert_eq!(free.len(), width, "assignment {:?} frees {:?}", a, free);
            if width == 2 {
                prop_assert_eq!(free[1], free[0] + 1, "assignment {:?} frees non-adjacent {:?}", a, free);
            }
            reached[free[0]] = true;
            // the whole segment is admitted: both members at once (convex: a mix summing to 1)
            let mut p = vec![0.0; m.num_vars()];
            for &i in &free {
                p[members[i].index()] = if convex { 1.0 / free.len() as f64 } else { top(&m, members[i]) };
            }
            prop_assert!(admits(&enc.model, &encoded_point(&enc, &p, &bins, &a)));
        }
        // assignments with at most two ones reach every one-hot code of the linear encoding;
        // the logarithmic ones are enumerated completely
        prop_assert!(reached.iter().all(|&r| r), "segments reached: {:?}", reached);
    }

    #[test]
    fn every_original_point_has_an_assignment((n, perm) in permutation(40), kind in kind(), enc_kind in encoding(),
                                              convex in any::<bool>(), seg in any::<prop::sample::Index>(), t in 0.0..1.0f64) {
        let (m, members) = sos_model(kind, n, &perm, convex);
        let enc = m.encode(&EncodingOptions { sos: enc_kind, ..Default::default() }).unwrap();
        let bins = aux_binaries(&enc);
        let width = if kind == Kind::Sos1 { 1 } else { 2 };
        let s = seg.index(n + 1 - width);
        let mut p = vec![0.0; m.num_vars()];
        if width == 1 {
            p[members[s].index()] = if convex { 1.0 } else { t * top(&m, members[s]) };
        } else if convex {
            p[members[s].index()] = t;
            p[members[s + 1].index()] = 1.0 - t;
        } else {
            p[members[s].index()] = t * top(&m, members[s]);
            p[members[s + 1].index()] = (1.0 - t) * top(&m, members[s + 1]);
        }
        prop_assert!(m.check(&p, 1e-9).unwrap().is_feasible());
        let found = assignments(bins.len()).into_iter().find(|a| admits(&enc.model, &encoded_point(&enc, &p, &bins, a)));
        prop_assert!(found.is_some(), "no assignment admits {:?}", p);
        let x = encoded_point(&enc, &p, &bins, &found.unwrap());
        prop_assert!(m.check(&enc.lift(&x), 1e-9).unwrap().is_feasible());
    }

    #[test]
    fn lp_with_binaries_fixed_agrees((n, perm) in permutation(9), kind in kind(), enc_kind in encoding(), convex in any::<bool>()) {
        let (m, members) = sos_model(kind, n, &perm, convex);
        let enc = m.encode(&EncodingOptions { sos: enc_kind, ..Default::default() }).unwrap();
        let bins = aux_binaries(&enc);
        let width = if kind == Kind::Sos1 { 1 } else { 2 };
        for a in assignments(bins.len()) {
            let fixed = with_binaries_fixed(&enc, &bins, &a);
            let maxima: Vec<Option<f64>> = members.iter().map(|&v| lp_max(&fixed, enc.var(v).unwrap())).collect();
            let structural = free_members(&m, &enc, &members, &bins, &a);
            if maxima.iter().any(Option::is_none) {
                // infeasible (convex weights under an unused code, or a linear
                // encoding's binaries not one-hot): then nothing is free structurally either
                prop_assert!(structural.is_empty());
                continue;
            }
            let free: Vec<usize> = (0..n).filter(|&i| maxima[i].unwrap() > 1e-7).collect();
            prop_assert_eq!(&free, &structural, "LP and structural free sets differ for {:?}", a);
            prop_assert!(free.is_empty() || free.len() == width);
            for &i in &free {
                prop_assert!((maxima[i].unwrap() - top(&m, members[i])).abs() < 1e-6);
            }
        }
    }
}

#[test]
fn unbounded_general_members_are_refused_with_the_set_named() {
    let mut m = Model::new();
    let x = m.continuous(0.0, f64::INFINITY).unwrap();
    let y = m.continuous(0.0, 1.0).unwrap();
    let z = m.continuous(0.0, 1.0).unwrap();
    m.add_named("pair", Constraint::sos2(vec![x, y, z], vec![1.0, 2.0, 3.0]))
        .unwrap();
    let log = EncodingOptions {
        sos: SosEncoding::Logarithmic,
        ..Default::default()
    };
    let e = m.encode(&log).unwrap_err();
    assert!(
        matches!(&e, mixcone::EncodeError::UnboundedSosMember { place, var } if place.contains("pair") && var == "x0"),
        "{e}"
    );
    // `auto`, the default, keeps such a set for native branching
    let auto = m.encode(&EncodingOptions::default()).unwrap();
    assert_eq!(auto.model.stats().sos2, 1);
    assert_eq!(auto.model.stats().binaries, 0);
    assert_eq!(auto.model.lower().unwrap().form.sos.len(), 1);
    // the same members as convex weights need no bounds
    let mut m = Model::new();
    let v: Vec<Var> = (0..3)
        .map(|_| m.continuous(0.0, f64::INFINITY).unwrap())
        .collect();
    m.add(v.iter().sum::<LinExpr>().equals(1.0)).unwrap();
    m.add(Constraint::sos2(v, vec![1.0, 2.0, 3.0])).unwrap();
    assert!(m.encode(&EncodingOptions::default()).is_ok());
}

#[test]
fn per_constraint_choice_overrides_the_default() {
    let mut m = Model::new();
    let a: Vec<Var> = (0..9).map(|_| m.continuous(0.0, 1.0).unwrap()).collect();
    let b: Vec<Var> = (0..9).map(|_| m.continuous(0.0, 1.0).unwrap()).collect();
    let w: Vec<f64> = (0..9).map(f64::from).collect();
    m.add(Constraint::sos2(a, w.clone())).unwrap();
    m.add(Constraint::sos2(b, w)).unwrap();
    let mut opts = EncodingOptions::default();
    opts.overrides.insert(1, SosEncoding::Linear);
    let enc = m.encode(&opts).unwrap();
    assert_eq!(enc.model.stats().binaries, 3 + 8);
    // the options serialise
    let text = serde_json::to_string(&opts).unwrap();
    assert_eq!(
        serde_json::from_str::<EncodingOptions>(&text).unwrap(),
        opts
    );
}

#[test]
fn a_refused_vardef_name_clash_falls_back_to_a_generated_name() {
    let mut m = Model::new();
    let v: Vec<Var> = (0..3).map(|_| m.continuous(0.0, 1.0).unwrap()).collect();
    m.add_var(VarDef::continuous().named("c0.y0")).unwrap();
    m.add(Constraint::sos1(v, vec![1.0, 2.0, 3.0])).unwrap();
    let enc = m.encode(&EncodingOptions::default()).unwrap();
    assert_eq!(enc.model.stats().binaries, 2);
}
