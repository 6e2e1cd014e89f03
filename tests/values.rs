//! A module re-evaluated at new values (`Module::with_values`) is the module compiled from
//! the same text with those values set: networks, vehicles (fields given as parameters,
//! through fallbacks, and roll stiffnesses through a track) and roads alike.

use mechnet::{CompileOptions, Module, Override, ValueError};

const SRC: &str = "\
param k   = 24 kN/m in 10 kN/m .. 40 kN/m
param c   = 1200 N*s/m in 500 N*s/m .. 3000 N*s/m
param b   = 20 kg
param kt  = 150 kN/m
param ms  = 250 kg
param tf  = 1.25 m
param arb = 8 kN*m/rad
param h   = 0.05 m
network inner = damper(c) -- inerter(b)
network strut = spring(k) | inner
network fixed = spring(30 kN/m) | damper(1 kN*s/m)
vehicle q = quarter_car { sprung_mass = ms, unsprung_mass = 35 kg, tyre_stiffness = kt, strut = strut }
vehicle car = full_car {
  body_mass           = 1200 kg
  pitch_inertia       = 1800 kg*m^2
  roll_inertia        = 450 kg*m^2
  front_axle          = 1.2 m
  rear_axle           = 1.4 m
  front_track         = tf
  rear_track          = 1.25 m
  front_unsprung_mass = 40 kg
  rear_unsprung_mass  = 40 kg
  tyre_stiffness      = kt
  front_strut         = strut
  rear_strut          = fixed
  front_anti_roll     = arb
}
road hump = bump(height = h, length = 0.6 m, speed = 10 m/s)
";

fn compiled(values: &[(&str, f64)]) -> Module {
    let overrides = values.iter().map(|(n, v)| Override::flag(*n, format!("{v}"))).collect();
    mechnet::compile(SRC, &CompileOptions { overrides, ..CompileOptions::default() }).unwrap()
}

fn assert_same(a: &Module, b: &Module, what: &str) {
    for n in b.networks() {
        let other = a.network(&n.network.name).unwrap();
        assert_eq!(
            other.reduction.admittance.exact, n.reduction.admittance.exact,
            "{what}: network {}",
            n.network.name
        );
    }
    for v in b.vehicles() {
        let other = a.vehicle(&v.vehicle.name).unwrap();
        assert_eq!(other.vehicle.quantities, v.vehicle.quantities, "{what}: vehicle {}", v.vehicle.name);
        let (x, y) = (&other.model, &v.model);
        for (m, n) in [(&x.a, &y.a), (&x.b, &y.b), (&x.c, &y.c), (&x.d, &y.d)] {
            assert_eq!(m, n, "{what}: the model of {}", v.vehicle.name);
        }
    }
    assert_eq!(a.roads(), b.roads(), "{what}: roads");
}

#[test]
fn values_set_in_the_module_equal_values_set_in_the_text() {
    let base = compiled(&[]);
    // Values that are exact in decimal and in binary, so both paths hold the same rationals.
    let cases: &[&[(&str, f64)]] = &[
        &[],
        &[("k", 30e3)],
        &[("c", 1500.0), ("b", 12.5)],
        &[("kt", 200e3), ("ms", 300.0)],
        &[("tf", 1.5)],
        &[("arb", 12e3)],
        &[("h", 0.125)],
        &[("k", 20e3), ("b", 40.0), ("tf", 1.375), ("arb", 4e3), ("h", 0.25)],
    ];
    for values in cases {
        let what = format!("{values:?}");
        let re = base.with_values(values).unwrap();
        assert_same(&re, &compiled(values), &what);
        // The symbolic Q(s) is the module's own: it does not depend on the values.
        let symbolic = |m: &Module| m.network("strut").unwrap().reduction.admittance.symbolic.clone();
        assert_eq!(symbolic(&re), symbolic(&base), "{what}");
        assert!(symbolic(&re).is_some());
    }
    // A re-evaluated module re-evaluates again, from its own values.
    let twice = base.with_values(&[("k", 30e3)]).unwrap().with_values(&[("tf", 1.5)]).unwrap();
    assert_same(&twice, &compiled(&[("k", 30e3), ("tf", 1.5)]), "twice");
}

#[test]
fn the_roll_stiffness_follows_the_track() {
    // 2·K_φ / t²: the anti-roll rate at the wheels follows both the roll stiffness and the track.
    let base = compiled(&[]);
    let rate = |m: &Module| {
        let v = &m.vehicle("car").unwrap().vehicle;
        mechnet::stages::algebra::display::f64_from_rational(v.quantity("front_anti_roll"))
    };
    assert!((rate(&base) - 2.0 * 8e3 / (1.25 * 1.25)).abs() < 1e-9);
    let wider = base.with_values(&[("tf", 1.5), ("arb", 9e3)]).unwrap();
    assert!((rate(&wider) - 2.0 * 9e3 / (1.5 * 1.5)).abs() < 1e-9);
    // A fallback follows the field it falls back on.
    let stiffer = base.with_values(&[("kt", 175e3)]).unwrap();
    let v = &stiffer.vehicles()[1].vehicle;
    assert_eq!(v.quantity("front_tyre_stiffness"), v.quantity("rear_tyre_stiffness"));
    assert_eq!(mechnet::stages::algebra::display::f64_from_rational(v.quantity("rear_tyre_stiffness")), 175e3);
}

#[test]
fn bad_values_are_typed_errors() {
    let base = compiled(&[]);
    let err = |values: &[(&str, f64)]| match base.with_values(values) {
        Ok(_) => panic!("{values:?} was taken"),
        Err(e) => e,
    };
    assert!(matches!(err(&[("kk", 1.0)]), ValueError::UnknownParameter(n) if n == "kk"));
    assert!(matches!(err(&[("c", f64::NAN)]), ValueError::NotFinite { .. }));
    assert!(matches!(err(&[("c", f64::INFINITY)]), ValueError::NotFinite { .. }));
    assert!(matches!(err(&[("k", 50e3)]), ValueError::OutOfBounds { lower: 10e3, upper: 40e3, .. }));
    // A bound is met at its f64 value.
    assert!(base.with_values(&[("k", 40e3)]).is_ok());
    let e = err(&[("ms", -1.0)]);
    assert!(matches!(&e, ValueError::Field(f) if f.field == "sprung_mass" && f.vehicle == "q"), "{e}");
    assert!(e.to_string().contains("must be positive"), "{e}");
    let e = err(&[("h", 0.0625), ("b", -20.0)]);
    assert!(matches!(&e, ValueError::NegativeElement { element: "inerter", network, .. } if network == "inner"), "{e}");
    // The module asked about is unchanged by a failure.
    assert_same(&base, &compiled(&[]), "after failures");
}

#[test]
fn the_optimiser_evaluates_without_lowering_again() {
    // An optimisation study over a road parameter and a vehicle field: its optimum is where a
    // brute-force scan of compiled modules puts it.
    let src = format!("{SRC}optimize s {{\n  vehicle = q\n  vary = c\n  minimize = J1\n  method = direct\n}}\n");
    let report = mechnet::compile(&src, &CompileOptions::default())
        .expect("the file compiles")
        .optimize(&mechnet::OptimizeOptions::default())
        .unwrap();
    let study = &report.studies[0];
    let best = study.variables[0].optimum;
    let j1 = |c: f64| {
        let m = mechnet::compile(
            &src,
            &CompileOptions { overrides: vec![Override::flag("c", format!("{c}"))], ..Default::default() },
        )
        .unwrap();
        let model = &m.vehicle("q").unwrap().model;
        let acc = model.output("zs_acc").unwrap();
        mechnet::stages::eval::white_road_rms(
            model,
            acc,
            &[vec![mechnet::stages::eval::Wheel { input: 0, delay: 0.0 }]],
            1.0,
            1.0,
        )
        .unwrap()
    };
    let scan = (0..=250).map(|i| 500.0 + 10.0 * f64::from(i)).map(|c| (c, j1(c))).min_by(|a, b| a.1.total_cmp(&b.1));
    let (c_scan, _) = scan.unwrap();
    assert!((best - c_scan).abs() <= 10.0, "optimum {best}, scan {c_scan}");
}
