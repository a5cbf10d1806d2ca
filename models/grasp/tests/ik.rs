//! The IK MICP: targets made by forward kinematics under a random object pose
//! are found feasible and reconstructed close to the targets; targets wider
//! than the gripper's span are proven infeasible.

use mixcone_grasp::math::rng::SplitMix64;
use mixcone_grasp::math::rotation;
use mixcone_grasp::{solve_ik, Contact, Gripper, IkModel, IkOptions};
use nalgebra::Vector3;

/// Targets in object coordinates from a random configuration and object pose.
fn targets(g: &Gripper, seed: u64) -> (Vec<f64>, Vec<Contact>) {
    let q = g.random(seed);
    let k = g.forward(&q).unwrap();
    let mut rng = SplitMix64::new(seed ^ 0xABCD);
    let w = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 2.0);
    let r = rotation::exp(&w);
    let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.1);
    // palm frame = R * object frame + t, so object point p = R' (tip - t)
    let contacts = k.contacts_on_object(&r, &t);
    (q, contacts)
}

#[test]
fn the_model_has_twelve_binaries_per_log2_cells() {
    let g = Gripper::builtin("three-finger").unwrap();
    let (_, ts) = targets(&g, 1);
    for (cells, bits) in [(2, 1), (4, 2), (8, 3)] {
        let ik = IkModel::build(
            &g,
            &ts,
            &IkOptions {
                cells,
                eps: 0.05,
                ..Default::default()
            },
        )
        .unwrap();
        let enc = ik.model.encode(&Default::default()).unwrap();
        assert_eq!(enc.model.stats().binaries, 12 * bits, "N = {cells}");
    }
}

#[test]
fn reachable_targets_are_found_and_reconstructed() {
    let g = Gripper::builtin("three-finger").unwrap();
    for seed in [1, 2, 3] {
        let (_, ts) = targets(&g, seed);
        let (answer, s) = solve_ik(
            &g,
            &ts,
            &IkOptions {
                cells: 2,
                eps: 0.05,
                ..Default::default()
            },
        )
        .unwrap()
        .unwrap_or_else(|| panic!("seed {seed}: reachable targets reported infeasible"));
        assert!(s.check.is_feasible());
        assert!(g.check_configuration(&answer.joints).is_ok());
        // the relaxation is exact at grid points; at N = 2 (breakpoints pi apart)
        // the residual is of the order of the hand's size times the cell
        assert!(
            answer.position_residual < 0.1,
            "seed {seed}: {}",
            answer.position_residual
        );
        if seed == 3 {
            // a finer grid lands closer
            let (finer, _) = solve_ik(
                &g,
                &ts,
                &IkOptions {
                    cells: 4,
                    eps: 0.05,
                    ..Default::default()
                },
            )
            .unwrap()
            .unwrap();
            assert!(
                finer.position_residual < 0.03,
                "N = 4: {}",
                finer.position_residual
            );
            assert!(finer.position_residual < answer.position_residual);
        }
    }
}

#[test]
fn targets_wider_than_the_gripper_are_infeasible() {
    let g = Gripper::builtin("three-finger").unwrap();
    let far = |x: f64, y: f64| Contact {
        point: [x, y, 0.0].into(),
        inward_normal: Vector3::new(-x, -y, 0.0).normalize(),
    };
    let ts = [far(1.0, 0.0), far(-0.5, 0.87), far(-0.5, -0.87)];
    assert!(solve_ik(&g, &ts, &IkOptions::default()).unwrap().is_none());
}

#[test]
fn a_region_around_reachable_targets_is_feasible_and_one_around_far_targets_is_not() {
    use mixcone_grasp::{eps_prime, node_feasible, FingerTarget, NormalCone, Sphere};
    let g = Gripper::builtin("three-finger").unwrap();
    let opts = IkOptions {
        cells: 2,
        eps: 0.05,
        ..Default::default()
    };
    let region = |ts: &[Contact]| -> Vec<FingerTarget> {
        ts.iter()
            .map(|c| FingerTarget::Region {
                spheres: vec![
                    Sphere {
                        center: c.point,
                        radius2: 1e-4,
                    },
                    Sphere {
                        center: c.point + Vector3::new(0.01, 0.0, 0.0),
                        radius2: 0.04,
                    },
                ],
                cones: vec![NormalCone {
                    axis: c.inward_normal,
                    eps: eps_prime(0.02, 0.05),
                }],
            })
            .collect()
    };
    // Eqs. 6 and 8 relax Eqs. 4 and 7: a node around a feasible leaf is feasible
    let (_, ts) = targets(&g, 3);
    assert!(node_feasible(&g, &region(&ts), &opts).unwrap().is_some());
    // small spheres around points a metre apart stay out of reach
    let far = |x: f64, y: f64| Contact {
        point: [x, y, 0.0].into(),
        inward_normal: Vector3::new(-x, -y, 0.0).normalize(),
    };
    let ts = [far(1.0, 0.0), far(-0.5, 0.87), far(-0.5, -0.87)];
    let tight: Vec<FingerTarget> = ts
        .iter()
        .map(|c| FingerTarget::Region {
            spheres: vec![Sphere {
                center: c.point,
                radius2: 1e-4,
            }],
            cones: vec![NormalCone {
                axis: c.inward_normal,
                eps: 0.05,
            }],
        })
        .collect();
    assert!(node_feasible(&g, &tight, &opts).unwrap().is_none());
}

/// A request without separating directions is refused by name before any
/// solve, also where the local solve alone would meet the targets.
#[test]
fn a_request_without_directions_is_an_input_error() {
    let g = Gripper::builtin("three-finger").unwrap();
    let request = mixcone_grasp::IkRequest {
        directions: 0,
        ..Default::default()
    };
    for seed in 0..4 {
        let (_, contacts) = targets(&g, seed);
        let points: Vec<mixcone_grasp::FingerTarget> = contacts
            .iter()
            .map(|&c| mixcone_grasp::FingerTarget::Point(c))
            .collect();
        let error = mixcone_grasp::solve_node_ik(&g, None, &points, &request, None)
            .unwrap_err()
            .to_string();
        assert!(error.contains("directions"), "seed {seed}: {error}");
    }
}
