//! `mechnet search` and `mechnet merge` end to end: the bundled search, its shards merged
//! through files into the unsharded ranking, CSV, and the exit codes.

mod common;

use common::{mechnet, root};

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = mechnet().current_dir(root()).args(args).output().unwrap();
    (out.status.code(), String::from_utf8(out.stdout).unwrap(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The JSON with its wall times taken out (they differ from run to run).
fn without_seconds(text: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    for s in v["searches"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("seconds");
    }
    v
}

#[test]
fn the_bundled_search_ranks_and_its_shards_merge_into_the_same_result() {
    let (code, out, err) = run(&["search", "networks/search.mnet"]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("search best_strut: vehicle `car`, 65 networks, 20 candidates"), "{out}");
    assert!(out.contains("    1. J1 = "), "{out}");

    let dir = std::env::temp_dir().join(format!("mechnet-search-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, whole, _) = run(&["search", "networks/search.mnet", "--json", "--threads", "1"]);
    let mut files = Vec::new();
    for i in 1..=3 {
        let (code, shard, err) = run(&["search", "networks/search.mnet", "--json", "--shard", &format!("{i}/3")]);
        assert_eq!(code, Some(0), "{err}");
        let path = dir.join(format!("{i}.json"));
        std::fs::write(&path, shard).unwrap();
        files.push(path.display().to_string());
    }
    let csv = dir.join("ranking.csv");
    let mut args = vec!["merge", "--json", "--csv", csv.to_str().unwrap()];
    args.extend(files.iter().map(String::as_str));
    let (code, merged, err) = run(&args);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(without_seconds(&merged), without_seconds(&whole));
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert!(
        rows.starts_with("search,rank,objective,value,improvement_percent,constraints,constraint_values,network\n"),
        "{rows}"
    );
    assert_eq!(rows.lines().count(), 1 + 10, "{rows}");

    // A shard missing is bad input, exit 2.
    let (code, _, err) = run(&["merge", &files[0], &files[1]]);
    assert_eq!(code, Some(2));
    assert!(err.contains("merge needs each of 1/N"), "{err}");
    let (code, _, err) = run(&["search", "networks/search.mnet", "--shard", "4/3"]);
    assert_eq!(code, Some(2), "{err}");

    // The last shard of a search with a changed constraint is another search's: refused.
    let text = std::fs::read_to_string(root().join("networks/search.mnet")).unwrap();
    let changed = dir.join("changed.mnet");
    std::fs::write(&changed, text.replace("J3 <= 1.0 * J3(car)", "J3 <= 0.99 * J3(car)")).unwrap();
    let (code, other, err) = run(&["search", changed.to_str().unwrap(), "--json", "--shard", "3/3"]);
    assert_eq!(code, Some(0), "{err}");
    let other_path = dir.join("other.json");
    std::fs::write(&other_path, other).unwrap();
    let (code, _, err) = run(&["merge", &files[0], &files[1], other_path.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("search `best_strut` differs between the results"), "{err}");
}

#[test]
fn a_search_without_a_feasible_candidate_exits_1() {
    let dir = std::env::temp_dir().join(format!("mechnet-search-none-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("none.mnet");
    let text = std::fs::read_to_string(root().join("networks/search.mnet"))
        .unwrap()
        .replace("subject_to = J3 <= 1.0 * J3(car)", "subject_to = J3 <= 0.1 * J3(car)");
    std::fs::write(&file, text).unwrap();
    let (code, out, err) = run(&["search", file.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{out}{err}");
    assert!(out.contains("no candidate meets every constraint"), "{out}");
}

#[test]
fn sweeps_and_searches_plot_as_svg() {
    let dir = std::env::temp_dir().join(format!("mechnet-plots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let heat = dir.join("sweep.svg");
    let (code, _, err) = run(&["sweep", "networks/sweep.mnet", "--plot", heat.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let svg = std::fs::read_to_string(&heat).unwrap();
    // A heat map per measure: 4 measures × 25 cells, and the four captions.
    assert!(svg.matches("<rect").count() >= 100, "{}", svg.matches("<rect").count());
    assert!(svg.contains("J1 of new (sweep k_and_b)") && svg.contains("J3 of new"), "captions");
    let front = dir.join("pareto.svg");
    let (code, _, err) = run(&["search", "networks/search.mnet", "--plot", front.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(std::fs::read_to_string(&front).unwrap().contains("search best_strut: J1 against J3"));
    // A sweep of three parameters on a grid cannot be drawn: bad input, with the reason.
    let three = dir.join("three.mnet");
    let text = std::fs::read_to_string(root().join("networks/sweep.mnet"))
        .unwrap()
        .replace("param b = 20 kg", "param m = 63 kg\nparam b = 20 kg")
        .replace("sprung_mass    = 63 kg", "sprung_mass    = m")
        .replace("b 0 kg .. 40 kg in 5", "b 0 kg .. 40 kg in 5, m 60 kg .. 66 kg in 2");
    std::fs::write(&three, text).unwrap();
    let (code, _, err) = run(&["sweep", three.to_str().unwrap(), "--plot", dir.join("x.svg").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("one varied parameter, or two on a grid"), "{err}");
}

/// A constraint a search reports as met is met as a `check` evaluates it: every ranked
/// network, put in the car, passes `J3 <= 1.0 * J3(car)` (ranks at the limit once broke it by
/// the optimiser's tolerance, and such a check failed).
#[test]
fn every_ranked_candidate_passes_a_check_of_the_searchs_constraint() {
    let (code, json, err) = run(&["search", "networks/search.mnet", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let ranking = v["searches"][0]["ranking"].as_array().unwrap();
    let mut src = String::from("import \"search.mnet\"\n");
    let mut assertions = String::new();
    for r in ranking {
        let (i, network) = (r["rank"].as_u64().unwrap(), r["network"].as_str().unwrap());
        src.push_str(&format!("network n{i} = {network}\nvehicle c{i} = car {{ strut = n{i} }}\n"));
        assertions.push_str(&format!("  J3(c{i}, speed = 25 m/s) <= 1.0 * J3(car, speed = 25 m/s)\n"));
    }
    src.push_str(&format!("check ranked {{\n{assertions}}}\n"));
    let dir = std::env::temp_dir().join(format!("mechnet-ranked-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("mechnet.toml"), "").unwrap();
    std::fs::copy(root().join("networks/search.mnet"), dir.join("search.mnet")).unwrap();
    std::fs::write(dir.join("ranked.mnet"), src).unwrap();
    let (code, out, err) = run(&["check", dir.join("ranked.mnet").to_str().unwrap()]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert_eq!(ranking.len(), 10);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Papageorgiou & Smith's question on Smith & Wang's car (networks/passive.mnet), end to end:
/// each degree's best positive-real strut is positive-real and of that degree at most, its
/// realisation compiled again by `mechnet compile` has the admittance reported, its J1 and J3
/// are a frequency-domain integral's with that admittance, and it bounds the layouts: degree 1
/// is the optimally damped spring | damper (J1 1.759967), degree 3 no worse than the best
/// layout of four elements, k | ((k2 | c) -- b) (J1 1.548016), each degree no worse than the
/// one below; the gap is measured from the file's layout search, run for it when not asked.
#[test]
fn the_best_passive_strut_of_each_degree_is_realised_and_bounds_the_layouts() {
    let (code, out, err) = run(&["search", "networks/passive.mnet", "--json", "--study", "best_passive"]);
    assert_eq!(code, Some(0), "{err}");
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    let s = &report["searches"][0];
    assert_eq!((s["name"].as_str(), s["max_degree"].as_u64()), (Some("best_passive"), Some(3)));
    // Its figure: the bound against degree, the layouts beside it.
    let figure = std::env::temp_dir().join(format!("mechnet-bounds-{}.svg", std::process::id()));
    let (code, text, err) =
        run(&["search", "networks/passive.mnet", "--study", "best_passive", "--plot", figure.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(text.contains("beside search `best_layout`"), "{text}");
    let svg = std::fs::read_to_string(&figure).unwrap();
    assert!(svg.contains("McMillan degree") && svg.contains("passive bound") && svg.contains("best layouts"));
    std::fs::remove_file(&figure).unwrap();
    assert_eq!(report["searches"].as_array().unwrap().len(), 1, "only the search asked for is reported");
    let degrees = s["degrees"].as_array().unwrap();
    assert_eq!(degrees.len(), 3);
    let number = |v: &serde_json::Value| v.as_f64().unwrap();
    let j1: Vec<f64> = degrees.iter().map(|d| number(&d["objective"])).collect();
    assert!((j1[0] - 1.759967).abs() < 2e-6, "{j1:?}");
    assert!(j1[1] <= j1[0] * (1.0 + 1e-9) && j1[2] <= j1[1] * (1.0 + 1e-9), "{j1:?}");
    assert!(j1[2] <= 1.548016 * (1.0 + 1e-6), "{j1:?}");
    // The optima themselves, as an independent SciPy computation over the same class found
    // them: degree 2 is k | (b -- c) (3 elements, its vestigial parallel damper snapped to
    // zero), degree 3 beats every layout.
    assert!((j1[1] - 1.585094).abs() < 2e-6 && (j1[2] - 1.542673).abs() < 2e-6, "{j1:?}");
    assert_eq!(degrees[1]["realisation"]["elements"].as_u64(), Some(3));
    let best_layout = number(&s["layouts"]["best"]["objective"]);
    assert!((best_layout - 1.548016).abs() < 2e-6, "{best_layout}");
    assert_eq!(s["layouts"]["best"]["degree"].as_u64(), Some(3));
    // The layouts' best of each degree: the optimally damped k | c, k | (c -- b), and the best.
    let by_degree: Vec<(u64, f64)> = s["layouts"]["by_degree"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["degree"].as_u64().unwrap(), number(&p["objective"])))
        .collect();
    assert_eq!(by_degree.iter().map(|p| p.0).collect::<Vec<_>>(), [1, 2, 3]);
    for (d, &j) in degrees.iter().zip(&j1) {
        let gap = (best_layout - j) / best_layout * 100.0;
        assert!((number(&d["gap_percent"]) - gap).abs() < 1e-9, "{d}");
        let limit = d["degree_limit"].as_u64().unwrap();
        let layout = by_degree.iter().filter(|p| p.0 <= limit).map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert!((number(&d["degree_gap_percent"]) - (layout - j) / layout * 100.0).abs() < 1e-9, "{d}");
        // A bound: no layout of its degree does better (to the optimisers' tolerance).
        assert!(j <= layout * (1.0 + 1e-6), "degree {limit}: {j} against the layouts' {layout}");
        assert_eq!(d["positive_real"].as_bool(), Some(true));
        assert_eq!(d["feasible"].as_bool(), Some(true));
        assert_eq!(d["limited_by_range"].as_bool(), Some(false));
        assert!(d["degree"].as_u64().unwrap() <= limit);

        // Positive-real, seen independently of the exact verdict: Re Q(jω) ≥ 0 on a grid, and
        // D = s·D₁ with D₁ of degree at most 2 here, Hurwitz (by Routh) as its coefficients
        // are all positive.
        let q = &d["admittance"];
        let c = |key: &str| -> Vec<f64> { q[key].as_array().unwrap().iter().map(number).collect() };
        let (num, den) = (c("num"), c("den"));
        for k in 0..=800 {
            let omega = 10f64.powf(-2.0 + k as f64 / 100.0);
            let value = divide(evaluate(&num, omega), evaluate(&den, omega));
            assert!(value.0 >= -1e-12 * value.0.hypot(value.1), "Re Q(j{omega}) = {}", value.0);
        }
        assert_eq!(den[0], 0.0, "the spring's pole at 0");
        let d1 = &den[1..];
        assert!(d1.len() <= 3 && d1.iter().all(|&a| a > 0.0), "{d1:?}");

        // The realisation, compiled again.
        let r = &d["realisation"];
        let mnet = r["mnet"].as_str().unwrap();
        let out = mechnet().args(["compile", "-", "--json"]).write_stdin(mnet).output().unwrap();
        assert!(out.status.success(), "{mnet}");
        let compiled: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let a = &compiled["networks"][0]["admittance"];
        let reported = &d["admittance"];
        if r["exact"].as_bool().unwrap() {
            assert_eq!((&a["num_exact"], &a["den_exact"]), (&reported["num_exact"], &reported["den_exact"]), "{mnet}");
        } else {
            // Values of 17 digits: the same Q(jω) to within 10⁻⁹ from 0.1 to 1000 rad/s (its
            // cancelling pole-zero pairs no longer cancel exactly, so the coefficients differ).
            let at = |v: &serde_json::Value, omega: f64| {
                let c = |key: &str| -> Vec<f64> { v[key].as_array().unwrap().iter().map(number).collect() };
                let (n, d) = (evaluate(&c("num"), omega), evaluate(&c("den"), omega));
                divide(n, d)
            };
            for k in 0..=400 {
                let omega = 10f64.powf(-1.0 + k as f64 / 100.0);
                let (x, y) = (at(a, omega), at(reported, omega));
                let error = (x.0 - y.0).hypot(x.1 - y.1) / y.0.hypot(y.1);
                assert!(error < 1e-9, "at {omega} rad/s: {x:?} against {y:?}");
            }
        }

        // J1 and J3 by the frequency-domain integral of the two-mass equations with the
        // recompiled Q(jω), under Smith & Wang's white road velocity.
        let coefficients = |key: &str| -> Vec<f64> { a[key].as_array().unwrap().iter().map(number).collect() };
        let (j1_integral, j3_integral) = quarter_car_h2(&coefficients("num"), &coefficients("den"));
        let j3 = number(&d["constraints"][0]["value"]);
        assert!((j - j1_integral).abs() < 1e-5 * j, "J1 {j} against the integral's {j1_integral}");
        assert!((j3 - j3_integral).abs() < 1e-5 * j3, "J3 {j3} against the integral's {j3_integral}");
    }
}

/// J1 and J3 of Smith & Wang's quarter car with admittance num/den (ascending) under a white
/// road velocity of two-sided spectrum 4π²κv (κ = 5·10⁻⁷ m³, v = 25 m/s): 2π√(κv) times
/// ‖H‖₂ = √(∫₀^∞ |H(jω)|² dω / π), H the body acceleration s·zs/zr and the tyre load
/// kt(zu − zr)/(s·zr) per unit road velocity, with zs/zr = kt·q / (ms s²(mu s² + kt) +
/// q((ms + mu)s² + kt)), q = s·Q, zu/zr = (zs/zr)(ms s² + q)/q; the integrals by the
/// trapezoidal rule in ln ω from 10⁻² to 10⁵ rad/s, the tyre's tail beyond, kt²/ω², in closed
/// form.
fn quarter_car_h2(num: &[f64], den: &[f64]) -> (f64, f64) {
    let (ms, mu, kt) = (250.0, 35.0, 150e3);
    #[derive(Clone, Copy)]
    struct C(f64, f64);
    impl std::ops::Add for C {
        type Output = C;
        fn add(self, o: C) -> C {
            C(self.0 + o.0, self.1 + o.1)
        }
    }
    impl std::ops::Mul for C {
        type Output = C;
        fn mul(self, o: C) -> C {
            C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
        }
    }
    impl std::ops::Div for C {
        type Output = C;
        fn div(self, o: C) -> C {
            let d = o.0 * o.0 + o.1 * o.1;
            C((self.0 * o.0 + self.1 * o.1) / d, (self.1 * o.0 - self.0 * o.1) / d)
        }
    }
    let real = |x: f64| C(x, 0.0);
    let poly = |c: &[f64], s: C| c.iter().rev().fold(real(0.0), |acc, &k| acc * s + real(k));
    let (mut j1, mut j3) = (0.0, 0.0);
    let steps = 200_000;
    let (lo, hi) = (1e-2f64.ln(), 1e5f64.ln());
    let h = (hi - lo) / steps as f64;
    for i in 0..=steps {
        let omega = (lo + h * i as f64).exp();
        let s = C(0.0, omega);
        let q = s * poly(num, s) / poly(den, s);
        let s2 = s * s;
        let zs = real(kt) * q / (real(ms) * s2 * (real(mu) * s2 + real(kt)) + q * (real(ms + mu) * s2 + real(kt)));
        let zu = zs * (real(ms) * s2 + q) / q;
        let weight = if i == 0 || i == steps { 0.5 } else { 1.0 } * h * omega;
        let (a, t) = (s * zs, real(kt) * (zu + real(-1.0)) / s);
        j1 += weight * (a.0 * a.0 + a.1 * a.1);
        j3 += weight * (t.0 * t.0 + t.1 * t.1);
    }
    j3 += kt * kt / hi.exp();
    let scale = 2.0 * std::f64::consts::PI * (5e-7f64 * 25.0).sqrt();
    (scale * (j1 / std::f64::consts::PI).sqrt(), scale * (j3 / std::f64::consts::PI).sqrt())
}

/// p(jω), p ascending, as (re, im).
fn evaluate(p: &[f64], omega: f64) -> (f64, f64) {
    p.iter().rev().fold((0.0, 0.0), |(re, im), &c| (-im * omega + c, re * omega))
}

/// a / b, complex.
fn divide(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}

/// A positive-real search whose degree-4 optimum's realisation f64 cannot measure on the
/// exact model (the roll-plane car's Lyapunov equation is conditioned beyond 10⁹): the search
/// stops at degree 4 and says why, keeping degrees 1 to 3; a positive-real result is whole,
/// and `merge` says so rather than looking for shards.
#[test]
fn a_positive_real_search_keeps_the_degrees_below_one_it_cannot_measure() {
    let text = "import \"networks/fsae.mnet\"\nsearch s {\n  vehicle = base_roll\n  \
                admittance = positive_real(degree <= 4)\n  require = static_stiffness == 24 kN/m\n  minimize = J1\n}\n";
    let out = mechnet().args(["search", "-", "--json"]).write_stdin(text).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &report["searches"][0];
    assert_eq!(s["degrees"].as_array().unwrap().len(), 3);
    assert_eq!(s["stopped"]["degree"].as_u64(), Some(4));
    assert!(s["stopped"]["reason"].as_str().unwrap().contains("Lyapunov"), "{}", s["stopped"]);

    let path = std::env::temp_dir().join(format!("mechnet-pr-{}.json", std::process::id()));
    std::fs::write(&path, &out.stdout).unwrap();
    let (code, _, err) = run(&["merge", path.to_str().unwrap()]);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(code, Some(2));
    assert!(err.contains("never sharded"), "{err}");
}
