use mixcone_grasp::collision::{detect, random_free_configuration};
use mixcone_grasp::rng::SplitMix64;
use mixcone_grasp::{rotation, solve_grasp_ik, Contact, Gripper, IkModel, IkOptions, IkRequest};
use nalgebra::Vector3;
fn main() {
    let g = Gripper::load("models/grasp/tests/data/two-finger.json").unwrap();
    for seed in 0..40u64 {
        let q = random_free_configuration(&g, seed, 1000).unwrap();
        let k = g.forward(&q).unwrap();
        let mut rng = SplitMix64::new(seed);
        let r = rotation::exp(&Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 4.0));
        let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.1);
        let targets: Vec<Contact> = k
            .tip_points
            .iter()
            .zip(&k.tip_normals)
            .map(|(p, n)| Contact {
                point: r.inverse() * (p - t),
                inward_normal: r.inverse() * n,
            })
            .collect();
        let request = IkRequest {
            ik: IkOptions {
                cells: 2,
                ..Default::default()
            },
            local: None,
            ..Default::default()
        };
        let first = IkModel::build(&g, &targets, &request.ik).unwrap();
        let Some((values, _)) = first.solve_from(&request.ik, None).unwrap() else {
            continue;
        };
        let a = first.reconstruct(&g, &targets, &values).unwrap();
        let kin = g.forward(&a.joints).unwrap();
        let hit = !detect(&g, None, &kin, &a.rotation, &a.translation).is_empty();
        let o = solve_grasp_ik(&g, None, &targets, &request);
        if let Ok(o) = o {
            if hit {
                println!(
                    "seed {seed}: first collides; coll {} solves {} feasible {}",
                    o.collisions_added,
                    o.micp_solves,
                    o.answer.is_some()
                );
            }
        }
    }
}
