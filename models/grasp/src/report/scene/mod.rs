//! A grasp as a 3-D scene: the object, every link of the hand at the
//! grasp's configuration, and the contacts with their inward normals and
//! friction cones, in the object's coordinates. [`gltf`] writes it as a
//! binary glTF 2.0 file (`scene.glb`) that any viewer opens; [`views`]
//! renders three shaded orthographic views to PNG.

pub mod gltf;
pub mod views;

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::error::GraspError;
use crate::hand::collision::finger_of_links;
use crate::hand::gripper::{box_corners, Gripper, Shape};
use crate::math::rotation::perpendiculars;
use crate::object::{from_parry, to_parry, Object};
use crate::planner::Grasp;

/// A triangle.
pub type Triangle = [Point3<f64>; 3];

/// One named, coloured part of a scene, with its triangles in its own frame.
#[derive(Clone, Debug)]
pub struct Part {
    /// Its name (a link's name, `object`, `contact 1`, ...).
    pub name: String,
    /// Its triangles in its frame.
    pub triangles: Vec<Triangle>,
    /// Base colour, linear RGBA.
    pub colour: [f32; 4],
    /// Where its frame sits in its parent's (`None`: the scene's root).
    pub parent: Option<usize>,
    /// Its frame in its parent's frame.
    pub pose: Isometry3<f64>,
}

/// A grasp's scene: parts in a tree, parents first.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The parts: the object, the hand (its palm pose; a part without
    /// triangles), one part per link nested as the kinematic tree, and
    /// per contact a marker, its normal and its friction cone (both drawn
    /// on the outside of the surface, along the outward normal).
    pub parts: Vec<Part>,
}

/// Colours of the fingers, in finger order (then repeated).
const FINGER_COLOURS: [[f32; 4]; 4] = [
    [0.85, 0.35, 0.15, 1.0],
    [0.15, 0.45, 0.85, 1.0],
    [0.20, 0.65, 0.30, 1.0],
    [0.60, 0.30, 0.70, 1.0],
];

impl Scene {
    /// The scene of `grasp` of `object` by `gripper`, with friction cones of
    /// coefficient `mu`.
    pub fn of(
        object: &Object,
        gripper: &Gripper,
        grasp: &Grasp,
        mu: f64,
    ) -> Result<Scene, GraspError> {
        let kin = gripper.forward(&grasp.ik.joints)?;
        let mut parts = vec![Part {
            name: "object".into(),
            triangles: object_triangles(object),
            colour: [0.62, 0.66, 0.70, 1.0],
            parent: None,
            pose: Isometry3::identity(),
        }];
        // the palm frame in object coordinates: x_object = R' (x_palm - t)
        let r = UnitQuaternion::from_rotation_matrix(&grasp.ik.rotation.inverse());
        let hand = Isometry3::from_parts(Translation3::from(-(r * grasp.ik.translation)), r);
        parts.push(Part {
            name: format!("hand {}", gripper.name),
            triangles: Vec::new(),
            colour: [0.0; 4],
            parent: None,
            pose: hand,
        });
        let finger_of = finger_of_links(gripper);
        let first_link = parts.len();
        for (l, link) in gripper.links.iter().enumerate() {
            let parent = gripper.parents()[l];
            let local = match parent {
                Some(p) => kin.links[p].inverse() * kin.links[l],
                None => kin.links[l],
            };
            parts.push(Part {
                name: link.name.clone(),
                triangles: link
                    .shapes
                    .iter()
                    .flat_map(|s| hull_triangles(&shape_points(s, &Isometry3::identity())))
                    .collect(),
                colour: finger_of[l].map_or([0.30, 0.30, 0.32, 1.0], |f| {
                    FINGER_COLOURS[f % FINGER_COLOURS.len()]
                }),
                parent: Some(parent.map_or(1, |p| first_link + p)),
                pose: local,
            });
        }
        let size = 0.25 * object.r_max;
        for (k, c) in grasp.contacts.iter().enumerate() {
            // drawn outwards, where a viewer sees them: the cone of the
            // forces the finger applies, reflected through the contact
            let at = Isometry3::from_parts(
                Translation3::from(c.point.coords),
                rotation_to(&-c.inward_normal),
            );
            let red = [0.85, 0.05, 0.05, 1.0];
            let markers = [
                ("", sphere_triangles(0.06 * size), red),
                (" normal", arrow_triangles(size, 0.02 * size), red),
                (
                    " friction cone",
                    cone_triangles(mu, 0.8 * size),
                    [0.95, 0.80, 0.10, 0.35],
                ),
            ];
            for (what, triangles, colour) in markers {
                parts.push(Part {
                    name: format!("contact {}{what}", k + 1),
                    triangles,
                    colour,
                    parent: None,
                    pose: at,
                });
            }
        }
        Ok(Scene { parts })
    }

    /// Each part's frame in scene (object) coordinates.
    pub fn world_poses(&self) -> Vec<Isometry3<f64>> {
        let mut out: Vec<Isometry3<f64>> = Vec::with_capacity(self.parts.len());
        for p in &self.parts {
            let above = p.parent.map_or(Isometry3::identity(), |q| out[q]);
            out.push(above * p.pose);
        }
        out
    }
}

/// The object's mesh as triangles.
pub fn object_triangles(object: &Object) -> Vec<Triangle> {
    let v = &object.mesh.vertices;
    object
        .mesh
        .triangles
        .iter()
        .map(|t| [v[t[0]], v[t[1]], v[t[2]]])
        .collect()
}

/// Points whose convex hull is the shape (a box, a hull) or approximates it
/// from outside within 8 % (a capsule: rings of its spheres and cylinder),
/// placed by `pose`.
pub fn shape_points(shape: &Shape, pose: &Isometry3<f64>) -> Vec<Point3<f64>> {
    match shape {
        Shape::Capsule { a, b, radius } => {
            let (a, b) = (Point3::from(*a), Point3::from(*b));
            let axis = (b - a).try_normalize(1e-12).unwrap_or(Vector3::z());
            let (u, w) = perpendiculars(&axis);
            let mut pts = Vec::new();
            // circumscribing rings: 12 sides, 6 latitudes per hemisphere
            let grow = 1.0 / (PI / 12.0).cos() / (PI / 12.0).cos();
            for lat in 0..=6 {
                let phi = lat as f64 * PI / 12.0;
                let ring = radius * grow * phi.cos();
                let up = radius * grow * phi.sin();
                for k in 0..12 {
                    let ang = k as f64 * PI / 6.0;
                    let off = (u * ang.cos() + w * ang.sin()) * ring;
                    pts.push(pose * (a + off - axis * up));
                    pts.push(pose * (b + off + axis * up));
                }
            }
            pts
        }
        Shape::Box {
            center,
            half_extents,
        } => box_corners(center, half_extents)
            .iter()
            .map(|p| pose * p)
            .collect(),
        Shape::Hull { points } => points.iter().map(|p| pose * Point3::from(*p)).collect(),
    }
}

/// The triangles of the convex hull of `points`, wound outwards.
pub fn hull_triangles(points: &[Point3<f64>]) -> Vec<Triangle> {
    let pts: Vec<_> = points.iter().map(to_parry).collect();
    if pts.len() < 4 {
        return Vec::new();
    }
    let (vs, faces) = parry3d_f64::transformation::convex_hull(&pts);
    faces
        .iter()
        .map(|f| f.map(|i| from_parry(vs[i as usize])))
        .collect()
}

/// The rotation taking z to the unit vector `to`.
fn rotation_to(to: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::z(), to)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI))
}

/// A sphere of `radius` at the origin (an icosahedron's hull refined by
/// points on the sphere).
fn sphere_triangles(radius: f64) -> Vec<Triangle> {
    let mut pts = Vec::new();
    for lat in 0..=8 {
        let phi = -PI / 2.0 + lat as f64 * PI / 8.0;
        for k in 0..12 {
            let th = k as f64 * PI / 6.0;
            pts.push(Point3::new(
                radius * phi.cos() * th.cos(),
                radius * phi.cos() * th.sin(),
                radius * phi.sin(),
            ));
        }
    }
    hull_triangles(&pts)
}

/// An arrow along z from the origin, `length` long: a thin prism with a
/// pointed head.
fn arrow_triangles(length: f64, radius: f64) -> Vec<Triangle> {
    let ring = |z: f64, r: f64| -> Vec<Point3<f64>> {
        (0..8)
            .map(|k| {
                let th = k as f64 * PI / 4.0;
                Point3::new(r * th.cos(), r * th.sin(), z)
            })
            .collect()
    };
    let shaft = [ring(0.0, radius), ring(0.8 * length, radius)].concat();
    let mut head = ring(0.8 * length, 3.0 * radius);
    head.push(Point3::new(0.0, 0.0, length));
    [hull_triangles(&shaft), hull_triangles(&head)].concat()
}

/// The friction cone `||f_t|| <= mu f_n` along z from the origin, `height`
/// long, as its side (open at the base, seen from both sides).
fn cone_triangles(mu: f64, height: f64) -> Vec<Triangle> {
    const SIDES: usize = 24;
    let r = mu.max(0.0) * height;
    let apex = Point3::origin();
    (0..SIDES)
        .map(|k| {
            let at = |k: usize| {
                let th = 2.0 * PI * (k % SIDES) as f64 / SIDES as f64;
                Point3::new(r * th.cos(), r * th.sin(), height)
            };
            [apex, at(k + 1), at(k)]
        })
        .collect()
}
