//! Any bytes through compile, analyze (every vehicle, with the white-road indices) and
//! simulate (every vehicle over every road): no panic, no hang (libFuzzer's -timeout), and a
//! failure always renders.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    let src = String::from_utf8_lossy(bytes);
    let m = match mechnet::compile(&src, &mechnet::CompileOptions::default()) {
        Ok(m) => m,
        Err(d) => {
            assert!(mechnet::render_diagnostics(&d, "fuzz.mnet", &src).contains("error["));
            return;
        }
    };
    let vehicles: Vec<String> = m.vehicles().iter().map(|v| v.vehicle.name.clone()).collect();
    let analyze =
        mechnet::AnalyzeOptions { vehicles: vehicles.clone(), white_road: Some((5e-7, 25.0)), ..Default::default() };
    if let Err(d) = m.analyze(&analyze) {
        assert!(mechnet::render_diagnostics(&[d], "fuzz.mnet", &src).contains("error["));
    }
    for road in m.roads() {
        let simulate = mechnet::SimulateOptions {
            vehicles: vehicles.clone(),
            road: road.name.clone(),
            until: 1.0,
            dt: 1e-3,
            outputs: vec![],
            histories: false,
        };
        let _ = m.simulate(&simulate);
    }
});
