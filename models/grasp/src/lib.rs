//! # mixcone-grasp
//!
//! The globally optimal grasp planner of "New Formulation of Mixed-Integer
//! Conic Programming for Globally Optimal Grasp Planning", written as models on
//! the mixcone DSL. This crate is the skeleton of that work: the objects and
//! surface samples, the KD-tree with bounding spheres and normal cones, the Q1
//! metric, the gripper IK as a mixed-integer conic model, the lazy collision
//! constraints and the two-level branch-and-bound arrive with their issues.
//!
//! It depends on `mixcone` only; the solvers stay behind the DSL.

#![warn(missing_docs)]

pub use mixcone;
