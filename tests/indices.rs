//! RMS responses to white road velocity: the Lyapunov value against a frequency-domain
//! integral and against a long simulation over an ISO 8608 road of the same roughness.

mod support;

use mechnet::eval::{frequency_response, white_road_rms};
use mechnet::{SimulateOptions, simulate};
use support::compile;

/// Smith & Wang's quarter car (ms 250 kg, mu 35 kg, kt 150 kN/m) with a conventional strut,
/// and the FSAE one.
const CARS: &str = "network sw = spring(50 kN/m) | damper(3 kN*s/m)\n\
network fsae = spring(24 kN/m) | damper(1200 N*s/m) | inerter(20 kg)\n\
vehicle smith_wang = quarter_car {\n sprung_mass = 250 kg\n unsprung_mass = 35 kg\n tyre_stiffness = 150 kN/m\n strut = sw\n}\n\
vehicle fsae_q = quarter_car {\n sprung_mass = 63 kg\n unsprung_mass = 12 kg\n tyre_stiffness = 70 kN/m\n strut = fsae\n}\n";

#[test]
fn lyapunov_equals_the_frequency_domain_integral() {
    let m = compile(CARS);
    let (kappa, speed) = (5e-7, 25.0);
    for car in ["smith_wang", "fsae_q"] {
        let ss = &m.vehicle(car).unwrap().model;
        for out in ["zs_acc", "tyre", "travel"] {
            let y = ss.output(out).unwrap();
            let lyapunov = white_road_rms(ss, y, &[0], kappa, speed).unwrap();
            // E[y²] = ∫ 2πκV |T(jω)/(jω)|² dω over all ω = 2 ∫₀^∞ …, by the trapezoid rule on a
            // fine logarithmic grid from 1e-4 to 1e5 Hz.
            let hz: Vec<f64> = (0..=200_000).map(|i| 1e-4 * 1e9f64.powf(i as f64 / 200_000.0)).collect();
            let r = frequency_response(ss, 0, y, &hz);
            let g: Vec<f64> =
                hz.iter().zip(&r.magnitude).map(|(f, mag)| (mag / (2.0 * std::f64::consts::PI * f)).powi(2)).collect();
            let integral: f64 =
                (1..hz.len()).map(|i| 0.5 * (g[i] + g[i - 1]) * 2.0 * std::f64::consts::PI * (hz[i] - hz[i - 1])).sum();
            let quadrature = (2.0 * 2.0 * std::f64::consts::PI * kappa * speed * integral).sqrt();
            assert!((lyapunov - quadrature).abs() < 1e-4 * quadrature, "{car} {out}: {lyapunov} vs {quadrature}");
        }
    }
}

#[test]
fn lyapunov_matches_a_long_simulation_over_an_iso_road() {
    // Class C: Gd(n₀) = 256e-6 m³ one-sided at n₀ = 0.1, so κ = Gd(n₀)·n₀²/2 (two-sided).
    let (speed, period) = (20.0, 30.0);
    let src = format!("{CARS}road r = iso8608(class = C, speed = {speed} m/s, duration = {period} s, seed = 3)\n");
    let m = compile(&src);
    let kappa = 256e-6 * 0.01 / 2.0;
    for (car, out) in [("fsae_q", "zs_acc"), ("smith_wang", "zs_acc"), ("smith_wang", "tyre")] {
        let ss = &m.vehicle(car).unwrap().model;
        let lyapunov = white_road_rms(ss, ss.output(out).unwrap(), &[0], kappa, speed).unwrap();
        let dt = 2e-3;
        let r = simulate(
            &m,
            &SimulateOptions {
                vehicles: vec![car.into()],
                road: "r".into(),
                until: period + 5.0,
                dt,
                outputs: vec![out.into()],
                histories: true,
            },
        )
        .unwrap();
        // RMS over one whole period of the road, after the start-up transient.
        let y = &r.simulations[0].outputs[0].y;
        let skip = (5.0 / dt) as usize;
        let rms = (y[skip..].iter().map(|v| v * v).sum::<f64>() / (y.len() - skip) as f64).sqrt();
        // The ISO road is band-limited (0.011–2.83 cycles/m) and discretely sampled in n; a
        // factor of √2 or 2π in the scaling would be far outside this.
        eprintln!("{car} {out}: simulated {rms:.6e}, Lyapunov {lyapunov:.6e}, ratio {:.4}", rms / lyapunov);
        assert!((rms / lyapunov - 1.0).abs() < 0.05, "{car} {out}: simulated {rms} vs Lyapunov {lyapunov}");
    }
}

#[test]
fn half_car_indices_take_both_wheels_as_independent_roads() {
    // Identical struts: the heave and roll quarter cars are driven by (zL + zR)/2 and
    // (zR − zL)/2, each of half the road's spectral density, so
    // J1² (body) = ½·J1²(heave car, mass M/2) and the wheels' sum holds for roll likewise.
    let src = format!(
        "{CARS}vehicle h = half_car {{\n body_mass = 500 kg\n roll_inertia = 180 kg*m^2\n half_track = 0.6 m\n unsprung_mass = 35 kg\n tyre_stiffness = 150 kN/m\n strut = sw\n}}\n"
    );
    let m = compile(&src);
    let ss = &m.vehicle("h").unwrap().model;
    let heave = white_road_rms(ss, ss.output("z_acc").unwrap(), &[0, 1], 5e-7, 25.0).unwrap();
    let quarter = &m.vehicle("smith_wang").unwrap().model;
    let q = white_road_rms(quarter, quarter.output("zs_acc").unwrap(), &[0], 5e-7, 25.0).unwrap();
    assert!((heave - q / 2f64.sqrt()).abs() < 1e-9 * q, "{heave} vs {}", q / 2f64.sqrt());
    // The left tyre is bounded: raising one wheel tilts the body without loading the other.
    assert!(white_road_rms(ss, ss.output("tyre_left").unwrap(), &[0, 1], 5e-7, 25.0).is_ok());
}

#[test]
fn unbounded_rms_is_refused_with_the_reason() {
    let m = compile(CARS);
    let ss = &m.vehicle("smith_wang").unwrap().model;
    // The body follows the road's height at rest: its displacement's RMS under white road
    // velocity grows without bound.
    let e = white_road_rms(ss, ss.output("zs").unwrap(), &[0], 5e-7, 25.0).unwrap_err();
    assert!(e.contains("follows the road's height"), "{e}");
}
