//! One Radiance primitive as read from a scene, and the scene as a list of them.

use std::sync::Arc;

use super::types::ObjType;

/// Index of an object in its scene (Radiance's `OBJECT`).
pub type ObjIndex = usize;

/// Where an object was defined: the file (or `!command`) and the line where
/// its modifier word starts. Objects read from a frozen octree name the
/// octree with line 0. Eight bytes: every object of a big scene has one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    pub file: SourceId,
    pub line: u32,
}

impl Location {
    pub fn new(file: &str, line: u32) -> Location {
        Location { file: SourceId::of(file), line }
    }
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let file = self.file.name();
        if self.line > 0 {
            write!(f, "{file}:{}", self.line)
        } else {
            write!(f, "{file}")
        }
    }
}

/// A scene input's name (file, `!command`, octree), interned for the
/// process: locations hold its number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SourceId(u32);

/// The names interned so far, and their numbers.
#[derive(Default)]
struct Sources {
    names: Vec<Arc<str>>,
    ids: std::collections::HashMap<Arc<str>, u32>,
}

static SOURCES: std::sync::Mutex<Option<Sources>> = std::sync::Mutex::new(None);

impl SourceId {
    /// The number of `name`, given it on first use.
    pub fn of(name: &str) -> SourceId {
        let mut guard = SOURCES.lock().unwrap_or_else(|e| e.into_inner());
        let s = guard.get_or_insert_with(Sources::default);
        if let Some(&id) = s.ids.get(name) {
            return SourceId(id);
        }
        let id = s.names.len() as u32;
        let name: Arc<str> = Arc::from(name);
        s.names.push(name.clone());
        s.ids.insert(name, id);
        SourceId(id)
    }

    pub fn name(self) -> Arc<str> {
        let guard = SOURCES.lock().unwrap_or_else(|e| e.into_inner());
        guard.as_ref().and_then(|s| s.names.get(self.0 as usize).cloned()).unwrap_or_else(|| Arc::from("?"))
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
    pub name: super::Name,
    /// `None` is `void`.
    pub modifier: Option<ObjIndex>,
    pub sargs: Box<[String]>,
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
