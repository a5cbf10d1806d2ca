//! The test objects shipped with the crate (from pybullet_data, zlib licence:
//! `objects/LICENSE-pybullet.txt`).

use std::path::PathBuf;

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
