//! Cyclic symmetry of a gripper: turning the hand by `2 pi / K` about the
//! palm's z axis maps every finger onto the next (Liu et al.'s axially
//! symmetric 3-finger gripper). Then a grasp that puts fingers `1..K` on
//! samples `(p_1, ..., p_K)` turns into one that puts them on a cyclic
//! shift of that tuple (the same joint values one finger on, the object's
//! pose turned with the hand), so the planner needs only one tuple of each
//! shift class.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::hand::gripper::{box_corners, Gripper, Shape};

/// Configurations compared: mid-range and these random seeds.
const SEEDS: [u64; 4] = [1, 2, 3, 4];

impl Gripper {
    /// Whether the gripper is cyclically symmetric: each finger has its own
    /// dofs with the same limits as the next finger's, and for the mid-range
    /// and several random configurations, turning the hand by `2 pi / K`
    /// about the palm's z axis (either way round) puts every link shape and
    /// fingertip of finger `f` where finger `f + 1`'s are when it takes
    /// finger `f`'s joint values, and the palm onto itself.
    ///
    /// ```
    /// use mixcone_grasp::Gripper;
    /// assert!(Gripper::builtin("three-finger").unwrap().is_cyclic());
    /// assert!(!Gripper::builtin("barrett").unwrap().is_cyclic());
    /// ```
    pub fn is_cyclic(&self) -> bool {
        let k = self.fingertips.len();
        if k < 2 {
            return false;
        }
        let dofs: Vec<Vec<usize>> = (0..k).map(|f| self.finger_dofs(f)).collect();
        // every dof on exactly one finger, the same count and limits on each
        let mut owners = vec![0usize; self.dofs.len()];
        for d in dofs.iter().flatten() {
            owners[*d] += 1;
        }
        if owners.iter().any(|&n| n != 1) || dofs.iter().any(|d| d.len() != dofs[0].len()) {
            return false;
        }
        let same_limits = (0..k).all(|f| {
            dofs[f].iter().zip(&dofs[(f + 1) % k]).all(|(&a, &b)| {
                self.dofs[a].lower == self.dofs[b].lower && self.dofs[a].upper == self.dofs[b].upper
            })
        });
        if !same_limits {
            return false;
        }
        let angle = 2.0 * std::f64::consts::PI / k as f64;
        [angle, -angle]
            .into_iter()
            .any(|a| self.maps_onto_next(&dofs, a))
    }

    /// Whether turning by `angle` about z maps each finger onto the next at
    /// every compared configuration.
    fn maps_onto_next(&self, dofs: &[Vec<usize>], angle: f64) -> bool {
        let k = dofs.len();
        let turn = Isometry3::from_parts(
            nalgebra::Translation3::identity(),
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
        );
        let configurations =
            std::iter::once(self.mid()).chain(SEEDS.iter().map(|&s| self.random(s)));
        for q in configurations {
            // finger f + 1 takes finger f's joint values
            let mut shifted = q.clone();
            for f in 0..k {
                for (&from, &to) in dofs[f].iter().zip(&dofs[(f + 1) % k]) {
                    shifted[to] = q[from];
                }
            }
            let (Ok(before), Ok(after)) = (self.forward(&q), self.forward(&shifted)) else {
                return false;
            };
            let scale = self.size_scale();
            let close = |a: &Point3<f64>, b: &Point3<f64>| (a - b).norm() <= 1e-9 * scale;
            for f in 0..k {
                let g = (f + 1) % k;
                let tip = turn * before.tip_points[f];
                let normal = turn.rotation * before.tip_normals[f];
                if !close(&tip, &after.tip_points[g])
                    || (normal - after.tip_normals[g]).norm() > 1e-9
                {
                    return false;
                }
            }
            // every link's shapes, turned, match some link's shapes after the shift
            let world = |kin: &crate::hand::gripper::Kinematics, pose: Option<&Isometry3<f64>>| {
                let mut all: Vec<(u8, f64, Vec<Point3<f64>>)> = Vec::new();
                for (l, link) in self.links.iter().enumerate() {
                    let frame = pose.map_or(kin.links[l], |p| p * kin.links[l]);
                    all.extend(link.shapes.iter().map(|s| shape_points(s, &frame)));
                }
                all
            };
            let turned = world(&before, Some(&turn));
            let mut unmatched = world(&after, None);
            for (kind, size, points) in &turned {
                let found = unmatched.iter().position(|(k2, s2, p2)| {
                    k2 == kind
                        && (s2 - size).abs() <= 1e-9 * scale
                        && p2.len() == points.len()
                        && points.iter().all(|p| p2.iter().any(|q| close(p, q)))
                });
                match found {
                    Some(i) => {
                        unmatched.swap_remove(i);
                    }
                    None => return false,
                }
            }
        }
        true
    }

    /// A length of the gripper's size, for tolerances.
    fn size_scale(&self) -> f64 {
        (0..self.fingertips.len())
            .map(|f| self.tip_reach(f))
            .fold(1e-3, f64::max)
    }
}

/// A shape's kind, size (radius; 0 otherwise) and defining points in `frame`.
fn shape_points(shape: &Shape, frame: &Isometry3<f64>) -> (u8, f64, Vec<Point3<f64>>) {
    let at = |p: &[f64; 3]| frame * Point3::from(*p);
    match shape {
        Shape::Capsule { a, b, radius } => (0, *radius, vec![at(a), at(b)]),
        Shape::Box {
            center,
            half_extents,
        } => {
            let corners = box_corners(center, half_extents)
                .iter()
                .map(|p| frame * p)
                .collect();
            (1, 0.0, corners)
        }
        Shape::Hull { points } => (2, 0.0, points.iter().map(at).collect()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn the_paper_grippers_are_cyclic_and_the_barrett_hand_is_not() {
        for name in ["three-finger", "three-finger-small"] {
            assert!(Gripper::builtin(name).unwrap().is_cyclic(), "{name}");
        }
        assert!(!Gripper::builtin("barrett").unwrap().is_cyclic());
    }

    #[test]
    fn a_changed_limit_link_or_palm_breaks_the_symmetry() {
        let base = Gripper::builtin("three-finger").unwrap();
        let mut limit = base.clone();
        limit.dofs[4].upper -= 0.1;
        assert!(!limit.is_cyclic());
        // one distal capsule longer than the others
        let mut link = base.clone();
        let tip = link.tip_links()[2];
        match &mut link.links[tip].shapes[0] {
            Shape::Capsule { b, .. } => b[0] += 0.002,
            other => panic!("expected a capsule, got {other:?}"),
        }
        assert!(!link.is_cyclic());
        // a palm point off the hexagon
        let mut palm = base.clone();
        match &mut palm.links[0].shapes[0] {
            Shape::Hull { points } => points[0][0] += 0.003,
            other => panic!("expected a hull, got {other:?}"),
        }
        assert!(!palm.is_cyclic());
        // a fingertip pad turned
        let mut pad = base;
        pad.fingertips[1].normal = [0.0, 1.0, 0.0];
        assert!(!pad.is_cyclic());
    }

    #[test]
    fn a_turned_grasp_is_a_grasp_of_the_shifted_tuple() {
        // the fact the planner relies on, at one configuration: finger f + 1
        // with finger f's joints, the object turned with the hand
        let g = Gripper::builtin("three-finger").unwrap();
        let q = g.random(7);
        let kin = g.forward(&q).unwrap();
        let dofs: Vec<Vec<usize>> = (0..3).map(|f| g.finger_dofs(f)).collect();
        let mut shifted = q.clone();
        for f in 0..3 {
            for (&a, &b) in dofs[f].iter().zip(&dofs[(f + 1) % 3]) {
                shifted[b] = q[a];
            }
        }
        let after = g.forward(&shifted).unwrap();
        let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), 2.0 * std::f64::consts::PI / 3.0);
        let turns = [turn, turn.inverse()];
        let ok = turns.iter().any(|r| {
            (0..3).all(|f| (r * kin.tip_points[f] - after.tip_points[(f + 1) % 3]).norm() < 1e-10)
        });
        assert!(ok);
    }
}
