//! An object's identifier, held inline when short: a scene of a million
//! `polygon t123456` objects then makes no million small allocations (which
//! also pin the pages of the argument lists freed between them).

use std::fmt;
use std::ops::Deref;

/// Names up to this many bytes need no allocation.
const INLINE: usize = 22;

#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    /// The first `len` bytes are the name; the rest are zero.
    Inline { len: u8, bytes: [u8; INLINE] },
    Heap(Box<str>),
}

/// An identifier (object name, modifier name): a `str` to its users.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Name(Repr);

impl Name {
    pub fn as_str(&self) -> &str {
        match &self.0 {
            Repr::Inline { len, bytes } => {
                let b = &bytes[..*len as usize];
                // Inline bytes are only ever copied whole from a `str`
                // (`From<&str>`), so they are UTF-8; the fallback is
                // unreachable.
                std::str::from_utf8(b).unwrap_or_default()
            }
            Repr::Heap(s) => s,
        }
    }
}

impl From<&str> for Name {
    fn from(s: &str) -> Name {
        if s.len() <= INLINE {
            let mut bytes = [0; INLINE];
            bytes[..s.len()].copy_from_slice(s.as_bytes());
            Name(Repr::Inline { len: s.len() as u8, bytes })
        } else {
            Name(Repr::Heap(s.into()))
        }
    }
}

impl From<String> for Name {
    fn from(s: String) -> Name {
        if s.len() <= INLINE { Name::from(s.as_str()) } else { Name(Repr::Heap(s.into_boxed_str())) }
    }
}

impl From<&String> for Name {
    fn from(s: &String) -> Name {
        Name::from(s.as_str())
    }
}

impl Default for Name {
    fn default() -> Name {
        Name::from("")
    }
}

impl Deref for Name {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl AsRef<str> for Name {
    fn as_ref(&self) -> &str {
        self.as_str()
    }
}

impl std::borrow::Borrow<str> for Name {
    fn borrow(&self) -> &str {
        self.as_str()
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

impl PartialEq<str> for Name {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for Name {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<String> for Name {
    fn eq(&self, other: &String) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<Name> for String {
    fn eq(&self, other: &Name) -> bool {
        self == other.as_str()
    }
}

impl PartialEq<Name> for &str {
    fn eq(&self, other: &Name) -> bool {
        *self == other.as_str()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_and_long_names_read_back() {
        for s in ["", "t0", "a-22-byte-long-name-xx", "a-23-byte-long-name-xxx", "ünïcödé-ñame-that-is-long"] {
            let n = Name::from(s);
            assert_eq!(n.as_str(), s);
            assert_eq!(n, Name::from(s.to_string()));
            assert_eq!(format!("{n}"), s);
        }
        assert!(matches!(Name::from("a-22-byte-long-name-xx").0, Repr::Inline { .. }));
        assert!(matches!(Name::from("a-23-byte-long-name-xxx").0, Repr::Heap(_)));
        assert_eq!(size_of::<Name>(), 24);
    }
}
