//! placeholder
pub use highs;
