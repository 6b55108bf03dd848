//! Acceleration structures for ray queries over the scene's surfaces.

pub mod boxtree;
pub mod bvh;
mod wide_walk;

pub use bvh::{Bvh, Hit};
