//! Collision queries between the hand and the object (parry): each link's
//! shapes against the object's convex parts, and links of different fingers
//! against each other. Every penetration comes with its depth `D` and its
//! witness points `a` (on the object or the first link, in its own frame)
//! and `b` (on the second link, in that link's frame), the data the lazy
//! rows of Eqs. 9-10 of Liu et al. need (in the IK layer).
//! Fingertip links may touch the object; they are not tested against it.

use nalgebra::{Point3, Rotation3, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::shape::{Capsule, ConvexPolyhedron, Shape as ParryShape};

use crate::hand::gripper::{box_corners, Gripper, Kinematics, Shape};
use crate::object::{from_parry, to_parry, Object};
/// Two bodies that may collide: a link shape and an object part, or two link shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Pair {
    /// Link `link`'s shape `shape` and the object's convex part `part`.
    LinkObject {
        /// The link.
        link: usize,
        /// The shape of the link.
        shape: usize,
        /// The object's part.
        part: usize,
    },
    /// Two link shapes `(link, shape)` of different fingers.
    LinkLink {
        /// The first link and shape.
        a: (usize, usize),
        /// The second link and shape.
        b: (usize, usize),
    },
}

/// A detected penetration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Which bodies.
    pub pair: Pair,
    /// The witness point on the first body, in its own frame (the object's, or the first link's).
    pub a: Point3<f64>,
    /// The witness point on the second body (a link), in that link's frame.
    pub b: Point3<f64>,
    /// Penetration depth (positive).
    pub depth: f64,
}

/// A link shape in its link's frame, for parry.
fn link_shape(shape: &Shape) -> Option<Box<dyn ParryShape>> {
    let pt = |p: &[f64; 3]| to_parry(&Point3::from(*p));
    match shape {
        Shape::Capsule { a, b, radius } => Some(Box::new(Capsule::new(pt(a), pt(b), *radius))),
        Shape::Box {
            center,
            half_extents,
        } => {
            let corners: Vec<_> = box_corners(center, half_extents)
                .iter()
                .map(to_parry)
                .collect();
            ConvexPolyhedron::from_convex_hull(&corners).map(|s| Box::new(s) as Box<dyn ParryShape>)
        }
        Shape::Hull { points } => {
            let pts: Vec<_> = points.iter().map(pt).collect();
            ConvexPolyhedron::from_convex_hull(&pts).map(|s| Box::new(s) as Box<dyn ParryShape>)
        }
    }
}

/// The finger each link belongs to: the one finger whose chain holds it.
/// A link in no chain, or in several (the palm and the links fixed to it),
/// belongs to the palm: `None`.
pub(crate) fn finger_of_links(gripper: &Gripper) -> Vec<Option<usize>> {
    let chains: Vec<Vec<usize>> = (0..gripper.fingertips.len())
        .map(|f| gripper.finger_chain(f))
        .collect();
    (0..gripper.links.len())
        .map(|l| {
            let mut holders = (0..chains.len()).filter(|&f| chains[f].contains(&l));
            match (holders.next(), holders.next()) {
                (Some(f), None) => Some(f),
                _ => None,
            }
        })
        .collect()
}

/// A rigid motion for parry.
fn parry_pose(rotation: &Rotation3<f64>, translation: &Vector3<f64>) -> Pose {
    let t = to_parry(&Point3::from(*translation));
    let w = to_parry(&Point3::from(rotation.scaled_axis()));
    Pose::new(t, w)
}

/// The deepest penetration between two posed shapes: (point on the first,
/// point on the second, depth) in the palm frame, when they overlap by more than `tol`.
fn penetration(
    pa: &Pose,
    a: &dyn ParryShape,
    pb: &Pose,
    b: &dyn ParryShape,
    tol: f64,
) -> Option<(Point3<f64>, Point3<f64>, f64)> {
    let c = parry3d_f64::query::contact(pa, a, pb, b, 0.0).ok()??;
    (c.dist < -tol).then(|| (from_parry(c.point1), from_parry(c.point2), -c.dist))
}

/// A bounding sphere: centre and radius.
type Sphere = (Point3<f64>, f64);

/// The parry shapes of a gripper's links, built once for many queries
/// (the annealing baseline and the collision loop query the same gripper
/// thousands of times).
pub struct LinkShapes {
    shapes: Vec<Vec<Option<Box<dyn ParryShape>>>>,
    /// Each shape's bounding sphere in its link's frame (centre, radius).
    spheres: Vec<Vec<Option<Sphere>>>,
    finger_of: Vec<Option<usize>>,
    tips: Vec<usize>,
}

impl LinkShapes {
    /// The shapes of `gripper`'s links.
    pub fn new(gripper: &Gripper) -> LinkShapes {
        let shapes: Vec<Vec<Option<Box<dyn ParryShape>>>> = gripper
            .links
            .iter()
            .map(|l| l.shapes.iter().map(link_shape).collect())
            .collect();
        let spheres = shapes
            .iter()
            .map(|link| {
                link.iter()
                    .map(|s| {
                        s.as_ref().map(|s| {
                            let b = s.compute_local_bounding_sphere();
                            (from_parry(b.center()), b.radius())
                        })
                    })
                    .collect()
            })
            .collect();
        LinkShapes {
            shapes,
            spheres,
            finger_of: finger_of_links(gripper),
            tips: gripper.tip_links().to_vec(),
        }
    }

    /// Whether any shape of `link` penetrates a part of `object` (placed by
    /// `rotation`, `translation` in the palm frame) deeper than the tolerance of [`detect`].
    pub fn link_hits_object(
        &self,
        object: &Object,
        kin: &Kinematics,
        link: usize,
        rotation: &Rotation3<f64>,
        translation: &Vector3<f64>,
    ) -> bool {
        let tol = 1e-6 * object.r_max.max(1e-3);
        let object_pose = parry_pose(rotation, translation);
        let pose = link_pose(kin, link);
        let spheres = self.object_spheres(Some(object), rotation, translation);
        self.shapes[link].iter().enumerate().any(|(si, s)| {
            let Some(s) = s else { return false };
            object
                .parts
                .iter()
                .zip(&spheres)
                .any(|(part, part_sphere)| {
                    self.may_touch(kin, link, si, part_sphere)
                        && penetration(&object_pose, &part.shape, &pose, s.as_ref(), tol).is_some()
                })
        })
    }

    /// The bounding spheres of `object`'s parts in the palm frame.
    fn object_spheres(
        &self,
        object: Option<&Object>,
        rotation: &Rotation3<f64>,
        translation: &Vector3<f64>,
    ) -> Vec<Sphere> {
        object.map_or_else(Vec::new, |o| {
            o.parts
                .iter()
                .map(|p| (rotation * p.center + translation, p.radius))
                .collect()
        })
    }

    /// Whether shape `shape` of `link` can reach the sphere `(centre, radius)`
    /// (palm frame): their bounding spheres overlap. When not, no query is
    /// needed (the broad phase).
    fn may_touch(
        &self,
        kin: &Kinematics,
        link: usize,
        shape: usize,
        &(centre, radius): &Sphere,
    ) -> bool {
        match self.spheres[link][shape] {
            Some((c, r)) => (kin.links[link] * c - centre).norm() <= r + radius,
            None => true,
        }
    }

    /// Every colliding pair at a configuration, as [`detect`].
    pub fn detect(
        &self,
        object: Option<&Object>,
        kin: &Kinematics,
        rotation: &Rotation3<f64>,
        translation: &Vector3<f64>,
    ) -> Vec<Hit> {
        let tol = 1e-6 * object.map_or(1e-3, |o| o.r_max.max(1e-3));
        let mut hits = Vec::new();
        let parts = object.map_or(&[][..], |o| &o.parts[..]);
        let object_pose = parry_pose(rotation, translation);
        let poses: Vec<Pose> = (0..kin.links.len()).map(|l| link_pose(kin, l)).collect();
        let part_spheres = self.object_spheres(object, rotation, translation);
        for (l, link_shapes) in self.shapes.iter().enumerate() {
            if self.tips.contains(&l) {
                continue; // fingertip links touch the object at the contact (Eq. 7)
            }
            for (si, s) in link_shapes.iter().enumerate() {
                let Some(s) = s else { continue };
                for (pi, part) in parts.iter().enumerate() {
                    if !self.may_touch(kin, l, si, &part_spheres[pi]) {
                        continue;
                    }
                    if let Some((on_part, on_link, depth)) =
                        penetration(&object_pose, &part.shape, &poses[l], s.as_ref(), tol)
                    {
                        hits.push(Hit {
                            pair: Pair::LinkObject {
                                link: l,
                                shape: si,
                                part: pi,
                            },
                            a: Point3::from(rotation.inverse() * (on_part.coords - translation)),
                            b: kin.links[l].inverse() * on_link,
                            depth,
                        });
                    }
                }
            }
        }
        let shapes = &self.shapes;
        for la in 0..shapes.len() {
            for lb in la + 1..shapes.len() {
                match (self.finger_of[la], self.finger_of[lb]) {
                    (Some(fa), Some(fb)) if fa != fb => {}
                    _ => continue,
                }
                for (sa, a) in shapes[la].iter().enumerate() {
                    for (sb, b) in shapes[lb].iter().enumerate() {
                        let (Some(a), Some(b)) = (a, b) else { continue };
                        if let Some((c, r)) = self.spheres[lb][sb] {
                            if !self.may_touch(kin, la, sa, &(kin.links[lb] * c, r)) {
                                continue;
                            }
                        }
                        if let Some((pa, pb, depth)) =
                            penetration(&poses[la], a.as_ref(), &poses[lb], b.as_ref(), tol)
                        {
                            hits.push(Hit {
                                pair: Pair::LinkLink {
                                    a: (la, sa),
                                    b: (lb, sb),
                                },
                                a: kin.links[la].inverse() * pa,
                                b: kin.links[lb].inverse() * pb,
                                depth,
                            });
                        }
                    }
                }
            }
        }
        hits
    }
}

fn link_pose(kin: &Kinematics, link: usize) -> Pose {
    let p = &kin.links[link];
    parry_pose(&p.rotation.to_rotation_matrix(), &p.translation.vector)
}

/// Every colliding pair at a configuration: the object (moved by `rotation`,
/// `translation` into the palm frame) against non-fingertip links, and links
/// of different fingers against each other (the palm against nothing: the
/// fingers are mounted on it).
pub fn detect(
    gripper: &Gripper,
    object: Option<&Object>,
    kin: &Kinematics,
    rotation: &Rotation3<f64>,
    translation: &Vector3<f64>,
) -> Vec<Hit> {
    LinkShapes::new(gripper).detect(object, kin, rotation, translation)
}

/// A random in-range configuration whose links of different fingers do not
/// collide: the first of `gripper.random(seed), gripper.random(seed + 1), ...`
/// that is free, `None` after `tries` configurations.
pub fn random_free_configuration(gripper: &Gripper, seed: u64, tries: usize) -> Option<Vec<f64>> {
    let id = Rotation3::identity();
    let shapes = LinkShapes::new(gripper);
    (0..tries as u64).find_map(|i| {
        let q = gripper.random(seed.wrapping_add(i.wrapping_mul(0x9E37_79B9)));
        let kin = gripper.forward(&q).ok()?;
        shapes
            .detect(None, &kin, &id, &Vector3::zeros())
            .is_empty()
            .then_some(q)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rng::SplitMix64;

    /// Every pair the exact query finds, without the broad phase.
    fn all_pairs(
        shapes: &LinkShapes,
        object: &Object,
        kin: &Kinematics,
        rotation: &Rotation3<f64>,
        translation: &Vector3<f64>,
    ) -> Vec<Pair> {
        let tol = 1e-6 * object.r_max.max(1e-3);
        let object_pose = parry_pose(rotation, translation);
        let poses: Vec<Pose> = (0..kin.links.len()).map(|l| link_pose(kin, l)).collect();
        let mut pairs = Vec::new();
        for (l, link) in shapes.shapes.iter().enumerate() {
            if shapes.tips.contains(&l) {
                continue;
            }
            for (si, s) in link.iter().enumerate() {
                for (pi, part) in object.parts.iter().enumerate() {
                    let Some(s) = s else { continue };
                    if penetration(&object_pose, &part.shape, &poses[l], s.as_ref(), tol).is_some()
                    {
                        pairs.push(Pair::LinkObject {
                            link: l,
                            shape: si,
                            part: pi,
                        });
                    }
                }
            }
        }
        for la in 0..shapes.shapes.len() {
            for lb in la + 1..shapes.shapes.len() {
                match (shapes.finger_of[la], shapes.finger_of[lb]) {
                    (Some(fa), Some(fb)) if fa != fb => {}
                    _ => continue,
                }
                for (sa, a) in shapes.shapes[la].iter().enumerate() {
                    for (sb, b) in shapes.shapes[lb].iter().enumerate() {
                        let (Some(a), Some(b)) = (a, b) else { continue };
                        if penetration(&poses[la], a.as_ref(), &poses[lb], b.as_ref(), tol)
                            .is_some()
                        {
                            pairs.push(Pair::LinkLink {
                                a: (la, sa),
                                b: (lb, sb),
                            });
                        }
                    }
                }
            }
        }
        pairs
    }

    #[test]
    fn the_broad_phase_drops_no_colliding_pair() {
        let object = crate::object::catalogue::embedded(0.06).unwrap();
        let mut collisions = 0;
        for name in ["three-finger", "barrett"] {
            let g = Gripper::builtin(name).unwrap();
            let shapes = LinkShapes::new(&g);
            let mut rng = SplitMix64::new(7);
            for seed in 0..300 {
                let kin = g.forward(&g.random(seed)).unwrap();
                let r = crate::math::rotation::exp(&Vector3::from_fn(|_, _| 3.0 * rng.uniform()));
                let t = Vector3::from_fn(|_, _| (rng.uniform() - 0.5) * 0.2);
                let fast: Vec<Pair> = shapes
                    .detect(Some(&object), &kin, &r, &t)
                    .iter()
                    .map(|h| h.pair)
                    .collect();
                let exact = all_pairs(&shapes, &object, &kin, &r, &t);
                assert_eq!(fast, exact, "{name}, seed {seed}");
                collisions += exact.len();
                for link in 0..kin.links.len() {
                    let hits_link = exact
                        .iter()
                        .any(|p| matches!(p, Pair::LinkObject { link: l, .. } if *l == link));
                    if !shapes.tips.contains(&link) {
                        assert_eq!(
                            shapes.link_hits_object(&object, &kin, link, &r, &t),
                            hits_link
                        );
                    }
                }
            }
        }
        assert!(
            collisions > 50,
            "the poses collide often enough to test: {collisions}"
        );
    }
}
