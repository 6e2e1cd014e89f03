//! Synthesis against independent truth: random networks written as `.mnet` text, compiled
//! by the normal compiler, realised, and the realisation compiled again and compared with the
//! source's admittance evaluated directly from its elements' equations; their counts against
//! what theory says: a
//! lossless or one-reactive-kind admittance gets exactly its McMillan degree in reactive
//! elements, a lossless one no damper; what is not positive-real gets its witness.

use mechnet::synthesis::{SynthesisEntry, Topology};
use num_complex::Complex64;
use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::support;

/// Where realisations are compared with their source: complex frequencies off the axis.
const SAMPLES: [(f64, f64); 4] = [(0.05, 0.3), (0.4, 1.7), (1.0, -3.0), (7.0, 20.0)];

/// A random series-parallel expression of `n` elements drawn from `kinds`, small integer
/// values (so that exact arithmetic meets boundary cases often), with its admittance at
/// [`SAMPLES`] evaluated directly from the elements' equations (the independent truth).
fn expression(rng: &mut Pcg64Mcg, n: usize, kinds: &[&str]) -> (String, Vec<Complex64>) {
    if n == 1 {
        let kind = kinds[(rng.next_u32() as usize) % kinds.len()];
        let unit = match kind {
            "spring" => "N/m",
            "damper" => "N*s/m",
            _ => "kg",
        };
        let value = 1 + rng.next_u32() % 9;
        let at = SAMPLES.iter().map(|&(re, im)| support::element(kind, f64::from(value), Complex64::new(re, im)));
        return (format!("{kind}({value} {unit})"), at.collect());
    }
    let left = 1 + (rng.next_u32() as usize) % (n - 1);
    let series = !rng.next_u32().is_multiple_of(2);
    let ((a, qa), (b, qb)) = (expression(rng, left, kinds), expression(rng, n - left, kinds));
    let q = qa.iter().zip(&qb).map(|(x, y)| if series { 1.0 / (1.0 / x + 1.0 / y) } else { x + y }).collect();
    (format!("({a} {} {b})", if series { "--" } else { "|" }), q)
}

/// The realisation, compiled again, has the source's admittance at every sample.
fn assert_realises(r: &mechnet::synthesis::Realisation, truth: &[Complex64], src: &str) {
    let module = mechnet::compile(&r.mnet, &Default::default()).unwrap();
    let q = &module.network(&r.name).unwrap().reduction.admittance.exact;
    for (&(re, im), t) in SAMPLES.iter().zip(truth) {
        let got = q.eval(Complex64::new(re, im));
        assert!(support::rel_err(got, *t) < 1e-9, "{src}{}: {got} against {t}", r.mnet);
    }
}

fn synthesize(src: &str) -> Result<SynthesisEntry, mechnet::Diagnostic> {
    synthesize_as(src, Topology::Any)
}

fn synthesize_as(src: &str, topology: Topology) -> Result<SynthesisEntry, mechnet::Diagnostic> {
    let module = mechnet::compile(src, &Default::default()).unwrap_or_else(|d| panic!("{src}: {d:?}"));
    module.synthesize("n", topology)
}

#[test]
fn lossless_and_one_kind_admittances_take_their_degree_in_reactive_elements() {
    let mut rng = Pcg64Mcg::seed_from_u64(21);
    for kinds in [&["spring", "inerter"][..], &["spring", "damper"], &["inerter", "damper"]] {
        for n in 1..=8 {
            for _ in 0..12 {
                let (text, truth) = expression(&mut rng, n, kinds);
                let src = format!("network n = {text}\n");
                let s = synthesize(&src).unwrap_or_else(|d| panic!("{src}: {d}"));
                let r = s.realisation.as_ref().unwrap();
                assert_realises(r, &truth, &src);
                assert_eq!(r.springs + r.inerters, s.degree, "{src}{}", r.mnet);
                // No kind the network lacks: a one-kind admittance stays of its kind.
                for (kind, count) in [("spring", r.springs), ("damper", r.dampers), ("inerter", r.inerters)] {
                    assert!(kinds.contains(&kind) || count == 0, "{src}{}", r.mnet);
                }
                assert!(r.elements <= n, "{src}{}", r.mnet);
                assert!(s.lower_bound.as_ref().unwrap().elements <= r.elements);
            }
        }
    }
}

#[test]
fn every_random_network_is_realised_exactly_or_to_seventeen_digits() {
    let mut rng = Pcg64Mcg::seed_from_u64(22);
    let mut larger = Vec::new();
    for n in 1..=8 {
        for _ in 0..20 {
            let (text, truth) = expression(&mut rng, n, &["spring", "damper", "inerter"]);
            let src = format!("network n = {text}\n");
            let s = synthesize(&src).unwrap_or_else(|d| panic!("{src}: {d}"));
            assert!(s.positive_real);
            let r = s.realisation.unwrap();
            assert_realises(&r, &truth, &src);
            if let Some(e) = r.relative_error {
                assert!(!r.exact && e < 1e-13, "{src}{}: {e:e}", r.mnet);
            }
            if r.elements > n {
                larger.push((src, r.elements, r.exact));
            }
        }
    }
    // A series-parallel network of n rational elements whose admittance needs more is one
    // that Bott and Duffin's construction realises (a minimum function at its core): few.
    assert!(larger.len() <= 8, "{larger:#?}");
}

#[test]
fn the_part_on_the_imaginary_axis_comes_out_whole_and_exactly() {
    // s(s² + 2)/(s⁴ + 3s² + 1), poles at the irrational ω² = (3 ± √5)/2, beside a minimum
    // function: four lossless elements and Pantell's seven, all exact.
    let q = "admittance((s^6 + 2*s^5 + 8*s^4 + 14*s^3 + 12*s^2 + 19*s + 1) / (s^6 + 4*s^5 + 12*s^4 + 12*s^3 + 28*s^2 + 4*s + 9))";
    let r = synthesize(&format!("network n = {q}\n")).unwrap().realisation.unwrap();
    assert!(r.exact && r.elements == 11, "{}", r.mnet);
    // Two resonances, a damper, and a spring in series with a damper: seven elements, exact.
    let src = "network n = (spring(0.5 N/m) -- inerter(0.5 kg)) | (spring(0.5 N/m) -- inerter(1/6 kg)) | damper(1 N*s/m) | (spring(1 N/m) -- damper(1 N*s/m))\n";
    let r = synthesize(src).unwrap().realisation.unwrap();
    assert!(r.exact && r.elements <= 7, "{}", r.mnet);
}

#[test]
fn a_minimum_inside_at_an_irrational_frequency_is_found_beside_a_rational_maximum() {
    // Q₁(s) + Q₁(1/s), Q₁ = (s² + s + 1)/(s² + 4s + 9): Re Q is largest at ω² = 1 (exactly
    // 1/10) and smallest at ω² ≈ 0.382 and 2.618, irrational.
    let q = "admittance((10*s^4 + 18*s^3 + 28*s^2 + 18*s + 10) / (9*s^4 + 40*s^3 + 98*s^2 + 40*s + 9))";
    let s = synthesize(&format!("network n = {q}\n")).unwrap_or_else(|d| panic!("{d}"));
    let r = s.realisation.unwrap();
    assert!(r.relative_error.is_some_and(|e| e < 1e-15) || r.exact, "{}", r.mnet);
}

#[test]
fn what_is_not_positive_real_has_its_witness_and_no_network() {
    let s = synthesize("network n = admittance((s - 1) / (s + 1))\n").unwrap();
    assert!(!s.positive_real && s.realisation.is_none() && s.witness.is_some());
}

#[test]
fn a_biquadratic_minimum_function_is_realised_by_bott_and_duffin() {
    // 1/Q = (s² + s + 1)/(s² + 4s + 9): Re vanishes at ω² = 3; no bridge of 5 realises it.
    let src = "network n = admittance((s^2 + 4*s + 9) / (s^2 + s + 1))\n";
    let s = synthesize_as(src, Topology::SeriesParallel).unwrap();
    let r = s.realisation.unwrap();
    assert_eq!((r.method.as_str(), r.springs + r.inerters, r.dampers), ("bott-duffin", 6, 2), "{}", r.mnet);
    let bound = s.lower_bound.unwrap();
    // Below what any network reaches, but Hughes & Smith's series-parallel bound is met.
    assert!(r.exact && r.series_parallel && !bound.reached);
    assert!(bound.series_parallel == 8 && bound.series_parallel_reached);
    // With a bridge: one reactive element fewer, and the series-parallel bound is no claim.
    let s = synthesize(src).unwrap();
    let r = s.realisation.unwrap();
    assert_eq!((r.method.as_str(), r.springs + r.inerters, r.dampers), ("bott-duffin-bridge", 5, 2), "{}", r.mnet);
    assert!(!r.series_parallel && r.mnet.contains("terminals top, bottom"));
    assert!(!s.lower_bound.unwrap().series_parallel_reached);
}

#[test]
fn a_constant_beside_a_minimum_function_is_no_minimum_function() {
    // 1 + (s² + s + 1)/(s² + 4s + 9): a damper comes out first; what the series-parallel bound
    // says of minimum functions says nothing of this one.
    let s = synthesize("network n = damper(1 N*s/m) | admittance((s^2 + s + 1) / (s^2 + 4*s + 9))\n").unwrap();
    let bound = s.lower_bound.unwrap();
    assert_eq!(bound.series_parallel, bound.elements);
}

#[test]
fn a_minimum_function_at_an_irrational_frequency_is_realised_to_seventeen_digits() {
    // The classic example composed with s + 2/s: Re vanishes at ω² = 3 ± √5, and the
    // golden ratio's 0.618… is one of the values.
    let q = "admittance((s^4 + s^3 + 5*s^2 + 2*s + 4) / (s^4 + s^3 + 8*s^2 + 2*s + 4))";
    let s = synthesize(&format!("network n = {q}\n")).unwrap();
    let r = s.realisation.unwrap();
    assert!(!r.exact && r.relative_error.unwrap() < 1e-15, "{}", r.mnet);
    assert!(r.mnet.contains("spring(0.61803398874989485 N/m)"), "{}", r.mnet);
    // One Bott–Duffin step (six reactive elements) and Pantell's bridge for each of its two
    // biquadratic remainders; series-parallel, Bott and Duffin's eight for each.
    assert_eq!((r.method.as_str(), r.elements, r.series_parallel), ("bott-duffin-bridge", 20, false));
    let sp = synthesize_as(&format!("network n = {q}\n"), Topology::SeriesParallel).unwrap().realisation.unwrap();
    assert_eq!((sp.method.as_str(), sp.elements, sp.series_parallel, sp.exact), ("bott-duffin", 22, true, false));
    // Against Q evaluated on its own: the values' 17 digits are all that differ.
    let truth: Vec<Complex64> = SAMPLES
        .iter()
        .map(|&(re, im)| {
            let s = Complex64::new(re, im);
            let (s2, s3, s4) = (s * s, s * s * s, s * s * s * s);
            (s4 + s3 + 5.0 * s2 + 2.0 * s + 4.0) / (s4 + s3 + 8.0 * s2 + 2.0 * s + 4.0)
        })
        .collect();
    assert_realises(&r, &truth, q);
}

#[test]
fn values_that_do_not_terminate_are_written_as_fractions_and_compile_back() {
    // Z = 1/(3 N·s/m) + s/(7 N/m) … a damper and a spring in series: Q = 21/(7 + 3s).
    let s = synthesize("network n = admittance(21 / (3*s + 7))\n").unwrap();
    let r = s.realisation.unwrap();
    assert_eq!(r.mnet, "network n_realised = spring(7 N/m) -- damper(3 N*s/m)\n");
    let s = synthesize("network n = admittance(1 / (3*s + 1))\n").unwrap();
    assert_eq!(s.realisation.unwrap().mnet, "network n_realised = spring(1/3 N/m) -- damper(1 N*s/m)\n");
}

#[test]
fn a_fraction_is_an_exact_value_and_needs_no_spaces() {
    let m = mechnet::compile("network n = spring(1/3 N/m) | damper(2.5e3/7 N*s/m)\n", &Default::default()).unwrap();
    let q = &m.network("n").unwrap().reduction.admittance.exact;
    // 1/(3s) + 2500/7 = (7 + 7500 s) / (21 s)
    let half = mechnet::stages::algebra::BigRational::new(1.into(), 2.into());
    let expected = mechnet::stages::algebra::BigRational::new(2.into(), 3.into())
        + mechnet::stages::algebra::BigRational::new(2500.into(), 7.into());
    assert_eq!(q.eval_exact(&half), Some(expected));
    assert!(mechnet::compile("network n = spring(1 / 3 N/m)\n", &Default::default()).is_err());
    assert!(mechnet::compile("network n = spring(1/0 N/m)\n", &Default::default()).is_err());
}

/// An element of a catalogue network: its two nodes and its letter (R, L or C).
type Edge = (String, String, char);

/// Ladenheim's catalogue as Morelli & Smith reduce it (tests/in/ladenheim-108.txt): number
/// and edge list of each network.
fn ladenheim() -> Vec<(usize, Vec<Edge>)> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/in/ladenheim-108.txt")).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let (number, edges) = l.split_once(' ').unwrap();
            let edges = edges
                .split(';')
                .map(|e| {
                    let (uv, t) = e.split_once(':').unwrap();
                    let (u, v) = uv.split_once('-').unwrap();
                    (u.to_owned(), v.to_owned(), t.chars().next().unwrap())
                })
                .collect();
            (number.parse().unwrap(), edges)
        })
        .collect()
}

/// Ladenheim's network `edges` as a netlist, with values drawn from 1 to `largest`.
fn ladenheim_source(edges: &[Edge], rng: &mut Pcg64Mcg, largest: u32) -> String {
    let node = |n: &str| if n == "0" || n == "1" { format!("t{n}") } else { format!("m{n}") };
    let mut src = String::from("network n {\n  terminals t0, t1\n");
    for (u, v, t) in edges {
        let (kind, unit) = match t {
            'R' => ("damper", "N*s/m"),
            'L' => ("spring", "N/m"),
            _ => ("inerter", "kg"),
        };
        src.push_str(&format!("  {kind}({} {unit}) {} {}\n", 1 + rng.next_u32() % largest, node(u), node(v)));
    }
    src.push_str("}\n");
    src
}

/// Ladenheim's bridges (the other 99 are series-parallel).
const BRIDGES: [usize; 9] = [60, 61, 70, 85, 86, 95, 105, 107, 108];

#[test]
fn every_network_of_ladenheims_catalogue_is_realised_with_no_more_elements() {
    let catalogue = ladenheim();
    assert_eq!(catalogue.len(), 108);
    let mut rng = Pcg64Mcg::seed_from_u64(108);
    for round in 0..3 {
        for (number, edges) in &catalogue {
            let src = ladenheim_source(edges, &mut rng, 999);
            let s = synthesize(&src).unwrap_or_else(|d| panic!("#{number} (round {round}) refused: {d}\n{src}"));
            let r = s.realisation.unwrap();
            assert!(r.elements <= edges.len(), "#{number} (round {round}) took {}:\n{src}{}", r.elements, r.mnet);
            // Series-parallel sources need no bridge.
            assert!(r.series_parallel || BRIDGES.contains(number), "#{number}: {}", r.mnet);
        }
    }
}

#[test]
fn a_bridge_of_ladenheims_that_no_series_parallel_network_of_five_matches_is_found() {
    // At most values a bridge's admittance is regular, and five series-parallel elements
    // realise it; at some it is not, and only a bridge of five does. Jiang & Smith (2011)
    // prove that of the bridges of two reactive elements only two realise non-regular
    // biquadratics: #70 and #95, a dual pair.
    let catalogue = ladenheim();
    let mut rng = Pcg64Mcg::seed_from_u64(60);
    let mut needed = std::collections::BTreeSet::new();
    for (number, edges) in catalogue.iter().filter(|(n, _)| BRIDGES.contains(n)) {
        for _ in 0..60 {
            let src = ladenheim_source(edges, &mut rng, 999);
            let series_parallel = synthesize_as(&src, Topology::SeriesParallel);
            if series_parallel.as_ref().is_ok_and(|s| s.realisation.as_ref().unwrap().elements <= 5) {
                continue;
            }
            let r = synthesize(&src).unwrap_or_else(|d| panic!("#{number} refused: {d}\n{src}")).realisation.unwrap();
            assert!(r.elements <= 5 && !r.series_parallel, "#{number}:\n{src}{}", r.mnet);
            needed.insert(*number);
        }
    }
    assert_eq!(needed.into_iter().collect::<Vec<_>>(), [70, 95]);
}

#[test]
fn every_regular_biquadratic_takes_two_reactive_elements_and_at_most_five() {
    // Q = (a s² + b s + c)/(d s² + e s + f) with random coefficients; positive-real when
    // ad·x² + (be − af − cd)·x + cf ≥ 0 for x = ω² ≥ 0, and regular (Jiang & Smith 2011) when
    // Re Q(jω) or Re 1/Q(jω) is smallest at ω = 0 or ∞: both decided here on a dense grid in
    // f64, away from the boundaries, independently of the procedure.
    let mut rng = Pcg64Mcg::seed_from_u64(2011);
    let mut regular = 0;
    while regular < 80 {
        let mut draw = || f64::from(1 + rng.next_u32() % 30);
        let (a, b, c, d, e, f) = (draw(), draw(), draw(), draw(), draw(), draw());
        let re = |x: f64, n: [f64; 3], m: [f64; 3]| {
            // Re N(jω)/D(jω) for N = n0 s² + n1 s + n2, ω² = x.
            let (nr, ni, dr, di) = (n[2] - n[0] * x, n[1] * x.sqrt(), m[2] - m[0] * x, m[1] * x.sqrt());
            (nr * dr + ni * di) / (dr * dr + di * di)
        };
        let grid: Vec<f64> = (0..=4000).map(|i| 10f64.powf(-6.0 + 12.0 * f64::from(i) / 4000.0)).collect();
        let smallest_inside = |n, m| grid.iter().map(|&x| re(x, n, m)).fold(f64::INFINITY, f64::min);
        let (q, z) = ([a, b, c], [d, e, f]);
        let inside = smallest_inside(q, z);
        if inside < 1e-6 * (c / f).min(a / d) {
            continue; // not positive-real, or a minimum function, or too near either
        }
        // How far below its smaller end value the real part dips inside (0 when it does not).
        let ends = |n: [f64; 3], m: [f64; 3]| (n[2] / m[2]).min(n[0] / m[0]);
        let dip = |inside: f64, ends: f64| (ends - inside) / ends;
        let (dq, dz) = (dip(inside, ends(q, z)), dip(smallest_inside(z, q), ends(z, q)));
        if dq.min(dz) > 1e-12 {
            continue; // not regular, or too near the boundary to say in f64
        }
        let src = format!("network n = admittance(({a}*s^2 + {b}*s + {c}) / ({d}*s^2 + {e}*s + {f}))\n");
        let s = synthesize_as(&src, Topology::SeriesParallel).unwrap_or_else(|d| panic!("{src}: {d}"));
        let r = s.realisation.unwrap();
        assert!(r.exact && r.springs + r.inerters == 2 && r.elements <= 5, "{src}{}", r.mnet);
        regular += 1;
    }
}

#[test]
fn every_generated_biquadratic_minimum_function_is_realised_exactly() {
    // a = p², c = q², d = r², f = t² make √(acdf) rational; b·e = (pt − qr)² puts the
    // minimum of Re Q(jω) at zero (a minimum function), at ω₀² = qt/(pr).
    let mut rng = Pcg64Mcg::seed_from_u64(2);
    for _ in 0..60 {
        let mut draw = || 1 + (rng.next_u32() % 40) as i64;
        let (p, q, r, t, b) = (draw(), draw(), draw(), draw(), draw());
        let m = (p * t - q * r).pow(2);
        if m == 0 {
            continue;
        }
        // Q = (a s² + b s + c) / (d s² + e s + f) with e = m/b, times b.
        let (a, c, d, f) = (p * p, q * q, r * r, t * t);
        let src = format!(
            "network n = admittance(({}*s^2 + {}*s + {}) / ({}*s^2 + {m}*s + {}))\n",
            a * b,
            b * b,
            c * b,
            d * b,
            f * b
        );
        let s = synthesize_as(&src, Topology::SeriesParallel).unwrap_or_else(|d| panic!("{src}: {d}"));
        let r = s.realisation.unwrap();
        assert!(r.elements <= 8 && r.exact && r.series_parallel, "{src}{}", r.mnet);
        let s = synthesize(&src).unwrap_or_else(|d| panic!("{src}: {d}"));
        let r = s.realisation.unwrap();
        assert!(r.elements <= 7 && r.exact, "{src}{}", r.mnet);
    }
}

#[test]
fn a_long_realisation_is_written_as_a_netlist_that_compiles_back() {
    // A lossless ladder of 24 elements: its expression would pass a line's limit.
    let mut expr = String::from("spring(7 kN/m)");
    for i in 0..23 {
        let part = if i % 2 == 0 { format!("inerter({} kg)", 3 + i) } else { format!("spring({} kN/m)", 5 + i) };
        expr = if i % 2 == 0 { format!("{part} | ({expr})") } else { format!("{part} -- ({expr})") };
    }
    let s = synthesize(&format!("network n = {expr}\n")).unwrap();
    let r = s.realisation.unwrap();
    assert!(r.mnet.contains("terminals top, bottom") && r.mnet.lines().all(|l| l.len() < 4096), "{}", r.mnet);
    assert_eq!(r.springs + r.inerters, s.degree);
}

#[test]
fn a_fractions_denominator_is_digits_only_and_the_error_says_so() {
    for bad in ["spring(1/2e3 N/m)", "spring(1/3.5 N/m)"] {
        let d = mechnet::compile(&format!("network n = {bad}\n"), &Default::default()).unwrap_err();
        assert!(d[0].message.contains("denominator is digits only"), "{bad}: {}", d[0]);
    }
}
