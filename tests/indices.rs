//! RMS responses to white road velocity: the Lyapunov value against a frequency-domain
//! integral and against a long simulation over an ISO 8608 road of the same roughness.

use crate::support;

use mechnet::SimulateOptions;
use mechnet::stages::eval::{Wheel, frequency_response, white_road_rms};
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
            let lyapunov = white_road_rms(ss, y, &[vec![Wheel::undelayed(0)]], kappa, speed).unwrap();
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
        let lyapunov = white_road_rms(ss, ss.output(out).unwrap(), &[vec![Wheel::undelayed(0)]], kappa, speed).unwrap();
        let dt = 2e-3;
        let r = m
            .simulate(&SimulateOptions {
                vehicles: vec![car.into()],
                road: "r".into(),
                until: period + 5.0,
                dt,
                outputs: vec![out.into()],
                histories: true,
            })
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
    let heave = white_road_rms(
        ss,
        ss.output("z_acc").unwrap(),
        &[vec![Wheel::undelayed(0)], vec![Wheel::undelayed(1)]],
        5e-7,
        25.0,
    )
    .unwrap();
    let quarter = &m.vehicle("smith_wang").unwrap().model;
    let q =
        white_road_rms(quarter, quarter.output("zs_acc").unwrap(), &[vec![Wheel::undelayed(0)]], 5e-7, 25.0).unwrap();
    assert!((heave - q / 2f64.sqrt()).abs() < 1e-9 * q, "{heave} vs {}", q / 2f64.sqrt());
    // The left tyre is bounded: raising one wheel tilts the body without loading the other.
    assert!(
        white_road_rms(
            ss,
            ss.output("tyre_left").unwrap(),
            &[vec![Wheel::undelayed(0)], vec![Wheel::undelayed(1)]],
            5e-7,
            25.0
        )
        .is_ok()
    );
}

#[test]
fn unbounded_rms_is_refused_with_the_reason() {
    let m = compile(CARS);
    let ss = &m.vehicle("smith_wang").unwrap().model;
    // The body follows the road's height at rest: its displacement's RMS under white road
    // velocity grows without bound.
    let e = white_road_rms(ss, ss.output("zs").unwrap(), &[vec![Wheel::undelayed(0)]], 5e-7, 25.0).unwrap_err();
    assert!(e.to_string().contains("follows the road's height"), "{e}");
}

/// E[y²]/(2πκV)² for one side of the road feeding `wheels` (input, delay in s) of `ss`, by the
/// trapezoid rule on a fine logarithmic grid: 2·(1/2π)∫₀^∞ |Σₖ Tₖ(jω) e^{−jωτₖ}|²/ω² dω,
/// with the state space's responses (themselves checked against the dynamic-stiffness
/// equations in tests/vehicles.rs) and the delays as exact phase factors.
fn delayed_quadrature(ss: &mechnet::StateSpace, y: usize, wheels: &[(usize, f64)]) -> f64 {
    use num_complex::Complex64;
    let two_pi = 2.0 * std::f64::consts::PI;
    let hz: Vec<f64> = (0..=600_000).map(|i| 1e-4 * 1e10f64.powf(i as f64 / 600_000.0)).collect();
    let mut sum = vec![Complex64::new(0.0, 0.0); hz.len()];
    for &(u, delay) in wheels {
        let r = frequency_response(ss, u, y, &hz);
        for (k, f) in hz.iter().enumerate() {
            let t = Complex64::from_polar(r.magnitude[k], r.phase_deg[k].to_radians());
            sum[k] += t * Complex64::from_polar(1.0, -two_pi * f * delay);
        }
    }
    let g: Vec<f64> = hz.iter().zip(&sum).map(|(f, t)| (t.norm() / (two_pi * f)).powi(2)).collect();
    let integral: f64 = (1..hz.len()).map(|i| 0.5 * (g[i] + g[i - 1]) * two_pi * (hz[i] - hz[i - 1])).sum();
    2.0 * integral / two_pi
}

const PITCH: &str = "network front = spring(30 kN/m) | damper(1500 N*s/m)\n\
network rear = spring(26 kN/m) | (damper(1200 N*s/m) -- spring(80 kN/m))\n\
vehicle p = pitch_car {\n body_mass = 230 kg\n pitch_inertia = 95 kg*m^2\n front_axle = 0.84 m\n rear_axle = 0.71 m\n \
front_unsprung_mass = 11 kg\n rear_unsprung_mass = 12 kg\n front_tyre_stiffness = 90 kN/m\n rear_tyre_stiffness = 95 kN/m\n \
front_strut = front\n rear_strut = rear\n}\n";

#[test]
fn a_rear_wheel_delayed_by_the_wheelbase_equals_the_frequency_domain_integral() {
    let m = compile(PITCH);
    let ss = &m.vehicle("p").unwrap().model;
    let (kappa, speed): (f64, f64) = (5e-7, 25.0);
    let (front, rear) = (ss.input("zr_front").unwrap(), ss.input("zr_rear").unwrap());
    let scale = 2.0 * std::f64::consts::PI * (kappa * speed).sqrt();
    // The pitch angle follows the road at rest (+1/L from the front wheel, −1/L from the rear),
    // yet is bounded: at rest it sees zr(t) − zr(t − τ), a bounded difference of a random walk.
    for out in ["z_acc", "pitch_acc", "tyre_front", "tyre_rear", "travel_rear", "pitch"] {
        let y = ss.output(out).unwrap();
        for delay in [0.0, 1.55 / 25.0, 1.55 / 5.0] {
            let sides = [vec![Wheel { input: front, delay: 0.0 }, Wheel { input: rear, delay }]];
            let lyapunov = white_road_rms(ss, y, &sides, kappa, speed).unwrap();
            let quadrature = scale * delayed_quadrature(ss, y, &[(front, 0.0), (rear, delay)]).sqrt();
            assert!(
                (lyapunov - quadrature).abs() < 1e-4 * quadrature,
                "{out}, τ = {delay}: {lyapunov} vs {quadrature}"
            );
        }
    }
    // The heave follows the road at rest from both wheels together: unbounded.
    let sides = [vec![Wheel { input: front, delay: 0.0 }, Wheel { input: rear, delay: 0.062 }]];
    let e = white_road_rms(ss, ss.output("z").unwrap(), &sides, kappa, speed).unwrap_err();
    assert!(e.to_string().contains("follows the road's height"), "{e}");
}

#[test]
fn a_delay_far_beyond_the_cars_memory_makes_the_wheels_independent() {
    // A delay of 60 s, thousands of the slowest time constants: the cross term e^{Aτ} is
    // below rounding and J1 is the root sum of squares of independent front and rear roads.
    let m = compile(PITCH);
    let ss = &m.vehicle("p").unwrap().model;
    let (front, rear) = (ss.input("zr_front").unwrap(), ss.input("zr_rear").unwrap());
    let y = ss.output("z_acc").unwrap();
    let far = white_road_rms(ss, y, &[vec![Wheel::undelayed(front), Wheel { input: rear, delay: 60.0 }]], 5e-7, 25.0)
        .unwrap();
    let independent =
        white_road_rms(ss, y, &[vec![Wheel::undelayed(front)], vec![Wheel::undelayed(rear)]], 5e-7, 25.0).unwrap();
    assert!((far - independent).abs() < 1e-9 * independent, "{far} vs {independent}");
}

#[test]
fn full_car_indices_take_the_wheelbase_delay_on_each_track() {
    let src = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/networks/fsae_full.mnet")).unwrap();
    let (kappa, speed): (f64, f64) = (5e-7, 20.0);
    let options = mechnet::AnalyzeOptions {
        vehicles: vec!["fsae_inerter".into()],
        white_road: Some((kappa, speed)),
        ..Default::default()
    };
    let tau = (0.84 + 0.71) / speed; // front_axle + rear_axle of networks/fsae_full.mnet
    let scale = 2.0 * std::f64::consts::PI * (kappa * speed).sqrt();
    let by_quadrature = |ss: &mechnet::StateSpace, out: &str| {
        let (i, y) = (|name: &str| ss.input(name).unwrap(), ss.output(out).unwrap());
        scale
            * (delayed_quadrature(ss, y, &[(i("zr_fl"), 0.0), (i("zr_rl"), tau)])
                + delayed_quadrature(ss, y, &[(i("zr_fr"), 0.0), (i("zr_rr"), tau)]))
            .sqrt()
    };

    // The bundled car's front (1.22 m) and rear (1.18 m) tracks differ, so raising the left
    // side and holding it twists the body against the four corners (a warp load at rest): the
    // tyre load's white-road RMS is unbounded, and J3 is reported so, with that reason, beside
    // a J1 that is finite and equal to the quadrature's.
    let m = compile(&src);
    let report = m.analyze(&options).unwrap();
    let unequal = report.vehicles[0].indices.as_ref().unwrap();
    assert_eq!(unequal.j3, None);
    assert_eq!(unequal.unbounded.len(), 1, "{unequal:?}");
    assert_eq!(unequal.unbounded[0].index, "J3");
    assert!(unequal.unbounded[0].reason.contains("follows the road's height at rest"), "{unequal:?}");
    let j1 = by_quadrature(&m.vehicle("fsae_inerter").unwrap().model, "z_acc");
    let got = unequal.j1.unwrap();
    assert!((got - j1).abs() < 1e-4 * j1, "J1 {got} vs {j1}");

    // With equal tracks a raised side tilts the body without loading the tyres.
    let m = compile(&src.replace("rear_track          = 1.18 m", "rear_track          = 1.22 m"));
    let report = m.analyze(&options).unwrap();
    let indices = report.vehicles[0].indices.as_ref().unwrap();
    let ss = &m.vehicle("fsae_inerter").unwrap().model;
    let j1 = by_quadrature(ss, "z_acc");
    let (got1, got3) = (indices.j1.unwrap(), indices.j3.unwrap());
    assert!((got1 - j1).abs() < 1e-4 * j1, "J1 {got1} vs {j1}");
    let kt = 90e3; // fsae_full.mnet's tyre stiffness
    let j3 = kt * by_quadrature(ss, "tyre_fl");
    assert!((got3 - j3).abs() < 1e-4 * j3, "J3 {got3} vs {j3}");

    // Without the delay J1 differs by far more than the tolerance: the test sees the delay.
    let i = |name: &str| Wheel::undelayed(ss.input(name).unwrap());
    let together = [vec![i("zr_fl"), i("zr_rl")], vec![i("zr_fr"), i("zr_rr")]];
    let undelayed = white_road_rms(ss, ss.output("z_acc").unwrap(), &together, kappa, speed).unwrap();
    assert!((undelayed - j1).abs() > 1e-2 * j1, "{undelayed} vs {j1}");
}

/// A strut without static stiffness (`damper | inerter`) leaves the body's height free: the
/// model has a pole at s = 0, but no acceleration sees it and the tyre load does not either,
/// so J1 and J3 are finite — computed on each channel's minimal realisation, exactly, and equal
/// to a quadrature of |T(jω)/jω|² from the two-mass equations (scipy, relative 1e-13, with the
/// 1/ω² tail an inerter's direct coupling leaves taken in closed form).
#[test]
fn a_strut_without_static_stiffness_has_finite_indices() {
    let src = "network ds = damper(4 kN*s/m) | inerter(10 kg)\n\
               vehicle q = quarter_car {\n  sprung_mass = 63 kg\n  unsprung_mass = 12 kg\n  tyre_stiffness = 70 kN/m\n  strut = ds\n}\n";
    let m = support::compile(src);
    let options =
        mechnet::AnalyzeOptions { vehicles: vec!["q".into()], white_road: Some((5e-7, 25.0)), ..Default::default() };
    let report = m.analyze(&options).unwrap();
    assert_eq!(report.vehicles[0].stability, "marginally stable");
    let ix = report.vehicles[0].indices.as_ref().unwrap();
    assert!(ix.unbounded.is_empty(), "{ix:?}");
    let (j1, j3) = (ix.j1.unwrap(), ix.j3.unwrap());
    assert!((j1 - 4.216141719351461).abs() < 1e-9 * j1, "J1 {j1}");
    assert!((j3 - 326.013802696185).abs() < 1e-9 * j3, "J3 {j3}");
    // The body's height itself still has no RMS: it wanders with the road.
    let check = "check h {\n  white_rms(q, zs) <= 1 m\n}\n";
    let full = format!("{src}{check}");
    let m2 = support::compile(&full);
    let reports = m2.check();
    assert!(!reports[0].passed, "{:?}", reports[0].assertions);
    assert!(reports[0].assertions[0].message.contains("unbounded"), "{:?}", reports[0].assertions);
}

/// A strut without static stiffness whose f64 poles put the body's pole at 0 a rounding away
/// from it (on either side, at 10⁻¹⁴): `damper | (spring -- damper)`, for springs from 10 to
/// 60 kN/m. The pole must not pass as "clearly stable" (its size beside the others' says it
/// may be 0), so the exact verdict decides and each channel's minimal realisation gives J1;
/// it equals a quadrature of |s·zs/zr|² from the two-mass equations, zs/zr =
/// kt·q / (ms s²(mu s² + kt) + q((ms + mu)s² + kt)) with q = s·Q(s).
#[test]
fn a_pole_at_zero_rounded_either_way_still_gives_the_exact_indices() {
    use num_complex::Complex64;
    let (ms, mu, kt, c1, c2) = (250.0, 35.0, 150e3, 2000.0, 1000.0);
    for k in (10..=60).step_by(5).map(|k| f64::from(k) * 1e3) {
        let src = format!(
            "network s = damper({c1} N*s/m) | (spring({k} N/m) -- damper({c2} N*s/m))\n\
             vehicle car = quarter_car {{\n  sprung_mass = {ms} kg\n  unsprung_mass = {mu} kg\n  \
             tyre_stiffness = {kt} N/m\n  strut = s\n}}\n"
        );
        let m = support::compile(&src);
        let options = mechnet::AnalyzeOptions {
            vehicles: vec!["car".into()],
            white_road: Some((5e-7, 25.0)),
            ..Default::default()
        };
        let report = m.analyze(&options).unwrap_or_else(|d| panic!("k = {k}: {}", d.message));
        let j1 = report.vehicles[0].indices.as_ref().unwrap().j1.unwrap();
        // ∫₀^∞ |s·zs/zr|² dω by the trapezoidal rule in ln ω from 10⁻³ to 10⁵ rad/s (the
        // integrand falls as ω⁻² above the wheel hop, its tail beyond taken as ∫ a²/ω² dω).
        let (steps, lo, hi) = (200_000, 1e-3f64.ln(), 1e5f64.ln());
        let h = (hi - lo) / f64::from(steps);
        let at = |omega: f64| {
            let s = Complex64::new(0.0, omega);
            let q = s * (c1 + 1.0 / (s / k + 1.0 / c2));
            let zs = kt * q / (ms * s * s * (mu * s * s + kt) + q * ((ms + mu) * s * s + kt));
            (s * zs).norm_sqr()
        };
        let mut integral = 0.0;
        for i in 0..=steps {
            let omega = (lo + h * f64::from(i)).exp();
            integral += if i == 0 || i == steps { 0.5 } else { 1.0 } * h * omega * at(omega);
        }
        let top = hi.exp();
        integral += at(top) * top;
        let quadrature = mechnet::stages::eval::white_road_scale(5e-7, 25.0) * (integral / std::f64::consts::PI).sqrt();
        assert!((j1 - quadrature).abs() < 1e-6 * quadrature, "k = {k}: J1 {j1} against the quadrature's {quadrature}");
    }
}
