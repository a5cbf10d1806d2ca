//! The test objects shipped with the crate (from pybullet_data, zlib licence:
//! `objects/LICENSE-pybullet.txt`).

use std::path::PathBuf;

use nalgebra::Point3;

/// The shipped objects' file names.
pub const NAMES: &[&str] = &[
    "bunny.obj",
    "cylinder.obj",
    "duck_vhacd.obj",
    "mug.obj",
    "prism.obj",
    "teddy2_VHACD_CHs.obj",
    "torus.obj",
];

/// The path of a shipped object file.
pub fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("objects")
        .join(name)
}

/// The object built into the binary (`prism.obj`, zlib licence), so that the
/// planner runs with no files: the mesh scaled by `scale`.
pub fn embedded(scale: f64) -> Result<crate::object::Object, crate::error::GraspError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(crate::error::GraspError::input(
            "scale",
            format!("must be a positive number, got {scale}"),
        ));
    }
    let mut mesh =
        crate::object::mesh::Mesh::from_obj(include_str!("../../objects/prism.obj"), "prism.obj")?;
    for v in &mut mesh.vertices {
        *v = Point3::from(v.coords * scale);
    }
    mesh.orient_outward();
    crate::object::Object::from_mesh(mesh, "prism.obj (embedded)")
}
