//! Where a finger's contact may be, for the reach tests: a ball of points
//! with a cone of inward normals ([`ContactRegion`]).

use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};

use crate::object::contact::Contact;

/// Where a finger's contact may be: a ball of points and a cone of inward
/// normals around which the fingertip's normal must lie.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRegion {
    /// The ball's centre (object coordinates).
    pub centre: Point3<f64>,
    /// The ball's radius (0: a point).
    pub radius: f64,
    /// The cone's unit axis.
    pub axis: Vector3<f64>,
    /// The most angle between the fingertip's normal and the axis (radians;
    /// the normal threshold's `theta` for a point contact).
    pub angle: f64,
}

impl ContactRegion {
    /// A point contact at normal threshold `eps` (squared chord).
    pub fn point(contact: &Contact, eps: f64) -> ContactRegion {
        ContactRegion {
            centre: contact.point,
            radius: 0.0,
            axis: contact.inward_normal,
            angle: chord_angle(eps),
        }
    }

    /// A ball of squared radius `radius2` with the normal cone whose chord
    /// bound is `eps_prime` (a KD-tree node's, [`crate::tree::bounds::eps_prime`]).
    pub fn ball(centre: Point3<f64>, radius2: f64, axis: Vector3<f64>, eps_prime: f64) -> Self {
        ContactRegion {
            centre,
            radius: radius2.max(0.0).sqrt(),
            axis,
            angle: chord_angle(eps_prime),
        }
    }
}

/// The angle whose chord on the unit circle squares to `eps`.
pub(crate) fn chord_angle(eps: f64) -> f64 {
    if eps >= 4.0 {
        PI
    } else {
        2.0 * (eps.max(0.0).sqrt() / 2.0).asin()
    }
}

/// The angle a vector of length `length` turns at most when its ends move
/// by `moved` together.
pub(crate) fn turn_of_line(moved: f64, length: f64) -> f64 {
    if moved < length {
        (moved / length).asin()
    } else {
        PI
    }
}
