//! Objects and surface samples: centroid and r_max, samples on the surface
//! with unit outward normals, exact count, determinism, Poisson spacing.

use mixcone_grasp::object::sampling::min_pairwise_distance;
use mixcone_grasp::objects;
use mixcone_grasp::{sample_surface, Mesh, Object, PartSource, SampleOptions};
use nalgebra::{Point3, Vector3};

fn load(name: &str, scale: f64) -> Object {
    Object::load(objects::path(name), scale).unwrap_or_else(|e| panic!("{e}"))
}

/// Distance from `p` to triangle `t` (closest point by barycentric clamping over edges).
fn distance_to_triangle(p: &Point3<f64>, [a, b, c]: [Point3<f64>; 3]) -> f64 {
    let n = (b - a).cross(&(c - a));
    let area2 = n.norm();
    let n = n / area2;
    let q = p - n * n.dot(&(p - a));
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|(u, v)| (v - u).cross(&(q - u)).dot(&n) >= -1e-12);
    if inside {
        return (p - q).norm();
    }
    [(a, b), (b, c), (c, a)]
        .iter()
        .map(|(u, v)| {
            let d = v - u;
            let t = ((p - u).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (p - (u + d * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

fn distance_to_mesh(p: &Point3<f64>, mesh: &Mesh) -> f64 {
    (0..mesh.triangles.len())
        .map(|t| distance_to_triangle(p, mesh.corners(t)))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_unit_cube_has_its_centroid_and_r_max() {
    let cube = "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\n\
                f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
    // the faces above wind inward: orient_outward must flip them
    let mut mesh = Mesh::from_obj(cube, "cube").unwrap();
    mesh.orient_outward();
    assert!((mesh.volume() - 8.0).abs() < 1e-12);
    let o = Object::from_mesh(mesh, "cube").unwrap();
    assert!((o.centroid - Point3::new(1.0, 1.0, 1.0)).norm() < 1e-12);
    assert!((o.r_max - 3f64.sqrt()).abs() < 1e-12);
    assert_eq!(o.part_source, PartSource::Groups);
}

#[test]
fn stl_files_load_like_obj_files() {
    // a unit cube as ASCII STL, two triangles a face, wound outward
    let v = |x: u8, y: u8, z: u8| format!("vertex {x} {y} {z}");
    let faces = [
        [(0, 0, 0), (0, 1, 0), (1, 1, 0)],
        [(0, 0, 0), (1, 1, 0), (1, 0, 0)],
        [(0, 0, 1), (1, 0, 1), (1, 1, 1)],
        [(0, 0, 1), (1, 1, 1), (0, 1, 1)],
        [(0, 0, 0), (1, 0, 0), (1, 0, 1)],
        [(0, 0, 0), (1, 0, 1), (0, 0, 1)],
        [(1, 0, 0), (1, 1, 0), (1, 1, 1)],
        [(1, 0, 0), (1, 1, 1), (1, 0, 1)],
        [(1, 1, 0), (0, 1, 0), (0, 1, 1)],
        [(1, 1, 0), (0, 1, 1), (1, 1, 1)],
        [(0, 1, 0), (0, 0, 0), (0, 0, 1)],
        [(0, 1, 0), (0, 0, 1), (0, 1, 1)],
    ];
    let mut text = String::from("solid cube\n");
    for f in faces {
        text += "facet normal 0 0 0\nouter loop\n";
        for (x, y, z) in f {
            text += &(v(x, y, z) + "\n");
        }
        text += "endloop\nendfacet\n";
    }
    text += "endsolid cube\n";
    let path = std::env::temp_dir().join(format!("mixcone-grasp-cube-{}.stl", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let o = Object::load(&path, 2.0).unwrap();
    assert!((o.mesh.volume() - 8.0).abs() < 1e-9);
    assert!((o.centroid - Point3::new(1.0, 1.0, 1.0)).norm() < 1e-9);
    assert!((o.r_max - 3f64.sqrt()).abs() < 1e-9);
    let s = sample_surface(
        &o,
        &SampleOptions {
            points: 30,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(s.points.iter().all(|p| distance_to_mesh(p, &o.mesh) < 1e-9));
    std::fs::write(&path, "solid broken\nfacet normal\n").unwrap();
    assert!(Object::load(&path, 1.0).is_err());
}

#[test]
fn scale_multiplies_coordinates() {
    let a = load("prism.obj", 1.0);
    let b = load("prism.obj", 2.5);
    assert!((b.r_max - 2.5 * a.r_max).abs() < 1e-12);
    assert!((b.centroid.coords - 2.5 * a.centroid.coords).norm() < 1e-12);
}

#[test]
fn parts_come_from_groups_when_convex_and_from_decomposition_otherwise() {
    let duck = load("duck_vhacd.obj", 1.0);
    assert_eq!(
        (duck.part_source, duck.parts.len()),
        (PartSource::Groups, 5)
    );
    let teddy = load("teddy2_VHACD_CHs.obj", 1.0);
    assert_eq!(
        (teddy.part_source, teddy.parts.len()),
        (PartSource::Groups, 15)
    );
    let mug = load("mug.obj", 1.0);
    assert_eq!(mug.part_source, PartSource::Decomposition);
    assert!(mug.parts.len() > 1);
    // every mesh vertex of the mug is inside or on some part (the parts cover it)
    let tol = 0.05 * mug.r_max;
    assert!(mug
        .mesh
        .vertices
        .iter()
        .all(|v| mug.parts.iter().any(|p| p.depth(v) > -tol)));
}

#[test]
fn samples_lie_on_the_surface_with_unit_outward_normals() {
    for (name, scale) in [
        ("prism.obj", 1.0),
        ("cylinder.obj", 1.0),
        ("duck_vhacd.obj", 0.1),
        ("bunny.obj", 0.1),
    ] {
        let o = load(name, scale);
        let s = sample_surface(&o, &SampleOptions::default()).unwrap();
        assert_eq!(s.points.len(), 100, "{name}");
        for (p, n) in s.points.iter().zip(&s.outward_normals) {
            assert!(
                distance_to_mesh(p, &o.mesh) < 1e-9 * o.r_max,
                "{name}: {p} is off the surface"
            );
            assert!((n.norm() - 1.0).abs() < 1e-12, "{name}");
        }
        if o.part_source == PartSource::Groups {
            // outward: a step along the normal leaves every part, a step against it enters one
            let h = 1e-5 * o.r_max;
            for (p, n) in s.points.iter().zip(&s.outward_normals) {
                assert!(
                    o.parts.iter().all(|part| part.depth(&(p + h * n)) < 0.0),
                    "{name}: {p}"
                );
                assert!(
                    o.parts.iter().any(|part| part.depth(&(p - h * n)) > 0.0),
                    "{name}: {p}"
                );
            }
        }
    }
}

#[test]
fn sampling_is_deterministic_for_a_seed_and_exact_in_count() {
    let o = load("torus.obj", 0.1);
    let opts = |points, seed| SampleOptions {
        points,
        seed,
        ..Default::default()
    };
    let a = sample_surface(&o, &opts(37, 5)).unwrap();
    let b = sample_surface(&o, &opts(37, 5)).unwrap();
    let c = sample_surface(&o, &opts(37, 6)).unwrap();
    assert_eq!(a.points, b.points);
    assert_ne!(a.points, c.points);
    assert_eq!(a.points.len(), 37);
    assert!(sample_surface(&o, &opts(1, 0)).is_err());
}

#[test]
fn spacing_is_that_of_a_poisson_disk_set() {
    for (name, scale) in [("cylinder.obj", 1.0), ("bunny.obj", 0.1)] {
        let o = load(name, scale);
        let area: f64 = (0..o.mesh.triangles.len()).map(|t| o.mesh.area(t)).sum();
        let p = 100;
        let s = sample_surface(&o, &SampleOptions::default()).unwrap();
        // the densest packing's radius on this area (Yuksel 2015): a Poisson-disk
        // set reaches a good fraction of it
        let r_max = (area / (2.0 * 3f64.sqrt() * p as f64)).sqrt();
        assert!(
            s.min_distance > 0.5 * r_max,
            "{name}: {} vs r_max {r_max}",
            s.min_distance
        );
        // uniform random points of the same count sit far closer together
        let uniform = sample_surface(
            &o,
            &SampleOptions {
                points: p,
                candidates_per_point: 1,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(
            s.min_distance > 3.0 * uniform.min_distance,
            "{name}: {} vs uniform {}",
            s.min_distance,
            uniform.min_distance
        );
        assert_eq!(s.min_distance, min_pairwise_distance(&s.points));
    }
}

#[test]
fn bad_meshes_are_typed_errors() {
    assert!(Object::load(objects::path("missing.obj"), 1.0).is_err());
    // a missing file is named as missing, not as an unknown format
    let e = Object::load(objects::path("teddy"), 1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("teddy") && !e.contains("format"), "{e}");
    assert!(Object::load(objects::path("prism.obj"), 0.0).is_err());
    assert!(Object::load(objects::path("prism.obj"), f64::NAN).is_err());
    let open = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let e = Mesh::from_obj(open, "open.obj").unwrap_err();
    assert!(
        e.to_string().contains("open.obj") && e.to_string().contains("closed"),
        "{e}"
    );
    let missing = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
    assert!(Mesh::from_obj(missing, "bad.obj").is_err());
    let _ = Vector3::<f64>::zeros();
}
