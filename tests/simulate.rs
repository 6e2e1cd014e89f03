//! Time responses against an independent method: classical RK4 on the continuous model with
//! a step 20 times finer, and exact final values.

mod support;

use mechnet::{SimulateOptions, simulate};
use nalgebra::DVector;
use support::compile;

const FILE: &str = include_str!("../networks/fsae.mnet");

/// y(t_k) by RK4 on ẋ = A x + B u(t), from rest, with `sub` RK4 steps per sample; `u` is the
/// input vector at time t (evaluated as given, so a step at a node is taken at that node).
fn rk4(
    ss: &mechnet::StateSpace,
    u: &dyn Fn(f64) -> Vec<f64>,
    dt: f64,
    steps: usize,
    sub: usize,
    out: usize,
) -> Vec<f64> {
    let n = ss.a.nrows();
    let f = |t: f64, x: &DVector<f64>| &ss.a * x + &ss.b * DVector::from_vec(u(t));
    let mut x = DVector::<f64>::zeros(n);
    let h = dt / sub as f64;
    let mut y = Vec::new();
    for k in 0..=steps {
        let t0 = k as f64 * dt;
        y.push((&ss.c * &x + &ss.d * DVector::from_vec(u(t0 + 1e-12)))[out]);
        for j in 0..sub {
            let t = t0 + j as f64 * h + 1e-12; // just after each node: the right limit
            let k1 = f(t, &x);
            let k2 = f(t + h / 2.0, &(&x + &k1 * (h / 2.0)));
            let k3 = f(t + h / 2.0, &(&x + &k2 * (h / 2.0)));
            let k4 = f(t + h - 2e-12, &(&x + &k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
    }
    y
}

fn check(vehicle: &str, road_src: &str, output: &str, input: &dyn Fn(f64) -> Vec<f64>) {
    let src = format!("{FILE}\n{road_src}\n");
    let m = compile(&src);
    let (dt, until) = (1e-3, 3.0);
    let r = simulate(
        &m,
        &SimulateOptions { vehicles: vec![vehicle.into()], road: "r".into(), until, dt, outputs: vec![output.into()] },
    )
    .unwrap();
    let got = &r.simulations[0].outputs[0];
    let ss = &m.vehicle(vehicle).unwrap().model;
    let truth = rk4(ss, input, dt, 3000, 20, ss.output(output).unwrap());
    let peak = got.summary.peak;
    for (k, (a, b)) in got.y.iter().zip(&truth).enumerate() {
        assert!((a - b).abs() <= 1e-6 * peak, "{vehicle} {output} at {} s: {a} vs {b}", k as f64 * dt);
    }
}

#[test]
fn held_steps_are_integrated_exactly() {
    let step = |t: f64| if t >= 1.0 { 0.05 } else { 0.0 };
    for v in ["base_quarter", "parallel_quarter", "series_quarter"] {
        for o in ["zs", "zu", "travel", "tyre"] {
            check(v, "road r = step(height = 0.05 m, at = 1 s)", o, &|t| vec![step(t), 0.0]);
        }
    }
    let right = |t: f64| if t >= 1.0 { 0.1 } else { 0.0 };
    check(
        "parallel_roll",
        "road s = step(height = 0.1 m, at = 1 s)\nroad r = sides(left = flat, right = s)",
        "roll",
        &|t| vec![0.0, right(t), 0.0, 0.0],
    );
}

#[test]
fn a_step_between_samples_is_split_exactly() {
    // 1.00025 s lies between the 1 ms samples but on the RK4 grid (50 µs).
    let step = |t: f64| if t >= 1.00025 { 0.05 } else { 0.0 };
    check("series_quarter", "road r = step(height = 0.05 m, at = 1.00025 s)", "zs", &|t| vec![step(t), 0.0]);
}

#[test]
fn smooth_bumps_follow_the_continuous_response() {
    // The discretisation holds the input linear between samples; against the true cosine the
    // difference is the interpolation error, O(dt²), far below the peak.
    let src =
        format!("{FILE}\nroad r = bump(height = 0.05 m, length = 0.6 m, speed = 10 m/s, at = 1 s, shape = cosine)\n");
    let m = compile(&src);
    let r = simulate(
        &m,
        &SimulateOptions {
            vehicles: vec!["base_quarter".into()],
            road: "r".into(),
            until: 3.0,
            dt: 1e-3,
            outputs: vec!["zs".into()],
        },
    )
    .unwrap();
    let road = m.road("r").unwrap().left.clone();
    let ss = &m.vehicle("base_quarter").unwrap().model;
    let truth = rk4(ss, &|t| vec![road.height_at(t), 0.0], 1e-3, 3000, 20, 0);
    let got = &r.simulations[0].outputs[0];
    for (a, b) in got.y.iter().zip(&truth) {
        assert!((a - b).abs() <= 1e-3 * got.summary.peak);
    }
    // A bump passes: the body returns to rest.
    assert!(got.summary.final_value.abs() < 1e-4 * got.summary.peak);
}

#[test]
fn final_values_and_summaries() {
    let m = compile(FILE);
    let sim = |v: &str, road: &str, o: &str| {
        let r = simulate(
            &m,
            &SimulateOptions {
                vehicles: vec![v.into()],
                road: road.into(),
                until: 6.0,
                dt: 1e-3,
                outputs: vec![o.into()],
            },
        )
        .unwrap();
        r.simulations[0].outputs[0].clone()
    };
    // A held step lifts the body by its height, and tilts the half car by H/(2a).
    let zs = sim("base_quarter", "hump", "zs");
    assert!((zs.summary.final_value - 0.05).abs() < 1e-9);
    assert!(zs.summary.peak > 0.05 && zs.summary.peak_time > 1.0);
    assert!(zs.summary.settling_time.is_some_and(|t| t > 1.0 && t < 3.0));
    let roll = sim("base_roll", "roll_hump", "roll");
    assert!((roll.summary.final_value - 0.1 / 1.2).abs() < 1e-9);
    // Summaries agree with the samples.
    let max = zs.y.iter().copied().fold(f64::MIN, f64::max);
    assert_eq!(zs.summary.max, max);
    let rms = (zs.y.iter().map(|v| v * v).sum::<f64>() / zs.y.len() as f64).sqrt();
    assert!((zs.summary.rms - rms).abs() < 1e-15);
}

#[test]
fn bad_requests_are_named() {
    let m = compile(FILE);
    let opts = |road: &str, o: &str| SimulateOptions {
        vehicles: vec!["base_quarter".into()],
        road: road.into(),
        until: 1.0,
        dt: 1e-3,
        outputs: vec![o.into()],
    };
    assert!(simulate(&m, &opts("nope", "zs")).unwrap_err().contains("no road named `nope`"));
    assert!(simulate(&m, &opts("hump", "roll")).unwrap_err().contains("has no output `roll`"));
}

#[test]
fn iso8608_roads_have_the_class_variance_and_are_reproducible() {
    let src = "road c = iso8608(class = C, speed = 20 m/s, duration = 10 s, seed = 7)\n\
               road c_again = iso8608(class = C, speed = 20 m/s, duration = 10 s, seed = 7)\n\
               road c_other = iso8608(class = C, speed = 20 m/s, duration = 10 s, seed = 8)\n\
               road d = iso8608(class = D, speed = 20 m/s, duration = 10 s, seed = 7)\n";
    let m = compile(src);
    let p = |name: &str| m.road(name).unwrap().left.clone();
    let sample = |r: &mechnet::RoadProfile| (0..200_000).map(|k| r.height_at(k as f64 * 5e-5)).collect::<Vec<_>>();
    let (c, again, other, d) = (sample(&p("c")), sample(&p("c_again")), sample(&p("c_other")), sample(&p("d")));
    assert_eq!(c, again, "the same seed gives the same road");
    assert_ne!(c, other, "another seed gives another road");
    let var = |y: &[f64]| y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64;
    // The profile is periodic over its 10 s, so its variance over that span is Σ aᵢ²/2 …
    let mechnet::RoadProfile::Random { harmonics, .. } = p("c") else { panic!() };
    let sum: f64 = harmonics.iter().map(|(_, a, _)| a * a / 2.0).sum();
    assert!((var(&c) - sum).abs() < 1e-3 * sum, "{} vs {sum}", var(&c));
    // The spectrum: the Fourier amplitude of the sampled road at n = 0.1, 0.5 and 2 cycles/m
    // is √(2·Gd(n)·Δn) with Gd(n) = Gd(n₀)·(n/n₀)⁻², Gd(n₀) = 256e-6 m³ for class C, n₀ = 0.1.
    let (speed, dn) = (20.0, 1.0 / 200.0);
    for n in [0.1f64, 0.5, 2.0] {
        let (mut re, mut im) = (0.0, 0.0);
        for (k, z) in c.iter().enumerate() {
            let x = speed * k as f64 * 5e-5;
            re += z * (2.0 * std::f64::consts::PI * n * x).cos();
            im += z * (2.0 * std::f64::consts::PI * n * x).sin();
        }
        let amplitude = 2.0 * re.hypot(im) / c.len() as f64;
        let want = (2.0 * 256e-6 * (n / 0.1).powi(-2) * dn).sqrt();
        assert!((amplitude - want).abs() < 1e-6 * want, "at {n} cycles/m: {amplitude} vs {want}");
    }
    // Each class has 4× the previous one's Gd: twice the RMS.
    assert!((var(&d) / var(&c) - 4.0).abs() < 1e-9);
}

#[test]
fn vehicles_run_over_random_roads() {
    let src = format!("{FILE}\nroad r = iso8608(class = C, speed = 20 m/s, duration = 10 s, seed = 7)\n");
    let m = compile(&src);
    let r = simulate(
        &m,
        &SimulateOptions {
            vehicles: vec!["base_quarter".into(), "parallel_quarter".into()],
            road: "r".into(),
            until: 10.0,
            dt: 1e-3,
            outputs: vec!["zs_acc".into()],
        },
    )
    .unwrap();
    for s in &r.simulations {
        let o = &s.outputs[0];
        assert!(o.summary.rms > 0.1 && o.summary.rms < 100.0, "{}: {}", s.vehicle, o.summary.rms);
    }
}

#[test]
fn logged_tables_are_linear_between_samples_and_integrated_exactly() {
    // Kinks at 1.00025 s and 1.05025 s lie between the 1 ms samples (on the RK4 grid), so the
    // simulation splits those intervals; the table is held at its ends.
    let csv = "time,displacement\n0,0\n1.00025,0\n1.05025,0.05\n2,0.05\n2.5,0.02\n";
    let ramp = |t: f64| {
        let pts = [(0.0, 0.0), (1.00025, 0.0), (1.05025, 0.05), (2.0, 0.05), (2.5, 0.02)];
        if t >= 2.5 {
            return 0.02;
        }
        let i = pts.iter().rposition(|p| p.0 <= t).unwrap();
        let ((t0, z0), (t1, z1)) = (pts[i], pts[i + 1]);
        z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    };
    let src = format!("{FILE}\nroad r = table(\"logged.csv\")\n");
    let mut files = support::files_for(&src);
    files.insert("logged.csv".into(), csv.into());
    let m = mechnet::compile(&src, &mechnet::CompileOptions { files, ..Default::default() }).unwrap();
    let (dt, until) = (1e-3, 3.0);
    for v in ["base_quarter", "series_quarter"] {
        let options =
            SimulateOptions { vehicles: vec![v.into()], road: "r".into(), until, dt, outputs: vec!["zs".into()] };
        let got = &simulate(&m, &options).unwrap().simulations[0].outputs[0];
        let ss = &m.vehicle(v).unwrap().model;
        let truth = rk4(ss, &|t| vec![ramp(t), 0.0], dt, 3000, 20, ss.output("zs").unwrap());
        for (k, (a, b)) in got.y.iter().zip(&truth).enumerate() {
            assert!((a - b).abs() <= 1e-6 * got.summary.peak, "{v} at {} s: {a} vs {b}", k as f64 * dt);
        }
        if v == "base_quarter" {
            // Held at the last sample: settling towards 0.02 m (the series layout still rings).
            assert!((got.summary.final_value - 0.02).abs() < 1e-3, "{v}: {}", got.summary.final_value);
        }
    }
    // Without the file's text, or with a bad row, compiling fails and names the file.
    let files = support::files_for(&src);
    let err = mechnet::compile(&src, &mechnet::CompileOptions { files, ..Default::default() }).unwrap_err();
    assert!(err[0].message.contains("`logged.csv` was not read"), "{}", err[0].message);
    let mut files = support::files_for(&src);
    files.insert("logged.csv".into(), "0,0\n0.5,oops\n".into());
    let err = mechnet::compile(&src, &mechnet::CompileOptions { files, ..Default::default() }).unwrap_err();
    assert_eq!(err[0].message, "logged.csv: line 2: expected two numbers (time, displacement), found `0.5,oops`");
}
