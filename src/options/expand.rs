//! `@file` and `$VAR` argument expansion, word files and the RAYPATH search
//! (`rtrace-rpict-cli.md` §1.1; Radiance's expandarg, wordfile, getpath).

use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// At most this many words come from one expansion.
pub const MAX_EXPANSION_WORDS: usize = 4096;

/// The C `strerror` text of an I/O error (without Rust's ` (os error N)`).
pub use crate::error::strerror;

/// Whitespace-separated words; no quoting, no comments.
pub fn split_words(text: &str) -> Vec<String> {
    text.split_ascii_whitespace()
        .take(MAX_EXPANSION_WORDS)
        .map(str::to_string)
        .collect()
}

/// Replace `words[at]` while it starts with `@` (a file's words) or `$` (an
/// environment variable's words). An unset variable or unreadable file is
/// `system - cannot expand 'WORD': reason`.
pub fn expand_at(words: &mut Vec<String>, at: usize) -> Result<()> {
    while let Some(word) = words.get(at) {
        let replacement = if let Some(file) = word.strip_prefix('@') {
            match std::fs::read(file) {
                Ok(bytes) => split_words(&String::from_utf8_lossy(&bytes)),
                Err(e) => return Err(cannot_expand(word, &strerror(&e))),
            }
        } else if let Some(var) = word.strip_prefix('$') {
            match std::env::var_os(var).filter(|_| !var.is_empty()) {
                Some(value) => split_words(&value.to_string_lossy()),
                None => return Err(cannot_expand(word, "No such file or directory")),
            }
        } else {
            return Ok(());
        };
        words.splice(at..=at, replacement);
    }
    Ok(())
}

fn cannot_expand(word: &str, reason: &str) -> Error {
    Error::system(format!("cannot expand '{word}': {reason}"))
}

/// The directories of `RAYPATH` (Radiance's default when unset).
pub fn raypath() -> Vec<PathBuf> {
    let value = std::env::var("RAYPATH").unwrap_or_else(|_| ".:/usr/local/lib/ray".to_string());
    value.split(':').filter(|d| !d.is_empty()).map(PathBuf::from).collect()
}

/// Find a readable file: names that are absolute or start with `./` or
/// `../` are used as given, others are searched along RAYPATH.
pub fn find_on_raypath(name: &str) -> Option<PathBuf> {
    let path = Path::new(name);
    if path.is_absolute() || name.starts_with("./") || name.starts_with("../") {
        return std::fs::File::open(path).ok().map(|_| path.to_path_buf());
    }
    raypath()
        .into_iter()
        .map(|dir| dir.join(name))
        .find(|p| p.is_file() && std::fs::File::open(p).is_ok())
}

/// The words of a file found on RAYPATH (`-aI`, `-tI` ...); `None` when it
/// cannot be found or read.
pub fn word_file(name: &str) -> Option<Vec<String>> {
    let path = find_on_raypath(name)?;
    let bytes = std::fs::read(path).ok()?;
    Some(split_words(&String::from_utf8_lossy(&bytes)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn expands_variables_in_place_and_repeatedly() {
        // SAFETY: tests in this module use their own variable names.
        unsafe {
            std::env::set_var("RTCLI_EXPAND_A", "-ab 2 $RTCLI_EXPAND_B");
            std::env::set_var("RTCLI_EXPAND_B", "-lr");
            std::env::set_var("RTCLI_EXPAND_EMPTY", "  ");
        }
        let mut w = words(&["rtrace", "$RTCLI_EXPAND_A", "x"]);
        expand_at(&mut w, 1).unwrap();
        assert_eq!(w, words(&["rtrace", "-ab", "2", "$RTCLI_EXPAND_B", "x"]));
        expand_at(&mut w, 3).unwrap();
        assert_eq!(w[3], "-lr");
        let mut w = words(&["rtrace", "$RTCLI_EXPAND_EMPTY", "oct"]);
        expand_at(&mut w, 1).unwrap();
        assert_eq!(w, words(&["rtrace", "oct"]));
        let mut w = words(&["rtrace", "$RTCLI_EXPAND_UNSET"]);
        let err = expand_at(&mut w, 1).unwrap_err();
        assert_eq!(err.message, "cannot expand '$RTCLI_EXPAND_UNSET': No such file or directory");
        assert_eq!(err.exit_code(), 2);
    }

    #[test]
    fn missing_file_reports_strerror() {
        let mut w = words(&["rtrace", "@/nonexistent/rtcli"]);
        let err = expand_at(&mut w, 1).unwrap_err();
        assert_eq!(err.message, "cannot expand '@/nonexistent/rtcli': No such file or directory");
    }

    #[test]
    fn splits_on_whitespace_only() {
        assert_eq!(split_words(" a\tb\n#c  'd e' "), words(&["a", "b", "#c", "'d", "e'"]));
    }
}
