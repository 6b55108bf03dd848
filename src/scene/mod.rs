//! The Radiance scene language: object types, objects, and the reader.

pub mod layout;
pub mod modifiers;
pub mod name;
pub mod object;
pub mod reader;
pub mod transform;
pub mod types;
pub mod words;

pub use name::Name;
pub use object::{Location, ObjIndex, Object, Scene};
pub use types::{Class, ObjType};
pub use reader::{read_scene, SceneReader};
