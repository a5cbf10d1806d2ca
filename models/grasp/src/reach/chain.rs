//! A fingertip's forward kinematics as a chain of fixed transforms and
//! joint motions, and how far the tip can move and turn within a box of
//! joint values: the bound both reach bisections ([`crate::reach::joint`],
//! [`crate::reach::pose`]) test boxes by.

use nalgebra::{Isometry3, Point3, Unit, Vector3};

use crate::hand::gripper::{joint_motion, Gripper, JointKind};
use crate::reach::pair::pivots;

/// Most joints of one chain whose lever arms at a box's centre
/// [`TipChain::tip_within`] uses; a longer chain's tips move by the global
/// bounds alone.
const MOST_TURNS: usize = 16;

/// One joint of a finger's chain: a turn about or a slide along `axis` by
/// `offset + multiplier * q[dof]` (`dof` indexes the box), between fixed
/// transforms.
#[derive(Clone, Debug)]
struct Turn {
    kind: JointKind,
    axis: Unit<Vector3<f64>>,
    dof: usize,
    multiplier: f64,
    offset: f64,
    /// How far the joint's pivot can be from the tip's contact point
    /// ([`crate::reach::pair::pivots`]).
    pivot: f64,
}

/// A fingertip's pose as `fixed[0] * R_0 * fixed[1] * ... * R_n-1 * fixed[n]`,
/// the fixed parts (joint origins, transforms after the joints, fixed
/// joints) multiplied out once: the forward kinematics of
/// [`Gripper::forward`] for one tip, with no allocation.
#[derive(Clone, Debug)]
pub(crate) struct TipChain {
    fixed: Vec<Isometry3<f64>>,
    turns: Vec<Turn>,
    point: Point3<f64>,
    normal: Vector3<f64>,
}

impl TipChain {
    /// Finger `f`'s chain, its dofs indexed into `dofs`.
    pub(crate) fn new(gripper: &Gripper, f: usize, dofs: &[usize]) -> TipChain {
        let mut fixed = vec![Isometry3::identity()];
        let mut turns = Vec::new();
        let axes = gripper.axes();
        for (l, pivot) in pivots(gripper, f).into_iter().rev() {
            let joint = &gripper.links[l].joint;
            let last = fixed.last_mut().expect("one fixed part");
            *last *= joint.origin.isometry();
            match gripper.link_dofs()[l] {
                Some(d) => {
                    turns.push(Turn {
                        kind: joint.kind,
                        axis: axes[l],
                        dof: dofs.binary_search(&d).expect("a finger's dof"),
                        multiplier: joint.multiplier,
                        offset: joint.offset,
                        pivot,
                    });
                    fixed.push(joint.after.isometry());
                }
                None => {
                    *last *= joint_motion(joint.kind, &axes[l], joint.offset);
                    *last *= joint.after.isometry();
                }
            }
        }
        let tip = &gripper.fingertips[f];
        TipChain {
            fixed,
            turns,
            point: Point3::from(tip.point),
            normal: Vector3::from(tip.normal),
        }
    }

    /// The tip at the centre `q` of a box of half widths `half` (box dofs),
    /// and how far it can move and turn within the box.
    ///
    /// A revolute joint turning by `dq` moves the tip by at most its lever
    /// arm (the distance to the joint's axis) times `dq`, and turns the
    /// normal by at most `dq`. The lever arm does not change with the joint
    /// itself or the joints before it (they move the tip and the axis
    /// together), only with the joints after it, each of which moves the
    /// tip by at most its pivot distance per radian. So along the segment
    /// from the centre to any point of the box the tip moves by at most
    /// `sum_j |m_j| h_j (lever_j(centre) + sum_{k after j} |m_k| h_k pivot_k)`,
    /// each lever also at most its pivot distance (`m` the joint's
    /// multiplier, `h` its dof's half width; a slide moves the tip by
    /// `|m| h` and turns nothing).
    pub(crate) fn tip_within(&self, q: &[f64], half: &[f64]) -> TipInBox {
        let mut pose = self.fixed[0];
        let mut axes = [(Point3::origin(), Vector3::zeros()); MOST_TURNS];
        for (t, (turn, after)) in self.turns.iter().zip(&self.fixed[1..]).enumerate() {
            if let Some(slot) = axes.get_mut(t) {
                *slot = (
                    Point3::from(pose.translation.vector),
                    pose.rotation * turn.axis.into_inner(),
                );
            }
            let angle = turn.offset + turn.multiplier * q[turn.dof];
            pose *= joint_motion(turn.kind, &turn.axis, angle);
            pose *= after;
        }
        let point = pose * self.point;
        let centred = self.turns.len() <= MOST_TURNS;
        let (mut moves, mut turns, mut after) = (0.0, 0.0, 0.0);
        for (t, turn) in self.turns.iter().enumerate().rev() {
            let step = turn.multiplier.abs() * half[turn.dof];
            match turn.kind {
                JointKind::Revolute => {
                    let lever = if centred {
                        let (origin, axis) = axes[t];
                        (point - origin).cross(&axis).norm() + after
                    } else {
                        turn.pivot
                    };
                    moves += step * lever.min(turn.pivot);
                    turns += step;
                    after += step * turn.pivot;
                }
                JointKind::Prismatic => {
                    moves += step;
                    after += step;
                }
            }
        }
        TipInBox {
            point,
            normal: (pose * self.normal).normalize(),
            moves,
            turns,
        }
    }
}

/// A fingertip at a box's centre, with how far it moves and turns within
/// the box.
#[derive(Clone, Copy)]
pub(crate) struct TipInBox {
    pub(crate) point: Point3<f64>,
    pub(crate) normal: Vector3<f64>,
    pub(crate) moves: f64,
    pub(crate) turns: f64,
}
