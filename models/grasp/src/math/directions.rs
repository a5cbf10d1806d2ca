//! Deterministic, well-spread unit directions in 3 and 6 dimensions.

use nalgebra::{SVector, Vector3};

use crate::math::rng::SplitMix64;

/// `n` directions on the unit 2-sphere by the Fibonacci lattice (even spacing).
pub fn sphere_directions(n: usize) -> Vec<Vector3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = golden * i as f64;
            Vector3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

/// A 6-vector (wrench-space direction).
pub type Wrench = SVector<f64, 6>;

/// `n` unit directions in 6-D: the 12 coordinate directions `+-e_k`, then
/// points spread by a greedy farthest-point pass over `8 n` seeded Gaussian
/// candidates (a fixed, deterministic set for a given `n`).
pub fn wrench_directions(n: usize) -> Vec<Wrench> {
    let mut out: Vec<Wrench> = Vec::with_capacity(n.max(12));
    for k in 0..6 {
        for s in [1.0, -1.0] {
            let mut e = Wrench::zeros();
            e[k] = s;
            out.push(e);
        }
    }
    if n <= out.len() {
        out.truncate(n.max(1));
        return out;
    }
    let mut rng = SplitMix64::new(0x5155_4131); // a fixed seed: the set never changes
    let candidates: Vec<Wrench> = (0..8 * n)
        .map(|_| Wrench::from_fn(|_, _| rng.normal()).normalize())
        .collect();
    // farthest point: each candidate's largest cosine to the chosen set
    let mut closest: Vec<f64> = candidates
        .iter()
        .map(|c| {
            out.iter()
                .map(|o| c.dot(o))
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    while out.len() < n {
        let (best, _) = closest
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1).then(a.0.cmp(&b.0)))
            .expect("candidates remain");
        let chosen = candidates[best];
        out.push(chosen);
        for (c, cl) in candidates.iter().zip(closest.iter_mut()) {
            *cl = cl.max(c.dot(&chosen));
        }
        closest[best] = f64::INFINITY;
    }
    out
}
