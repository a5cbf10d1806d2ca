//! Shared numerics below every layer: a deterministic random generator,
//! rotations, and well-spread direction sets on the 2- and 5-spheres.

pub mod directions;
pub mod rng;
pub mod rotation;
