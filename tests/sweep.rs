//! Parameter sweeps: each row is the file compiled with the point's values and measured on its
//! own; unstable points carry no numbers; grids and Latin hypercubes have the points asked for.

use mechnet::sweep::{SweepOptions, points};
use mechnet::{AnalyzeOptions, CompileOptions, Override};

const CAR: &str = "\
param k = 24 kN/m in 10 kN/m .. 40 kN/m
param b = 20 kg in 0 kg .. 60 kg
param c = 1200 N*s/m in 0 N*s/m .. 3000 N*s/m
network parallel = spring(k) | damper(c) | inerter(b)
vehicle new = quarter_car {
  sprung_mass    = 63 kg
  unsprung_mass  = 12 kg
  tyre_stiffness = 70 kN/m
  strut          = parallel
}
";

fn module(block: &str) -> mechnet::Module {
    mechnet::compile(&format!("{CAR}{block}"), &CompileOptions::default()).unwrap()
}

#[test]
fn each_row_is_the_file_compiled_at_its_point() {
    let m = module(
        "sweep s {\n  vehicle = new\n  vary = k 20 kN/m .. 28 kN/m by 0.5 kN/m, b 0 kg .. 40 kg in 5\n  measure = J1, J3\n}\n",
    );
    let report = m.sweep(&SweepOptions::default()).unwrap();
    let s = &report.sweeps[0];
    assert_eq!(s.rows.len(), 17 * 5);
    assert_eq!((s.rows[0].at.clone(), s.rows.last().unwrap().at.clone()), (vec![20e3, 0.0], vec![28e3, 40.0]));
    assert_eq!(s.parameters.iter().map(|c| c.unit.as_str()).collect::<Vec<_>>(), ["N/m", "kg"]);
    assert_eq!(s.measures.iter().map(|c| c.unit.as_str()).collect::<Vec<_>>(), ["m/s^2", "N"]);
    for row in s.rows.iter().step_by(7) {
        let overrides =
            vec![Override::flag("k", format!("{}", row.at[0])), Override::flag("b", format!("{}", row.at[1]))];
        let compiled = mechnet::compile(CAR, &CompileOptions { overrides, ..Default::default() }).unwrap();
        let options =
            AnalyzeOptions { vehicles: vec!["new".into()], white_road: Some((5e-7, 25.0)), ..Default::default() };
        let indices = compiled.analyze(&options).unwrap().vehicles[0].indices.clone().unwrap();
        let v = row.values.as_ref().unwrap();
        let (j1, j3) = (indices.j1.unwrap(), indices.j3.unwrap());
        assert!((v[0] - j1).abs() <= 1e-12 * j1, "{:?}: {} vs {j1}", row.at, v[0]);
        assert!((v[1] - j3).abs() <= 1e-12 * j3, "{:?}: {} vs {j3}", row.at, v[1]);
        assert!(row.stable);
    }
    // The thread count does not change a row.
    let one = m.sweep(&SweepOptions { threads: Some(1), ..Default::default() }).unwrap();
    let bits = |r: &mechnet::sweep::SweepReport| serde_json::to_string(&r.sweeps[0].rows).unwrap();
    assert_eq!(bits(&one), bits(&report));
}

#[test]
fn an_unstable_point_has_no_numbers() {
    // Without damping the strut is lossless and the car has poles on the imaginary axis.
    let m = module("sweep s {\n  vehicle = new\n  vary = c 0 N*s/m .. 1000 N*s/m in 3\n  measure = J1\n}\n");
    let s = &m.sweep(&SweepOptions::default()).unwrap().sweeps[0];
    assert!(!s.rows[0].stable && s.rows[0].values.is_none(), "{:?}", s.rows[0]);
    assert!(s.rows[1..].iter().all(|r| r.stable && r.values.is_some()));
    assert_eq!(s.stable, 2);
}

#[test]
fn a_latin_hypercube_fills_each_stratum_once_from_its_seed() {
    let block = |seed: u32| {
        format!(
            "sweep s {{\n  vehicle = new\n  vary = k 20 kN/m .. 28 kN/m, b 0 kg .. 40 kg\n  samples = 50\n  seed = {seed}\n  measure = J1\n}}\n"
        )
    };
    let m = module(&block(3));
    let p = points(&m.sweeps()[0]);
    assert_eq!(p.len(), 50);
    for (j, (lo, hi)) in [(20e3, 28e3), (0.0, 40.0)].into_iter().enumerate() {
        let mut strata: Vec<usize> = p.iter().map(|x| ((x[j] - lo) / (hi - lo) * 50.0) as usize).collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..50).collect::<Vec<_>>());
    }
    assert_eq!(points(&module(&block(3)).sweeps()[0]), p);
    assert_ne!(points(&module(&block(4)).sweeps()[0]), p);
    let s = &m.sweep(&SweepOptions::default()).unwrap().sweeps[0];
    assert_eq!((s.design, s.rows.len(), s.stable), ("latin_hypercube", 50, 50));
}

#[test]
fn bad_sweeps_are_located_errors() {
    let bad = |block: &str| match mechnet::compile(&format!("{CAR}{block}"), &CompileOptions::default()) {
        Ok(_) => panic!("{block} compiled"),
        Err(d) => d.iter().map(|d| d.message.clone()).collect::<Vec<_>>().join("; "),
    };
    assert!(bad("sweep s {\n  vehicle = new\n  vary = k 20 kN/m .. 28 kN/m\n  measure = J1\n}\n").contains("no step"));
    assert!(
        bad("sweep s {\n  vehicle = new\n  vary = k 20 kN/m .. 50 kN/m by 1 kN/m\n  measure = J1\n}\n")
            .contains("outside its declared bounds")
    );
    assert!(bad("sweep s {\n  vehicle = new\n  vary = k 20 kg .. 28 kg by 1 kg\n  measure = J1\n}\n").contains("kg"));
    assert!(
        bad("sweep s {\n  vehicle = new\n  vary = k 20 kN/m .. 28 kN/m by 1 kN/m\n  measure = peak(zs, nowhere)\n}\n")
            .contains("nowhere")
    );
    assert!(
        bad("sweep s {\n  vehicle = old\n  vary = k 20 kN/m .. 28 kN/m by 1 kN/m\n  measure = J1\n}\n").contains("old")
    );
}
