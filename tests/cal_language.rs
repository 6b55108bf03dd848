//! Function-language behaviour beyond single values: messages, contexts,
//! caching per frame, host values, recursion guard.

use radiance::cal::{Calc, DefKind, Evaluator, Slots};

fn tempdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("cal_{tag}_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn syntax_errors_name_file_line_and_caret_as_rcalc() {
    // real rcalc -n -f bad.cal: "bad.cal, line 3:\n   (3 + ) ;\n        ^ unexpected character"
    let d = tempdir("syntax");
    let f = d.join("bad.cal");
    std::fs::write(&f, "a = 1;\nb = 2 *\n   (3 + ) ;\n").unwrap();
    let name = f.to_string_lossy().to_string();
    let err = Calc::rcalc(false).load_file(&name).unwrap_err();
    assert_eq!(err.message, format!("{name}, line 3:\n   (3 + ) ;\n        ^ unexpected character"));
    // rcalc -n -e: no heading, caret under the last character at the end
    let cases = [
        ("$1=2+", "$1=2+\n    ^ unexpected character"),
        ("$1=.", "$1=.\n   ^ badly formed number"),
        ("$1=1e", "$1=1e\n    ^ missing exponent"),
    ];
    for (text, want) in cases {
        assert_eq!(Calc::rcalc(false).compile_str(text, None).unwrap_err().message, want);
    }
    // rcalc -e 'x=1;$1=x/0' -n (folding on)
    let e = Calc::rcalc(true).compile_str("x=1;$1=x/0", None).unwrap_err();
    assert_eq!(e.message, "x=1;$1=x/0\n         ^ divide by zero constant");
    let e = Calc::rcalc(true).compile_str("$1=1/0", None).unwrap_err();
    assert_eq!(e.message, "$1=1/0\n     ^ bad constant expression");
    // renderer files take no output definitions
    assert!(Calc::new().compile_str("$1=2", None).unwrap_err().message.ends_with("^ illegal variable name"));
    assert!(Calc::new().compile_str("a = 1 b = 2", None).unwrap_err().message.ends_with("^ ';' expected"));
    assert!(Calc::new().compile_str("{ open", None).unwrap_err().message.ends_with("^ '}' expected"));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn undefined_variable_names_itself_and_the_file() {
    let d = tempdir("undef");
    let f = d.join("u.cal");
    std::fs::write(&f, "a = 1;\nb = 2 * c; { comment\n }\n").unwrap();
    let name = f.to_string_lossy().to_string();
    let mut calc = Calc::new();
    calc.load_file(&name).unwrap();
    let e = calc.compile_expr("b", "test").unwrap();
    let err = Evaluator::new(&calc).eval(&e, &Slots::default()).unwrap_err();
    assert!(err.message.starts_with("c: undefined variable"), "{}", err.message);
    assert!(err.message.contains(&name), "{}", err.message);
    let e = calc.compile_expr("nofunc(1)", "test").unwrap();
    let err = Evaluator::new(&calc).eval(&e, &Slots::default()).unwrap_err();
    assert_eq!(err.message, "nofunc(): undefined function");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn contexts_keep_file_names_local() {
    let mut calc = Calc::new();
    calc.compile_str("x = 1; g = 5;", None).unwrap();
    calc.set_context("foo");
    calc.compile_str("x = 2; y = x*10; z = x`; w = g + 1;", Some("foo.cal")).unwrap();
    let in_foo = calc.compile_expr("y + z*100 + w*1000", "t").unwrap();
    calc.set_context("");
    let global = calc.compile_expr("x", "t").unwrap();
    assert_eq!(calc.is_defined("y"), None);
    let qualified = calc.compile_expr("y`foo", "t").unwrap();
    let mut ev = Evaluator::new(&calc);
    let h = Slots::default();
    assert_eq!(ev.eval(&in_foo, &h).unwrap(), 20.0 + 100.0 + 6000.0);
    assert_eq!(ev.eval(&global, &h).unwrap(), 1.0);
    assert_eq!(ev.eval(&qualified, &h).unwrap(), 20.0);
}

#[test]
fn queries_redefinition_and_frames() {
    let mut calc = Calc::new();
    calc.compile_str("v = $1 * 2; c : 3; f(a, b) = a + b; v = $1 * 3", None).unwrap();
    assert_eq!(calc.is_defined("v"), Some(DefKind::Variable));
    assert_eq!(calc.is_defined("c"), Some(DefKind::Constant));
    assert_eq!(calc.is_defined("f"), None);
    assert_eq!(calc.function_params("f"), Some(2));
    assert_eq!(calc.function_params("atan2"), Some(2));
    assert_eq!(calc.function_params("v"), None);
    let v = calc.lookup("v").unwrap();
    let f = calc.lookup("f").unwrap();
    let mut ev = Evaluator::new(&calc);
    let mut h = Slots { chan: vec![0.0, 1.0], args: vec![] };
    assert_eq!(ev.variable(v, &h).unwrap(), 3.0);
    h.chan[1] = 2.0;
    // same frame: the cached value stays
    assert_eq!(ev.variable(v, &h).unwrap(), 3.0);
    ev.next_frame();
    assert_eq!(ev.variable(v, &h).unwrap(), 6.0);
    assert_eq!(ev.call(f, &[1.5, 2.0], &h).unwrap(), 3.5);
    assert!(ev.call(f, &[1.5], &h).unwrap_err().message.contains("too few arguments"));
}

#[test]
fn renderer_arguments_and_errors() {
    let mut calc = Calc::for_renderer_builtin().unwrap();
    let e = calc.compile_expr("A2 + AC*10 + Px", "brightfunc \"p\"").unwrap();
    let e3 = calc.compile_expr("arg(3)", "t").unwrap();
    let sel = calc.compile_expr("1 + select(5 + Px, 1)", "t").unwrap();
    let div = calc.compile_expr("Px/Py", "t").unwrap();
    let mut chan = vec![0.0; 28];
    chan[7] = 0.5;
    let h = Slots { chan, args: vec![1.0, 2.0] };
    let mut ev = Evaluator::new(&calc);
    assert_eq!(ev.eval(&e, &h).unwrap(), 22.5);
    assert_eq!(ev.eval(&e3, &h).unwrap_err().message, "missing real argument 3");
    // a raised error: warning, 0, and errno for the renderer's "compute error"
    radiance::error::set_warnings(false);
    assert_eq!(ev.eval(&sel, &h).unwrap(), 1.0);
    assert!(ev.errno().is_some());
    assert_eq!(ev.eval(&div, &h).unwrap(), 0.0);
    assert!(ev.errno().is_some());
    assert!(calc.compile_expr("2 3", "t").unwrap_err().message.starts_with("t:\n2 3\n  ^"));
}

#[test]
fn runaway_recursion_is_an_error() {
    let mut calc = Calc::new();
    calc.compile_str("f(x) = f(x) + 1; g(x) = g(x+1)*2 + g(x+1); a = a + 1;", None).unwrap();
    let mut ev = Evaluator::new(&calc);
    let f = calc.lookup("f").unwrap();
    assert!(ev.call(f, &[1.0], &Slots::default()).unwrap_err().message.contains("recursion too deep"));
    ev.set_call_limit(10_000);
    let g = calc.lookup("g").unwrap();
    assert!(ev.call(g, &[1.0], &Slots::default()).is_err());
    // a variable referring to itself sees its previous value (Radiance: 1)
    let a = calc.lookup("a").unwrap();
    assert_eq!(ev.variable(a, &Slots::default()).unwrap(), 1.0);
}
