//! The scene reader: Radiance's `readobj`/`getobject` (`scene-language.md`
//! §1). Reads files, standard input and `!command` output into one
//! [`Scene`], resolving modifier names and aliases as it goes.
//!
//! Errors are one line, `FILE:LINE: what is wrong (type "name")`; warnings
//! (empty inputs, failed commands) go through [`warning`].

use std::io::Read;
use std::sync::Arc;

use crate::error::{warning, Error, Result};

use super::layout;
use super::modifiers::ModifierTable;
use super::object::{Location, ObjIndex, Object, Scene};
use super::types::ObjType;
use super::words::{parse_int, parse_real, Cursor};

/// The modifier word that only an alias may use.
const INHERIT: &str = "inherit";

/// What the modifier word of an object named.
#[derive(Clone, Copy, PartialEq)]
enum Modifier {
    Given(Option<ObjIndex>),
    Inherit,
}

/// Reads scene inputs one after another into one scene.
#[derive(Debug, Default)]
pub struct SceneReader {
    scene: Scene,
    mods: ModifierTable,
}

/// Where a message points: the input's name and a line.
struct At<'s> {
    file: &'s Arc<str>,
    line: u32,
}

/// The input being parsed: its name for messages, its number for locations.
struct Input {
    name: Arc<str>,
    id: super::object::SourceId,
}

impl Input {
    fn new(name: &str) -> Input {
        Input { name: Arc::from(name), id: super::object::SourceId::of(name) }
    }
}

impl At<'_> {
    fn error(&self, message: impl std::fmt::Display) -> Error {
        Error::user(format!("{}:{}: {message}", self.file, self.line))
    }
}

fn text(word: &[u8]) -> String {
    String::from_utf8_lossy(word).into_owned()
}


impl SceneReader {
    pub fn new() -> SceneReader {
        SceneReader::default()
    }

    /// Continue after the objects of an existing scene (oconv -i): the
    /// modifier table is rebuilt from it.
    pub fn with_scene(scene: Scene) -> SceneReader {
        let mods = ModifierTable::from_objects(&scene.objects);
        SceneReader { scene, mods }
    }

    /// Read one scene input as oconv/rtrace name it: a file name, "-" for
    /// stdin, or "!command" (run through `sh -c`, its stdout parsed as
    /// scene text; nested `!` lines too).
    pub fn read_input(&mut self, name: &str) -> Result<()> {
        if name == "-" {
            self.read_stream(std::io::stdin().lock(), "standard input", true)
        } else if name.starts_with('!') {
            self.run_command(name.as_bytes())
        } else {
            let file = std::fs::File::open(name).map_err(|e| {
                Error::system(format!("cannot open scene file \"{name}\": {}", crate::error::strerror(&e)))
            })?;
            self.read_stream(file, name, false)
        }
    }

    /// Read an input piece by piece (a 1 GB scene is never held whole):
    /// each piece ends at a newline, and a statement that reaches the end of
    /// a piece is read again with the next one.
    fn read_stream(&mut self, src: impl Read, source: &str, is_stdin: bool) -> Result<()> {
        self.read_pieces(src, source, is_stdin, 1 << 22)
    }

    /// [`read_stream`](Self::read_stream) with pieces of at least `piece`
    /// bytes.
    fn read_pieces(&mut self, mut src: impl Read, source: &str, is_stdin: bool, piece: usize) -> Result<()> {
        let before = self.scene.len();
        let input = Input::new(source);
        let mut buf: Vec<u8> = Vec::with_capacity(piece);
        let mut line = 1;
        let mut eof = false;
        loop {
            let want = buf.len() + piece;
            while !eof && buf.len() < want {
                let start = buf.len();
                buf.resize(want, 0);
                match src.read(&mut buf[start..]) {
                    Ok(0) => {
                        buf.truncate(start);
                        eof = true;
                    }
                    Ok(n) => buf.truncate(start + n),
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => buf.truncate(start),
                    Err(e) => {
                        let why = crate::error::strerror(&e);
                        return Err(Error::system(if is_stdin {
                            format!("(standard input): error reading scene: {why}")
                        } else {
                            format!("cannot open scene file \"{source}\": {why}")
                        }));
                    }
                }
            }
            let end = if eof {
                buf.len()
            } else {
                match buf.iter().rposition(|&c| c == b'\n') {
                    Some(i) => i + 1,
                    None => continue, // one long line: read on
                }
            };
            let (used, next_line) = self.parse_part(&buf[..end], line, &input, eof)?;
            if eof {
                break;
            }
            buf.drain(..used);
            line = next_line;
        }
        if self.scene.len() == before {
            warning(format!("({source}): empty file"));
        }
        Ok(())
    }

    /// Parse scene text; `source` names it in messages.
    pub fn read_str(&mut self, text: &str, source: &str) -> Result<()> {
        self.read_bytes(text.as_bytes(), source)
    }

    pub fn finish(self) -> Scene {
        self.scene
    }

    /// Parse one input's text and warn if it held no objects.
    fn read_bytes(&mut self, text: &[u8], source: &str) -> Result<()> {
        let before = self.scene.len();
        self.parse(text, &Arc::from(source))?;
        if self.scene.len() == before {
            warning(format!("({source}): empty file"));
        }
        Ok(())
    }

    /// Run a `!command` line (given with its `!`) and read its output.
    fn run_command(&mut self, line: &[u8]) -> Result<()> {
        let name = text(line);
        let crate::generators::inline::Ran { stdout, success } = crate::generators::inline::run_or_shell(line)
            .map_err(|e| Error::system(format!("cannot execute \"{name}\": {}", crate::error::strerror(&e))))?;
        let before = self.scene.len();
        self.parse(&stdout, &Arc::from(name.as_str()))?;
        if !success {
            warning(format!("bad status from \"{name}\""));
        }
        if self.scene.len() == before {
            warning(format!("({name}): empty file"));
        }
        Ok(())
    }

    /// The statement loop: white space, `#` comments, `!` commands, objects.
    fn parse(&mut self, text: &[u8], file: &Arc<str>) -> Result<()> {
        self.parse_part(text, 1, &Input::new(file), true).map(|_| ())
    }

    /// The statement loop over `text`, whose first byte is on `line`. When
    /// `last` is false the text is a piece of a longer input ending at a
    /// newline: a statement that runs to its end may go on in the next
    /// piece, so it is left unread. Gives how many bytes were read and the
    /// line the rest starts on.
    fn parse_part(&mut self, text: &[u8], line: u32, input: &Input, last: bool) -> Result<(usize, u32)> {
        let mut cur = Cursor::at_line(text, line);
        while cur.skip_space() {
            let mark = (cur.pos(), cur.line());
            let cut = |c: &Cursor| !last && c.remaining() == 0;
            match cur.peek() {
                Some(b'#') => {
                    cur.skip_comment();
                    if cut(&cur) {
                        return Ok(mark);
                    }
                }
                Some(b'!') => {
                    let command = cur.command_line();
                    if cut(&cur) {
                        return Ok(mark);
                    }
                    self.run_command(&command)?;
                }
                _ => match self.read_object(&mut cur, input) {
                    _ if cut(&cur) => return Ok(mark),
                    Ok(None) => {}
                    Ok(Some(obj)) => {
                        self.scene.objects.push(obj);
                        self.mods.insert(&self.scene.objects, self.scene.objects.len() - 1);
                    }
                    Err(e) => return Err(e),
                },
            }
        }
        Ok((cur.pos(), cur.line()))
    }

    /// One primitive: `modifier type identifier` and its arguments (not
    /// yet added to the scene).
    fn read_object(&self, cur: &mut Cursor, input: &Input) -> Result<Option<Object>> {
        let file = &input.name;
        let start = At { file, line: cur.line() };
        let Some((mword, mline)) = cur.word_ref() else { return Ok(None) };
        let mname = String::from_utf8_lossy(&mword);
        let tword = cur.word_ref();
        let iword = cur.word_ref();
        // Only for messages: made when one is.
        let object = || match &iword {
            Some((w, _)) => format!(" (object \"{}\")", text(w)),
            None => String::new(),
        };
        let at_mod = At { file, line: mline };
        if mname.contains('\t') {
            return Err(at_mod.error(format!("illegal tab in modifier \"{mname}\"")));
        }
        let modifier = match mname.as_ref() {
            "void" => Modifier::Given(None),
            INHERIT => Modifier::Inherit,
            _ => match self.mods.lookup(&mname) {
                Some(i) => Modifier::Given(Some(i)),
                None => return Err(at_mod.error(format!("undefined modifier \"{mname}\"{}", object()))),
            },
        };
        let Some((tword, tline)) = tword else {
            return Err(start.error(format!("missing type after modifier \"{mname}\"")));
        };
        let tname = String::from_utf8_lossy(&tword);
        let Some(otype) = ObjType::from_name(&tname) else {
            let at = At { file, line: tline };
            return Err(at.error(format!("unknown type \"{tname}\"{}", object())));
        };
        let Some((iword, iline)) = iword else {
            return Err(start.error(format!("missing identifier for {tname}")));
        };
        let name = text(&iword);
        let tname = tname.into_owned();
        if name.contains('\t') {
            let at = At { file, line: iline };
            return Err(at.error(format!("illegal tab in identifier \"{name}\"")));
        }
        let what = || format!("{tname} \"{name}\"");
        let loc = Location { file: input.id, line: start.line };
        let obj = if otype == ObjType::Alias {
            self.alias(cur, &start, modifier, name, loc)?
        } else {
            let (sargs, rargs) = read_arguments(cur, &start, &what)?;
            let Modifier::Given(modifier) = modifier else {
                return Err(start.error(format!("inappropriate use of '{INHERIT}' modifier ({})", what())));
            };
            let obj = Object { otype, name: name.into(), modifier, sargs: sargs.into(), rargs, loc };
            if otype.is_geometry() {
                layout::check(&obj).map_err(|e| e.context(format!("{file}:{}", start.line)))?;
            }
            obj
        };
        Ok(Some(obj))
    }

    /// `modifier alias name target`, stored as octree-file.md §4 says.
    fn alias(&self, cur: &mut Cursor, start: &At, modifier: Modifier, name: String, loc: Location) -> Result<Object> {
        let Some((tword, tline)) = cur.word() else {
            return Err(start.error(format!("missing reference for alias \"{name}\"")));
        };
        let tname = text(&tword);
        let Some(mut target) = self.mods.lookup(&tname) else {
            let at = At { file: start.file, line: tline };
            return Err(at.error(format!("bad reference \"{tname}\" (alias \"{name}\")")));
        };
        let objects = &self.scene.objects;
        // Skip chains of pure synonyms to what they stand for.
        while let Some(o) = objects.get(target) {
            match o.modifier {
                Some(m) if o.otype == ObjType::Alias && o.sargs.is_empty() => target = m,
                _ => break,
            }
        }
        let target_mod = objects.get(target).and_then(|o| o.modifier);
        let (modifier, sargs) = match modifier {
            Modifier::Inherit => (Some(target), Vec::new()),
            Modifier::Given(m) if m == target_mod => (Some(target), Vec::new()),
            Modifier::Given(m) => (m, vec![tname]),
        };
        Ok(Object { otype: ObjType::Alias, name: name.into(), modifier, sargs: sargs.into(), rargs: Vec::new(), loc })
    }
}

/// Read an argument count word; `what` describes the object for messages.
fn read_count(cur: &mut Cursor, start: &At, kind: &str, what: &dyn Fn() -> String) -> Result<usize> {
    let Some((w, line)) = cur.word_ref() else {
        return Err(start.error(format!("missing {kind} count ({})", what())));
    };
    let at = At { file: start.file, line };
    match parse_int(&w).map(usize::try_from) {
        Some(Ok(n)) => Ok(n),
        _ => Err(at.error(format!("bad {kind} count \"{}\" ({})", text(&w), what()))),
    }
}

/// `Ns s1 … Ni Nr r1 …` with Ni = 0.
fn read_arguments(cur: &mut Cursor, start: &At, what: &dyn Fn() -> String) -> Result<(Vec<String>, Vec<f64>)> {
    let ns = read_count(cur, start, "string argument", what)?;
    // Push as words come: a huge count must not allocate before the words exist.
    let mut sargs = Vec::new();
    for _ in 0..ns {
        let Some((w, _)) = cur.word_ref() else {
            return Err(start.error(format!("missing string argument ({})", what())));
        };
        sargs.push(text(&w));
    }
    let Some((w, line)) = cur.word_ref() else {
        return Err(start.error(format!("missing integer argument count ({})", what())));
    };
    if parse_int(&w) != Some(0) {
        let at = At { file: start.file, line };
        let msg = match parse_int(&w) {
            Some(_) => "non-zero integer argument count",
            None => "bad integer argument count",
        };
        return Err(at.error(format!("{msg} \"{}\" ({})", text(&w), what())));
    }
    let nr = read_count(cur, start, "real argument", what)?;
    // Counts beyond what is left of the text cannot be real: reserve
    // exactly (no doubling slack) only when the count is plausible.
    let mut rargs = Vec::with_capacity(nr.min(cur.remaining() / 2 + 1));
    for _ in 0..nr {
        let Some((w, line)) = cur.word_ref() else {
            return Err(start.error(format!("missing real argument ({})", what())));
        };
        match parse_real(&w) {
            Some(v) => rargs.push(v),
            None => {
                let at = At { file: start.file, line };
                return Err(at.error(format!("bad real argument \"{}\" ({})", text(&w), what())));
            }
        }
    }
    Ok((sargs, rargs))
}

/// Read all inputs in order into one scene.
pub fn read_scene(inputs: &[String]) -> Result<Scene> {
    let mut reader = SceneReader::new();
    for input in inputs {
        reader.read_input(input)?;
    }
    Ok(reader.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scene with what may straddle a piece's end: quoted words holding
    /// newlines, long comments, commands continued over lines, CR-LF.
    const TEXT: &str = "# a comment\nvoid plastic red 0 0 5 .5 0 0 0 0\r\n\
        red polygon p1 0 0 9\n0 0 0\n1 0 0\n0 1 0\n\
        !echo void glow g 0 0 4 1 1 1 0 \\\n   ; echo void light l 0 0 3 1 1 1\n\
        red  texfunc  t 4 \"a b\nc\" x.cal  'y z' . 0 0\n\
        # another comment that is quite a bit longer than the others\n\
        g sphere s 0 0 4 1 2 3 0.5\n\n\n";

    fn whole(text: &str) -> Result<Scene> {
        let mut r = SceneReader::new();
        r.read_str(text, "t.rad")?;
        Ok(r.finish())
    }

    fn pieces(text: &str, piece: usize) -> Result<Scene> {
        let mut r = SceneReader::new();
        r.read_pieces(text.as_bytes(), "t.rad", false, piece)?;
        Ok(r.finish())
    }

    #[test]
    fn pieces_of_any_size_read_as_the_whole() {
        let want = whole(TEXT).unwrap();
        assert_eq!(want.len(), 6);
        for piece in 1..TEXT.len() + 2 {
            assert_eq!(pieces(TEXT, piece).unwrap(), want, "piece {piece}");
        }
    }

    #[test]
    fn errors_name_the_same_line_in_pieces() {
        for bad in ["red polygon p2 0 0 9 0 0 0 1 0 x 0 1 0\n", "nope sphere q 0 0 4 0 0 0 1\n", "red polygon p3 0 0 9 0 0\n"] {
            let text = format!("{TEXT}{bad}void plastic after 0 0 5 1 1 1 0 0\n");
            let want = whole(&text).unwrap_err().message;
            for piece in [1, 7, 40, 100, 1 << 20] {
                assert_eq!(pieces(&text, piece).unwrap_err().message, want, "piece {piece}");
            }
        }
    }
}
