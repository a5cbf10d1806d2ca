//! The grasp's 3-D scene: `scene.glb` read back by the `gltf` crate (a
//! real loader, which validates the document and its buffers), its nodes
//! placed where forward kinematics puts the links, and the PNG views and
//! figures written.

use std::path::{Path, PathBuf};

use mixcone_grasp::report::scene::gltf::to_glb;
use mixcone_grasp::report::scene::{views, Scene};
use mixcone_grasp::{
    Acceptance, Grasp, GraspCheck, Gripper, IkAnswer, Object, PackagePath, Q1Bracket,
};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mixcone-grasp-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn bh282() -> Gripper {
    let hands = Path::new(env!("CARGO_MANIFEST_DIR")).join("hands");
    mixcone_grasp::load_urdf(
        hands.join("barrett_hand_description/urdf/bh282.urdf"),
        hands.join("bh282.fingertips.json"),
        &PackagePath::default(),
    )
    .unwrap()
}

/// A grasp record of `gripper` at configuration `q` with the object placed
/// by a fixed motion: its contacts are where the fingertips are.
fn grasp_at(gripper: &Gripper, q: &[f64], object: &Object) -> Grasp {
    let rotation = Rotation3::from_euler_angles(0.3, -0.2, 0.5);
    let translation = Vector3::new(0.01, -0.02, 0.15);
    let kin = gripper.forward(q).unwrap();
    let contacts = kin.contacts_on_object(&rotation, &translation);
    let ik = IkAnswer {
        joints: q.to_vec(),
        rotation,
        translation,
        position_residual: 0.0,
        normal_residual: 0.0,
    };
    let check = GraspCheck::of(
        gripper,
        Some(object),
        &contacts,
        &ik,
        &Acceptance::default(),
    )
    .unwrap();
    let bracket = Q1Bracket {
        lower: 0.1,
        upper: 0.1,
    };
    Grasp::certified(vec![0, 1, 2], contacts, bracket, 0.1, ik, check)
}

/// A node's transform as an isometry.
fn pose_of(node: &gltf::Node) -> Isometry3<f64> {
    let (t, r, _) = node.transform().decomposed();
    Isometry3::from_parts(
        Translation3::new(t[0] as f64, t[1] as f64, t[2] as f64),
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            r[3] as f64,
            r[0] as f64,
            r[1] as f64,
            r[2] as f64,
        )),
    )
}

/// Every node's world transform, by name.
fn world(document: &gltf::Document) -> Vec<(String, Isometry3<f64>, bool)> {
    fn walk(
        node: gltf::Node,
        above: Isometry3<f64>,
        out: &mut Vec<(String, Isometry3<f64>, bool)>,
    ) {
        let here = above * pose_of(&node);
        out.push((
            node.name().unwrap_or("").to_string(),
            here,
            node.mesh().is_some(),
        ));
        for child in node.children() {
            walk(child, here, out);
        }
    }
    let mut out = Vec::new();
    for node in document.default_scene().unwrap().nodes() {
        walk(node, Isometry3::identity(), &mut out);
    }
    out
}

#[test]
fn the_glb_loads_in_a_real_loader_with_every_link_where_forward_kinematics_puts_it() {
    let object = mixcone_grasp::object::catalogue::embedded(1.0).unwrap();
    for gripper in [Gripper::builtin("three-finger").unwrap(), bh282()] {
        let q = gripper.mid();
        let grasp = grasp_at(&gripper, &q, &object);
        let scene = Scene::of(&object, &gripper, &grasp, 0.5).unwrap();
        let bytes = to_glb(&scene).unwrap();
        let (document, buffers, _) = gltf::import_slice(&bytes).expect("a valid glTF 2.0 file");
        assert_eq!(&bytes[..4], b"glTF");
        let nodes = world(&document);
        // the object, the hand, every link, three parts per contact
        assert_eq!(
            nodes.len(),
            2 + gripper.links.len() + 3 * grasp.contacts.len()
        );
        let kin = gripper.forward(&q).unwrap();
        let palm_in_object = Isometry3::from_parts(
            Translation3::from(-(grasp.ik.rotation.inverse() * grasp.ik.translation)),
            UnitQuaternion::from_rotation_matrix(&grasp.ik.rotation.inverse()),
        );
        for (l, link) in gripper.links.iter().enumerate() {
            let (_, pose, _) = nodes
                .iter()
                .find(|(n, _, _)| n == &link.name)
                .unwrap_or_else(|| panic!("no node {}", link.name));
            let expected = palm_in_object * kin.links[l];
            let off = (pose.translation.vector - expected.translation.vector).norm();
            let turn = pose.rotation.angle_to(&expected.rotation);
            assert!(
                off < 1e-5 && turn < 1e-5,
                "{}: {off} m, {turn} rad",
                link.name
            );
        }
        // each contact's marker sits on its contact
        for (k, c) in grasp.contacts.iter().enumerate() {
            let name = format!("contact {}", k + 1);
            let (_, pose, _) = nodes.iter().find(|(n, _, _)| *n == name).unwrap();
            assert!((pose.translation.vector - c.point.coords).norm() < 1e-5);
        }
        // every mesh has positions with bounds, normals and its own material
        let mut materials = 0;
        for mesh in document.meshes() {
            for primitive in mesh.primitives() {
                let reader = primitive.reader(|b| Some(&buffers[b.index()]));
                let positions: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
                let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
                assert_eq!(positions.len(), normals.len());
                assert!(!positions.is_empty() && positions.len() % 3 == 0);
                assert!(primitive.material().name().is_some());
                materials += 1;
            }
        }
        assert_eq!(materials, document.materials().count());
        let cones = document
            .materials()
            .filter(|m| m.alpha_mode() == gltf::material::AlphaMode::Blend)
            .count();
        assert_eq!(
            cones,
            grasp.contacts.len(),
            "the friction cones are translucent"
        );
    }
}

#[test]
fn the_views_and_figures_are_pngs_of_their_size() {
    let object = mixcone_grasp::object::catalogue::embedded(1.0).unwrap();
    let gripper = bh282();
    let grasp = grasp_at(&gripper, &gripper.mid(), &object);
    let path = temp("views.png");
    views::write_png(
        &Scene::of(&object, &gripper, &grasp, 0.5).unwrap(),
        "test",
        &path,
    )
    .unwrap();
    let png = std::fs::read(&path).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // width and height from the IHDR chunk
    let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(png[20..24].try_into().unwrap());
    assert_eq!((width, height), (3 * 420, 480));
    let history = [
        mixcone_grasp::planner::Progress {
            nodes: 1,
            seconds: 0.5,
            incumbent: 0.0,
            bound: 0.3,
        },
        mixcone_grasp::planner::Progress {
            nodes: 50,
            seconds: 2.0,
            incumbent: 0.12,
            bound: 0.12,
        },
    ];
    let stem = temp("convergence");
    mixcone_grasp::report::plots::convergence(&history, &stem).unwrap();
    let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("BBNodes") && svg.contains("seconds"));
    assert!(svg.contains("incumbent") && svg.contains("bound"));
    let png = std::fs::read(stem.with_extension("png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // a figure into a folder that does not exist is an error, not a panic
    let nowhere = Path::new("/nonexistent-mixcone/convergence");
    assert!(mixcone_grasp::report::plots::convergence(&history, nowhere).is_err());
}
