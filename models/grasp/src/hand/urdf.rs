//! Hands from URDF: a robot description (parsed by `urdf-rs`) and a
//! fingertip file become a [`Gripper`].
//!
//! - The palm frame is the URDF's root link (the one link that is no joint's
//!   child); links are ordered from it outwards, parents first.
//! - A joint's `origin` is the link's [`Pose`] before the motion, as in the
//!   URDF specification: child frame = parent frame · origin · motion(q).
//! - `revolute` and `prismatic` joints take their `<limit>`; `continuous`
//!   joints turn over `[-pi, pi]`; `fixed` joints have no value.
//!   `floating`, `planar` and `spherical` joints are refused.
//! - The degrees of freedom are the movable joints without `<mimic>`, in the
//!   order the file lists them. A mimic joint's value is
//!   `multiplier * value + offset` of the joint it names (followed through
//!   chains of mimics); its own limits narrow its leader's range, so every
//!   configuration keeps every joint within its limits.
//! - Collision geometry: a `box` is the hull of its eight corners, a
//!   `sphere` a capsule of zero length, a `cylinder` the hull of two regular
//!   24-gons that circumscribe its end discs (it contains the cylinder, so no
//!   collision is missed), a `capsule` a capsule, and a `mesh` (STL or OBJ,
//!   scaled) the convex hull of its vertices: one convex part per element
//!   that contains the element.
//! - Mesh file names: `package://NAME/PATH` is looked up as `PATH` inside a
//!   folder named `NAME` among the URDF file's ancestors, then as
//!   `DIR/NAME/PATH` for each search folder `DIR` (the way `ROS_PACKAGE_PATH`
//!   works); `file://PATH` and plain paths are taken relative to the URDF
//!   file's folder.
//!
//! Every refusal is a [`GraspError::Urdf`] naming the file and the element.

use std::collections::{HashMap, HashSet, VecDeque};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::error::GraspError;
use crate::hand::gripper::{Dof, Fingertip, Gripper, Joint, JointKind, Link, Pose, Shape};
use crate::object::mesh::Mesh;
use crate::object::{from_parry, to_parry};

/// A fingertip file: for each finger its fingertip link, and the contact
/// point and outward pad normal in that link's frame.
///
/// ```json
/// {"fingertips": [{"link": "finger_tip", "point": [0.03, 0, 0], "normal": [0, 1, 0]}]}
/// ```
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct FingertipFile {
    /// The fingertips in finger order.
    pub fingertips: Vec<Fingertip>,
}

impl FingertipFile {
    /// Reads and checks a fingertip file (at least one fingertip, finite
    /// numbers, non-zero normals, which are then scaled to unit length).
    pub fn load(path: impl AsRef<Path>) -> Result<FingertipFile, GraspError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| GraspError::Io {
            path: name.clone(),
            source,
        })?;
        FingertipFile::from_json(&text, &name)
    }

    /// Parses and checks a fingertip document; `name` is used in errors.
    pub fn from_json(text: &str, name: &str) -> Result<FingertipFile, GraspError> {
        let bad = |element: String, message: String| GraspError::Urdf {
            path: name.to_string(),
            element,
            message,
        };
        let mut file: FingertipFile = serde_json::from_str(text)
            .map_err(|e| bad("fingertips".into(), format!("line {}: {e}", e.line())))?;
        if file.fingertips.is_empty() {
            return Err(bad("fingertips".into(), "lists no fingertip".into()));
        }
        for (k, t) in file.fingertips.iter_mut().enumerate() {
            let n = Vector3::from(t.normal);
            let finite = t.point.iter().chain(&t.normal).all(|x| x.is_finite());
            if !finite || n.norm() < 1e-12 {
                return Err(bad(
                    format!("fingertip {k} (link {})", t.link),
                    "needs a finite point and a finite, non-zero normal".into(),
                ));
            }
            t.normal = n.normalize().into();
        }
        Ok(file)
    }
}

/// Where to look for `package://` meshes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PackagePath {
    /// Search folders, each holding packages as sub-folders.
    pub folders: Vec<PathBuf>,
}

impl PackagePath {
    /// The given folders, then those of the `ROS_PACKAGE_PATH` variable.
    pub fn with_environment(folders: &[PathBuf]) -> PackagePath {
        let mut all = folders.to_vec();
        if let Some(env) = std::env::var_os("ROS_PACKAGE_PATH") {
            all.extend(std::env::split_paths(&env));
        }
        PackagePath { folders: all }
    }

    /// The file a mesh `uri` of the URDF file `urdf` names, if it exists.
    pub fn resolve(&self, uri: &str, urdf: &Path) -> Option<PathBuf> {
        let base = urdf.parent().unwrap_or(Path::new("."));
        if let Some(rest) = uri.strip_prefix("package://") {
            let (package, inner) = rest.split_once('/')?;
            let in_ancestors = base
                .ancestors()
                .filter(|a| a.file_name().is_some_and(|n| n == package))
                .map(|a| a.join(inner));
            let in_folders = self.folders.iter().map(|d| d.join(package).join(inner));
            return in_ancestors.chain(in_folders).find(|p| p.is_file());
        }
        let plain = uri.strip_prefix("file://").unwrap_or(uri);
        let p = base.join(plain);
        p.is_file().then_some(p)
    }
}

/// Reads a URDF hand with its fingertip file (module doc).
pub fn load_urdf(
    urdf: impl AsRef<Path>,
    fingertips: impl AsRef<Path>,
    packages: &PackagePath,
) -> Result<Gripper, GraspError> {
    let urdf = urdf.as_ref();
    let text = std::fs::read_to_string(urdf).map_err(|source| GraspError::Io {
        path: urdf.display().to_string(),
        source,
    })?;
    let tips = FingertipFile::load(fingertips)?;
    gripper_from_urdf(&text, urdf, &tips, packages)
}

/// A hand from URDF text; `urdf` is the file's path (for mesh look-ups and
/// errors).
pub fn gripper_from_urdf(
    text: &str,
    urdf: &Path,
    tips: &FingertipFile,
    packages: &PackagePath,
) -> Result<Gripper, GraspError> {
    let file = urdf.display().to_string();
    let bad = |element: String, message: String| GraspError::Urdf {
        path: file.clone(),
        element,
        message,
    };
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| bad("robot".into(), format!("not a readable URDF document: {e}")))?;
    let tree = LinkTree::of(&robot).map_err(|(element, message)| bad(element, message))?;
    let dofs = Dofs::of(&robot).map_err(|(element, message)| bad(element, message))?;
    let mut links = Vec::with_capacity(tree.order.len());
    for &l in &tree.order {
        let link = &robot.links[l];
        let shapes = link_shapes(link, urdf, packages)?;
        let joint = match tree.parent_joint[l] {
            None => Joint {
                kind: JointKind::Revolute,
                origin: Pose::default(),
                axis: [0.0, 0.0, 1.0],
                dof: None,
                multiplier: 1.0,
                offset: 0.0,
                after: Pose::default(),
            },
            Some(j) => gripper_joint(&robot.joints[j], &dofs)
                .map_err(|m| bad(format!("joint {}", robot.joints[j].name), m))?,
        };
        links.push(Link {
            name: link.name.clone(),
            parent: tree.parent_joint[l].map(|j| robot.joints[j].parent.link.clone()),
            joint,
            shapes,
        });
    }
    for (k, t) in tips.fingertips.iter().enumerate() {
        if !links.iter().any(|l| l.name == t.link) {
            return Err(bad(
                format!("fingertip {k}"),
                format!("names the link {}, which the URDF does not have", t.link),
            ));
        }
    }
    let document = serde_json::json!({
        "name": robot.name,
        "description": format!("from the URDF file {file}"),
        "dofs": dofs.list,
        "links": links,
        "fingertips": tips.fingertips,
    });
    serde_json::from_value(document).map_err(|e| bad("robot".into(), e.to_string()))
}

/// An error's element and message, before the file is named.
type Refusal = (String, String);

/// The links in order from the root, with the joint above each.
struct LinkTree {
    /// Link indices, parents first.
    order: Vec<usize>,
    /// Per link (URDF index): the joint whose child it is.
    parent_joint: Vec<Option<usize>>,
}

impl LinkTree {
    fn of(robot: &urdf_rs::Robot) -> Result<LinkTree, Refusal> {
        let mut index: HashMap<&str, usize> = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if index.insert(l.name.as_str(), i).is_some() {
                return Err((format!("link {}", l.name), "is defined twice".into()));
            }
        }
        let find = |joint: &str, link: &str, role: &str| {
            index.get(link).copied().ok_or_else(|| {
                (
                    format!("joint {joint}"),
                    format!("its {role} link {link} is not defined"),
                )
            })
        };
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        let mut names = HashSet::new();
        for (j, joint) in robot.joints.iter().enumerate() {
            if !names.insert(joint.name.as_str()) {
                return Err((format!("joint {}", joint.name), "is defined twice".into()));
            }
            let parent = find(&joint.name, &joint.parent.link, "parent")?;
            let child = find(&joint.name, &joint.child.link, "child")?;
            if let Some(other) = parent_joint[child] {
                return Err((
                    format!("link {}", joint.child.link),
                    format!(
                        "is the child of two joints, {} and {}",
                        robot.joints[other].name, joint.name
                    ),
                ));
            }
            parent_joint[child] = Some(j);
            children[parent].push(child);
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots[..] {
            [root] => root,
            [] if robot.links.is_empty() => return Err(("robot".into(), "defines no link".into())),
            [] => {
                return Err((
                    "robot".into(),
                    "every link is some joint's child: the joints form a cycle".into(),
                ))
            }
            _ => {
                let names: Vec<&str> = roots
                    .iter()
                    .map(|&l| robot.links[l].name.as_str())
                    .collect();
                return Err((
                    "robot".into(),
                    format!(
                        "has several root links ({}); a hand has one palm",
                        names.join(", ")
                    ),
                ));
            }
        };
        let mut order = Vec::with_capacity(robot.links.len());
        let mut queue = VecDeque::from([root]);
        while let Some(l) = queue.pop_front() {
            order.push(l);
            queue.extend(&children[l]);
        }
        if let Some(l) = (0..robot.links.len()).find(|l| !order.contains(l)) {
            return Err((
                format!("link {}", robot.links[l].name),
                "is on a cycle of joints, not below the root".into(),
            ));
        }
        Ok(LinkTree {
            order,
            parent_joint,
        })
    }
}

/// The independent joints as degrees of freedom, and how every movable
/// joint follows one of them.
struct Dofs {
    list: Vec<Dof>,
    /// Per joint name: (dof index, multiplier, offset).
    follows: HashMap<String, (usize, f64, f64)>,
}

impl Dofs {
    fn of(robot: &urdf_rs::Robot) -> Result<Dofs, Refusal> {
        let by_name: HashMap<&str, &urdf_rs::Joint> =
            robot.joints.iter().map(|j| (j.name.as_str(), j)).collect();
        let mut list = Vec::new();
        let mut follows = HashMap::new();
        for j in &robot.joints {
            if movable(j)? && j.mimic.is_none() {
                let (lower, upper) = limits(j)?;
                if lower == upper {
                    return Err((
                        format!("joint {}", j.name),
                        format!(
                            "has the empty range [{lower}, {upper}] (URDF's default when <limit> \
                             gives no lower and upper); make it fixed or give its limits"
                        ),
                    ));
                }
                follows.insert(j.name.clone(), (list.len(), 1.0, 0.0));
                list.push(Dof {
                    name: j.name.clone(),
                    lower,
                    upper,
                });
            }
        }
        for j in &robot.joints {
            if j.mimic.is_some() && movable(j)? {
                let (dof, multiplier, offset) = leader(j, &by_name)?;
                follows.insert(
                    j.name.clone(),
                    (dof_of(&follows, &dof, j)?, multiplier, offset),
                );
                narrow(&mut list, follows[&j.name], j)?;
            }
        }
        Ok(Dofs { list, follows })
    }
}

/// The dof index of the independent joint `leader`.
fn dof_of(
    follows: &HashMap<String, (usize, f64, f64)>,
    leader: &str,
    j: &urdf_rs::Joint,
) -> Result<usize, Refusal> {
    follows.get(leader).map(|f| f.0).ok_or_else(|| {
        (
            format!("joint {}", j.name),
            format!("mimics {leader}, which is not a movable joint"),
        )
    })
}

/// The independent joint a mimic joint follows in the end, with the
/// composed multiplier and offset.
fn leader(
    j: &urdf_rs::Joint,
    by_name: &HashMap<&str, &urdf_rs::Joint>,
) -> Result<(String, f64, f64), Refusal> {
    let (mut multiplier, mut offset) = (1.0, 0.0);
    let mut at = j;
    let mut seen = HashSet::from([j.name.as_str()]);
    while let Some(m) = &at.mimic {
        let (mm, mo) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
        if !(mm.is_finite() && mo.is_finite()) {
            return Err((
                format!("joint {}", at.name),
                "its mimic multiplier and offset must be finite".into(),
            ));
        }
        // q_at = mm * q_next + mo, and q_j = multiplier * q_at + offset
        offset += multiplier * mo;
        multiplier *= mm;
        let next = by_name.get(m.joint.as_str()).ok_or_else(|| {
            (
                format!("joint {}", at.name),
                format!("mimics the joint {}, which is not defined", m.joint),
            )
        })?;
        if !seen.insert(next.name.as_str()) {
            return Err((
                format!("joint {}", j.name),
                "its mimic joints form a cycle".into(),
            ));
        }
        at = next;
    }
    Ok((at.name.clone(), multiplier, offset))
}

/// Narrows dof `follow.0`'s range so that the mimic joint `j` (at
/// `multiplier * dof + offset`) stays within its own limits.
fn narrow(list: &mut [Dof], follow: (usize, f64, f64), j: &urdf_rs::Joint) -> Result<(), Refusal> {
    let (dof, multiplier, offset) = follow;
    if j.joint_type == urdf_rs::JointType::Continuous || multiplier == 0.0 {
        return Ok(());
    }
    let (lo, hi) = limits(j)?;
    let (a, b) = ((lo - offset) / multiplier, (hi - offset) / multiplier);
    let d = &mut list[dof];
    let slack = 1e-9 * (1.0 + d.lower.abs().max(d.upper.abs()));
    if a.min(b) > d.lower + slack {
        d.lower = a.min(b);
    }
    if a.max(b) < d.upper - slack {
        d.upper = a.max(b);
    }
    if d.lower > d.upper {
        return Err((
            format!("joint {}", j.name),
            format!(
                "no value of {} keeps this mimic joint within its limits [{lo}, {hi}]",
                d.name
            ),
        ));
    }
    Ok(())
}

/// Whether a joint moves; refuses the kinds a hand model does not take.
fn movable(j: &urdf_rs::Joint) -> Result<bool, Refusal> {
    use urdf_rs::JointType::*;
    match j.joint_type {
        Revolute | Continuous | Prismatic => Ok(true),
        Fixed => Ok(false),
        Floating | Planar | Spherical => Err((
            format!("joint {}", j.name),
            format!(
                "is of type {}; a hand's joints are revolute, continuous, prismatic or fixed",
                format!("{:?}", j.joint_type).to_lowercase()
            ),
        )),
    }
}

/// A movable joint's range: `<limit>`, or `[-pi, pi]` for a continuous joint.
fn limits(j: &urdf_rs::Joint) -> Result<(f64, f64), Refusal> {
    if j.joint_type == urdf_rs::JointType::Continuous {
        return Ok((-PI, PI));
    }
    let (lower, upper) = (j.limit.lower, j.limit.upper);
    if lower.is_finite() && upper.is_finite() && lower <= upper {
        Ok((lower, upper))
    } else {
        Err((
            format!("joint {}", j.name),
            format!("needs finite limits with lower <= upper, got [{lower}, {upper}]"),
        ))
    }
}

/// The gripper joint of a URDF joint.
fn gripper_joint(j: &urdf_rs::Joint, dofs: &Dofs) -> Result<Joint, String> {
    let origin = Pose {
        translation: j.origin.xyz.0,
        rpy: j.origin.rpy.0,
    };
    if !origin
        .translation
        .iter()
        .chain(&origin.rpy)
        .all(|x| x.is_finite())
    {
        return Err("its origin must be finite".into());
    }
    let kind = match j.joint_type {
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        _ => JointKind::Revolute,
    };
    let (dof, multiplier, offset) = match dofs.follows.get(&j.name) {
        Some(&(d, m, o)) => (Some(dofs.list[d].name.clone()), m, o),
        None => (None, 1.0, 0.0),
    };
    let axis = if dof.is_some() {
        j.axis.xyz.0
    } else {
        [0.0, 0.0, 1.0]
    };
    if !axis.iter().all(|x| x.is_finite()) || Vector3::from(axis).norm() < 1e-9 {
        return Err(format!("its axis {axis:?} must be finite and non-zero"));
    }
    Ok(Joint {
        kind,
        origin,
        axis,
        dof,
        multiplier,
        offset,
        after: Pose::default(),
    })
}

/// The convex shapes of a link's collision elements, in the link's frame.
fn link_shapes(
    link: &urdf_rs::Link,
    urdf: &Path,
    packages: &PackagePath,
) -> Result<Vec<Shape>, GraspError> {
    let bad = |k: usize, message: String| GraspError::Urdf {
        path: urdf.display().to_string(),
        element: format!("link {} collision {k}", link.name),
        message,
    };
    let mut shapes = Vec::with_capacity(link.collision.len());
    for (k, c) in link.collision.iter().enumerate() {
        let pose = isometry(&c.origin).ok_or_else(|| bad(k, "its origin must be finite".into()))?;
        let shape = match &c.geometry {
            urdf_rs::Geometry::Box { size } => {
                let h = Vector3::from(size.0) / 2.0;
                positive(&size.0).ok_or_else(|| bad(k, "a box needs positive sizes".into()))?;
                let corners = (0..8).map(|i| {
                    let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                    Point3::new(sign(1) * h.x, sign(2) * h.y, sign(4) * h.z)
                });
                hull(corners.map(|p| pose * p))
            }
            urdf_rs::Geometry::Sphere { radius } => {
                positive(&[*radius])
                    .ok_or_else(|| bad(k, "a sphere needs a positive radius".into()))?;
                let c: [f64; 3] = (pose * Point3::origin()).coords.into();
                Shape::Capsule {
                    a: c,
                    b: c,
                    radius: *radius,
                }
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                positive(&[*radius, *length + 1.0])
                    .ok_or_else(|| bad(k, "a capsule needs a positive radius".into()))?;
                let end = |s: f64| {
                    (pose * Point3::new(0.0, 0.0, s * length / 2.0))
                        .coords
                        .into()
                };
                Shape::Capsule {
                    a: end(-1.0),
                    b: end(1.0),
                    radius: *radius,
                }
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                positive(&[*radius, *length]).ok_or_else(|| {
                    bad(k, "a cylinder needs a positive radius and length".into())
                })?;
                hull(cylinder_points(*radius, *length).map(|p| pose * p))
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
                positive(&scale).ok_or_else(|| bad(k, "a mesh scale must be positive".into()))?;
                let path = packages.resolve(filename, urdf).ok_or_else(|| {
                    bad(k, format!("the mesh {filename} is not found (searched the URDF's folders and the package path)"))
                })?;
                let mesh = Mesh::load(&path, 1.0)?;
                let s = Vector3::from(scale);
                hull(
                    mesh.vertices
                        .iter()
                        .map(|v| pose * Point3::from(v.coords.component_mul(&s))),
                )
            }
        };
        match shape {
            Shape::Hull { ref points } if points.len() < 4 => {
                return Err(bad(k, "the shape is flat: its hull has no volume".into()))
            }
            s => shapes.push(s),
        }
    }
    Ok(shapes)
}

/// `Some` when every number is finite and positive.
fn positive(v: &[f64]) -> Option<()> {
    v.iter().all(|x| x.is_finite() && *x > 0.0).then_some(())
}

/// A URDF pose as an isometry, when finite.
fn isometry(p: &urdf_rs::Pose) -> Option<Isometry3<f64>> {
    let [x, y, z] = p.xyz.0;
    let [r, q, w] = p.rpy.0;
    [x, y, z, r, q, w].iter().all(|v| v.is_finite()).then(|| {
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(r, q, w),
        )
    })
}

/// The corners of a prism along z over a regular 24-gon that circumscribes
/// the circle of `radius` (its corners at `radius / cos(pi / 24)`).
fn cylinder_points(radius: f64, length: f64) -> impl Iterator<Item = Point3<f64>> {
    const SIDES: usize = 24;
    let r = radius / (PI / SIDES as f64).cos();
    (0..2 * SIDES).map(move |i| {
        let a = 2.0 * PI * (i % SIDES) as f64 / SIDES as f64;
        let z = if i < SIDES {
            -length / 2.0
        } else {
            length / 2.0
        };
        Point3::new(r * a.cos(), r * a.sin(), z)
    })
}

/// The convex hull's vertices of `points`, as a hull shape (empty when the
/// points span no volume).
fn hull(points: impl Iterator<Item = Point3<f64>>) -> Shape {
    let pts: Vec<_> = points.map(|p| to_parry(&p)).collect();
    let vertices = parry3d_f64::shape::ConvexPolyhedron::from_convex_hull(&pts)
        .map(|h| {
            h.points()
                .iter()
                .map(|&v| from_parry(v).coords.into())
                .collect()
        })
        .unwrap_or_default();
    Shape::Hull { points: vertices }
}

impl Gripper {
    /// A built-in name, a gripper file, or a URDF file (`.urdf`) with its
    /// fingertip file and `package://` search folders (this module).
    pub fn from_source(
        name_or_path: &str,
        fingertips: Option<&Path>,
        packages: &PackagePath,
    ) -> Result<Gripper, GraspError> {
        let is_urdf = Path::new(name_or_path)
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
        match (is_urdf, fingertips) {
            (true, Some(tips)) => load_urdf(name_or_path, tips, packages),
            (true, None) => Err(GraspError::input(
                "fingertips",
                format!(
                    "the URDF hand {name_or_path} needs a fingertip file (--fingertips tips.json)"
                ),
            )),
            (false, Some(_)) => Err(GraspError::input(
                "fingertips",
                format!(
                    "{name_or_path} is not a URDF file; only a URDF hand takes a fingertip file"
                ),
            )),
            (false, None) => Gripper::named_or_file(name_or_path),
        }
    }
}
