//! The hand's pose as six annealing variables in an approach space: the
//! palm's approach axis (its +z) pointing at an aim point near the object's
//! centroid, in the spirit of GraspIt's ellipsoid and approach search
//! spaces (Miller and Allen 2004): a random pose there faces the object, so
//! that closing the fingers meets it, where most poses of a box around the
//! object face away from it.
//!
//! Variables: the approach direction `a` in spherical angles (polar
//! `theta` in [0, pi], azimuth `phi` in [-pi, pi], circular), the roll about
//! `a` (circular), the standoff `d` of the palm from the aim point, and the
//! aim point's offsets `u`, `v` from the centroid across `a`. The palm sits
//! at `c + u e1 + v e2 - d a`. Every rigid pose within the ranges is
//! reachable, so this is a parametrisation of the 6 extrinsic parameters,
//! not a restriction of them.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Point3, Rotation3, Vector3};

use super::schedule::Variable;

/// The ranges of the six pose variables for an object of centre `centroid`
/// and radius `r_max`, with fingers reaching `reach` from the palm.
pub fn pose_variables(r_max: f64, reach: f64) -> [Variable; 6] {
    let angle = |lower: f64, upper: f64, jump: f64, circular: bool| Variable {
        lower,
        upper,
        jump,
        circular,
    };
    let standoff = r_max + reach;
    [
        angle(0.0, PI, PI / 5.0, false),
        angle(-PI, PI, PI / 2.0, true),
        angle(-PI, PI, PI / 2.0, true),
        // GraspIt's translation jump is 150 of a 250 mm range: 0.6 of it
        angle(0.0, standoff, 0.6 * standoff, false),
        angle(-r_max, r_max, 0.6 * r_max, false),
        angle(-r_max, r_max, 0.6 * r_max, false),
    ]
}

/// The object's pose in the palm frame (`x_palm = R x_object + t`) for the
/// six pose variables `x` around `centroid`.
pub fn object_in_palm(x: &[f64], centroid: &Point3<f64>) -> (Rotation3<f64>, Vector3<f64>) {
    let (theta, phi, roll, d, u, v) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    let a = Vector3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    );
    let (e1, e2) = crate::math::rotation::perpendiculars(&a);
    let palm_x = e1 * roll.cos() + e2 * roll.sin();
    let palm_y = a.cross(&palm_x);
    // the palm's axes in object coordinates are the columns of P
    let palm = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[palm_x, palm_y, a]));
    let origin = centroid.coords + e1 * u + e2 * v - a * d;
    let r = palm.inverse();
    (r, -(r * origin))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_palm_looks_at_the_aim_point() {
        let c = Point3::new(0.1, -0.2, 0.3);
        for (i, x) in [
            [0.3, 1.0, 0.5, 0.2, 0.01, -0.02],
            [0.0, 0.0, 0.0, 0.1, 0.0, 0.0],
            [PI, -2.0, 3.0, 0.05, -0.03, 0.03],
            [1.5, 3.1, -1.0, 0.0, 0.0, 0.02],
        ]
        .iter()
        .enumerate()
        {
            let (r, t) = object_in_palm(x, &c);
            assert!((r.matrix() * r.matrix().transpose() - Matrix3::identity()).norm() < 1e-12);
            assert!((r.matrix().determinant() - 1.0).abs() < 1e-12, "case {i}");
            // the centroid lies at height d on the palm's axis, offset by (u, v) across it
            let seen = r * c.coords + t;
            assert!((seen.z - x[3]).abs() < 1e-12, "case {i}: {seen}");
            let lateral = (seen.x * seen.x + seen.y * seen.y).sqrt();
            let offset = (x[4] * x[4] + x[5] * x[5]).sqrt();
            assert!((lateral - offset).abs() < 1e-12, "case {i}");
        }
    }
}
