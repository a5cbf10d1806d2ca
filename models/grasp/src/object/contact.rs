//! A contact: a point on an object's surface and the inward normal there.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// A contact: a point on the object and the unit normal pointing into it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// The contact point.
    pub point: Point3<f64>,
    /// The unit normal pointing into the object.
    pub inward_normal: Vector3<f64>,
}
