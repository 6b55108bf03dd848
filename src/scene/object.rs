//! One Radiance primitive as read from a scene, and the scene as a list of them.

use std::sync::Arc;

use super::types::ObjType;

/// Index of an object in its scene (Radiance's `OBJECT`).
pub type ObjIndex = usize;

/// Where an object was defined: the file (or `!command`) and the line where
/// its modifier word starts. Objects read from a frozen octree name the
/// octree with line 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Location {
    pub file: Arc<str>,
    pub line: u32,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}", self.file, self.line)
        } else {
            write!(f, "{}", self.file)
        }
    }
}

/// A primitive: `modifier type identifier`, string and real arguments.
///
/// `alias` objects keep Radiance's stored form (octree-file.md §4): a pure
/// synonym has `modifier` = the target and no strings; an alias with a new
/// modifier has that modifier and one string, the target's name.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub otype: ObjType,
    pub name: String,
    /// `None` is `void`.
    pub modifier: Option<ObjIndex>,
    pub sargs: Vec<String>,
    pub rargs: Vec<f64>,
    pub loc: Location,
}

impl Object {
    /// `type "name"` as Radiance's messages print it.
    pub fn describe(&self) -> String {
        format!("{} \"{}\"", self.otype.name(), self.name)
    }

    /// A user error about this object, in one line naming where it was
    /// defined: `file.rad:12: bad number of arguments for plastic "red"`.
    pub fn error(&self, what: impl std::fmt::Display) -> crate::Error {
        crate::Error::user(format!("{}: {what} for {}", self.loc, self.describe()))
    }
}

/// All objects of a scene, in input order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    pub objects: Vec<Object>,
}

impl Scene {
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// The name of a modifier slot as rtrace's `-om` prints it.
    pub fn modifier_name(&self, m: Option<ObjIndex>) -> &str {
        match m {
            Some(i) => &self.objects[i].name,
            None => "void",
        }
    }
}
