//! Forward kinematics of the built-in grippers against poses computed by
//! hand: the 3-finger gripper from its geometry, the Barrett Hand from the
//! DH parameters of GraspIt's `models/robots/Barrett/Barrett.xml` (Miller and
//! Allen 2004), written out in the tests below.

use std::f64::consts::PI;

use mixcone_grasp::Gripper;
use nalgebra::{Matrix4, Point3, Vector3, Vector4};

fn close(a: &Point3<f64>, b: &Point3<f64>) -> bool {
    (a - b).norm() < 1e-9
}

#[test]
fn three_finger_at_zero_points_every_finger_straight_up() {
    let g = Gripper::builtin("three-finger").unwrap();
    assert_eq!(g.dofs.len(), 9);
    let k = g.forward(&[0.0; 9]).unwrap();
    let (rb, l, rd) = (0.04, 0.11, 0.009);
    for (i, (p, n)) in k.tip_points.iter().zip(&k.tip_normals).enumerate() {
        let phi = PI / 2.0 + 2.0 * PI / 3.0 * i as f64;
        let radial = Vector3::new(phi.cos(), phi.sin(), 0.0);
        let expected = Point3::from(rb * radial + Vector3::new(0.0, 0.0, l))
            - rd * radial
            - Vector3::new(0.0, 0.0, rd);
        assert!(close(p, &expected), "finger {i}: {p} vs {expected}");
        assert!((n + radial).norm() < 1e-12, "the pad faces the axis");
    }
}

#[test]
fn three_finger_flexion_and_hinge_bend_a_finger_towards_the_axis() {
    let g = Gripper::builtin("three-finger").unwrap();
    let (q, h) = (0.4, 0.7);
    let mut joints = vec![0.0; 9];
    joints[1] = q; // f1_flex
    joints[2] = h; // f1_hinge
    let k = g.forward(&joints).unwrap();
    // finger 1 sits at +y; its bends turn about the world x axis, towards -y
    let (rb, l1, l2, rd) = (0.04, 0.06, 0.05, 0.009);
    let a = q + h;
    let knuckle = Point3::new(0.0, rb, 0.0);
    let end = knuckle
        + l1 * Vector3::new(0.0, -q.sin(), q.cos())
        + l2 * Vector3::new(0.0, -a.sin(), a.cos());
    let x_local = Vector3::new(0.0, a.cos(), a.sin());
    let z_local = Vector3::new(0.0, -a.sin(), a.cos());
    let tip = end - rd * x_local - rd * z_local;
    assert!(
        close(&k.tip_points[0], &tip),
        "{} vs {tip}",
        k.tip_points[0]
    );
    assert!((k.tip_normals[0] + x_local).norm() < 1e-12);
    // the other fingers did not move
    let zero = g.forward(&[0.0; 9]).unwrap();
    assert!(
        close(&k.tip_points[1], &zero.tip_points[1])
            && close(&k.tip_points[2], &zero.tip_points[2])
    );
    // the small gripper is the large one at 0.6 times
    let small = Gripper::builtin("three-finger-small").unwrap();
    let ks = small.forward(&joints).unwrap();
    for (a, b) in ks.tip_points.iter().zip(&k.tip_points) {
        assert!((a.coords - 0.6 * b.coords).norm() < 1e-10);
    }
}

fn rz(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}
fn rx(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}
fn ry(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        c, 0.0, s, 0.0, 0.0, 1.0, 0.0, 0.0, -s, 0.0, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}
fn tr(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new_translation(&Vector3::new(x, y, z))
}
/// One DH joint: Rz(theta) Tx(a) Rx(alpha) (d = 0 throughout the Barrett Hand).
fn dh(theta: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    rz(theta) * tr(a, 0.0, 0.0) * rx(alpha)
}

/// The Barrett fingertips from the DH table, in metres: (point, normal) per finger.
fn barrett_by_hand(d: [f64; 4]) -> Vec<(Point3<f64>, Vector3<f64>)> {
    let deg = PI / 180.0;
    let bases = [
        tr(0.025, 0.0, -0.001) * ry(PI) * dh(d[0] + PI / 2.0, 0.05, -PI / 2.0),
        tr(-0.025, 0.0, -0.001) * dh(d[0] + PI / 2.0, 0.05, PI / 2.0),
        tr(0.0, -0.05, -0.001) * ry(-PI / 2.0) * rz(-PI / 2.0),
    ];
    bases
        .iter()
        .enumerate()
        .map(|(f, base)| {
            let flex = d[f + 1];
            let m =
                base * dh(flex + 5.0 * deg, 0.07, 0.0) * dh(flex / 3.0 + 40.0 * deg, 0.055, 0.0);
            let p = m * Vector4::new(-0.012, 0.008, 0.0, 1.0);
            let n = m * Vector4::new(0.0, 1.0, 0.0, 0.0);
            (Point3::new(p.x, p.y, p.z), Vector3::new(n.x, n.y, n.z))
        })
        .collect()
}

#[test]
fn barrett_matches_its_dh_table() {
    let g = Gripper::builtin("barrett").unwrap();
    assert_eq!(g.dofs.len(), 4);
    for seed in 0..20 {
        let d = g.random(seed);
        let k = g.forward(&d).unwrap();
        let hand = barrett_by_hand([d[0], d[1], d[2], d[3]]);
        for (f, (p, n)) in hand.iter().enumerate() {
            assert!(
                close(&k.tip_points[f], p),
                "seed {seed} finger {f}: {} vs {p}",
                k.tip_points[f]
            );
            assert!((k.tip_normals[f] - n).norm() < 1e-9);
        }
    }
    // F2 is the mirror image of F1 in the plane x = 0
    let k = g.forward(&[0.6, 1.0, 1.0, 1.0]).unwrap();
    let (a, b) = (k.tip_points[0], k.tip_points[1]);
    assert!((a.x + b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12 && (a.z - b.z).abs() < 1e-12);
    // the distal joint follows its proximal one: theta = flex / 3 + 40 degrees
    let angles = g.joint_angles(&[0.0, 0.9, 0.0, 0.0]).unwrap();
    assert!(g.joint_angles(&[0.0]).is_err());
    let distal = g.links.iter().position(|l| l.name == "f1_distal").unwrap();
    assert!((angles[distal] - (0.3 + 40f64.to_radians())).abs() < 1e-9);
    // closing the fingers brings the tips together above the palm
    let open = g.forward(&[0.0, 0.0, 0.0, 0.0]).unwrap();
    let shut = g.forward(&[0.0, 1.6, 1.6, 1.6]).unwrap();
    let spread = |k: &mixcone_grasp::Kinematics| (k.tip_points[0] - k.tip_points[2]).norm();
    assert!(spread(&shut) < spread(&open));
}

#[test]
fn configurations_are_checked_and_random_ones_respect_the_limits() {
    for name in Gripper::builtin_names() {
        let g = Gripper::builtin(name).unwrap();
        assert_eq!(g.fingertips.len(), 3, "{name}");
        for seed in 0..10 {
            let q = g.random(seed);
            assert!(g.check_configuration(&q).is_ok());
            assert_eq!(q, g.random(seed));
        }
        assert!(g.forward(&g.mid()).is_ok());
        assert!(g.forward(&vec![0.0; g.dofs.len() + 1]).is_err());
        let mut q = g.mid();
        q[0] = g.dofs[0].upper + 1.0;
        let e = g.forward(&q).unwrap_err().to_string();
        assert!(e.contains(&g.dofs[0].name), "{e}");
    }
}

#[test]
fn malformed_gripper_files_name_the_problem() {
    let bad_parent = r#"{"name": "x", "dofs": [], "links": [{"name": "palm"}, {"name": "a", "parent": "nowhere"}], "fingertips": []}"#;
    let e = Gripper::from_json(bad_parent, "x.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("nowhere"), "{e}");
    let bad_dof = r#"{"name": "x", "dofs": [], "links": [{"name": "palm"}, {"name": "a", "parent": "palm", "joint": {"dof": "q"}}], "fingertips": []}"#;
    assert!(Gripper::from_json(bad_dof, "x.json")
        .unwrap_err()
        .to_string()
        .contains("unknown dof q"));
    let bad_limits = r#"{"name": "x", "dofs": [{"name": "q", "lower": 1.0, "upper": 0.0}], "links": [{"name": "palm"}], "fingertips": []}"#;
    assert!(Gripper::from_json(bad_limits, "x.json").is_err());
    let syntax = "{\"name\": \"x\",\n \"dofs\": [}";
    let e = Gripper::from_json(syntax, "x.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 2"), "{e}");
    assert!(Gripper::builtin("four-finger").is_err());
    // deserialising directly checks the document too: no unresolved gripper exists
    assert!(serde_json::from_str::<Gripper>(bad_parent).is_err());
    let text = serde_json::to_string(&Gripper::builtin("barrett").unwrap()).unwrap();
    let again: Gripper = serde_json::from_str(&text).unwrap();
    assert_eq!(
        again.forward(&again.mid()).unwrap(),
        Gripper::builtin("barrett")
            .unwrap()
            .forward(&again.mid())
            .unwrap()
    );
}
