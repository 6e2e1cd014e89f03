//! Topology search against independent truth: the analytic J1 optimum of a spring ∥ damper
//! strut, the one-inerter layouts of Smith & Wang (2004) optimised on their own by a grid
//! refinement, every candidate positive-real, sharded runs merging bit for bit into the
//! unsharded ranking, and results that do not depend on the thread count.

use mechnet::NetworkSpec as N;
use mechnet::search::topology::{Kind, Shape};
use mechnet::search::{SearchOptions, SearchReport, merge};
use mechnet::stages::eval::{Wheel, white_road_rms};
use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Smith & Wang's quarter car (2004): ms = 250 kg, mu = 35 kg, kt = 150 kN/m.
const CAR: &str = "\
network conventional = spring(60 kN/m) | damper(3 kN*s/m)
vehicle car = quarter_car {
  sprung_mass    = 250 kg
  unsprung_mass  = 35 kg
  tyre_stiffness = 150 kN/m
  strut          = conventional
}
";

const K: f64 = 60e3;

fn run(search_block: &str, options: &SearchOptions) -> SearchReport {
    let module = mechnet::compile(&format!("{CAR}{search_block}"), &Default::default()).unwrap();
    module.search(options).unwrap()
}

#[test]
fn the_spring_damper_optimum_is_the_closed_form() {
    // J1² ∝ ((ms + mu)·k²/c + kt·c) / ms² for k ∥ c, least at c = k·√((ms + mu)/kt).
    let report = run(
        "search kc {\n  vehicle = car\n  elements = spring <= 1, damper <= 1\n  \
         values = spring 10 kN/m .. 1000 kN/m, damper 300 N*s/m .. 30 kN*s/m\n  \
         require = static_stiffness == 60 kN/m\n  minimize = J1\n}\n",
        &SearchOptions::default(),
    );
    let s = &report.searches[0];
    // spring, damper, spring | damper, spring -- damper: the last lacks a static stiffness.
    assert_eq!((s.enumerated, s.candidates, s.feasible), (4, 2, 1));
    let best = &s.ranking[0];
    assert_eq!(best.shape, "spring | damper");
    let c_star = K * (285.0f64 / 150e3).sqrt();
    assert!((best.values[1].value - c_star).abs() < 1e-3 * c_star, "{} vs {c_star}", best.values[1].value);
    let f = |c: f64| (285.0 * K * K / c + 150e3 * c).sqrt();
    let expected = s.baseline * f(c_star) / f(3000.0);
    assert!((best.objective - expected).abs() < 1e-6 * expected, "{} vs {expected}", best.objective);
}

/// J1 (up to its constant factor) of the car with `strut`, for the grid refinement.
fn j1(module: &mut mechnet::Module, strut: &N) -> f64 {
    let n = module.networks().len();
    let name = format!("s{n}");
    module.add_network(&name, strut).unwrap();
    let v = module.add_vehicle_with_strut(&format!("v{n}"), "car", &name).unwrap();
    let acc = v.model.output("zs_acc").unwrap();
    white_road_rms(&v.model, acc, &[vec![Wheel { input: 0, delay: 0.0 }]], 5e-7, 25.0).unwrap_or(f64::INFINITY)
}

/// Minimises `f` over the box (in the logarithms of the values) by refining a grid around
/// the best point: 7 points per variable, the box shrunk by 3 each round.
fn refine(lower: &[f64], upper: &[f64], f: &mut dyn FnMut(&[f64]) -> f64) -> (Vec<f64>, f64) {
    let n = lower.len();
    let (mut lo, mut hi): (Vec<f64>, Vec<f64>) =
        (lower.iter().map(|v| v.ln()).collect(), upper.iter().map(|v| v.ln()).collect());
    let mut best = (vec![0.0; n], f64::INFINITY);
    for _ in 0..9 {
        let mut index = vec![0usize; n];
        loop {
            let x: Vec<f64> = (0..n).map(|j| (lo[j] + (hi[j] - lo[j]) * index[j] as f64 / 6.0).exp()).collect();
            let v = f(&x);
            if v < best.1 {
                best = (x, v);
            }
            let mut j = 0;
            while j < n && index[j] == 6 {
                index[j] = 0;
                j += 1;
            }
            if j == n {
                break;
            }
            index[j] += 1;
        }
        for j in 0..n {
            let (l, u) = (lower[j].ln(), upper[j].ln());
            let width = (hi[j] - lo[j]) / 3.0;
            let centre = best.0[j].ln();
            lo[j] = (centre - width / 2.0).max(l);
            hi[j] = (centre + width / 2.0).min(u);
        }
    }
    best
}

#[test]
fn smith_and_wang_layouts_are_candidates_and_the_search_beats_them() {
    // The one-inerter layouts of the kind Smith & Wang compare: the static spring beside a
    // branch of a damper, an inerter and at most one more spring.
    let (k, c, b) = (Shape::Leaf(Kind::Spring), Shape::Leaf(Kind::Damper), Shape::Leaf(Kind::Inerter));
    let p = |v: Vec<Shape>| Shape::Parallel(sorted(v));
    let s = |v: Vec<Shape>| Shape::Series(sorted(v));
    let layouts: Vec<Layout> = vec![
        (
            "k | c",
            p(vec![k.clone(), c.clone()]),
            Box::new(|x: &[f64]| N::parallel([N::spring(K), N::damper(x[0])])),
            vec![(300.0, 30e3)],
        ),
        (
            "k | c | b",
            p(vec![k.clone(), c.clone(), b.clone()]),
            Box::new(|x: &[f64]| N::parallel([N::spring(K), N::damper(x[0]), N::inerter(x[1])])),
            vec![(300.0, 30e3), (1.0, 500.0)],
        ),
        (
            "k | (c -- b)",
            p(vec![k.clone(), s(vec![c.clone(), b.clone()])]),
            Box::new(|x: &[f64]| N::parallel([N::spring(K), N::series([N::damper(x[0]), N::inerter(x[1])])])),
            vec![(300.0, 30e3), (1.0, 500.0)],
        ),
        (
            "k | ((k1 | c) -- b)",
            p(vec![k.clone(), s(vec![b.clone(), p(vec![k.clone(), c.clone()])])]),
            Box::new(|x: &[f64]| {
                N::parallel([
                    N::spring(K),
                    N::series([N::parallel([N::spring(x[2]), N::damper(x[0])]), N::inerter(x[1])]),
                ])
            }),
            vec![(300.0, 30e3), (1.0, 500.0), (10e3, 1e6)],
        ),
        (
            "k | (c -- (k1 | b))",
            p(vec![k.clone(), s(vec![c.clone(), p(vec![k.clone(), b.clone()])])]),
            Box::new(|x: &[f64]| {
                N::parallel([
                    N::spring(K),
                    N::series([N::damper(x[0]), N::parallel([N::spring(x[2]), N::inerter(x[1])])]),
                ])
            }),
            vec![(300.0, 30e3), (1.0, 500.0), (10e3, 1e6)],
        ),
    ];
    let report = run(
        "search sw {\n  vehicle = car\n  elements = spring <= 2, damper <= 1, inerter <= 1\n  \
         values = spring 10 kN/m .. 1000 kN/m, damper 300 N*s/m .. 30 kN*s/m, inerter 1 kg .. 500 kg\n  \
         require = static_stiffness == 60 kN/m ± 0.5 %\n  minimize = J1\n  keep = 1000\n}\n",
        &SearchOptions::default(),
    );
    let result = &report.searches[0];
    let module = mechnet::compile(CAR, &Default::default()).unwrap();
    let own = j1(&mut module.clone(), &N::parallel([N::spring(K), N::damper(3000.0)]));
    let limits = mechnet::stages::network::ElementLimits { spring: 2, damper: 1, inerter: 1, total: 4 };
    let (enumerated, candidates) = mechnet::search::candidates(limits);
    assert_eq!((enumerated, candidates.len()), (result.enumerated, result.candidates));
    let mut best_layout = f64::INFINITY;
    for (name, shape, build, bounds) in &layouts {
        assert!(candidates.contains(shape), "{name} is not a candidate");
        let mut m = module.clone();
        let (lower, upper): (Vec<f64>, Vec<f64>) = bounds.iter().copied().unzip();
        let (_, independent) = refine(&lower, &upper, &mut |x| j1(&mut m, &build(x)));
        // The search's value for the layout, as a ratio to the vehicle's own strut.
        let found =
            result.ranking.iter().find(|r| r.shape == shape.mnet(None)).unwrap_or_else(|| panic!("{name} ranked"));
        let (ours, theirs) = (found.objective / result.baseline, independent / own);
        // The gradient route meets the grid to 2·10⁻⁷ (the derivative-free one did to 7·10⁻⁵).
        assert!((ours - theirs).abs() < 1e-6 * theirs, "{name}: search {ours}, grid {theirs}");
        best_layout = best_layout.min(ours);
    }
    assert!(result.ranking[0].objective / result.baseline <= best_layout * (1.0 + 1e-9));
}

/// A layout: its name, its shape, the strut at the free values, and their bounds.
type Layout = (&'static str, Shape, Box<dyn Fn(&[f64]) -> N>, Vec<(f64, f64)>);

fn sorted(mut v: Vec<Shape>) -> Vec<Shape> {
    v.sort();
    v
}

#[test]
fn every_candidate_is_positive_real() {
    let l = [2, 2, 2];
    let shapes = mechnet::search::topology::shapes_within(l, 5);
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    for shape in shapes.iter().filter(|s| !s.has_like_pair()) {
        let values: Vec<f64> = shape
            .leaves()
            .iter()
            .map(|_| 10f64.powf(1.0 + 4.0 * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64))
            .collect();
        let q = shape.spec(&values).compile("x").unwrap().reduction.admittance.exact;
        assert!(mechnet::positive_real(&q).positive_real, "{}", shape.mnet(Some(&values)));
    }
}

const SHARDED: &str = "search best {\n  vehicle = car\n  elements = spring <= 2, damper <= 1, inerter <= 1, total <= 4\n  \
    values = spring 10 kN/m .. 1000 kN/m, damper 300 N*s/m .. 30 kN*s/m, inerter 1 kg .. 500 kg\n  \
    require = static_stiffness == 60 kN/m ± 0.5 %\n  minimize = J1\n  subject_to = J3 <= 1.0 * J3(car)\n  keep = 8\n}\n";

#[test]
fn shards_merge_into_the_unsharded_ranking_bit_for_bit() {
    let whole = run(SHARDED, &SearchOptions { threads: Some(2), ..Default::default() });
    let one_thread = run(SHARDED, &SearchOptions { threads: Some(1), ..Default::default() });
    let same = |a: &SearchReport, b: &SearchReport| {
        let (a, b) = (&a.searches[0], &b.searches[0]);
        serde_json::to_string(&(&a.ranking, &a.pareto, a.feasible, a.evaluations)).unwrap()
            == serde_json::to_string(&(&b.ranking, &b.pareto, b.feasible, b.evaluations)).unwrap()
    };
    assert!(same(&whole, &one_thread), "the thread count changed the result");
    // Through JSON, as `mechnet merge` reads them.
    let shards: Vec<SearchReport> = (1..=3)
        .map(|i| {
            let r = run(SHARDED, &SearchOptions { shard: Some((i, 3)), ..Default::default() });
            serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap()
        })
        .collect();
    assert_eq!(shards.iter().map(|s| s.searches[0].evaluated).sum::<usize>(), whole.searches[0].candidates);
    let merged = merge(&shards).unwrap();
    assert!(same(&merged, &whole), "merged:\n{merged:#?}\nwhole:\n{whole:#?}");
    assert!(!whole.searches[0].ranking.is_empty() && !whole.searches[0].pareto.is_empty());
    // A shard missing, or given twice, is refused.
    assert!(merge(&shards[..2]).is_err());
    assert!(merge(&[shards[0].clone(), shards[0].clone(), shards[1].clone()]).is_err());
}

#[test]
fn a_candidate_the_gradient_route_cannot_start_is_optimised_on_the_direct_route() {
    // At the centre start every value of a kind is equal, so the two (k | b) in series are equal
    // and N(s)/D(s) built from the tree keeps their common factor b s² + k: an undamped mode
    // Åström's table refuses (the exact reduction cancels it). With one start the
    // gradient route reaches no point, and the candidate is optimised on the direct route.
    let report = run(
        "search one {\n  vehicle = car\n  elements = spring <= 2, damper <= 1, inerter <= 2, total <= 5\n  \
         values = spring 10 kN/m .. 1000 kN/m, damper 300 N*s/m .. 30 kN*s/m, inerter 1 kg .. 500 kg\n  \
         require = static_stiffness == 60 kN/m ± 0.5 %\n  minimize = J1\n  starts = 1\n  keep = 1000\n}\n",
        &SearchOptions::default(),
    );
    let s = &report.searches[0];
    let found = s.ranking.iter().find(|r| r.shape == "damper | ((spring | inerter) -- (spring | inerter))");
    let found = found.expect("the candidate is ranked");
    // Its J1 against its own values, recomputed through the public API.
    let strut = N::parallel([
        N::damper(found.values[0].value),
        N::series([
            N::parallel([N::spring(found.values[1].value), N::inerter(found.values[2].value)]),
            N::parallel([N::spring(found.values[3].value), N::inerter(found.values[4].value)]),
        ]),
    ]);
    // Its J1 from `analyze` (the reported route, exact where f64 cannot solve it).
    let mut module = mechnet::compile(CAR, &Default::default()).unwrap();
    module.add_network("found", &strut).unwrap();
    module.add_vehicle_with_strut("with_found", "car", "found").unwrap();
    let options = mechnet::AnalyzeOptions {
        vehicles: vec!["with_found".into()],
        white_road: Some((5e-7, 25.0)),
        ..Default::default()
    };
    let report = module.analyze(&options).unwrap();
    let analysed = report.vehicles[0].indices.as_ref().and_then(|i| i.j1).expect("J1");
    assert!((found.objective - analysed).abs() < 1e-9 * analysed, "{} against {analysed}", found.objective);
}

#[test]
fn bad_searches_are_located_errors() {
    let bad = |block: &str| match mechnet::compile(&format!("{CAR}{block}"), &Default::default()) {
        Ok(_) => panic!("{block} compiled"),
        Err(d) => d.iter().map(|d| d.message.clone()).collect::<Vec<_>>().join("; "),
    };
    let base = "  vehicle = car\n  elements = spring <= 1, damper <= 1\n  values = spring 10 kN/m .. 100 kN/m, damper 1 kN*s/m .. 5 kN*s/m\n";
    assert!(bad(&format!("search s {{\n{base}}}\n")).contains("needs `minimize`"));
    assert!(
        bad(&format!("search s {{\n{base}  minimize = J1\n  subject_to = J3 <= 1.0 * J3(nope)\n}}\n")).contains("nope")
    );
    assert!(bad(&format!("search s {{\n{base}  minimize = J9\n}}\n")).contains("J9"));
    assert!(bad("search s {\n  vehicle = car\n  elements = spring <= 9\n  values = spring 1 N/m .. 2 N/m\n  minimize = J1\n}\n").contains("0 to 8"));
    assert!(bad("search s {\n  vehicle = car\n  elements = spring <= 1, damper <= 1\n  values = spring 1 N/m .. 2 N/m\n  minimize = J1\n}\n").contains("no range"));
    assert!(
        bad(&format!("search s {{\n{base}  minimize = J1\n  require = static_stiffness == 2 kg\n}}\n"))
            .contains("stiffness")
    );
}

#[test]
fn a_search_is_known_by_what_it_means_not_by_where_it_is_declared() {
    // One shard of many: the identity without running the candidates.
    let options = SearchOptions { shard: Some((1, 1000)), ..Default::default() };
    let identity = |src: &str| {
        let module = mechnet::compile(src, &Default::default()).unwrap();
        module.search(&options).unwrap().searches[0].identity.clone()
    };
    let other = "network soft = spring(20 kN/m) | damper(1 kN*s/m)\n\
        vehicle other = quarter_car {\n  sprung_mass = 300 kg\n  unsprung_mass = 40 kg\n  tyre_stiffness = 180 kN/m\n  strut = soft\n}\n";
    let written = identity(&format!("{CAR}{other}{SHARDED}"));
    // Other declarations first: every handle of the search moves, its meaning does not.
    assert_eq!(identity(&format!("{other}{SHARDED}{CAR}")), written);
    assert_eq!(identity(&format!("{other}{CAR}\n# a comment\n{SHARDED}")), written);
    // What it means, changed: another search.
    let seeded = SHARDED.replace("  keep = 8\n", "  keep = 8\n  seed = 7\n");
    assert_ne!(identity(&format!("{CAR}{other}{seeded}")), written);
    let relative_to_other = SHARDED.replace("J3(car)", "J3(other)");
    assert_ne!(identity(&format!("{CAR}{other}{relative_to_other}")), written);
    let stiffer_tyre = CAR.replace("150 kN/m", "160 kN/m");
    assert_ne!(identity(&format!("{stiffer_tyre}{other}{SHARDED}")), written);
}

/// A positive-real search is compared with a layout search that asks the same question, and
/// only with one: its constraints in any order, its static stiffness's tolerance and the
/// settings no measure of it reads aside; another objective, limit, stiffness, speed or
/// vehicle is another question.
#[test]
fn a_positive_real_search_pairs_with_the_layout_searches_that_ask_its_question() {
    let pr = "search pr {\n  vehicle = car\n  admittance = positive_real(degree <= 2)\n  \
              require = static_stiffness == 60 kN/m\n  minimize = J1\n  subject_to = J3 <= 1.0 * J3(car), J1 <= 3\n}\n";
    let layout = |changes: &[(&str, &str)]| {
        let mut text = "search LAYOUT {\n  vehicle = car\n  elements = spring <= 1, damper <= 1\n  \
                        values = spring 10 kN/m .. 1000 kN/m, damper 300 N*s/m .. 30 kN*s/m\n  \
                        require = static_stiffness == 60 kN/m ± 0.5 %\n  minimize = J1\n  \
                        subject_to = J1 <= 3, J3 <= 1.0 * J3(car)\n  until = 10 s\n}\n"
            .to_owned();
        for (from, to) in changes {
            assert!(text.contains(from), "{from}");
            text = text.replace(from, to);
        }
        text
    };
    let other_car = CAR
        .lines()
        .skip(1)
        .map(|l| l.replace("vehicle car", "vehicle other").replace("250 kg", "260 kg") + "\n")
        .collect::<String>();
    let cases: [(&[(&str, &str)], bool); 7] = [
        (&[], true),
        (&[("minimize = J1", "minimize = J3")], false),
        (&[("J1 <= 3,", "J1 <= 2.9,")], false),
        (&[("== 60 kN/m ± 0.5 %", "== 61 kN/m")], false),
        (&[("until = 10 s", "speed = 20 m/s")], false),
        (&[("J3(car)", "J3(other)")], false),
        (&[("vehicle = car", "vehicle = other")], false),
    ];
    for (changes, same) in cases {
        let text = format!("{CAR}{other_car}{pr}{}", layout(changes));
        let module = mechnet::compile(&text, &Default::default()).unwrap();
        let [a, b] = module.searches() else { panic!("two searches") };
        assert_eq!(a.asks_the_same_as(b), same, "{changes:?}");
        assert_eq!(b.asks_the_same_as(a), same, "{changes:?}");
    }
}
