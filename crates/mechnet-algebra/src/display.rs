//! How polynomials and ratios are written: one set of rules for every form (symbolic, exact
//! integer, f64), so that they all read alike.

/// `s^p` as written in a term: empty for p = 0, `s` for p = 1.
pub fn s_power(p: usize) -> String {
    match p {
        0 => String::new(),
        1 => "s".to_owned(),
        p => format!("s^{p}"),
    }
}

/// A term `magnitude*s^p`, leaving out a magnitude of 1 before a power of s.
pub fn term(magnitude: &str, p: usize) -> String {
    let s = s_power(p);
    match (magnitude, s.is_empty()) {
        (m, true) => m.to_owned(),
        ("1", false) => s,
        (m, false) => format!("{m}*{s}"),
    }
}

/// Terms joined with ` + ` and ` - ` from `(negative, body)` pairs; `0` when there are none.
pub fn signed_sum(terms: impl IntoIterator<Item = (bool, String)>) -> String {
    let mut out = String::new();
    for (negative, body) in terms {
        match (out.is_empty(), negative) {
            (true, true) => out.push('-'),
            (true, false) => {}
            (false, true) => out.push_str(" - "),
            (false, false) => out.push_str(" + "),
        }
        out.push_str(&body);
    }
    if out.is_empty() { "0".to_owned() } else { out }
}

/// `N / D` with the parentheses the precedence needs (a sum on either side, a product
/// below the bar), and `N` alone when `D` is `1`.
pub fn ratio(num: String, den: String) -> String {
    let num = if num.contains(' ') { format!("({num})") } else { num };
    let den = if den.contains([' ', '*']) { format!("({den})") } else { den };
    if den == "1" { num } else { format!("{num} / {den}") }
}

/// A polynomial with f64 coefficients (ascending), each in the shortest form that reads back
/// to the same number, e.g. `20*s^2 + 1200*s + 24000`.
pub fn f64_poly(coeffs: &[f64]) -> String {
    signed_sum(
        coeffs
            .iter()
            .enumerate()
            .rev()
            .filter(|(_, c)| **c != 0.0)
            .map(|(p, c)| (*c < 0.0, term(&f64_number(c.abs()), p))),
    )
}

/// Shortest round-trip form, in exponent notation outside 1e-4 .. 1e15.
pub fn f64_number(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e15).contains(&x.abs()) { format!("{x:e}") } else { format!("{x}") }
}

/// `x` to `digits` significant digits, plain from 0.01 up to 10^5, in exponent form
/// outside (`1.248`, `0.07728`, `5.695e-3`, `2.282e5`); zero of either sign is `0`.
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i64;
    if (-2..5).contains(&magnitude) {
        let decimals = (digits as i64 - 1 - magnitude).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.prec$e}", prec = digits.saturating_sub(1))
    }
}

/// A measured number as engineers write it: four significant digits ([`significant`]).
pub fn engineering(x: f64) -> String {
    significant(x, 4)
}

/// The nearest f64 to an exact rational.
pub fn f64_from_rational(x: &num_rational::BigRational) -> f64 {
    num_traits::ToPrimitive::to_f64(x).unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms() {
        assert_eq!(f64_poly(&[24000.0, 1200.0, 20.0]), "20*s^2 + 1200*s + 24000");
        assert_eq!(f64_poly(&[0.0, -1.0]), "-s");
        assert_eq!(f64_poly(&[]), "0");
        assert_eq!(f64_number(1.152e20), "1.152e20");
        assert_eq!(ratio("k1*k2".into(), "(k1+k2)*s".into()), "k1*k2 / ((k1+k2)*s)");
        assert_eq!(ratio("c*s + k".into(), "s".into()), "(c*s + k) / s");
        assert_eq!(ratio("c".into(), "1".into()), "c");
        for (x, shown) in [
            (1.248308, "1.248"),
            (0.0772777, "0.07728"),
            (5.6946e-3, "5.695e-3"),
            (0.0, "0"),
            (-0.0, "0"),
            (-2.16927e-2, "-0.02169"),
            (12994.0, "12994"),
            (228168.9, "2.282e5"),
            (-7.5299e-12, "-7.530e-12"),
        ] {
            assert_eq!(engineering(x), shown, "{x}");
        }
        assert_eq!(significant(0.0703457, 6), "0.0703457");
    }
}
