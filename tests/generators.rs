//! Our xform, genbox, genprism, gensky and gendaylit against what real Radiance
//! printed for the argument sets of tests/data/generators/cases.txt
//! (recorded by its regenerate.sh): the same text, numbers equal to one
//! unit in their last printed digit, the same exit status and messages.
//! Also: our oconv reads a scene whose `!` lines run our generators.

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/generators")
}

fn binary(tool: &str) -> Option<&'static str> {
    Some(match tool {
        "xform" => env!("CARGO_BIN_EXE_xform"),
        "genbox" => env!("CARGO_BIN_EXE_genbox"),
        "genprism" => env!("CARGO_BIN_EXE_genprism"),
        "gensky" => env!("CARGO_BIN_EXE_gensky"),
        "gendaylit" => env!("CARGO_BIN_EXE_gendaylit"),
        "oconv" => env!("CARGO_BIN_EXE_oconv"),
        _ => return None,
    })
}

/// Our binaries' folder first on PATH, so `!xform …` in scenes runs ours.
fn search_path() -> String {
    let dir = Path::new(env!("CARGO_BIN_EXE_xform")).parent().unwrap().to_path_buf();
    format!("{}:{}", dir.display(), std::env::var("PATH").unwrap_or_default())
}

/// Split a case line as sh would for these simple lines: blanks separate
/// words, '…' and "…" quote.
fn shell_words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut cur = String::new();
    let mut in_word = false;
    let mut quote = None;
    for c in line.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '\'' || c == '"' => {
                quote = Some(c);
                in_word = true;
            }
            None if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut cur));
                    in_word = false;
                }
            }
            None => {
                cur.push(c);
                in_word = true;
            }
        }
    }
    if in_word {
        words.push(cur);
    }
    words
}

/// The cases, numbered as regenerate.sh numbers them.
fn cases() -> Vec<String> {
    let text = std::fs::read_to_string(data_dir().join("cases.txt")).expect("cases.txt");
    text.lines().filter(|l| !l.is_empty() && !l.starts_with('#')).map(String::from).collect()
}

fn run_ours(line: &str) -> Output {
    let mut words = shell_words(line);
    let mut input = None;
    if let Some(k) = words.iter().position(|w| w == "<") {
        input = Some(words[k + 1].clone());
        words.truncate(k);
    }
    let tool = words[0].clone();
    let exe = binary(&tool).unwrap_or_else(|| panic!("no binary for {tool}"));
    let stdin = match &input {
        Some(f) => Stdio::from(std::fs::File::open(data_dir().join(f)).expect("input file")),
        None => Stdio::null(),
    };
    Command::new(exe)
        .arg0(&tool)
        .args(&words[1..])
        .current_dir(data_dir())
        .env("PATH", search_path())
        .env("RAYPATH", ".")
        .stdin(stdin)
        .output()
        .expect("run our tool")
}

/// One unit in the last digit of a printed number, and its value.
fn number(token: &str) -> Option<(f64, f64)> {
    let v: f64 = token.parse().ok()?;
    if !v.is_finite() {
        return None;
    }
    let (mant, exp) = match token.find(['e', 'E']) {
        Some(k) => (&token[..k], token[k + 1..].parse::<i32>().ok()?),
        None => (token, 0),
    };
    let decimals = mant.find('.').map_or(0, |k| mant.len() - k - 1) as i32;
    Some((v, 10f64.powi(exp - decimals)))
}

/// Same text, except numbers may differ by one unit in the last digit
/// printed (the finer of the two); integers without point or exponent
/// must match exactly. Gives the first difference.
fn compare(expected: &str, actual: &str) -> Result<(), String> {
    let el: Vec<&str> = expected.lines().collect();
    let al: Vec<&str> = actual.lines().collect();
    for (i, (e, a)) in el.iter().zip(&al).enumerate() {
        let et: Vec<&str> = e.split_whitespace().collect();
        let at: Vec<&str> = a.split_whitespace().collect();
        let bad = || Err(format!("line {}: expected {e:?}, got {a:?}", i + 1));
        if et.len() != at.len() {
            return bad();
        }
        for (x, y) in et.iter().zip(&at) {
            if x == y {
                continue;
            }
            let integer = |t: &str| !t.contains(['.', 'e', 'E']);
            match (number(x), number(y)) {
                (Some((vx, ux)), Some((vy, uy))) if !(integer(x) && integer(y)) => {
                    let unit = ux.min(uy);
                    if (vx - vy).abs() > unit * 1.000001 {
                        return bad();
                    }
                }
                _ => return bad(),
            }
        }
    }
    if el.len() != al.len() {
        return Err(format!("expected {} lines, got {}", el.len(), al.len()));
    }
    Ok(())
}

#[test]
fn generators_print_what_real_radiance_printed() {
    let dir = data_dir().join("expected");
    let cases = cases();
    assert!(cases.len() >= 80, "only {} cases", cases.len());
    let mut failures = Vec::new();
    for (n, line) in cases.iter().enumerate() {
        let id = format!("{n:03}");
        let read = |ext: &str| std::fs::read_to_string(dir.join(format!("{id}.{ext}"))).unwrap_or_default();
        assert_eq!(read("cmd").trim_end(), line, "expected/{id}.cmd is stale: run regenerate.sh");
        let ours = run_ours(line);
        let out = String::from_utf8_lossy(&ours.stdout);
        let err = String::from_utf8_lossy(&ours.stderr);
        let rc = ours.status.code().unwrap_or(-1);
        let want_rc: i32 = read("rc").trim().parse().unwrap_or(-1);
        if rc != want_rc {
            failures.push(format!("{id} `{line}`: exit status {rc}, real Radiance {want_rc}\n{err}"));
        }
        if let Err(e) = compare(&read("out"), &out) {
            failures.push(format!("{id} `{line}`: stdout {e}"));
        }
        if let Err(e) = compare(&read("err"), &err) {
            failures.push(format!("{id} `{line}`: stderr {e}"));
        }
    }
    assert!(failures.is_empty(), "{} differences:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn the_comparison_catches_differences() {
    assert!(compare("4 0.5 6.920e+06\n", "4 0.500000000001 6.921e+06\n").is_ok());
    assert!(compare("4 0.5\n", "4 0.52\n").is_err());
    assert!(compare("4 0.5\n", "4 0.51\n").is_ok());
    assert!(compare("4 0.5\n", "5 0.5\n").is_err());
    assert!(compare("6.920e+06\n", "6.922e+06\n").is_err());
    assert!(compare("a b\n", "a c\n").is_err());
    assert!(compare("a\nb\n", "a\n").is_err());
    assert!(compare("1 2\n", "1 2 3\n").is_err());
    assert_eq!(shell_words("xform -n \"q r\" -m 'a b' x"), ["xform", "-n", "q r", "-m", "a b", "x"]);
}

/// Run our oconv on `scene` (in `dir`) with our tools first on PATH.
fn oconv(dir: &Path, scene: &str) -> Output {
    Command::new(binary("oconv").unwrap())
        .arg0("oconv")
        .arg(scene)
        .current_dir(dir)
        .env("PATH", search_path())
        .output()
        .expect("run oconv")
}

#[test]
fn oconv_runs_our_generators_from_scene_commands() {
    let base = std::env::temp_dir().join(format!("radiance-gen-{}", std::process::id()));
    let (with_commands, expanded) = (base.join("a"), base.join("b"));
    std::fs::create_dir_all(&with_commands).unwrap();
    std::fs::create_dir_all(&expanded).unwrap();
    let leaf = data_dir().join("sub/leaf.rad");
    let scene = format!(
        "void plastic white 0 0 5 .8 .8 .8 0 0\n\
         !genbox white box 1 2 3 | xform -t 5 0 0 -s 2\n\
         !genbox white bev 1 1 1 -b .25 | xform -n m -mx\n\
         !xform -m white -t 0 0 4 {}\n\
         !gensky 3 21 12 -a 40 -o 100 -m 105\n\
         skyfunc glow skyglow 0 0 4 1 1 1 0\n\
         skyglow source sky 0 0 4 0 0 1 180\n",
        leaf.display()
    );
    std::fs::write(with_commands.join("scene.rad"), &scene).unwrap();
    // The same scene with every command already expanded by our xform.
    let text = Command::new(binary("xform").unwrap())
        .arg0("xform")
        .current_dir(&with_commands)
        .env("PATH", search_path())
        .arg("scene.rad")
        .output()
        .unwrap();
    assert!(text.status.success(), "{}", String::from_utf8_lossy(&text.stderr));
    std::fs::write(expanded.join("scene.rad"), &text.stdout).unwrap();
    let listed = String::from_utf8_lossy(&text.stdout);
    assert_eq!(listed.matches(" polygon ").count(), 6 + 26 + 1, "{listed}");
    assert!(listed.contains("white polygon m.bev.") && listed.contains("white polygon leaf"));

    let a = oconv(&with_commands, "scene.rad");
    let b = oconv(&expanded, "scene.rad");
    let _ = std::fs::remove_dir_all(&base);
    assert!(a.status.success(), "oconv: {}", String::from_utf8_lossy(&a.stderr));
    assert!(a.stderr.is_empty(), "oconv warned: {}", String::from_utf8_lossy(&a.stderr));
    assert!(b.status.success(), "oconv: {}", String::from_utf8_lossy(&b.stderr));
    assert!(a.stdout.len() > 100);
    assert!(a.stdout == b.stdout, "octrees differ between command and expanded scenes");
}
