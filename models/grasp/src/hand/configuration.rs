//! A configuration of the hand and the object it holds.

use nalgebra::{Rotation3, Vector3};

/// A configuration of hand and object: the independent joint values and the
/// object's pose in the palm frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// Independent joint values.
    pub joints: Vec<f64>,
    /// The object's rotation.
    pub rotation: Rotation3<f64>,
    /// The object's translation.
    pub translation: Vector3<f64>,
}
