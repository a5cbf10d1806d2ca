//! The reach test of all fingertips that fits a gripper: the joint reach
//! ([`crate::reach::joint`]) where the fingertips depend on few dofs (the
//! Barrett hand's four), otherwise the pose reach ([`crate::reach::pose`])
//! where no dof moves two fingers (the 3-finger gripper's nine dofs, three
//! per finger).

use std::time::Instant;

use crate::error::GraspError;
use crate::hand::gripper::Gripper;
use crate::reach::joint::{JointReach, JointReachOptions};
use crate::reach::pose::{PoseReach, PoseReachOptions, PoseVerdict};
use crate::reach::region::ContactRegion;

/// One of the two bisections of reach (module doc).
///
/// ```
/// use mixcone_grasp::reach::joint::JointReachOptions;
/// use mixcone_grasp::reach::pose::PoseReachOptions;
/// use mixcone_grasp::reach::tips::TipReach;
/// use mixcone_grasp::Gripper;
/// let joint = JointReachOptions::default();
/// let pose = PoseReachOptions::default();
/// let barrett = Gripper::builtin("barrett").unwrap();
/// let three = Gripper::builtin("three-finger").unwrap();
/// let of = |g: &Gripper| TipReach::of(g, &joint, &pose).unwrap().unwrap();
/// assert!(matches!(of(&barrett), TipReach::Joint(_)));
/// assert!(matches!(of(&three), TipReach::Pose(_)));
/// ```
#[derive(Clone, Debug)]
pub enum TipReach {
    /// Bisecting the fingers' joint box.
    Joint(JointReach),
    /// Bisecting the object's pose, each finger's joints on their own.
    Pose(PoseReach),
}

impl TipReach {
    /// The test that can refuse something for `gripper`, the joint reach
    /// first; `None` when neither can.
    pub fn of(
        gripper: &Gripper,
        joint: &JointReachOptions,
        pose: &PoseReachOptions,
    ) -> Result<Option<TipReach>, GraspError> {
        let by_joints = JointReach::new(gripper, joint)?;
        if by_joints.refuses_anything() {
            return Ok(Some(TipReach::Joint(by_joints)));
        }
        let by_pose = PoseReach::new(gripper, pose)?;
        Ok(by_pose
            .refuses_anything()
            .then_some(TipReach::Pose(by_pose)))
    }

    /// Whether some configuration may put every fingertip in its region
    /// (finger order); `false` is a proof that none does.
    pub fn admits(&self, regions: &[ContactRegion]) -> bool {
        self.admits_within(regions, self.max_boxes(), None)
    }

    /// [`TipReach::admits`] within at most `max_boxes` boxes, and (the pose
    /// reach) until `deadline`: past either it passes.
    pub fn admits_within(
        &self,
        regions: &[ContactRegion],
        max_boxes: usize,
        deadline: Option<Instant>,
    ) -> bool {
        self.search(regions, max_boxes, deadline).admits()
    }

    /// The test's verdict within at most `max_boxes` boxes and (the pose
    /// reach) until `deadline`: the joint reach refuses or settles nothing,
    /// the pose reach may also pass with a configuration near one that
    /// reaches the regions ([`PoseReach::search`]).
    pub fn search(
        &self,
        regions: &[ContactRegion],
        max_boxes: usize,
        deadline: Option<Instant>,
    ) -> PoseVerdict {
        match self {
            TipReach::Joint(reach) if reach.admits_within(regions, max_boxes) => {
                PoseVerdict::Unsettled
            }
            TipReach::Joint(_) => PoseVerdict::Refused,
            TipReach::Pose(reach) => reach.search(regions, max_boxes, deadline),
        }
    }

    /// The box budget of [`TipReach::admits`].
    pub fn max_boxes(&self) -> usize {
        match self {
            TipReach::Joint(reach) => reach.max_boxes(),
            TipReach::Pose(reach) => reach.max_boxes(),
        }
    }
}
