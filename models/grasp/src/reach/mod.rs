//! Necessary conditions of reach, cheap enough to test before any MICP:
//! the pairwise invariants of fingertip pairs ([`pair`]) and the joint
//! reach of all fingertips at once ([`joint`]), which tests the pairs' and
//! each triple's invariants ([`triple`]) at the same joint values.

pub mod joint;
pub mod pair;
pub mod region;
pub mod triple;
