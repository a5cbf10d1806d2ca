//! The KD-tree over an object's surface samples (Section IV-B of Liu et
//! al.) and each node's bounding volumes (Appendix A): the minimal bounding
//! sphere, the normal cone and the widened normal threshold eps'.

pub mod bounds;
pub mod kdtree;
pub mod node_bounds;
