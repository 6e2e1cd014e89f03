//! Every kind of error, rendered as the command line shows it (snapshots in tests/snapshots),
//! and the limits that keep malformed input from hanging or crashing.

use std::path::Path;

use mechnet::{Code, CompileOptions, compile, render_diagnostics};

fn errors_of(src: &str) -> Vec<mechnet::Diagnostic> {
    compile(src, &CompileOptions::default()).err().unwrap_or_default()
}

#[test]
fn each_error_kind_renders_with_location_caret_and_help() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/in/err");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= 20);
    for path in files {
        let name = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let src = std::fs::read_to_string(&path).unwrap();
        let diags = errors_of(&src);
        assert!(!diags.is_empty(), "{name} compiled without error");
        let shown = format!("tests/in/err/{name}.mnet");
        let text = render_diagnostics(&diags, &shown, &src);
        for d in &diags {
            assert!(d.help.is_some(), "{name}: `{}` says what is wrong but not what to do", d.message);
            if !d.labels.is_empty() {
                assert!(text.contains(&format!("{shown}:")), "{name}: no file:line:col");
            }
        }
        insta::with_settings!({ snapshot_path => "snapshots", prepend_module_to_snapshot => false }, {
            insta::assert_snapshot!(name, text);
        });
    }
}

/// Each malformed positive-real search block is refused, located, on its own.
#[test]
fn positive_real_searches_are_checked_block_by_block() {
    let src =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/in/err/positive_real_search.mnet"))
            .unwrap();
    let codes: Vec<Code> = errors_of(&src).iter().map(|d| d.code).collect();
    use Code::{BadValue, MissingField, UndefinedName};
    assert_eq!(
        codes,
        [
            BadValue,
            BadValue,
            BadValue,
            BadValue,
            MissingField,
            BadValue,
            MissingField,
            UndefinedName,
            UndefinedName,
            BadValue,
            BadValue,
            BadValue,
            BadValue
        ]
    );
}

#[test]
fn several_errors_in_one_file_are_all_reported() {
    let src = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/in/err/several.mnet")).unwrap();
    let codes: Vec<Code> = errors_of(&src).iter().map(|d| d.code).collect();
    assert_eq!(codes, [Code::Syntax, Code::Syntax, Code::Syntax, Code::UndefinedName]);
}

#[test]
fn nesting_of_256_levels_compiles_and_10000_is_refused() {
    let nested = |n: usize| format!("param k = 24 kN/m\nnetwork n = {}spring(k){}\n", "(\n".repeat(n), "\n)".repeat(n));
    for depth in [256, 512] {
        let m = compile(&nested(depth), &CompileOptions::default()).unwrap();
        assert_eq!(m.networks()[0].network.element_count(), 1);
    }
    let deep = "param k = 24 kN/m\nnetwork n = ".to_owned()
        + &"parallel(\n".repeat(10_000)
        + "spring(k)"
        + &")".repeat(10_000);
    let d = errors_of(&deep);
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].code, Code::Limit);
}

#[test]
fn huge_inputs_are_refused_quickly() {
    let line = "#".repeat(100 * 1024 * 1024);
    let d = errors_of(&line);
    assert_eq!(d[0].code, Code::Limit);
    let long_line = format!("network n = {}", "spring(1) | ".repeat(1000));
    assert_eq!(errors_of(&long_line)[0].code, Code::Limit);
}

#[test]
fn exponential_expansion_hits_the_element_limit() {
    // n_i = n_(i-1) | n_(i-1) doubles the element count each line: 2^40 elements.
    let mut src = String::from("network n0 = spring(1)\n");
    for i in 1..=40 {
        src.push_str(&format!("network n{i} = n{} | n{}\n", i - 1, i - 1));
    }
    let d = errors_of(&src);
    assert!(d.iter().any(|d| d.code == Code::Limit), "{d:?}");
}

#[test]
fn long_chains_of_references_and_long_series_compile() {
    // 5000 networks each naming the previous: lowering does not recurse across references.
    let mut src = String::from("network n0 = spring(1)\n");
    for i in 1..5000 {
        src.push_str(&format!("network n{i} = n{}\n", i - 1));
    }
    let m = compile(&src, &CompileOptions { numeric_only: true, ..Default::default() }).unwrap();
    assert_eq!(m.networks().len(), 5000);
    // 2^14 springs of 1 N/m in series: 1/16384 N/m.
    let mut src = String::from("network n0 = spring(1)\n");
    for i in 1..=14 {
        src.push_str(&format!("network n{i} = n{} -- n{}\n", i - 1, i - 1));
    }
    let m = compile(&src, &CompileOptions::default()).unwrap();
    let q = &m.network("n14").unwrap().reduction.admittance.exact;
    assert_eq!(q.coefficients_f64(), (vec![1.0 / 16384.0], vec![0.0, 1.0]));
}

#[test]
fn overrides_are_checked() {
    let src = "param k = 24 kN/m in 20 kN/m .. 28 kN/m\nnetwork a = spring(k)\n";
    let with = |name: &str, value: &str| {
        let o = vec![mechnet::Override::flag(name, value)];
        compile(src, &CompileOptions { overrides: o, ..Default::default() }).err().unwrap_or_default()
    };
    assert!(with("k", "25000").is_empty());
    for (name, value, expect) in [
        ("kk", "25000", "no parameter named `kk`"),
        ("a", "1", "`a` is a network, not a parameter"),
        ("k", "30 kN/m", "outside the bounds"),
        ("k", "25 kg", "is a stiffness (N/m), but the value is a mass"),
        ("k", "x", "expected"),
    ] {
        let d = with(name, value);
        assert_eq!(d.len(), 1, "{name}={value}");
        assert_eq!(d[0].code, Code::BadOverride);
        assert!(d[0].message.contains(expect), "{}", d[0].message);
    }
}

#[test]
fn a_parameter_without_a_unit_has_the_dimension_of_its_first_use() {
    // One use, or several that agree, compile; the dimension shows in the module.
    let src = "param x = 1000\nnetwork a = spring(x) | spring(x)\n";
    let m = compile(src, &CompileOptions::default()).unwrap();
    assert_eq!(m.parameters()[0].dimension, Some(mechnet::stages::network::units::Dimension::STIFFNESS));
    // Two dimensions are an error at the second use (the fixture `unitless-parameter`).
    let two = "param x = 1000\nnetwork a = spring(x) | damper(x)\n";
    let d = errors_of(two);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].code, Code::WrongDimension);
    assert_eq!(d[0].span().unwrap().start as usize, two.rfind("x)").unwrap());
    // `--set` must agree with the dimension the use gave it; a plain number is in SI.
    let set = |value: &str| {
        let overrides = vec![mechnet::Override::flag("x", value)];
        compile(src, &CompileOptions { overrides, ..CompileOptions::default() })
    };
    for wrong in ["5kg", "5 lbf*s/in"] {
        let d: Vec<_> = set(wrong).err().unwrap_or_default().into_iter().filter(|d| d.is_error()).collect();
        assert!(d.len() == 1 && d[0].code == Code::BadOverride, "{wrong}: {d:?}");
        assert!(d[0].message.contains("stiffness"), "{}", d[0].message);
    }
    assert!(set("5 lbf/in").is_ok());
    assert!(set("5000").is_ok());
}

#[test]
fn an_empty_file_is_an_error_and_a_byte_order_mark_is_skipped() {
    for src in ["", "\n\n", "# only a comment\n", "\u{feff}", "\u{feff}# a comment\n"] {
        let d = errors_of(src);
        assert!(d.len() == 1 && d[0].code == Code::Empty, "{src:?}: {d:?}");
    }
    let bom = "\u{feff}param k = 24 kN/m\nnetwork a = spring(k)\n";
    assert!(compile(bom, &CompileOptions::default()).is_ok());
    // Spans still count the mark's three bytes, so a caret lands where the error is.
    let bad = "\u{feff}network a = spring(q)\n";
    let d = errors_of(bad);
    assert_eq!(d[0].code, Code::UndefinedName);
    assert_eq!(d[0].span().unwrap().start as usize, bad.find('q').unwrap());
}

#[test]
fn implausible_values_compile_with_warnings() {
    let m = compile("param k = 24\nnetwork a = spring(k) | spring(k) | inerter(200000)\n", &CompileOptions::default())
        .unwrap();
    let codes: Vec<(Code, mechnet::Severity)> = m.warnings().iter().map(|d| (d.code, d.severity)).collect();
    // One warning for the parameter (not one per use), one for the inerter.
    assert_eq!(codes, [(Code::Implausible, mechnet::Severity::Warning); 2], "{:?}", m.warnings());
    for fine in ["spring(1 kN/m)", "spring(1e9 N/m)", "spring(0) | spring(2 kN/m)", "inerter(1 g)", "inerter(100000)"] {
        let m = compile(&format!("network a = {fine}\n"), &CompileOptions::default()).unwrap();
        assert!(m.warnings().is_empty(), "{fine}: {:?}", m.warnings());
    }
    // With an error as well, warnings are reported alongside it.
    let d = errors_of("param k = 24\nnetwork a = spring(k) | damper(q)\n");
    assert_eq!(d.iter().map(|d| d.is_error()).collect::<Vec<_>>(), [false, true]);
}

#[test]
fn a_bad_set_is_reported_once_and_suggestions_ignore_case_first() {
    let set = |name: &str, value: &str| CompileOptions {
        overrides: vec![mechnet::Override::flag(name, value)],
        ..CompileOptions::default()
    };
    // k2 appears in two networks: one error, naming --set.
    let src = "param k2 = 24 kN/m\nparam b = 20 kg\nnetwork a = spring(k2)\nnetwork c = spring(k2) | inerter(b)\n";
    let d = compile(src, &set("k2", "-5")).err().unwrap_or_default();
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(d[0].labels.iter().any(|l| l.message.contains("--set")), "{d:?}");
    // `K` means `k`, not `b` (both one edit away).
    let d = compile("param k = 24 kN/m\nparam b = 20 kg\nnetwork a = spring(k)\n", &set("K", "1")).err().unwrap();
    assert_eq!(d[0].help.as_deref(), Some("did you mean `k`?"));
}

#[test]
fn an_over_long_line_is_located_where_it_passes_the_limit() {
    let src = format!("param k = 1 kN/m\nnetwork a = {}spring(k)\n", "spring(k) | ".repeat(400));
    let d = errors_of(&src);
    assert_eq!(d[0].code, Code::Limit);
    let span = d[0].span().expect("located");
    assert_eq!(
        mechnet::line_and_column(&src, span.start as usize),
        (2, mechnet::stages::syntax::limits::MAX_LINE_BYTES + 1)
    );
    let text = render_diagnostics(&d, "long.mnet", &src);
    assert!(text.contains("long.mnet:2:4097") && text.contains('^') && text.len() < 2000, "{text}");
}

#[test]
fn every_snapshot_belongs_to_a_fixture() {
    // The equivalent of `cargo insta test --unreferenced reject`: a snapshot whose fixture is
    // gone (renamed, deleted) fails here instead of piling up unread.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let stems = |dir: &str, ext: &str| -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(root.join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == ext))
            .map(|p| p.file_stem().unwrap().to_str().unwrap().to_owned())
            .collect();
        names.sort();
        names
    };
    assert_eq!(stems("snapshots", "snap"), stems("in/err", "mnet"), "snapshots and fixtures differ");
    let pending: Vec<_> = std::fs::read_dir(root.join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_str().unwrap().ends_with(".snap.new"))
        .collect();
    assert!(pending.is_empty(), "unreviewed snapshots: {pending:?}");
}

#[test]
fn an_unknown_model_is_told_every_model_and_what_it_is() {
    let d = errors_of("vehicle r = zzzz {\n}\n");
    let help = d[0].help.as_deref().unwrap();
    for m in mechnet::VehicleModel::ALL {
        let described = format!("`{}` ({})", m.keyword(), m.description().summary);
        assert!(help.contains(&described), "{help}");
    }
}
