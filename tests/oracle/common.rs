//! Shared code of the oracle comparisons (tests/oracle_rtrace.rs, the live
//! suite against real Radiance, and tests/golden_rtrace.rs, the offline one
//! against outputs real Radiance made earlier): the scenes, the settings,
//! running commands, parsing rtrace's ascii output and the statistics.
//!
//! Each test file includes this with `#[path = "oracle/common.rs"] mod common;`;
//! not every test uses every item.
#![allow(dead_code)]

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Acceptance for our tools against real Radiance: median and 95th
/// percentile of the per-ray relative error (see [`rel_errors`]).
pub const MEDIAN_LIMIT: f64 = 0.01;
pub const P95_LIMIT: f64 = 0.05;
/// "Identical" for results that must not depend on which octree was used,
/// or on the order rays are traced in: rtrace prints 7 significant digits,
/// so this allows a one-unit difference in the last printed digit and no more.
pub const IDENTICAL_LIMIT: f64 = 2e-6;
/// The relative-error floor, as a fraction of the median of the positive
/// reference values of the ray set (see [`rel_errors`]).
pub const FLOOR_FRACTION: f64 = 0.01;

pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `../shared` beside the repository, when it is there.
pub fn shared_dir() -> Option<PathBuf> {
    let p = repo_root().join("..").join("shared");
    p.is_dir().then_some(p)
}

/// A scene to compare: its `.rad` files (given to oconv, relative to `dir`,
/// where oconv and rtrace run), its ray files and its extra options.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub dir: PathBuf,
    pub rad_files: Vec<String>,
    pub primary: PathBuf,
    pub irradiance: PathBuf,
    /// Options added to every rtrace run of this scene (`rtrace.opt`).
    pub extra: Vec<String>,
    /// Additional option sets (`variants`), run with the first setting.
    pub variants: Vec<Setting>,
}

/// A named set of rtrace options.
#[derive(Clone, Debug)]
pub struct Setting {
    pub name: String,
    pub opts: Vec<String>,
}

fn read_words_file(path: &Path) -> Vec<Vec<String>> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Vec::new();
    };
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(String::from).collect())
        .collect()
}

fn read_settings(path: &Path) -> Vec<Setting> {
    read_words_file(path)
        .into_iter()
        .map(|mut w| {
            let name = w.remove(0);
            Setting { name, opts: w }
        })
        .collect()
}

/// The deterministic settings of tests/oracle/settings.txt.
pub fn settings() -> Vec<Setting> {
    let s = read_settings(&repo_root().join("tests/oracle/settings.txt"));
    assert!(!s.is_empty(), "tests/oracle/settings.txt lists no settings");
    s
}

/// Our scenes (every radiance-scenes/NAME/scene.rad), then the Cornell box
/// of ../shared/radiance-tests when it is there (with a notice when not).
pub fn scenes() -> Vec<Scene> {
    let root = repo_root();
    let mut names: Vec<String> = std::fs::read_dir(root.join("radiance-scenes"))
        .expect("radiance-scenes/ is missing")
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("scene.rad").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut out: Vec<Scene> = names
        .into_iter()
        .map(|name| {
            let dir = root.join("radiance-scenes").join(&name);
            Scene {
                extra: read_words_file(&dir.join("rtrace.opt")).concat(),
                variants: read_settings(&dir.join("variants")),
                primary: dir.join("primary.rays"),
                irradiance: dir.join("irradiance.rays"),
                rad_files: vec!["scene.rad".into()],
                name,
                dir,
            }
        })
        .collect();
    assert!(
        out.len() >= 4,
        "expected at least 4 scenes in radiance-scenes/"
    );
    match shared_dir().map(|s| s.join("radiance-tests/cornell_box")) {
        Some(dir) if dir.join("cornell.rad").is_file() => {
            let rays = root.join("tests/oracle/cornell");
            out.push(Scene {
                name: "cornell".into(),
                dir,
                rad_files: vec!["cornell.rad".into()],
                primary: rays.join("primary.rays"),
                irradiance: rays.join("irradiance.rays"),
                extra: Vec::new(),
                variants: Vec::new(),
            });
        }
        _ => println!(
            "skipping the Cornell box: ../shared/radiance-tests/cornell_box/cornell.rad is absent"
        ),
    }
    out
}

/// Which rays of a scene: camera rays with -ov, or -I irradiance points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Primary,
    Irradiance,
}

impl Kind {
    pub const ALL: [Kind; 2] = [Kind::Primary, Kind::Irradiance];
    pub fn name(self) -> &'static str {
        match self {
            Kind::Primary => "primary",
            Kind::Irradiance => "irradiance",
        }
    }
    pub fn rays(self, scene: &Scene) -> &Path {
        match self {
            Kind::Primary => &scene.primary,
            Kind::Irradiance => &scene.irradiance,
        }
    }
}

/// One rtrace run of a scene: a setting (or a variant on top of the first
/// setting) and a kind of rays.
#[derive(Clone, Debug)]
pub struct Case {
    /// File-name-safe label, e.g. `ds0.primary` or `ds0-bv-.irradiance`.
    pub label: String,
    pub kind: Kind,
    /// Full rtrace option list, before the octree.
    pub opts: Vec<String>,
}

/// Every case of a scene: each setting × kind, then each variant × kind.
pub fn cases(scene: &Scene) -> Vec<Case> {
    let settings = settings();
    let mut runs: Vec<(String, Vec<String>)> = settings
        .iter()
        .map(|s| (s.name.clone(), s.opts.clone()))
        .collect();
    for v in &scene.variants {
        let mut opts = settings[0].opts.clone();
        opts.extend(v.opts.iter().cloned());
        runs.push((format!("{}{}", settings[0].name, v.name), opts));
    }
    let mut out = Vec::new();
    for (name, opts) in runs {
        for kind in Kind::ALL {
            let mut o: Vec<String> = vec!["-h-".into(), "-ov".into()];
            if kind == Kind::Irradiance {
                o.push("-I+".into());
            }
            o.extend(opts.iter().cloned());
            o.extend(scene.extra.iter().cloned());
            out.push(Case {
                label: format!("{name}.{}", kind.name()),
                kind,
                opts: o,
            });
        }
    }
    out
}

/// A pair of oconv and rtrace programs with the environment they need.
#[derive(Clone, Debug)]
pub struct Tools {
    pub label: &'static str,
    pub oconv: PathBuf,
    pub rtrace: PathBuf,
    pub env: Vec<(String, String)>,
}

/// Real Radiance: `$RADIANCE_ORACLE_BIN` if set, else the folder
/// ../shared/tools/radiance-oracle installs into, if it is there.
pub fn oracle() -> Option<Tools> {
    let bin = match std::env::var_os("RADIANCE_ORACLE_BIN") {
        Some(b) => PathBuf::from(b),
        None => {
            let version =
                std::env::var("PYRADIANCE_VERSION").unwrap_or_else(|_| "1.3.1".to_string());
            let base = match std::env::var_os("RADIANCE_ORACLE_DIR") {
                Some(d) => PathBuf::from(d),
                None => {
                    let cache = std::env::var_os("XDG_CACHE_HOME")
                        .map(PathBuf::from)
                        .or_else(|| {
                            std::env::var_os("HOME").map(|h| Path::new(&h).join(".cache"))
                        })?;
                    cache.join("radiance-oracle")
                }
            };
            base.join(version).join("pyradiance/bin")
        }
    };
    if !bin.join("rtrace").is_file() || !bin.join("oconv").is_file() {
        if std::env::var_os("RADIANCE_ORACLE_BIN").is_some() {
            panic!(
                "RADIANCE_ORACLE_BIN={} holds no rtrace and oconv",
                bin.display()
            );
        }
        return None;
    }
    let lib = bin.parent().unwrap().join("lib");
    Some(Tools {
        label: "real",
        oconv: bin.join("oconv"),
        rtrace: bin.join("rtrace"),
        env: vec![("RAYPATH".into(), format!(".:{}", lib.display()))],
    })
}

/// The tools under test. Normally our oconv and rtrace as Cargo built them
/// for this test (an error, with the reason, while either binary is not part
/// of the package yet). Two overrides, for checking the harness itself:
/// `ORACLE_SELF_TEST=1` uses real Radiance (every comparison must then be
/// exact), and `ORACLE_OURS_BIN=DIR` uses DIR/oconv and DIR/rtrace (e.g. a
/// build of another branch, or wrappers that perturb the results).
pub fn ours() -> Result<Tools, String> {
    if std::env::var("ORACLE_SELF_TEST").is_ok_and(|v| v == "1") {
        let real = oracle().ok_or("ORACLE_SELF_TEST=1 needs real Radiance installed")?;
        println!("ORACLE_SELF_TEST=1: real Radiance stands in for ours");
        return Ok(Tools {
            label: "real-as-ours",
            ..real
        });
    }
    if let Some(dir) = std::env::var_os("ORACLE_OURS_BIN") {
        let dir = PathBuf::from(dir);
        println!(
            "ORACLE_OURS_BIN: testing {}/oconv and rtrace",
            dir.display()
        );
        let env = oracle().map(|o| o.env).unwrap_or_default();
        return Ok(Tools {
            label: "ours-bin",
            oconv: dir.join("oconv"),
            rtrace: dir.join("rtrace"),
            env,
        });
    }
    let oconv = option_env!("CARGO_BIN_EXE_oconv");
    let rtrace = option_env!("CARGO_BIN_EXE_rtrace");
    match (oconv, rtrace) {
        (Some(o), Some(r)) => Ok(Tools {
            label: "ours",
            oconv: o.into(),
            rtrace: r.into(),
            env: vec![("RAYPATH".into(), ".".into())],
        }),
        _ => Err(format!(
            "our binaries are not built: oconv {}, rtrace {} (they must be [[bin]] targets \
             named oconv and rtrace in Cargo.toml)",
            if oconv.is_some() {
                "present"
            } else {
                "MISSING"
            },
            if rtrace.is_some() {
                "present"
            } else {
                "MISSING"
            }
        )),
    }
}

/// Runs `program args` in `cwd` with `stdin` fed in; stdout on success.
pub fn run(
    program: &Path,
    args: &[String],
    cwd: &Path,
    env: &[(String, String)],
    stdin: &[u8],
) -> Result<Vec<u8>, String> {
    let describe = || format!("{} {}", program.display(), args.join(" "));
    let mut child = Command::new(program)
        .args(args)
        .current_dir(cwd)
        .envs(env.iter().map(|(k, v)| (k, v)))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", describe()))?;
    let mut pipe = child.stdin.take().unwrap();
    let input = stdin.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = pipe.write_all(&input);
    });
    let out = child
        .wait_with_output()
        .map_err(|e| format!("{}: {e}", describe()))?;
    let _ = writer.join();
    if !out.status.success() {
        return Err(format!(
            "{} (in {}) failed with {}:\n{}",
            describe(),
            cwd.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(out.stdout)
}

/// `oconv <rad files>` in the scene's folder, written to `out`.
pub fn oconv(tools: &Tools, scene: &Scene, out: &Path) -> Result<(), String> {
    let bytes = run(&tools.oconv, &scene.rad_files, &scene.dir, &tools.env, b"")?;
    if bytes.is_empty() {
        return Err(format!(
            "{} oconv wrote an empty octree for {}",
            tools.label, scene.name
        ));
    }
    std::fs::write(out, bytes).map_err(|e| format!("{}: {e}", out.display()))
}

/// rtrace with the case's options on `octree` (an absolute path), run in
/// the scene's folder so that a non-frozen octree finds its scene files.
pub fn rtrace(
    tools: &Tools,
    scene: &Scene,
    case: &Case,
    octree: &Path,
    rays: &[u8],
) -> Result<Vec<[f64; 3]>, String> {
    let mut args = case.opts.clone();
    args.push(octree.display().to_string());
    let out = run(&tools.rtrace, &args, &scene.dir, &tools.env, rays)?;
    let text = String::from_utf8(out).map_err(|_| "rtrace output is not text".to_string())?;
    parse_values(&text).map_err(|e| format!("{} rtrace {}: {e}", tools.label, case.label))
}

/// Parses `-h- -ov` ascii output: three numbers per line (each followed by
/// a TAB in Radiance's format; any whitespace is accepted here).
pub fn parse_values(text: &str) -> Result<Vec<[f64; 3]>, String> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|w| {
                    w.parse::<f64>()
                        .map_err(|_| format!("line {}: bad number {w:?}", i + 1))
                })
                .collect::<Result<_, _>>()?;
            match v[..] {
                [a, b, c] => Ok([a, b, c]),
                _ => Err(format!(
                    "line {}: expected 3 values, got {}: {l:?}",
                    i + 1,
                    v.len()
                )),
            }
        })
        .collect()
}

/// Reads a ray file and returns its bytes, and the same rays in reverse order.
pub fn ray_bytes(path: &Path) -> (Vec<u8>, Vec<u8>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read ray file {}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let mut rev = lines.clone();
    rev.reverse();
    (
        (lines.join("\n") + "\n").into_bytes(),
        (rev.join("\n") + "\n").into_bytes(),
    )
}

/// Per-ray relative errors of `test` against `reference`: for each ray,
/// the largest over R, G, B of |test − ref| / max(|ref|, floor), where the
/// floor is FLOOR_FRACTION × the median of all positive reference
/// components of the ray set (so values near zero — shadows, black
/// surfaces — are compared on the scale of the scene, not on their own).
/// Returns the errors and the floor used.
pub fn rel_errors(reference: &[[f64; 3]], test: &[[f64; 3]]) -> Result<(Vec<f64>, f64), String> {
    if reference.len() != test.len() {
        return Err(format!(
            "ray count differs: reference {} values, test {}",
            reference.len(),
            test.len()
        ));
    }
    let mut pos: Vec<f64> = reference
        .iter()
        .flatten()
        .copied()
        .filter(|v| *v > 0.0)
        .collect();
    pos.sort_by(f64::total_cmp);
    let floor = if pos.is_empty() {
        1e-9
    } else {
        (FLOOR_FRACTION * pos[pos.len() / 2]).max(1e-9)
    };
    let errs = reference
        .iter()
        .zip(test)
        .map(|(r, t)| {
            (0..3)
                .map(|c| {
                    let e = (t[c] - r[c]).abs() / r[c].abs().max(floor);
                    if e.is_nan() { f64::INFINITY } else { e }
                })
                .fold(0.0, f64::max)
        })
        .collect();
    Ok((errs, floor))
}

/// Summary of a comparison.
#[derive(Clone, Debug)]
pub struct Stats {
    pub n: usize,
    pub floor: f64,
    pub median: f64,
    pub p95: f64,
    pub max: f64,
    /// Index of the worst ray (line number − 1 in the ray file).
    pub worst: usize,
    /// Rays whose error exceeds 5 %.
    pub over5: usize,
}

/// Nearest-rank percentile of sorted values, `q` in [0, 1].
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

pub fn stats(reference: &[[f64; 3]], test: &[[f64; 3]]) -> Result<Stats, String> {
    let (errs, floor) = rel_errors(reference, test)?;
    let mut sorted = errs.clone();
    sorted.sort_by(f64::total_cmp);
    let (worst, max) =
        errs.iter().copied().enumerate().fold(
            (0, 0.0),
            |(wi, wm), (i, e)| if e > wm { (i, e) } else { (wi, wm) },
        );
    Ok(Stats {
        n: errs.len(),
        floor,
        median: percentile(&sorted, 0.5),
        p95: percentile(&sorted, 0.95),
        max,
        worst,
        over5: errs.iter().filter(|e| **e > 0.05).count(),
    })
}

/// What a comparison must satisfy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Criterion {
    /// median ≤ 1 %, p95 ≤ 5 % (our tools against real Radiance).
    Accept,
    /// every ray within IDENTICAL_LIMIT (octree crossings, ray order).
    Identical,
}

impl Criterion {
    pub fn passes(self, s: &Stats) -> bool {
        match self {
            Criterion::Accept => s.median <= MEDIAN_LIMIT && s.p95 <= P95_LIMIT,
            Criterion::Identical => s.max <= IDENTICAL_LIMIT,
        }
    }
}

/// Rows of a per-scene table; collects failures.
#[derive(Default)]
pub struct Table {
    rows: Vec<String>,
    pub failures: Vec<String>,
}

impl Table {
    pub fn header() -> String {
        format!(
            "{:<22} {:<34} {:>5} {:>10} {:>10} {:>10} {:>6} {:>10}  {}",
            "case", "comparison", "rays", "median", "p95", "max", "worst", "floor", "result"
        )
    }

    /// Adds a row for `test` against `reference` under `criterion`.
    pub fn add(
        &mut self,
        scene: &str,
        case: &str,
        what: &str,
        reference: &[[f64; 3]],
        test: &[[f64; 3]],
        criterion: Criterion,
    ) {
        match stats(reference, test) {
            Ok(s) => {
                let ok = criterion.passes(&s);
                let mut row = format!(
                    "{:<22} {:<34} {:>5} {:>10.3e} {:>10.3e} {:>10.3e} {:>6} {:>10.3e}  {}",
                    case,
                    what,
                    s.n,
                    s.median,
                    s.p95,
                    s.max,
                    s.worst + 1,
                    s.floor,
                    if ok { "ok" } else { "FAIL" }
                );
                if !ok {
                    let r = reference[s.worst];
                    let t = test[s.worst];
                    let _ = write!(
                        row,
                        " (ray {}: ref {:e} {:e} {:e}, got {:e} {:e} {:e})",
                        s.worst + 1,
                        r[0],
                        r[1],
                        r[2],
                        t[0],
                        t[1],
                        t[2]
                    );
                    self.failures.push(format!("{scene} {case} {what}: {row}"));
                }
                self.rows.push(row);
            }
            Err(e) => self.error(scene, case, what, &e),
        }
    }

    pub fn error(&mut self, scene: &str, case: &str, what: &str, e: &str) {
        self.rows.push(format!("{case:<22} {what:<34} ERROR: {e}"));
        self.failures.push(format!("{scene} {case} {what}: {e}"));
    }

    pub fn print(&self, title: &str) {
        println!("\n== {title}");
        println!("{}", Self::header());
        for r in &self.rows {
            println!("{r}");
        }
    }
}

/// A scratch folder for one test's octrees, under Cargo's target tmp dir.
pub fn scratch(test: &str) -> PathBuf {
    let d =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{test}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}
