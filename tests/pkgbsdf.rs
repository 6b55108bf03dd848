//! pkgBSDF against real Radiance's: each case of tests/data/pkgbsdf/cases.txt
//! runs as regenerate.sh ran real pkgBSDF (an empty directory, RAYPATH on
//! the data and the shared test scenes, argv[0] "pkgBSDF") with our
//! mgf2rad and oconv first on PATH, and must give the same standard output,
//! standard error, exit code and files (scenes, octrees) byte for byte. The
//! temporary MGF file's random name is compared as /tmp/rtXXXXXX, as the
//! goldens store it.

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pkgbsdf")
}

fn shared_renders() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests/renders")
}

/// The temporary file names (`/tmp/rt` and six characters) as `/tmp/rtXXXXXX`.
fn mask_temp(text: &[u8]) -> String {
    let s = String::from_utf8_lossy(text);
    let mut out = String::with_capacity(s.len());
    let mut rest: &str = &s;
    while let Some(k) = rest.find("/tmp/rt") {
        out.push_str(&rest[..k + 7]);
        let tail = &rest[k + 7..];
        let n = tail.chars().take(6).take_while(char::is_ascii_alphanumeric).count();
        if n == 6 {
            out.push_str("XXXXXX");
            rest = &tail[6..];
        } else {
            rest = tail;
        }
    }
    out.push_str(rest);
    out
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn cases_match_real_pkgbsdf() {
    let dir = data_dir();
    let shared = shared_renders();
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_mgf2rad")).parent().unwrap().to_path_buf();
    assert!(Path::new(env!("CARGO_BIN_EXE_oconv")).exists());
    let path = format!("{}:{}", bin_dir.display(), std::env::var("PATH").unwrap_or_default());
    let cases = std::fs::read_to_string(dir.join("cases.txt")).unwrap();
    let mut checked = 0;
    for line in cases.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let (name, args) = line.split_once('|').unwrap();
        if args.contains("blinds20c") && !shared.join("blinds20c.xml").exists() {
            println!("skipping {name}: ../shared/radiance-tests is absent");
            continue;
        }
        let scratch = std::env::temp_dir().join(format!("pkgbsdf-test-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&scratch).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_pkgBSDF"))
            .arg0("pkgBSDF")
            .args(args.split_whitespace())
            .current_dir(&scratch)
            .env("RAYPATH", format!("{}:{}", dir.display(), shared.display()))
            .env("PATH", &path)
            .stdin(Stdio::null())
            .output()
            .unwrap();
        let golden = dir.join("golden");
        let want = String::from_utf8_lossy(&read(&golden.join(format!("{name}.out")))).into_owned();
        assert!(mask_temp(&out.stdout) == want, "{name}: standard output differs:\n{}", mask_temp(&out.stdout));
        let want_err = String::from_utf8_lossy(&read(&golden.join(format!("{name}.err")))).into_owned();
        assert_eq!(mask_temp(&out.stderr), want_err, "{name}: standard error");
        let code: i32 = String::from_utf8_lossy(&read(&golden.join(format!("{name}.code")))).trim().parse().unwrap();
        assert_eq!(out.status.code(), Some(code), "{name}: exit code");
        let mut made: Vec<String> =
            std::fs::read_dir(&scratch).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        made.sort();
        let files = golden.join(format!("{name}.files"));
        let mut want_files: Vec<String> = if files.exists() {
            std::fs::read_dir(&files).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect()
        } else {
            Vec::new()
        };
        want_files.sort();
        assert_eq!(made, want_files, "{name}: files made");
        for f in &made {
            let (ours, real) = (read(&scratch.join(f)), read(&files.join(f)));
            if f.ends_with(".oct") {
                assert!(ours == real, "{name}: octree {f} differs");
            } else {
                assert!(mask_temp(&ours) == mask_temp(&real), "{name}: {f} differs");
            }
        }
        std::fs::remove_dir_all(&scratch).unwrap();
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} cases ran");
}

/// blinds.rad's `!pkgBSDF -s blinds20c.xml | xform …` with only our tools
/// on PATH (and the system's shell): our oconv must make real oconv's
/// octree of the scene.
#[test]
fn blinds_scene_runs_on_our_tools() {
    let shared = shared_renders();
    if !shared.join("blinds.rad").exists() {
        println!("skipping: ../shared/radiance-tests is absent");
        return;
    }
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_pkgBSDF")).parent().unwrap().to_path_buf();
    let out = Command::new(env!("CARGO_BIN_EXE_oconv"))
        .arg("blinds.rad")
        .current_dir(&shared)
        .env("PATH", format!("{}:/usr/bin:/bin", bin_dir.display()))
        .output()
        .unwrap();
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
    assert!(out.status.success());
    assert!(out.stdout == read(&data_dir().join("golden/blinds_scene.oct")), "octree of blinds.rad differs");
}

#[test]
fn temp_names_are_masked() {
    assert_eq!(mask_temp(b"## mgf2rad /tmp/rtA1b2C3 ###"), "## mgf2rad /tmp/rtXXXXXX ###");
    assert_eq!(mask_temp(b"/tmp/rt12"), "/tmp/rt12");
}

mod fuzz {
    use proptest::prelude::*;

    fn load(bytes: &[u8]) -> Result<radiance::pkgbsdf::xml::Bsdf, radiance::pkgbsdf::xml::SdError> {
        let path = std::env::temp_dir().join(format!("pkgbsdf-fuzz-{}.xml", std::process::id()));
        std::fs::write(&path, bytes).unwrap();
        let r = radiance::pkgbsdf::xml::load(path.to_str().unwrap(), "fuzz");
        std::fs::remove_file(&path).unwrap();
        r
    }

    /// A BSDF file with geometry and a back reflection matrix whose parts
    /// are picked at random.
    fn document() -> impl Strategy<Value = String> {
        let unit = prop::sample::select(vec!["Meter", "inch", "Furlong", ""]);
        let basis = prop::sample::select(vec!["LBNL/Klems Quarter", "LBNL/Klems Half", "Tiny", "None"]);
        let structure = prop::sample::select(vec!["Rows", "Columns", "TensorTree3", ""]);
        let values = prop::collection::vec(-1.0f64..2.0, 0..50);
        (unit, basis, structure, values, -1.0f64..2.0).prop_map(|(unit, basis, structure, values, width)| {
            let data: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
            format!(
                "<WindowElement><FileType>BSDF</FileType><Optical><Layer><Material><Name>n</Name>\
                 <Width unit=\"{unit}\">{width}</Width><Height>1</Height></Material>\
                 <Geometry format=\"MGF\"><MGFblock unit=\"{unit}\">v a =</MGFblock></Geometry>\
                 <DataDefinition><IncidentDataStructure>{structure}</IncidentDataStructure>\
                 <AngleBasis><AngleBasisName>Tiny</AngleBasisName><AngleBasisBlock><nPhis>1</nPhis>\
                 <ThetaBounds><UpperTheta>10</UpperTheta></ThetaBounds></AngleBasisBlock></AngleBasis></DataDefinition>\
                 <WavelengthData><Wavelength>Visible</Wavelength><WavelengthDataBlock>\
                 <WavelengthDataDirection>Reflection Front</WavelengthDataDirection>\
                 <ColumnAngleBasis>{basis}</ColumnAngleBasis><RowAngleBasis>{basis}</RowAngleBasis>\
                 <ScatteringData>{}</ScatteringData></WavelengthDataBlock></WavelengthData></Layer></Optical></WindowElement>",
                data.join(" ")
            )
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn arbitrary_bytes_load_or_fail(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
            if let Err(e) = load(&bytes) {
                prop_assert!(e.report().ends_with('\n'));
            }
        }

        #[test]
        fn arbitrary_documents_load_or_fail(doc in document()) {
            match load(doc.as_bytes()) {
                Ok(b) => prop_assert!(b.mgf.is_some()),
                Err(e) => prop_assert!(!e.report().is_empty()),
            }
        }
    }
}
