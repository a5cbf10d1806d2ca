//! The hand: a gripper's links, joints and fingertips with forward
//! kinematics (built in, from a gripper file or from a URDF), its collision
//! shapes, a configuration of hand and object, and cyclic symmetry.

pub mod collision;
pub mod configuration;
pub mod gripper;
pub(crate) mod symmetry;
pub mod urdf;
