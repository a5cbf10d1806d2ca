//! JSON shapes of the command's answers (the keys are a contract).

use mixcone_grasp::{Contact, Grasp, GraspCheck, GraspError, Gripper, Object};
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

/// A grasp's palm pose in object coordinates: `{"rotation", "translation"}`.
pub fn gripper_pose(g: &Grasp) -> Value {
    let (rot, t) = g.gripper_pose();
    let m = rot.matrix();
    json!({
        "rotation": (0..3).map(|i| json!([m[(i, 0)], m[(i, 1)], m[(i, 2)]])).collect::<Vec<_>>(),
        "translation": vector(&t),
    })
}

/// A grasp's residuals by exact forward kinematics and collision queries.
pub fn residuals(c: &GraspCheck) -> Value {
    json!({
        "position": c.position_residual,
        "normal": c.normal_residual,
        "joint_excess": c.joint_excess,
        "penetration": c.penetration,
    })
}

/// Contacts as `{"points", "inward_normals"}`.
pub fn contacts(cs: &[Contact]) -> Value {
    json!({
        "points": cs.iter().map(|c| point(&c.point)).collect::<Vec<_>>(),
        "inward_normals": cs.iter().map(|c| vector(&c.inward_normal)).collect::<Vec<_>>(),
    })
}

/// Writes `(file name, text)` pairs into `dir`, creating it.
pub fn write_files(dir: &str, files: &[(&str, String)]) -> Result<(), GraspError> {
    let dir = std::path::PathBuf::from(dir);
    let io = |path: &std::path::Path, e: std::io::Error| GraspError::Io {
        path: path.display().to_string(),
        source: e,
    };
    std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e))?;
    for (name, text) in files {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| io(&path, e))?;
    }
    Ok(())
}

/// The object (a mesh file, or the embedded prism when `None`) scaled by
/// `scale`, its name for the result, and the gripper (built-in name or file).
pub fn load_scene(
    object: Option<&str>,
    scale: f64,
    gripper: &HandSource,
) -> Result<(Object, String, Gripper), GraspError> {
    let (object, name) = match object {
        Some(path) => (Object::load(path, scale)?, path.to_string()),
        None => (
            mixcone_grasp::object::catalogue::embedded(scale)?,
            "prism.obj (embedded)".to_string(),
        ),
    };
    Ok((object, name, gripper.load()?))
}

/// Where a gripper comes from: a built-in name, a gripper file, or a URDF
/// file with its fingertip file and `package://` search folders.
#[derive(Clone, Debug, Default)]
pub struct HandSource {
    pub gripper: String,
    pub fingertips: Option<std::path::PathBuf>,
    pub package_path: Vec<std::path::PathBuf>,
}

impl HandSource {
    /// The gripper.
    pub fn load(&self) -> Result<Gripper, GraspError> {
        let packages = mixcone_grasp::PackagePath::with_environment(&self.package_path);
        Gripper::from_source(&self.gripper, self.fingertips.as_deref(), &packages)
    }
}
