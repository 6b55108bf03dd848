//! The function language against real Radiance: every line of
//! tests/data/cal/expressions.txt (made by regenerate.sh with the oracle's
//! rcalc and rtrace) evaluated by ours, compared within printing precision.

use radiance::cal::{Calc, Evaluator, Slots, RAYINIT_CAL};

fn ours(mode: &str, expr: &str) -> Result<f64, String> {
    let text = if expr.contains("$1") { expr.to_string() } else { format!("$1={expr}") };
    let mut calc = match mode {
        "n" => Calc::rcalc(false),
        "f" => Calc::rcalc(true),
        "r" => {
            let mut c = Calc::rcalc(false);
            c.compile_str(RAYINIT_CAL, Some("rayinit.cal")).map_err(|e| e.message)?;
            c
        }
        "t" => {
            let mut c = Calc::for_renderer_builtin().map_err(|e| e.message)?;
            let e = c.compile_expr(expr, "brightfunc \"p\"").map_err(|e| e.message)?;
            let host = Slots { chan: vec![0.0; 28], args: vec![0.25, 7.0] };
            let mut ev = Evaluator::new(&c);
            return ev.eval(&e, &host).map_err(|e| e.message);
        }
        _ => return Err(format!("bad mode {mode}")),
    };
    calc.compile_str(&text, None).map_err(|e| e.message)?;
    let e = calc.outputs().iter().find(|o| o.0 == 1).map(|o| o.1.clone()).ok_or("no $1")?;
    let mut ev = Evaluator::new(&calc);
    ev.eval(&e, &Slots::default()).map_err(|e| e.message)
}

#[test]
fn expressions_match_radiance() {
    radiance::error::set_warnings(false);
    let table = include_str!("data/cal/expressions.txt");
    let mut bad = Vec::new();
    let mut count = 0;
    for line in table.lines() {
        let f: Vec<&str> = line.split('\t').collect();
        assert_eq!(f.len(), 3, "bad line {line:?}");
        let (mode, expr, want) = (f[0], f[1], f[2]);
        count += 1;
        let got = ours(mode, expr);
        let ok = match (want, &got) {
            ("error", r) => r.is_err(),
            (_, Err(_)) => false,
            ("nan" | "-nan", Ok(v)) => v.is_nan(),
            (w, Ok(v)) => match w.parse::<f64>() {
                Ok(w) if w.is_infinite() => *v == w,
                Ok(w) => {
                    // rcalc prints 9 significant digits; rtrace 7 of a float.
                    let rel = if mode == "t" { 1e-6 } else { 1e-8 };
                    (v - w).abs() <= rel * w.abs().max(1e-30) + if mode == "t" { 1e-9 } else { 0.0 }
                }
                Err(_) => false,
            },
        };
        if !ok {
            bad.push(format!("{mode} {expr}: radiance {want}, ours {got:?}"));
        }
    }
    assert!(count >= 150, "only {count} expressions");
    assert!(bad.is_empty(), "{} mismatches:\n{}", bad.len(), bad.join("\n"));
}
