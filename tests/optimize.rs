//! `optimize` studies checked against the true model: the direct optimum is feasible and at
//! least as good as a grid search and as the paper's optima; the response-surface method
//! reports the true model at its optimum; runs are reproducible.

use std::path::Path;

use mechnet::{CompileOptions, Module, OptimizeOptions, Override, SimulateOptions, StudyReport};

fn paper(file: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("networks/paper").join(file);
    std::fs::read_to_string(path).unwrap()
}

fn compile(src: &str, overrides: &[(&str, f64)]) -> Module {
    let overrides = overrides.iter().map(|(n, v)| Override::flag(*n, format!("{v}"))).collect();
    mechnet::compile(src, &CompileOptions { overrides, ..Default::default() }).unwrap()
}

fn study(src: &str, name: &str) -> StudyReport {
    let request = OptimizeOptions { studies: vec![name.into()], method: None };
    let report =
        mechnet::compile(src, &CompileOptions::default()).expect("the file compiles").optimize(&request).unwrap();
    report.studies.into_iter().next().unwrap()
}

/// Peaks of `outputs` of `vehicle` over `road` (5 s at 1 ms, the studies' defaults).
fn peaks(module: &Module, vehicle: &str, road: &str, outputs: &[&str]) -> Vec<f64> {
    let options = SimulateOptions {
        vehicles: vec![vehicle.into()],
        road: road.into(),
        until: 5.0,
        dt: 1e-3,
        outputs: outputs.iter().map(|s| (*s).to_owned()).collect(),
        histories: true,
    };
    let report = module.simulate(&options).unwrap();
    report.simulations[0].outputs.iter().map(|o| o.summary.peak).collect()
}

/// The variables of a study's optimum, by name.
fn optimum(s: &StudyReport) -> Vec<(&str, f64)> {
    s.variables.iter().map(|v| (v.name.as_str(), v.optimum)).collect()
}

#[test]
fn quarter_car_direct_optimum_is_feasible_and_beats_a_grid_and_the_paper() {
    let src = paper("quarter.mnet");
    let s = study(&src, "qc_direct");
    assert!(s.feasible);
    let (lo, hi) = (s.constraints[0].lower.unwrap(), s.constraints[0].upper.unwrap());
    // The reported values are the true model's at the reported point.
    let at = peaks(&compile(&src, &optimum(&s)), "new", "hump", &["zs", "zu"]);
    assert_eq!(at, vec![s.objective.optimum, s.constraints[0].optimum]);
    assert!(lo - 1e-6 <= at[1] && at[1] <= hi + 1e-6, "{at:?}");
    for v in &s.variables {
        assert!(v.lower <= v.optimum && v.optimum <= v.upper, "{v:?}");
    }

    // A 4 × 4 × 4 × 4 grid over the bounds: its best feasible point is no better.
    let mut best_grid = f64::INFINITY;
    let level = |v: &mechnet::VariableReport, i: usize| v.lower + (v.upper - v.lower) * i as f64 / 3.0;
    for code in 0..256usize {
        let x: Vec<(&str, f64)> =
            s.variables.iter().enumerate().map(|(j, v)| (v.name.as_str(), level(v, (code >> (2 * j)) & 3))).collect();
        let p = peaks(&compile(&src, &x), "new", "hump", &["zs", "zu"]);
        if lo <= p[1] && p[1] <= hi {
            best_grid = best_grid.min(p[0]);
        }
    }
    assert!(best_grid.is_finite());
    assert!(s.objective.optimum <= best_grid + 1e-9, "direct {} vs grid {best_grid}", s.objective.optimum);

    // Table 3's opt_model evaluated in mechnet's model.
    let paper_opt = peaks(&compile(&src, &[]), "opt", "hump", &["zs"])[0];
    assert!(s.objective.optimum <= paper_opt, "direct {} vs paper {paper_opt}", s.objective.optimum);
    // Against the old (spring–damper) car, as the paper's Table 4 reports it: at least its 16.36 %.
    let old = peaks(&compile(&src, &[]), "old", "hump", &["zs"])[0];
    assert!((old - s.objective.optimum) / old >= 0.1636, "old {old} opt {}", s.objective.optimum);
}

#[test]
fn half_car_direct_optimum_beats_the_papers_table_7() {
    let src = paper("half.mnet");
    let s = study(&src, "hc_direct");
    assert!(s.feasible);
    let at = peaks(&compile(&src, &optimum(&s)), "new", "hump", &["roll", "z"]);
    assert_eq!(at, vec![s.objective.optimum, s.constraints[0].optimum]);
    let paper_opt = peaks(&compile(&src, &[]), "opt", "hump", &["roll", "z"]);
    assert!(s.objective.optimum <= paper_opt[0], "direct {} vs paper {paper_opt:?}", s.objective.optimum);
    // No start, seeded or not, ends below the reported optimum.
    let direct = s.direct.as_ref().unwrap();
    assert_eq!(direct.starts.len(), 8);
    for start in direct.starts.iter().filter(|st| st.feasible) {
        assert!(start.reached.values[0] >= s.objective.optimum);
    }
}

#[test]
fn rsm_runs_the_l27_design_and_reports_the_true_model_at_the_surface_optimum() {
    let src = paper("half.mnet");
    let s = study(&src, "hc_rsm");
    let rsm = s.rsm.as_ref().unwrap();
    // 27 runs, three levels per variable, each level 9 times (an orthogonal array's balance),
    // and every pair of columns holding each of the 9 level pairs 3 times.
    assert_eq!(rsm.design.len(), 27);
    let levels: Vec<Vec<usize>> = rsm
        .design
        .iter()
        .map(|p| {
            p.x.iter()
                .zip(&s.variables)
                .map(|(x, v)| (2.0 * (x - v.lower) / (v.upper - v.lower)).round() as usize)
                .collect()
        })
        .collect();
    for j in 0..4 {
        for l in 0..3 {
            assert_eq!(levels.iter().filter(|r| r[j] == l).count(), 9);
        }
        for k in j + 1..4 {
            for pair in 0..9 {
                assert_eq!(levels.iter().filter(|r| r[j] * 3 + r[k] == pair).count(), 3);
            }
        }
    }
    // Each run is the true model at its point.
    for p in rsm.design.iter().step_by(9) {
        let x: Vec<(&str, f64)> = s.variables.iter().zip(&p.x).map(|(v, x)| (v.name.as_str(), *x)).collect();
        assert_eq!(peaks(&compile(&src, &x), "new", "hump", &["roll", "z"]), p.values);
    }
    // The optimum: the true model there, and a surface prediction within 1 % of it.
    let at = peaks(&compile(&src, &optimum(&s)), "new", "hump", &["roll", "z"]);
    assert_eq!(at[0], s.objective.optimum);
    let predicted = s.objective.predicted.unwrap();
    assert!((predicted - at[0]).abs() < 0.01 * at[0], "predicted {predicted}, true {}", at[0]);
    assert!(s.objective.optimum < s.objective.start);
    assert_eq!(s.evaluations, 29, "the start, 27 runs and the optimum");
}

#[test]
fn studies_are_reproducible_and_a_method_can_be_overridden() {
    let src = paper("half.mnet");
    let run = |method| {
        let request = OptimizeOptions { studies: vec!["hc_rsm".into()], method };
        mechnet::compile(&src, &CompileOptions::default())
            .expect("the file compiles")
            .optimize(&request)
            .unwrap()
            .studies
            .remove(0)
    };
    let (a, b) = (run(None), run(None));
    assert_eq!(optimum(&a), optimum(&b));
    assert_eq!(a.evaluations, b.evaluations);
    let direct = run(Some(mechnet::Method::Direct));
    assert_eq!(direct.method, "direct");
    assert!(direct.objective.optimum <= a.objective.optimum + 1e-9);
}

#[test]
fn unknown_studies_and_files_without_studies_are_request_errors() {
    let src = paper("half.mnet");
    let request = OptimizeOptions { studies: vec!["nope".into()], method: None };
    match mechnet::compile(&src, &CompileOptions::default()).expect("the file compiles").optimize(&request) {
        Err(d) => {
            assert_eq!(
                d.to_string(),
                "error[bad-request]: no study named `nope`\n  = help: its studies are `hc_rsm`, `hc_direct`"
            )
        }
        other => panic!("{other:?}"),
    }
    let bare = "param k = 24 kN/m\nnetwork n = spring(k)\n";
    match mechnet::compile(bare, &CompileOptions::default())
        .expect("the file compiles")
        .optimize(&OptimizeOptions::default())
    {
        Err(d) => assert_eq!(d.message, "the file declares no `optimize` study"),
        other => panic!("{other:?}"),
    }
}

/// A quarter car with a bounded strut, for the study edge cases.
const SMALL: &str = "param k = 24 kN/m in 20 kN/m .. 28 kN/m\n\
                     param c = 1200 N*s/m in 1000 N*s/m .. 1400 N*s/m\n\
                     param kl = 137 lbf/in in 130 lbf/in .. 140 lbf/in\n\
                     param fixed = 5 kg in 5 kg .. 5 kg\n\
                     network st = spring(k) | damper(c)\n\
                     network bare = spring(kl)\n\
                     vehicle q = quarter_car {\n  sprung_mass = 250 kg\n  unsprung_mass = 35 kg\n  tyre_stiffness = 150 kN/m\n  strut = st\n}\n\
                     vehicle undamped = quarter_car {\n  sprung_mass = 250 kg\n  unsprung_mass = 35 kg\n  tyre_stiffness = 150 kN/m\n  strut = bare\n}\n\
                     road hump = step(height = 0.05 m, at = 1 s)\n";

fn run(src: &str, method: Option<mechnet::Method>) -> mechnet::OptimizeReport {
    mechnet::compile(src, &CompileOptions::default())
        .expect("the file compiles")
        .optimize(&OptimizeOptions { studies: vec![], method })
        .unwrap()
}

#[test]
fn a_study_that_fails_is_located_and_the_others_are_still_reported() {
    let src = format!(
        "{SMALL}optimize good {{\n  vehicle = q\n  vary = c\n  minimize = peak(zs, hump)\n}}\n\
         optimize bad {{\n  vehicle = undamped\n  vary = kl\n  minimize = J1\n}}\n"
    );
    let report = run(&src, None);
    assert_eq!(report.studies.len(), 1);
    assert_eq!(report.studies[0].study, "good");
    assert_eq!(report.errors.len(), 1);
    let e = &report.errors[0];
    let bad = src.find("optimize bad").unwrap() as u32;
    assert_eq!(e.span().map(|s| s.start), Some(bad), "{e}");
    assert!(e.message.contains("unbounded") && e.message.contains("imaginary axis"), "{e}");
}

#[test]
fn what_a_study_cannot_run_is_an_error_at_compile_time_where_it_can_be() {
    let compile_errors =
        |study: &str| mechnet::compile(&format!("{SMALL}{study}"), &CompileOptions::default()).expect_err(study);
    // The white-road RMS of the body's height, which follows the road at rest.
    let d = compile_errors("optimize o {\n  vehicle = q\n  vary = c\n  minimize = white_rms(zs)\n}\n");
    assert!(d.iter().any(|d| d.message.contains("follows the road's height at rest")), "{d:?}");
    // Bounds that leave nothing to vary.
    let d = compile_errors("optimize o {\n  vehicle = q\n  vary = fixed\n  minimize = J1\n}\n");
    assert!(d.iter().any(|d| d.message.contains("cannot vary")), "{d:?}");
}

#[test]
fn rsm_asked_for_on_the_command_line_is_checked_like_rsm_in_the_file() {
    let params: String = (0..14).map(|i| format!("param d{i} = 100 N*s/m in 50 N*s/m .. 150 N*s/m\n")).collect();
    let parallel: Vec<String> = (0..14).map(|i| format!("damper(d{i})")).collect();
    let src = format!(
        "{params}network many = spring(24 kN/m) | {}\n\
         vehicle m = quarter_car {{\n  sprung_mass = 250 kg\n  unsprung_mass = 35 kg\n  tyre_stiffness = 150 kN/m\n  strut = many\n}}\n\
         road hump = step(height = 0.05 m, at = 1 s)\n\
         optimize o {{\n  vehicle = m\n  vary = {}\n  minimize = peak(zs, hump)\n  method = direct\n  starts = 1\n}}\n",
        parallel.join(" | "),
        (0..14).map(|i| format!("d{i}")).collect::<Vec<_>>().join(", ")
    );
    let report = run(&src, Some(mechnet::Method::Rsm));
    assert_eq!(report.errors.len(), 1);
    assert!(
        report.errors[0].span().is_some() && report.errors[0].message.contains("at most 13"),
        "{}",
        report.errors[0]
    );
}

#[test]
fn the_optimum_lies_in_the_box_and_bounds_in_racing_units_are_reachable() {
    // The declared k = 24 kN/m lies outside this study's box: it is the baseline, never the optimum.
    let src = format!(
        "{SMALL}optimize o {{\n  vehicle = q\n  vary = k in 20 kN/m .. 21 kN/m\n  minimize = peak(travel, hump)\n  method = direct\n}}\n"
    );
    let s = &run(&src, None).studies[0];
    assert!(s.variables[0].optimum <= 21_000.0 && s.variables[0].optimum >= 20_000.0, "{:?}", s.variables[0]);
    // lbf/in bounds are not terminating decimals in SI: the optimiser may reach them.
    let src = format!(
        "{SMALL}network racing = spring(kl) | damper(c)\n\
         vehicle r = quarter_car {{\n  sprung_mass = 250 kg\n  unsprung_mass = 35 kg\n  tyre_stiffness = 150 kN/m\n  strut = racing\n}}\n\
         optimize o {{\n  vehicle = r\n  vary = kl, c\n  minimize = peak(zs, hump)\n  method = rsm\n}}\n"
    );
    let report = run(&src, None);
    assert!(report.errors.is_empty(), "{:?}", report.errors);
}

#[test]
fn an_rsm_bound_where_the_model_does_not_exist_is_named_at_the_variable() {
    let src = format!(
        "{SMALL}param kt = 150 kN/m in 0 N/m .. 200 kN/m\n\
         vehicle t = quarter_car {{\n  sprung_mass = 250 kg\n  unsprung_mass = 35 kg\n  tyre_stiffness = kt\n  strut = st\n}}\n\
         optimize o {{\n  vehicle = t\n  vary = c, kt\n  minimize = peak(zs, hump)\n  method = rsm\n}}\n"
    );
    let report = run(&src, None);
    assert_eq!(report.errors.len(), 1);
    let e = &report.errors[0];
    let at = src.rfind("kt\n  minimize").unwrap() as u32;
    assert_eq!(e.span().map(|s| s.start), Some(at), "{e}");
    assert!(e.message.contains("`kt` = 0") && e.message.contains("lower bound"), "{e}");
    // The direct method steps around it.
    assert!(run(&src, Some(mechnet::Method::Direct)).errors.is_empty());
}

#[test]
fn contradictory_constraints_under_rsm_are_told_apart_from_coarse_surfaces() {
    // No point of the box has a wheel peak below 1 mm: the surface's own prediction breaks it.
    let src = paper("quarter.mnet")
        .replace("subject_to = peak(zu, hump) in 0.0618 m .. 0.0756 m", "subject_to = peak(zu, hump) <= 0.001 m");
    let s = study(&src, "qc_rsm");
    assert!(!s.feasible);
    assert_eq!(s.constraints[0].predicted_satisfied(), Some(false), "{:?}", s.constraints[0]);
    // The paper's own study: the surfaces keep the limits where they predict.
    let s = study(&paper("quarter.mnet"), "qc_rsm");
    assert_eq!(s.constraints[0].predicted_satisfied(), Some(true));
    assert_eq!(s.objective.predicted_satisfied(), None, "an objective has no limits");
}

#[test]
fn a_study_step_too_long_for_the_fastest_mode_warns_at_the_study() {
    let src = paper("quarter.mnet").replace("  method     = rsm\n}", "  method     = rsm\n  dt         = 50 ms\n}");
    assert!(src.contains("dt         = 50 ms"));
    let m = mechnet::compile(&src, &CompileOptions::default()).unwrap();
    let w: Vec<_> = m.warnings().iter().filter(|d| d.code == mechnet::Code::Implausible).collect();
    assert_eq!(w.len(), 1, "{:?}", m.warnings());
    let study = m.study("qc_rsm").unwrap();
    assert_eq!(w[0].span(), Some(study.span));
    assert!(w[0].message.contains("fastest mode"), "{}", w[0].message);
    // The paper's own steps are fine.
    assert!(mechnet::compile(&paper("quarter.mnet"), &CompileOptions::default()).unwrap().warnings().is_empty());
}
