//! Benchmarks of every stage, from reduction to optimisation studies:
//! `cargo bench -p mechnet-tests --bench reduce`. Results and targets are in
//! docs/benchmarks.md. `cargo test` runs each benchmark once, so they cannot rot.

#[path = "../tests/support/mod.rs"]
mod support;

use mechnet::stages::network::{ReduceOptions, Subnetworks};
use mechnet::{CompileOptions, Network, Parameter};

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

/// The options that compile `networks/fsae.mnet`: the logged road it reads.
fn fsae_options() -> CompileOptions {
    let kerb = ("kerb.csv".to_owned(), include_str!("../networks/kerb.csv").to_owned());
    CompileOptions { files: mechnet::Files::from([kerb]), ..CompileOptions::default() }
}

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

/// An `n × n` grid netlist between opposite corners, the kinds and values cycling: every
/// kind in turn when `mixed`, else springs only. Not series-parallel, so reduced from the
/// determinants of its nodal matrix.
fn grid(n: usize, mixed: bool) -> String {
    let kinds = ["spring(%u N/m)", "damper(%u N*s/m)", "inerter(%u kg)"];
    let values = [[20000, 24000, 31000], [900, 1200, 1500], [5, 10, 15]];
    support::grid_netlist(n, |i| {
        let kind = if mixed { i % 3 } else { 0 };
        kinds[kind].replace("%u", &values[kind][i % 3].to_string())
    })
}

/// The exact Q(s) of a grid (`--numeric-only`), the whole compilation.
#[divan::bench(args = [(5, true), (7, true), (10, true), (10, false), (20, false), (45, false)], sample_count = 10)]
fn grid_exact_only(bencher: divan::Bencher, (n, mixed): (usize, bool)) {
    let src = grid(n, mixed);
    let options = CompileOptions { numeric_only: true, ..CompileOptions::default() };
    bencher.bench(|| mechnet::compile(&src, &options).unwrap());
}

fn lowered(src: &str, name: &str) -> (Network, Vec<Parameter>) {
    let parsed = mechnet::stages::syntax::parse(src);
    let (l, d) = mechnet::stages::network::lower(&parsed.tree, &[], &fsae_options().files);
    assert!(d.is_empty());
    let net = l.networks.into_iter().find(|n| n.name == name).unwrap();
    (net, l.parameters)
}

#[divan::bench]
fn sp12_symbolic_and_exact(bencher: divan::Bencher) {
    let (net, params) = lowered(SP12, "sp12");
    bencher.bench(|| {
        mechnet::stages::network::reduce(&net, &params, ReduceOptions::default(), Subnetworks::NONE).unwrap()
    });
}

#[divan::bench]
fn sp12_exact_only(bencher: divan::Bencher) {
    let (net, params) = lowered(SP12, "sp12");
    bencher.bench(|| {
        mechnet::stages::network::reduce(
            &net,
            &params,
            ReduceOptions { symbolic: false, ..ReduceOptions::default() },
            Subnetworks::NONE,
        )
        .unwrap()
    });
}

#[divan::bench]
fn bridge5_symbolic_and_exact(bencher: divan::Bencher) {
    let (net, params) = lowered(FSAE, "bridge");
    bencher.bench(|| {
        mechnet::stages::network::reduce(&net, &params, ReduceOptions::default(), Subnetworks::NONE).unwrap()
    });
}

#[divan::bench]
fn compile_fsae_file() -> mechnet::Module {
    mechnet::compile(divan::black_box(FSAE), &fsae_options()).unwrap()
}

/// The ladder as its file declares it, a chain of named networks: each reduced once, and its
/// Q(s) reused by the next.
fn ladder_compiled(n: usize, numeric_only: bool) -> mechnet::Module {
    let options = CompileOptions { networks: vec!["ladder".into()], numeric_only, ..CompileOptions::default() };
    mechnet::compile(&ladder(n), &options).unwrap()
}

#[divan::bench(args = [10, 20, 40])]
fn ladder_symbolic_and_exact(bencher: divan::Bencher, n: usize) {
    bencher.bench(|| ladder_compiled(n, false));
}

#[divan::bench(args = [10, 100, 1000])]
fn ladder_exact_only(bencher: divan::Bencher, n: usize) {
    bencher.bench(|| ladder_compiled(n, true));
}

/// Positive-realness of the ladder's exact Q(s), decided exactly (Routh on N + D, Sturm on
/// the real part's square-free factors).
#[divan::bench(args = [40, 80, 159, 239, 319], sample_count = 10)]
fn ladder_positive_real(bencher: divan::Bencher, n: usize) {
    let m = ladder_compiled(n, true);
    let q = m.network("ladder").unwrap().reduction.admittance.exact.clone();
    bencher.bench(|| mechnet::stages::eval::positive_real(&q));
}

const QUARTER: &str = "param kt = 70000 N/m\nnetwork parallel = spring(24 kN/m) | damper(1200 N*s/m) | inerter(20 kg)\n\
vehicle q = quarter_car {\n sprung_mass = 63 kg\n unsprung_mass = 12 kg\n tyre_stiffness = kt\n strut = parallel\n}\n\
vehicle h = half_car {\n body_mass = 126 kg\n roll_inertia = 15.1 kg*m^2\n half_track = 0.6 m\n unsprung_mass = 12 kg\n tyre_stiffness = kt\n strut = parallel\n}\n";

fn vehicle_end_to_end(bencher: divan::Bencher, name: &str, input: &str, output: &str) {
    let src = QUARTER;
    let m = mechnet::compile(src, &CompileOptions::default()).unwrap();
    let (v, q) = (m.vehicle(name).unwrap().vehicle.clone(), m.vehicle(name).unwrap().struts.clone());
    let grid = mechnet::FrequencyGrid::default().0;
    bencher.bench(|| {
        let ss = mechnet_vehicle_build(&v, &q);
        let p = mechnet::stages::eval::poles(&ss).unwrap();
        let r =
            mechnet::stages::eval::frequency_response(&ss, ss.input(input).unwrap(), ss.output(output).unwrap(), &grid);
        (p, r)
    });
}

fn mechnet_vehicle_build(v: &mechnet::Vehicle, struts: &[mechnet::Strut]) -> mechnet::StateSpace {
    mechnet::stages::vehicle::build(v, struts).unwrap()
}

/// Codegen, poles and a 200-point response of the quarter car.
#[divan::bench]
fn quarter_car_end_to_end(bencher: divan::Bencher) {
    vehicle_end_to_end(bencher, "q", "zr", "zs_acc");
}

/// Codegen, poles and a 200-point response of the half car.
#[divan::bench]
fn half_car_end_to_end(bencher: divan::Bencher) {
    vehicle_end_to_end(bencher, "h", "zr_right", "roll");
}

/// The exact stability verdict of the quarter car.
#[divan::bench]
fn quarter_car_exact_stability(bencher: divan::Bencher) {
    let m = mechnet::compile(QUARTER, &CompileOptions::default()).unwrap();
    let v = m.vehicle("q").unwrap().clone();
    bencher.bench(|| mechnet::stages::eval::stability(&v.exact_state_matrix()));
}

/// The parts of the end-to-end figures: `q` is the quarter car, `h` the half car.
#[divan::bench_group]
mod vehicle_parts {
    use super::*;

    fn setup(name: &str) -> (mechnet::Vehicle, Vec<mechnet::Strut>, mechnet::StateSpace) {
        let m = mechnet::compile(QUARTER, &CompileOptions::default()).unwrap();
        let v = m.vehicle(name).unwrap();
        (v.vehicle.clone(), v.struts.clone(), v.model.clone())
    }

    #[divan::bench(args = ["q", "h"])]
    fn codegen(bencher: divan::Bencher, name: &str) {
        let (v, q, _) = setup(name);
        bencher.bench(|| mechnet_vehicle_build(&v, &q));
    }

    #[divan::bench(args = ["q", "h"])]
    fn poles(bencher: divan::Bencher, name: &str) {
        let (_, _, ss) = setup(name);
        bencher.bench(|| mechnet::stages::eval::poles(&ss));
    }

    /// zr → zs_acc for the quarter car, zr_right → roll for the half car.
    #[divan::bench(args = ["q", "h"])]
    fn response_200(bencher: divan::Bencher, name: &str) {
        let (_, _, ss) = setup(name);
        let grid = mechnet::FrequencyGrid::default().0;
        let (u, y) = if name == "q" { (0, 1) } else { (1, 2) };
        bencher.bench(|| mechnet::stages::eval::frequency_response(&ss, u, y, &grid));
    }
}

/// A 5 s, 1 kHz quarter-car simulation over a held step (one output), in process.
#[divan::bench]
fn quarter_car_simulate_5s_1khz(bencher: divan::Bencher) {
    let src = format!("{FSAE}\nroad r = step(height = 0.05 m, at = 1 s)\n");
    let m = mechnet::compile(&src, &fsae_options()).unwrap();
    let options = mechnet::SimulateOptions {
        vehicles: vec!["base_quarter".into()],
        road: "r".into(),
        until: 5.0,
        dt: 1e-3,
        outputs: vec!["zs".into()],
        histories: true,
    };
    bencher.bench(|| m.simulate(&options).unwrap());
}

/// The ride-comfort index J1 of the quarter car (Lyapunov), in process.
#[divan::bench]
fn quarter_car_j1_index(bencher: divan::Bencher) {
    let m = mechnet::compile(QUARTER, &CompileOptions::default()).unwrap();
    let ss = m.vehicle("q").unwrap().model.clone();
    let y = ss.output("zs_acc").unwrap();
    bencher.bench(|| {
        mechnet::stages::eval::white_road_rms(&ss, y, &[vec![mechnet::stages::eval::Wheel::undelayed(0)]], 5e-7, 25.0)
            .unwrap()
    });
}

/// The search's fast route: a quarter car's transfer functions as polynomials in s and the
/// strut's ζ = s·Q(s), found once; per evaluation, the strut's N and D composed with them and
/// each variance by Åström's table. Smith & Wang's car with the best layout of ≤ 4 elements,
/// k | ((k₂ | c) -- b) (degree 3).
mod fast_route {
    use mechnet::stages::algebra::Dual;
    use mechnet::stages::eval::candidate_variances;
    use mechnet::stages::vehicle::{CandidateTransfer, Channel, candidate_transfer};

    const CAR: &str = "network best = spring(60 kN/m) | ((spring(20 kN/m) | damper(4 kN*s/m)) -- inerter(300 kg))\n\
vehicle car = quarter_car {\n sprung_mass = 250 kg\n unsprung_mass = 35 kg\n tyre_stiffness = 150 kN/m\n strut = best\n}\n";

    /// The transfer functions of `outputs` from the road, and the strut's N and D.
    fn route(outputs: &[&str]) -> (CandidateTransfer, Vec<f64>, Vec<f64>) {
        let m = mechnet::compile(CAR, &mechnet::CompileOptions::default()).unwrap();
        let v = m.vehicle("car").unwrap();
        let zr = v.model.input("zr").unwrap();
        let channels: Vec<Channel> =
            outputs.iter().map(|o| Channel { output: v.model.output(o).unwrap(), inputs: vec![zr] }).collect();
        let transfer = candidate_transfer(&v.vehicle, v.struts.as_slice(), v.vehicle.struts[0], &channels).unwrap();
        let (n, d) = v.struts[0].admittance.coefficients_f64();
        (transfer, n, d)
    }

    /// One J1 (the body's acceleration) from Q(s), in f64.
    #[divan::bench]
    fn quarter_car_j1(bencher: divan::Bencher) {
        let (transfer, n, d) = route(&["zs_acc"]);
        bencher.bench(|| {
            let mut out = [0.0];
            candidate_variances(&transfer, (divan::black_box(&n), &d), &mut out).unwrap();
            out[0]
        });
    }

    /// J1 and J3 (the tyre's deflection) with their derivatives in `D` directions (here: the
    /// strut's coefficients; from element values the chain rule adds a few products).
    #[divan::bench(consts = [0, 4, 8])]
    fn quarter_car_j1_j3<const D: usize>(bencher: divan::Bencher) {
        let (transfer, n, d) = route(&["zs_acc", "tyre"]);
        // Each nonzero coefficient a direction, while there are directions (a zero one is
        // structural: its derivatives are 0 too).
        let mut next = 0;
        let mut dual = |c: &[f64]| -> Vec<Dual<D>> {
            let mut direction = |x: f64| {
                next += 1;
                if x != 0.0 && next <= D { Dual::variable(x, next - 1, 1.0) } else { Dual::constant(x) }
            };
            c.iter().map(|&x| direction(x)).collect()
        };
        let (n, d) = (dual(&n), dual(&d));
        bencher.bench(|| {
            let mut out = [Dual::<D>::constant(0.0); 2];
            candidate_variances(&transfer, (divan::black_box(&n), &d), &mut out).unwrap();
            out
        });
    }

    /// Finding the transfer functions, once per search (exact rationals).
    #[divan::bench]
    fn quarter_car_transfer_once(bencher: divan::Bencher) {
        bencher.bench(|| route(&["zs_acc", "tyre"]));
    }
}

const PAPER_QUARTER: &str = include_str!("../networks/paper/quarter.mnet");
const PAPER_HALF: &str = include_str!("../networks/paper/half.mnet");

/// One `optimize` study of the paper's files, in process (compilation included): the quarter
/// car's and the half car's, each by response surfaces (L27 design, surfaces, SQP,
/// verification) and directly on the true model (multi-start COBYLA).
#[divan::bench(args = ["qc_rsm", "qc_direct", "hc_rsm", "hc_direct"], sample_count = 10)]
fn paper_study(name: &str) -> mechnet::OptimizeReport {
    let src = if name.starts_with("qc") { PAPER_QUARTER } else { PAPER_HALF };
    let request = mechnet::OptimizeOptions { studies: vec![name.into()], method: None };
    mechnet::compile(divan::black_box(src), &CompileOptions::default())
        .expect("the file compiles")
        .optimize(&request)
        .unwrap()
}

const FSAE_FULL: &str = include_str!("../networks/fsae_full.mnet");

/// The full car of networks/fsae_full.mnet with four parallel-inerter struts (7 coordinates,
/// 14 states), in process.
mod full_car {
    use super::*;

    fn module() -> mechnet::Module {
        let src = FSAE_FULL.replace("rear_strut          = base", "rear_strut          = parallel");
        mechnet::compile(&src, &CompileOptions::default()).unwrap()
    }

    /// Codegen, poles and a 200-point response zr_fl → z.
    #[divan::bench]
    fn codegen_poles_response_200(bencher: divan::Bencher) {
        let m = module();
        let v = m.vehicle("fsae_inerter").unwrap();
        let (vehicle, q) = (v.vehicle.clone(), v.struts.clone());
        let grid = mechnet::FrequencyGrid::default().0;
        bencher.bench(|| {
            let ss = mechnet::stages::vehicle::build(&vehicle, q.as_slice()).unwrap();
            let p = mechnet::stages::eval::poles(&ss).unwrap();
            (p, mechnet::stages::eval::frequency_response(&ss, 0, 0, &grid))
        });
    }

    /// A 5 s, 1 kHz simulation over a one-sided bump, the rear wheels delayed.
    #[divan::bench]
    fn simulate_5s_1khz_wheelbase_delay(bencher: divan::Bencher) {
        let m = module();
        let options = mechnet::SimulateOptions {
            vehicles: vec!["fsae_inerter".into()],
            road: "kerb_left".into(),
            until: 5.0,
            dt: 1e-3,
            outputs: vec!["z".into(), "roll".into()],
            histories: false,
        };
        bencher.bench(|| m.simulate(&options).unwrap());
    }

    /// J1 under a white road on both sides, the rear wheels delayed by the wheelbase at 20 m/s:
    /// one real Schur form of the 14 × 14 state matrix (Bartels–Stewart), two gramians per side
    /// and e^(Aτ).
    #[divan::bench]
    fn j1_wheelbase_delay(bencher: divan::Bencher) {
        use mechnet::stages::eval::Wheel;
        let m = module();
        let ss = m.vehicle("fsae_inerter").unwrap().model.clone();
        let (y, i) = (ss.output("z_acc").unwrap(), |n: &str| ss.input(n).unwrap());
        let tau = 1.55 / 20.0;
        let sides = [
            vec![Wheel::undelayed(i("zr_fl")), Wheel { input: i("zr_rl"), delay: tau }],
            vec![Wheel::undelayed(i("zr_fr")), Wheel { input: i("zr_rr"), delay: tau }],
        ];
        bencher.bench(|| mechnet::stages::eval::white_road_rms(&ss, y, &sides, 5e-7, 20.0).unwrap());
    }

    /// The exact stability verdict (characteristic polynomial of the exact state matrix).
    #[divan::bench]
    fn exact_stability(bencher: divan::Bencher) {
        let m = module();
        let v = m.vehicle("fsae_inerter").unwrap();
        bencher.bench(|| mechnet::stages::eval::stability(&v.exact_state_matrix()));
    }
}

/// Topology search: every network of the limits, each optimised for J1 under a J3 limit.
/// The best positive-real strut of each McMillan degree ≤ 4 for Smith & Wang's car
/// (networks/passive.mnet's `best_passive` at degree 4): SLSQP over the positive-real family
/// on the fast route, each optimum made exact, realised and measured on the exact model.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn best_passive_up_to_degree_4(bencher: divan::Bencher) {
    // The file without its layout search, which would otherwise run for the comparison.
    let text = include_str!("../networks/passive.mnet").replace("degree <= 3", "degree <= 4");
    let text = text.split("search best_layout").next().unwrap();
    let m = mechnet::compile(text, &Default::default()).unwrap();
    let options = mechnet::search::SearchOptions { searches: vec!["best_passive".into()], ..Default::default() };
    bencher.bench(|| m.search(&options).unwrap());
}

mod search {
    use mechnet::search::SearchOptions;

    fn module(limits: &str) -> mechnet::Module {
        let text = include_str!("../networks/search.mnet")
            .replace("spring <= 2, damper <= 1, inerter <= 1, total <= 4", limits);
        mechnet::compile(&text, &Default::default()).unwrap()
    }

    /// The 5-element search of docs/benchmarks.md (springs, dampers, inerters ≤ 2 each).
    #[divan::bench(sample_count = 3, sample_size = 1)]
    fn five_elements(bencher: divan::Bencher) {
        let m = module("spring <= 2, damper <= 2, inerter <= 2, total <= 5");
        bencher.bench(|| m.search(&SearchOptions::default()).unwrap());
    }

    /// One candidate's share: the 4-element search on one thread, per candidate.
    #[divan::bench(sample_count = 5, sample_size = 1)]
    fn four_elements_one_thread(bencher: divan::Bencher) {
        let m = module("spring <= 2, damper <= 1, inerter <= 1, total <= 4");
        bencher.bench(|| m.search(&SearchOptions { threads: Some(1), ..Default::default() }).unwrap());
    }

    /// Enumerating and pruning every network of at most 7 elements.
    #[divan::bench(sample_count = 5, sample_size = 1)]
    fn enumerate_seven(bencher: divan::Bencher) {
        let m = module("spring <= 7, damper <= 7, inerter <= 7, total <= 7");
        let mechnet::stages::network::SearchSpace::Layouts { limits, .. } = m.searches()[0].space else {
            unreachable!("a layout search")
        };
        bencher.bench(|| mechnet::search::candidates(limits));
    }
}

/// Parameter sweeps: J1 and J3 at 2 000 points of the quarter car.
mod sweep {
    use mechnet::sweep::SweepOptions;

    /// A 40 × 50 grid of the spring and the inertance (docs/benchmarks.md: < 0.2 s).
    #[divan::bench(sample_count = 10, sample_size = 1)]
    fn j1_j3_2000_points(bencher: divan::Bencher) {
        let text = include_str!("../networks/sweep.mnet")
            .replace(
                "k 20 kN/m .. 28 kN/m by 2 kN/m, b 0 kg .. 40 kg in 5",
                "k 20 kN/m .. 28 kN/m in 40, b 0 kg .. 40 kg in 50",
            )
            .replace("measure = J1, J3, peak(zs, hump), band_peak(zr:zs_acc, 1 Hz .. 4 Hz)", "measure = J1, J3");
        let m = mechnet::compile(&text, &Default::default()).unwrap();
        assert_eq!(m.sweeps()[0].axes.iter().map(|a| a.values.len()).product::<usize>(), 2000);
        bencher.bench(|| m.sweep(&SweepOptions::default()).unwrap());
    }
}

/// `mechnet list` of a chain of N vehicles each derived from the one before: each derivation
/// is found once, so the cost grows as N.
#[divan::bench(args = [1000, 4000, 20000], sample_count = 5)]
fn derived_vehicle_chain(bencher: divan::Bencher, n: usize) {
    let mut src = String::from(
        "network base = spring(24 kN/m) | damper(1200 N*s/m)\n\
         vehicle v0 = quarter_car {\n  sprung_mass = 63 kg\n  unsprung_mass = 12 kg\n  tyre_stiffness = 70 kN/m\n  strut = base\n}\n",
    );
    src.extend((1..n).map(|i| format!("vehicle v{i} = v{} {{ }}\n", i - 1)));
    bencher.bench(|| mechnet::list(divan::black_box(&src), &CompileOptions::default()).unwrap());
}

/// `mechnet check` of one check of N assertions: positions by a line index, so linear in N.
#[divan::bench(args = [5000, 50000], sample_count = 5)]
fn many_assertions(bencher: divan::Bencher, n: usize) {
    let assertions: String = (0..n).map(|_| "  static_stiffness(base) == 24 kN/m ± 1 %\n").collect();
    let src = format!("network base = spring(24 kN/m) | damper(1200 N*s/m)\ncheck many {{\n{assertions}}}\n");
    let program = mechnet::Program::from_text(&src, &mechnet::Files::new());
    let module = mechnet::compile_program(&program, &CompileOptions::default()).unwrap();
    bencher.bench(|| module.check());
}

/// Synthesis: the exact procedure alone (`mechnet_synth::synthesize`, its own proof included)
/// and the whole of `Module::synthesize` (compiling the realisation again to prove it).
#[divan::bench_group]
mod synthesis {
    use super::*;
    use mechnet::synthesis::Topology;

    const CASES: [(&str, &str); 4] = [
        // A biquadratic minimum function: Pantell's bridge of seven elements.
        ("biquadratic_minimum", "admittance((1000*s^2 + 4000*s + 9000) / (s^2 + s + 1))"),
        // Lossless of degree 6: a continued fraction of six springs and inerters.
        (
            "lossless_degree_6",
            "spring(20 kN/m) -- (inerter(3 kg) | spring(7 kN/m) -- (inerter(11 kg) | spring(13 kN/m) -- inerter(17 kg)))",
        ),
        // A regular degree-4 admittance of all three kinds.
        (
            "general_degree_4",
            "spring(60 kN/m) | (spring(12 kN/m) | damper(4 kN*s/m)) -- inerter(300 kg) | damper(2 kN*s/m) -- inerter(50 kg)",
        ),
        // A degree-4 minimum function at ω² = 3 ± √5: Bott and Duffin's steps at irrational
        // points, values to 17 digits.
        ("irrational_degree_4", "admittance((s^4 + s^3 + 5*s^2 + 2*s + 4) / (s^4 + s^3 + 8*s^2 + 2*s + 4))"),
    ];

    fn module(case: &str) -> mechnet::Module {
        let (_, text) = CASES.iter().find(|(name, _)| *name == case).unwrap();
        mechnet::compile(&format!("network n = {text}\n"), &CompileOptions::default()).unwrap()
    }

    #[divan::bench(args = ["biquadratic_minimum", "lossless_degree_6", "general_degree_4", "irrational_degree_4"])]
    fn procedure(bencher: divan::Bencher, case: &str) {
        let q = module(case).network("n").unwrap().reduction.admittance.exact.clone();
        bencher.bench(|| mechnet::stages::synth::synthesize(divan::black_box(&q), Topology::Any).unwrap());
    }

    #[divan::bench(args = ["biquadratic_minimum", "lossless_degree_6", "general_degree_4", "irrational_degree_4"])]
    fn proven(bencher: divan::Bencher, case: &str) {
        let m = module(case);
        bencher.bench(|| m.synthesize("n", Topology::Any).unwrap());
    }
}
