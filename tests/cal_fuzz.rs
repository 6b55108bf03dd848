//! Random and mutated function-language text: the parser and evaluator
//! give values or errors, never a panic, and stop.

use proptest::prelude::*;
use radiance::cal::{Calc, Evaluator, Slots, RAYINIT_CAL};

const SEEDS: &str = include_str!("data/cal/expressions.txt");

/// Compile text and evaluate every output and every name defined.
fn run(text: &str, fold: bool) {
    let mut calc = Calc::rcalc(fold);
    let _ = calc.compile_str(text, Some("fuzz.cal"));
    let _ = calc.compile_expr(text, "fuzz");
    let names: Vec<String> = text
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
        .filter(|w| w.chars().next().is_some_and(|c| c.is_ascii_alphabetic()))
        .map(str::to_string)
        .collect();
    let host = Slots { chan: vec![0.5; 30], args: vec![1.0, -2.0, 3.0] };
    let mut ev = Evaluator::new(&calc);
    ev.set_call_limit(20_000);
    for (_, e) in calc.outputs() {
        let _ = ev.eval(e, &host);
    }
    for n in &names {
        if let Some(s) = calc.lookup(n) {
            let _ = ev.variable(s, &host);
            let _ = ev.call(s, &[0.25, 2.0, -1.0], &host);
        }
        ev.next_frame();
    }
}

fn seed_lines() -> Vec<String> {
    SEEDS.lines().filter_map(|l| l.split('\t').nth(1)).map(str::to_string).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_text(text in "[a-z0-9$(){}.,;:=+*/^ `eE\\-\n]{0,80}", fold in any::<bool>()) {
        radiance::error::set_warnings(false);
        run(&text, fold);
    }

    #[test]
    fn mutated_expressions(k in 0usize..10_000, edits in proptest::collection::vec((0usize..200, 0u8..128, 0u8..3), 1..6), fold in any::<bool>()) {
        radiance::error::set_warnings(false);
        let seeds = seed_lines();
        let seed = &seeds[k % seeds.len()];
        let mut bytes: Vec<u8> = format!("$1={seed}").into_bytes();
        for (pos, ch, op) in edits {
            let at = pos % (bytes.len() + 1);
            match op {
                0 => bytes.insert(at, ch),
                1 if at < bytes.len() => { bytes.remove(at); }
                _ if at < bytes.len() => bytes[at] = ch,
                _ => bytes.push(ch),
            }
        }
        run(&String::from_utf8_lossy(&bytes), fold);
    }

    #[test]
    fn mutated_rayinit(pos in 0usize..RAYINIT_CAL.len(), ch in 0u8..128, cut in any::<bool>()) {
        radiance::error::set_warnings(false);
        let mut bytes = RAYINIT_CAL.as_bytes().to_vec();
        if cut { bytes.truncate(pos) } else { bytes[pos] = ch }
        run(&String::from_utf8_lossy(&bytes), true);
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let text = format!("$1={}1{}", "(".repeat(100_000), ")".repeat(100_000));
    assert!(Calc::rcalc(false).compile_str(&text, None).is_err());
    let text = format!("$1={}", "2^".repeat(100_000) + "1");
    assert!(Calc::rcalc(false).compile_str(&text, None).is_err());
    let text = format!("$1={}1", "-(".repeat(50_000));
    assert!(Calc::rcalc(false).compile_str(&text, None).is_err());
    let mut chain = String::new();
    for i in 0..100_000 {
        chain.push_str(&format!("v{i}=v{}+1;", i + 1));
    }
    chain.push_str("v100000=0;");
    let mut calc = Calc::new();
    calc.compile_str(&chain, None).unwrap();
    let v0 = calc.lookup("v0").unwrap();
    assert!(Evaluator::new(&calc).variable(v0, &Slots::default()).is_err());
}
