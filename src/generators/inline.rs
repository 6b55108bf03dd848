//! `!command` lines run in this process: a scene of tens of thousands of
//! generated objects spends most of oconv's time starting `sh`, `genbox`
//! and `xform` processes. A line is run here only when that gives exactly
//! what the shell would: a pipeline of plain words (no quoting, variables,
//! redirection or globbing), `echo` first or not at all, then our own
//! generators, each of which the shell would find on `PATH` in the
//! directory of this very program (so the shell would run this build's
//! code too). Anything else goes to `sh -c` as before.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::{genbox, gendaylit, genprism, gensky, xform};

/// The generators that can run here.
const TOOLS: [&str; 5] = ["genbox", "genprism", "gensky", "gendaylit", "xform"];

/// What a pipeline run here gives: its standard output, and whether its
/// last stage succeeded (the shell's status).
pub struct Ran {
    pub stdout: Vec<u8>,
    pub success: bool,
}

/// Bytes a word of a pipeline run here may hold (anything else may mean
/// something to the shell).
fn plain(c: u8) -> bool {
    c.is_ascii_alphanumeric() || b"-._/+,:@%".contains(&c)
}

/// The pipeline's stages as words, if the line is one this module runs;
/// `ours(name)`: would the shell run this program's own `name`?
fn stages(line: &[u8], ours: &dyn Fn(&str) -> bool) -> Option<Vec<Vec<String>>> {
    let text = line.strip_prefix(b"!")?;
    if !text.iter().all(|&c| plain(c) || c == b' ' || c == b'\t' || c == b'|') {
        return None;
    }
    let text = std::str::from_utf8(text).ok()?;
    let mut out = Vec::new();
    for (k, stage) in text.split('|').enumerate() {
        let words: Vec<String> = stage.split([' ', '\t']).filter(|w| !w.is_empty()).map(String::from).collect();
        let name = words.first()?;
        let known = match name.as_str() {
            // sh's echo reads options and escapes: plain words only.
            "echo" => k == 0 && words.iter().skip(1).all(|w| !w.starts_with('-')),
            // `-f -` would read the process's standard input.
            "xform" => !words.iter().any(|w| w == "-f"),
            n => TOOLS.contains(&n),
        };
        if !known || (name != "echo" && !ours(name)) {
            return None;
        }
        out.push(words);
    }
    Some(out)
}

/// Would the shell run this program's own `name`: is the first `name` on
/// PATH in the directory this program was started from? (Remembered per
/// name: PATH does not change while a scene is read.)
fn ours_on_path(name: &str) -> bool {
    static SEEN: Mutex<Option<HashMap<String, bool>>> = Mutex::new(None);
    let mut seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
    let seen = seen.get_or_insert_with(HashMap::new);
    if let Some(&b) = seen.get(name) {
        return b;
    }
    let ours = first_on_path(name)
        .zip(std::env::current_exe().ok())
        .and_then(|(found, exe)| Some((found.canonicalize().ok()?, exe.canonicalize().ok()?)))
        .is_some_and(|(found, exe)| found.parent().is_some() && found.parent() == exe.parent());
    seen.insert(name.to_string(), ours);
    ours
}

/// The file `sh` would run for a command word (the first executable
/// `dir/name` of PATH).
fn first_on_path(name: &str) -> Option<PathBuf> {
    use std::os::unix::fs::PermissionsExt;
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| if d.as_os_str().is_empty() { PathBuf::from(".") } else { d }).find_map(|d| {
        let p = d.join(name);
        let meta = std::fs::metadata(&p).ok()?;
        (meta.is_file() && meta.permissions().mode() & 0o111 != 0).then_some(p)
    })
}

/// Run a `!command` line (with its `!`) as the scene reader and xform do:
/// here when [`run`] can, else through `sh -c` (standard input and error
/// inherited, standard output captured). The error is the shell's failure
/// to start.
pub fn run_or_shell(line: &[u8]) -> std::io::Result<Ran> {
    if let Some(ran) = run(line) {
        return Ok(ran);
    }
    use std::os::unix::ffi::OsStrExt;
    use std::process::{Command, Stdio};
    let output = Command::new("/bin/sh")
        .arg("-c")
        .arg(std::ffi::OsStr::from_bytes(line.get(1..).unwrap_or_default()))
        .stdin(Stdio::inherit())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .output()?;
    Ok(Ran { stdout: output.stdout, success: output.status.success() })
}

/// Run `line` (a `!command`, with its `!`) here if it is a pipeline of our
/// own generators; None when it must go to the shell. Messages go to
/// standard error as the programs would print them.
pub fn run(line: &[u8]) -> Option<Ran> {
    let stages = stages(line, &ours_on_path)?;
    // xform reads a file's commands from within its directory: the
    // process's directory is the scene reader's too.
    let cwd = std::env::current_dir().ok()?;
    let mut input: Option<Vec<u8>> = None;
    let mut success = true;
    for words in &stages {
        let (out, ok) = run_stage(words, input.take());
        input = Some(out);
        success = ok;
    }
    if std::env::set_current_dir(&cwd).is_err() {
        return None;
    }
    Some(Ran { stdout: input.unwrap_or_default(), success })
}

/// One stage on the previous stage's output (None: the first stage, which
/// reads this process's standard input as the shell's would).
fn run_stage(words: &[String], input: Option<Vec<u8>>) -> (Vec<u8>, bool) {
    let (mut out, mut err) = (String::new(), String::new());
    let result = match Path::new(&words[0]).file_name().and_then(|n| n.to_str()).unwrap_or("") {
        "echo" => {
            out = words[1..].join(" ");
            out.push('\n');
            Ok(())
        }
        "genbox" => genbox::run(words, &mut out),
        "genprism" => genprism::run(words, &mut out, &mut err),
        "gensky" => gensky::run(words, &mut out, &mut err),
        "gendaylit" => gendaylit::run(words, &mut out, &mut err),
        _ => {
            let mut bytes = Vec::new();
            let r = xform::run_on(words, &mut bytes, input);
            return finish(bytes, r);
        }
    };
    eprint!("{err}");
    finish(out.into_bytes(), result)
}

fn finish(out: Vec<u8>, result: crate::Result<()>) -> (Vec<u8>, bool) {
    match result {
        Ok(()) => (out, true),
        Err(e) => {
            eprint!("{}", e.message);
            let _ = std::io::stderr().flush();
            (out, false)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_pipelines_of_known_tools_qualify() {
        for bad in [
            "!genbox m b 1 2 3 > x",
            "!genbox m b 1 2 3; echo",
            "!genbox m \"b\" 1 2 3",
            "!genbox m b $X 2 3",
            "!cat x.rad",
            "!xform -f - x",
            "!genbox m b 1 2 3 | echo x",
            "!echo -n x",
            "!",
            "!genbox m b 1 2 3 |",
            "!genbox m b 1 2 3 | | xform",
        ] {
            assert!(stages(bad.as_bytes(), &|_| true).is_none(), "{bad}");
        }
        let good = stages(b"!echo m polygon p 0 0 9 0 0 0 1 0 0 0 1 0 | xform -a 3 -t .5 0 0", &|_| true).unwrap();
        assert_eq!(good.len(), 2);
        assert_eq!(good[1][0..3], ["xform", "-a", "3"]);
        // Not ours on PATH (real Radiance first, say): the shell runs it.
        assert!(stages(b"!genbox m b 1 2 3", &|n| n != "genbox").is_none());
    }

    #[test]
    fn echo_then_a_stage_reading_it() {
        let (out, ok) = run_stage(&["echo".into(), "m".into(), "sphere".into()], None);
        assert_eq!((out.as_slice(), ok), (b"m sphere\n".as_slice(), true));
        let words: Vec<String> = "xform -t 1 0 0".split(' ').map(String::from).collect();
        let (out, ok) = run_stage(&words, Some(b"m sphere s 0 0 4 0 0 0 1\n".to_vec()));
        assert!(ok);
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("# xform -t 1 0 0\n"), "{text}");
        assert!(text.contains("m sphere s\n0\n0\n4"), "{text}");
        assert_eq!(text.split_whitespace().rev().take(4).collect::<Vec<_>>(), ["1", "0", "0", "1"], "{text}");
        let (_, ok) = run_stage(&["genbox".into(), "m".into()], None);
        assert!(!ok);
    }
}
