//! MGF transforms (`xf`): a stack of transform contexts, each the product
//! of its own arguments and the enclosing ones, and transform arrays
//! (`-a N`), whose body the reader reads N times, each time with the
//! array index in place of the count (`-a N` becomes `-i index`) and the
//! object name `a<index>[.<index>...]` pushed.

use super::words::atoi;
use super::MgError;
use crate::scene::transform::{parse, Transform};
use crate::Vec3;

/// Where the body of an array starts in its file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FilePos {
    pub fid: usize,
    pub lineno: usize,
    pub offset: usize,
}

#[derive(Clone, Debug)]
pub struct XfArray {
    pub start: FilePos,
    /// (current index, count) per dimension.
    pub dims: Vec<(i64, i64)>,
}

/// One transform context.
#[derive(Clone, Debug)]
pub struct XfSpec {
    /// Its own arguments (arrays as `-i index`).
    pub args: Vec<String>,
    /// Positions in `args` of the array indices.
    index_at: Vec<usize>,
    /// The total transform, its scale made positive.
    pub xf: Transform,
    /// Vertex order reversed (the transform mirrors).
    pub rev: bool,
    pub array: Option<XfArray>,
}

/// The stack of transform contexts.
#[derive(Clone, Debug, Default)]
pub struct XfStack {
    pub stack: Vec<XfSpec>,
}

/// What popping an `xf` asks the reader to do.
pub enum Pop {
    /// The context ended.
    Done,
    /// Read the array body again from here, after renaming the instance.
    Repeat(FilePos, String),
}

impl XfStack {
    pub fn current(&self) -> Option<&XfSpec> {
        self.stack.last()
    }

    /// Vertex order is reversed.
    pub fn reversed(&self) -> bool {
        self.current().is_some_and(|s| s.rev)
    }

    /// All transform arguments in effect, innermost first.
    pub fn all_args(&self) -> Vec<String> {
        self.stack.iter().rev().flat_map(|s| s.args.iter().cloned()).collect()
    }

    /// Push `xf args…`; `pos` is the reader's position after the `xf`
    /// line. Gives the array instance name to push as an object, if any.
    pub fn push(&mut self, av: &[&str], pos: FilePos) -> Result<Option<String>, MgError> {
        let mut args = Vec::with_capacity(av.len());
        let mut index_at = Vec::new();
        let mut dims = Vec::new();
        let mut i = 0;
        while i < av.len() {
            if av[i] == "-a" {
                let n = av.get(i + 1).map_or(0, |w| atoi(w));
                index_at.push(args.len() + 1);
                args.push("-i".to_string());
                args.push("0".to_string());
                dims.push((0, n));
                i += 2;
            } else {
                args.push(av[i].to_string());
                i += 1;
            }
        }
        if dims.len() > 8 {
            return Err(MgError::Mem);
        }
        let array = (!dims.is_empty()).then_some(XfArray { start: pos, dims });
        let name = array.as_ref().map(instance_name);
        self.stack.push(XfSpec { args, index_at, xf: Transform::identity(), rev: false, array });
        self.compute()?;
        Ok(name)
    }

    /// `xf` alone: next array instance, or pop the context.
    pub fn pop(&mut self) -> Result<Pop, MgError> {
        let spec = self.stack.last_mut().ok_or(MgError::Cntxt)?;
        if let Some(arr) = &mut spec.array {
            let mut n = arr.dims.len();
            let mut advanced = None;
            while n > 0 {
                n -= 1;
                arr.dims[n].0 += 1;
                if arr.dims[n].0 < arr.dims[n].1 {
                    advanced = Some(n);
                    break;
                }
                arr.dims[n].0 = 0;
                spec.args[spec.index_at[n]] = "0".to_string();
            }
            if let Some(n) = advanced {
                spec.args[spec.index_at[n]] = arr.dims[n].0.to_string();
                let (start, name) = (arr.start, instance_name(arr));
                self.compute()?;
                return Ok(Pop::Repeat(start, name));
            }
        }
        self.stack.pop();
        Ok(Pop::Done)
    }

    /// The top context's total transform from its arguments.
    fn compute(&mut self) -> Result<(), MgError> {
        let prev = self.stack.len().checked_sub(2).map(|k| (self.stack[k].xf, self.stack[k].rev));
        let Some(spec) = self.stack.last_mut() else { return Ok(()) };
        let (mut xf, used) = parse(&spec.args);
        if used != spec.args.len() {
            return Err(MgError::Type);
        }
        let mut rev = xf.scale < 0.0;
        if rev {
            xf.scale = -xf.scale;
        }
        if let Some((p, prev_rev)) = prev {
            xf = xf.then(&p);
            rev ^= prev_rev;
        }
        spec.xf = xf;
        spec.rev = rev;
        Ok(())
    }

    /// A point transformed.
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.current().map_or(p, |s| s.xf.point(p))
    }

    /// A direction rotated (scale removed).
    pub fn rotate(&self, v: Vec3) -> Vec3 {
        match self.current() {
            None => v,
            Some(s) => s.xf.vector(v) / s.xf.scale,
        }
    }

    /// A length scaled.
    pub fn scale(&self, d: f64) -> f64 {
        self.current().map_or(d, |s| d * s.xf.scale)
    }
}

/// `a<i>` for one dimension, `a<i>.<j>` for two, …
fn instance_name(arr: &XfArray) -> String {
    let idx: Vec<String> = arr.dims.iter().map(|d| d.0.to_string()).collect();
    format!("a{}", idx.join("."))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrays_repeat_with_the_index_as_count() {
        let pos = FilePos { fid: 1, lineno: 3, offset: 10 };
        let mut s = XfStack::default();
        assert_eq!(s.push(&["-a", "3", "-t", "1", "0", "0"], pos).unwrap().as_deref(), Some("a0"));
        assert_eq!(s.point(Vec3::ZERO), Vec3::ZERO);
        let Ok(Pop::Repeat(p, name)) = s.pop() else { panic!("no repeat") };
        assert_eq!((p, name.as_str()), (pos, "a1"));
        assert_eq!(s.point(Vec3::ZERO), Vec3::new(1.0, 0.0, 0.0));
        assert!(matches!(s.pop(), Ok(Pop::Repeat(_, _))));
        assert_eq!(s.point(Vec3::ZERO), Vec3::new(2.0, 0.0, 0.0));
        assert!(matches!(s.pop(), Ok(Pop::Done)));
        assert!(matches!(s.pop(), Err(MgError::Cntxt)));
    }

    #[test]
    fn mirrors_reverse_and_nest() {
        let pos = FilePos { fid: 1, lineno: 0, offset: 0 };
        let mut s = XfStack::default();
        s.push(&["-mx", "-s", "2"], pos).unwrap();
        assert!(s.reversed());
        assert_eq!(s.scale(1.0), 2.0);
        s.push(&["-my"], pos).unwrap();
        assert!(!s.reversed());
        assert_eq!(s.all_args(), ["-my", "-mx", "-s", "2"]);
        assert!(matches!(s.push(&["-t", "1"], pos), Err(MgError::Type)));
    }
}
