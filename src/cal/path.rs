//! Finding files as Radiance's `getpath` does: absolute names and names
//! starting with `.` are used as given, `~` and `~user` expand to home
//! directories, other names are tried in each directory of the search
//! path (an empty entry is the current directory).

/// The search path when RAYPATH is not set.
pub const DEFAULT_RAYPATH: &str = ".:/usr/local/lib/ray";

/// The library search path: `RAYPATH`, or the default.
pub fn raypath() -> String {
    std::env::var("RAYPATH").unwrap_or_else(|_| DEFAULT_RAYPATH.to_string())
}

fn readable(path: &str) -> bool {
    std::fs::File::open(path).is_ok()
}

fn home_dir(user: &str) -> Option<String> {
    if user.is_empty() {
        return std::env::var("HOME").ok();
    }
    let cuser = std::ffi::CString::new(user).ok()?;
    // SAFETY: getpwnam gets a valid C string; the returned record (if any)
    // is read at once, before any other passwd call.
    unsafe {
        let pw = libc::getpwnam(cuser.as_ptr());
        if pw.is_null() || (*pw).pw_dir.is_null() {
            return None;
        }
        Some(std::ffi::CStr::from_ptr((*pw).pw_dir).to_string_lossy().into_owned())
    }
}

/// The readable file `fname` names on `searchpath` (`:`-separated).
pub fn getpath(fname: &str, searchpath: &str) -> Option<String> {
    if fname.is_empty() {
        return None;
    }
    if fname.starts_with('/') || fname.starts_with('.') {
        return readable(fname).then(|| fname.to_string());
    }
    if let Some(rest) = fname.strip_prefix('~') {
        let split = rest.find('/').unwrap_or(rest.len());
        let home = home_dir(&rest[..split])?;
        let full = format!("{home}{}", &rest[split..]);
        return readable(&full).then_some(full);
    }
    for dir in searchpath.split(':') {
        let mut p = dir.to_string();
        if !p.is_empty() && !p.ends_with('/') {
            p.push('/');
        }
        p.push_str(fname);
        if readable(&p) {
            return Some(p);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn search_order() {
        let dir = std::env::temp_dir().join(format!("calpath{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("x.cal"), "a=1;").unwrap();
        let d = dir.to_string_lossy().to_string();
        assert_eq!(getpath("x.cal", &format!("/nonexistent:{d}")), Some(format!("{d}/x.cal")));
        assert_eq!(getpath("x.cal", "/nonexistent"), None);
        let abs = format!("{d}/x.cal");
        assert_eq!(getpath(&abs, ""), Some(abs.clone()));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
