//! Radiance file formats: portable binary primitives, information headers,
//! C-style number formatting, and octree files.

pub mod ambient_color;
pub mod ambient_file;
pub mod cformat;
pub mod dircode;
pub mod header;
pub mod octree;
pub mod picture;
pub mod portable;
