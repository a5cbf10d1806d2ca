//! Where a finger's contact may be, for the reach tests: a ball of points
//! with a cone of inward normals ([`ContactRegion`]).

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Point3, Vector3};

use crate::error::GraspError;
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

impl ContactRegion {
    /// Whether every coordinate, the radius and the angle are finite and
    /// the axis is not zero: the reach tests pass any other region.
    pub fn is_finite(&self) -> bool {
        self.centre
            .coords
            .iter()
            .chain(self.axis.iter())
            .all(|x| x.is_finite())
            && self.radius.is_finite()
            && self.angle.is_finite()
            && self.axis.norm() > 0.0
    }
}

/// Checks a reach bisection's options: a positive finite resolution, at
/// least one box and a finite slack of at least 0; the error names
/// `test` (`joint_reach`, `pose_reach`).
pub(crate) fn check_bisection(
    test: &str,
    resolution: f64,
    max_boxes: usize,
    position_slack: f64,
) -> Result<(), GraspError> {
    if !(resolution.is_finite() && resolution > 0.0) || max_boxes == 0 {
        return Err(GraspError::input(
            test,
            "needs a positive resolution and at least one box",
        ));
    }
    if !(position_slack.is_finite() && position_slack >= 0.0) {
        return Err(GraspError::input(
            format!("{test}.position_slack"),
            format!("must be at least 0, got {position_slack}"),
        ));
    }
    Ok(())
}

/// The angle whose chord on the unit circle squares to `eps`.
pub(crate) fn chord_angle(eps: f64) -> f64 {
    if eps >= 4.0 {
        PI
    } else {
        2.0 * (eps.max(0.0).sqrt() / 2.0).asin()
    }
}

/// An upper bound on the angle a vector of length `length` turns when its
/// ends move by `moved` together: `asin(moved / length)`, within twice
/// [`ROUGH_ANGLE_ERROR`] above ([`rough_asin_above`]).
pub(crate) fn turn_of_line(moved: f64, length: f64) -> f64 {
    if moved < length {
        rough_asin_above(moved / length)
    } else {
        PI
    }
}

/// How far [`rough_acos`] may be from `acos` (radians): Abramowitz and
/// Stegun bound their polynomial's error by 2e-8; the rest is room for
/// rounding.
pub(crate) const ROUGH_ANGLE_ERROR: f64 = 1e-7;

/// The coefficients `a0..a7` of Abramowitz and Stegun, Handbook of
/// Mathematical Functions, 4.4.46.
const ACOS_POLYNOMIAL: [f64; 8] = [
    1.570_796_305_0,
    -0.214_598_801_6,
    0.088_978_987_4,
    -0.050_174_304_6,
    0.030_891_881_0,
    -0.017_088_125_6,
    0.006_670_090_1,
    -0.001_262_491_1,
];

/// `acos(x)` within [`ROUGH_ANGLE_ERROR`] (`x` clamped to `[-1, 1]`), by
/// the polynomial of Abramowitz and Stegun 4.4.46:
/// `acos(x) = sqrt(1 - x) (a0 + a1 x + ... + a7 x^7)` on `[0, 1]`, and
/// `acos(-x) = pi - acos(x)`. The reach tests compare many angles per box;
/// this is cheaper than `acos`, and each comparison widens by the error.
pub(crate) fn rough_acos(x: f64) -> f64 {
    let x = x.clamp(-1.0, 1.0);
    let a = x.abs();
    let poly = ACOS_POLYNOMIAL
        .iter()
        .rev()
        .fold(0.0, |acc, &c| acc * a + c);
    let r = (1.0 - a).sqrt() * poly;
    if x >= 0.0 {
        r
    } else {
        PI - r
    }
}

/// At least `asin(y)` for `y` in `[0, 1]`, and at most twice
/// [`ROUGH_ANGLE_ERROR`] more (`pi/2 - acos`, the arccosine's error added
/// once to stay above).
pub(crate) fn rough_asin_above(y: f64) -> f64 {
    (FRAC_PI_2 - rough_acos(y) + ROUGH_ANGLE_ERROR).min(PI)
}

/// The angle between two vectors within [`ROUGH_ANGLE_ERROR`] (0 when one
/// is zero).
pub(crate) fn rough_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let n = a.norm() * b.norm();
    if n <= 0.0 {
        return 0.0;
    }
    rough_acos(a.dot(b) / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The polynomial stays within its error over `[-1, 1]`, ends included.
    #[test]
    fn the_rough_arccosine_is_within_its_error() {
        let steps = 2_000_000;
        let mut worst: f64 = 0.0;
        for k in 0..=steps {
            let x = -1.0 + 2.0 * k as f64 / steps as f64;
            worst = worst.max((rough_acos(x) - x.acos()).abs());
            let y = k as f64 / steps as f64;
            let above = rough_asin_above(y) - y.asin();
            assert!(
                (0.0..=2.0 * ROUGH_ANGLE_ERROR).contains(&above),
                "{y}: {above}"
            );
        }
        assert!(worst <= 0.7 * ROUGH_ANGLE_ERROR, "{worst}");
        let (a, b) = (Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0));
        assert!((rough_angle(&a, &b) - PI / 4.0).abs() <= ROUGH_ANGLE_ERROR);
        assert_eq!(rough_angle(&a, &Vector3::zeros()), 0.0);
    }
}
