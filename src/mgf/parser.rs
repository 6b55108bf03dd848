//! Reading MGF files: lines (joined at a backslash before the newline, at
//! most 64000 bytes), words, dispatch of each entity, includes (`i`) and
//! the re-reading of transform-array bodies.
//!
//! Messages go to [`State::messages`] in the library's words: the first
//! unknown entity of a file, and the error that stops a file
//! (`file: line: message:` and the offending line).

use super::context::Context;
use super::xf::{FilePos, Pop, XfStack};
use super::{Handler, MgError};

/// The longest line the library reads.
const MAX_LINE: usize = 64000;
/// The most words on a line.
const MAX_ARGS: usize = MAX_LINE / 4 - 1;
/// Open files at once (the C library is bounded by the process's file
/// descriptors; this keeps a file that includes itself from recursing
/// without end).
const MAX_OPEN: usize = 256;

/// What the handlers see: contexts, transforms and the file being read.
#[derive(Debug, Default)]
pub struct State {
    pub ctx: Context,
    pub xf: XfStack,
    /// Unknown entities since the count was last reset.
    pub unknown: u32,
    /// Text for standard error.
    pub messages: String,
    /// The name of the file being read (`<stdin>` for standard input).
    pub file: String,
}

struct FileCtx {
    name: String,
    data: Vec<u8>,
    pos: usize,
    lineno: usize,
    fid: usize,
    stdin: bool,
    line: Vec<u8>,
}

/// The reader: the state and the stack of open files.
#[derive(Default)]
pub struct Reader {
    pub state: State,
    files: Vec<FileCtx>,
    nfids: usize,
}

impl Reader {
    pub fn new() -> Reader {
        Reader::default()
    }

    /// Open `name` (relative to the directory of the file being read), or
    /// standard input's contents `stdin`.
    fn open(&mut self, name: Option<&str>, stdin: Option<Vec<u8>>) -> Result<(), MgError> {
        if self.files.len() >= MAX_OPEN {
            return Err(MgError::NoFile);
        }
        self.nfids += 1;
        let (name, data, is_stdin) = match name {
            None => ("<stdin>".to_string(), stdin.unwrap_or_default(), true),
            Some(f) => {
                let path = match self.files.last() {
                    Some(cur) if !f.starts_with('/') => match cur.name.rfind('/') {
                        Some(k) => format!("{}{f}", &cur.name[..=k]),
                        None => f.to_string(),
                    },
                    _ => f.to_string(),
                };
                let data = std::fs::read(&path).map_err(|_| MgError::NoFile)?;
                (path, data, false)
            }
        };
        self.files.push(FileCtx { name, data, pos: 0, lineno: 0, fid: self.nfids, stdin: is_stdin, line: Vec::new() });
        self.sync_name();
        Ok(())
    }

    fn close(&mut self) {
        self.files.pop();
        self.sync_name();
    }

    fn sync_name(&mut self) {
        self.state.file = self.files.last().map(|f| f.name.clone()).unwrap_or_default();
    }

    /// Read the next line (joining continued ones); its length, 0 at the
    /// end of the file, `MAX_LINE - 1` or more when too long.
    fn read(&mut self) -> usize {
        let Some(f) = self.files.last_mut() else { return 0 };
        f.line.clear();
        loop {
            let room = MAX_LINE - 1 - f.line.len();
            let rest = &f.data[f.pos..];
            if rest.is_empty() {
                return f.line.len();
            }
            let mut take = rest.iter().position(|&b| b == b'\n').map_or(rest.len(), |k| k + 1);
            take = take.min(room);
            let chunk = &rest[..take];
            f.pos += take;
            // C strings end at a NUL byte.
            let chunk = chunk.iter().position(|&b| b == 0).map_or(chunk, |k| &chunk[..k]);
            f.line.extend_from_slice(chunk);
            let len = f.line.len();
            if len >= MAX_LINE - 1 {
                return len;
            }
            f.lineno += 1;
            if !(len > 1 && f.line[len - 2] == b'\\') {
                return len;
            }
        }
    }

    /// The reader's position in the current file.
    fn position(&self) -> FilePos {
        self.files.last().map_or(FilePos { fid: 0, lineno: 0, offset: 0 }, |f| FilePos {
            fid: f.fid,
            lineno: f.lineno,
            offset: f.pos,
        })
    }

    fn goto(&mut self, pos: FilePos) -> Result<(), MgError> {
        let f = self.files.last_mut().ok_or(MgError::Seek)?;
        if pos.fid != f.fid {
            return Err(MgError::Seek);
        }
        if pos.lineno == f.lineno {
            return Ok(());
        }
        if f.stdin {
            return Err(MgError::Seek);
        }
        f.pos = pos.offset;
        f.lineno = pos.lineno;
        Ok(())
    }

    /// Break the current line into words and handle its entity.
    fn parse(&mut self, h: &mut dyn Handler) -> Result<(), MgError> {
        let Some(f) = self.files.last() else { return Ok(()) };
        let mut text = Vec::with_capacity(f.line.len());
        for (k, &b) in f.line.iter().enumerate() {
            if !(b == b'\\' && f.line.get(k + 1) == Some(&b'\n')) {
                text.push(b);
            }
        }
        let text = String::from_utf8_lossy(&text).into_owned();
        let words: Vec<&str> = text.split(|c: char| c.is_ascii_whitespace() || c == '\x0b').filter(|w| !w.is_empty()).collect();
        if words.is_empty() {
            return Ok(());
        }
        if words.len() > MAX_ARGS {
            return Err(MgError::Argc);
        }
        self.handle(h, &words)
    }

    /// Read every line of the open file, reporting the error that stops it.
    fn read_all(&mut self, h: &mut dyn Handler) -> Result<(), MgError> {
        loop {
            let n = self.read();
            if n == 0 {
                return Ok(());
            }
            let (name, lineno) = self.files.last().map_or((String::new(), 0), |f| (f.name.clone(), f.lineno));
            if n >= MAX_LINE - 1 {
                self.state.messages.push_str(&format!("{name}: {lineno}: {}\n", MgError::Line.message()));
                return Err(MgError::Line);
            }
            if let Err(e) = self.parse(h) {
                let line = self.files.last().map(|f| String::from_utf8_lossy(&f.line).into_owned()).unwrap_or_default();
                self.state.messages.push_str(&format!("{name}: {lineno}: {}:\n{line}", e.message()));
                return Err(e);
            }
        }
    }

    /// Load a file (`None`: standard input, whose bytes are `stdin`).
    pub fn load(&mut self, name: Option<&str>, stdin: Option<Vec<u8>>, h: &mut dyn Handler) -> Result<(), MgError> {
        if let Err(e) = self.open(name, stdin) {
            self.state.messages.push_str(&format!("{}: {}\n", name.unwrap_or("(null)"), e.message()));
            return Err(e);
        }
        let r = self.read_all(h);
        self.close();
        r
    }

    /// Handle one entity (`av[0]` is its name).
    pub fn handle(&mut self, h: &mut dyn Handler, av: &[&str]) -> Result<(), MgError> {
        let st = &mut self.state;
        match av[0] {
            "#" | "f" | "sph" | "cyl" | "cone" | "ring" | "ies" => h.entity(st, av),
            "c" | "cxy" | "cmix" => st.ctx.color(av),
            "cspec" | "cct" => {
                st.ctx.color(av)?;
                h.entity(st, av)
            }
            "m" | "ir" | "rd" | "td" | "ed" | "rs" | "ts" | "sides" => st.ctx.material(av),
            "v" | "p" | "n" => st.ctx.vertex(av),
            "o" => st.ctx.object(av),
            "xf" => self.transform(av),
            "i" => self.include(h, av),
            "fh" => self.face_with_holes(h, av),
            "torus" => self.torus(h, av),
            "prism" => self.prism(h, av),
            _ => {
                if st.unknown == 0 {
                    let lineno = self.files.last().map_or(0, |f| f.lineno);
                    st.messages.push_str(&format!("{}: {lineno}: {}: {}\n", st.file, MgError::Unk.message(), av[0]));
                }
                st.unknown += 1;
                Ok(())
            }
        }
    }

    fn transform(&mut self, av: &[&str]) -> Result<(), MgError> {
        if av.len() > 1 {
            let pos = self.position();
            if let Some(name) = self.state.xf.push(&av[1..], pos)? {
                self.state.ctx.objects.push(name);
            }
            return Ok(());
        }
        if self.state.xf.current().is_some_and(|s| s.array.is_some()) {
            self.state.ctx.objects.pop();
        }
        match self.state.xf.pop()? {
            Pop::Done => Ok(()),
            Pop::Repeat(pos, name) => {
                self.goto(pos)?;
                self.state.ctx.objects.push(name);
                Ok(())
            }
        }
    }

    fn include(&mut self, h: &mut dyn Handler, av: &[&str]) -> Result<(), MgError> {
        if av.len() < 2 {
            return Err(MgError::Argc);
        }
        let depth = self.state.xf.stack.len();
        self.open(Some(av[1]), None)?;
        let mut xfargs = vec!["xf"];
        xfargs.extend_from_slice(&av[2..]);
        if av.len() > 2
            && let Err(e) = self.handle(h, &xfargs)
        {
            self.close();
            return Err(e);
        }
        loop {
            if self.read_all(h).is_err() {
                self.close();
                return Err(MgError::Incl);
            }
            if av.len() > 2
                && let Err(e) = self.handle(h, &["xf"])
            {
                self.close();
                return Err(e);
            }
            if self.state.xf.stack.len() <= depth {
                break;
            }
        }
        self.close();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records the entities it gets, with the transformed first point.
    #[derive(Default)]
    struct Log(Vec<String>);

    impl Handler for Log {
        fn entity(&mut self, st: &mut State, av: &[&str]) -> Result<(), MgError> {
            let mut line = av.join(" ");
            if av[0] == "f" {
                let v = st.ctx.vertex_named(av[1]).ok_or(MgError::Undef)?;
                line.push_str(&format!(" @{:?}", st.xf.point(v.p).to_array()));
            }
            self.0.push(line);
            Ok(())
        }
    }

    fn run(text: &str) -> (Result<(), MgError>, Vec<String>, String) {
        let mut r = Reader::new();
        let mut log = Log::default();
        let res = r.load(None, Some(text.as_bytes().to_vec()), &mut log);
        (res, log.0, r.state.messages)
    }

    #[test]
    fn continued_lines_join_and_comments_pass() {
        let (res, log, _) = run("# one \\\n two\n\n");
        assert_eq!(res, Ok(()));
        assert_eq!(log, ["# one two"]);
    }

    #[test]
    fn arrays_on_stdin_cannot_seek() {
        let (res, _, msg) = run("v a =\np 0 0 0\nxf -a 2 -t 1 0 0\nf a a a\nxf\n");
        assert_eq!(res, Err(MgError::Seek));
        assert_eq!(msg, "<stdin>: 5: Seek failure:\nxf\n");
    }

    #[test]
    fn over_long_lines_stop_the_file_at_the_line_before() {
        // Real mgf2rad on "# ok" and a 70000-byte comment: "long.mgf: 1: Input line too long".
        let text = format!("# ok\n# {}\n", "x".repeat(70000));
        let (res, log, msg) = run(&text);
        assert_eq!(res, Err(MgError::Line));
        assert_eq!(log, ["# ok"]);
        assert_eq!(msg, "<stdin>: 1: Input line too long\n");
    }

    #[test]
    fn unknown_entities_are_counted_and_the_first_reported() {
        let (res, _, msg) = run("foo\nbar 1\n");
        assert_eq!(res, Ok(()));
        assert_eq!(msg, "<stdin>: 1: Unknown entity: foo\n");
    }

    #[test]
    fn arrays_repeat_their_body_from_a_file() {
        let dir = std::env::temp_dir().join(format!("mgf-parser-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let inner = dir.join("inner.mgf");
        std::fs::write(&inner, "v a =\np 0 0 0\nxf -a 2 -t 1 0 0\nf a a a\nxf\n").unwrap();
        let outer = dir.join("outer.mgf");
        std::fs::write(&outer, "i inner.mgf -t 0 0 5\n").unwrap();
        let mut r = Reader::new();
        let mut log = Log::default();
        r.load(Some(outer.to_str().unwrap()), None, &mut log).unwrap();
        assert_eq!(log.0, ["f a a a @[0.0, 0.0, 5.0]", "f a a a @[1.0, 0.0, 5.0]"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
