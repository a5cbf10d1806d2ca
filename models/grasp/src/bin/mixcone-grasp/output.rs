//! JSON shapes of the command's answers (the keys are a contract).

use nalgebra::{Point3, Vector3};
use serde_json::{json, Value};

pub fn point(p: &Point3<f64>) -> Value {
    json!([p.x, p.y, p.z])
}

pub fn vector(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

pub fn points(ps: &[Point3<f64>]) -> Value {
    Value::Array(ps.iter().map(point).collect())
}

pub fn vectors(vs: &[Vector3<f64>]) -> Value {
    Value::Array(vs.iter().map(vector).collect())
}

/// Reads a `[x, y, z]` array.
pub fn read_triple(v: &Value) -> Option<[f64; 3]> {
    let a = v.as_array()?;
    if a.len() != 3 {
        return None;
    }
    let x: Vec<f64> = a.iter().map(|c| c.as_f64()).collect::<Option<_>>()?;
    Some([x[0], x[1], x[2]])
}
