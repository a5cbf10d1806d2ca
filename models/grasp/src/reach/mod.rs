//! Necessary conditions of reach, cheap enough to test before any MICP:
//! the pairwise invariants of fingertip pairs ([`pair`]) and, per finger,
//! the contacts its joint ranges can reach ([`joint`]).

pub mod joint;
pub mod pair;
