//! Acceleration structures for ray queries over the scene's surfaces.

pub mod boxtree;
pub mod bvh;

pub use bvh::{Bvh, Hit};
