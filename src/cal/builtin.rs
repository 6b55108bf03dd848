//! The library functions (scene-language.md §4.5).

/// A library function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Builtin {
    If,
    Select,
    Min,
    Max,
    Rand,
    Floor,
    Ceil,
    Sqrt,
    Exp,
    Log,
    Log10,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Erf,
    Erfc,
    Noise3,
    Noise3x,
    Noise3y,
    Noise3z,
    Fnoise3,
    /// The renderer's `arg(n)`: the host's real arguments.
    Arg,
}

impl Builtin {
    /// The library function of a name (names with context marks are never
    /// library functions).
    pub fn lookup(name: &str) -> Option<Builtin> {
        use Builtin::*;
        Some(match name {
            "if" => If,
            "select" => Select,
            "min" => Min,
            "max" => Max,
            "rand" => Rand,
            "floor" => Floor,
            "ceil" => Ceil,
            "sqrt" => Sqrt,
            "exp" => Exp,
            "log" => Log,
            "log10" => Log10,
            "sin" => Sin,
            "cos" => Cos,
            "tan" => Tan,
            "asin" => Asin,
            "acos" => Acos,
            "atan" => Atan,
            "atan2" => Atan2,
            "erf" => Erf,
            "erfc" => Erfc,
            "noise3" => Noise3,
            "noise3x" => Noise3x,
            "noise3y" => Noise3y,
            "noise3z" => Noise3z,
            "fnoise3" => Fnoise3,
            "arg" => Arg,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        use Builtin::*;
        match self {
            If => "if",
            Select => "select",
            Min => "min",
            Max => "max",
            Rand => "rand",
            Floor => "floor",
            Ceil => "ceil",
            Sqrt => "sqrt",
            Exp => "exp",
            Log => "log",
            Log10 => "log10",
            Sin => "sin",
            Cos => "cos",
            Tan => "tan",
            Asin => "asin",
            Acos => "acos",
            Atan => "atan",
            Atan2 => "atan2",
            Erf => "erf",
            Erfc => "erfc",
            Noise3 => "noise3",
            Noise3x => "noise3x",
            Noise3y => "noise3y",
            Noise3z => "noise3z",
            Fnoise3 => "fnoise3",
            Arg => "arg",
        }
    }

    /// Required arguments (what `fundefined` reports).
    pub fn nargs(self) -> usize {
        use Builtin::*;
        match self {
            If => 3,
            Atan2 => 2,
            Noise3 | Noise3x | Noise3y | Noise3z | Fnoise3 => 3,
            _ => 1,
        }
    }

    /// Defined with `:` (foldable with constant arguments); only `arg` is not.
    pub fn is_constant(self) -> bool {
        self != Builtin::Arg
    }
}

/// The deterministic hash `rand(x)` in [0, 1).
// Radiance's literal, not e to full precision: the values depend on it.
#[allow(clippy::approx_constant)]
pub fn rand(x: f64) -> f64 {
    let mut y = x * (1.0 / (1.0 + x * x) + 2.71828182845904);
    y += 0.785398163397447 - y.floor();
    let y = 1e5 / y;
    y - y.floor()
}

unsafe extern "C" {
    // The C library's error functions (the same ones Radiance calls).
    #[link_name = "erf"]
    fn c_erf(x: f64) -> f64;
    #[link_name = "erfc"]
    fn c_erfc(x: f64) -> f64;
}

pub fn erf(x: f64) -> f64 {
    // SAFETY: a pure C math function of a double.
    unsafe { c_erf(x) }
}

pub fn erfc(x: f64) -> f64 {
    // SAFETY: a pure C math function of a double.
    unsafe { c_erfc(x) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rand_and_erf() {
        assert!((rand(1.0) - 0.35008306).abs() < 5e-9);
        assert!((erf(0.5) - 0.520500).abs() < 5e-7);
        assert!((erfc(0.5) + erf(0.5) - 1.0).abs() < 1e-15);
    }
}
