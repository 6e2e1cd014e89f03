//! Reduction and whole-compile benchmarks: `cargo bench -p mechnet-tests --bench reduce`.
//! Results and targets are in docs/benchmarks.md.

use mechnet::{CompileOptions, Network, Parameter, ReduceOptions};

fn main() {
    divan::main();
}

/// A 12-element series-parallel strut with twelve distinct parameters.
const SP12: &str = "\
param k = 24 kN/m\nparam c1 = 1200 N*s/m\nparam b1 = 20 kg\nparam k1 = 48 kN/m\nparam c2 = 900 N*s/m\n\
param b2 = 15 kg\nparam k2 = 30 kN/m\nparam k3 = 60 kN/m\nparam c3 = 1500 N*s/m\nparam b3 = 8 kg\n\
param k4 = 12 kN/m\nparam c4 = 300 N*s/m\n\
network sp12 = spring(k) | (damper(c1) -- (inerter(b1) | spring(k1))) | ((damper(c2) | inerter(b2)) -- spring(k2))\n\
             | (spring(k3) -- damper(c3) -- (inerter(b3) | spring(k4) | damper(c4)))\n";

const FSAE: &str = include_str!("../networks/fsae.mnet");

/// A ladder of `n` elements: ((((e1 | e2) -- e3) | e4) -- e5)…, cycling spring, damper,
/// inerter over parameters k, c, b. Its degree in s grows with n, the worst case for
/// series-parallel reduction. Each rung is a named network, as a user would write a deep one.
fn ladder(n: usize) -> String {
    let kinds = ["spring(k)", "damper(c)", "inerter(b)"];
    let mut src = String::from("param k = 24 kN/m\nparam c = 1200 N*s/m\nparam b = 20 kg\nnetwork r0 = spring(k)\n");
    for i in 1..n {
        let op = if i % 2 == 1 { "|" } else { "--" };
        src.push_str(&format!("network r{i} = r{} {op} {}\n", i - 1, kinds[i % 3]));
    }
    src.push_str(&format!("network ladder = r{}\n", n - 1));
    src
}

fn lowered(src: &str, name: &str) -> (Network, Vec<Parameter>) {
    let parsed = mechnet::parse(src);
    let (l, d) = mechnet::lower(&parsed.tree, &[]);
    assert!(d.is_empty());
    let net = l.networks.into_iter().find(|n| n.name == name).unwrap();
    (net, l.parameters)
}

#[divan::bench]
fn sp12_symbolic_and_exact(bencher: divan::Bencher) {
    let (net, params) = lowered(SP12, "sp12");
    bencher.bench(|| mechnet::reduce(&net, &params, ReduceOptions::default()).unwrap());
}

#[divan::bench]
fn sp12_exact_only(bencher: divan::Bencher) {
    let (net, params) = lowered(SP12, "sp12");
    bencher.bench(|| {
        mechnet::reduce(&net, &params, ReduceOptions { symbolic: false, ..ReduceOptions::default() }).unwrap()
    });
}

#[divan::bench]
fn bridge5_symbolic_and_exact(bencher: divan::Bencher) {
    let (net, params) = lowered(FSAE, "bridge");
    bencher.bench(|| mechnet::reduce(&net, &params, ReduceOptions::default()).unwrap());
}

#[divan::bench]
fn compile_fsae_file() -> mechnet::Module {
    mechnet::compile(divan::black_box(FSAE), &CompileOptions::default()).unwrap()
}

#[divan::bench(args = [10, 20, 40])]
fn ladder_symbolic_and_exact(bencher: divan::Bencher, n: usize) {
    let (net, params) = lowered(&ladder(n), "ladder");
    bencher.bench(|| mechnet::reduce(&net, &params, ReduceOptions::default()).unwrap());
}

#[divan::bench(args = [10, 100, 1000])]
fn ladder_exact_only(bencher: divan::Bencher, n: usize) {
    let (net, params) = lowered(&ladder(n), "ladder");
    bencher.bench(|| {
        mechnet::reduce(&net, &params, ReduceOptions { symbolic: false, ..ReduceOptions::default() }).unwrap()
    });
}
