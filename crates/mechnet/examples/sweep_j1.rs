//! Sweeps the inertance of the parallel-inerter strut and writes J1 (RMS body acceleration
//! under a white road) at each value as CSV.
//!
//!     cargo run -p mechnet --example sweep_j1 > j1.csv

use mechnet::{AnalyzeOptions, CompileOptions};

const SOURCE: &str = "param b = 20 kg in 1 kg .. 60 kg
network parallel = spring(24 kN/m) | damper(1200 N*s/m) | inerter(b)
vehicle car = quarter_car {
  sprung_mass    = 63 kg
  unsprung_mass  = 12 kg
  tyre_stiffness = 70 kN/m
  strut          = parallel
}
";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Compiled once; each point is the module re-evaluated at its inertance (nothing re-parsed).
    let module = mechnet::compile(SOURCE, &CompileOptions::default())
        .map_err(|d| mechnet::render_diagnostics(&d, "sweep", SOURCE))?;
    let request = AnalyzeOptions { vehicles: vec!["car".into()], white_road: Some((5e-7, 25.0)), ..Default::default() };
    println!("b (kg),J1 (m/s^2)");
    for i in 0..=12 {
        let b = 1.0 + 59.0 * f64::from(i) / 12.0;
        let at = module.with_values(&[("b", b)])?;
        let report = at.analyze(&request)?;
        match report.vehicles[0].indices.as_ref().and_then(|ix| ix.j1) {
            Some(j1) => println!("{b},{j1}"),
            None => println!("{b},unbounded"),
        }
    }
    Ok(())
}
