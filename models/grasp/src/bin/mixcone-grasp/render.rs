//! Pictures and scenes of a grasp: an SVG with three orthographic views
//! (object, links, contacts), the scene as OBJ and as glTF, and three
//! shaded views as PNG.

use std::fmt::Write as _;

use std::path::Path;

use mixcone_grasp::report::scene::{self, Scene};
use mixcone_grasp::{Grasp, GraspError, Gripper, Object};
use nalgebra::Point3;

/// Every link shape of the grasp's configuration as triangles in object coordinates.
fn gripper_triangles(g: &Gripper, grasp: &Grasp) -> Vec<[Point3<f64>; 3]> {
    let Ok(kin) = g.forward(&grasp.ik.joints) else {
        return Vec::new();
    };
    // palm frame -> object frame: x_obj = R' (x_palm - t)
    let to_object = |p: Point3<f64>| {
        Point3::from(grasp.ik.rotation.inverse() * (p.coords - grasp.ik.translation))
    };
    let mut tris = Vec::new();
    for (link, pose) in g.links.iter().zip(&kin.links) {
        for shape in &link.shapes {
            let hull = scene::hull_triangles(&scene::shape_points(shape, pose));
            tris.extend(hull.into_iter().map(|t| t.map(to_object)));
        }
    }
    tris
}

/// The scene as OBJ: the object (group `object`) and the gripper (group `gripper`).
pub fn scene_obj(object: &Object, g: &Gripper, grasp: &Grasp) -> String {
    let mut out = String::from("# mixcone-grasp scene, object coordinates\n");
    let mut base = 1;
    out += "o object\n";
    for v in &object.mesh.vertices {
        writeln!(out, "v {} {} {}", v.x, v.y, v.z).unwrap();
    }
    for t in &object.mesh.triangles {
        writeln!(out, "f {} {} {}", t[0] + base, t[1] + base, t[2] + base).unwrap();
    }
    base += object.mesh.vertices.len();
    out += "o gripper\n";
    for (k, tri) in gripper_triangles(g, grasp).iter().enumerate() {
        for p in tri {
            writeln!(out, "v {} {} {}", p.x, p.y, p.z).unwrap();
        }
        let i = base + 3 * k;
        writeln!(out, "f {} {} {}", i, i + 1, i + 2).unwrap();
    }
    out
}

/// Three orthographic views (top, front, side) of object, gripper and contacts.
pub fn grasp_svg(object: &Object, g: &Gripper, grasp: &Grasp) -> String {
    let gripper = gripper_triangles(g, grasp);
    let object_tris: Vec<[Point3<f64>; 3]> = object
        .mesh
        .triangles
        .iter()
        .map(|t| {
            [
                object.mesh.vertices[t[0]],
                object.mesh.vertices[t[1]],
                object.mesh.vertices[t[2]],
            ]
        })
        .collect();
    let all = object_tris.iter().chain(&gripper).flatten();
    let extent = all
        .map(|p| (p - object.centroid).abs().max())
        .fold(1e-9, f64::max)
        * 1.1;
    let size = 300.0;
    let views: [(&str, usize, usize); 3] = [
        ("top (x, y)", 0, 1),
        ("front (x, z)", 0, 2),
        ("side (y, z)", 1, 2),
    ];
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"12\">\n",
        3.0 * size,
        size + 20.0
    );
    for (k, (title, a, b)) in views.iter().enumerate() {
        let ox = k as f64 * size;
        let map = |p: &Point3<f64>| {
            let c = p - object.centroid;
            (
                ox + size / 2.0 + c[*a] / extent * size / 2.0,
                size / 2.0 + 20.0 - c[*b] / extent * size / 2.0,
            )
        };
        writeln!(out, "<text x=\"{}\" y=\"14\">{title}</text>", ox + 8.0).unwrap();
        let mut poly = |tri: &[Point3<f64>; 3], style: &str| {
            let pts: Vec<String> = tri
                .iter()
                .map(|p| {
                    let (x, y) = map(p);
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            writeln!(out, "<polygon points=\"{}\" {style}/>", pts.join(" ")).unwrap();
        };
        for t in &object_tris {
            poly(t, "fill=\"#9ab\" fill-opacity=\"0.08\" stroke=\"#678\" stroke-opacity=\"0.25\" stroke-width=\"0.5\"");
        }
        for t in &gripper {
            poly(t, "fill=\"#d84\" fill-opacity=\"0.10\" stroke=\"#a52\" stroke-opacity=\"0.35\" stroke-width=\"0.5\"");
        }
        for c in &grasp.contacts {
            let (x, y) = map(&c.point);
            let (x2, y2) = map(&(c.point - c.inward_normal * extent * 0.25));
            writeln!(out, "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\" stroke=\"#c00\" stroke-width=\"1.5\"/><circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"3\" fill=\"#c00\"/>").unwrap();
        }
    }
    out += "</svg>\n";
    out
}

/// The grasp's scene as binary glTF at `path` (friction cones of `mu`).
pub fn scene_glb(
    object: &Object,
    g: &Gripper,
    grasp: &Grasp,
    mu: f64,
    path: &Path,
) -> Result<(), GraspError> {
    let bytes = scene::gltf::to_glb(&Scene::of(object, g, grasp, mu)?)?;
    std::fs::write(path, bytes).map_err(|source| GraspError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// Three shaded views of the grasp as PNG at `path`.
pub fn grasp_views_png(
    object: &Object,
    g: &Gripper,
    grasp: &Grasp,
    mu: f64,
    path: &Path,
) -> Result<(), GraspError> {
    let title = format!(
        "{} on the object: certified Q1 {:.4} (upper bound {:.4})",
        g.name, grasp.q1, grasp.q1_upper
    );
    scene::views::write_png(&Scene::of(object, g, grasp, mu)?, &title, path)
}
