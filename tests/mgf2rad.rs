//! mgf2rad against real Radiance's: the cases of tests/data/mgf2rad/cases.txt
//! (run in that directory, as regenerate.sh ran real mgf2rad there, with
//! argv[0] "mgf2rad") must give the same standard output, standard error
//! and exit code byte for byte; and the MGF reader must turn any bytes into
//! output or an error, never a panic.

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use proptest::prelude::*;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mgf2rad")
}

fn cases() -> Vec<(String, String, String)> {
    let text = std::fs::read_to_string(data_dir().join("cases.txt")).expect("cases.txt");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut f = l.splitn(3, '|');
            let mut next = || f.next().unwrap_or("").to_string();
            (next(), next(), next())
        })
        .collect()
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn cases_match_real_mgf2rad() {
    let dir = data_dir();
    let scratch = std::env::temp_dir().join(format!("mgf2rad-test-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let mut checked = 0;
    for (name, args, input) in cases() {
        if args.contains("shared/radiance-tests") && !dir.join(args.trim()).exists() {
            println!("skipping {name}: ../shared/radiance-tests is absent");
            continue;
        }
        let _ = std::fs::remove_file(scratch.join("materials.rad"));
        let args = args.replace("OUTDIR", scratch.to_str().unwrap());
        let stdin = if input.is_empty() {
            Stdio::null()
        } else {
            Stdio::from(std::fs::File::open(dir.join(&input)).unwrap())
        };
        let out = Command::new(env!("CARGO_BIN_EXE_mgf2rad"))
            .arg0("mgf2rad")
            .args(args.split_whitespace())
            .current_dir(&dir)
            .stdin(stdin)
            .output()
            .unwrap();
        let golden = dir.join("golden");
        let scratch_text = scratch.to_str().unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).replace(scratch_text, "OUTDIR").into_bytes();
        let stderr = String::from_utf8_lossy(&out.stderr).replace(scratch_text, "OUTDIR");
        let want_out = read(&golden.join(format!("{name}.out")));
        assert!(stdout == want_out, "{name}: standard output differs:\n{}", String::from_utf8_lossy(&stdout));
        assert_eq!(stderr, String::from_utf8_lossy(&read(&golden.join(format!("{name}.err")))), "{name}: standard error");
        let code: i32 = String::from_utf8_lossy(&read(&golden.join(format!("{name}.code")))).trim().parse().unwrap();
        assert_eq!(out.status.code(), Some(code), "{name}: exit code");
        let mat = golden.join(format!("{name}.mat"));
        if mat.exists() {
            assert_eq!(read(&scratch.join("materials.rad")), read(&mat), "{name}: materials file");
        }
        checked += 1;
    }
    std::fs::remove_dir_all(&scratch).unwrap();
    assert!(checked >= 20, "only {checked} cases ran");
}

fn convert(bytes: &[u8]) -> (String, i32) {
    let argv = vec!["mgf2rad".to_string()];
    let mut out = Vec::new();
    radiance::mgf2rad::run(&argv, || bytes.to_vec(), &mut out)
}

/// Lines made of MGF entity names and numbers, to get past the first word.
fn entity_line() -> impl Strategy<Value = String> {
    let words = prop::sample::select(vec![
        "#", "c", "cct", "cone", "cmix", "cspec", "cxy", "cyl", "ed", "f", "fh", "ir", "m", "n", "o", "p", "prism",
        "rd", "ring", "rs", "sides", "sph", "td", "torus", "ts", "v", "xf", "a", "b", "=", "-", "-t", "-s", "-a", "-mx",
        "-rz", "0", "1", "-1", ".5", "2", "1e30", "400", "700", "3000",
    ]);
    prop::collection::vec(words, 1..7).prop_map(|w| w.join(" "))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn arbitrary_bytes_give_output_or_an_error(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let (_, code) = convert(&bytes);
        prop_assert!(code == 0 || code == 1);
    }

    #[test]
    fn arbitrary_entities_give_output_or_an_error(lines in prop::collection::vec(entity_line(), 0..40)) {
        let text = lines.join("\n");
        let (msg, code) = convert(text.as_bytes());
        prop_assert!(code == 0 || code == 1);
        if code == 1 {
            prop_assert!(msg.starts_with("<stdin>: "), "{}", msg);
        }
    }
}
