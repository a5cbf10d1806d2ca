//! URDF hands: the Barrett BH8-282's ROS description against a forward
//! kinematics written here from the URDF's own numbers, mimic and prismatic
//! joints, `package://` look-ups, and a typed error for every broken file.

// the URDF's numbers as the file writes them (1.5708 for a right angle)
#![allow(clippy::approx_constant)]

use std::path::{Path, PathBuf};

use mixcone_grasp::hand::urdf::gripper_from_urdf;
use mixcone_grasp::{load_urdf, FingertipFile, GraspError, Gripper, PackagePath};

fn hands() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("hands")
}

fn bh282_path() -> PathBuf {
    hands().join("barrett_hand_description/urdf/bh282.urdf")
}

fn bh282() -> Gripper {
    load_urdf(
        bh282_path(),
        hands().join("bh282.fingertips.json"),
        &PackagePath::default(),
    )
    .unwrap()
}

// ---- an evaluation of the URDF chain from the file's numbers -------------

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// The URDF `<origin xyz rpy>`: translation, then Rz(yaw) Ry(pitch) Rx(roll).
fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> M4 {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            xyz[0],
        ],
        [
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            xyz[1],
        ],
        [-sp, cp * sr, cp * cr, xyz[2]],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// A turn by `q` about the unit `axis` (Rodrigues' formula).
fn turn(axis: [f64; 3], q: f64) -> M4 {
    let [x, y, z] = axis;
    let (s, c) = q.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0.0],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0.0],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn apply(m: &M4, p: [f64; 3]) -> [f64; 3] {
    let r = |i: usize| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    [r(0), r(1), r(2)]
}

const MIMIC: f64 = 0.3442622950819672;
const RIGHT: f64 = 1.5708;
const TIP: [f64; 3] = [-0.024, 0.034, 0.0];

/// The three fingertip points at (j32, j11, j12, j22), read off `bh282.urdf`.
fn urdf_tips(q: [f64; 4]) -> [[f64; 3]; 3] {
    let [f3, spread, f1, f2] = q;
    let down = [0.0, 0.0, -1.0];
    let distal = |flex: f64| {
        mul(
            &origin([-0.069936, 0.003, 0.0], [0.0; 3]),
            &turn(down, MIMIC * flex),
        )
    };
    let proximal =
        |rpy: [f64; 3], flex: f64| mul(&origin([-0.05, 0.0, 0.0339], rpy), &turn(down, flex));
    // finger 1: bh_j11 (spread, about -z), bh_j12, bh_j13
    let k1 = mul(
        &origin([-0.025, 0.0, 0.0252], [0.0, 0.0, RIGHT]),
        &turn(down, spread),
    );
    let f1m = mul(&mul(&k1, &proximal([RIGHT, 0.0, 0.0], f1)), &distal(f1));
    // finger 2: bh_j21 mimics bh_j11 about +z
    let k2 = mul(
        &origin([0.025, 0.0, 0.0252], [0.0, 0.0, RIGHT]),
        &turn([0.0, 0.0, 1.0], spread),
    );
    let f2m = mul(
        &mul(&k2, &proximal([RIGHT, -8.8281e-17, 0.0], f2)),
        &distal(f2),
    );
    // finger 3: bh_j31 fixed
    let k3 = origin([0.0, 0.0, 0.0252], [0.0, 0.0, -1.570796327]);
    let f3m = mul(
        &mul(&k3, &proximal([RIGHT, -8.8281e-17, 0.0], f3)),
        &distal(f3),
    );
    [apply(&f1m, TIP), apply(&f2m, TIP), apply(&f3m, TIP)]
}

#[test]
fn the_barrett_description_has_four_independent_joints_in_file_order() {
    let hand = bh282();
    let names: Vec<&str> = hand.dofs.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "bh_j32_joint",
            "bh_j11_joint",
            "bh_j12_joint",
            "bh_j22_joint"
        ]
    );
    assert_eq!(hand.limits()[1], (0.0, 3.1416));
    // the mimic joints' own limits (0 to 0.84) allow all of 0 to 2.44
    assert_eq!(hand.limits()[0], (0.0, 2.44));
    assert_eq!(hand.fingertips.len(), 3);
    assert_eq!(hand.links[0].name, "base_link");
}

#[test]
fn its_forward_kinematics_agree_with_the_chain_read_off_the_file() {
    let hand = bh282();
    for seed in 0..40 {
        let q = hand.random(seed);
        let k = hand.forward(&q).unwrap();
        let expected = urdf_tips([q[0], q[1], q[2], q[3]]);
        for (f, e) in expected.iter().enumerate() {
            let got = k.tip_points[f];
            let err =
                ((got.x - e[0]).powi(2) + (got.y - e[1]).powi(2) + (got.z - e[2]).powi(2)).sqrt();
            assert!(err < 1e-12, "seed {seed} finger {f}: {got:?} against {e:?}");
        }
    }
}

#[test]
fn it_matches_the_built_in_barrett_hand_where_both_describe_the_same_motion() {
    // two independent descriptions (GraspIt's DH numbers and the ROS URDF)
    // of one hand: at rest with the fingers open, the finger spacing agrees
    let urdf = bh282();
    let open = urdf.forward(&[0.0, 0.0, 0.0, 0.0]).unwrap();
    let gap = (open.tip_points[0] - open.tip_points[1]).norm();
    assert!(
        (gap - 0.05).abs() < 1e-9,
        "fingers 1 and 2 are 50 mm apart: {gap}"
    );
    // the spread turns fingers 1 and 2 in opposite senses about the palm's
    // z (to 1e-5: the file rounds a right angle to 1.5708)
    let spread = urdf.forward(&[0.0, 1.0, 0.0, 0.0]).unwrap();
    let (a, b) = (spread.tip_points[0], spread.tip_points[1]);
    assert!(
        (a.x + b.x).abs() < 1e-5 && (a.y - b.y).abs() < 1e-5 && (a.z - b.z).abs() < 1e-12,
        "{a:?} {b:?}"
    );
}

#[test]
fn package_meshes_are_found_through_the_search_path_once_the_file_moves() {
    let dir = std::env::temp_dir().join(format!("mixcone-urdf-moved-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let moved = dir.join("bh282.urdf");
    std::fs::copy(bh282_path(), &moved).unwrap();
    let tips = hands().join("bh282.fingertips.json");
    let lost = load_urdf(&moved, &tips, &PackagePath::default()).unwrap_err();
    match &lost {
        GraspError::Urdf {
            element, message, ..
        } => {
            assert!(
                element.starts_with("link bh_base_link collision 0"),
                "{element}"
            );
            assert!(message.contains("palm_282.stl"), "{message}");
        }
        other => panic!("expected a URDF error, got {other:?}"),
    }
    let found = load_urdf(
        &moved,
        &tips,
        &PackagePath {
            folders: vec![hands()],
        },
    )
    .unwrap();
    assert_eq!(found, bh282_with_name_of(&found));
    std::fs::remove_dir_all(&dir).ok();
}

/// [`bh282`] with the description the moved file gives.
fn bh282_with_name_of(other: &Gripper) -> Gripper {
    let mut g = bh282();
    g.description = other.description.clone();
    g
}

// ---- a parallel-jaw hand with prismatic and mimic joints -----------------

const JAW: &str = r#"<robot name="jaw">
  <link name="palm">
    <collision><geometry><box size="0.08 0.04 0.02"/></geometry></collision>
  </link>
  <link name="left">
    <collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.005" length="0.06"/></geometry></collision>
  </link>
  <link name="right">
    <collision><origin xyz="0 0 0.03" rpy="0 0.3 0"/><geometry><box size="0.01 0.01 0.06"/></geometry></collision>
    <collision><origin xyz="0 0 0.06"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <joint name="left_slide" type="prismatic">
    <parent link="palm"/><child link="left"/>
    <origin xyz="-0.01 0 0.01"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
  <joint name="right_slide" type="prismatic">
    <parent link="palm"/><child link="right"/>
    <origin xyz="0.01 0 0.01"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.03" effort="1" velocity="1"/>
    <mimic joint="left_slide" multiplier="1" offset="0"/>
  </joint>
</robot>"#;

const JAW_TIPS: &str = r#"{"fingertips": [
  {"link": "left", "point": [0.005, 0, 0.05], "normal": [1, 0, 0]},
  {"link": "right", "point": [-0.005, 0, 0.05], "normal": [-2, 0, 0]}
]}"#;

fn jaw(text: &str) -> Result<Gripper, GraspError> {
    let tips = FingertipFile::from_json(JAW_TIPS, "jaw.tips.json")?;
    gripper_from_urdf(text, Path::new("jaw.urdf"), &tips, &PackagePath::default())
}

#[test]
fn prismatic_joints_slide_and_a_mimic_narrows_its_leader() {
    let hand = jaw(JAW).unwrap();
    // one independent joint; the mimic's own upper limit 0.03 narrows it
    assert_eq!(hand.dofs.len(), 1);
    assert_eq!(hand.limits(), vec![(0.0, 0.03)]);
    let k = hand.forward(&[0.02]).unwrap();
    let (l, r) = (k.tip_points[0], k.tip_points[1]);
    assert!((l.x - (-0.01 - 0.02 + 0.005)).abs() < 1e-15 && (l.z - 0.06).abs() < 1e-15);
    assert!((r.x - (0.01 + 0.02 - 0.005)).abs() < 1e-15);
    // normals are scaled to unit length and do not turn as the jaws slide
    assert!((k.tip_normals[1].x + 1.0).abs() < 1e-15);
    // box, cylinder and sphere all become shapes
    assert_eq!(hand.links.iter().map(|l| l.shapes.len()).sum::<usize>(), 4);
    assert!(hand.check_configuration(&[0.035]).is_err());
    // the Dai et al. formulation turns joints only, and says so
    let targets = vec![
        mixcone_grasp::Contact {
            point: l,
            inward_normal: k.tip_normals[0],
        };
        2
    ];
    let refused = mixcone_grasp::DaiModel::build(&hand, &targets, &Default::default());
    assert!(matches!(refused, Err(GraspError::Input { .. })));
}

/// A broken jaw file and what its error must name.
fn refused(text: &str, element: &str, words: &str) {
    match jaw(text) {
        Err(GraspError::Urdf {
            element: e,
            message,
            ..
        }) => {
            assert!(e.contains(element), "element {e:?} should name {element:?}");
            assert!(message.contains(words), "{message:?} should say {words:?}");
        }
        other => panic!("expected a URDF error naming {element}, got {other:?}"),
    }
}

#[test]
fn broken_urdfs_get_a_typed_error_naming_the_element() {
    refused(
        &JAW.replace(r#"<child link="left"/>"#, r#"<child link="lefty"/>"#),
        "joint left_slide",
        "lefty is not defined",
    );
    refused(
        &JAW.replace(
            "</robot>",
            r#"<joint name="back" type="fixed"><parent link="left"/><child link="palm"/></joint></robot>"#,
        ),
        "robot",
        "cycle",
    );
    refused(
        &JAW.replace(r#"joint="left_slide""#, r#"joint="middle_slide""#),
        "joint right_slide",
        "middle_slide, which is not defined",
    );
    refused(
        &JAW.replace(
            r#"<sphere radius="0.008"/>"#,
            r#"<mesh filename="package://nowhere/meshes/jaw.stl"/>"#,
        ),
        "link right collision 1",
        "package://nowhere/meshes/jaw.stl",
    );
    refused(
        &JAW.replace(
            r#"type="prismatic">
    <parent link="palm"/><child link="left"/>"#,
            r#"type="floating">
    <parent link="palm"/><child link="left"/>"#,
        ),
        "joint left_slide",
        "floating",
    );
    refused(
        &JAW.replace(r#"lower="0" upper="0.04""#, ""),
        "joint left_slide",
        "empty range",
    );
    refused(
        &JAW.replace(
            r#"<limit lower="0" upper="0.03""#,
            r#"<limit lower="0.05" upper="0.06""#,
        ),
        "joint right_slide",
        "no value of left_slide",
    );
    refused(
        &JAW.replace(
            r#"<link name="right">"#,
            r#"<link name="spare"/><link name="right">"#,
        ),
        "robot",
        "several root links",
    );
    refused(
        &JAW.replace(
            r#"<box size="0.08 0.04 0.02"/>"#,
            r#"<box size="0.08 0 0.02"/>"#,
        ),
        "link palm collision 0",
        "positive",
    );
    refused(&JAW[..JAW.len() / 2], "robot", "not a readable URDF");
    refused(
        &JAW.replace(
            r#"<mimic joint="left_slide" multiplier="1" offset="0"/>"#,
            r#"<mimic joint="right_slide"/>"#,
        ),
        "joint right_slide",
        "cycle",
    );
}

#[test]
fn fingertip_files_name_their_faults() {
    let tips = FingertipFile::from_json(
        r#"{"fingertips": [{"link": "nowhere", "point": [0, 0, 0], "normal": [1, 0, 0]}]}"#,
        "t.json",
    )
    .unwrap();
    let e =
        gripper_from_urdf(JAW, Path::new("jaw.urdf"), &tips, &PackagePath::default()).unwrap_err();
    assert!(
        e.to_string().contains("fingertip 0") && e.to_string().contains("nowhere"),
        "{e}"
    );
    for bad in [
        r#"{"fingertips": []}"#,
        r#"{"fingertips": [{"link": "left", "point": [0, 0, 0], "normal": [0, 0, 0]}]}"#,
        r#"{"fingertips": [{"link": "left", "point": [0, 0], "normal": [1, 0, 0]}]}"#,
        r#"{"tips": []}"#,
    ] {
        let e = FingertipFile::from_json(bad, "t.json").unwrap_err();
        assert!(matches!(e, GraspError::Urdf { .. }), "{bad}: {e}");
    }
}

#[test]
fn the_reach_bounds_hold_for_sliding_joints() {
    // tip_reach bounds every fingertip's distance from the palm origin
    let hand = jaw(JAW).unwrap();
    for seed in 0..50 {
        let k = hand.forward(&hand.random(seed)).unwrap();
        for f in 0..2 {
            assert!(k.tip_points[f].coords.norm() <= hand.tip_reach(f) + 1e-12);
        }
    }
}

#[test]
fn mangled_copies_of_the_barrett_description_never_panic() {
    // truncations, and numbers made non-finite or huge, at many places:
    // each is refused with a typed error, or (where the change is harmless)
    // read; never a panic
    let text = std::fs::read_to_string(bh282_path()).unwrap();
    let tips = FingertipFile::load(hands().join("bh282.fingertips.json")).unwrap();
    let path = bh282_path();
    let read = |t: &str| gripper_from_urdf(t, &path, &tips, &PackagePath::default());
    for k in 1..=60 {
        let cut = text.len() * k / 61;
        let cut = (0..=cut).rev().find(|&c| text.is_char_boundary(c)).unwrap();
        assert!(
            read(&text[..cut]).is_err(),
            "a file cut at byte {cut} was read"
        );
    }
    let numbers: Vec<usize> = text
        .match_indices(|c: char| c.is_ascii_digit())
        .map(|(i, _)| i)
        .filter(|&i| i == 0 || !text.as_bytes()[i - 1].is_ascii_digit())
        .collect();
    for (n, &at) in numbers.iter().enumerate().step_by(7) {
        for bad in ["nan", "inf", "-1e400", "1e308"] {
            let mangled = format!("{}{bad}{}", &text[..at], &text[at + 1..]);
            if let Ok(g) = read(&mangled) {
                // whatever was read is a checked hand with finite numbers
                let k = g.forward(&g.mid()).unwrap();
                assert!(
                    k.tip_points
                        .iter()
                        .all(|p| p.coords.iter().all(|x| x.is_finite())),
                    "number {n} as {bad}"
                );
            }
        }
    }
}
