//! The certified Q1 of 3- and 4-contact sets on the built-in objects'
//! surface samples, at the default tolerance (relative gap 1e-3).
//!
//! `cargo bench -p mixcone-grasp --bench q1`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use mixcone_grasp::objects;
use mixcone_grasp::{sample_surface, Contact, Object, Q1Options, SampleOptions, WrenchSpace};

/// Sets of `k` samples of the cylinder in force closure (certified), up to `count`.
fn closure_sets(k: usize, count: usize) -> (WrenchSpace, Vec<Vec<Contact>>) {
    let object = Object::load(objects::path("cylinder.obj"), 0.05).expect("the cylinder");
    let samples = sample_surface(
        &object,
        &SampleOptions {
            points: 40,
            ..Default::default()
        },
    )
    .expect("samples");
    let space = WrenchSpace::new(object.centroid, object.r_max, 0.7).expect("a wrench space");
    let n = samples.points.len();
    let mut sets = Vec::new();
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    while sets.len() < count {
        let set: Vec<Contact> = (0..k)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                samples.contact((state >> 33) as usize % n)
            })
            .collect();
        if space
            .q1_certified(&set, &Q1Options::default())
            .in_force_closure()
        {
            sets.push(set);
        }
    }
    (space, sets)
}

fn certified_q1(c: &mut Criterion) {
    let mut group = c.benchmark_group("q1_certified");
    for k in [3, 4] {
        let (space, sets) = closure_sets(k, 64);
        group.bench_with_input(BenchmarkId::new("contacts", k), &sets, |b, sets| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % sets.len();
                space.q1_certified(&sets[i], &Q1Options::default())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, certified_q1);
criterion_main!(benches);
