//! Collision detection, the lazy rows of Eqs. 9-10, and the collision loop
//! of `solve_node_ik` around them (small cases at N = 2).

use mixcone_grasp::hand::collision::{detect, Pair};
use mixcone_grasp::ik::collision_rows::CollisionRows;
use mixcone_grasp::{Contact, Gripper, IkModel, IkOptions, Mesh, NormalCone, Object, Sphere};
use mixcone_grasp::{Found, IkVerdict, Unresolved};
use nalgebra::{Point3, Rotation3, Vector3};

/// A cube of half side `h` centred at the origin, as an object.
fn cube(h: f64) -> Object {
    let mut text = String::new();
    for z in [-h, h] {
        for (x, y) in [(-h, -h), (h, -h), (h, h), (-h, h)] {
            text += &format!("v {x} {y} {z}\n");
        }
    }
    text += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    let mut mesh = Mesh::from_obj(&text, "cube").unwrap();
    mesh.orient_outward();
    Object::from_mesh(mesh, "cube").unwrap()
}

/// The fingertips of `gripper` at `joints` as point targets in the palm frame.
fn fingertip_targets(gripper: &Gripper, joints: &[f64]) -> Vec<Contact> {
    let kin = gripper.forward(joints).unwrap();
    kin.tip_points
        .iter()
        .zip(&kin.tip_normals)
        .map(|(p, n)| Contact {
            point: *p,
            inward_normal: *n,
        })
        .collect()
}

#[test]
fn a_cube_pressed_into_the_palm_is_detected_with_its_depth() {
    let g = Gripper::builtin("three-finger").unwrap();
    let kin = g.forward(&[0.0; 9]).unwrap();
    let object = cube(0.01);
    assert_eq!(object.parts.len(), 1);
    let r = Rotation3::identity();
    // the cube spans z in [-0.005, 0.015]; the palm's top face is z = 0
    let hits = detect(&g, Some(&object), &kin, &r, &Vector3::new(0.0, 0.0, 0.005));
    assert_eq!(hits.len(), 1, "{hits:?}");
    let h = hits[0];
    assert_eq!(
        h.pair,
        Pair::LinkObject {
            link: 0,
            shape: 0,
            part: 0
        }
    );
    assert!((h.depth - 0.005).abs() < 1e-6, "{}", h.depth);
    // the witness on the cube is its bottom face, in the cube's own frame
    assert!((h.a.z + 0.01).abs() < 1e-6, "{}", h.a);
    // lifted clear of the palm and between the straight fingers: no collision
    assert!(detect(&g, Some(&object), &kin, &r, &Vector3::new(0.0, 0.0, 0.02)).is_empty());
    // fingertip links never count: a cube around a fingertip is no hit
    let tip = kin.tip_points[0];
    let at_tip = detect(&g, Some(&cube(0.004)), &kin, &r, &tip.coords);
    assert!(at_tip.iter().all(
        |h| !matches!(h.pair, Pair::LinkObject { link, .. } if g.tip_links().contains(&link))
    ));
}

#[test]
fn each_pair_gets_its_binaries_once_and_rows_every_time() {
    let g = Gripper::builtin("three-finger").unwrap();
    let kin = g.forward(&g.mid()).unwrap();
    let targets = kin.contacts_on_object(&Rotation3::identity(), &Vector3::zeros());
    let mut ik = IkModel::build(&g, &targets, &IkOptions::default()).unwrap();
    let before = ik.model.stats();
    let binaries = |ik: &IkModel| {
        ik.model
            .encode(&Default::default())
            .unwrap()
            .model
            .stats()
            .binaries
    };
    let b0 = binaries(&ik);
    let mut rows = CollisionRows::new(8);
    let hit = mixcone_grasp::hand::collision::Hit {
        pair: Pair::LinkObject {
            link: 0,
            shape: 0,
            part: 0,
        },
        a: Point3::new(0.0, 0.0, -0.01),
        b: Point3::new(0.0, 0.0, 0.0),
        depth: 0.005,
    };
    rows.add(&mut ik, &g, &hit).unwrap();
    let once = ik.model.stats();
    assert_eq!(once.sos1, before.sos1 + 1);
    assert_eq!(once.rows, before.rows + 1 + 8); // sum of weights, one row per direction
    assert_eq!(binaries(&ik), b0 + 3); // ceil(log2 8)
    rows.add(&mut ik, &g, &hit).unwrap();
    let twice = ik.model.stats();
    assert_eq!((twice.sos1, twice.rows), (once.sos1, once.rows + 8));
    assert_eq!(binaries(&ik), b0 + 3);
    assert_eq!((rows.pairs(), rows.rows), (1, 16));
}

#[test]
fn a_detected_penetration_is_removed_by_the_collision_rows() {
    use mixcone_grasp::hand::collision::{detect, random_free_configuration};
    use mixcone_grasp::math::rng::SplitMix64;
    use mixcone_grasp::math::rotation;
    use mixcone_grasp::solve_grasp_ik;
    // two opposed fingers at N = 2: among reachable targets, the first whose
    // first MICP answer has the fingers colliding; the rows of that collision
    // must send them apart
    let g = Gripper::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/two-finger.json"
    ))
    .unwrap();
    let request = micp_only_at_n2();
    let mut removed = 0;
    for seed in 0..40 {
        let q = random_free_configuration(&g, seed, 1000).unwrap();
        let k = g.forward(&q).unwrap();
        let mut rng = SplitMix64::new(seed);
        let r = rotation::exp(&Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 4.0));
        let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.1);
        let targets: Vec<Contact> = k.contacts_on_object(&r, &t);
        let first = IkModel::build(&g, &targets, &request.ik).unwrap();
        let Some((values, _)) = first.solve_from(&request.ik, None).unwrap() else {
            continue;
        };
        let a = first.configuration(&g, &values);
        let kin = g.forward(&a.joints).unwrap();
        if detect(&g, None, &kin, &a.rotation, &a.translation).is_empty() {
            continue;
        }
        let outcome = solve_grasp_ik(&g, None, &targets, &request).unwrap();
        if outcome.collisions_added == 0 {
            continue; // the polish alone fixed it
        }
        assert!(outcome.micp_solves >= 2, "{outcome:?}");
        if let Some(a) = outcome.answer() {
            let kin = g.forward(&a.joints).unwrap();
            assert!(
                detect(&g, None, &kin, &a.rotation, &a.translation).is_empty(),
                "seed {seed}: still colliding"
            );
            removed += 1;
            if removed == 1 {
                return;
            }
        }
    }
    panic!("no collision removed by rows in 40 target sets");
}

#[test]
fn a_spent_time_budget_leaves_the_check_unresolved_never_infeasible() {
    let g = Gripper::builtin("three-finger").unwrap();
    let targets = fingertip_targets(&g, &g.mid());
    let request = mixcone_grasp::IkRequest {
        ik: IkOptions {
            cells: 2,
            ..Default::default()
        },
        local: None,
        time_budget: Some(0.0),
        ..Default::default()
    };
    let o = mixcone_grasp::solve_grasp_ik(&g, None, &targets, &request).unwrap();
    assert_eq!(o.feasible(), None, "{o:?}");
    assert_eq!(o.micp_solves, 0);
    assert!(
        matches!(o.unresolved(), Some(Unresolved::Budget { .. })),
        "{o:?}"
    );
}

/// A collision the rows cannot see: at N = 2 the Barrett's interpolated
/// links can be apart where the exact ones (at the reconstructed joints)
/// collide. The rows of that collision leave the MICP's answer where it
/// was; the loop then asks, for the same hits, for the depth plus the
/// model's error at the answer, which moves it, and the next answer
/// polishes to an exact configuration free of collisions.
#[test]
fn a_collision_the_model_cannot_see_gets_rows_beyond_its_error() {
    use mixcone_grasp::solve_node_ik;
    let g = Gripper::builtin("barrett").unwrap();
    let request = micp_only_at_n2();
    // seed 2: found by search; spheres of radius 5 cm about a reachable
    // configuration's fingertips and wide normal cones
    let region = wide_regions(&barrett_contacts(&g));
    let outcome = solve_node_ik(&g, None, &region, &request, None).unwrap();
    assert_eq!(outcome.feasible(), Some(true), "{outcome:?}");
    assert!(
        matches!(
            outcome.verdict,
            IkVerdict::Feasible {
                by: Found::Polished,
                ..
            }
        ),
        "{outcome:?}"
    );
    // the first rows, the repeat, the rows beyond the model's error
    assert_eq!((outcome.micp_solves, outcome.collisions_added), (3, 2));
    let a = outcome.answer().unwrap();
    let kin = g.forward(&a.joints).unwrap();
    assert!(detect(&g, None, &kin, &a.rotation, &a.translation).is_empty());
}

/// The same collision step by step: its rows of Eqs. 9-10 hold at the
/// answer that collides (the stall), the rows beyond the model's error do
/// not, and that error is the distance between the model's witness points
/// and the exact ones.
#[test]
fn rows_beyond_the_model_error_cut_the_answer_that_the_plain_rows_keep() {
    use mixcone_grasp::ik::collision_rows::ExactPose;
    let g = Gripper::builtin("barrett").unwrap();
    let region = wide_regions(&barrett_contacts(&g));
    let options = micp_only_at_n2().ik;
    let mut ik = IkModel::build_node(&g, &region, &options).unwrap();
    let mut rows = CollisionRows::new(8);
    let (values, _) = ik.solve_from(&options, None).unwrap().unwrap();
    let config = ik.configuration(&g, &values);
    let kin = g.forward(&config.joints).unwrap();
    let hits = detect(&g, None, &kin, &config.rotation, &config.translation);
    assert!(!hits.is_empty());
    for h in &hits {
        rows.add(&mut ik, &g, h).unwrap();
    }
    let start = rows.extend_start(values, ik.model.num_vars());
    let (again, _) = ik.solve_from(&options, Some(&start)).unwrap().unwrap();
    assert!(ik.model.check(&again, 1e-6).unwrap().is_feasible());
    let repeat = ik.configuration(&g, &again);
    let moved = repeat
        .joints
        .iter()
        .zip(&config.joints)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(moved < 1e-9, "the plain rows moved the joints by {moved}");
    let kin = g.forward(&repeat.joints).unwrap();
    let hits = detect(&g, None, &kin, &repeat.rotation, &repeat.translation);
    assert!(!hits.is_empty(), "the plain rows were expected to stall");
    let at = ExactPose {
        values: &again,
        configuration: &repeat,
        kin: &kin,
    };
    for h in &hits {
        let error = rows.add_beyond_model_error(&mut ik, &g, h, &at).unwrap();
        assert!(error > h.depth, "model error {error}, depth {}", h.depth);
    }
    let report = ik.model.check(&again, 1e-6).unwrap();
    assert!(!report.is_feasible(), "the answer still meets every row");
}

/// `refute_only`: the first MICP answer ends the call, colliding or not
/// (the region of the collision the model cannot see above, whose first
/// answer collides); it
/// is a relaxation of the whole check, and proves infeasibility where the
/// whole check's first MICP does.
#[test]
fn a_refuting_check_stops_at_the_first_answer_and_still_proves_infeasibility() {
    use mixcone_grasp::hand::collision::detect;
    use mixcone_grasp::math::rng::SplitMix64;
    use mixcone_grasp::{solve_node_ik, FingerTarget};
    let g = Gripper::builtin("barrett").unwrap();
    let request = mixcone_grasp::IkRequest {
        refute_only: true,
        ..micp_only_at_n2()
    };
    let contacts = barrett_contacts(&g);
    let region = wide_regions(&contacts);
    let outcome = solve_node_ik(&g, None, &region, &request, None).unwrap();
    assert_eq!(outcome.feasible(), Some(true), "{outcome:?}");
    assert!(
        matches!(
            outcome.verdict,
            IkVerdict::Feasible {
                by: Found::Relaxation,
                ..
            }
        ) && !outcome.exact()
    );
    assert_eq!((outcome.micp_solves, outcome.collisions_added), (1, 0));
    let a = outcome.answer().cloned().unwrap();
    let kin = g.forward(&a.joints).unwrap();
    assert!(
        !detect(&g, None, &kin, &a.rotation, &a.translation).is_empty(),
        "the first answer was expected to collide (the loop above adds rows)"
    );
    // a relaxation of the whole check: never infeasible where that is
    // feasible, and infeasible where its first MICP is
    let full = micp_only_at_n2();
    let (mut feasible, mut infeasible) = (0, 0);
    for seed in 0..30u64 {
        let mut rng = SplitMix64::new(100 + seed);
        let mut random = || Vector3::from_fn(|_, _| rng.uniform() - 0.5);
        // even seeds: wide regions about nearby points; odd seeds: small
        // spheres about far-shifted points and narrow cones about random axes
        let wide = seed % 2 == 0;
        let targets: Vec<FingerTarget> = contacts
            .iter()
            .map(|c| FingerTarget::Region {
                spheres: if wide {
                    vec![Sphere {
                        center: c.point + random() * 0.02,
                        radius2: 0.0025,
                    }]
                } else {
                    vec![Sphere {
                        center: c.point + random() * 0.3,
                        radius2: 0.0004,
                    }]
                },
                cones: if wide {
                    vec![NormalCone {
                        axis: c.inward_normal,
                        eps: 0.5,
                    }]
                } else {
                    vec![NormalCone {
                        axis: random().normalize(),
                        eps: 0.05,
                    }]
                },
            })
            .collect();
        let whole = solve_node_ik(&g, None, &targets, &full, None).unwrap();
        let refuting = solve_node_ik(&g, None, &targets, &request, None).unwrap();
        if whole.feasible() == Some(true) {
            assert_eq!(refuting.feasible(), Some(true), "seed {seed}: {refuting:?}");
            feasible += 1;
        }
        if whole.feasible() == Some(false) && whole.micp_solves == 1 {
            assert_eq!(
                refuting.feasible(),
                Some(false),
                "seed {seed}: {refuting:?}"
            );
            infeasible += 1;
        }
    }
    assert!(
        feasible > 0 && infeasible > 0,
        "{feasible} feasible, {infeasible} infeasible"
    );
}

/// The contacts of a free Barrett configuration (seed 2, found by search),
/// on an object turned and shifted at random.
fn barrett_contacts(g: &Gripper) -> Vec<Contact> {
    use mixcone_grasp::hand::collision::random_free_configuration;
    use mixcone_grasp::math::rng::SplitMix64;
    let seed = 2;
    let q = random_free_configuration(g, seed, 1000).unwrap();
    let k = g.forward(&q).unwrap();
    let mut rng = SplitMix64::new(seed);
    let r =
        mixcone_grasp::math::rotation::exp(&Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 4.0));
    let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.1);
    k.contacts_on_object(&r, &t)
}

/// Spheres of radius 5 cm about the contacts and wide normal cones.
fn wide_regions(contacts: &[Contact]) -> Vec<mixcone_grasp::FingerTarget> {
    contacts
        .iter()
        .map(|c| mixcone_grasp::FingerTarget::Region {
            spheres: vec![Sphere {
                center: c.point,
                radius2: 0.0025,
            }],
            cones: vec![NormalCone {
                axis: c.inward_normal,
                eps: 0.5,
            }],
        })
        .collect()
}

/// The IK request of these tests: the MICP alone (no local solve) at N = 2.
fn micp_only_at_n2() -> mixcone_grasp::IkRequest {
    mixcone_grasp::IkRequest {
        ik: IkOptions {
            cells: 2,
            ..Default::default()
        },
        local: None,
        ..Default::default()
    }
}

/// The configuration `0, 0.5, 0.75, 0, 0.5, 0, 0, 0.5, 0.75` of the
/// 3-finger gripper, whose fingertip targets an IK search once chased for
/// minutes: its links collide with each other, and detection names them.
#[test]
fn the_configuration_of_the_long_ik_case_collides_with_itself() {
    let g = Gripper::builtin("three-finger").unwrap();
    let joints = [0.0, 0.5, 0.75, 0.0, 0.5, 0.0, 0.0, 0.5, 0.75];
    let kin = g.forward(&joints).unwrap();
    let hits = detect(&g, None, &kin, &Rotation3::identity(), &Vector3::zeros());
    let name = |(link, _): (usize, usize)| g.links[link].name.as_str();
    let pairs: Vec<(&str, &str)> = hits
        .iter()
        .filter_map(|h| match h.pair {
            Pair::LinkLink { a, b } => Some((name(a), name(b))),
            Pair::LinkObject { .. } => None,
        })
        .collect();
    assert_eq!(pairs.len(), hits.len(), "no object, so only link pairs");
    // the proximal links of fingers 1 and 2 overlap by millimetres, not by rounding
    assert!(pairs.contains(&("f1_proximal", "f2_proximal")), "{pairs:?}");
    assert!(hits.iter().any(|h| h.depth > 5e-3), "{hits:?}");
}

/// When the collision loop ends without a configuration, the outcome names
/// the bodies that collided in the last MICP answer.
#[test]
fn a_loop_that_ends_colliding_names_the_colliding_links() {
    let g = Gripper::builtin("three-finger").unwrap();
    let targets = fingertip_targets(&g, &[0.0, 0.5, 0.75, 0.0, 0.5, 0.0, 0.0, 0.5, 0.75]);
    let request = mixcone_grasp::IkRequest {
        ik: IkOptions {
            cells: 2,
            ..Default::default()
        },
        local: None,
        max_solves: 1,
        ..Default::default()
    };
    let o = mixcone_grasp::solve_grasp_ik(&g, None, &targets, &request).unwrap();
    assert_eq!(o.micp_solves, 1);
    // the MICP's first answer has the fingers through each other, and the
    // loop is at its cap
    assert!(
        o.answer().is_none() && matches!(o.unresolved(), Some(Unresolved::CollisionCap { .. })),
        "{o:?}"
    );
    assert!(!o.colliding.is_empty(), "{o:?}");
    assert!(o.colliding.iter().all(|p| p.contains(" / ")), "{o:?}");
}
