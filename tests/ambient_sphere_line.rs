//! Ward & Heckbert's Fig. 1c/1d on radiance-scenes/sphere_line: the
//! irradiance along a line on a floor under a sphere lit by a uniform sky,
//! from the irradiance cache with and without the gradient terms (the same
//! records), against a brute-force reference (-aa 0, many divisions) and
//! the exact value: the sphere (centre height H, radius R) lies wholly above
//! the floor, so its form factor from a floor point at centre distance D is
//! R²·H/D³ and E = π(1 − R²H/D³) (the sphere is black at -ab 1).
//!
//! With `SPHERE_LINE_PLOT=file.png` it also draws the three curves and
//! prints the table that docs/irradiance-gradients.md quotes.

use radiance::ambient::AmbientRecord;
use radiance::render::options::ModifierList;
use radiance::render::{open_tracer, RayTracer, RenderOptions, Renderer, Request};
use radiance::Vec3;
use std::path::PathBuf;

/// Points along the line y = Y, z = 0, x from X0 to X1.
const POINTS: usize = 121;
const X0: f64 = -2.4;
const X1: f64 = 2.4;
const Y: f64 = 0.15;
/// The sphere of sphere_line.rad.
const CENTRE: Vec3 = Vec3::new(0.0, 0.0, 0.9);
const RADIUS: f64 = 0.8;

fn exact(p: Vec3) -> f64 {
    let d = (CENTRE - p).length();
    std::f64::consts::PI * (1.0 - RADIUS * RADIUS * CENTRE.z / (d * d * d))
}

fn octree(tag: &str) -> PathBuf {
    let dir: PathBuf = [env!("CARGO_MANIFEST_DIR"), "radiance-scenes", "sphere_line"].iter().collect();
    let scene = dir.join("sphere_line.rad").display().to_string();
    let bytes = radiance::oconv::oconv(&["oconv".into(), scene.clone()], &Default::default(), &[scene]).unwrap();
    let out = std::env::temp_dir().join(format!("sphere_line_{tag}_{}.oct", std::process::id()));
    std::fs::write(&out, bytes).unwrap();
    out
}

fn options(aa: f64, ad: i32, asamp: i32, no_gradients: bool) -> RenderOptions {
    RenderOptions {
        ambient_bounces: 1,
        ambient_accuracy: aa,
        ambient_divisions: ad,
        ambient_super_samples: asamp,
        no_gradients,
        ..RenderOptions::rtrace_defaults()
    }
}

fn line() -> Vec<Vec3> {
    (0..POINTS).map(|i| Vec3::new(X0 + (X1 - X0) * i as f64 / (POINTS - 1) as f64, Y, 0.0)).collect()
}

/// Irradiance (mean channel) at each point, traced in order on one thread.
fn irradiance(r: &Renderer, pts: &[Vec3], seed0: u64) -> Vec<f64> {
    let req = Request { shade: true, irradiance_at_point: true, ..Default::default() };
    pts.iter()
        .enumerate()
        .map(|(i, &p)| {
            let v = r.trace(p, Vec3::Z, &req, seed0 + i as u64).primary.value;
            (v.x + v.y + v.z) / 3.0
        })
        .collect()
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / a.len() as f64).sqrt()
}

struct Study {
    exact: Vec<f64>,
    reference: Vec<f64>,
    with_gradients: Vec<f64>,
    without_gradients: Vec<f64>,
    records: Vec<AmbientRecord>,
}

fn study(oct: &str, aa: f64) -> Study {
    let pts = line();
    // Placement pass: the cache fills as the line is traced.
    let place = open_tracer(oct, &options(aa, 1024, 512, false)).unwrap();
    irradiance(&place, &pts, 0);
    let records = place.scene.ambient.records();
    // Evaluation with exactly those records, with and without gradients.
    let eval = |no_gradients: bool| {
        let r = open_tracer(oct, &options(aa, 1024, 512, no_gradients)).unwrap();
        for rec in &records {
            r.scene.ambient.add_loaded(*rec);
        }
        let v = irradiance(&r, &pts, 1_000_000);
        assert_eq!(r.scene.ambient.len(), records.len(), "no new records may be needed");
        v
    };
    let with_gradients = eval(false);
    let without_gradients = eval(true);
    // Brute force: no cache, 4096 divisions.
    let brute = open_tracer(oct, &options(0.0, 4096, 0, false)).unwrap();
    let reference = irradiance(&brute, &pts, 2_000_000);
    let exact = pts.iter().map(|&p| exact(p)).collect();
    Study { exact, reference, with_gradients, without_gradients, records }
}

#[test]
fn gradients_halve_the_error_along_the_line() {
    let oct = octree("line");
    let s = study(&oct.display().to_string(), 0.2);
    std::fs::remove_file(&oct).ok();
    let eg = rms(&s.with_gradients, &s.exact);
    let en = rms(&s.without_gradients, &s.exact);
    let eb = rms(&s.reference, &s.exact);
    let mean = s.exact.iter().sum::<f64>() / s.exact.len() as f64;
    println!("brute force (-aa 0 -ad 4096) vs exact: RMS {eb:.4} ({:.2} %)", 100.0 * eb / mean);
    println!(
        "vs brute force: with gradients {:.4}, without {:.4}",
        rms(&s.with_gradients, &s.reference),
        rms(&s.without_gradients, &s.reference)
    );
    println!(
        "-aa 0.2: {} records; RMS error with gradients {:.4} ({:.2} %), without {:.4} ({:.2} %), ratio {:.2}",
        s.records.len(),
        eg,
        100.0 * eg / mean,
        en,
        100.0 * en / mean,
        eg / en
    );
    // The unbiased calculation agrees with the exact irradiance.
    assert!(eb < 0.003 * mean, "brute force vs exact: {eb}");
    assert!(s.records.len() >= 5);
    assert!(eg <= 0.5 * en, "with gradients {eg}, without {en}");
    if let Ok(path) = std::env::var("SPHERE_LINE_PLOT") {
        plot(&s, &path);
    }
}

/// Draw exact (black), brute force (green), with gradients (blue), without (red) and the
/// record positions (grey ticks) into a PNG.
fn plot(s: &Study, path: &str) {
    let (w, h) = (900u32, 520u32);
    let (left, right, top, bottom) = (60.0, 20.0, 20.0, 50.0);
    let mut img = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    let ymin = s.exact.iter().chain(&s.with_gradients).chain(&s.without_gradients).cloned().fold(f64::MAX, f64::min);
    let ymin = (ymin * 10.0).floor() / 10.0 - 0.1;
    let ymax = std::f64::consts::PI + 0.1;
    let px = |x: f64| left + (x - X0) / (X1 - X0) * (w as f64 - left - right);
    let py = |y: f64| top + (ymax - y) / (ymax - ymin) * (h as f64 - top - bottom);
    let line = |img: &mut image::RgbImage, (x0, y0): (f64, f64), (x1, y1): (f64, f64), c: [u8; 3], thick: i32| {
        let n = ((x1 - x0).abs().max((y1 - y0).abs()) as usize).max(1);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let (x, y) = (x0 + (x1 - x0) * t, y0 + (y1 - y0) * t);
            for dx in -thick / 2..=thick / 2 {
                for dy in -thick / 2..=thick / 2 {
                    let (xi, yi) = (x.round() as i32 + dx, y.round() as i32 + dy);
                    if xi >= 0 && yi >= 0 && (xi as u32) < w && (yi as u32) < h {
                        img.put_pixel(xi as u32, yi as u32, image::Rgb(c));
                    }
                }
            }
        }
    };
    // Axes and grid: x every 0.5, y every 0.5.
    let grey = [200, 200, 200];
    let mut x = X0;
    while x <= X1 + 1e-9 {
        line(&mut img, (px(x), py(ymin)), (px(x), py(ymax)), grey, 1);
        x += 0.4;
    }
    let mut y = (ymin * 2.0).ceil() / 2.0;
    while y <= ymax {
        line(&mut img, (px(X0), py(y)), (px(X1), py(y)), grey, 1);
        y += 0.5;
    }
    line(&mut img, (px(X0), py(ymin)), (px(X1), py(ymin)), [0, 0, 0], 1);
    line(&mut img, (px(X0), py(ymin)), (px(X0), py(ymax)), [0, 0, 0], 1);
    // Record positions near the line.
    for r in &s.records {
        if (r.pos.y - Y).abs() < 0.05 && r.pos.x >= X0 && r.pos.x <= X1 {
            line(&mut img, (px(r.pos.x), py(ymin)), (px(r.pos.x), py(ymin) + 12.0), [90, 90, 90], 2);
        }
    }
    let xs: Vec<f64> = line_x();
    for (vals, c, t) in
        [(&s.exact, [0, 0, 0], 3), (&s.reference, [40, 170, 60], 1), (&s.without_gradients, [220, 40, 30], 2), (&s.with_gradients, [30, 80, 230], 2)]
    {
        for k in 1..xs.len() {
            line(&mut img, (px(xs[k - 1]), py(vals[k - 1])), (px(xs[k]), py(vals[k])), c, t);
        }
    }
    img.save(path).unwrap();
    println!("plot: {path}; y axis {ymin:.1} .. {ymax:.2} (grid 0.5), x axis {X0} .. {X1} (grid 0.4)");
    println!("| x | exact | brute force | with gradients | without gradients |");
    println!("|---|---|---|---|---|");
    for (k, x) in xs.iter().enumerate().step_by(10) {
        println!(
            "| {x:.2} | {:.4} | {:.4} | {:.4} | {:.4} |",
            s.exact[k], s.reference[k], s.with_gradients[k], s.without_gradients[k]
        );
    }
}

fn line_x() -> Vec<f64> {
    line().iter().map(|p| p.x).collect()
}

/// Irradiance at a few floor points, cached at default settings and brute
/// force, with `edit` applied to both.
fn compare_at(oct: &str, pts: &[Vec3], edit: impl Fn(&mut RenderOptions)) -> (Vec<f64>, Vec<f64>) {
    let mut cached = RenderOptions { ambient_bounces: 2, ..RenderOptions::rtrace_defaults() };
    edit(&mut cached);
    let mut brute = RenderOptions { ambient_accuracy: 0.0, ambient_divisions: 4096, ambient_super_samples: 0, ..cached.clone() };
    edit(&mut brute);
    brute.ambient_accuracy = 0.0;
    let c = irradiance(&open_tracer(oct, &cached).unwrap(), pts, 0);
    let b = irradiance(&open_tracer(oct, &brute).unwrap(), pts, 10);
    (c, b)
}

#[test]
fn two_bounces_and_ambient_exclusion() {
    let oct = octree("bounces");
    let oct_s = oct.display().to_string();
    let pts = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.6, 0.2, 0.0), Vec3::new(1.5, -0.3, 0.0)];
    // -ab 2: the sphere, lit by the sky, brightens the floor under it.
    let (c2, b2) = compare_at(&oct_s, &pts, |_| {});
    let one: Vec<f64> = pts.iter().map(|&p| exact(p)).collect();
    for k in 0..pts.len() {
        assert!(b2[k] > one[k] * 1.002, "second bounce adds light: {} vs {}", b2[k], one[k]);
        assert!((c2[k] - b2[k]).abs() < 0.02 * b2[k], "cached {} vs brute force {}", c2[k], b2[k]);
    }
    // -ae grey: surfaces hit by the first bounce get no ambient (the -I
    // point has no surface, so it still samples): -ab 2 gives exactly the
    // -ab 1 numbers, from the same random draws.
    let exclude = |o: &mut RenderOptions| o.ambient_modifiers = ModifierList::Exclude(vec!["grey".into()]);
    let ab1 = |o: &mut RenderOptions| o.ambient_bounces = 1;
    let (ce, be) = compare_at(&oct_s, &pts, exclude);
    let (c1, b1) = compare_at(&oct_s, &pts, ab1);
    assert_eq!((ce, be), (c1, b1));
    // -ai grey includes it: back to two bounces.
    let (ci, _) = compare_at(&oct_s, &pts, |o| o.ambient_modifiers = ModifierList::Include(vec!["grey".into()]));
    assert_eq!(ci, c2);
    std::fs::remove_file(&oct).ok();
}
