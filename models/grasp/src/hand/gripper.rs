//! Grippers as data files (JSON): links with convex shapes, parents and
//! revolute joints (a 2-DOF ball joint is a pair at one point), joint limits,
//! coupled joints (each joint angle is `multiplier * dof + offset` of one
//! independent degree of freedom), and fingertips with a contact point and a
//! pad normal. Forward kinematics gives every link's pose and every
//! fingertip's point and normal in the palm frame.
//!
//! Built in: `three-finger` and `three-finger-small` (Liu et al.'s
//! axially symmetric 3-finger gripper) and `barrett` (BH8-282).

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::math::rng::SplitMix64;

/// An independent intrinsic degree of freedom with its limits (radians).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dof {
    /// Its name.
    pub name: String,
    /// Lower limit.
    pub lower: f64,
    /// Upper limit.
    pub upper: f64,
}

/// A rigid transform: translation, then roll-pitch-yaw (`Rz(yaw) Ry(pitch) Rx(roll)`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Pose {
    /// Translation.
    pub translation: [f64; 3],
    /// Roll, pitch, yaw (radians).
    pub rpy: [f64; 3],
}

impl Pose {
    /// As an isometry.
    pub fn isometry(&self) -> Isometry3<f64> {
        let [x, y, z] = self.translation;
        let [r, p, w] = self.rpy;
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(r, p, w),
        )
    }
}

/// What a joint's value does: turn about its axis, or slide along it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// A turn by `q` radians about the axis (URDF `revolute`, `continuous`).
    #[default]
    Revolute,
    /// A slide by `q` metres along the axis (URDF `prismatic`).
    Prismatic,
}

/// How a link hangs from its parent: `origin * M(axis, q) * after`, with
/// `q = multiplier * dof + offset` (a fixed joint has no dof: `q = offset`)
/// and `M` the turn or slide of its [`JointKind`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// Turn or slide (default: turn).
    #[serde(default)]
    pub kind: JointKind,
    /// Transform from the parent's frame to the joint.
    #[serde(default)]
    pub origin: Pose,
    /// Rotation axis in the joint frame (default z).
    #[serde(default = "z_axis")]
    pub axis: [f64; 3],
    /// The degree of freedom driving it (none: fixed).
    #[serde(default)]
    pub dof: Option<String>,
    /// Coupling multiplier (default 1).
    #[serde(default = "one")]
    pub multiplier: f64,
    /// Coupling offset in radians (default 0).
    #[serde(default)]
    pub offset: f64,
    /// Transform after the rotation, to the link's frame.
    #[serde(default)]
    pub after: Pose,
}

fn z_axis() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

fn one() -> f64 {
    1.0
}

/// A convex shape in its link's frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// A capsule between two points.
    Capsule {
        /// One end.
        a: [f64; 3],
        /// The other end.
        b: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// A box.
    Box {
        /// Centre.
        center: [f64; 3],
        /// Half the side lengths.
        half_extents: [f64; 3],
    },
    /// The convex hull of points.
    Hull {
        /// The points.
        points: Vec<[f64; 3]>,
    },
}

/// The eight corners of the box of `center` and `half_extents`, in the
/// order `(-x, -y, -z), (-x, -y, +z), (-x, +y, -z), ...` (z fastest).
pub fn box_corners(center: &[f64; 3], half_extents: &[f64; 3]) -> [Point3<f64>; 8] {
    std::array::from_fn(|i| {
        let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
        Point3::new(
            center[0] + sign(4) * half_extents[0],
            center[1] + sign(2) * half_extents[1],
            center[2] + sign(1) * half_extents[2],
        )
    })
}

/// A link.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// Its name.
    pub name: String,
    /// Its parent link (none: the palm, fixed at the origin).
    #[serde(default)]
    pub parent: Option<String>,
    /// The joint to the parent.
    #[serde(default = "fixed")]
    pub joint: Joint,
    /// Its collision shapes.
    #[serde(default)]
    pub shapes: Vec<Shape>,
}

fn fixed() -> Joint {
    Joint {
        kind: JointKind::Revolute,
        origin: Pose::default(),
        axis: z_axis(),
        dof: None,
        multiplier: 1.0,
        offset: 0.0,
        after: Pose::default(),
    }
}

/// A fingertip: a contact point and the pad's unit normal (pointing out of
/// the pad, towards what it touches), both in its link's frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fingertip {
    /// The link.
    pub link: String,
    /// Contact point.
    pub point: [f64; 3],
    /// Pad normal.
    pub normal: [f64; 3],
}

/// A gripper. Deserialising one checks it as [`Gripper::from_json`] does,
/// so every `Gripper` value has resolved parents, dofs and fingertips.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GripperFile")]
pub struct Gripper {
    /// Its name.
    pub name: String,
    /// Where its numbers come from.
    #[serde(default)]
    pub description: String,
    /// Independent intrinsic degrees of freedom (the 6 extrinsic ones are the palm pose).
    pub dofs: Vec<Dof>,
    /// Links, each after its parent; the first is the palm.
    pub links: Vec<Link>,
    /// Fingertips in finger order.
    pub fingertips: Vec<Fingertip>,
    #[serde(skip)]
    resolved: Resolved,
}

/// A gripper document as written, before its names are checked and resolved.
#[derive(Deserialize)]
struct GripperFile {
    name: String,
    #[serde(default)]
    description: String,
    dofs: Vec<Dof>,
    links: Vec<Link>,
    fingertips: Vec<Fingertip>,
}

impl TryFrom<GripperFile> for Gripper {
    type Error = GraspError;

    fn try_from(f: GripperFile) -> Result<Gripper, GraspError> {
        let mut g = Gripper {
            name: f.name,
            description: f.description,
            dofs: f.dofs,
            links: f.links,
            fingertips: f.fingertips,
            resolved: Resolved::default(),
        };
        let name = g.name.clone();
        g.resolve(&name)?;
        Ok(g)
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
struct Resolved {
    parent: Vec<Option<usize>>,
    dof: Vec<Option<usize>>,
    axis: Vec<Unit<Vector3<f64>>>,
    tip_link: Vec<usize>,
}

/// Forward kinematics: every link's pose and every fingertip in the palm frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    /// Link poses, in link order.
    pub links: Vec<Isometry3<f64>>,
    /// Fingertip points, in finger order.
    pub tip_points: Vec<Point3<f64>>,
    /// Fingertip unit normals, in finger order.
    pub tip_normals: Vec<Vector3<f64>>,
}

impl Kinematics {
    /// The fingertips as contacts in the coordinates of an object placed by
    /// `(rotation, translation)` in the palm frame (`x_palm = R x_object + t`):
    /// targets that this configuration reaches exactly.
    pub fn contacts_on_object(
        &self,
        rotation: &nalgebra::Rotation3<f64>,
        translation: &Vector3<f64>,
    ) -> Vec<crate::object::contact::Contact> {
        self.tip_points
            .iter()
            .zip(&self.tip_normals)
            .map(|(p, n)| crate::object::contact::Contact {
                point: rotation.inverse() * (p - translation),
                inward_normal: rotation.inverse() * n,
            })
            .collect()
    }
}

/// The motion of a joint of `kind` about or along the unit `axis` by `q`.
pub fn joint_motion(kind: JointKind, axis: &Unit<Vector3<f64>>, q: f64) -> Isometry3<f64> {
    match kind {
        JointKind::Revolute => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(axis, q),
        ),
        JointKind::Prismatic => Isometry3::from_parts(
            Translation3::from(axis.into_inner() * q),
            UnitQuaternion::identity(),
        ),
    }
}

const BUILTIN: &[(&str, &str)] = &[
    (
        "three-finger",
        include_str!("../../grippers/three-finger.json"),
    ),
    (
        "three-finger-small",
        include_str!("../../grippers/three-finger-small.json"),
    ),
    ("barrett", include_str!("../../grippers/barrett.json")),
];

/// The file a built-in gripper was made from (in the crate's `grippers/`).
pub fn builtin_path(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("grippers")
        .join(format!("{name}.json"))
}

impl Gripper {
    /// The names of the built-in grippers.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|b| b.0).collect()
    }

    /// A built-in gripper by name.
    pub fn builtin(name: &str) -> Result<Gripper, GraspError> {
        let (_, text) =
            BUILTIN
                .iter()
                .find(|b| b.0 == name)
                .ok_or_else(|| GraspError::Gripper {
                    name: name.to_string(),
                    message: format!(
                        "no built-in gripper of that name (built in: {})",
                        Gripper::builtin_names().join(", ")
                    ),
                })?;
        Gripper::from_json(text, name)
    }

    /// A built-in name or a path to a gripper file.
    pub fn named_or_file(name_or_path: &str) -> Result<Gripper, GraspError> {
        if BUILTIN.iter().any(|b| b.0 == name_or_path) {
            return Gripper::builtin(name_or_path);
        }
        Gripper::load(name_or_path)
    }

    /// Reads a gripper file.
    pub fn load(path: impl AsRef<Path>) -> Result<Gripper, GraspError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| GraspError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Gripper::from_json(&text, &path.display().to_string())
    }

    /// Parses and checks a gripper document; `name` is used in errors.
    pub fn from_json(text: &str, name: &str) -> Result<Gripper, GraspError> {
        let file: GripperFile = serde_json::from_str(text).map_err(|e| GraspError::Gripper {
            name: name.to_string(),
            message: format!("line {}: {e}", e.line()),
        })?;
        let g = Gripper::try_from(file).map_err(|e| match e {
            GraspError::Gripper { message, .. } => GraspError::Gripper {
                name: name.to_string(),
                message,
            },
            other => other,
        })?;
        Ok(g)
    }

    fn resolve(&mut self, name: &str) -> Result<(), GraspError> {
        let bad = |message: String| GraspError::Gripper {
            name: name.to_string(),
            message,
        };
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let dof_index: HashMap<&str, usize> = self
            .dofs
            .iter()
            .enumerate()
            .map(|(i, d)| (d.name.as_str(), i))
            .collect();
        if dof_index.len() != self.dofs.len() {
            return Err(bad("two degrees of freedom share a name".to_string()));
        }
        for d in &self.dofs {
            if !(d.lower.is_finite() && d.upper.is_finite() && d.lower <= d.upper) {
                return Err(bad(format!(
                    "dof {}: limits [{}, {}] are not a finite range",
                    d.name, d.lower, d.upper
                )));
            }
        }
        let mut link_index: HashMap<&str, usize> = HashMap::new();
        let mut r = Resolved::default();
        for (i, l) in self.links.iter().enumerate() {
            let parent = match &l.parent {
                None if i == 0 => None,
                None => {
                    return Err(bad(format!(
                        "link {}: only the first link (the palm) has no parent",
                        l.name
                    )))
                }
                Some(p) => Some(*link_index.get(p.as_str()).ok_or_else(|| {
                    bad(format!(
                        "link {}: parent {p} is not an earlier link",
                        l.name
                    ))
                })?),
            };
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(bad(format!("two links are named {}", l.name)));
            }
            let j = &l.joint;
            let dof = match &j.dof {
                None => None,
                Some(d) => Some(*dof_index.get(d.as_str()).ok_or_else(|| {
                    bad(format!("link {}: joint names the unknown dof {d}", l.name))
                })?),
            };
            let numbers = [
                j.axis.as_slice(),
                &j.origin.translation,
                &j.origin.rpy,
                &j.after.translation,
                &j.after.rpy,
                &[j.multiplier, j.offset],
            ]
            .concat();
            if !finite(&numbers) {
                return Err(bad(format!(
                    "link {}: joint numbers must be finite",
                    l.name
                )));
            }
            let axis = Vector3::from(j.axis);
            if axis.norm() < 1e-9 {
                return Err(bad(format!("link {}: the joint axis is zero", l.name)));
            }
            for s in &l.shapes {
                let ok = match s {
                    Shape::Capsule { a, b, radius } => {
                        finite(a) && finite(b) && radius.is_finite() && *radius > 0.0
                    }
                    Shape::Box {
                        center,
                        half_extents,
                    } => {
                        finite(center)
                            && finite(half_extents)
                            && half_extents.iter().all(|h| *h > 0.0)
                    }
                    Shape::Hull { points } => points.len() >= 4 && points.iter().all(|p| finite(p)),
                };
                if !ok {
                    return Err(bad(format!(
                        "link {}: a shape has non-finite or non-positive sizes",
                        l.name
                    )));
                }
            }
            r.parent.push(parent);
            r.dof.push(dof);
            r.axis.push(Unit::new_normalize(axis));
        }
        if self.links.is_empty() {
            return Err(bad("a gripper needs at least a palm link".to_string()));
        }
        for (k, t) in self.fingertips.iter().enumerate() {
            let link = *link_index
                .get(t.link.as_str())
                .ok_or_else(|| bad(format!("fingertip {k}: unknown link {}", t.link)))?;
            let n = Vector3::from(t.normal);
            if !(finite(&t.point) && finite(&t.normal)) || (n.norm() - 1.0).abs() > 1e-6 {
                return Err(bad(format!(
                    "fingertip {k}: the point must be finite and the normal of unit length"
                )));
            }
            r.tip_link.push(link);
        }
        self.resolved = r;
        Ok(())
    }

    /// The independent intrinsic degrees of freedom's limits, in file order.
    pub fn limits(&self) -> Vec<(f64, f64)> {
        self.dofs.iter().map(|d| (d.lower, d.upper)).collect()
    }

    /// The mid-range configuration.
    pub fn mid(&self) -> Vec<f64> {
        self.dofs
            .iter()
            .map(|d| 0.5 * (d.lower + d.upper))
            .collect()
    }

    /// A configuration uniform within the limits, deterministic for a seed
    /// (couplings hold by construction: only independent dofs are drawn).
    pub fn random(&self, seed: u64) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        self.dofs
            .iter()
            .map(|d| d.lower + rng.uniform() * (d.upper - d.lower))
            .collect()
    }

    /// One value per degree of freedom.
    fn check_count(&self, dofs: &[f64]) -> Result<(), GraspError> {
        if dofs.len() != self.dofs.len() {
            return Err(GraspError::input(
                "joints",
                format!(
                    "gripper {} has {} degrees of freedom, got {} values",
                    self.name,
                    self.dofs.len(),
                    dofs.len()
                ),
            ));
        }
        Ok(())
    }

    /// The angle of every link's joint for the given dof values.
    pub fn joint_angles(&self, dofs: &[f64]) -> Result<Vec<f64>, GraspError> {
        self.check_count(dofs)?;
        Ok(self
            .links
            .iter()
            .zip(&self.resolved.dof)
            .map(|(l, d)| l.joint.offset + d.map_or(0.0, |d| l.joint.multiplier * dofs[d]))
            .collect())
    }

    /// Checks a configuration: one finite value per dof, within its limits.
    pub fn check_configuration(&self, dofs: &[f64]) -> Result<(), GraspError> {
        self.check_count(dofs)?;
        for (d, &v) in self.dofs.iter().zip(dofs) {
            let tol = 1e-9 * (1.0 + d.upper.abs().max(d.lower.abs()));
            if !v.is_finite() || v < d.lower - tol || v > d.upper + tol {
                return Err(GraspError::input(
                    "joints",
                    format!(
                        "{} = {v} is outside its limits [{}, {}]",
                        d.name, d.lower, d.upper
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Forward kinematics in the palm frame for a checked configuration.
    ///
    /// ```
    /// use mixcone_grasp::Gripper;
    /// let hand = Gripper::builtin("three-finger").unwrap();
    /// let k = hand.forward(&hand.mid()).unwrap();
    /// assert_eq!(k.tip_points.len(), 3);
    /// assert!(k.tip_normals.iter().all(|n| (n.norm() - 1.0).abs() < 1e-12));
    /// ```
    pub fn forward(&self, dofs: &[f64]) -> Result<Kinematics, GraspError> {
        self.check_configuration(dofs)?;
        let angles = self.joint_angles(dofs)?;
        let mut poses: Vec<Isometry3<f64>> = Vec::with_capacity(self.links.len());
        for (i, l) in self.links.iter().enumerate() {
            let parent = self.resolved.parent[i].map_or(Isometry3::identity(), |p| poses[p]);
            let motion = joint_motion(l.joint.kind, &self.resolved.axis[i], angles[i]);
            poses.push(parent * l.joint.origin.isometry() * motion * l.joint.after.isometry());
        }
        let tip_points = self
            .fingertips
            .iter()
            .zip(&self.resolved.tip_link)
            .map(|(t, &l)| poses[l] * Point3::from(t.point))
            .collect();
        let tip_normals = self
            .fingertips
            .iter()
            .zip(&self.resolved.tip_link)
            .map(|(t, &l)| (poses[l] * Vector3::from(t.normal)).normalize())
            .collect();
        Ok(Kinematics {
            links: poses,
            tip_points,
            tip_normals,
        })
    }

    /// The links from finger `f`'s fingertip link up to the palm, tip first.
    pub fn finger_chain(&self, f: usize) -> Vec<usize> {
        let mut chain = vec![self.resolved.tip_link[f]];
        while let Some(p) = self.resolved.parent[*chain.last().unwrap()] {
            chain.push(p);
        }
        chain
    }

    /// The degrees of freedom that move finger `f`'s fingertip, ascending.
    pub fn finger_dofs(&self, f: usize) -> Vec<usize> {
        let mut dofs: Vec<usize> = self
            .finger_chain(f)
            .iter()
            .filter_map(|&l| self.resolved.dof[l])
            .collect();
        dofs.sort_unstable();
        dofs.dedup();
        dofs
    }

    /// The link index of each fingertip.
    pub fn tip_links(&self) -> &[usize] {
        &self.resolved.tip_link
    }

    /// The parent of each link.
    pub fn parents(&self) -> &[Option<usize>] {
        &self.resolved.parent
    }

    /// The dof driving each link's joint.
    pub fn link_dofs(&self) -> &[Option<usize>] {
        &self.resolved.dof
    }

    /// An upper bound on the distance of finger `f`'s contact point from the
    /// palm origin over every configuration: the joint offsets along its
    /// chain plus the contact's offset in the fingertip link (the triangle
    /// inequality; rotations keep lengths).
    pub fn tip_reach(&self, f: usize) -> f64 {
        let links: f64 = self
            .finger_chain(f)
            .iter()
            .map(|&l| {
                let j = &self.links[l].joint;
                Vector3::from(j.origin.translation).norm()
                    + Vector3::from(j.after.translation).norm()
                    + self.slide_reach(l)
            })
            .sum();
        links + Vector3::from(self.fingertips[f].point).norm()
    }

    /// How far link `l`'s own joint can slide it: the largest `|q|` of a
    /// prismatic joint over its dof's limits, 0 for a turning joint.
    pub fn slide_reach(&self, l: usize) -> f64 {
        let j = &self.links[l].joint;
        if j.kind == JointKind::Revolute {
            return 0.0;
        }
        match self.resolved.dof[l] {
            None => j.offset.abs(),
            Some(d) => {
                let at = |v: f64| (j.offset + j.multiplier * v).abs();
                at(self.dofs[d].lower).max(at(self.dofs[d].upper))
            }
        }
    }

    /// Each link's joint axis (unit, in the joint frame).
    pub fn axes(&self) -> &[Unit<Vector3<f64>>] {
        &self.resolved.axis
    }
}
