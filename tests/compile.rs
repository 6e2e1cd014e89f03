//! The paper's struts (eq. 9–11) and the bridge, against closed forms derived by hand.

use crate::support;

use std::collections::HashMap;

use num_complex::Complex64;
use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use support::{compile, element, eval_symbolic, nodal_admittance, rel_err};

fn fsae() -> mechnet::Module {
    compile(&std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/networks/fsae.mnet")).unwrap())
}

fn symbolic(m: &mechnet::Module, name: &str) -> (String, String) {
    let s = m.network(name).unwrap().reduction.admittance.symbolic.clone().unwrap().unwrap();
    (s.num_display(), s.den_display())
}

fn exact(m: &mechnet::Module, name: &str) -> (Vec<f64>, Vec<f64>) {
    m.network(name).unwrap().reduction.admittance.exact.coefficients_f64()
}

/// Parameter values of networks/fsae.mnet.
fn values() -> HashMap<&'static str, f64> {
    HashMap::from([("k", 24000.0), ("c", 1200.0), ("b", 20.0), ("k1", 48000.0), ("k2", 24000.0)])
}

#[test]
fn eq9_base_strut() {
    let m = fsae();
    // Q = k/s + c = (c s + k)/s.
    assert_eq!(symbolic(&m, "base"), ("c*s + k".into(), "s".into()));
    assert_eq!(exact(&m, "base"), (vec![24000.0, 1200.0], vec![0.0, 1.0]));
}

#[test]
fn eq10_parallel_strut() {
    let m = fsae();
    // Q = k/s + c + b s = (b s² + c s + k)/s.
    assert_eq!(symbolic(&m, "parallel"), ("b*s^2 + c*s + k".into(), "s".into()));
    assert_eq!(exact(&m, "parallel"), (vec![24000.0, 1200.0, 20.0], vec![0.0, 1.0]));
}

#[test]
fn eq11_series_strut() {
    let m = fsae();
    // (1/(c + k1/s) + 1/(b s + k2/s))⁻¹ = (c s + k1)(b s² + k2) / (s·((c s + k1) + (b s² + k2)))·s/s…
    // expanded by hand: (b c s³ + b k1 s² + c k2 s + k1 k2) / (b s³ + c s² + (k1 + k2) s).
    assert_eq!(
        symbolic(&m, "series"),
        ("b*c*s^3 + b*k1*s^2 + c*k2*s + k1*k2".into(), "b*s^3 + c*s^2 + (k1+k2)*s".into())
    );
    // With b = 20, c = 1200, k1 = 48000, k2 = 24000, divided by b:
    // (1200 s³ + 48000 s² + 1440000 s + 57600000) / (s³ + 60 s² + 3600 s).
    assert_eq!(exact(&m, "series"), (vec![57_600_000.0, 1_440_000.0, 48_000.0, 1200.0], vec![0.0, 3600.0, 60.0, 1.0]));
}

#[test]
fn paper_struts_match_their_formulas_at_complex_points() {
    let m = fsae();
    let v = values();
    for &(re, im) in &[(0.0, 1.0), (0.0, 37.0), (-3.0, 12.0), (5.0, -0.5), (0.0, 600.0)] {
        let s = Complex64::new(re, im);
        let (k, c, b, k1, k2) = (v["k"], v["c"], v["b"], v["k1"], v["k2"]);
        let closed = [
            ("base", k / s + c),
            ("parallel", k / s + c + b * s),
            ("series", 1.0 / (1.0 / (c + k1 / s) + 1.0 / (b * s + k2 / s))),
            ("layered", k / s + 1.0 / (1.0 / 1200.0 + 1.0 / (1.0 / (1.0 / (c + k1 / s) + 1.0 / (b * s + k2 / s))))),
        ];
        for (name, want) in closed {
            let got = m.network(name).unwrap().reduction.admittance.exact.eval(s);
            assert!(rel_err(got, want) < 1e-12, "{name} at {s}: {got} vs {want}");
        }
    }
}

/// The bridge's five admittances at `s`: spring k, damper c, inerter b, spring k2, damper c.
fn bridge_elements(v: &HashMap<&str, f64>, s: Complex64) -> [Complex64; 5] {
    [
        element("spring", v["k"], s),
        element("damper", v["c"], s),
        element("inerter", v["b"], s),
        element("spring", v["k2"], s),
        element("damper", v["c"], s),
    ]
}

/// The bridge by hand: with y1 = top–n1, y2 = n1–bottom, y3 = top–n2, y4 = n2–bottom and
/// y5 = n1–n2, the matrix-tree theorem gives
/// Q = [y1 y2 (y3 + y4) + y3 y4 (y1 + y2) + y5 (y1 + y3)(y2 + y4)] / [(y1 + y2)(y3 + y4) + y5 (y1 + y2 + y3 + y4)].
fn bridge_by_hand(y: [Complex64; 5]) -> Complex64 {
    let [y1, y2, y3, y4, y5] = y;
    (y1 * y2 * (y3 + y4) + y3 * y4 * (y1 + y2) + y5 * (y1 + y3) * (y2 + y4))
        / ((y1 + y2) * (y3 + y4) + y5 * (y1 + y2 + y3 + y4))
}

#[test]
fn bridge_matches_hand_derivation_and_nodal_solve() {
    let m = fsae();
    let bridge = m.network("bridge").unwrap();
    assert_eq!(bridge.reduction.structure, mechnet::Structure::General);
    let sym = bridge.reduction.admittance.symbolic.clone().unwrap().unwrap();
    // Symbolically: at random parameter values (not just the file's), symbolic Q equals the
    // hand formula.
    let mut rng = Pcg64Mcg::seed_from_u64(1);
    let mut rand = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    for _ in 0..50 {
        let vals = HashMap::from([
            ("k", 1e3 + 1e5 * rand()),
            ("c", 10.0 + 3e3 * rand()),
            ("b", 1.0 + 50.0 * rand()),
            ("k2", 1e3 + 1e5 * rand()),
        ]);
        let s = Complex64::new(-5.0 + 10.0 * rand(), 200.0 * rand());
        let y = bridge_elements(&vals, s);
        let hand = bridge_by_hand(y);
        assert!(rel_err(eval_symbolic(&sym, &vals, s), hand) < 1e-9);
        // Nodes: top 0, bottom 1, n1 2, n2 3.
        let nodal = nodal_admittance(4, 0, 1, &[(0, 2, y[0]), (2, 1, y[1]), (0, 3, y[2]), (3, 1, y[3]), (2, 3, y[4])]);
        assert!(rel_err(nodal, hand) < 1e-9);
    }
    // Numerically at the file's values, at random frequencies.
    let v = values();
    for w in [0.3, 2.0, 31.4, 150.0, 2000.0] {
        let s = Complex64::new(0.0, w);
        let y = bridge_elements(&v, s);
        let got = bridge.reduction.admittance.exact.eval(s);
        assert!(rel_err(got, bridge_by_hand(y)) < 1e-12, "at {w} rad/s");
    }
}

#[test]
fn springs_in_series_cancel_exactly() {
    let m = compile("param k1 = 48 kN/m\nparam k2 = 24 kN/m\nnetwork two = spring(k1) -- spring(k2)\n");
    // k1 k2 / ((k1 + k2) s): degree 0 over degree 1, not s² over s³.
    assert_eq!(symbolic(&m, "two"), ("k1*k2".into(), "(k1+k2)*s".into()));
    let a = &m.network("two").unwrap().reduction.admittance.exact;
    assert_eq!(a.num().coeffs().len(), 1);
    assert_eq!(a.den().coeffs().len(), 2);
    assert_eq!(a.coefficients_f64(), (vec![16000.0], vec![0.0, 1.0]));
}

#[test]
fn overrides_change_the_exact_value_only() {
    let src = "param k = 24 kN/m in 20 kN/m .. 28 kN/m\nparam c = 1200 Ns/m\nnetwork base = spring(k) | damper(c)\n";
    let options =
        mechnet::CompileOptions { overrides: vec![mechnet::Override::flag("k", "25kN/m")], ..Default::default() };
    let m = mechnet::compile(src, &options).unwrap();
    assert_eq!(exact(&m, "base"), (vec![25000.0, 1200.0], vec![0.0, 1.0]));
    assert_eq!(symbolic(&m, "base").0, "c*s + k");
}

#[test]
fn bare_decimal_overrides_keep_their_fraction() {
    // A unitless override ends its text: every digit must survive the tokenizer.
    let src = "param k = 24 kN/m\nparam b = 20 kg\nnetwork n = spring(k) | inerter(b)\n";
    let o = |name: &str, value: &str| mechnet::Override::flag(name, value);
    let options =
        mechnet::CompileOptions { overrides: vec![o("k", "24000.5"), o("b", "23.6688")], ..Default::default() };
    let m = mechnet::compile(src, &options).unwrap();
    assert_eq!(exact(&m, "n"), (vec![24000.5, 0.0, 23.6688], vec![0.0, 1.0]));
}

#[test]
fn literal_values_and_units_enter_exactly() {
    // 137.1 lbf/in is 24009.6… N/m; 0.5 is kept exact as 1/2.
    let m = compile("network n = spring(137.1 lbf/in) | damper(6.852 lbf*s/in) | inerter(0.5)\n");
    let q = &m.network("n").unwrap().reduction.admittance;
    let (num, den) = q.exact.coefficients_f64();
    let lbf_in = 4.4482216152605 / 0.0254;
    assert!((num[0] - 137.1 * lbf_in).abs() < 1e-9 * num[0]);
    assert!((num[1] - 6.852 * lbf_in).abs() < 1e-9 * num[1]);
    assert_eq!(num[2], 0.5);
    assert_eq!(den, vec![0.0, 1.0]);
}

#[test]
fn a_module_compiled_for_some_networks_still_reduces_the_networks_its_checks_name() {
    // `bad` is not asked for, but a check names it: its verdict must still be decided (the
    // numerator's negative s term makes Re Q(jω) < 0 near 52 Hz), not a missing network.
    let src = "network good = spring(24 kN/m) | damper(1200 N*s/m)\n\
               network bad = admittance((s^2 - 2*s + 400) / (s + 1))\n\
               check c {\n  positive_real(bad)\n  static_stiffness(good) == 24 kN/m ± 0.1 %\n}\n";
    let options = mechnet::CompileOptions { networks: vec!["good".into()], ..Default::default() };
    let m = mechnet::compile(src, &options).unwrap();
    let r = &m.check()[0];
    assert!(!r.assertions[0].passed, "{:?}", r.assertions[0]);
    assert!(r.assertions[0].message.contains("NOT positive-real"), "{}", r.assertions[0].message);
    assert!(r.assertions[1].passed && (r.assertions[1].lhs.unwrap() - 24e3).abs() < 1e-9, "{:?}", r.assertions[1]);
}

#[test]
fn a_checked_count_reads_the_networks_it_names_when_only_some_are_compiled() {
    // `outer` names `inner` (two dampers): counted through it, whatever is asked for.
    let src = "network inner = damper(1 kN*s/m) | damper(2 kN*s/m)\n\
               network outer = spring(24 kN/m) | inner\n\
               network other = spring(1 kN/m)\n\
               check c {\n  count(outer, damper) == 2 ± 0\n  elements(outer) == 3 ± 0\n}\n";
    for networks in [vec![], vec!["other".to_owned()]] {
        let options = mechnet::CompileOptions { networks: networks.clone(), ..Default::default() };
        let r = &mechnet::compile(src, &options).unwrap().check()[0];
        let values: Vec<f64> = r.assertions.iter().map(|a| a.lhs.unwrap()).collect();
        assert_eq!(values, [2.0, 3.0], "asked for {networks:?}");
    }
}

/// A ladder of `n` elements, each its own parameter: ((((k1 | c2) -- b3) | k4) -- c5)…
fn distinct_ladder(n: usize) -> (String, HashMap<String, f64>) {
    let kinds =
        [("spring", "k", "kN/m", 24.0, 1e3), ("damper", "c", "N*s/m", 1200.0, 1.0), ("inerter", "b", "kg", 20.0, 1.0)];
    let (mut text, mut values, mut expr) = (String::new(), HashMap::new(), String::new());
    for i in 0..n {
        let (kind, p, unit, v, si) = kinds[i % 3];
        let name = format!("{p}{}", i + 1);
        let value = v * (1.0 + 0.05 * i as f64);
        text += &format!("param {name} = {value} {unit}\n");
        values.insert(name.clone(), value * si);
        let e = format!("{kind}({name})");
        expr = match i {
            0 => e,
            _ if i % 2 == 1 => format!("({expr}) | {e}"),
            _ => format!("({expr}) -- {e}"),
        };
    }
    (format!("{text}network ladder = {expr}\n"), values)
}

#[test]
fn twenty_distinct_parameters_have_a_symbolic_form_and_more_terms_are_refused_at_once() {
    // 20 parameters (a monomial once held 15). Each rung adds the previous two numerators'
    // terms, so N and D have Fibonacci numbers of terms, F₂₁ = 10 946 and F₂₀ = 6 765 (every
    // product of distinct parameters is its own term, none cancels); the value at the
    // parameters' values is the exact Q(s)'s at every test frequency.
    let (text, values) = distinct_ladder(20);
    let m = compile(&text);
    let network = m.network("ladder").unwrap();
    let sym = network.reduction.admittance.symbolic.clone().unwrap().unwrap();
    assert_eq!(sym.symbols.len(), 20);
    assert_eq!((sym.function.num.terms().len(), sym.function.den.terms().len()), (10_946, 6_765));
    let values: HashMap<&str, f64> = values.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    let (num, den) = network.reduction.admittance.exact.coefficients_f64();
    for w in [0.3, 2.0, 17.0, 150.0] {
        let s = Complex64::new(0.0, w);
        let horner = |c: &[f64]| c.iter().rev().fold(Complex64::new(0.0, 0.0), |acc, &x| acc * s + x);
        let exact = horner(&num) / horner(&den);
        let e = rel_err(eval_symbolic(&sym, &values, s), exact);
        assert!(e < 1e-9, "ω = {w}: {e:e}");
    }
    // 64 parameters in parallel: 64 terms, a symbolic form.
    let parallel: Vec<String> = (1..=64).map(|i| format!("spring(k{i})")).collect();
    let params: String = (1..=64).map(|i| format!("param k{i} = {i} kN/m\n")).collect();
    let m = compile(&format!("{params}network wide = {}\n", parallel.join(" | ")));
    let wide = m.network("wide").unwrap().reduction.admittance.symbolic.clone().unwrap().unwrap();
    assert_eq!((wide.symbols.len(), wide.function.num.terms().len()), (64, 64));
    // A 40-element ladder's numerator would have 1.7·10⁸ terms: refused at the term limit,
    // as soon as a sum passes it, while the exact form is computed.
    let m = compile(&distinct_ladder(40).0);
    let ladder = &m.network("ladder").unwrap().reduction.admittance;
    assert_eq!(ladder.symbolic.clone().unwrap().err(), Some(mechnet::stages::algebra::SymbolicLimit::Terms));
    assert!(ladder.exact.num().degree() > Some(10));
}
