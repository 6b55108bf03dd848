//! checkBSDF against real Radiance's: each case of
//! tests/data/checkbsdf/cases.txt runs as regenerate.sh ran real checkBSDF
//! (in the case's directory, RAYPATH=., argv[0] "checkBSDF") and must give
//! the same standard output, standard error and exit code byte for byte,
//! tensor-tree reciprocity statistics included (the same drand48 sequence
//! in the same quadtree order).

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::Command;

use proptest::prelude::*;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn cases_match_real_checkbsdf() {
    let data = root().join("tests/data/checkbsdf");
    let broken = std::env::temp_dir().join(format!("checkbsdf-test-{}", std::process::id()));
    std::fs::create_dir_all(&broken).unwrap();
    let glaze = read(&root().join("tests/data/bsdf/glaze_q.xml"));
    let no_structure = glaze.replace("<IncidentDataStructure>Columns<", "<IncidentDataStructure><");
    assert_ne!(glaze, no_structure);
    std::fs::write(broken.join("no_structure.xml"), no_structure).unwrap();
    let mut checked = 0;
    for line in read(&data.join("cases.txt")).lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let mut f = line.splitn(3, '\t');
        let (name, dir, args) = (f.next().unwrap(), f.next().unwrap(), f.next().unwrap_or(""));
        let cwd = match dir {
            "bsdf" => root().join("tests/data/bsdf"),
            "renders" => root().join("../shared/radiance-tests/renders"),
            "broken" => broken.clone(),
            _ => panic!("case {name}: unknown directory {dir}"),
        };
        if !cwd.is_dir() || !data.join(format!("{name}.out")).exists() {
            println!("skipping {name}: {} or its golden is absent", cwd.display());
            continue;
        }
        let out = Command::new(env!("CARGO_BIN_EXE_checkBSDF"))
            .arg0("checkBSDF")
            .args(args.split_whitespace())
            .current_dir(&cwd)
            .env("RAYPATH", ".")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = format!("{}exit {}\n", String::from_utf8_lossy(&out.stderr), out.status.code().unwrap_or(-1));
        assert_eq!(stdout, read(&data.join(format!("{name}.out"))), "case {name}: standard output");
        assert_eq!(stderr, read(&data.join(format!("{name}.err"))), "case {name}: standard error and exit");
        checked += 1;
    }
    std::fs::remove_dir_all(&broken).ok();
    assert!(checked >= 10, "only {checked} cases ran");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Arbitrary bytes, bare or inside a BSDF file's skeleton, give a
    /// report or an error, never a panic.
    #[test]
    fn arbitrary_files_never_panic(body in proptest::collection::vec(any::<u8>(), 0..400), wrap in any::<bool>()) {
        let dir = std::env::temp_dir().join(format!("checkbsdf-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("f.xml");
        let mut text = Vec::new();
        if wrap {
            text.extend_from_slice(b"<WindowElement><Optical><Layer><DataDefinition><IncidentDataStructure>TensorTree3</IncidentDataStructure></DataDefinition><WavelengthData><Wavelength>Visible</Wavelength><WavelengthDataBlock><WavelengthDataDirection>Transmission Front</WavelengthDataDirection><AngleBasis>LBNL/Shirley-Chiu</AngleBasis><ScatteringData>");
        }
        text.extend_from_slice(&body);
        if wrap {
            text.extend_from_slice(b"</ScatteringData></WavelengthDataBlock></WavelengthData></Layer></Optical></WindowElement>");
        }
        std::fs::write(&path, &text).unwrap();
        let argv = vec!["checkBSDF".to_string(), path.display().to_string()];
        let mut out = Vec::new();
        let (msg, code) = radiance::checkbsdf::run(&argv, &mut out);
        prop_assert!(code == 0 || (code == 1 && !msg.is_empty()), "{code} {msg}");
    }
}
