//! The joint reach of all fingertips: a necessary condition of the exact
//! kinematics for a BBNode's contact regions, decided by bisecting the
//! joint box.
//!
//! [`crate::reach::pair`] tables the four rigid-motion invariants of each pair of
//! fingers on its own, so two pairs that share a finger may each be reached
//! at different values of that finger's joints. Here every pair is tested at
//! the same joint values: a box of joint values (all dofs of the gripper
//! that move a fingertip) is kept while, at its centre, every pair's four
//! invariants (distance, angle between the normals, each normal's angle to
//! the line; see [`crate::reach::pair`]) lie within reach of the contacts',
//! widened by how far the tips can move and turn within the box (by the
//! joints' lever arms at the box's centre, `TipChain::tip_within`, never
//! more than the chains' global Lipschitz bounds) and by the normal
//! thresholds, and every triple's
//! normals, written in the frame of its three points, lie within their
//! cones ([`crate::reach::triple`]): the pairs alone cannot tell a normal
//! from its mirror image through the plane of the contacts. A kept box is halved
//! along the dof that moves the tips most, until one is small enough
//! ([`JointReachOptions::resolution`], by the global bounds): then the
//! regions pass. Angles are compared through a polynomial arccosine within
//! 1e-7 rad of the exact one, each comparison widened by that. When every
//! box is dropped, no joint values reach the regions together, and the
//! BBNode is infeasible without an MICP.
//!
//! A contact region is a ball of points with a cone of inward normals: a
//! point contact (a leaf), or a KD-tree node's bounding sphere and normal
//! cone (an internal BBNode, with the cone's angle grown by the normal
//! threshold as in [`crate::tree::bounds::eps_prime`]). The invariants of two regions are
//! intervals: the distance within the sum of the radii, the angles within
//! the sum of the cones' angles and the turn of the line between two balls.
//!
//! Soundness: a box that holds an exact configuration reaching the regions
//! passes the test (every widening bounds the change from the box's centre
//! to that configuration), so it is never dropped. A test that runs out of
//! its box budget ([`JointReachOptions::max_boxes`]) passes, so a tuple is
//! only ever refused on a complete proof.

use nalgebra::{Point3, Vector3};

use crate::error::GraspError;
use crate::hand::gripper::Gripper;
use crate::reach::chain::TipChain;
use crate::reach::pair::{lipschitz, Invariants};
pub use crate::reach::region::ContactRegion;
use crate::reach::region::{check_bisection, rough_angle, turn_of_line, ROUGH_ANGLE_ERROR};
use crate::reach::triple::{region_triples, TipBounds};

/// Most dofs and fingers the bisection works with (its boxes are arrays of
/// this size, so the test allocates nothing per box).
const MOST_DOFS: usize = 8;
const MOST_FINGERS: usize = 8;

/// How far [`JointReach`] bisects.
#[derive(Clone, Debug, PartialEq)]
pub struct JointReachOptions {
    /// A kept box whose every fingertip moves less than this within it
    /// (metres; default 1 mm) passes.
    pub resolution: f64,
    /// Most boxes one test looks at (default 65,536); past it the test passes.
    pub max_boxes: usize,
    /// Position slack of an exact answer in metres (default 1e-4, as
    /// [`crate::reach::pair::ReachOptions::position_slack`]).
    pub position_slack: f64,
    /// Most dofs the fingertips may depend on for the test to run (default
    /// 4, the Barrett hand's; at most 8); with more (the 3-finger gripper's
    /// nine) the bisection would rarely end within the budget, so
    /// everything passes.
    pub max_dofs: usize,
}

impl Default for JointReachOptions {
    fn default() -> Self {
        JointReachOptions {
            resolution: 0.001,
            max_boxes: 1 << 16,
            position_slack: 1e-4,
            max_dofs: 4,
        }
    }
}

impl JointReachOptions {
    /// The test at an exact acceptance's fingertip tolerance (object
    /// units): the position slack is the tolerance itself, and boxes are
    /// halved until the tips move less than it, within 2^22 boxes. Its
    /// refusal proves that no configuration within the joint limits puts
    /// every fingertip within `tolerance` of its contact with its normal
    /// in the contact's cone.
    ///
    /// ```
    /// use mixcone_grasp::reach::joint::JointReachOptions;
    /// let exact = JointReachOptions::at_tolerance(1e-5);
    /// assert_eq!((exact.resolution, exact.position_slack), (1e-5, 1e-5));
    /// ```
    pub fn at_tolerance(tolerance: f64) -> Self {
        JointReachOptions {
            resolution: tolerance,
            position_slack: tolerance,
            max_boxes: 1 << 22,
            ..JointReachOptions::default()
        }
    }
}

/// The invariants of regions `i < j` as intervals: the centres' and axes'
/// values `x`, each within a half width.
#[derive(Clone, Copy, Debug)]
struct RegionPair {
    i: usize,
    j: usize,
    x: Invariants,
    /// Half widths of the distance, the normals' angle and the two angles
    /// to the line.
    distance: f64,
    normals: f64,
    first: f64,
    second: f64,
}

/// A gripper's joint reach test (module doc).
///
/// ```
/// use mixcone_grasp::reach::joint::{ContactRegion, JointReach, JointReachOptions};
/// use mixcone_grasp::Gripper;
/// use nalgebra::{Point3, Vector3};
/// let hand = Gripper::builtin("barrett").unwrap();
/// let reach = JointReach::new(&hand, &JointReachOptions::default()).unwrap();
/// let k = hand.forward(&hand.mid()).unwrap();
/// let tips: Vec<ContactRegion> = k.tip_points.iter().zip(&k.tip_normals)
///     .map(|(p, n)| ContactRegion { centre: *p, radius: 0.0, axis: *n, angle: 0.2 })
///     .collect();
/// assert!(reach.admits(&tips));
/// // the third finger's contact a metre away is out of reach
/// let mut far = tips.clone();
/// far[2].centre = Point3::new(1.0, 0.0, 0.0);
/// assert!(!reach.admits(&far));
/// ```
#[derive(Clone, Debug)]
pub struct JointReach {
    options: JointReachOptions,
    /// The limits of the dofs that move some fingertip, ascending by dof:
    /// the root box.
    root: Vec<(f64, f64)>,
    /// Per finger: its chain of transforms from the palm to the tip.
    chains: Vec<TipChain>,
    /// Per finger, per box dof: how far its tip moves per radian.
    position: Vec<Vec<f64>>,
    /// Per box dof: the fingers it moves, as a bit set.
    moves_fingers: Vec<u32>,
    /// Per box dof: how far it moves all the tips per radian.
    tips_per_radian: Vec<f64>,
}

/// A box of the bisection, with the tips at its parent's centre and which
/// of them its own centre moves.
#[derive(Clone, Copy)]
struct JointBox {
    bounds: [(f64, f64); MOST_DOFS],
    points: [Point3<f64>; MOST_FINGERS],
    normals: [Vector3<f64>; MOST_FINGERS],
    moves: [f64; MOST_FINGERS],
    turns: [f64; MOST_FINGERS],
    /// Fingers whose tip is not yet at this box's centre (a bit set).
    stale: u32,
}

impl JointReach {
    /// The test of `gripper`.
    pub fn new(gripper: &Gripper, options: &JointReachOptions) -> Result<Self, GraspError> {
        check_bisection(
            "joint_reach",
            options.resolution,
            options.max_boxes,
            options.position_slack,
        )?;
        let k = gripper.fingertips.len();
        let dofs = box_dofs(gripper);
        let limits = gripper.limits();
        let per_box =
            |per_dof: Vec<f64>| -> Vec<f64> { dofs.iter().map(|&d| per_dof[d]).collect() };
        let position: Vec<Vec<f64>> = (0..k).map(|f| per_box(lipschitz(gripper, f).0)).collect();
        let moves_fingers = (0..dofs.len())
            .map(|u| {
                (0..k.min(MOST_FINGERS))
                    .filter(|&f| gripper.finger_dofs(f).contains(&dofs[u]))
                    .fold(0u32, |bits, f| bits | 1 << f)
            })
            .collect();
        let tips_per_radian = (0..dofs.len())
            .map(|u| position.iter().map(|p| p[u]).sum())
            .collect();
        Ok(JointReach {
            options: options.clone(),
            root: dofs.iter().map(|&d| limits[d]).collect(),
            chains: (0..k).map(|f| TipChain::new(gripper, f, &dofs)).collect(),
            position,
            moves_fingers,
            tips_per_radian,
        })
    }

    /// The box budget of [`JointReach::admits`].
    pub fn max_boxes(&self) -> usize {
        self.options.max_boxes
    }

    /// Whether the test can refuse anything: the fingertips depend on at
    /// most [`JointReachOptions::max_dofs`] dofs (otherwise everything passes).
    pub fn refuses_anything(&self) -> bool {
        self.root.len() <= self.options.max_dofs.min(MOST_DOFS) && self.chains.len() <= MOST_FINGERS
    }

    /// Whether some joint values put every finger's tip in its region
    /// (finger order), up to a rigid motion; `false` is a proof that none do.
    pub fn admits(&self, regions: &[ContactRegion]) -> bool {
        self.admits_within(regions, self.options.max_boxes)
    }

    /// [`JointReach::admits`] within at most `max_boxes` boxes.
    pub fn admits_within(&self, regions: &[ContactRegion], max_boxes: usize) -> bool {
        let k = self.chains.len();
        if regions.len() != k {
            return false;
        }
        if !self.refuses_anything() || regions.iter().any(|r| !r.is_finite()) {
            return true;
        }
        let pairs = region_pairs(regions);
        if pairs.is_empty() {
            return true;
        }
        let triples = region_triples(regions);
        let m = self.root.len();
        let mut root = JointBox {
            bounds: [(0.0, 0.0); MOST_DOFS],
            points: [Point3::origin(); MOST_FINGERS],
            normals: [Vector3::zeros(); MOST_FINGERS],
            moves: [0.0; MOST_FINGERS],
            turns: [0.0; MOST_FINGERS],
            stale: (1u32 << k) - 1,
        };
        root.bounds[..m].copy_from_slice(&self.root);
        let mut stack = vec![root];
        let mut centre = [0.0; MOST_DOFS];
        let mut half = [0.0; MOST_DOFS];
        let mut boxes = 0usize;
        while let Some(mut b) = stack.pop() {
            boxes += 1;
            if boxes > max_boxes {
                return true;
            }
            for (u, &(lo, hi)) in b.bounds[..m].iter().enumerate() {
                centre[u] = 0.5 * (lo + hi);
                half[u] = 0.5 * (hi - lo);
            }
            for (f, chain) in self.chains.iter().enumerate() {
                if b.stale >> f & 1 == 1 {
                    let tip = chain.tip_within(&centre[..m], &half[..m]);
                    b.points[f] = tip.point;
                    b.normals[f] = tip.normal;
                    // never wider than the chain's global bounds
                    b.moves[f] = tip.moves.min(self.global_moves(f, &half[..m]));
                    b.turns[f] = tip.turns;
                }
            }
            b.stale = 0;
            let slack = self.options.position_slack;
            let tips = TipBounds {
                points: &b.points[..k],
                normals: &b.normals[..k],
                moves: &b.moves[..k],
                turns: &b.turns[..k],
                slack,
            };
            if !pairs.iter().all(|p| p.holds(&tips)) || !triples.iter().all(|t| t.holds(&tips)) {
                continue;
            }
            // the box's size decides when to stop, not the tighter bound:
            // a box small by the lever arms alone can still be refuted
            if (0..k).all(|f| self.global_moves(f, &half[..m]) <= self.options.resolution) {
                return true;
            }
            let split = self.widest(&b.bounds[..m]);
            let (lo, hi) = b.bounds[split];
            let middle = 0.5 * (lo + hi);
            b.stale = self.moves_fingers[split];
            let mut upper = b;
            upper.bounds[split].0 = middle;
            b.bounds[split].1 = middle;
            stack.push(upper);
            stack.push(b);
        }
        false
    }

    /// How far finger `f`'s tip moves within a box of half widths `half`
    /// by the chain's global Lipschitz bounds.
    fn global_moves(&self, f: usize, half: &[f64]) -> f64 {
        self.position[f].iter().zip(half).map(|(p, h)| p * h).sum()
    }

    /// The dof of box `b` that moves the fingertips most.
    fn widest(&self, b: &[(f64, f64)]) -> usize {
        let effect = |u: usize| self.tips_per_radian[u] * (b[u].1 - b[u].0);
        (0..b.len())
            .max_by(|&u, &v| effect(u).total_cmp(&effect(v)))
            .expect("a dof")
    }
}

/// The dofs that move some fingertip, ascending: the gripper dof of each
/// box dof.
fn box_dofs(gripper: &Gripper) -> Vec<usize> {
    let mut dofs: Vec<usize> = (0..gripper.fingertips.len())
        .flat_map(|f| gripper.finger_dofs(f))
        .collect();
    dofs.sort_unstable();
    dofs.dedup();
    dofs
}

/// Every pair of regions `(i < j)` with its invariants' half widths.
fn region_pairs(regions: &[ContactRegion]) -> Vec<RegionPair> {
    let mut pairs = Vec::new();
    for i in 0..regions.len() {
        for j in i + 1..regions.len() {
            let (a, b) = (&regions[i], &regions[j]);
            let x = Invariants::of(&a.centre, &a.axis, &b.centre, &b.axis);
            let line = turn_of_line(a.radius + b.radius, x.distance);
            pairs.push(RegionPair {
                i,
                j,
                x,
                distance: a.radius + b.radius,
                normals: a.angle + b.angle,
                first: a.angle + line,
                second: b.angle + line,
            });
        }
    }
    pairs
}

impl RegionPair {
    /// Whether the tips at a box's centre, moving and turning within it,
    /// may match this pair; the invariants are computed one at a time, the
    /// cheapest first, so a box fails at the first that does not match.
    fn holds(&self, tips: &TipBounds) -> bool {
        let (i, j) = (self.i, self.j);
        let tol = 1e-9;
        let v = tips.points[j] - tips.points[i];
        let distance = v.norm();
        let spread = tips.moves[i] + tips.moves[j] + 2.0 * tips.slack;
        if (distance - self.x.distance).abs() > spread + self.distance + tol {
            return false;
        }
        // each angle within the rough arccosine's error
        let tol = tol + ROUGH_ANGLE_ERROR;
        let (ni, nj) = (&tips.normals[i], &tips.normals[j]);
        let normals = rough_angle(ni, nj);
        if (normals - self.x.normals).abs() > tips.turns[i] + tips.turns[j] + self.normals + tol {
            return false;
        }
        let line = turn_of_line(spread, distance);
        (rough_angle(ni, &v) - self.x.first).abs() <= tips.turns[i] + line + self.first + tol
            && (rough_angle(nj, &(-v)) - self.x.second).abs()
                <= tips.turns[j] + line + self.second + tol
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rng::SplitMix64 as Rng;
    use crate::math::rotation;
    use crate::object::contact::Contact;
    use crate::reach::pair::angle;
    use crate::reach::region::chord_angle;

    /// Turns `v` by `angle` about an axis at right angles to it, drawn from `rng`.
    fn turned(v: &Vector3<f64>, angle: f64, rng: &mut Rng) -> Vector3<f64> {
        let axis = Vector3::new(rng.normal(), rng.normal(), rng.normal());
        let side = axis.cross(v).normalize();
        nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(side), angle) * v
    }

    /// Every exact configuration, off any grid, with normals turned by up to
    /// the threshold and points moved by the local solve's tolerance, passes.
    #[test]
    fn every_configuration_of_both_grippers_passes() {
        let eps: f64 = 0.05;
        let theta = chord_angle(eps);
        for name in ["barrett", "three-finger"] {
            let g = Gripper::builtin(name).unwrap();
            let reach = JointReach::new(&g, &JointReachOptions::default()).unwrap();
            // the 3-finger gripper's fingertips move nine dofs: not bisected
            assert_eq!(reach.refuses_anything(), name == "barrett");
            let mut rng = Rng::new(11);
            for trial in 0..200 {
                let q = g.random(trial);
                let axis_angle = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0;
                let kin = g.forward(&q).unwrap();
                let mut contacts = kin
                    .contacts_on_object(&rotation::exp(&axis_angle), &Vector3::new(0.1, -0.2, 0.3));
                for c in &mut contacts {
                    let angle = theta * 0.999 * rng.uniform();
                    c.inward_normal = turned(&c.inward_normal, angle, &mut rng);
                    let shift = Vector3::new(rng.normal(), rng.normal(), rng.normal());
                    c.point += shift.normalize() * 1e-5;
                }
                let regions: Vec<ContactRegion> = contacts
                    .iter()
                    .map(|c| ContactRegion::point(c, eps))
                    .collect();
                assert!(reach.admits(&regions), "{name} trial {trial}: {q:?}");
            }
        }
    }

    /// Balls and cones around an exact configuration's contacts pass too,
    /// wherever in them the contacts lie: the test of an internal BBNode
    /// is sound.
    #[test]
    fn regions_around_every_configuration_pass() {
        let g = Gripper::builtin("barrett").unwrap();
        let reach = JointReach::new(&g, &JointReachOptions::default()).unwrap();
        let mut rng = Rng::new(5);
        for trial in 0..100 {
            let q = g.random(trial);
            let axis_angle = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 3.0;
            let kin = g.forward(&q).unwrap();
            let contacts = kin.contacts_on_object(&rotation::exp(&axis_angle), &Vector3::zeros());
            let regions: Vec<ContactRegion> = contacts
                .iter()
                .map(|c| {
                    // the ball's centre and the cone's axis off the contact,
                    // within the radius and the cone's angle
                    let radius = 0.02 * rng.uniform();
                    let away = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
                    let eps_prime = 0.3 * rng.uniform();
                    let angle = chord_angle(eps_prime) * 0.999 * rng.uniform();
                    ContactRegion::ball(
                        c.point + away * radius * rng.uniform(),
                        radius * radius,
                        turned(&c.inward_normal, angle, &mut rng),
                        eps_prime,
                    )
                })
                .collect();
            assert!(reach.admits(&regions), "trial {trial}: {q:?}");
        }
    }

    /// The precomputed chains give [`Gripper::forward`]'s tips.
    #[test]
    fn the_chains_give_the_forward_kinematics_tips() {
        for name in ["barrett", "three-finger"] {
            let g = Gripper::builtin(name).unwrap();
            let reach = JointReach::new(&g, &JointReachOptions::default()).unwrap();
            let dofs = box_dofs(&g);
            for trial in 0..50 {
                let q = g.random(trial);
                let kin = g.forward(&q).unwrap();
                let box_q: Vec<f64> = dofs.iter().map(|&d| q[d]).collect();
                let still = vec![0.0; dofs.len()];
                for (f, chain) in reach.chains.iter().enumerate() {
                    let tip = chain.tip_within(&box_q, &still);
                    let (p, n) = (tip.point, tip.normal);
                    assert!((p - kin.tip_points[f]).norm() < 1e-12, "{name} {trial} {f}");
                    assert!(
                        (n - kin.tip_normals[f]).norm() < 1e-12,
                        "{name} {trial} {f}"
                    );
                    assert_eq!((tip.moves, tip.turns), (0.0, 0.0));
                }
            }
        }
    }

    /// Within a box, every tip stays within the distance and the angle
    /// `tip_within` gives at its centre, and the lever arms at the centre
    /// make that distance shorter than the global bounds.
    #[test]
    fn the_tips_move_within_their_bound_in_a_box() {
        let mut rng = Rng::new(23);
        for name in ["barrett", "three-finger"] {
            let g = Gripper::builtin(name).unwrap();
            let reach = JointReach::new(&g, &JointReachOptions::default()).unwrap();
            let (mut centred, mut global) = (0.0, 0.0);
            for trial in 0..300 {
                // a box around a random centre, at most a quarter of each range wide
                let q = g.random(trial);
                let (centre, half): (Vec<f64>, Vec<f64>) = reach
                    .root
                    .iter()
                    .zip(&box_dofs(&g))
                    .map(|(&(lo, hi), &d)| (q[d], 0.125 * (hi - lo) * rng.uniform()))
                    .unzip();
                for (f, chain) in reach.chains.iter().enumerate() {
                    let at_centre = chain.tip_within(&centre, &half);
                    let zero = vec![0.0; half.len()];
                    centred += at_centre.moves;
                    global += reach.global_moves(f, &half);
                    for _ in 0..20 {
                        let inside: Vec<f64> = centre
                            .iter()
                            .zip(&half)
                            .map(|(c, h)| c + h * (2.0 * rng.uniform() - 1.0))
                            .collect();
                        let there = chain.tip_within(&inside, &zero);
                        let moved = (there.point - at_centre.point).norm();
                        let turned = angle(&there.normal, &at_centre.normal);
                        assert!(moved <= at_centre.moves + 1e-12, "{name} {trial} {f}");
                        assert!(turned <= at_centre.turns + 1e-9, "{name} {trial} {f}");
                    }
                }
            }
            assert!(centred < 0.9 * global, "{name}: {centred} against {global}");
        }
    }

    /// Normals mirrored through the plane of the contacts keep every
    /// pairwise invariant, yet no rigid motion gives them: the triple's
    /// frame refuses those no other joint values reach.
    #[test]
    fn mirrored_normals_are_refused_by_the_triple() {
        let g = Gripper::builtin("barrett").unwrap();
        let reach = JointReach::new(&g, &JointReachOptions::default()).unwrap();
        let eps = 0.05;
        let (mut refused, mut tried) = (0, 0);
        for trial in 0..40 {
            let kin = g.forward(&g.random(trial)).unwrap();
            let contacts =
                kin.contacts_on_object(&rotation::exp(&Vector3::zeros()), &Vector3::zeros());
            let p: Vec<Point3<f64>> = contacts.iter().map(|c| c.point).collect();
            let plane = (p[1] - p[0]).cross(&(p[2] - p[0]));
            if plane.norm() < 1e-4 {
                continue;
            }
            let z = plane.normalize();
            let mirrored: Vec<Contact> = contacts
                .iter()
                .map(|c| Contact {
                    point: c.point,
                    inward_normal: c.inward_normal - 2.0 * c.inward_normal.dot(&z) * z,
                })
                .collect();
            let turned = mirrored
                .iter()
                .zip(&contacts)
                .any(|(m, c)| angle(&m.inward_normal, &c.inward_normal) > 1.0);
            if !turned {
                continue;
            }
            for (a, b) in [(0, 1), (0, 2), (1, 2)] {
                let x = Invariants::of(
                    &contacts[a].point,
                    &contacts[a].inward_normal,
                    &contacts[b].point,
                    &contacts[b].inward_normal,
                );
                let y = Invariants::of(
                    &mirrored[a].point,
                    &mirrored[a].inward_normal,
                    &mirrored[b].point,
                    &mirrored[b].inward_normal,
                );
                assert!(
                    (x.distance - y.distance).abs() < 1e-12 && (x.normals - y.normals).abs() < 1e-9
                );
                assert!((x.first - y.first).abs() < 1e-9 && (x.second - y.second).abs() < 1e-9);
            }
            let regions: Vec<ContactRegion> = mirrored
                .iter()
                .map(|c| ContactRegion::point(c, eps))
                .collect();
            tried += 1;
            refused += usize::from(!reach.admits(&regions));
        }
        assert!(tried >= 20, "{tried} mirrored sets");
        // the pairs alone refuse none of them; some mirrored sets are
        // reached by other joint values
        assert!(refused * 4 >= tried, "{refused} of {tried} refused");
    }

    /// The test at the acceptance's tolerance admits every exact
    /// configuration within that tolerance, and refutes two leaves of the
    /// Barrett hand (on the mug and the prism) that the default test
    /// admits and whose best configurations miss the normal threshold
    /// (squared chords 0.057 and 0.058 against 0.05).
    #[test]
    fn the_test_at_the_acceptance_tolerance_settles_near_misses() {
        let g = Gripper::builtin("barrett").unwrap();
        let tolerance = 1e-5;
        let exact = JointReach::new(&g, &JointReachOptions::at_tolerance(tolerance)).unwrap();
        let coarse = JointReach::new(&g, &JointReachOptions::default()).unwrap();
        let eps = 0.05;
        let theta = chord_angle(eps);
        let mut rng = Rng::new(17);
        for trial in 0..12 {
            let kin = g.forward(&g.random(trial)).unwrap();
            let axis_angle = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0;
            let mut contacts =
                kin.contacts_on_object(&rotation::exp(&axis_angle), &Vector3::zeros());
            for c in &mut contacts {
                c.inward_normal = turned(&c.inward_normal, theta * 0.999 * rng.uniform(), &mut rng);
                let shift = Vector3::new(rng.normal(), rng.normal(), rng.normal());
                c.point += shift.normalize() * 0.9 * tolerance;
            }
            let regions: Vec<ContactRegion> = contacts
                .iter()
                .map(|c| ContactRegion::point(c, eps))
                .collect();
            assert!(exact.admits(&regions), "trial {trial}");
        }
        let near_misses = [
            [
                (
                    [
                        0.014531071505218696,
                        -0.03567423779480394,
                        0.07460959270849794,
                    ],
                    [-0.3827036594741389, 0.9238711539089757, 0.0],
                ),
                (
                    [
                        0.018264956676256987,
                        -0.03412751614106849,
                        0.005359780090743755,
                    ],
                    [-0.3827036594741389, 0.9238711539089757, 0.0],
                ),
                (
                    [
                        0.0035907755192400048,
                        0.07635147853080215,
                        0.0507747906086773,
                    ],
                    [
                        -0.2892924838587015,
                        -0.9572406531563723,
                        0.000436723739851227,
                    ],
                ),
            ],
            [
                (
                    [
                        -0.14634947562632486,
                        -0.0849331974211458,
                        -0.04915050652661677,
                    ],
                    [0.0, -0.37197513864897674, 0.9282426925255456],
                ),
                (
                    [
                        -0.20855426467651778,
                        -0.09512152755403436,
                        -0.05323328093927768,
                    ],
                    [0.0, -0.37197513864897674, 0.9282426925255456],
                ),
                (
                    [
                        -0.16972481766058475,
                        -0.09138216389392703,
                        0.05545825596176121,
                    ],
                    [0.0, -0.3719627277862473, -0.9282476658402186],
                ),
            ],
        ];
        for (m, leaf) in near_misses.iter().enumerate() {
            let regions: Vec<ContactRegion> = leaf
                .iter()
                .map(|&(p, n)| {
                    let contact = Contact {
                        point: Point3::from(p),
                        inward_normal: Vector3::from(n),
                    };
                    ContactRegion::point(&contact, eps)
                })
                .collect();
            assert!(coarse.admits(&regions), "near miss {m}");
            assert!(!exact.admits(&regions), "near miss {m}");
        }
    }

    /// Contacts no joint values reach are refused: a pad turned to face
    /// away, a contact half a metre off.
    #[test]
    fn what_no_joint_values_reach_is_refused() {
        let g = Gripper::builtin("barrett").unwrap();
        let reach = JointReach::new(&g, &JointReachOptions::default()).unwrap();
        let kin = g.forward(&g.mid()).unwrap();
        let tips: Vec<ContactRegion> = kin
            .tip_points
            .iter()
            .zip(&kin.tip_normals)
            .map(|(p, n)| {
                ContactRegion::point(
                    &Contact {
                        point: *p,
                        inward_normal: *n,
                    },
                    0.05,
                )
            })
            .collect();
        assert!(reach.admits(&tips));
        let mut reversed = tips.clone();
        reversed[2].axis = -reversed[2].axis;
        assert!(!reach.admits(&reversed));
        let mut far = tips.clone();
        far[0].centre = Point3::new(0.5, 0.0, 0.0);
        assert!(!reach.admits(&far));
        // a budget too small to finish passes rather than refuses
        assert!(reach.admits_within(&reversed, 1));
        assert!(!reach.admits(&tips[..2]));
        assert!(JointReach::new(
            &g,
            &JointReachOptions {
                resolution: 0.0,
                ..Default::default()
            }
        )
        .is_err());
    }
}
