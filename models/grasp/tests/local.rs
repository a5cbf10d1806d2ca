//! The local exact IK (Section V): targets made by forward kinematics under a
//! random object pose are met exactly; a found answer always meets every
//! exact constraint; far targets are never claimed.

use mixcone_grasp::hand::collision::{detect, random_free_configuration};
use mixcone_grasp::math::rng::SplitMix64;
use mixcone_grasp::math::rotation;
use mixcone_grasp::{
    solve_local, Configuration, Contact, FingerTarget, Gripper, Kinematics, LocalOptions,
};
use nalgebra::{Rotation3, Vector3};

fn targets(g: &Gripper, seed: u64) -> Vec<FingerTarget> {
    let q = random_free_configuration(g, seed, 1000).unwrap();
    let k = g.forward(&q).unwrap();
    let mut rng = SplitMix64::new(seed ^ 0x5EED);
    let r = rotation::exp(&Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 4.0));
    let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.1);
    k.contacts_on_object(&r, &t)
        .into_iter()
        .map(FingerTarget::Point)
        .collect()
}

/// The fingertips of `kin` as point targets, the object at the palm's frame.
fn tips_as_targets(kin: &Kinematics) -> Vec<FingerTarget> {
    kin.contacts_on_object(&Rotation3::identity(), &Vector3::zeros())
        .into_iter()
        .map(FingerTarget::Point)
        .collect()
}

#[test]
fn reachable_targets_are_met_exactly() {
    for name in ["three-finger", "barrett"] {
        let g = Gripper::builtin(name).unwrap();
        let mut found = 0;
        for seed in 0..6 {
            let ts = targets(&g, seed);
            if let Some(a) = solve_local(&g, &ts, None, None, &LocalOptions::default()).unwrap() {
                found += 1;
                assert!(
                    a.position_residual <= 1e-5,
                    "{name} {seed}: {}",
                    a.position_residual
                );
                assert!(a.normal_residual <= 0.05);
                assert!(g.check_configuration(&a.joints).is_ok());
                // recomputed independently from the answer
                let kin = g.forward(&a.joints).unwrap();
                for (f, t) in ts.iter().enumerate() {
                    let FingerTarget::Point(c) = t else {
                        unreachable!()
                    };
                    let want = a.rotation * c.point.coords + a.translation;
                    assert!((kin.tip_points[f].coords - want).norm() <= 1e-5);
                }
            }
        }
        assert!(
            found >= 4,
            "{name}: only {found} of 6 reachable target sets met"
        );
    }
}

#[test]
fn a_warm_start_at_the_answer_is_kept() {
    let g = Gripper::builtin("three-finger").unwrap();
    let q = random_free_configuration(&g, 11, 1000).unwrap();
    let kin = g.forward(&q).unwrap();
    let ts = tips_as_targets(&kin);
    let warm = Configuration {
        joints: q.clone(),
        rotation: Rotation3::identity(),
        translation: Vector3::zeros(),
    };
    let options = LocalOptions {
        starts: 1,
        ..Default::default()
    };
    let a = solve_local(&g, &ts, None, Some(&warm), &options)
        .unwrap()
        .unwrap();
    assert!(a.position_residual < 1e-9);
}

#[test]
fn targets_wider_than_the_hand_are_not_claimed() {
    let g = Gripper::builtin("three-finger").unwrap();
    let far = |x: f64, y: f64| {
        FingerTarget::Point(Contact {
            point: [x, y, 0.0].into(),
            inward_normal: Vector3::new(-x, -y, 0.0).normalize(),
        })
    };
    let ts = [far(1.0, 0.0), far(-0.5, 0.87), far(-0.5, -0.87)];
    assert!(solve_local(&g, &ts, None, None, &LocalOptions::default())
        .unwrap()
        .is_none());
}

#[test]
fn a_wrong_number_of_targets_is_an_error() {
    let g = Gripper::builtin("three-finger").unwrap();
    let ts = targets(&g, 1);
    assert!(solve_local(&g, &ts[..2], None, None, &LocalOptions::default()).is_err());
}

/// Targets reached with two of each finger's three dofs at their limits:
/// the warm start keeps those at the limits and turns the third away. A step that
/// pushes a joint at a limit outwards is solved again without it, so the
/// other joints still get the step they need (the projected descent alone
/// loses it).
#[test]
fn targets_reached_at_the_joint_limits_are_met_from_a_nearby_start() {
    let g = Gripper::builtin("three-finger").unwrap();
    let limits = g.limits();
    let mut met = 0;
    let mut trials = 0;
    for seed in 0..40 {
        let mut rng = SplitMix64::new(100 + seed);
        // each finger's second dof at its lower limit, third at its upper, first random
        let q: Vec<f64> = limits
            .iter()
            .enumerate()
            .map(|(d, &(lo, hi))| match d % 3 {
                1 => lo,
                2 => hi,
                _ => lo + rng.uniform() * (hi - lo),
            })
            .collect();
        let kin = g.forward(&q).unwrap();
        let id = Rotation3::identity();
        if !detect(&g, None, &kin, &id, &Vector3::zeros()).is_empty() {
            continue; // the fingers collide there: no exact answer
        }
        trials += 1;
        let ts = tips_as_targets(&kin);
        let start: Vec<f64> = q
            .iter()
            .zip(&limits)
            .enumerate()
            .map(|(d, (&x, &(lo, hi)))| {
                if d % 3 == 0 {
                    (x + 0.6 * (hi - lo) * (rng.uniform() - 0.5)).clamp(lo, hi)
                } else {
                    x
                }
            })
            .collect();
        let warm = Configuration {
            joints: start,
            rotation: Rotation3::identity(),
            translation: Vector3::zeros(),
        };
        let options = LocalOptions {
            starts: 1,
            ..Default::default()
        };
        if let Some(a) = solve_local(&g, &ts, None, Some(&warm), &options).unwrap() {
            assert!(a.position_residual <= 1e-5 && a.normal_residual <= 0.05);
            met += 1;
        }
    }
    assert!(
        trials >= 8 && met >= trials - 1,
        "only {met} of {trials} met"
    );
}
