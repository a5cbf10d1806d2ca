//! The one acceptance rule of a reported grasp: an exact configuration of
//! the hand, checked by forward kinematics and collision queries alone,
//! whatever solve produced it.
//!
//! A configuration (joint values, the object's pose in the palm frame) is a
//! grasp of contacts `(p_i, n_i)` when
//! - every joint value is within its limits;
//! - every fingertip is on its contact: `||tip_i - (R p_i + t)|| <= tol`;
//! - every fingertip normal is within the threshold of the contact's:
//!   `||n_tip_i - R n_i||^2 <= eps` (the row of Eq. 8 of Liu et al. at a leaf);
//! - no link but the fingertip links penetrates the object, and no two
//!   fingers' links penetrate each other, deeper than `tol` (parry's contact
//!   queries, as in [`crate::hand::collision::detect`]; the fingertip links touch
//!   the object by design).

use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::collision::detect;
use crate::hand::gripper::Gripper;
use crate::ik::model::IkAnswer;
use crate::object::contact::Contact;
use crate::object::Object;

/// The tolerances of [`GraspCheck::of`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Acceptance {
    /// Normal threshold eps (squared chord).
    pub eps: f64,
    /// Largest fingertip distance from its contact, and largest penetration
    /// depth (object units).
    pub tolerance: f64,
}

impl Default for Acceptance {
    fn default() -> Self {
        Acceptance {
            eps: 0.05,
            tolerance: crate::ik::local::LocalOptions::default().tolerance,
        }
    }
}

/// The residuals of a configuration against its contacts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspCheck {
    /// Largest fingertip distance from its contact.
    pub position_residual: f64,
    /// Largest `||n_tip - R n||^2`.
    pub normal_residual: f64,
    /// Largest distance of a joint value outside its limits (0 within).
    pub joint_excess: f64,
    /// Deepest penetration between the links and the object or between
    /// fingers (0 without).
    pub penetration: f64,
    /// Every residual within [`Acceptance`].
    pub accepted: bool,
}

impl GraspCheck {
    /// Checks `answer` against `contacts` (object coordinates, finger
    /// order) by exact forward kinematics and collision queries.
    ///
    /// ```
    /// use mixcone_grasp::ik::verify::{Acceptance, GraspCheck};
    /// use mixcone_grasp::{Contact, Gripper, IkAnswer};
    /// use nalgebra::{Rotation3, Vector3};
    /// let hand = Gripper::builtin("three-finger").unwrap();
    /// let joints = hand.mid();
    /// let kin = hand.forward(&joints).unwrap();
    /// let contacts: Vec<Contact> = kin.tip_points.iter().zip(&kin.tip_normals)
    ///     .map(|(p, n)| Contact { point: *p, inward_normal: *n }).collect();
    /// let answer = IkAnswer { joints, rotation: Rotation3::identity(), translation: Vector3::zeros(),
    ///     position_residual: 0.0, normal_residual: 0.0 };
    /// let check = GraspCheck::of(&hand, None, &contacts, &answer, &Acceptance::default()).unwrap();
    /// // the fingertips are on their contacts; whether the fingers touch
    /// // each other at mid-range is for `penetration` to say
    /// assert!(check.position_residual < 1e-12 && check.normal_residual < 1e-12);
    /// assert_eq!(check.joint_excess, 0.0);
    /// ```
    pub fn of(
        gripper: &Gripper,
        object: Option<&Object>,
        contacts: &[Contact],
        answer: &IkAnswer,
        acceptance: &Acceptance,
    ) -> Result<GraspCheck, GraspError> {
        if contacts.len() != gripper.fingertips.len() {
            return Err(GraspError::input(
                "contacts",
                format!(
                    "gripper {} has {} fingers, got {} contacts",
                    gripper.name,
                    gripper.fingertips.len(),
                    contacts.len()
                ),
            ));
        }
        let joint_excess = gripper
            .limits()
            .iter()
            .zip(&answer.joints)
            .map(|(&(lower, upper), &q)| (lower - q).max(q - upper).max(0.0))
            .fold(0.0, f64::max);
        if joint_excess > 0.0 {
            // forward kinematics refuses values outside the limits; the
            // excess alone already rejects the configuration
            return Ok(GraspCheck {
                position_residual: f64::INFINITY,
                normal_residual: f64::INFINITY,
                joint_excess,
                penetration: 0.0,
                accepted: false,
            });
        }
        let kin = gripper.forward(&answer.joints)?;
        let (r, t) = (&answer.rotation, &answer.translation);
        let mut position_residual: f64 = 0.0;
        let mut normal_residual: f64 = 0.0;
        for (f, c) in contacts.iter().enumerate() {
            let target = r * c.point.coords + t;
            position_residual = position_residual.max((kin.tip_points[f].coords - target).norm());
            let normal = r * c.inward_normal.normalize();
            normal_residual = normal_residual.max((kin.tip_normals[f] - normal).norm_squared());
        }
        let penetration = detect(gripper, object, &kin, r, t)
            .iter()
            .map(|h| h.depth)
            .fold(0.0, f64::max);
        let finite = position_residual.is_finite() && normal_residual.is_finite();
        Ok(GraspCheck {
            position_residual,
            normal_residual,
            joint_excess,
            penetration,
            accepted: finite
                && position_residual <= acceptance.tolerance
                && normal_residual <= acceptance.eps
                && penetration <= acceptance.tolerance,
        })
    }
}
