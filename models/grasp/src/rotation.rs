//! Rotations from rotation vectors (Rodrigues' formula, `R = exp([w]x)`) and back.

use nalgebra::{Rotation3, Vector3};

/// `exp([w]x)`: the rotation by `|w|` about `w / |w|`.
pub fn exp(w: &Vector3<f64>) -> Rotation3<f64> {
    Rotation3::new(*w)
}

/// The rotation vector of `r` (angle in [0, pi]).
pub fn log(r: &Rotation3<f64>) -> Vector3<f64> {
    r.scaled_axis()
}
