//! Necessary conditions of reach, cheap enough to test before any MICP:
//! the pairwise invariants of fingertip pairs ([`pair`]), the joint reach
//! of all fingertips at once ([`joint`]), which tests the pairs' and each
//! triple's invariants ([`triple`]) at the same joint values, and the pose
//! reach ([`pose`]), which bisects the object's pose for a gripper whose
//! fingers have dofs of their own; [`tips`] picks the one of the last two
//! that fits a gripper.

mod chain;
pub mod joint;
pub mod pair;
pub mod pose;
pub mod region;
pub mod tips;
pub mod triple;
