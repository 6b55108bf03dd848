//! Evaluating a typical pattern expression once per ray: a marble-like
//! brightfunc (sine of position plus four octaves of turbulence) and a
//! checkerboard, with the ray variables set per ray as the renderer will.
//! Run: cargo bench --bench cal

use std::time::Instant;

use radiance::cal::{Calc, Evaluator, Slots};

const PATTERN: &str = "
veins = sin(Px*8 + 4*turbulence(Px, Py, Pz, .125));
marble = .6 + .4*veins*veins;
checker = if(sin(PI*Px/sz)*sin(PI*Py/sz), 1, .2);
sz : 0.25;
";

fn main() {
    let mut calc = match Calc::for_renderer_builtin() {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    calc.set_context("pattern");
    if let Err(e) = calc.compile_str(PATTERN, Some("pattern.cal")) {
        panic!("{e}");
    }
    let exprs = [("marble", "marble*A1"), ("checker", "checker")];
    for (name, text) in exprs {
        let e = match calc.compile_expr(text, "brightfunc \"p\"") {
            Ok(e) => e,
            Err(err) => panic!("{err}"),
        };
        let mut ev = Evaluator::new(&calc);
        let mut host = Slots { chan: vec![0.0; 28], args: vec![1.0] };
        let rays = 2_000_000u32;
        let mut state = 12345u64;
        let mut sum = 0.0;
        let start = Instant::now();
        for _ in 0..rays {
            for c in 7..=9 {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                host.chan[c] = (state >> 11) as f64 / (1u64 << 53) as f64 * 10.0;
            }
            ev.next_frame();
            sum += ev.eval(&e, &host).unwrap_or(0.0);
        }
        let ns = start.elapsed().as_nanos() as f64 / f64::from(rays);
        println!("{name:8} {ns:8.1} ns/ray  (checksum {sum:.6})");
    }
}
