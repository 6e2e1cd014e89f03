//! Vehicle models against independent truth: the paper's closed forms (eq. 7, 8), the
//! half car's split into heave and roll quarter cars, and the physics of passive struts.

use crate::support;

use mechnet::stages::algebra::{BigInt, ZPoly};
use mechnet::stages::eval::{Stability, Witness, certified_poles, frequency_response, poles, positive_real, stability};
use mechnet::{AnalyzeOptions, FrequencyGrid, GridError, Spacing};
use num_complex::Complex64;
use proptest::prelude::*;
use support::{compile, rel_err};

const PI2: f64 = 2.0 * std::f64::consts::PI;

fn quarter(strut: &str, extra: &str) -> String {
    format!(
        "param k = 24 kN/m\nparam c = 1200 N*s/m\nparam b = 20 kg\nparam k1 = 48 kN/m\nparam k2 = 24 kN/m\n{extra}\n\
         network base = spring(k) | damper(c)\nnetwork parallel = spring(k) | damper(c) | inerter(b)\n\
         network series = (damper(c) | spring(k1)) -- (inerter(b) | spring(k2))\nnetwork strut = {strut}\n\
         vehicle q = quarter_car {{\n  sprung_mass = 63 kg\n  unsprung_mass = 12 kg\n  tyre_stiffness = 70000 N/m\n  strut = strut\n}}\n"
    )
}

/// The paper's eq. 7: zs/zr = kt Q / (Ms s (Mu s² + kt) + ((Mu + Ms) s² + kt) Q).
fn eq7(q: Complex64, s: Complex64, ms: f64, mu: f64, kt: f64) -> Complex64 {
    kt * q / (ms * s * (mu * s * s + kt) + ((mu + ms) * s * s + kt) * q)
}

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect()
}

fn check_eq7_eq8(src: &str) {
    let m = compile(src);
    let v = m.vehicle("q").unwrap();
    let q = &m.network("strut").unwrap().reduction.admittance.exact;
    let hz = log_grid(0.1, 100.0, 60);
    let ss = &v.model;
    let zs = frequency_response(ss, ss.input("zr").unwrap(), ss.output("zs").unwrap(), &hz);
    let acc = frequency_response(ss, ss.input("zr").unwrap(), ss.output("zs_acc").unwrap(), &hz);
    for (i, f) in hz.iter().enumerate() {
        let s = Complex64::new(0.0, PI2 * f);
        let t = eq7(q.eval(s), s, 63.0, 12.0, 70000.0);
        let h = Complex64::from_polar(zs.magnitude[i], zs.phase_deg[i].to_radians());
        assert!(rel_err(h, t) < 1e-9, "eq. 7 at {f} Hz: {h} vs {t}\n{src}");
        let h8 = Complex64::from_polar(acc.magnitude[i], acc.phase_deg[i].to_radians());
        assert!(rel_err(h8, s * s * t) < 1e-9, "eq. 8 at {f} Hz");
    }
}

#[test]
fn quarter_car_matches_eq7_and_eq8_for_the_papers_struts() {
    // The last: no static stiffness, a pole at 0 that cancels in zs/zr (found by the property test).
    for strut in ["base", "parallel", "series", "spring(k) | (damper(c) -- inerter(b))", "inerter(7) -- damper(4900)"] {
        check_eq7_eq8(&quarter(strut, ""));
    }
}

#[test]
fn minimal_state_counts() {
    for (strut, states) in [("base", 4), ("parallel", 4), ("series", 6), ("damper(c)", 4), ("inerter(b)", 4)] {
        let m = compile(&quarter(strut, ""));
        let ss = &m.vehicle("q").unwrap().model;
        assert_eq!(ss.a.nrows(), states, "{strut}");
        // The degree of Ms s (Mu s² + kt) D + ((Ms + Mu) s² + kt) N, plus one without static stiffness.
        let q = &m.network("strut").unwrap().reduction.admittance.exact;
        let (dn, dd) = (q.num().degree().unwrap(), q.den().degree().unwrap());
        let degree = (dd + 3).max(dn + 2);
        let static_stiffness = q.den().s_valuation() > 0;
        assert_eq!(states, degree + usize::from(!static_stiffness), "{strut}");
    }
}

#[test]
fn the_papers_series_layout_is_stable() {
    let m = compile(&quarter("series", ""));
    let ss = &m.vehicle("q").unwrap().model;
    assert_eq!(stability(&m.vehicle("q").unwrap().exact_state_matrix()).stability, Stability::Stable);
    let p = poles(ss).unwrap();
    assert_eq!(p.len(), 6);
    assert!(p.iter().all(|p| p.re < 0.0));
    // The slowest mode: −0.4869 ± 13.7976j (computed independently with numpy roots).
    assert!(p.iter().any(|p| (p.re + 0.48692).abs() < 1e-4 && (p.im.abs() - 13.7976).abs() < 1e-3), "{p:?}");
}

#[test]
fn struts_without_static_stiffness() {
    // A damper alone: the body may sit at any height (simple pole at 0).
    let m = compile(&quarter("damper(c)", ""));
    let r = stability(&m.vehicle("q").unwrap().exact_state_matrix());
    assert_eq!(r.stability, Stability::Marginal);
    assert_eq!(r.zero_poles, 1);
    assert!(r.cause.contains("no static stiffness"));
    // An inerter alone: a double pole at 0.
    let m = compile(&quarter("inerter(b)", ""));
    let r = stability(&m.vehicle("q").unwrap().exact_state_matrix());
    assert_eq!(r.stability, Stability::Unstable);
    assert_eq!(r.zero_poles, 2);
    // Lossless: spring | inerter with no tyre damping is marginally stable, and PR.
    let m = compile(&quarter("spring(k) | inerter(b)", ""));
    assert!(positive_real(&m.network("strut").unwrap().reduction.admittance.exact).positive_real);
    let r = stability(&m.vehicle("q").unwrap().exact_state_matrix());
    assert_eq!(r.stability, Stability::Marginal, "{}", r.cause);
    assert_eq!(r.axis_poles, 4);
}

#[test]
fn non_positive_real_admittances_are_rejected_with_witnesses() {
    let src = "network resonant = admittance((1000*s^2 + 5000*s + 100000) / (s^2 + 5*s + 400))\n\
               network negative = admittance(-s*20)\nnetwork rhp = admittance(1 / (s - 3))\n\
               network good = admittance((20*s^2 + 1200*s + 24000) / s)\n";
    let m = compile(src);
    let pr = |n: &str| positive_real(&m.network(n).unwrap().reduction.admittance.exact);
    assert!(pr("good").positive_real);
    match pr("resonant").witness {
        Some(Witness::NegativeRealPart { omega, real_part }) => {
            assert!(real_part < 0.0);
            // The witness is real: evaluate Q(jω) directly.
            let s = Complex64::new(0.0, omega);
            let q = (1000.0 * s * s + 5000.0 * s + 100000.0) / (s * s + 5.0 * s + 400.0);
            assert!(q.re < 0.0, "{omega}: {q}");
        }
        w => panic!("{w:?}"),
    }
    assert_eq!(pr("negative").witness, Some(Witness::PoleAtInfinity));
    assert!(!pr("rhp").positive_real);
}

/// The heave and roll quarter cars of a symmetric half car (DOMAIN: M/2 and I/(2a²)).
#[test]
fn half_car_splits_into_heave_and_roll_quarter_cars() {
    let src = "param kt = 70000 N/m\nnetwork strut = spring(24 kN/m) | damper(1200 N*s/m) | inerter(20 kg)\n\
               vehicle h = half_car {\n body_mass = 126 kg\n roll_inertia = 15.1 kg*m^2\n half_track = 0.6 m\n\
               unsprung_mass = 12 kg\n tyre_stiffness = kt\n strut = strut\n}\n";
    let m = compile(src);
    let ss = &m.vehicle("h").unwrap().model;
    let q = &m.network("strut").unwrap().reduction.admittance.exact;
    let hz = log_grid(0.1, 100.0, 40);
    let resp = |i: &str, o: &str| {
        let r = frequency_response(ss, ss.input(i).unwrap(), ss.output(o).unwrap(), &hz);
        r.magnitude.iter().zip(&r.phase_deg).map(|(m, p)| Complex64::from_polar(*m, p.to_radians())).collect::<Vec<_>>()
    };
    let (zl, zr) = (resp("zr_left", "z"), resp("zr_right", "z"));
    let (rl, rr) = (resp("zr_left", "roll"), resp("zr_right", "roll"));
    let a = 0.6;
    for (i, f) in hz.iter().enumerate() {
        let s = Complex64::new(0.0, PI2 * f);
        let heave = eq7(q.eval(s), s, 63.0, 12.0, 70000.0);
        let roll = eq7(q.eval(s), s, 15.1 / (2.0 * a * a), 12.0, 70000.0);
        // Symmetric road: pure heave, equal to the quarter car of half the body mass; no roll.
        assert!(rel_err(zl[i] + zr[i], heave) < 1e-9, "heave at {f} Hz");
        assert!((rl[i] + rr[i]).norm() < 1e-9 * rr[i].norm().max(1e-12), "roll under a symmetric road at {f} Hz");
        // Antisymmetric road (right up, left down): pure roll, a·φ equal to the roll quarter car.
        assert!((zr[i] - zl[i]).norm() < 1e-9 * zr[i].norm().max(1e-12), "heave under an antisymmetric road");
        assert!(rel_err(a * (rr[i] - rl[i]), roll) < 1e-9, "roll at {f} Hz");
    }
    // Static gain zr_right → roll is 1/(2a): the right wheel lifted by 1 m tilts the body by 1/(2a) rad.
    let r0 = frequency_response(ss, ss.input("zr_right").unwrap(), ss.output("roll").unwrap(), &[0.0]);
    assert!((r0.magnitude[0] - 1.0 / (2.0 * a)).abs() < 1e-9);
    assert_eq!(stability(&m.vehicle("h").unwrap().exact_state_matrix()).stability, Stability::Stable);
}

#[test]
fn motion_ratio_scales_the_strut_by_its_square() {
    let a = compile(&quarter("parallel", "").replace("strut = strut\n}", "strut = strut\n  motion_ratio = 0.5\n}"));
    let b = compile(&quarter("spring(6 kN/m) | damper(300 N*s/m) | inerter(5 kg)", ""));
    let hz = log_grid(0.5, 50.0, 20);
    let r = |m: &mechnet::Module| {
        let ss = &m.vehicle("q").unwrap().model;
        frequency_response(ss, 0, ss.output("zs").unwrap(), &hz).magnitude
    };
    for (x, y) in r(&a).iter().zip(r(&b)) {
        assert!((x - y).abs() < 1e-9 * y);
    }
}

#[test]
fn unknown_responses_name_the_vehicle_and_its_signals() {
    let m = compile(&quarter("base", ""));
    let o = AnalyzeOptions {
        vehicles: vec!["q".into()],
        responses: vec![("zr".into(), "roll".into())],
        grid: FrequencyGrid::default(),
        white_road: None,
        state_space: false,
    };
    let e = m.analyze(&o).unwrap_err().to_string();
    assert!(e.contains("vehicle `q` (quarter_car) has no response zr:roll"), "{e}");
    assert!(e.contains("zs_acc") && e.contains("fs"), "{e}");
}

#[test]
fn frequency_grids() {
    assert_eq!(FrequencyGrid::list(vec![1.0, 2.0, 5.0, 10.0]).unwrap().0, vec![1.0, 2.0, 5.0, 10.0]);
    let g = FrequencyGrid::range(1.0, 20.0, 200, Spacing::Linear).unwrap().0;
    assert_eq!((g.len(), g[0], g[199]), (200, 1.0, 20.0));
    let g = FrequencyGrid::range(0.1, 100.0, 400, Spacing::Log).unwrap().0;
    assert_eq!(g.len(), 400);
    assert!((g[0] - 0.1).abs() < 1e-15 && (g[399] - 100.0).abs() < 1e-9);
    assert_eq!(FrequencyGrid::default(), FrequencyGrid::range(0.5, 50.0, 200, Spacing::Log).unwrap());
    assert_eq!(FrequencyGrid::range(20.0, 1.0, 10, Spacing::Linear), Err(GridError::Order { lo: 20.0, hi: 1.0 }));
    assert_eq!(FrequencyGrid::range(0.0, 10.0, 5, Spacing::Log), Err(GridError::LogFromZero));
    assert_eq!(FrequencyGrid::range(1.0, 10.0, 1, Spacing::Linear), Err(GridError::Count(1)));
    assert_eq!(FrequencyGrid::range(1.0, 10.0, 100_001, Spacing::Log), Err(GridError::Count(100_001)));
    assert_eq!(FrequencyGrid::range(-1.0, 10.0, 5, Spacing::Linear), Err(GridError::Frequency(-1.0)));
    assert_eq!(FrequencyGrid::list(vec![1.0, f64::INFINITY]), Err(GridError::Frequency(f64::INFINITY)));
    assert!(matches!(FrequencyGrid::list(vec![f64::NAN]), Err(GridError::Frequency(x)) if x.is_nan()));
    assert_eq!(FrequencyGrid::list(Vec::new()), Err(GridError::Empty));
}

// ---- random passive struts ----

const KINDS: [&str; 3] = ["spring", "damper", "inerter"];

#[derive(Clone, Debug)]
enum Tree {
    Leaf(usize, u32),
    Par(Vec<Tree>),
    Ser(Vec<Tree>),
}

fn tree() -> impl Strategy<Value = Tree> {
    let leaf = (0..3usize, 1u32..60).prop_map(|(k, v)| Tree::Leaf(k, v));
    leaf.prop_recursive(3, 8, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Tree::Par),
            prop::collection::vec(inner, 2..4).prop_map(Tree::Ser),
        ]
    })
}

fn text(t: &Tree) -> String {
    match t {
        // Values scaled to the quarter car: springs in 1000 N/m, dampers in 100 N*s/m, inerters in kg.
        Tree::Leaf(k, v) => {
            let scale = [1000, 100, 1][*k];
            format!("{}({})", KINDS[*k], v * scale)
        }
        Tree::Par(p) => format!("({})", p.iter().map(text).collect::<Vec<_>>().join(" | ")),
        Tree::Ser(p) => format!("({})", p.iter().map(text).collect::<Vec<_>>().join(" -- ")),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Passive struts are positive-real, never give a right-half-plane pole, are unstable only
    /// through a repeated pole at 0 when they lack static stiffness, and the eigenvalues agree
    /// with the exact verdict; eq. 7 and 8 hold.
    #[test]
    fn random_passive_struts(t in tree(), tyre_damping in prop::sample::select(vec![0u32, 150])) {
        let extra = "";
        let src = quarter(&text(&t), extra)
            .replace("strut = strut\n}", &format!("strut = strut\n  tyre_damping = {tyre_damping} N*s/m\n}}"));
        let m = compile(&src);
        let q = &m.network("strut").unwrap().reduction.admittance.exact;
        prop_assert!(positive_real(q).positive_real, "{}", text(&t));
        let ss = &m.vehicle("q").unwrap().model;
        let verdict = stability(&m.vehicle("q").unwrap().exact_state_matrix());
        let p = poles(ss).unwrap();
        let scale = p.iter().map(|p| p.re.hypot(p.im)).fold(1.0, f64::max);
        let tol = 1e-7 * scale;
        prop_assert!(p.iter().all(|p| p.re < tol), "{}: {:?}", text(&t), p);
        let static_stiffness = q.den().s_valuation() > 0;
        if verdict.stability == Stability::Unstable {
            prop_assert!(!static_stiffness && verdict.zero_poles >= 2, "{}: {}", text(&t), verdict.cause);
        }
        // The eigenvalues, certified against the exact characteristic polynomial, put exactly
        // the exact analysis's count on the axis (a lightly damped mode at −1.6e-7 ± 30j is
        // near it, not on it).
        let certified = certified_poles(ss, &verdict).unwrap();
        let on_axis = certified.iter().filter(|p| p.re == 0.0).count();
        prop_assert_eq!(on_axis, verdict.zero_poles + verdict.axis_poles, "{}: {:?} vs {:?}", text(&t), certified, verdict);
        // And the verdict agrees with an independent one: eq. 7's denominator times D,
        // P(s) = Ms·s·(Mu s² + ct s + kt)·D + ((Ms + Mu) s² + ct s + kt)·N, derived by hand from
        // the two masses' equations, with one more factor s when the strut has no static
        // stiffness (D(0) ≠ 0: the body's height is then a free integrator), is strictly
        // Hurwitz exactly when the model is stable, and its power of s is the model's pole
        // count at 0.
        let z = |c: &[i64]| ZPoly::new(c.iter().map(|&x| BigInt::from(x)).collect());
        let ct = i64::from(tyre_damping);
        let wheel = z(&[0, 63]).mul(&z(&[70000, ct, 12]));
        let p = wheel.mul(q.den()).add(&z(&[70000, ct, 75]).mul(q.num()));
        let chi = if q.den().s_valuation() == 0 { p.mul(&z(&[0, 1])) } else { p };
        prop_assert_eq!(verdict.stability == Stability::Stable, chi.is_strictly_hurwitz(), "{}: {}", text(&t), verdict.cause);
        prop_assert_eq!(verdict.zero_poles, chi.s_valuation(), "{}", text(&t));
        if tyre_damping == 0 {
            check_eq7_eq8(&src);
        }
    }
}

/// The state-space matrices and the second-order form are the same model:
/// C (sI − A)⁻¹ B + D + s D₁ equals the direct solve, for every input and output.
#[test]
fn state_space_matrices_equal_the_second_order_model() {
    let half = "vehicle h = half_car {\n body_mass = 126 kg\n roll_inertia = 15.1 kg*m^2\n half_track = 0.6 m\n\
                unsprung_mass = 12 kg\n tyre_stiffness = 70000 N/m\n tyre_damping = 300 N*s/m\n strut_left = series\n strut_right = parallel\n}\n";
    for strut in ["base", "parallel", "series"] {
        let src = quarter(strut, "")
            .replace("strut = strut\n}", "strut = strut\n  tyre_damping = 250 N*s/m\n  motion_ratio = 0.8\n}")
            + half;
        let m = compile(&src);
        for name in ["q", "h"] {
            let ss = &m.vehicle(name).unwrap().model;
            let n = ss.a.nrows();
            for s in [Complex64::new(0.5, 3.0), Complex64::new(0.0, 40.0), Complex64::new(-1.0, 150.0)] {
                let mut sia = ss.a.map(|x| Complex64::new(-x, 0.0));
                for i in 0..n {
                    sia[(i, i)] += s;
                }
                let lu = sia.lu();
                for u in 0..ss.inputs.len() {
                    let b = ss.b.column(u).map(|x| Complex64::new(x, 0.0));
                    let x = lu.solve(&b).unwrap();
                    let direct = ss.dynamics.transfer(s, u).unwrap();
                    for (y, want) in direct.iter().enumerate() {
                        let h: Complex64 = (0..n).map(|j| x[j] * ss.c[(y, j)]).sum::<Complex64>()
                            + ss.d[(y, u)]
                            + s * ss.d_dot[(y, u)];
                        let (i, o) = (&ss.inputs[u], &ss.outputs[y]);
                        assert!(rel_err(h, *want) < 1e-8, "{name}/{strut} {i}→{o} at {s}: {h} vs {want}");
                    }
                }
            }
        }
    }
}

/// `src` with every tyre damping its vehicles' models take, at 200 N·s/m.
fn with_tyre_damping(src: &str) -> String {
    let mut damped = String::new();
    for line in src.lines() {
        damped.push_str(line);
        damped.push('\n');
        let words: Vec<&str> = line.split_whitespace().collect();
        if let ["vehicle", _, "=", keyword, "{"] = words[..]
            && let Some(model) = mechnet::VehicleModel::from_keyword(keyword)
        {
            for field in ["tyre_damping", "front_tyre_damping", "rear_tyre_damping"] {
                if model.description().field(field).is_some() {
                    damped.push_str(&format!("  {field} = 200 N*s/m\n"));
                }
            }
        }
    }
    damped
}

/// The same over every vehicle of the bundled files — every model (quarter, half, pitch and
/// full car, anti-roll bars and inerter struts among them) — with the tyre damping that
/// gives the models their input-rate feedthrough D₁, every input to every output.
#[test]
fn every_models_state_space_equals_its_second_order_model_on_every_channel() {
    let fsae = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/networks/fsae.mnet")).unwrap();
    let full = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/networks/fsae_full.mnet")).unwrap();
    let mut models = std::collections::BTreeSet::new();
    let mut channels = 0;
    for (file, src) in [("fsae.mnet", fsae), ("fsae_full.mnet", full)] {
        // Tyre damping on every vehicle that takes it: the road's rate then reaches outputs.
        let damped = with_tyre_damping(&src);
        for src in [src, damped] {
            let m = compile(&src);
            for v in m.vehicles() {
                models.insert(v.vehicle.model.keyword());
                let ss = &v.model;
                let n = ss.a.nrows();
                for s in [Complex64::new(0.5, 3.0), Complex64::new(0.0, 2.0 * std::f64::consts::PI * 30.0)] {
                    let mut sia = ss.a.map(|x| Complex64::new(-x, 0.0));
                    for i in 0..n {
                        sia[(i, i)] += s;
                    }
                    let lu = sia.lu();
                    let direct: Vec<Vec<Complex64>> =
                        (0..ss.inputs.len()).map(|u| ss.dynamics.transfer(s, u).unwrap()).collect();
                    for (u, direct_u) in direct.iter().enumerate() {
                        let x = lu.solve(&ss.b.column(u).map(|x| Complex64::new(x, 0.0))).unwrap();
                        for (y, want) in direct_u.iter().enumerate() {
                            let h: Complex64 = (0..n).map(|j| x[j] * ss.c[(y, j)]).sum::<Complex64>()
                                + ss.d[(y, u)]
                                + s * ss.d_dot[(y, u)];
                            // Relative to the gain, or, where the gain is zero (a heave input
                            // seen in roll), to the output's largest gain from any input.
                            let scale = direct.iter().map(|d| d[y].norm()).fold(0.0, f64::max);
                            let (i, o, name) = (&ss.inputs[u], &ss.outputs[y], &v.vehicle.name);
                            let close = (h - want).norm() <= 1e-8 * want.norm().max(1e-6 * scale);
                            assert!(close, "{file} {name} {i}→{o} at {s}: {h} vs {want}");
                            channels += 1;
                        }
                    }
                }
            }
        }
    }
    assert_eq!(models.len(), 4, "every model: {models:?}");
    assert!(channels > 1000, "{channels}");
}

/// The transfer functions as polynomials in s and the first strut's ζ = s·Q(s), found once
/// by probing with springs and interpolating (what the search's fast route composes), equal
/// the second-order model's dense solve on every channel of every bundled vehicle: quarter,
/// half, pitch and full cars, anti-roll bars, a second strut network that stays fixed, and
/// tyre damping's input-rate feedthrough.
#[test]
fn candidate_transfer_polynomials_equal_the_model_on_every_channel() {
    use mechnet::stages::vehicle::{Channel, candidate_transfer};
    let at = |p: &Vec<Vec<f64>>, s: Complex64, zeta: Complex64| -> Complex64 {
        p.iter().rev().fold(Complex64::new(0.0, 0.0), |acc, pk| {
            acc * zeta + pk.iter().rev().fold(Complex64::new(0.0, 0.0), |a, &c| a * s + c)
        })
    };
    let mut checked = 0;
    for file in ["fsae.mnet", "fsae_full.mnet", "search.mnet"] {
        let src = std::fs::read_to_string(format!("{}/networks/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        for src in [src.clone(), with_tyre_damping(&src)] {
            let m = compile(&src);
            for v in m.vehicles() {
                let ss = &v.model;
                let candidate = v.vehicle.struts[0];
                // Every output from the first road input, and every third from the last input (a
                // load). Each channel costs a characteristic polynomial per probe in exact
                // rationals, seconds for a full car in a debug build: there, the body's
                // accelerations and the last strut's force, the anti-roll bars' roll among them.
                let (outputs, load) = (ss.outputs.len(), ss.inputs.len() - 1);
                let channels: Vec<Channel> = if outputs > 12 {
                    [1, 3, 5, outputs - 1].iter().map(|&output| Channel { output, inputs: vec![0] }).collect()
                } else {
                    (0..outputs)
                        .map(|output| Channel { output, inputs: vec![0] })
                        .chain((0..outputs).step_by(3).map(|output| Channel { output, inputs: vec![load] }))
                        .collect()
                };
                let transfer = candidate_transfer(&v.vehicle, v.struts.as_slice(), candidate, &channels).unwrap();
                let q = &v.struts.iter().find(|s| s.network == candidate).unwrap().admittance;
                for s in [Complex64::new(0.5, 3.0), Complex64::new(-1.0, 2.0 * std::f64::consts::PI * 12.0)] {
                    let zeta = s * q.eval(s);
                    let den = at(transfer.denominator(), s, zeta);
                    let direct: Vec<Vec<Complex64>> =
                        (0..ss.inputs.len()).map(|u| ss.dynamics.transfer(s, u).unwrap()).collect();
                    for (c, channel) in channels.iter().enumerate() {
                        let (y, u) = (channel.output, channel.inputs[0]);
                        let h = at(transfer.numerator(c), s, zeta) / den;
                        let want = direct[u][y];
                        let scale = direct.iter().map(|d| d[y].norm()).fold(0.0, f64::max);
                        let close = (h - want).norm() <= 1e-9 * want.norm().max(1e-6 * scale);
                        assert!(
                            close,
                            "{file} {} {}→{} at {s}: {h} vs {want}",
                            v.vehicle.name, ss.inputs[u], ss.outputs[y]
                        );
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(checked, 400);
}

#[test]
fn struts_that_cannot_make_a_model_are_diagnosed() {
    let vehicle = |strut: &str| {
        format!(
            "network q = {strut}\nvehicle v = quarter_car {{\n sprung_mass = 63 kg\n unsprung_mass = 12 kg\n tyre_stiffness = 70 kN/m\n strut = q\n}}\n"
        )
    };
    // Grows like s²: the force would need the third derivative of the travel.
    let e = mechnet::compile(&vehicle("admittance(s^2)"), &Default::default()).unwrap_err();
    assert!(e[0].message.contains("grows faster than b·s"), "{}", e[0].message);
    // A negative inertance b = −Ms·Mu/(Ms + Mu) = −10.08 kg makes det(M + b·LLᵀ) = Ms·Mu + b(Ms + Mu) zero.
    let e = mechnet::compile(&vehicle("admittance(-10.08*s)"), &Default::default()).unwrap_err();
    assert!(e[0].message.contains("mass matrix is singular"), "{}", e[0].message);
    // A non-passive strut that does build: analysed, with an honest verdict.
    let m = compile(&vehicle("admittance(-1000)"));
    let r = stability(&m.vehicle("v").unwrap().exact_state_matrix());
    assert_eq!(r.stability, Stability::Unstable);
}

#[test]
fn each_model_builds_exactly_the_signals_its_description_names() {
    let read = |f: &str| std::fs::read_to_string(format!("{}/networks/{f}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let files = mechnet::Files::from([("kerb.csv".into(), read("kerb.csv"))]);
    let options = mechnet::CompileOptions { files, ..Default::default() };
    let modules: Vec<mechnet::Module> =
        ["fsae.mnet", "fsae_full.mnet"].iter().map(|f| mechnet::compile(&read(f), &options).unwrap()).collect();
    let mut seen = Vec::new();
    for v in modules.iter().flat_map(|m| m.vehicles()) {
        let d = v.vehicle.model.description();
        fn names(xs: &[String]) -> Vec<&str> {
            xs.iter().map(String::as_str).collect()
        }
        assert_eq!(names(&v.model.inputs), d.inputs.iter().map(|i| i.name).collect::<Vec<_>>(), "{}", d.keyword);
        assert_eq!(names(&v.model.outputs), d.outputs.iter().map(|o| o.name).collect::<Vec<_>>(), "{}", d.keyword);
        assert_eq!(&names(&v.model.states)[..d.coordinates.len()], d.coordinates, "{}", d.keyword);
        assert_eq!(v.vehicle.strut_positions().len(), d.struts.len());
        if !seen.contains(&v.vehicle.model) {
            seen.push(v.vehicle.model);
        }
    }
    assert_eq!(seen.len(), mechnet::VehicleModel::ALL.len(), "the bundled networks have a vehicle of every model");
}

/// A pitch car's transfer functions from `zr_front` and `zr_rear`, solved directly from its
/// equations (docs/models.md) at `s`, for struts of dynamic stiffness `zf`, `zr` (r²·s·Q):
/// body heave M s² z = −Zf δf − Zr δr, pitch I s² θ = −a Zf δf + b Zr δr, front wheel
/// mf s² zf = Zf δf − (ktf + ctf s)(zf − zr_front), rear likewise, with δf = z + aθ − zf and
/// δr = z − bθ − zr. Returns, per input, (z, θ, zf, zr).
#[allow(clippy::too_many_arguments)]
fn pitch_car_direct(
    s: Complex64,
    (m, i, a, b): (f64, f64, f64, f64),
    (mf, mr): (f64, f64),
    (ktf, ktr, ct): (f64, f64, f64),
    zf: Complex64,
    zr: Complex64,
) -> [nalgebra::DVector<Complex64>; 2] {
    let c = |x: f64| Complex64::new(x, 0.0);
    let (tf, tr) = (c(ktf) + s * ct, c(ktr) + s * ct);
    // Rows: heave, pitch, front wheel, rear wheel; columns z, θ, zf, zr.
    let k = nalgebra::DMatrix::from_row_slice(
        4,
        4,
        &[
            s * s * m + zf + zr,
            zf * a - zr * b,
            -zf,
            -zr,
            zf * a - zr * b,
            s * s * i + zf * a * a + zr * b * b,
            -zf * a,
            zr * b,
            -zf,
            -zf * a,
            s * s * mf + zf + tf,
            c(0.0),
            -zr,
            zr * b,
            c(0.0),
            s * s * mr + zr + tr,
        ],
    );
    let lu = k.lu();
    let front = nalgebra::DVector::from_vec(vec![c(0.0), c(0.0), tf, c(0.0)]);
    let rear = nalgebra::DVector::from_vec(vec![c(0.0), c(0.0), c(0.0), tr]);
    [lu.solve(&front).unwrap(), lu.solve(&rear).unwrap()]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// The pitch car's state space equals a direct solve of its dynamic-stiffness equations,
    /// assembled here from docs/models.md, for random passive struts (with internal states),
    /// geometry, motion ratios and tyre damping.
    #[test]
    fn pitch_car_matches_its_dynamic_stiffness_equations(
        front in tree(),
        rear in tree(),
        a in 0.4f64..1.6,
        b in 0.4f64..1.6,
        rf in 0.6f64..1.0,
        rr in 0.6f64..1.0,
        ct in prop::sample::select(vec![0.0, 300.0]),
    ) {
        let src = format!(
            "network front = {}\nnetwork rear = {}\nvehicle p = pitch_car {{\n  body_mass = 250 kg\n  pitch_inertia = 95 kg*m^2\n  \
             front_axle = {a} m\n  rear_axle = {b} m\n  front_unsprung_mass = 24 kg\n  rear_unsprung_mass = 26 kg\n  \
             front_tyre_stiffness = 140 kN/m\n  rear_tyre_stiffness = 150 kN/m\n  front_tyre_damping = {ct} N*s/m\n  \
             rear_tyre_damping = {ct} N*s/m\n  front_strut = front\n  rear_strut = rear\n  front_motion_ratio = {rf}\n  \
             rear_motion_ratio = {rr}\n}}\n",
            text(&front),
            text(&rear)
        );
        let m = compile(&src);
        let ss = &m.vehicle("p").unwrap().model;
        let q = |n: &str| m.network(n).unwrap().reduction.admittance.exact.clone();
        let (qf, qr) = (q("front"), q("rear"));
        let n = ss.a.nrows();
        let out = |name: &str| ss.outputs.iter().position(|o| o == name).unwrap();
        for w in [0.7, 6.0, 25.0, 90.0] {
            let s = Complex64::new(0.0, w);
            let (zf, zr) = (qf.eval(s) * s * rf * rf, qr.eval(s) * s * rr * rr);
            // A strut at its own resonance is rigid there: the reference has no value.
            if !(zf.is_finite() && zr.is_finite()) {
                continue;
            }
            let direct = pitch_car_direct(s, (250.0, 95.0, a, b), (24.0, 26.0), (140e3, 150e3, ct), zf, zr);
            let mut sia = ss.a.map(|x| Complex64::new(-x, 0.0));
            for i in 0..n {
                sia[(i, i)] += s;
            }
            let lu = sia.lu();
            for (u, x) in direct.iter().enumerate() {
                let xs = lu.solve(&ss.b.column(u).map(|x| Complex64::new(x, 0.0))).unwrap();
                let h = |y: usize| (0..n).map(|j| xs[j] * ss.c[(y, j)]).sum::<Complex64>() + ss.d[(y, u)] + s * ss.d_dot[(y, u)];
                let road = if u == 0 { Complex64::new(1.0, 0.0) } else { Complex64::new(0.0, 0.0) };
                let rear_road = Complex64::new(1.0, 0.0) - road;
                let want = [
                    ("z", x[0]),
                    ("pitch", x[1]),
                    ("zu_front", x[2]),
                    ("travel_front", x[0] + x[1] * a - x[2]),
                    ("travel_rear", x[0] - x[1] * b - x[3]),
                    ("tyre_front", x[2] - road),
                    ("tyre_rear", x[3] - rear_road),
                    ("z_acc", x[0] * s * s),
                    ("strut_force_front", zf * (x[2] - x[0] - x[1] * a)),
                ];
                for (name, value) in want {
                    let got = h(out(name));
                    // Relative to the response, or to the output's own scale for a unit road
                    // input (1 m of motion, ω² of acceleration, a tyre's stiffness of force)
                    // where the response itself is small (a strut that passes little there).
                    let scale = match name {
                        n if n.ends_with("_acc") => (w * w).max(1.0),
                        n if n.starts_with("strut_force") => 1.5e5,
                        _ => 1.0,
                    };
                    let err = (got - value).norm();
                    prop_assert!(rel_err(got, value) < 1e-9 || err < 1e-9 * scale,
                        "{} from {}: {got} vs {value} at {w} rad/s ({} / {})", name, ss.inputs[u], text(&front), text(&rear));
                }
            }
        }
    }
}

/// The generalized forces on a full car at displacement `x` = (z, pitch, roll, zu_fl, zu_fr,
/// zu_rl, zu_rr) and roads `zr`, written from the physics in docs/models.md: each corner's
/// strut pulls its body point towards its wheel by Z·travel, each tyre pushes its wheel by
/// kt·(road − wheel), and each anti-roll bar puts ∓(K/2)(δ_L − δ_R) on the left and right body
/// points of its axle and the opposite on the wheels.
#[allow(clippy::too_many_arguments)]
fn full_car_forces(
    x: &[Complex64],
    zr: &[Complex64],
    (a, b, tf, tr): (f64, f64, f64, f64),
    z: &[Complex64; 4],
    tyre: &[Complex64; 4],
    bars: (f64, f64),
) -> Vec<Complex64> {
    let c = |v: f64| Complex64::new(v, 0.0);
    // Corner positions: (longitudinal, lateral), fl fr rl rr.
    let at = [(a, -tf / 2.0), (a, tf / 2.0), (-b, -tr / 2.0), (-b, tr / 2.0)];
    let point = |k: usize| x[0] + x[1] * at[k].0 + x[2] * at[k].1;
    let travel: Vec<Complex64> = (0..4).map(|k| point(k) - x[3 + k]).collect();
    let mut on_point: Vec<Complex64> = (0..4).map(|k| -z[k] * travel[k]).collect();
    let mut on_wheel: Vec<Complex64> = (0..4).map(|k| z[k] * travel[k] + tyre[k] * (zr[k] - x[3 + k])).collect();
    for (l, r, k) in [(0, 1, bars.0), (2, 3, bars.1)] {
        let f = (travel[l] - travel[r]) * (k / 2.0);
        on_point[l] -= f;
        on_point[r] += f;
        on_wheel[l] += f;
        on_wheel[r] -= f;
    }
    let mut g = vec![c(0.0); 7];
    for k in 0..4 {
        g[0] += on_point[k];
        g[1] += on_point[k] * at[k].0;
        g[2] += on_point[k] * at[k].1;
    }
    g[3..].copy_from_slice(&on_wheel);
    g
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// The full car's state space equals a direct solve of its equations of motion, written
    /// here as forces at the body points and wheels (not as the code's mount vectors), for
    /// random passive struts, geometry, motion ratios and anti-roll bars.
    #[test]
    fn full_car_matches_its_equations_of_motion(
        front in tree(),
        rear in tree(),
        a in 0.5f64..1.2,
        b in 0.5f64..1.2,
        tf in 1.0f64..1.4,
        tr in 1.0f64..1.4,
        rf in 0.7f64..1.0,
        bars in prop::sample::select(vec![(0.0, 0.0), (12000.0, 8000.0)]),
    ) {
        let (m, ip, ir, mf, mr, ktf, ktr) = (230.0, 95.0, 28.0, 11.0, 12.0, 90e3, 95e3);
        let src = format!(
            "network front = {}\nnetwork rear = {}\nvehicle car = full_car {{\n  body_mass = {m} kg\n  pitch_inertia = {ip} kg*m^2\n  \
             roll_inertia = {ir} kg*m^2\n  front_axle = {a} m\n  rear_axle = {b} m\n  front_track = {tf} m\n  rear_track = {tr} m\n  \
             front_unsprung_mass = {mf} kg\n  rear_unsprung_mass = {mr} kg\n  front_tyre_stiffness = {ktf} N/m\n  \
             rear_tyre_stiffness = {ktr} N/m\n  front_strut = front\n  rear_strut = rear\n  front_motion_ratio = {rf}\n  \
             front_anti_roll = {} N/m\n  rear_anti_roll = {} N/m\n}}\n",
            text(&front),
            text(&rear),
            bars.0,
            bars.1
        );
        let module = compile(&src);
        let ss = &module.vehicle("car").unwrap().model;
        let q = |n: &str| module.network(n).unwrap().reduction.admittance.exact.clone();
        let (qf, qr) = (q("front"), q("rear"));
        let n = ss.a.nrows();
        let out = |name: &str| ss.outputs.iter().position(|o| o == name).unwrap();
        for w in [0.8, 7.0, 30.0] {
            let s = Complex64::new(0.0, w);
            let zf = qf.eval(s) * s * rf * rf;
            let zr_ = qr.eval(s) * s;
            // A strut with a pole at this frequency (an inerter and a spring in series at
            // their resonance) is rigid there: the dynamic-stiffness reference has no value.
            if !(zf.is_finite() && zr_.is_finite()) {
                continue;
            }
            let zc = [zf, zf, zr_, zr_];
            let tyre = [Complex64::new(ktf, 0.0), Complex64::new(ktf, 0.0), Complex64::new(ktr, 0.0), Complex64::new(ktr, 0.0)];
            let inertia = [m, ip, ir, mf, mf, mr, mr];
            // The dynamic-stiffness matrix, column by column: s² M e_j − forces(e_j, no road).
            let zero7 = vec![Complex64::new(0.0, 0.0); 7];
            let zero4 = [Complex64::new(0.0, 0.0); 4];
            let mut k = nalgebra::DMatrix::<Complex64>::zeros(7, 7);
            for j in 0..7 {
                let mut e = zero7.clone();
                e[j] = Complex64::new(1.0, 0.0);
                let g = full_car_forces(&e, &zero4, (a, b, tf, tr), &zc, &tyre, bars);
                for i in 0..7 {
                    k[(i, j)] = -g[i] + if i == j { s * s * inertia[i] } else { Complex64::new(0.0, 0.0) };
                }
            }
            let lu = k.lu();
            let mut sia = ss.a.map(|x| Complex64::new(-x, 0.0));
            for i in 0..n {
                sia[(i, i)] += s;
            }
            let ss_lu = sia.lu();
            for corner in [0usize, 3] {
                let mut road = zero4;
                road[corner] = Complex64::new(1.0, 0.0);
                let rhs = full_car_forces(&zero7, &road, (a, b, tf, tr), &zc, &tyre, bars);
                let x = lu.solve(&nalgebra::DVector::from_vec(rhs)).unwrap();
                let u = corner;
                let xs = ss_lu.solve(&ss.b.column(u).map(|x| Complex64::new(x, 0.0))).unwrap();
                let h = |y: usize| (0..n).map(|j| xs[j] * ss.c[(y, j)]).sum::<Complex64>() + ss.d[(y, u)] + s * ss.d_dot[(y, u)];
                let at = [(a, -tf / 2.0), (a, tf / 2.0), (-b, -tr / 2.0), (-b, tr / 2.0)];
                let mut want = vec![("z", x[0]), ("pitch", x[1]), ("roll", x[2])];
                for (i, c) in ["fl", "fr", "rl", "rr"].iter().enumerate() {
                    let travel = x[0] + x[1] * at[i].0 + x[2] * at[i].1 - x[3 + i];
                    want.push((Box::leak(format!("travel_{c}").into_boxed_str()), travel));
                    want.push((Box::leak(format!("tyre_{c}").into_boxed_str()), x[3 + i] - road[i]));
                }
                for (name, value) in want {
                    let got = h(out(name));
                    let err = (got - value).norm();
                    prop_assert!(rel_err(got, value) < 1e-9 || err < 1e-9,
                        "{} from {}: {got} vs {value} at {w} rad/s ({} / {}, bars {:?})", name, ss.inputs[u], text(&front), text(&rear), bars);
                }
            }
        }
    }
}

#[test]
fn full_car_anti_roll_bars_change_roll_only_and_corners_override_axles() {
    let read = |f: &str| std::fs::read_to_string(format!("{}/networks/{f}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let with = read("fsae_full.mnet");
    let without = with
        .replace("front_anti_roll     = 12 kN/m", "front_anti_roll     = 0 N/m")
        .replace("rear_anti_roll      = 8 kN/m", "rear_anti_roll      = 0 N/m");
    assert_ne!(with, without);
    let (a, b) = (compile(&with), compile(&without));
    let h = |m: &mechnet::Module, input: &str, output: &str, hz: f64| {
        let ss = &m.vehicle("fsae").unwrap().model;
        let r = frequency_response(ss, ss.input(input).unwrap(), ss.output(output).unwrap(), &[hz]);
        Complex64::from_polar(r.magnitude[0], r.phase_deg[0].to_radians())
    };
    for hz in [0.5, 2.0, 8.0] {
        // Both front wheels raised together (a symmetric input): no roll, and the bars do
        // nothing to heave or pitch.
        for m in [&a, &b] {
            let roll = h(m, "zr_fl", "roll", hz) + h(m, "zr_fr", "roll", hz);
            assert!(roll.norm() < 1e-9, "{roll}");
        }
        for out in ["z", "pitch"] {
            let (x, y) =
                (h(&a, "zr_fl", out, hz) + h(&a, "zr_fr", out, hz), h(&b, "zr_fl", out, hz) + h(&b, "zr_fr", out, hz));
            assert!(rel_err(x, y) < 1e-9, "{out} at {hz} Hz: {x} vs {y}");
        }
        // One wheel raised: the bars stiffen roll, so the body rolls less at low frequency.
        if hz < 1.0 {
            assert!(h(&a, "zr_fl", "roll", hz).norm() > 0.0);
            assert!(h(&a, "zr_fl", "travel_fl", hz).norm() < h(&b, "zr_fl", "travel_fl", hz).norm());
        }
    }
    // A corner's strut overrides its axle's.
    let with_corner = with.replace("override one corner\n", "override one corner\n  strut_fl            = parallel\n");
    assert_ne!(with_corner, with);
    let corner = compile(&with_corner);
    let v = &corner.vehicle("fsae").unwrap().vehicle;
    let id = |name: &str| corner.network_id(name).unwrap();
    assert_eq!(v.struts, [id("parallel"), id("base"), id("base"), id("base")]);
}

/// A full car with the given axle stiffnesses, struts pure springs.
fn spring_full_car(a: f64, b: f64, (kf, kr): (f64, f64), (ktf, ktr): (f64, f64), (bf, br): (f64, f64)) -> String {
    format!(
        "network sf = spring({kf} N/m) | damper(1000 N*s/m)\nnetwork sr = spring({kr} N/m) | damper(1000 N*s/m)\n\
         vehicle car = full_car {{\n  body_mass = 230 kg\n  pitch_inertia = 95 kg*m^2\n  roll_inertia = 28 kg*m^2\n  \
         front_axle = {a} m\n  rear_axle = {b} m\n  front_track = 1.2 m\n  rear_track = 1.1 m\n  front_unsprung_mass = 11 kg\n  \
         rear_unsprung_mass = 12 kg\n  front_tyre_stiffness = {ktf} N/m\n  rear_tyre_stiffness = {ktr} N/m\n  \
         front_strut = sf\n  rear_strut = sr\n  front_motion_ratio = 0.9\n  rear_motion_ratio = 0.9\n  \
         front_anti_roll = {bf} N/m\n  rear_anti_roll = {br} N/m\n}}\n"
    )
}

#[test]
fn full_car_heave_and_pitch_decouple_statically_and_the_bars_add_roll_stiffness() {
    // a·k_f = b·k_r with tyres in the same ratio: each axle's stiffness at the body is in
    // that ratio too, so a heave force pitches nothing and a pitch moment heaves nothing.
    let (a, b) = (0.8, 1.2);
    let m = compile(&spring_full_car(a, b, (30e3, 20e3), (150e3, 100e3), (0.0, 0.0)));
    let ss = &m.vehicle("car").unwrap().model;
    let gain =
        |u: &str, y: &str| mechnet::stages::eval::static_gain(ss, ss.input(u).unwrap(), ss.output(y).unwrap()).unwrap();
    assert!(gain("fs", "pitch").abs() < 1e-12 * gain("fs", "z").abs(), "{}", gain("fs", "pitch"));
    assert!(gain("mp", "z").abs() < 1e-12 * gain("mp", "pitch").abs(), "{}", gain("mp", "z"));
    // Out of that ratio they couple.
    let m = compile(&spring_full_car(a, b, (20e3, 30e3), (150e3, 100e3), (0.0, 0.0)));
    let ss = &m.vehicle("car").unwrap().model;
    let coupled = mechnet::stages::eval::static_gain(ss, ss.input("fs").unwrap(), ss.output("pitch").unwrap()).unwrap();
    assert!(coupled.abs() > 1e-6, "{coupled}");
    // Static roll stiffness with (nearly) rigid tyres: Σ over the axles of 2·(t/2)²·(r²·k + K).
    let roll_stiffness = |bars: (f64, f64)| {
        let m = compile(&spring_full_car(a, b, (30e3, 20e3), (1e9, 1e9), bars));
        let ss = &m.vehicle("car").unwrap().model;
        1.0 / mechnet::stages::eval::static_gain(ss, ss.input("ms").unwrap(), ss.output("roll").unwrap()).unwrap()
    };
    let expect =
        |(bf, br): (f64, f64)| 2.0 * 0.6f64.powi(2) * (0.81 * 30e3 + bf) + 2.0 * 0.55f64.powi(2) * (0.81 * 20e3 + br);
    for bars in [(0.0, 0.0), (12e3, 8e3)] {
        let (got, want) = (roll_stiffness(bars), expect(bars));
        assert!((got - want).abs() < 1e-4 * want, "{bars:?}: {got} vs {want} N*m/rad");
    }
}

/// A full car with spring ∥ damper struts and anti-roll bars (its source), and its M, C and K
/// assembled here from the force equations (`full_car_forces`, with Z = k for K and Z = c for
/// C): the model is M ẍ + C ẋ + K x = 0.
fn full_car_second_order() -> (String, [nalgebra::DMatrix<f64>; 3]) {
    let (a, b, tf, tr) = (0.84, 0.71, 1.22, 1.18);
    let src = spring_full_car(a, b, (24e3, 22e3), (90e3, 95e3), (12e3, 8e3))
        .replace("front_track = 1.2 m", "front_track = 1.22 m")
        .replace("rear_track = 1.1 m", "rear_track = 1.18 m");
    let r2 = 0.81;
    let assemble = |z: [f64; 4], tyre: [f64; 4], bars: (f64, f64)| {
        let c = |x: f64| Complex64::new(x, 0.0);
        let (z, tyre) = (z.map(c), tyre.map(c));
        let mut k = nalgebra::DMatrix::<f64>::zeros(7, 7);
        for j in 0..7 {
            let mut e = vec![c(0.0); 7];
            e[j] = c(1.0);
            let g = full_car_forces(&e, &[c(0.0); 4], (a, b, tf, tr), &z, &tyre, bars);
            for i in 0..7 {
                k[(i, j)] = -g[i].re;
            }
        }
        k
    };
    let stiffness = assemble([24e3 * r2, 24e3 * r2, 22e3 * r2, 22e3 * r2], [90e3, 90e3, 95e3, 95e3], (12e3, 8e3));
    let damping = assemble([1000.0 * r2; 4], [0.0; 4], (0.0, 0.0));
    let mass =
        nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![230.0, 95.0, 28.0, 11.0, 11.0, 12.0, 12.0]));
    (src, [mass, damping, stiffness])
}

#[test]
fn full_car_poles_equal_the_eigenvalues_of_its_second_order_system() {
    let (src, [mass, damping, stiffness]) = full_car_second_order();
    let m = compile(&src);
    let ss = &m.vehicle("car").unwrap().model;
    let minv = mass.try_inverse().unwrap();
    let mut companion = nalgebra::DMatrix::<f64>::zeros(14, 14);
    companion.view_mut((0, 7), (7, 7)).copy_from(&nalgebra::DMatrix::identity(7, 7));
    companion.view_mut((7, 0), (7, 7)).copy_from(&(-&minv * &stiffness));
    companion.view_mut((7, 7), (7, 7)).copy_from(&(-&minv * &damping));
    let want: Vec<Complex64> = companion.complex_eigenvalues().iter().copied().collect();
    let got = poles(ss).unwrap();
    assert_eq!(got.len(), 14);
    for p in &got {
        let p = Complex64::new(p.re, p.im);
        let nearest = want.iter().map(|w| (w - p).norm()).fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-8 * p.norm().max(1.0), "pole {p} has no eigenvalue near it: {want:?}");
    }
}

#[test]
fn an_anti_roll_bar_may_be_given_as_a_roll_stiffness() {
    let read = |f: &str| std::fs::read_to_string(format!("{}/networks/{f}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let src = read("fsae_full.mnet");
    // 12 kN/m at the wheels of a 1.22 m track is a roll stiffness of 12000·1.22²/2 N·m/rad.
    let as_roll = src.replacen("front_anti_roll     = 12 kN/m", "front_anti_roll     = 8930.4 N*m/rad", 1);
    assert_ne!(as_roll, src);
    let (a, b) = (compile(&src), compile(&as_roll));
    let rate = |m: &mechnet::Module| m.vehicle("fsae").unwrap().vehicle.quantity("front_anti_roll").clone();
    assert_eq!(rate(&a), rate(&b));
    assert_eq!(rate(&b), mechnet::stages::algebra::BigRational::from_integer(12000.into()));
    // Any other dimension is refused.
    let wrong = src.replacen("front_anti_roll     = 12 kN/m", "front_anti_roll     = 12 kg", 1);
    let d = mechnet::compile(&wrong, &mechnet::CompileOptions::default()).unwrap_err();
    assert!(d.iter().any(|d| d.code == mechnet::Code::WrongDimension), "{d:?}");
}

#[test]
fn an_anti_roll_bar_may_be_a_network() {
    let read = |f: &str| std::fs::read_to_string(format!("{}/networks/{f}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let src = read("fsae_full.mnet");
    // A spring of 12 kN/m as the bar has the dynamic stiffness s·Q(s) = 12 kN/m: the same car.
    let as_network = src.replacen("front_anti_roll     = 12 kN/m", "front_anti_roll     = bar", 1)
        + "network bar = spring(12 kN/m)\nnetwork inerter_bar = spring(12 kN/m) | inerter(5 kg)\n";
    let with_inerter = as_network.replacen("front_anti_roll     = bar", "front_anti_roll     = inerter_bar", 1);
    let (a, b, c) = (compile(&src), compile(&as_network), compile(&with_inerter));
    assert_eq!(b.vehicle("fsae").unwrap().vehicle.devices.get("front_anti_roll").copied(), b.network_id("bar"));
    let roll = |m: &mechnet::Module, hz: f64| {
        let ss = &m.vehicle("fsae").unwrap().model;
        frequency_response(ss, ss.input("zr_fl").unwrap(), ss.output("roll").unwrap(), &[hz]).magnitude[0]
    };
    for hz in [0.5, 3.0, 12.0] {
        assert!((roll(&a, hz) - roll(&b, hz)).abs() < 1e-9 * roll(&a, hz), "{hz} Hz");
    }
    // An inerter in the bar: the same statically, different dynamically.
    assert!((roll(&c, 0.01) - roll(&a, 0.01)).abs() < 1e-3 * roll(&a, 0.01));
    assert!((roll(&c, 12.0) - roll(&a, 12.0)).abs() > 1e-3 * roll(&a, 12.0));
    // The inerter adds states only through the bar's network (a spring ∥ inerter has none).
    assert_eq!(c.vehicle("fsae").unwrap().model.a.nrows(), a.vehicle("fsae").unwrap().model.a.nrows());
}

#[test]
fn a_pitch_car_of_dynamic_index_one_splits_into_two_quarter_cars() {
    // With I = M·a·b the body's mass is M·b/(a+b) at the front axle point and M·a/(a+b) at the
    // rear one, with no coupling between them (the classical result): the front axle is a
    // quarter car of that sprung mass, and the front road does not reach the rear axle.
    let (m, a, b) = (230.0, 0.84, 0.71);
    let pitch = format!(
        "network axle = spring(48 kN/m) | damper(2400 N*s/m)\nnetwork other = spring(30 kN/m) | damper(900 N*s/m) | inerter(20 kg)\n\
         vehicle p = pitch_car {{\n  body_mass = {m} kg\n  pitch_inertia = {} kg*m^2\n  front_axle = {a} m\n  rear_axle = {b} m\n  \
         front_unsprung_mass = 22 kg\n  rear_unsprung_mass = 24 kg\n  front_tyre_stiffness = 140 kN/m\n  rear_tyre_stiffness = 150 kN/m\n  \
         front_strut = axle\n  rear_strut = other\n}}\n\
         vehicle q = quarter_car {{\n  sprung_mass = {} kg\n  unsprung_mass = 22 kg\n  tyre_stiffness = 140 kN/m\n  strut = axle\n}}\n",
        m * a * b,
        m * b / (a + b)
    );
    let module = compile(&pitch);
    let (p, q) = (&module.vehicle("p").unwrap().model, &module.vehicle("q").unwrap().model);
    let h = |ss: &mechnet::StateSpace, u: &str, y: &str, hz: f64| {
        let r = frequency_response(ss, ss.input(u).unwrap(), ss.output(y).unwrap(), &[hz]);
        Complex64::from_polar(r.magnitude[0], r.phase_deg[0].to_radians())
    };
    for hz in [0.3, 1.5, 4.0, 12.0, 30.0] {
        for (pitch_out, quarter_out) in [("travel_front", "travel"), ("tyre_front", "tyre"), ("zu_front", "zu")] {
            let (x, y) = (h(p, "zr_front", pitch_out, hz), h(q, "zr", quarter_out, hz));
            assert!(rel_err(x, y) < 1e-9, "{pitch_out} at {hz} Hz: {x} vs {y}");
        }
        let rear = h(p, "zr_front", "travel_rear", hz);
        assert!(rear.norm() < 1e-9, "the front road reaches the rear axle: {rear} at {hz} Hz");
    }
}

#[test]
fn a_full_car_of_dynamic_index_one_splits_in_heave_but_not_in_roll() {
    // With I_p = M·a·b the body is two masses, M·b/(a+b) over the front axle and M·a/(a+b)
    // over the rear, in heave and pitch: under a front heave input (both front wheels alike)
    // the front axle is the roll-plane half car of that mass, and the rear axle does not move.
    // Roll does not split: the body has one roll angle, which both axles resist, so a front
    // roll input reaches the rear axle (docs/models.md).
    let (m, a, b) = (230.0, 0.84, 0.71);
    let src = format!(
        "network s = spring(30 kN/m) | damper(1500 N*s/m) | inerter(15 kg)\n\
         vehicle f = full_car {{\n  body_mass = {m} kg\n  pitch_inertia = {} kg*m^2\n  roll_inertia = 28 kg*m^2\n  \
         front_axle = {a} m\n  rear_axle = {b} m\n  front_track = 1.22 m\n  rear_track = 1.22 m\n  \
         front_unsprung_mass = 11 kg\n  rear_unsprung_mass = 11 kg\n  tyre_stiffness = 90 kN/m\n  \
         front_strut = s\n  rear_strut = s\n}}\n\
         vehicle h = half_car {{\n  body_mass = {} kg\n  roll_inertia = 14 kg*m^2\n  half_track = 0.61 m\n  \
         unsprung_mass = 11 kg\n  tyre_stiffness = 90 kN/m\n  strut = s\n}}\n",
        m * a * b,
        m * b / (a + b)
    );
    let module = compile(&src);
    let (f, h) = (&module.vehicle("f").unwrap().model, &module.vehicle("h").unwrap().model);
    let sum = |ss: &mechnet::StateSpace, inputs: &[(&str, f64)], y: &str, hz: f64| {
        inputs
            .iter()
            .map(|(u, w)| {
                let r = frequency_response(ss, ss.input(u).unwrap(), ss.output(y).unwrap(), &[hz]);
                Complex64::from_polar(w * r.magnitude[0], r.phase_deg[0].to_radians())
            })
            .sum::<Complex64>()
    };
    let front_heave = [("zr_fl", 1.0), ("zr_fr", 1.0)];
    let half_heave = [("zr_left", 1.0), ("zr_right", 1.0)];
    for hz in [0.3, 1.5, 4.0, 12.0, 30.0] {
        for (full, half) in
            [("travel_fl", "travel_left"), ("tyre_fr", "tyre_right"), ("strut_force_fl", "strut_force_left")]
        {
            let (x, y) = (sum(f, &front_heave, full, hz), sum(h, &half_heave, half, hz));
            assert!(rel_err(x, y) < 1e-9, "{full} at {hz} Hz: {x} vs {y}");
        }
        let rear = sum(f, &front_heave, "travel_rl", hz);
        assert!(rear.norm() < 1e-9, "a front heave input reaches the rear axle: {rear} at {hz} Hz");
        let rolled = sum(f, &[("zr_fl", -1.0), ("zr_fr", 1.0)], "travel_rl", hz);
        assert!(rolled.norm() > 1e-3, "a front roll input does not reach the rear axle: {rolled} at {hz} Hz");
    }
}

/// The modes of the second-order system M ẍ + C ẋ + K x = 0 found here: each eigenvalue λ
/// (Im λ > 0) of its companion matrix, the eigenvector's displacement part x (the null vector
/// of the companion matrix less λ, by SVD), and the kinetic energy of each named motion
/// (a coordinate, or the sum or difference of an axle's two wheels) as |wᵀ M x|² / wᵀ M w,
/// shares of their total. Named as docs/models.md says: the motion holding more than half,
/// else the two largest joined by `+`. Returns (name, Hz, ζ), lowest frequency first.
fn modes_of_second_order(
    mass: &nalgebra::DMatrix<f64>,
    damping: &nalgebra::DMatrix<f64>,
    stiffness: &nalgebra::DMatrix<f64>,
    motions: &[(&str, &[(usize, f64)])],
) -> Vec<(String, f64, f64)> {
    let n = mass.nrows();
    let minv = mass.clone().try_inverse().unwrap();
    let mut companion = nalgebra::DMatrix::<f64>::zeros(2 * n, 2 * n);
    companion.view_mut((0, n), (n, n)).copy_from(&nalgebra::DMatrix::identity(n, n));
    companion.view_mut((n, 0), (n, n)).copy_from(&(-&minv * stiffness));
    companion.view_mut((n, n), (n, n)).copy_from(&(-&minv * damping));
    let mut out = Vec::new();
    for lambda in companion.complex_eigenvalues().iter().filter(|l| l.im > 0.0) {
        let shifted = companion.map(|a| Complex64::new(a, 0.0))
            - nalgebra::DMatrix::<Complex64>::identity(2 * n, 2 * n) * *lambda;
        let svd = shifted.svd(false, true);
        let v_t = svd.v_t.unwrap();
        let k = (0..2 * n).min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j])).unwrap();
        let x: Vec<Complex64> = (0..n).map(|i| v_t[(k, i)].conj()).collect();
        let mut energy: Vec<(&str, f64)> = motions
            .iter()
            .map(|(name, w)| {
                let projection: Complex64 = w.iter().map(|&(i, wi)| x[i] * (wi * mass[(i, i)])).sum();
                let norm: f64 = w.iter().map(|&(i, wi)| wi * wi * mass[(i, i)]).sum();
                (*name, projection.norm_sqr() / norm)
            })
            .collect();
        let total: f64 = energy.iter().map(|e| e.1).sum();
        energy.sort_by(|a, b| b.1.total_cmp(&a.1));
        let name =
            if energy[0].1 / total > 0.5 { energy[0].0.to_owned() } else { format!("{}+{}", energy[0].0, energy[1].0) };
        out.push((name, lambda.norm() / PI2, -lambda.re / lambda.norm()));
    }
    out.sort_by(|a, b| a.1.total_cmp(&b.1));
    out
}

fn assert_modes_equal(got: &mechnet::modes::Modes, want: &[(String, f64, f64)]) {
    assert!(got.non_oscillating.is_empty(), "{:?}", got.non_oscillating);
    assert_eq!(got.oscillating.len(), want.len(), "{got:?}");
    for (m, (name, hz, zeta)) in got.oscillating.iter().zip(want) {
        assert_eq!(&m.name, name, "{got:?} against {want:?}");
        assert!((m.hz - hz).abs() <= 1e-9 * hz, "{} Hz against {hz}", m.hz);
        assert!((m.damping_ratio - zeta).abs() <= 1e-9, "ζ {} against {zeta}", m.damping_ratio);
        let total: f64 = m.energy.iter().map(|e| e.share).sum();
        assert!((total - 1.0).abs() < 1e-12, "{total}");
    }
}

#[test]
fn the_quarter_cars_modes_are_named_by_their_kinetic_energy() {
    // M = diag(Ms, Mu); the strut k ∥ c between body and wheel, the tyre kt under the wheel.
    let (ms, mu, k, c, kt) = (63.0, 12.0, 24e3, 1200.0, 70e3);
    let m = compile(&quarter("spring(24 kN/m) | damper(1200 N*s/m)", ""));
    let v = m.vehicle("q").unwrap();
    let mass = nalgebra::DMatrix::from_row_slice(2, 2, &[ms, 0.0, 0.0, mu]);
    let damping = nalgebra::DMatrix::from_row_slice(2, 2, &[c, -c, -c, c]);
    let stiffness = nalgebra::DMatrix::from_row_slice(2, 2, &[k, -k, -k, k + kt]);
    let want = modes_of_second_order(&mass, &damping, &stiffness, &[("body", &[(0, 1.0)]), ("wheel_hop", &[(1, 1.0)])]);
    assert_eq!(want.iter().map(|w| w.0.as_str()).collect::<Vec<_>>(), ["body", "wheel_hop"]);
    assert_modes_equal(&mechnet::modes::modes(v).unwrap(), &want);
}

#[test]
fn the_full_cars_modes_are_named_by_their_kinetic_energy() {
    let (src, [mass, damping, stiffness]) = full_car_second_order();
    let m = compile(&src);
    let v = m.vehicle("car").unwrap();
    let motions: [(&str, &[(usize, f64)]); 7] = [
        ("heave", &[(0, 1.0)]),
        ("pitch", &[(1, 1.0)]),
        ("roll", &[(2, 1.0)]),
        ("front_hop", &[(3, 1.0), (4, 1.0)]),
        ("front_tramp", &[(3, 1.0), (4, -1.0)]),
        ("rear_hop", &[(5, 1.0), (6, 1.0)]),
        ("rear_tramp", &[(5, 1.0), (6, -1.0)]),
    ];
    let want = modes_of_second_order(&mass, &damping, &stiffness, &motions);
    // The body's three motions come first, each dominated by its own coordinate.
    assert_eq!(want.iter().take(3).map(|w| w.0.as_str()).collect::<Vec<_>>(), ["heave", "pitch", "roll"]);
    assert_modes_equal(&mechnet::modes::modes(v).unwrap(), &want);
    // The same figures as a check's measures: the mode in which the named shape holds most.
    let check = format!(
        "check modes {{\n  natural_frequency(car, heave) == {} Hz ± 1e-7 %\n  damping_ratio(car, roll) == {} ± 1e-7 %\n  \
         natural_frequency(car, pitch) == {} Hz ± 1e-7 %\n}}\n",
        want[0].1, want[2].2, want[1].1
    );
    let m = compile(&format!("{src}{check}"));
    let report = m.check();
    assert!(report[0].passed, "{:?}", report[0].assertions);
    // A mode the model does not have is refused, with the ones it has.
    let bad = format!("{src}check bad {{\n  damping_ratio(car, bounce) > 0.2\n}}\n");
    let Err(wrong) = mechnet::compile(&bad, &Default::default()) else {
        panic!("a full car has no bounce mode");
    };
    assert!(wrong[0].message.contains("no mode `bounce`"), "{wrong:?}");
    assert!(wrong[0].help.as_deref().is_some_and(|h| h.contains("front_tramp")), "{wrong:?}");
}

#[test]
fn the_half_cars_modes_are_named_by_their_kinetic_energy() {
    // Body points z ∓ a·roll over the left and right wheels; each strut k ∥ c pulls its body
    // point towards its wheel (docs/models.md), each tyre kt holds its wheel.
    let (mb, ir, a, mu, k, c, kt) = (460.0, 75.0, 0.6, 12.0, 24e3, 1200.0, 70e3);
    let src = "network s = spring(24 kN/m) | damper(1200 N*s/m)\nvehicle h = half_car {\n  body_mass = 460 kg\n  \
               roll_inertia = 75 kg*m^2\n  half_track = 0.6 m\n  unsprung_mass = 12 kg\n  tyre_stiffness = 70 kN/m\n  strut = s\n}\n";
    let m = compile(src);
    let forces = |x: &[f64], z: f64, tyre: f64| {
        let (left, right) = (x[2] - (x[0] - a * x[1]), x[3] - (x[0] + a * x[1]));
        let (fl, fr) = (z * left, z * right);
        [fl + fr, a * fr - a * fl, -tyre * x[2] - fl, -tyre * x[3] - fr]
    };
    let matrix = |z: f64, tyre: f64| {
        nalgebra::DMatrix::from_fn(4, 4, |i, j| {
            let mut e = [0.0; 4];
            e[j] = 1.0;
            -forces(&e, z, tyre)[i]
        })
    };
    let mass = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![mb, ir, mu, mu]));
    let motions: [(&str, &[(usize, f64)]); 4] = [
        ("heave", &[(0, 1.0)]),
        ("roll", &[(1, 1.0)]),
        ("hop", &[(2, 1.0), (3, 1.0)]),
        ("tramp", &[(2, 1.0), (3, -1.0)]),
    ];
    let want = modes_of_second_order(&mass, &matrix(c, 0.0), &matrix(k, kt), &motions);
    let names: Vec<&str> = want.iter().map(|w| w.0.as_str()).collect();
    assert!(names.contains(&"heave") && names.contains(&"roll") && names.contains(&"hop"), "{names:?}");
    assert_modes_equal(&mechnet::modes::modes(m.vehicle("h").unwrap()).unwrap(), &want);
}

#[test]
fn a_state_that_is_not_a_velocity_is_not_named_one() {
    // The state's second half is ẋ − M⁻¹E₁u; tyre damping makes E₁ ≠ 0 at the wheel, and an
    // inerter couples the masses, so M⁻¹E₁ reaches the body too.
    let states = |strut: &str, damped: bool| {
        let src = quarter(strut, "");
        let src = if damped { with_tyre_damping(&src) } else { src };
        compile(&src).vehicle("q").unwrap().model.states[..4].to_vec()
    };
    assert_eq!(states("base", false), ["zs", "zu", "zs_dot", "zu_dot"]);
    assert_eq!(states("parallel", false), ["zs", "zu", "zs_dot", "zu_dot"]);
    assert_eq!(states("base", true), ["zs", "zu", "zs_dot", "zu_dot_shifted"]);
    assert_eq!(states("parallel", true), ["zs", "zu", "zs_dot_shifted", "zu_dot_shifted"]);
    // What the name says: with tyre damping ct the wheel's state is żu − (ct/mu)·zr, so
    // żu = state + (ct/mu)·zr: the zu row of B holds ct/mu (200 / 12), the zs row 0.
    let m = compile(&with_tyre_damping(&quarter("base", "")));
    let ss = &m.vehicle("q").unwrap().model;
    let zr = ss.input("zr").unwrap();
    assert!((ss.b[(1, zr)] - 200.0 / 12.0).abs() < 1e-12, "{}", ss.b[(1, zr)]);
    assert_eq!(ss.b[(0, zr)], 0.0);
}

#[test]
fn the_pitch_cars_modes_are_named_by_their_kinetic_energy() {
    // Body points z + a·pitch (front) and z − b·pitch (rear); each axle's strut k ∥ c pulls
    // its body point towards its wheel (docs/models.md), each tyre holds its wheel.
    let (mb, ip, a, b, mf, mr) = (230.0, 95.0, 0.84, 0.71, 22.0, 24.0);
    let ((kf, cf), (kr, cr), (ktf, ktr)) = ((48e3, 2400.0), (44e3, 2400.0), (180e3, 190e3));
    let src = "network f = spring(48 kN/m) | damper(2400 N*s/m)\nnetwork r = spring(44 kN/m) | damper(2400 N*s/m)\n\
               vehicle p = pitch_car {\n  body_mass = 230 kg\n  pitch_inertia = 95 kg*m^2\n  front_axle = 0.84 m\n  \
               rear_axle = 0.71 m\n  front_unsprung_mass = 22 kg\n  rear_unsprung_mass = 24 kg\n  \
               front_tyre_stiffness = 180 kN/m\n  rear_tyre_stiffness = 190 kN/m\n  front_strut = f\n  rear_strut = r\n}\n";
    let m = compile(src);
    let forces = |x: &[f64], (zf, zr): (f64, f64), (tf, tr): (f64, f64)| {
        let (front, rear) = (x[2] - (x[0] + a * x[1]), x[3] - (x[0] - b * x[1]));
        let (ff, fr) = (zf * front, zr * rear);
        [ff + fr, a * ff - b * fr, -tf * x[2] - ff, -tr * x[3] - fr]
    };
    let matrix = |z: (f64, f64), tyre: (f64, f64)| {
        nalgebra::DMatrix::from_fn(4, 4, |i, j| {
            let mut e = [0.0; 4];
            e[j] = 1.0;
            -forces(&e, z, tyre)[i]
        })
    };
    let mass = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![mb, ip, mf, mr]));
    let motions: [(&str, &[(usize, f64)]); 4] =
        [("bounce", &[(0, 1.0)]), ("pitch", &[(1, 1.0)]), ("front_hop", &[(2, 1.0)]), ("rear_hop", &[(3, 1.0)])];
    let want = modes_of_second_order(&mass, &matrix((cf, cr), (0.0, 0.0)), &matrix((kf, kr), (ktf, ktr)), &motions);
    let mut names: Vec<&str> = want.iter().map(|w| w.0.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["bounce", "front_hop", "pitch", "rear_hop"], "{want:?}");
    assert_modes_equal(&mechnet::modes::modes(m.vehicle("p").unwrap()).unwrap(), &want);
}
