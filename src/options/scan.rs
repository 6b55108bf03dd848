//! The option loop rtrace and rpict share (`rtrace-rpict-cli.md` §1.1):
//! argv[0] reduced, each word `@`/`$`-expanded before it is read,
//! `-version`, `-defaults`/`-help` (reflecting the options so far), GNU
//! `--help`, `--threads N` and `--no-gradients`, then the tool's own options up to the first
//! word that does not start with `-`; at most one word may follow.

use super::args::command_line_error;
use super::colour::parse_threads;
use super::expand::expand_at;
use crate::Result;

/// What a tool's options do with the loop.
pub trait OptionScanner {
    /// The `-defaults` table as the options stand.
    fn defaults_text(&self) -> String;
    /// Our `--help` text.
    fn usage(&self) -> &'static str;
    /// `--threads N`.
    fn set_threads(&mut self, n: usize);
    /// The option at `words[at]`: how many value words it took.
    fn option(&mut self, words: &[String], at: usize) -> Result<usize>;
    /// The rendering options (for GNU-style rendering switches).
    fn render(&mut self) -> &mut crate::render::RenderOptions;
}

/// The scan's outcome.
#[derive(Debug, PartialEq)]
pub enum Scanned {
    /// Print this and exit 0.
    Print(String),
    /// Options end at `args[at]`; `args` is expanded and has argv[0]'s
    /// base name; `trailing` is the one word after the options, if any.
    Run { at: usize, trailing: Option<String> },
}

/// Scan `args` (argv) with `tool`; a second trailing word is an error.
pub fn scan_options(args: &mut Vec<String>, tool: &mut dyn OptionScanner) -> Result<Scanned> {
    if let Some(first) = args.first_mut() {
        *first = first.rsplit('/').next().unwrap_or(first).to_string();
    }
    let mut at = 1;
    loop {
        expand_at(args, at)?;
        let Some(word) = args.get(at) else { break };
        if !word.starts_with('-') {
            break;
        }
        match word.as_str() {
            "-version" => return Ok(Scanned::Print(format!("{}\n", crate::VERSION))),
            "-defaults" | "-help" => return Ok(Scanned::Print(tool.defaults_text())),
            "--help" => return Ok(Scanned::Print(tool.usage().to_string())),
            "--threads" => {
                tool.set_threads(parse_threads(args, at)?);
                at += 2;
            }
            "--no-gradients" => {
                tool.render().no_gradients = true;
                at += 1;
            }
            _ => at += 1 + tool.option(args, at)?,
        }
    }
    if at + 1 < args.len() {
        return Err(command_line_error(&args[at]));
    }
    let trailing = args.get(at).cloned();
    Ok(Scanned::Run { at, trailing })
}
