//! No input makes the compiler panic: arbitrary bytes, and token soup close to the language.

use proptest::prelude::*;

fn compile_and_render(src: &str) {
    if let Err(d) = mechnet::compile(src, &mechnet::CompileOptions::default()) {
        let text = mechnet::render_diagnostics(&d, "fuzz.mnet", src);
        assert!(text.contains("error["), "every failure renders: {text}");
    }
}

const TOKENS: &[&str] = &[
    "vehicle",
    "quarter_car",
    "half_car",
    "sprung_mass",
    "unsprung_mass",
    "tyre_stiffness",
    "strut",
    "admittance",
    "s",
    "+",
    "-",
    "s^2",
    "body_mass",
    "param",
    "network",
    "terminals",
    "spring",
    "damper",
    "inerter",
    "parallel",
    "series",
    "k",
    "c",
    "b",
    "n1",
    "top",
    "bottom",
    "=",
    "(",
    ")",
    "{",
    "}",
    ",",
    "|",
    "--",
    "..",
    "in",
    "24",
    "1.2e4",
    "-3",
    "0",
    "kN/m",
    "N*s/m",
    "kg",
    "lbf/in",
    "m^2",
    "\n",
    " ",
    "#c\n",
    "é",
    "\u{0}",
    "^",
    "*",
    "/",
];

/// Compiles and, when that succeeds, analyses every vehicle: no input makes either panic.
fn compile_and_analyze(src: &str) {
    compile_and_render(src);
    if let Ok(m) = mechnet::compile(src, &mechnet::CompileOptions::default()) {
        let vehicles = m.vehicles.iter().map(|v| v.vehicle.name.clone()).collect();
        let options = mechnet::AnalyzeOptions { vehicles, ..Default::default() };
        let _ = mechnet::analyze(&m, &options);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        compile_and_render(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soup_never_panics(tokens in prop::collection::vec(prop::sample::select(TOKENS), 0..80)) {
        compile_and_analyze(&tokens.concat());
    }

    #[test]
    fn near_valid_files_never_panic(cut in 0usize..2000, insert in prop::sample::select(TOKENS)) {
        let good = include_str!("../networks/fsae.mnet");
        let mut at = cut.min(good.len());
        while !good.is_char_boundary(at) {
            at -= 1;
        }
        compile_and_analyze(&format!("{}{}{}", &good[..at], insert, &good[at..]));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Vehicles around random admittances, passive or not: compiling and analysing never panics.
    #[test]
    fn vehicles_with_arbitrary_admittances_never_panic(
        num in prop::collection::vec(-50i32..50, 1..5),
        den in prop::collection::vec(-50i32..50, 1..4),
    ) {
        let poly = |c: &[i32]| c.iter().enumerate().map(|(k, x)| format!("{x}*s^{k}")).collect::<Vec<_>>().join(" + ");
        let src = format!(
            "network q = admittance(({}) / ({}))\nvehicle v = quarter_car {{\n sprung_mass = 63 kg\n unsprung_mass = 12 kg\n tyre_stiffness = 70 kN/m\n strut = q\n}}\n",
            poly(&num).replace("+ -", "- "),
            poly(&den).replace("+ -", "- ")
        );
        compile_and_analyze(&src);
    }
}
