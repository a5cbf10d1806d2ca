//! What a run shows its user: progress on stderr, figures (SVG and PNG)
//! and scenes of a grasp (glTF and a rendered picture).

pub mod plots;
pub mod progress;
pub mod scene;
