//! Rotations from rotation vectors (Rodrigues' formula, `R = exp([w]x)`) and back.

use nalgebra::{Rotation3, Vector3};

/// `exp([w]x)`: the rotation by `|w|` about `w / |w|`.
pub fn exp(w: &Vector3<f64>) -> Rotation3<f64> {
    Rotation3::new(*w)
}

/// Two unit vectors `(u, w)` that complete the unit `axis` to a
/// right-handed orthonormal frame: `u = axis x h / |axis x h|` with `h` the
/// x axis (the y axis when `axis` is within 26 degrees of x), `w = axis x u`.
pub fn perpendiculars(axis: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let u = axis.cross(&helper).normalize();
    (u, axis.cross(&u))
}

/// The rotation vector of `r` (angle in [0, pi]).
pub fn log(r: &Rotation3<f64>) -> Vector3<f64> {
    r.scaled_axis()
}
