//! Errors carried as values, and the warnings Radiance prints as it goes.
//!
//! A tool's `main` turns an [`Error`] into one line `prog: message` on stderr
//! and an exit code; library code never prints fatal errors itself.

use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

/// What went wrong, in the exit-code classes Radiance uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Bad input from the user: exit 1.
    User,
    /// The system failed us (a file would not open): exit 2.
    System,
    /// Something we do not build yet: exit 1, with a message saying so.
    Unsupported,
    /// A limit of the program itself was reached (Radiance's INTERNAL
    /// errors): exit 3.
    Internal,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    pub kind: Kind,
    pub message: String,
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn user(message: impl Into<String>) -> Error {
        Error { kind: Kind::User, message: message.into() }
    }

    pub fn system(message: impl Into<String>) -> Error {
        Error { kind: Kind::System, message: message.into() }
    }

    pub fn unsupported(message: impl Into<String>) -> Error {
        Error { kind: Kind::Unsupported, message: message.into() }
    }

    pub fn internal(message: impl Into<String>) -> Error {
        Error { kind: Kind::Internal, message: message.into() }
    }

    /// An I/O failure on `what` (a file name or a description).
    pub fn io(what: &str, err: &std::io::Error) -> Error {
        Error::system(format!("{what}: {}", strerror(err)))
    }

    /// Prefix the message with more context (`file:line: ...`).
    pub fn context(mut self, prefix: impl fmt::Display) -> Error {
        self.message = format!("{prefix}: {}", self.message);
        self
    }

    pub fn exit_code(&self) -> i32 {
        match self.kind {
            Kind::User | Kind::Unsupported => 1,
            Kind::System => 2,
            Kind::Internal => 3,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// An I/O error's text as C's `strerror` gives it, without Rust's
/// ` (os error N)` tail.
pub fn strerror(err: &std::io::Error) -> String {
    let text = err.to_string();
    match text.find(" (os error") {
        Some(k) => text[..k].to_string(),
        None => text,
    }
}

static PROGNAME: OnceLock<String> = OnceLock::new();
static WARNINGS: AtomicBool = AtomicBool::new(true);

/// Set the program name used in messages (`argv[0]`'s base name).
pub fn set_progname(argv0: &str) {
    let base = argv0.rsplit('/').next().unwrap_or(argv0);
    let _ = PROGNAME.set(base.to_string());
}

pub fn progname() -> &'static str {
    PROGNAME.get().map(String::as_str).unwrap_or("radiance")
}

/// `-w`: turn warnings on or off.
pub fn set_warnings(on: bool) {
    WARNINGS.store(on, Ordering::Relaxed);
}

pub fn warnings_enabled() -> bool {
    WARNINGS.load(Ordering::Relaxed)
}

/// Print `prog: warning - message` unless warnings are off.
pub fn warning(message: impl fmt::Display) {
    if warnings_enabled() {
        eprintln!("{}warning - {message}", prefix());
    }
}

/// Report a fatal error the way every tool does (`prog: fatal - msg`, or
/// `system - ` for system errors, as Radiance prints them) and give its
/// exit code.
pub fn report(err: &Error) -> i32 {
    let kind = match err.kind {
        Kind::System => "system",
        Kind::Internal => "internal",
        Kind::User | Kind::Unsupported => "fatal",
    };
    eprintln!("{}{kind} - {}", prefix(), err.message);
    err.exit_code()
}

/// `prog: ` before a message, or nothing for a tool that names none (real
/// mkpmap prints its messages bare).
fn prefix() -> String {
    match progname() {
        "" => String::new(),
        p => format!("{p}: "),
    }
}

/// Run a tool's body and exit with its code; a closed pipe ends quietly.
pub fn exit_with(result: Result<()>) -> ! {
    exit_with_then(result, || {})
}

/// As [`exit_with`], calling `after` once an error is printed (rpict's
/// progress report after a fatal error).
pub fn exit_with_then(result: Result<()>, after: impl FnOnce()) -> ! {
    match result {
        Ok(()) => std::process::exit(0),
        Err(e) if e.message.contains("Broken pipe") => std::process::exit(0),
        Err(e) => {
            let code = report(&e);
            after();
            std::process::exit(code)
        }
    }
}
