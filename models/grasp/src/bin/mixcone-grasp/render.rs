//! Pictures and scenes of a grasp: an SVG with three orthographic views
//! (object, links, contacts), the convergence plot as SVG, the scene as OBJ.

use std::fmt::Write as _;

use mixcone_grasp::gripper::Shape;
use mixcone_grasp::planner::Progress;
use mixcone_grasp::{Grasp, Gripper, Object};
use nalgebra::{Isometry3, Point3};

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
            let pts = shape_points(shape, pose);
            let hull: Vec<_> = pts
                .iter()
                .map(|p| parry3d_f64::math::Vector::new(p.x, p.y, p.z))
                .collect();
            let (vs, faces) = parry3d_f64::transformation::convex_hull(&hull);
            for f in faces {
                let v = |i: u32| {
                    to_object(Point3::new(
                        vs[i as usize].x,
                        vs[i as usize].y,
                        vs[i as usize].z,
                    ))
                };
                tris.push([v(f[0]), v(f[1]), v(f[2])]);
            }
        }
    }
    tris
}

/// Points whose hull approximates a shape, in the palm frame.
fn shape_points(shape: &Shape, pose: &Isometry3<f64>) -> Vec<Point3<f64>> {
    match shape {
        Shape::Capsule { a, b, radius } => {
            let (a, b) = (Point3::from(*a), Point3::from(*b));
            let axis = (b - a)
                .try_normalize(1e-12)
                .unwrap_or(nalgebra::Vector3::z());
            let u = axis
                .cross(&if axis.x.abs() < 0.9 {
                    nalgebra::Vector3::x()
                } else {
                    nalgebra::Vector3::y()
                })
                .normalize();
            let w = axis.cross(&u);
            let mut pts = Vec::new();
            for k in 0..8 {
                let ang = k as f64 * std::f64::consts::PI / 4.0;
                let off = (u * ang.cos() + w * ang.sin()) * *radius;
                pts.push(pose * (a + off - axis * *radius * 0.5));
                pts.push(pose * (b + off + axis * *radius * 0.5));
            }
            pts
        }
        Shape::Box {
            center,
            half_extents,
        } => {
            let mut pts = Vec::new();
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        pts.push(
                            pose * Point3::new(
                                center[0] + sx * half_extents[0],
                                center[1] + sy * half_extents[1],
                                center[2] + sz * half_extents[2],
                            ),
                        );
                    }
                }
            }
            pts
        }
        Shape::Hull { points } => points.iter().map(|p| pose * Point3::from(*p)).collect(),
    }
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

/// What a convergence panel puts on its x axis.
type XAxis = fn(&Progress) -> f64;

/// Incumbent and bound over BBNodes (left) and seconds (right), as in the paper's Fig. 5.
pub fn convergence_svg(history: &[Progress]) -> String {
    let (w, h, pad) = (360.0, 240.0, 40.0);
    let top = history
        .iter()
        .map(|p| p.bound.max(p.incumbent))
        .fold(1e-12, f64::max);
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"11\">\n",
        2.0 * w,
        h
    );
    let panels: [(&str, XAxis); 2] = [("BBNodes", |p| p.nodes as f64), ("seconds", |p| p.seconds)];
    for (k, (label, x_of)) in panels.iter().enumerate() {
        let ox = k as f64 * w;
        let xmax = history.iter().map(x_of).fold(1e-12, f64::max);
        let map = |x: f64, y: f64| {
            (
                ox + pad + x / xmax * (w - 1.5 * pad),
                h - pad - y / top * (h - 1.5 * pad),
            )
        };
        writeln!(
            out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888\"/>",
            ox + pad,
            pad / 2.0,
            w - 1.5 * pad,
            h - 1.5 * pad
        )
        .unwrap();
        writeln!(out, "<text x=\"{}\" y=\"{}\">{label} (max {xmax:.3})</text><text x=\"{}\" y=\"{}\">Q1 (max {top:.4})</text>", ox + w / 2.0 - 30.0, h - 8.0, ox + 4.0, pad / 2.0 - 4.0).unwrap();
        for (series, colour, name) in [(true, "#c00", "incumbent"), (false, "#06c", "bound")] {
            let pts: Vec<String> = history
                .iter()
                .map(|p| {
                    let (x, y) = map(x_of(p), if series { p.incumbent } else { p.bound });
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            writeln!(out, "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.5\"><title>{name}</title></polyline>", pts.join(" ")).unwrap();
        }
    }
    out += "<text x=\"50\" y=\"32\" fill=\"#c00\">incumbent</text><text x=\"120\" y=\"32\" fill=\"#06c\">bound</text>\n</svg>\n";
    out
}
