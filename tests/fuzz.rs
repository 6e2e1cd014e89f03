//! No input makes the compiler panic: arbitrary bytes, and token soup close to the language.

use proptest::prelude::*;

fn compile_and_render(src: &str) {
    if let Err(d) = mechnet::compile(src, &mechnet::CompileOptions::default()) {
        let text = mechnet::render_diagnostics(&d, "fuzz.mnet", src);
        assert!(text.contains("error["), "every failure renders: {text}");
    }
}

const TOKENS: &[&str] = &[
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

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        compile_and_render(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soup_never_panics(tokens in prop::collection::vec(prop::sample::select(TOKENS), 0..80)) {
        compile_and_render(&tokens.concat());
    }

    #[test]
    fn near_valid_files_never_panic(cut in 0usize..2000, insert in prop::sample::select(TOKENS)) {
        let good = include_str!("../networks/fsae.mnet");
        let mut at = cut.min(good.len());
        while !good.is_char_boundary(at) {
            at -= 1;
        }
        compile_and_render(&format!("{}{}{}", &good[..at], insert, &good[at..]));
    }
}
