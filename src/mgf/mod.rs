//! The MGF (Materials and Geometry Format) reader, as Radiance's MGF
//! library reads it: lines of words (a backslash before the newline joins
//! lines), one entity per line, contexts for colours, materials and
//! vertices, object names, transforms with arrays, and includes.
//!
//! A client gets the geometry entities through [`Handler`]; entities it
//! does not take (`fh`, `torus`, `prism`) are expressed in ones it does, as
//! the library does for mgf2rad (faces and cones).

pub mod color;
pub mod context;
mod expand;
pub mod parser;
pub mod words;
pub mod xf;

pub use parser::Reader;

/// The MGF library's error codes, with its messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MgError {
    Unk,
    Argc,
    Type,
    Ill,
    Undef,
    NoFile,
    Incl,
    Mem,
    Seek,
    BadMat,
    Line,
    Cntxt,
}

impl MgError {
    pub fn message(self) -> &'static str {
        match self {
            MgError::Unk => "Unknown entity",
            MgError::Argc => "Wrong number of arguments",
            MgError::Type => "Wrong argument type",
            MgError::Ill => "Illegal argument value",
            MgError::Undef => "Undefined reference",
            MgError::NoFile => "Cannot open input file",
            MgError::Incl => "Error in included file",
            MgError::Mem => "Out of memory",
            MgError::Seek => "Seek failure",
            MgError::BadMat => "Illegal material specification",
            MgError::Line => "Input line too long",
            MgError::Cntxt => "Unmatched context close",
        }
    }
}

/// The entity names of MGF version 2.
pub const ENTITIES: [&str; 29] = [
    "#", "c", "cct", "cone", "cmix", "cspec", "cxy", "cyl", "ed", "f", "i", "ies", "ir", "m", "n", "o", "p", "prism",
    "rd", "ring", "rs", "sides", "sph", "td", "torus", "ts", "v", "xf", "fh",
];

/// The geometry (and comment) entities a client converts; the reader
/// keeps the contexts itself. `entity` gets the entity's words and the
/// reader's state (contexts and transforms).
pub trait Handler {
    fn entity(&mut self, state: &mut parser::State, av: &[&str]) -> Result<(), MgError>;
}
