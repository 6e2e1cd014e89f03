//! Builds a strut in code — a spring beside a damper in series with an inerter — puts it in
//! the quarter car of a file in place of its own strut, and analyses it: positive-realness,
//! the exact stability verdict, the poles, and J1 against the car's own.
//!
//!     cargo run -p mechnet --example built_strut

use mechnet::NetworkSpec as N;

const CAR: &str = "network base = spring(24 kN/m) | damper(1200 N*s/m)
vehicle car = quarter_car {
  sprung_mass    = 63 kg
  unsprung_mass  = 12 kg
  tyre_stiffness = 70 kN/m
  strut          = base
}
";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut module =
        mechnet::compile(CAR, &Default::default()).map_err(|d| mechnet::render_diagnostics(&d, "car", CAR))?;
    let strut = N::parallel([N::spring(24e3), N::series([N::damper(1500.0), N::inerter(15.0)])]);
    let q = &module.add_network("s2", &strut)?.reduction.admittance;
    println!("s2: Q(s) = {}", q.symbolic.as_ref().and_then(|s| s.as_ref().ok()).map_or("—".into(), |s| s.display()));
    println!("    {}", mechnet::stages::eval::positive_real(&q.exact).describe());
    module.add_vehicle_with_strut("car_s2", "car", "s2")?;
    let options = mechnet::AnalyzeOptions {
        vehicles: vec!["car".into(), "car_s2".into()],
        white_road: Some((5e-7, 25.0)),
        ..Default::default()
    };
    for v in module.analyze(&options)?.vehicles {
        // J1 of a quarter car is bounded: an acceleration returns to zero under a held road.
        let j1 = v.indices.as_ref().and_then(|ix| ix.j1).expect("asked for, and bounded");
        println!("{}: {} ({} states), J1 = {j1:.4} m/s^2", v.name, v.stability, v.states);
        for p in &v.poles {
            println!("    pole {:.4} {:+.4}j", p.re, p.im);
        }
    }
    Ok(())
}
