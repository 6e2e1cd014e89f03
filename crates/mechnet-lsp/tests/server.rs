//! The language server driven as an editor drives it, over an in-memory connection: every
//! answer checked against what the file says or an independent computation.

mod support;

use lsp_types::Url;
use serde_json::{Value, json};
use support::{Client, position_of};

const CAR: &str = "\
# A quarter car: é and 𝑘 in a comment.
param k  = 24 kN/m in 10 kN/m .. 40 kN/m
param c  = 1200 N*s/m
param kt = 70 kN/m

network base = spring(k) | damper(c)

vehicle car = quarter_car {
  sprung_mass    = 63 kg
  unsprung_mass  = 12 kg
  tyre_stiffness = kt
  strut          = base
}
";

fn uri(dir: &std::path::Path, name: &str) -> Url {
    Url::from_file_path(dir.join(name)).expect("an absolute path")
}

fn hover_text(v: &Value) -> String {
    v["contents"]["value"].as_str().unwrap_or_default().to_owned()
}

#[test]
fn diagnostics_appear_on_open_with_code_and_help_and_clear_when_fixed() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    let broken = CAR.replace("strut          = base", "strut          = bsae");
    client.open(&a, &broken);
    let d = &client.published[&a];
    assert_eq!(d.len(), 1, "{d:?}");
    let (line, column) = position_of(&broken, "bsae", 0);
    assert_eq!((d[0].range.start.line, d[0].range.start.character), (line, column));
    assert_eq!(d[0].range.end.character, column + 4);
    assert_eq!(d[0].code, Some(lsp_types::NumberOrString::String("undefined-name".into())));
    let related = d[0].related_information.as_ref().expect("help as related information");
    assert!(related.iter().any(|r| r.message.starts_with("help: declare the strut")), "{related:?}");
    client.change(&a, 2, CAR);
    assert!(client.published[&a].is_empty(), "cleared when fixed: {:?}", client.published[&a]);
}

#[test]
fn an_imported_file_gets_its_own_diagnostics_and_positions_count_utf16_units() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("parts.mnet"), "param k = 24 kN/m\nnetwork bad = spring(k) | damper(q)\n")
        .expect("write");
    let root = uri(dir.path(), "root.mnet");
    let text = "import \"parts.mnet\"\nimport \"é𝑘.mnet\"\n";
    let mut client = Client::start();
    client.open(&root, text);
    let parts = uri(dir.path(), "parts.mnet");
    let there = &client.published[&parts];
    assert_eq!(there.len(), 1, "{there:?}");
    assert_eq!((there[0].range.start.line, there[0].range.start.character), (1, 33));
    let here = &client.published[&root];
    assert_eq!(here.len(), 1, "the missing import: {here:?}");
    // `"é𝑘.mnet"` is 10 UTF-16 units (13 bytes, 9 characters), from column 7.
    assert_eq!((here[0].range.start.character, here[0].range.end.character), (7, 17), "{here:?}");
}

#[test]
fn hover_shows_a_networks_exact_admittance_verdict_and_static_stiffness() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    client.open(&a, CAR);
    // On the use in the vehicle, and on the declaration: the same network.
    let (line, column) = position_of(CAR, "= base", 3);
    let h = hover_text(&client.at("textDocument/hover", &a, line, column, json!({})));
    // spring(24 kN/m) | damper(1200 N·s/m): Q(s) = k/s + c = (c s + k)/s.
    assert!(h.contains("Q(s) = (c*s + k) / s"), "{h}");
    assert!(h.contains("= (1200*s + 24000) / s"), "{h}");
    assert!(h.contains("**positive-real**"), "{h}");
    assert!(h.contains("static stiffness 24000 N/m"), "{h}");
    let (line, column) = position_of(CAR, "base =", 1);
    assert_eq!(hover_text(&client.at("textDocument/hover", &a, line, column, json!({}))), h);
}

#[test]
fn hover_shows_a_parameters_value_and_bounds_and_what_words_mean() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    client.open(&a, CAR);
    let (line, column) = position_of(CAR, "spring(k)", 7);
    let h = hover_text(&client.at("textDocument/hover", &a, line, column, json!({})));
    assert!(h.contains("value **24000 N/m**"), "{h}");
    assert!(h.contains("bounds 10000 N/m .. 40000 N/m"), "{h}");
    let (line, column) = position_of(CAR, "spring(k)", 1);
    assert!(hover_text(&client.at("textDocument/hover", &a, line, column, json!({}))).contains("admittance k/s"));
    let (line, column) = position_of(CAR, "kN/m in", 0);
    let h = hover_text(&client.at("textDocument/hover", &a, line, column, json!({})));
    assert!(h.contains("1 kN/m = 1000 N/m"), "{h}");
    let (line, column) = position_of(CAR, "N*s/m", 2);
    let hover = client.at("textDocument/hover", &a, line, column, json!({}));
    assert!(hover_text(&hover).contains("1 N*s/m = 1 N*s/m"), "{hover}");
    // The range is the whole unit, not the word under the cursor.
    assert_eq!(hover["range"]["start"]["character"], column - 2);
    assert_eq!(hover["range"]["end"]["character"], column + 3);
    let (line, column) = position_of(CAR, "quarter_car", 2);
    assert!(hover_text(&client.at("textDocument/hover", &a, line, column, json!({}))).contains("sprung_mass"));
    // Nothing under a comment's words or a number.
    let (line, column) = position_of(CAR, "comment", 2);
    assert_eq!(client.at("textDocument/hover", &a, line, column, json!({})), Value::Null);
}

/// The quarter car's natural frequencies from its equations (docs/models.md), assembled here:
/// the roots of det(M s² + C s + K) with M = diag(ms, mu), C = c·[1 −1; −1 1],
/// K = [k −k; −k k+kt].
fn quarter_car_frequencies(ms: f64, mu: f64, k: f64, c: f64, kt: f64) -> Vec<(f64, f64)> {
    // (ms s² + c s + k)(mu s² + c s + k + kt) − (c s + k)², highest power first.
    let p = [ms * mu, c * (ms + mu), ms * (k + kt) + mu * k, c * kt, k * kt];
    let n = 4;
    let companion = nalgebra::DMatrix::from_fn(n, n, |i, j| {
        if i == 0 {
            -p[j + 1] / p[0]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let mut out: Vec<(f64, f64)> = (companion.complex_eigenvalues().iter())
        .filter(|z| z.im > 0.0)
        .map(|z| (z.norm() / std::f64::consts::TAU, -z.re / z.norm()))
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out
}

#[test]
fn hover_shows_a_vehicles_poles_and_natural_frequencies() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    client.open(&a, CAR);
    let (line, column) = position_of(CAR, "vehicle car", 9);
    let h = hover_text(&client.at("textDocument/hover", &a, line, column, json!({})));
    assert!(h.contains("quarter_car") && h.contains("**stable**"), "{h}");
    let rows: Vec<(f64, f64)> = h
        .lines()
        .filter(|l| l.contains(" Hz |"))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let hz = cells[2].trim_end_matches(" Hz").parse().expect("a frequency");
            (hz, cells[3].parse().expect("a damping ratio"))
        })
        .collect();
    let truth = quarter_car_frequencies(63.0, 12.0, 24e3, 1200.0, 70e3);
    assert_eq!(rows.len(), truth.len(), "{h}");
    let mut rows = rows;
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    for ((hz, zeta), (f, z)) in rows.iter().zip(&truth) {
        assert!((hz - f).abs() <= 5e-4 * f, "{hz} Hz against {f} Hz");
        assert!((zeta - z).abs() <= 1e-4, "ζ {zeta} against {z}");
    }
}

#[test]
fn definition_references_and_rename_reach_across_imports() {
    let dir = tempfile::tempdir().expect("tempdir");
    let parts_text = "param k = 24 kN/m\nnetwork base = spring(k) | damper(1200 N*s/m)\n";
    std::fs::write(dir.path().join("parts.mnet"), parts_text).expect("write");
    let root = uri(dir.path(), "root.mnet");
    let parts = uri(dir.path(), "parts.mnet");
    let text = "import \"parts.mnet\"\n\nnetwork stiffer = base | spring(k)\n";
    let mut client = Client::start();
    client.open(&root, text);
    assert!(client.published[&root].is_empty(), "{:?}", client.published);
    // `k` in the root file is declared in parts.mnet.
    let (line, column) = position_of(text, "spring(k)", 7);
    let def = client.at("textDocument/definition", &root, line, column, json!({}));
    assert_eq!(def["uri"], json!(parts));
    assert_eq!(def["range"]["start"], json!({"line": 0, "character": 6}));
    // The import's path leads to the file.
    let def = client.at("textDocument/definition", &root, 0, 10, json!({}));
    assert_eq!(def["uri"], json!(parts));
    // References: the declaration, its use in parts.mnet, and the use here.
    let refs =
        client.at("textDocument/references", &root, line, column, json!({"context": {"includeDeclaration": true}}));
    let mut places: Vec<(String, u64, u64)> = (refs.as_array().expect("references").iter())
        .map(|r| {
            let start = &r["range"]["start"];
            let file = r["uri"].as_str().expect("uri").rsplit('/').next().expect("name").to_owned();
            (file, start["line"].as_u64().expect("line"), start["character"].as_u64().expect("character"))
        })
        .collect();
    places.sort();
    assert_eq!(
        places,
        [("parts.mnet".to_owned(), 0, 6), ("parts.mnet".to_owned(), 1, 22), ("root.mnet".to_owned(), 2, 32)]
    );
    let without =
        client.at("textDocument/references", &root, line, column, json!({"context": {"includeDeclaration": false}}));
    assert_eq!(without.as_array().map(Vec::len), Some(2));
    // Rename edits every occurrence, in both files; the edited files compile to the same Q(s).
    let edit = client.at("textDocument/rename", &root, line, column, json!({"newName": "k_main"}));
    let changes = edit["changes"].as_object().expect("changes");
    let apply = |source: &str, uri: &Url| {
        let mut edits: Vec<(usize, usize)> = changes[uri.as_str()]
            .as_array()
            .expect("edits")
            .iter()
            .map(|e| {
                let start = &e["range"]["start"];
                let line = start["line"].as_u64().expect("line") as usize;
                let col = start["character"].as_u64().expect("character") as usize;
                let at = source.split_inclusive('\n').take(line).map(str::len).sum::<usize>() + col;
                assert_eq!(e["newText"], "k_main");
                // The edit covers exactly the old name, on its line.
                assert_eq!(e["range"]["end"], json!({"line": line, "character": col + 1}), "{e}");
                (at, at + 1)
            })
            .collect();
        edits.sort();
        let mut out = source.to_owned();
        for (a, b) in edits.into_iter().rev() {
            assert_eq!(&out[a..b], "k");
            out.replace_range(a..b, "k_main");
        }
        out
    };
    let (parts_after, root_after) = (apply(parts_text, &parts), apply(text, &root));
    assert!(parts_after.contains("param k_main") && root_after.contains("spring(k_main)"));
    let before = mechnet::compile(&format!("{parts_text}\n{}", &text[20..]), &Default::default()).expect("compiles");
    let after =
        mechnet::compile(&format!("{parts_after}\n{}", &root_after[20..]), &Default::default()).expect("compiles");
    let q = |m: &mechnet::Module| m.network("stiffer").expect("stiffer").reduction.admittance.exact.clone();
    assert_eq!(q(&before), q(&after));
    // A keyword, a taken name and no name at all are refused with the reason.
    let refused = client.at("textDocument/rename", &root, line, column, json!({"newName": "spring"}));
    assert!(refused["error"].as_str().is_some_and(|e| e.contains("keyword")), "{refused}");
    let refused = client.at("textDocument/rename", &root, line, column, json!({"newName": "base"}));
    assert!(refused["error"].as_str().is_some_and(|e| e.contains("declared already")), "{refused}");
    let refused = client.at("textDocument/rename", &root, line, column, json!({"newName": "2k"}));
    assert!(refused["error"].as_str().is_some_and(|e| e.contains("not a name")), "{refused}");
    assert_eq!(client.at("textDocument/prepareRename", &root, 1, 0, json!({})), Value::Null);
}

#[test]
fn the_outline_lists_each_declaration_of_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    client.open(&a, CAR);
    let symbols = client.request("textDocument/documentSymbol", json!({"textDocument": {"uri": a}}));
    let names: Vec<(&str, &str)> = (symbols.as_array().expect("symbols").iter())
        .map(|s| (s["name"].as_str().expect("name"), s["detail"].as_str().expect("detail")))
        .collect();
    assert_eq!(
        names,
        [("k", "parameter"), ("c", "parameter"), ("kt", "parameter"), ("base", "network"), ("car", "vehicle")]
    );
    let car = &symbols[4];
    assert_eq!(car["range"]["start"]["line"], 7);
    assert_eq!(car["range"]["end"]["line"], 12);
}

fn labels(v: &Value) -> Vec<String> {
    v.as_array().expect("completions").iter().map(|i| i["label"].as_str().expect("label").to_owned()).collect()
}

#[test]
fn completion_offers_what_fits_where_the_cursor_is() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    // Half-typed: a field key, a unit after a number, a field value, a check's measure.
    let text = "param k = 24 kN/m\nnetwork base = spring(k) | damper(1200 N*s/m)\nvehicle car = quarter_car {\n  sprung_mass = 63 \n  unsp\n  strut = \n}\ncheck ride {\n  \n}\n";
    client.open(&a, text);
    let fields = labels(&client.at("textDocument/completion", &a, 4, 6, json!({})));
    let quarter: Vec<String> = mechnet::stages::network::VehicleModel::from_keyword("quarter_car")
        .expect("quarter_car")
        .description()
        .fields
        .iter()
        .map(|f| f.name.to_owned())
        .collect();
    assert_eq!(fields, quarter);
    let units = labels(&client.at("textDocument/completion", &a, 3, 19, json!({})));
    assert!(["kg", "N/m", "kN/m", "N*s/m", "mm", "km/h"].iter().all(|u| units.iter().any(|l| l == u)), "{units:?}");
    let values = labels(&client.at("textDocument/completion", &a, 5, 10, json!({})));
    assert_eq!(values, ["base"], "a strut field takes a network");
    let measures = labels(&client.at("textDocument/completion", &a, 8, 2, json!({})));
    // `car` is half-typed, so not declared yet; the names that are declared are offered.
    assert!(
        ["J1", "J3", "positive_real", "stable", "static_stiffness", "natural_frequency", "k", "base"]
            .iter()
            .all(|m| measures.iter().any(|l| l == m)),
        "{measures:?}"
    );
    let items = labels(&client.at("textDocument/completion", &a, 10, 0, json!({})));
    assert!(items.iter().any(|l| l == "network") && items.iter().any(|l| l == "vehicle"), "{items:?}");
    let elements = labels(&client.at("textDocument/completion", &a, 1, 27, json!({})));
    assert!(["spring", "damper", "inerter", "k"].iter().all(|m| elements.iter().any(|l| l == m)), "{elements:?}");
}

#[test]
fn formatting_is_mechnet_fmt() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    let messy = "param   k=24 kN/m\nnetwork n=spring(k)|damper(1200 N*s/m)   # comment é\n\n\n\nparam c = 1\n";
    client.open(&a, messy);
    let edits = client.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": a}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    let edits = edits.as_array().expect("edits");
    assert_eq!(edits.len(), 1);
    assert_eq!(edits[0]["newText"], mechnet::stages::syntax::format::format(messy));
    assert_eq!(edits[0]["range"]["end"], json!({"line": 6, "character": 0}));
    let formatted = mechnet::stages::syntax::format::format(messy);
    client.change(&a, 2, &formatted);
    let none = client.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": a}, "options": {"tabSize": 2, "insertSpaces": true}}),
    );
    assert_eq!(none, json!([]));
}

#[test]
fn requests_for_unknown_documents_and_methods_are_errors_not_crashes() {
    let mut client = Client::start();
    let r = client.at("textDocument/hover", &Url::parse("file:///not/open.mnet").expect("url"), 0, 0, json!({}));
    assert!(r["error"].as_str().is_some_and(|e| e.contains("not open")), "{r}");
    let r = client.request("textDocument/codeLens", json!({"textDocument": {"uri": "file:///x.mnet"}}));
    assert!(r["error"].as_str().is_some_and(|e| e.contains("does not answer")), "{r}");
    let r = client.request("textDocument/hover", json!({"nonsense": true}));
    assert!(r["error"].is_string(), "{r}");
}

#[test]
fn rename_refuses_what_would_change_the_meaning() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    // `s` is the Laplace variable: `b*s^2` would become `s*s^2`.
    let text = "param b = 20 kg\nnetwork n = admittance((b*s^2 + 1200*s) / (s + 50))\nroad r = sides(left = flat, right = flat)\nroad q = r\n";
    client.open(&a, text);
    let (line, column) = position_of(text, "b*s", 0);
    let refused = client.at("textDocument/rename", &a, line, column, json!({"newName": "s"}));
    assert!(refused["error"].as_str().is_some_and(|e| e.contains("Laplace")), "{refused}");
    let (line, column) = position_of(text, "road q = r", 9);
    let refused = client.at("textDocument/rename", &a, line, column, json!({"newName": "flat"}));
    assert!(refused["error"].as_str().is_some_and(|e| e.contains("profile")), "{refused}");
    // A use of the new name that was undeclared would resolve to the renamed parameter.
    let typo = "param k = 24 kN/m\nnetwork n = spring(k) | spring(k2)\n";
    client.change(&a, 2, typo);
    let refused = client.at("textDocument/rename", &a, 0, 6, json!({"newName": "k2"}));
    assert!(refused["error"].as_str().is_some_and(|e| e.contains("would change what the file means")), "{refused}");
    // A declaration with an error in it is renamed with its uses.
    let broken = "param k = 24 kN/q\nnetwork n = spring(k) | damper(k)\n";
    client.change(&a, 3, broken);
    let def = client.at("textDocument/definition", &a, 1, 19, json!({}));
    assert_eq!(def["range"]["start"], json!({"line": 0, "character": 6}), "{def}");
    let edit = client.at("textDocument/rename", &a, 0, 6, json!({"newName": "stiffness"}));
    assert_eq!(edit["changes"][a.as_str()].as_array().map(Vec::len), Some(3), "{edit}");
}

#[test]
fn open_documents_see_each_other_as_they_change_and_close() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let b = uri(dir.path(), "b.mnet");
    let mut client = Client::start();
    let text = "import \"b.mnet\"\nnetwork n = spring(k)\n";
    client.open(&a, text);
    // b.mnet exists nowhere: the import fails.
    assert!(client.published[&a].iter().any(|d| d.message.contains("cannot read")), "{:?}", client.published);
    // Opened (not saved), it is read from its buffer: the import works, `k` is missing.
    client.open(&b, "param c = 1200 N*s/m\n");
    let messages: Vec<&str> = client.published[&a].iter().map(|d| d.message.as_str()).collect();
    assert_eq!(messages.len(), 1, "{messages:?}");
    assert!(messages[0].contains("`k`"), "{messages:?}");
    // Declared in b's buffer: a is clean.
    client.change(&b, 2, "param k = 24 kN/m\n");
    assert!(client.published[&a].is_empty(), "{:?}", client.published[&a]);
    assert!(client.published[&b].is_empty(), "{:?}", client.published[&b]);
    // An error in b, seen from both programs, is published once, in b.
    client.change(&b, 3, "param k = 24 kN/q\n");
    assert_eq!(client.published[&b].len(), 1, "{:?}", client.published[&b]);
    // Closed, b is read from disk again, where it does not exist.
    client.notify("textDocument/didClose", json!({"textDocument": {"uri": b}}));
    client.settle();
    assert!(client.published[&a].iter().any(|d| d.message.contains("cannot read")), "{:?}", client.published);
    assert!(client.published[&b].is_empty(), "b's own diagnostics are cleared when it is closed");
}

#[test]
fn an_imported_files_diagnostics_are_cleared_when_it_is_no_longer_read() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("parts.mnet"), "param k = 24 kN/q\n").expect("write");
    let root = uri(dir.path(), "root.mnet");
    let parts = uri(dir.path(), "parts.mnet");
    let mut client = Client::start();
    client.open(&root, "import \"parts.mnet\"\nparam c = 1\n");
    assert_eq!(client.published[&parts].len(), 1);
    client.change(&root, 2, "param c = 1\n");
    assert!(client.published[&parts].is_empty(), "{:?}", client.published[&parts]);
}

#[test]
fn unsaved_buffers_and_percent_encoded_uris_keep_the_clients_uri() {
    let mut client = Client::start();
    let untitled = Url::parse("untitled:Untitled-1").expect("a URI");
    let text = "param k = 24 kN/m\nnetwork n = spring(k)\nnetwork m = spring(k) |\n";
    client.open(&untitled, text);
    let d = &client.published[&untitled];
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].code, Some(lsp_types::NumberOrString::String("syntax".into())), "{d:?}");
    assert_ne!(d[0].range.start, lsp_types::Position::new(0, 0), "{d:?}");
    let def = client.at("textDocument/definition", &untitled, 1, 19, json!({}));
    assert_eq!(def["uri"], json!(untitled));
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::create_dir_all(dir.path().join("a+b")).expect("mkdir");
    let spelt = Url::parse(&format!("{}/a%2Bb/r.mnet", Url::from_file_path(dir.path()).expect("dir"))).expect("a URI");
    client.open(&spelt, "network n = spring(q)\n");
    assert_eq!(client.published[&spelt].len(), 1, "{:?}", client.published);
    assert_eq!(client.published.len(), 2, "nothing is published under another spelling: {:?}", client.published.keys());
}

#[test]
fn hover_says_when_coefficients_are_rounded_and_vehicles_are_cached_per_change() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    // Thirty springs of 7 N/m in series with a damper each: coefficients beyond 24 digits.
    let mut text = String::from("network n = ");
    let parts: Vec<String> =
        (1..=30).map(|i| format!("(spring({i}.000000000007 N/m) | damper({i}.3 N*s/m))")).collect();
    text.push_str(&parts.join(" -- "));
    text.push('\n');
    client.open(&a, &text);
    let h = hover_text(&client.at("textDocument/hover", &a, 0, 9, json!({})));
    assert!(h.contains("rounded to f64"), "{h}");
    let digits = mechnet::compile(&text, &Default::default()).expect("compiles");
    let (_, written) = mechnet::report::admittance_text(&digits.network("n").expect("n").reduction.admittance.exact);
    assert_eq!(written, mechnet::report::Written::Rounded);
    // Nothing is offered or explained inside a comment.
    client.change(&a, 2, "# spring network\nparam k = 1\n");
    assert_eq!(client.at("textDocument/hover", &a, 0, 3, json!({})), Value::Null);
    assert_eq!(client.at("textDocument/completion", &a, 0, 3, json!({})), json!([]));
}

#[test]
fn definition_on_an_import_finds_the_file_however_it_was_first_read() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("b.mnet"), "param k = 1\n").expect("write");
    std::fs::write(dir.path().join("c.mnet"), "import \"b.mnet\"\n").expect("write");
    let root = uri(dir.path(), "root.mnet");
    let mut client = Client::start();
    client.open(&root, "import \"c.mnet\"\nimport \"b.mnet\"\n");
    let def = client.at("textDocument/definition", &root, 1, 9, json!({}));
    assert_eq!(def["uri"], json!(uri(dir.path(), "b.mnet")), "{def}");
}

#[test]
fn a_road_kinds_keyword_is_no_use_of_a_name_that_spells_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let a = uri(dir.path(), "a.mnet");
    let mut client = Client::start();
    let text =
        "param bump = 0.05 m\nroad r = bump(height = bump, length = 0.6 m, speed = 10 m/s, at = 1 s, shape = cosine)\n";
    client.open(&a, text);
    assert!(client.published[&a].is_empty(), "{:?}", client.published[&a]);
    let refs = client.at("textDocument/references", &a, 0, 7, json!({"context": {"includeDeclaration": true}}));
    let columns: Vec<(u64, u64)> = (refs.as_array().expect("references").iter())
        .map(|r| {
            (
                r["range"]["start"]["line"].as_u64().expect("line"),
                r["range"]["start"]["character"].as_u64().expect("character"),
            )
        })
        .collect();
    assert_eq!(columns, [(0, 6), (1, 23)], "the declaration and the height, not the keyword: {refs}");
    assert_eq!(client.at("textDocument/definition", &a, 1, 10, json!({})), Value::Null);
    let edit = client.at("textDocument/rename", &a, 0, 7, json!({"newName": "height"}));
    assert_eq!(edit["changes"][a.as_str()].as_array().map(Vec::len), Some(2), "{edit}");
}

#[test]
fn rename_is_checked_in_every_open_program_and_may_remove_an_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("lib.mnet"), "param k = 24 kN/m\n").expect("write");
    let a = uri(dir.path(), "a.mnet");
    let b = uri(dir.path(), "b.mnet");
    let mut client = Client::start();
    client.open(&a, "import \"lib.mnet\"\nnetwork n = spring(k)\n");
    client.open(&b, "import \"lib.mnet\"\nparam kk = 1 N/m\nnetwork m = spring(k) | spring(kk)\n");
    // From a, `kk` is free; in b, which also reads lib.mnet, it is declared.
    let refused = client.at("textDocument/rename", &a, 1, 19, json!({"newName": "kk"}));
    assert!(refused["error"].as_str().is_some_and(|e| e.contains("would change what the file means")), "{refused}");
    // Renaming the second of two declarations of a name removes an error: allowed.
    let c = uri(dir.path(), "c.mnet");
    client.open(&c, "param k2 = 1 N/m\nparam k2 = 2 N/m\nnetwork n = spring(k2)\n");
    let duplicate = Some(lsp_types::NumberOrString::String("duplicate-name".into()));
    assert!(client.published[&c].iter().any(|d| d.code == duplicate), "{:?}", client.published[&c]);
    let edit = client.at("textDocument/rename", &c, 1, 7, json!({"newName": "k3"}));
    assert_eq!(edit["changes"][c.as_str()].as_array().map(Vec::len), Some(1), "{edit}");
}
