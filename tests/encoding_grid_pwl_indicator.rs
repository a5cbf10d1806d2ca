//! Property tests of the grid, piecewise-linear and indicator encodings.

mod common;

use common::*;
use mixcone::{
    bits_for, BigMRow, Constraint, EncodingOptions, LinExpr, Model, SosEncoding, Status, Var,
    VarDef,
};
use proptest::prelude::*;

fn encoding() -> impl Strategy<Value = SosEncoding> {
    prop_oneof![Just(SosEncoding::Logarithmic), Just(SosEncoding::Linear)]
}

fn grid_model(d: usize, cells: usize) -> (Model, mixcone::Grid) {
    let mut m = Model::new();
    let axes = (0..d)
        .map(|k| (0..=cells).map(|j| j as f64 + 0.1 * k as f64).collect())
        .collect();
    let g = m.add_grid(axes).unwrap();
    (m, g)
}

#[test]
fn grid_binary_counts_follow_the_paper() {
    // d * ceil(log2 N): Liu et al.'s rotation grid (d = 3) at N = 2, 4, 8
    for (cells, bits) in [(2, 3), (4, 6), (8, 9)] {
        let (m, _) = grid_model(3, cells);
        let enc = m.encode(&EncodingOptions::default()).unwrap();
        assert_eq!(enc.model.stats().binaries, bits, "N = {cells}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn grid_assignments_free_exactly_one_cell(d in 1usize..=3, cells in 1usize..=8, enc_kind in encoding()) {
        let (m, g) = grid_model(d, cells);
        let enc = m.encode(&EncodingOptions { sos: enc_kind, ..Default::default() }).unwrap();
        let bins = aux_binaries(&enc);
        let per_axis = match enc_kind {
            SosEncoding::Logarithmic => bits_for(cells),
            SosEncoding::Linear => cells,
            other => unreachable!("{other:?} is not among the encodings of this suite"),
        };
        prop_assert_eq!(bins.len(), d * per_axis);
        let runs = assignments(bins.len());
        // the LP check: only where it stays small
        prop_assume!(runs.len() * g.weights().len() <= 1200);
        let mut cells_reached = std::collections::HashSet::new();
        for a in runs {
            let fixed = with_binaries_fixed(&enc, &bins, &a);
            let maxima: Vec<Option<f64>> = g.weights().iter().map(|&w| lp_max(&fixed, enc.var(w).unwrap())).collect();
            if maxima.iter().any(Option::is_none) {
                prop_assert!(maxima.iter().all(Option::is_none));
                continue;
            }
            let free: Vec<Vec<usize>> = g
                .points()
                .zip(&maxima)
                .filter(|(_, mx)| mx.unwrap() > 1e-7)
                .map(|((idx, _), _)| idx)
                .collect();
            // the corners of one cell: 2^d points, on each axis two adjacent indices
            prop_assert_eq!(free.len(), 1 << d, "{:?} frees {:?}", a, free);
            let low: Vec<usize> = (0..d).map(|k| free.iter().map(|p| p[k]).min().unwrap()).collect();
            for p in &free {
                for k in 0..d {
                    prop_assert!(p[k] == low[k] || p[k] == low[k] + 1);
                }
            }
            // every corner can carry all the weight
            for ((_, mx), _) in g.points().zip(&maxima).filter(|(_, mx)| mx.unwrap() > 1e-7).zip(0..) {
                prop_assert!((mx.unwrap() - 1.0).abs() < 1e-6);
            }
            cells_reached.insert(low);
        }
        prop_assert_eq!(cells_reached.len(), cells.pow(d as u32), "every cell is reachable");
    }

    #[test]
    fn piecewise_linear_functions_solve_to_the_interpolant(
        n in 2usize..12,
        steps in prop::collection::vec(0.1..2.0f64, 11),
        ys in prop::collection::vec(-5.0..5.0f64, 12),
        t in 0.0..1.0f64,
        enc_kind in encoding(),
    ) {
        let mut xs = vec![-1.0];
        for s in &steps[..n - 1] {
            xs.push(xs.last().unwrap() + s);
        }
        let ys = &ys[..n];
        let x0 = xs[0] + t * (xs[n - 1] - xs[0]);
        let mut m = Model::new();
        let x = m.continuous(-100.0, 100.0).unwrap();
        let y = m.add_piecewise_linear(x, &xs, ys).unwrap();
        m.add(x.equals(x0)).unwrap();
        // the interpolant by hand
        let f = |x: f64| {
            let seg = (0..n - 1).find(|&i| x <= xs[i + 1]).unwrap_or(n - 2);
            ys[seg] + (x - xs[seg]) / (xs[seg + 1] - xs[seg]) * (ys[seg + 1] - ys[seg])
        };
        // the solver meets rows to its feasibility tolerance (about 1e-7),
        // which a slope or the sum over the weights can grow tenfold
        let scale = 1.0 + ys.iter().fold(0.0f64, |a, y| a.max(y.abs()));
        for maximise in [false, true] {
            if maximise { m.maximize(y).unwrap() } else { m.minimize(y).unwrap() }
            let opts = EncodingOptions { sos: enc_kind, ..Default::default() };
            let s = m
                .solve_with_encoding(&mixcone_highs::HighsBackend::default(), &Default::default(), &opts)
                .unwrap();
            prop_assert_eq!(s.status, Status::Optimal);
            let xv = s.value(x).unwrap();
            prop_assert!((xv - x0).abs() < 1e-6, "x = {xv}, x0 = {x0}");
            let yv = s.value(y).unwrap();
            prop_assert!((yv - f(xv)).abs() < 1e-6 * scale, "y = {yv}, f(x) = {}", f(xv));
            prop_assert!(s.check.is_feasible());
        }
    }

    #[test]
    fn big_m_off_never_cuts_and_on_enforces(
        bounds in prop::collection::vec((-5.0..5.0f64, 0.0..6.0f64), 1..5),
        coefs in prop::collection::vec(-3.0..3.0f64, 5),
        constant in -2.0..2.0f64,
        rhs in -4.0..4.0f64,
        width in 0.0..3.0f64,
        sense in 0u8..3,
        active in any::<bool>(),
        samples in prop::collection::vec(prop::collection::vec(0.0..1.0f64, 5), 20),
    ) {
        let mut m = Model::new();
        let xs: Vec<Var> = bounds.iter().map(|&(l, w)| m.continuous(l, l + w).unwrap()).collect();
        let b = m.binary().unwrap();
        let mut e: LinExpr = xs.iter().zip(&coefs).map(|(&v, &a)| (v, a)).collect();
        e.add_constant(constant);
        let row = match sense {
            0 => e.clone().leq(rhs),
            1 => e.clone().geq(rhs),
            _ => e.clone().between(rhs, rhs + width),
        };
        m.add(Constraint::indicator(b, active, row.clone())).unwrap();
        let enc = m.encode(&EncodingOptions::default()).unwrap();
        prop_assert_eq!(enc.model.num_vars(), m.num_vars(), "big-M adds no variable");
        let n = xs.len();
        let mut points: Vec<Vec<f64>> = (0..1usize << n)
            .map(|mask| (0..n).map(|i| { let (l, w) = bounds[i]; if mask >> i & 1 == 1 { l + w } else { l } }).collect())
            .collect();
        points.extend(samples.iter().map(|s| (0..n).map(|i| bounds[i].0 + s[i] * bounds[i].1).collect()));
        for p in &points {
            for bv in [0.0, 1.0] {
                let mut full = p.clone();
                full.push(bv);
                let on = (bv == 1.0) == active;
                let admitted = enc.model.check(&full, 1e-9).unwrap().is_feasible();
                if !on {
                    prop_assert!(admitted, "off state cuts {:?}", full);
                } else {
                    let holds = row.violation(&full) <= 1e-9;
                    prop_assert_eq!(admitted, holds, "on state at {:?}", full);
                }
                prop_assert_eq!(m.check(&full, 1e-9).unwrap().is_feasible(), admitted);
            }
        }
        // the tightest M: some box vertex makes each relaxed side exactly tight
        for c in enc.model.constraints() {
            if let Constraint::BigM(BigMRow { row: side, m: big, .. }) = c {
                let worst = points[..1usize << n].iter().map(|p| {
                    let mut full = p.clone();
                    full.push(0.0);
                    let v = side.expr.value(&full);
                    (side.lower - v).max(v - side.upper)
                }).fold(f64::NEG_INFINITY, f64::max);
                prop_assert!((worst - big).abs() < 1e-9 * (1.0 + big.abs()), "M = {} but worst violation {}", big, worst);
            }
        }
    }
}

#[test]
fn indicator_over_an_unbounded_variable_is_an_error_naming_the_row() {
    let mut m = Model::new();
    let x = m
        .add_var(VarDef::continuous().lower(0.0).named("load"))
        .unwrap();
    let b = m.binary().unwrap();
    m.add_named("cap", Constraint::indicator(b, true, x.leq(3.0)))
        .unwrap();
    let e = m.encode(&EncodingOptions::default()).unwrap_err();
    assert!(
        matches!(&e, mixcone::EncodeError::UnboundedIndicator { place, var, side: "upper" } if place.contains("cap") && var == "load"),
        "{e}"
    );
    // the lower side needs only the lower bound
    let mut m = Model::new();
    let x = m
        .add_var(VarDef::continuous().lower(0.0).named("load"))
        .unwrap();
    let b = m.binary().unwrap();
    m.add(Constraint::indicator(b, true, x.geq(3.0))).unwrap();
    let enc = m.encode(&EncodingOptions::default()).unwrap();
    assert_eq!(enc.model.num_constraints(), 1);
}

/// `log-ib` on a grid: with every binary fixed, the weights an LP can make
/// positive are corners of one simplex of the J1 triangulation of one cell
/// (corners whose index parities form a chain: all `d + 1`, or in three
/// dimensions and more, where the pairwise choices can be intransitive, a
/// face of simplices), each able to carry all the weight; every simplex of
/// every cell is reached whole.
#[test]
fn log_ib_grids_free_exactly_one_simplex_of_the_j1_triangulation() {
    for (d, cells) in [(2, 1), (2, 2), (2, 3), (2, 4), (3, 1), (3, 2)] {
        let (m, g) = grid_model(d, cells);
        let opts = EncodingOptions {
            sos: SosEncoding::LogarithmicIb,
            ..Default::default()
        };
        let enc = m.encode(&opts).unwrap();
        let bins = aux_binaries(&enc);
        assert_eq!(
            bins.len(),
            d * bits_for(cells) + d * (d - 1) / 2,
            "d = {d}, N = {cells}"
        );
        let mut simplices = std::collections::HashSet::new();
        for a in assignments(bins.len()) {
            let fixed = with_binaries_fixed(&enc, &bins, &a);
            let maxima: Vec<Option<f64>> = g
                .weights()
                .iter()
                .map(|&w| lp_max(&fixed, enc.var(w).unwrap()))
                .collect();
            if maxima.iter().any(Option::is_none) {
                assert!(maxima.iter().all(Option::is_none));
                continue;
            }
            let free: Vec<Vec<usize>> = g
                .points()
                .zip(&maxima)
                .filter(|(_, mx)| mx.unwrap() > 1e-7)
                .map(|((idx, _), _)| idx)
                .collect();
            assert!(
                free.len() <= d + 1,
                "d = {d}, N = {cells}, {a:?} frees {free:?}"
            );
            if d == 2 {
                assert_eq!(free.len(), 3, "N = {cells}, {a:?} frees {free:?}");
            }
            let low: Vec<usize> = (0..d)
                .map(|k| free.iter().map(|p| p[k]).min().unwrap())
                .collect();
            for p in &free {
                assert!(
                    (0..d).all(|k| p[k] == low[k] || p[k] == low[k] + 1),
                    "{free:?} spans cells"
                );
            }
            // parity vectors pairwise comparable: a chain
            for p in &free {
                for q in &free {
                    let le = (0..d).all(|k| p[k] % 2 <= q[k] % 2);
                    let ge = (0..d).all(|k| p[k] % 2 >= q[k] % 2);
                    assert!(le || ge, "{p:?} and {q:?} are no chain");
                }
            }
            for mx in maxima.iter().flatten().filter(|&&mx| mx > 1e-7) {
                assert!((mx - 1.0).abs() < 1e-6);
            }
            if free.len() == d + 1 {
                let mut key = free.clone();
                key.sort();
                simplices.insert(key);
            }
        }
        let factorial: usize = (1..=d).product();
        assert_eq!(
            simplices.len(),
            cells.pow(d as u32) * factorial,
            "d = {d}, N = {cells}"
        );
    }
}
