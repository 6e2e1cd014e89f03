//! Checks measure with the implementations `analyze`, `simulate` and the indices use: each
//! value a check reports equals the same quantity computed through those commands' own API.

mod support;

use mechnet::{AnalyzeOptions, SimulateOptions};

fn module_and_sources(src: &str) -> (mechnet::Module, mechnet::Program) {
    let car = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/networks/car.mnet")).unwrap();
    let root = mechnet::Loaded::new("candidate.mnet", src.to_owned());
    let program = mechnet::Program::load("candidate.mnet", root, &mut |path: &str| {
        if path == "car.mnet" { Ok(mechnet::Loaded::new(path, car.clone())) } else { Err(format!("no {path}")) }
    });
    let module = mechnet::compile_program(&program, &Default::default())
        .unwrap_or_else(|d| panic!("{}", mechnet::render_in(&d, &program.sources)));
    (module, program)
}

const CANDIDATE: &str = "import \"car.mnet\"\n\
network s5 = spring(30 kN/m) | (damper(1500 N*s/m) -- inerter(15 kg))\n\
vehicle s5_q = fsae_quarter { strut = s5 }\n\
check values {\n\
  J1(s5_q) >= 0 m/s^2\n\
  J3(s5_q, roughness = 2e-7 m^3, speed = 15 m/s) >= 0 N\n\
  peak(s5_q, zs, hump) >= 0 m\n\
  rms(s5_q, travel, hump, until = 3 s, dt = 0.5 ms) >= 0 m\n\
  band_peak(s5_q, zr:zs_acc, 1 Hz .. 4 Hz) >= 0\n\
  static_stiffness(s5) >= 0 N/m\n\
  inertance(s5) >= 0 kg\n\
  elements(s5) >= 0\n\
  least_damping(s5_q) >= 0\n\
  natural_frequency(s5_q) >= 0 Hz\n\
  stability_margin(s5_q) >= 0\n\
  states(s5_q) >= 0\n\
}\n";

#[test]
fn check_measures_equal_the_commands_own_numbers() {
    let (m, _) = module_and_sources(CANDIDATE);
    let reports = m.check();
    let lhs: Vec<f64> = reports[0].assertions.iter().map(|a| a.lhs.unwrap()).collect();
    assert!(reports[0].passed, "{:?}", reports[0]);
    let close =
        |a: f64, b: f64, what: &str| assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-300), "{what}: {a} vs {b}");

    // J1 and J3 as `analyze --roughness --speed` reports them.
    let indices = |kappa: f64, speed: f64| {
        let o =
            AnalyzeOptions { vehicles: vec!["s5_q".into()], white_road: Some((kappa, speed)), ..Default::default() };
        m.analyze(&o).unwrap().vehicles[0].indices.clone().unwrap()
    };
    close(lhs[0], indices(5e-7, 25.0).j1.unwrap(), "J1 at the default settings");
    close(lhs[1], indices(2e-7, 15.0).j3.unwrap(), "J3 with its settings");
    // Time measures as `simulate` reports them.
    let sim = |until: f64, dt: f64, output: &str| {
        let o = SimulateOptions {
            vehicles: vec!["s5_q".into()],
            road: "hump".into(),
            until,
            dt,
            outputs: vec![output.into()],
            histories: false,
        };
        m.simulate(&o).unwrap().simulations[0].outputs[0].summary.clone()
    };
    close(lhs[2], sim(5.0, 1e-3, "zs").peak, "peak(zs, hump)");
    close(lhs[3], sim(3.0, 5e-4, "travel").rms, "rms(travel, hump) with until and dt");
    // The band peak: at least the largest gain on a fine grid of the band, and no more than
    // a hair above it (the peak is refined between grid points).
    let v = m.vehicle("s5_q").unwrap();
    let ss = &v.model;
    let grid: Vec<f64> = (0..=4000).map(|i| 1.0 + 3.0 * i as f64 / 4000.0).collect();
    let r = mechnet::stages::eval::frequency_response(ss, ss.input("zr").unwrap(), ss.output("zs_acc").unwrap(), &grid);
    let top = r.magnitude.iter().copied().fold(0.0, f64::max);
    assert!(lhs[4] >= top * (1.0 - 1e-12) && lhs[4] <= top * (1.0 + 1e-4), "band peak {} vs grid {top}", lhs[4]);
    // The network's: k = 30 kN/m at rest; the inerter is behind a damper, so none at high
    // frequency; three elements.
    close(lhs[5], 30e3, "static stiffness");
    assert_eq!((lhs[6], lhs[7]), (0.0, 3.0));
    // The poles' properties from the certified poles `analyze` prints.
    let report = m.analyze(&AnalyzeOptions { vehicles: vec!["s5_q".into()], ..Default::default() }).unwrap();
    let poles = &report.vehicles[0].poles;
    let zeta = poles.iter().map(|p| -p.re / p.re.hypot(p.im)).fold(f64::INFINITY, f64::min);
    close(lhs[8], zeta, "least damping");
    let fn_hz = poles.iter().filter(|p| p.im != 0.0).map(|p| p.re.hypot(p.im)).fold(f64::INFINITY, f64::min)
        / (2.0 * std::f64::consts::PI);
    close(lhs[9], fn_hz, "natural frequency");
    close(lhs[10], -poles.iter().map(|p| p.re).fold(f64::NEG_INFINITY, f64::max), "stability margin");
    assert_eq!(lhs[11], report.vehicles[0].states as f64);
}

#[test]
fn a_measure_on_both_sides_is_one_number_and_verdicts_are_the_exact_ones() {
    let src = "import \"car.mnet\"\n\
               network bad = admittance((s^2 - 2*s + 400) / (s + 1))\n\
               check twice {\n  positive_real(bad)\n  J1(fsae_quarter) <= 0.97 * J1(fsae_quarter)\n  J1(fsae_quarter) >= 1 m/s^2\n}\n";
    let (m, _) = module_and_sources(src);
    let r = &m.check()[0];
    assert!(!r.passed);
    let verdict = mechnet::stages::eval::positive_real(&m.network("bad").unwrap().reduction.admittance.exact);
    assert!(!verdict.positive_real);
    assert!(!r.assertions[0].passed && r.assertions[0].message.contains(&verdict.describe()), "{:?}", r.assertions[0]);
    // Both sides of the second line are one measure: the same number, scaled.
    let a = &r.assertions[1];
    assert_eq!(a.rhs.unwrap(), 0.97 * a.lhs.unwrap());
    assert!(!a.passed && r.assertions[2].passed);
    assert_eq!((a.line, r.assertions[2].line), (5, 6));
    assert_eq!(a.text, "J1(fsae_quarter) <= 0.97 * J1(fsae_quarter)");
}
