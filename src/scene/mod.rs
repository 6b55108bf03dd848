//! The Radiance scene language: object types, objects, and the reader.

pub mod object;
pub mod types;

pub use object::{Location, ObjIndex, Object, Scene};
pub use types::{Class, ObjType};
