//! Radiance file formats: portable binary primitives, information headers,
//! C-style number formatting, and octree files.

pub mod cformat;
pub mod header;
pub mod octree;
pub mod portable;
