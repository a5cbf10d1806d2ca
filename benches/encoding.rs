//! Encoding time: a 3-D grid with N = 8 cells per axis (729 weights), and
//! 1,000 SOS2 sets of 33 convex weights each.
//!
//! Run with `cargo bench --bench encoding`.

use criterion::{criterion_group, criterion_main, Criterion};
use mixcone::{Constraint, EncodingOptions, LinExpr, Model, SosEncoding, VarDef};

fn grid_model() -> Model {
    let mut m = Model::new();
    let axis: Vec<f64> = (0..=8)
        .map(|j| -std::f64::consts::PI + j as f64 * std::f64::consts::PI / 4.0)
        .collect();
    m.add_grid(vec![axis; 3]).expect("a valid grid");
    m
}

fn many_sos2() -> Model {
    let mut m = Model::new();
    let weights: Vec<f64> = (0..33).map(f64::from).collect();
    for _ in 0..1000 {
        let v = m
            .add_vars(33, VarDef::continuous().bounds(0.0, 1.0))
            .expect("valid bounds");
        m.add(v.iter().sum::<LinExpr>().equals(1.0))
            .expect("a valid row");
        m.add(Constraint::sos2(v, weights.clone()))
            .expect("a valid set");
    }
    m
}

fn bench(c: &mut Criterion) {
    let grid = grid_model();
    let sets = many_sos2();
    for (label, enc) in [
        ("log", SosEncoding::Logarithmic),
        ("linear", SosEncoding::Linear),
    ] {
        let opts = EncodingOptions {
            sos: enc,
            ..Default::default()
        };
        c.bench_function(&format!("grid 3-D N=8 ({label})"), |b| {
            b.iter(|| grid.encode(&opts).expect("encodes"))
        });
        c.bench_function(&format!("1000 SOS2 x 33 ({label})"), |b| {
            b.iter(|| sets.encode(&opts).expect("encodes"))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
