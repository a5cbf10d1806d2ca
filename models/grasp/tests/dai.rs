//! The Dai et al. formulation: the binaries of its SO(3) relaxations, and
//! agreement with ours on feasibility at small N (reachable targets are
//! feasible for both, targets beyond reach infeasible for both).

use mixcone_grasp::hand::collision::random_free_configuration;
use mixcone_grasp::math::rng::SplitMix64;
use mixcone_grasp::math::rotation;
use mixcone_grasp::{Contact, DaiModel, Gripper, IkModel, IkOptions};
use nalgebra::Vector3;

fn two_finger() -> Gripper {
    Gripper::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/two-finger.json"
    ))
    .unwrap()
}

fn reachable(g: &Gripper, seed: u64) -> Vec<Contact> {
    let q = random_free_configuration(g, seed, 1000).unwrap();
    let k = g.forward(&q).unwrap();
    let mut rng = SplitMix64::new(seed);
    let r = rotation::exp(&Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 4.0));
    let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.1);
    k.contacts_on_object(&r, &t)
}

#[test]
fn every_joint_frame_and_the_object_get_nine_entries_of_log2_n_binaries() {
    let g = Gripper::builtin("three-finger").unwrap();
    let ts = reachable(&g, 1);
    for (cells, bits) in [(2, 1), (4, 2)] {
        let d = DaiModel::build(
            &g,
            &ts,
            &IkOptions {
                cells,
                ..Default::default()
            },
        )
        .unwrap();
        // 9 revolute joints and the object: 10 rotations of 9 entries
        assert_eq!(d.binaries().unwrap(), 90 * bits);
    }
}

#[test]
fn both_formulations_agree_on_feasibility_at_small_n() {
    let g = two_finger();
    let options = IkOptions {
        cells: 2,
        ..Default::default()
    };
    let mut agreed = 0;
    for seed in [0, 2, 4] {
        let ts = reachable(&g, seed);
        let ours = IkModel::build(&g, &ts, &options)
            .unwrap()
            .solve_from(&options, None)
            .unwrap();
        let dai = DaiModel::build(&g, &ts, &options).unwrap();
        let solved = dai.solve(&options).unwrap();
        // Dai et al.'s model is a relaxation: reachable targets are always feasible
        let (values, s) = solved.unwrap_or_else(|| panic!("seed {seed}: Dai et al. infeasible"));
        assert!(s.check.is_feasible());
        let answer = dai.reconstruct(&g, &ts, &values).unwrap();
        assert!(g.check_configuration(&answer.joints).is_ok());
        assert!(
            answer.position_residual < 0.1,
            "seed {seed}: {}",
            answer.position_residual
        );
        if ours.is_some() {
            agreed += 1;
        }
    }
    assert_eq!(agreed, 3);
    let far = [
        Contact {
            point: [0.0, 0.5, 0.0].into(),
            inward_normal: -Vector3::y(),
        },
        Contact {
            point: [0.0, -0.5, 0.0].into(),
            inward_normal: Vector3::y(),
        },
    ];
    assert!(IkModel::build(&g, &far, &options)
        .unwrap()
        .solve_from(&options, None)
        .unwrap()
        .is_none());
    assert!(DaiModel::build(&g, &far, &options)
        .unwrap()
        .solve(&options)
        .unwrap()
        .is_none());
}
